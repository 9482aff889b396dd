# End-to-end test of `simplicia edit` in a real window under Xvfb, driven by real input (xdotool):
# open an example, add a line pair by two clicks (its target starts where the warp shows its source), save, drag
# its target, undo, redo, save (Ctrl+S), quit (Ctrl+Q).
# Asserts the saved JSON, and that the editor's own capture of the result (1:1, overlays off, written on save by
# --test-capture-on-save) matches `simplicia render` of the saved project at PSNR >= 35 dB.
# Usage: bash test_editor.sh SIMPLICIA_BIN SOURCE_DIR WORK_DIR
set -euo pipefail

source "$(dirname "$(realpath "$0")")/editor_lib.sh"
editor_prepare "$1" "$2" "$3" convert
cp "$SRC/examples/hopper_caricature.simplicia.json" "$WORK/hopper.simplicia.json"
cp "$SRC/examples/faces/grace_hopper.jpg" "$WORK/faces/"
cp "$WORK/hopper.simplicia.json" "$WORK/original.json"

editor_run_inner "$SRC/tests/cli/editor_session.sh"

# The saved project gained one line feature, placed where we clicked, whose target was dragged away.
python3 - "$WORK/original.json" "$WORK/hopper.simplicia.json" "$WORK/undone.json" "$WORK/placed.json" <<'EOF'
import json, math, sys
before = json.load(open(sys.argv[1]))
after = json.load(open(sys.argv[2]))
undone = json.load(open(sys.argv[3]))
old_ids = {f["id"] for f in before["features"]}
new = [f for f in after["features"] if f["id"] not in old_ids]
assert len(after["features"]) == len(before["features"]) + 1, f"expected one new feature, got {len(after['features']) - len(before['features'])}"
assert len(new) == 1, new
f = new[0]
assert f["kind"] == "line", f
src = f["source"]["hopper"]
tgt = f["target"][0]["points"]
def near(a, b, tol):
    return math.hypot(a[0] - b[0], a[1] - b[1]) <= tol
# Clicked at canvas (90, 140) and (150, 130); screen pixels are whole, so allow the pixel size at the fitted zoom.
assert near(src[0], (90, 140), 2.5) and near(src[1], (150, 130), 2.5), src
# Saved after Ctrl+Z: the line is there (the click that placed it is another step) with the target it started
# with (saved right after the clicks): where the caricature's warp shows its source, not the source itself, which
# would pin the face back where the photo has it.
placed = json.load(open(sys.argv[4]))["features"][-1]
u = [g for g in undone["features"] if g["id"] == f["id"]]
assert len(u) == 1 and u[0] == placed, f"after undo: {u}, placed: {placed}"
start = placed["target"][0]["points"]
assert not near(start[0], src[0], 1.0), f"the target {start[0]} starts at the source {src[0]}, not at the warp"
assert near(tgt[0], start[0], 1e-9), (tgt, start)
moved = (tgt[1][0] - start[1][0], tgt[1][1] - start[1][1])
assert near(moved, (30, 25), 4.0), f"the target moved by {moved}, expected about (30, 25)"
# Everything else is as it was.
assert [g for g in after["features"] if g["id"] in old_ids] == before["features"]
print("saved JSON ok: new line", f["id"], "source", src, "target", tgt)
EOF

# The in-app capture of the result matches `simplicia render` of the saved project.
test -s "$WORK/capture.png" || { echo "FAIL: the editor wrote no capture on save" >&2; exit 1; }
"$BIN" render "$WORK/hopper.simplicia.json" -o "$WORK/render.png" --quiet
convert "$WORK/capture.png" -alpha off -depth 8 "$WORK/capture.ppm"
convert "$WORK/render.png" -alpha off -depth 8 "$WORK/render.ppm"
python3 - "$WORK/capture.ppm" "$WORK/render.ppm" <<'EOF'
import math, sys
def read_ppm(path):
    data = open(path, "rb").read()
    fields, pos = [], 0
    while len(fields) < 4:  # P6 width height maxval, separated by whitespace (no comments from convert)
        while data[pos:pos + 1].isspace():
            pos += 1
        start = pos
        while not data[pos:pos + 1].isspace():
            pos += 1
        fields.append(data[start:pos])
    assert fields[0] == b"P6" and fields[3] == b"255", fields
    return int(fields[1]), int(fields[2]), data[pos + 1:]
wa, ha, a = read_ppm(sys.argv[1])
wb, hb, b = read_ppm(sys.argv[2])
assert (wa, ha) == (wb, hb), f"capture {wa}x{ha} vs render {wb}x{hb}"
se = sum((x - y) * (x - y) for x, y in zip(a, b))
psnr = float("inf") if se == 0 else 10 * math.log10(255 * 255 / (se / len(a)))
print(f"capture vs render: {wa}x{ha}, PSNR {psnr:.2f} dB (need >= 35)")
assert psnr >= 35.0, f"PSNR {psnr:.2f} dB < 35 dB"
EOF
test -s "$WORK/shot.png" || { echo "FAIL: no screenshot" >&2; exit 1; }
echo "PASS: editor session (screenshot: $WORK/shot.png)"
