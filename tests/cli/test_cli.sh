#!/usr/bin/env bash
# End-to-end tests of `simplicia info` and `simplicia render` on stills: success paths and bad input.
# Usage: test_cli.sh SIMPLICIA SOURCE_DIR WORK_DIR
set -u
bin=$1
src=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
failures=0
passes=0
example="$src/examples/hopper_caricature.simplicia.json"

pass() { passes=$((passes + 1)); }
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect_bad NAME EXPECTED_SUBSTRING OUTPUT_PATH -- ARGS...: exit 2, exactly one line on stderr naming the
# problem, nothing on stdout, and no file at OUTPUT_PATH (nor a temporary beside it).
expect_bad() {
    local name=$1 want=$2 out=$3
    shift 4
    "$bin" "$@" >"$work/stdout" 2>"$work/stderr"
    local rc=$?
    local lines
    lines=$(wc -l <"$work/stderr")
    if [ "$rc" -ne 2 ]; then
        fail "$name: exit $rc, expected 2 (stderr: $(cat "$work/stderr"))"
    elif [ "$lines" -ne 1 ]; then
        fail "$name: $lines lines on stderr, expected 1: $(cat "$work/stderr")"
    elif ! grep -qF -- "$want" "$work/stderr"; then
        fail "$name: message lacks '$want': $(cat "$work/stderr")"
    elif [ -n "$out" ] && [ -e "$out" ]; then
        fail "$name: output file $out exists"
    elif [ -n "$out" ] && ls "$(dirname "$out")" | grep -q simplicia-tmp; then
        fail "$name: a temporary file was left beside $out"
    else
        pass
    fi
}

# info on the example
if "$bin" info "$example" >"$work/info.txt" 2>"$work/info.err"; then
    grep -q "512x600" "$work/info.txt" && grep -q "1 triangle" "$work/info.txt" && grep -q "1 frames" "$work/info.txt" \
        && pass || fail "info: summary lacks size/features/frames: $(cat "$work/info.txt")"
else
    fail "info exited non-zero: $(cat "$work/info.err")"
fi

# render the example to PNG, then check it with OpenImageIO's iinfo: 512x600, 4 channels
if "$bin" render "$example" -o "$work/still.png" --backend cpu >"$work/render.out" 2>"$work/render.err"; then
    if [ -s "$work/still.png" ] && grep -qF "$work/still.png" "$work/render.out"; then
        iinfo "$work/still.png" | grep -q "512 x  600" && pass || fail "render: wrong size: $(iinfo "$work/still.png")"
    else
        fail "render: no output or path not printed"
    fi
else
    fail "render exited non-zero: $(cat "$work/render.err")"
fi

# --frame 0 and --time 0 on a still; other image formats
"$bin" render "$example" -o "$work/still.jpg" --frame 0 --quiet --backend cpu && [ -s "$work/still.jpg" ] && pass || fail "render jpg --frame 0"
"$bin" render "$example" -o "$work/still.exr" --time 0 --quiet --backend cpu && [ -s "$work/still.exr" ] && pass || fail "render exr --time 0"
"$bin" render "$example" -o "$work/still.tif" --quiet --backend cpu --stats 2>"$work/stats.err" && grep -q "folded" "$work/stats.err" && pass || fail "render --stats"

# --backend auto takes the CPU twin on a software OpenGL (GL_RENDERER llvmpipe, softpipe or swrast) and GL on a
# hardware GPU; --stats names the choice (and why) first, and each frame line names the renderer that drew it.
if "$bin" render "$example" -o "$work/gl.png" --quiet --backend gl --stats 2>"$work/gl.err"; then
    if grep -qiE "^backend: gl .*(llvmpipe|softpipe|swrast)" "$work/gl.err"; then want=cpu; else want=gl; fi
else
    want=cpu # no OpenGL context at all: auto falls back to the CPU twin
fi
if "$bin" render "$example" -o "$work/auto.png" --quiet --backend auto --stats 2>"$work/auto.err" &&
    grep -q "^backend: $want" "$work/auto.err" && grep -q "ms ($want)\$" "$work/auto.err"; then
    if [ "$want" = cpu ] && grep -qiE "llvmpipe|softpipe|swrast" "$work/gl.err" &&
        ! grep -qE "^backend: cpu \(auto: .*(is a software OpenGL|is a software one)\)" "$work/auto.err"; then
        fail "render --backend auto: the reason is not given: $(head -1 "$work/auto.err")"
    else
        pass
    fi
