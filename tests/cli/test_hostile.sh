#!/usr/bin/env bash
# Hostile and broken files (tests/hostile/): every project of expected.tsv, given to `simplicia info` and to
# `simplicia render`, exits 2 with exactly one line on stderr containing the expected text, prints nothing on
# stdout, and changes nothing on disk (a listing with checksums of the corpus folder is compared before and
# after, render's output path included). Also: out-of-range --time/--frame on a valid project.
# Usage: test_hostile.sh SIMPLICIA SOURCE_DIR WORK_DIR
set -u
bin=$1
src=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
failures=0
passes=0
pass() { passes=$((passes + 1)); }
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# A copy of the corpus, so that a run that wrote into it could not dirty the source tree.
cp -a "$src/tests/hostile/files" "$work/files"
corpus="$work/files"
mkdir -p "$corpus/out dir" # an existing output folder with a space in its name
# Per check: every path with its size, mode and modification time (cheap); at the end, SHA-256 of every file too.
snapshot() { (cd "$corpus" && find . -printf '%p %s %m %T@\n' | LC_ALL=C sort); }
checksums() { (cd "$corpus" && find . -type f -print0 | LC_ALL=C sort -z | xargs -0 sha256sum); }
sums_before=$(checksums)

# check NAME WANT -- ARGS...: exit 2, one line on stderr containing WANT, nothing on stdout, corpus unchanged.
check() {
    local name=$1 want=$2
    shift 3
    local before after rc lines
    before=$(snapshot)
    (cd "$corpus" && timeout 120 "$bin" "$@") >"$work/stdout" 2>"$work/stderr"
    rc=$?
    after=$(snapshot)
    lines=$(wc -l <"$work/stderr")
    if [ "$rc" -ne 2 ]; then
        fail "$name: exit $rc, expected 2 (stderr: $(head -c 600 "$work/stderr"))"
    elif [ "$lines" -ne 1 ]; then
        fail "$name: $lines lines on stderr, expected 1: $(head -c 600 "$work/stderr")"
    elif ! grep -qF -- "$want" "$work/stderr"; then
        fail "$name: message lacks '$want': $(cat "$work/stderr")"
    elif [ -s "$work/stdout" ]; then
        fail "$name: printed on stdout: $(head -c 300 "$work/stdout")"
    elif [ "$before" != "$after" ]; then
        fail "$name: the folder changed: $(diff <(echo "$before") <(echo "$after") | head -5)"
    else
        pass
    fi
}

count=0
while IFS=$'\t' read -r file want; do
    case "$file" in '#'* | '') continue ;; esac
    count=$((count + 1))
    if [ ! -f "$corpus/$file" ]; then
        fail "$file: missing from the corpus (run tests/hostile/make_corpus.py)"
        continue
    fi
    check "info $file" "$want" -- info "$file"
    check "render $file" "$want" -- render "$file" -o "out.png" --backend cpu
    check "render-mp4 $file" "$want" -- render "$file" -o "out dir/clip.mp4" --backend cpu
done <"$src/tests/hostile/expected.tsv"

# Every project in the corpus has an entry (a new file without an expected message is a mistake).
while IFS= read -r -d '' f; do
    rel=${f#"$corpus/"}
    grep -qF -- "$rel"$'\t' "$src/tests/hostile/expected.tsv" || fail "$rel has no line in expected.tsv"
done < <(find "$corpus" -name '*.simplicia.json' -print0)

[ "$(checksums)" = "$sums_before" ] && pass || fail "the corpus's contents changed: $(diff <(echo "$sums_before") <(checksums) | head -5)"

# Out-of-range times on a valid project (ok.png is a valid 16x16 image).
printf '{"format": "simplicia", "version": 1, "duration": 2, "images": [{"id": "me", "path": "ok.png"}]}\n' \
    >"$corpus/valid.simplicia.json"
sums_before=$(checksums)
check "render --time 99" "--time 99 is outside the clip" -- render valid.simplicia.json -o out.png --time 99
check "render --time -1" "outside the clip" -- render valid.simplicia.json -o out.png --time -1
check "render --frame 100000" "--frame 100000 is outside the clip" -- render valid.simplicia.json -o out.png --frame 100000
check "render --time nan" "--time" -- render valid.simplicia.json -o out.png --time nan
# An output path in a folder that does not exist, with odd characters, and an unwritable format.
check "render into missing folder" "" -- render valid.simplicia.json -o "no such dir/ü 'q'.png"
check "render unknown format" "" -- render valid.simplicia.json -o out.unknownext
[ "$(checksums)" = "$sums_before" ] && pass || fail "the corpus's contents changed: $(diff <(echo "$sums_before") <(checksums) | head -5)"
rm -f "$corpus/valid.simplicia.json"

echo "test_hostile: $count corpus files, $passes passed, $failures failed"
[ "$failures" -eq 0 ]
