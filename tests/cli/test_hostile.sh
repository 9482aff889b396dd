#!/usr/bin/env bash
# Hostile and broken files (tests/hostile/): every project of expected.tsv, given to `simplicia info` and to
# `simplicia render` (to PNG, and to MP4 for the image failures), exits 2 with exactly one line on stderr containing
# the expected text, prints nothing on stdout, and changes nothing on disk (a listing with checksums of the corpus
# folder is compared before and after, render's output path included), within 15 s. Inputs that are not regular files
# or are too big (a device, a named pipe, 3 GB sparse files in special/, made here and never committed) are among the
# corpus's images, and are given as project files too. Also: out-of-range --time/--frame on a valid project.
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
# special/: a named pipe and 3 GB sparse files (no disk space used) of zeros, and of zeros after a PNG or JPEG
# signature, as images and as project files.
special="$corpus/special"
mkdir -p "$special"
mkfifo "$special/fifo.png" "$special/fifo.simplicia.json"
truncate -s 3G "$special/zeros.png" "$special/zeros.simplicia.json"
printf '\x89PNG\r\n\x1a\n' >"$special/png_then_zeros.png"
printf '\xff\xd8\xff' >"$special/jpeg_then_zeros.jpg"
truncate -s 3G "$special/png_then_zeros.png" "$special/jpeg_then_zeros.jpg"
# Per check: every path with its size, mode and modification time (cheap); at the end, SHA-256 of every file too
# (but special/'s, 3 GB each: their listing is enough).
snapshot() { (cd "$corpus" && find . -printf '%p %s %m %T@\n' | LC_ALL=C sort); }
checksums() { (cd "$corpus" && find . -path ./special -prune -o -type f -print0 | LC_ALL=C sort -z | xargs -0 sha256sum); }
sums_before=$(checksums)

# check NAME WANT -- ARGS...: exit 2, one line on stderr containing WANT, nothing on stdout, corpus unchanged.
check() {
    local name=$1 want=$2
    shift 3
    local before after rc lines
    before=$(snapshot)
    (cd "$corpus" && timeout 15 "$bin" "$@") </dev/null >"$work/stdout" 2>"$work/stderr"
    rc=$?
    after=$(snapshot)
    lines=$(wc -l <"$work/stderr")
    if [ "$rc" -eq 124 ]; then
        fail "$name: no answer within 15 s"
    elif [ "$rc" -ne 2 ]; then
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
    # The video path too where the failure comes after the export is planned (an image is read when the frames
    # start): a file or model error stops the loader before any output option is looked at, the same for both.
    case "$want" in
    *"cannot read image"* | *"cannot decode image"* | *"image is "*)
        check "render-mp4 $file" "$want" -- render "$file" -o "out dir/clip.mp4" --backend cpu
        ;;
    esac
done <"$src/tests/hostile/expected.tsv"