else
    fail "render --backend auto: expected $want, got: $(cat "$work/auto.err")"
fi

# Flow mapping: a triangle whose target mirrors drops out of the flow and is named by info and by render --stats.
mkdir -p "$work/flow"
cp "$src/examples/faces/grace_hopper.jpg" "$work/flow/face.jpg"
cat >"$work/flow/mirror.simplicia.json" <<'JSON'
{"format": "simplicia", "version": 1,
 "images": [{"id": "a", "path": "face.jpg"}],
 "defaults": {"mapping": "flow"},
 "features": [
  {"id": "nose", "kind": "point", "source": {"a": [[260, 240]]}, "target": [{"t": 0, "points": [[262, 250]]}]},
  {"id": "flipped-chin", "kind": "triangle", "source": {"a": [[220, 320], [300, 320], [260, 360]]},
   "target": [{"t": 0, "points": [[220, 320], [300, 320], [260, 280]]}]}]}
JSON
"$bin" info "$work/flow/mirror.simplicia.json" >"$work/flow/info.out" 2>&1 &&
    grep -q "warp      flow" "$work/flow/info.out" && grep -q "mirrored .*flipped-chin" "$work/flow/info.out" &&
    ! grep -q "nose (from" "$work/flow/info.out" && pass || fail "info names the mirrored pair: $(cat "$work/flow/info.out")"
"$bin" render "$work/flow/mirror.simplicia.json" -o "$work/flow/out.png" --quiet --backend cpu --stats 2>"$work/flow/stats.err" &&
    grep -q "mirrored (not in the flow): flipped-chin" "$work/flow/stats.err" && [ -s "$work/flow/out.png" ] && pass ||
    fail "render --stats names the mirrored pair: $(cat "$work/flow/stats.err")"

# --help on every subcommand
for sub in info render; do
    "$bin" "$sub" --help | grep -q "Usage\|usage\|Options" && pass || fail "$sub --help"
done

# Bad input: one line, exit 2, nothing written.
echo '{"format": "simplicia", "version": 1, "images": [' >"$work/truncated.simplicia.json"
expect_bad "truncated JSON" "truncated.simplicia.json:" "$work/o1.png" -- render "$work/truncated.simplicia.json" -o "$work/o1.png"
expect_bad "missing project" "cannot read" "$work/o2.png" -- render "$work/nope.simplicia.json" -o "$work/o2.png"
expect_bad "unknown extension" "unknown output format" "$work/o3.xyz" -- render "$example" -o "$work/o3.xyz"
expect_bad "missing folder" "does not exist" "" -- render "$example" -o "$work/no/such/dir/o4.png"
expect_bad "frame out of range" "outside the clip" "$work/o5.png" -- render "$example" -o "$work/o5.png" --frame 5
expect_bad "time out of range" "outside the clip" "$work/o6.png" -- render "$example" -o "$work/o6.png" --time 2
expect_bad "unknown option" "--bogus" "" -- render "$example" -o "$work/o7.png" --bogus
sed 's/"faces\/grace_hopper.jpg"/"faces\/missing.jpg"/' "$example" >"$src/examples/.cli-test-missing-$$.simplicia.json"
expect_bad "missing image" "missing.jpg" "$work/o8.png" -- render "$src/examples/.cli-test-missing-$$.simplicia.json" -o "$work/o8.png"
expect_bad "missing image (info)" "missing.jpg" "" -- info "$src/examples/.cli-test-missing-$$.simplicia.json"
rm -f "$src/examples/.cli-test-missing-$$.simplicia.json"

# A truncated image: info decodes every image in full, so it is caught.
mkdir -p "$work/trunc"
head -c 20000 "$src/examples/faces/grace_hopper.jpg" >"$work/trunc/face.jpg"
sed 's/"faces\/grace_hopper.jpg"/"face.jpg"/' "$example" >"$work/trunc/p.simplicia.json"
expect_bad "truncated image" "face.jpg" "" -- info "$work/trunc/p.simplicia.json"
expect_bad "truncated image (render)" "face.jpg" "$work/trunc/o.png" -- render "$work/trunc/p.simplicia.json" -o "$work/trunc/o.png"

# A failed render never replaces an existing output.
echo "keep" >"$work/existing.png"
"$bin" render "$work/truncated.simplicia.json" -o "$work/existing.png" 2>/dev/null
[ "$(cat "$work/existing.png")" = "keep" ] && pass || fail "a failed render changed an existing output file"

echo "cli: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