# Every project in the corpus has an entry (a new file without an expected message is a mistake).
while IFS= read -r -d '' f; do
    rel=${f#"$corpus/"}
    grep -qF -- "$rel"$'\t' "$src/tests/hostile/expected.tsv" || fail "$rel has no line in expected.tsv"
done < <(find "$corpus" -path "$special" -prune -o -name '*.simplicia.json' -print0)

[ "$(checksums)" = "$sums_before" ] && pass || fail "the corpus's contents changed: $(diff <(echo "$sums_before") <(checksums) | head -5)"

# Project files that are not regular files, or are too big.
for cmd in info render; do
    out=()
    [ "$cmd" = render ] && out=(-o out.png --backend cpu)
    check "$cmd /dev/zero" "/dev/zero: cannot read project file (it is a device, not a regular file)" -- "$cmd" /dev/zero "${out[@]}"
    check "$cmd fifo" "special/fifo.simplicia.json: cannot read project file (it is a named pipe, not a regular file)" \
        -- "$cmd" special/fifo.simplicia.json "${out[@]}"
    check "$cmd 3 GB" "special/zeros.simplicia.json: cannot read project file (it is 3 GiB, over the limit of 256 MiB)" \
        -- "$cmd" special/zeros.simplicia.json "${out[@]}"
done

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
# An audio track that is a device (FFmpeg would read it for ever).
check "render --audio /dev/zero" "--audio /dev/zero: cannot read audio file (it is a device, not a regular file)" \
    -- render valid.simplicia.json -o "out dir/clip.mp4" --backend cpu --audio /dev/zero
[ "$(checksums)" = "$sums_before" ] && pass || fail "the corpus's contents changed: $(diff <(echo "$sums_before") <(checksums) | head -5)"
rm -f "$corpus/valid.simplicia.json"

# Bad footage, made here with the ffmpeg CLI (tiny clips, never committed): as a project's video image for `info`
# and `render`, and as `landmarks` input. Each answers with one line and exit 2, and writes nothing.
footage="$corpus/footage"
mkdir -p "$footage"
ff() { ffmpeg -nostdin -v error -y "$@"; }
ff -f lavfi -i "testsrc=s=160x120:r=25:d=1" -c:v libx264 -preset ultrafast "$footage/ok.mp4"
head -c "$(($(stat -c %s "$footage/ok.mp4") / 2))" "$footage/ok.mp4" >"$footage/truncated.mp4"
ff -f lavfi -i "sine=frequency=440:duration=0.5" -c:a aac "$footage/sound_only.m4a"
ff -f lavfi -i "nullsrc=s=160x120:r=25" -frames:v 0 -c:v libvpx-vp9 "$footage/no_frames.webm"
ff -f lavfi -i "color=c=gray:s=40000x8:r=25:d=0.04" -c:v rawvideo -pix_fmt bgr24 "$footage/too_wide.avi"
# A clip with no face in it: the test pattern, a few frames.
ff -f lavfi -i "testsrc=s=320x240:r=25:d=0.2" -c:v libx264 -preset ultrafast "$footage/no_face.mp4"
footage_project() { # NAME FILE: a project whose one image is FILE, recorded as 160x120, 25 frames at 25 fps
    printf '{"format": "simplicia", "version": 1, "images": [{"id": "clip", "path": "%s", "video": {"fps": 25, "frames": 25, "width": 160, "height": 120}}]}\n' \
        "$2" >"$footage/$1.simplicia.json"
}
footage_project truncated truncated.mp4
footage_project sound_only sound_only.m4a
footage_project no_frames no_frames.webm
footage_project too_wide too_wide.avi
footage_project missing no_such_clip.mp4
footage_project changed no_face.mp4 # 320x240, 5 frames: not what the project records
sums_before=$(checksums)
for name in truncated sound_only no_frames too_wide missing changed; do
    case $name in
    truncated) want="truncated" ;;
    sound_only) want="the file has no video stream (only audio)" ;;
    no_frames) want="truncated or empty" ;;
    too_wide) want="40000" ;;
    missing) want="no_such_clip.mp4: cannot read video (No such file or directory)" ;;
    changed) want="but the project records 160x120, 25 frames at 25 fps" ;;
    esac
    check "info footage $name" "image \"clip\": " -- info "footage/$name.simplicia.json"
    check "info footage $name text" "$want" -- info "footage/$name.simplicia.json"
    check "render footage $name" "$want" -- render "footage/$name.simplicia.json" -o "out dir/clip.mp4" --backend cpu
done
if [ -f /usr/share/dlib/shape_predictor_68_face_landmarks.dat ]; then
    for name in truncated sound_only no_frames too_wide; do
        file=$(ls "$footage" | grep "^$name\.")
        check "landmarks footage $name" "footage/$file" -- landmarks "footage/$file" -o "out dir/p.simplicia.json" -q
    done
    check "landmarks no face" "no face found in any of its 5 frames" -- landmarks footage/no_face.mp4 -o "out dir/p.simplicia.json"
    check "landmarks --points-csv on a still" "--points-csv" -- landmarks ok.png -o "out dir/p.simplicia.json" --points-csv "out dir/p.csv"
else
    fail "dlib's model is not installed (libdlib-data): the footage landmarks checks cannot run"
fi
[ "$(checksums)" = "$sums_before" ] && pass || fail "the corpus's contents changed: $(diff <(echo "$sums_before") <(checksums) | head -5)"

echo "test_hostile: $count corpus files, $passes passed, $failures failed"
[ "$failures" -eq 0 ]
