#!/usr/bin/env bash
# End-to-end tests of `simplicia landmarks`, `exaggerate` and `morph` (docs/faces.md). They need dlib's model
# (Debian libdlib-data, installed by scripts/setup.sh) and FAIL, not skip, without it.
# Usage: test_faces.sh SIMPLICIA SOURCE_DIR WORK_DIR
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
hopper="$src/examples/faces/grace_hopper.jpg"
collins="$src/examples/faces/eileen_collins.jpg"

# psnr A B: ImageMagick's PSNR in dB ("inf" for identical images is printed as a large number).
psnr() {
    local v
    v=$(compare -metric PSNR "$1" "$2" null: 2>&1 | awk '{print $1}')
    case "$v" in inf) echo 999 ;; *) echo "$v" ;; esac
}
# at_least VALUE MIN: VALUE >= MIN as decimals.
at_least() { awk -v v="$1" -v m="$2" 'BEGIN { exit !(v + 0 >= m + 0) }'; }

model=${SIMPLICIA_DLIB_MODEL:-/usr/share/dlib/shape_predictor_68_face_landmarks.dat}
if [ ! -f "$model" ]; then
    fail "the dlib model $model is missing: install libdlib-data (bash scripts/setup.sh)"
fi

# landmarks: a project that loads, with 68 landmarks, groups and landmark ids; the picture is unchanged.
if "$bin" landmarks "$hopper" -o "$work/hopper.simplicia.json" >"$work/lm.out" 2>"$work/lm.err"; then
    grep -qF "$work/hopper.simplicia.json" "$work/lm.out" && pass || fail "landmarks: path not printed"
    if python3 - "$work/hopper.simplicia.json" <<'PY'; then pass; else fail "landmarks: project content"; fi
import json, sys
p = json.load(open(sys.argv[1]))
img = p["images"][0]
assert len(img["landmarks"]) == 68, len(img["landmarks"])
groups = {f.get("group") for f in p["features"]}
for g in ["eyes", "brows", "nose", "mouth", "jaw", "cheeks", "forehead", "anchors"]:
    assert g in groups, g
for f in p["features"]:
    if f["group"] == "anchors":
        assert "target" not in f and "landmark_ids" not in f, f["id"]
    else:
        assert len(f["landmark_ids"]) == len(f["source"][img["id"]]), f["id"]
        assert f["target"] == [{"t": 0, "from": img["id"]}] or f["target"][0]["from"] == img["id"], f["id"]
kinds = {f["kind"] for f in p["features"]}
assert kinds == {"point", "line", "triangle"}, kinds
PY
    "$bin" info "$work/hopper.simplicia.json" >"$work/info.txt" 2>&1 && grep -q "folds     0 of" "$work/info.txt" \
        && pass || fail "landmarks: info: $(cat "$work/info.txt")"
    "$bin" render "$work/hopper.simplicia.json" -o "$work/hopper_still.png" --backend cpu -q \
        && at_least "$(psnr "$work/hopper_still.png" "$hopper")" 40 && pass \
        || fail "landmarks: the project does not render the photo unchanged (PSNR $(psnr "$work/hopper_still.png" "$hopper") dB)"
else
    fail "landmarks exited non-zero: $(cat "$work/lm.err")"
fi

# a missing model: exit 2, one line naming the package, no project written
SIMPLICIA_DLIB_MODEL=/nonexistent/model.dat "$bin" landmarks "$hopper" -o "$work/none.json" >"$work/out" 2>"$work/err"
rc=$?
if [ "$rc" -eq 2 ] && [ "$(wc -l <"$work/err")" -eq 1 ] && grep -q "libdlib-data" "$work/err" && [ ! -e "$work/none.json" ]; then
    pass
else
    fail "missing model: exit $rc, stderr: $(cat "$work/err")"
fi
# bad input: a face that is not there, an image that does not exist
"$bin" landmarks "$hopper" --face 3 -o "$work/none.json" >/dev/null 2>"$work/err"
[ $? -eq 2 ] && [ "$(wc -l <"$work/err")" -eq 1 ] && grep -q -- "--face 3" "$work/err" && pass || fail "--face 3: $(cat "$work/err")"
"$bin" landmarks "$work/missing.jpg" -o "$work/none.json" >/dev/null 2>"$work/err"
[ $? -eq 2 ] && [ "$(wc -l <"$work/err")" -eq 1 ] && pass || fail "missing image: $(cat "$work/err")"

# exaggerate: K = 5 from the mean renders with no fold; --at keys it on the timeline; bad regions are refused
if "$bin" exaggerate "$work/hopper.simplicia.json" --factor 5 -o "$work/k5.simplicia.json" -q; then
    "$bin" render "$work/k5.simplicia.json" -o "$work/k5.png" --backend cpu --stats -q 2>"$work/k5.stats"
    grep -q " 0 folded" "$work/k5.stats" && pass || fail "exaggerate 5: folds: $(cat "$work/k5.stats")"
else
    fail "exaggerate --factor 5 failed"
fi
if "$bin" exaggerate "$work/hopper.simplicia.json" --factor 3 --region eyes=4 --at 2 -o "$work/grow.simplicia.json" -q; then
    "$bin" info "$work/grow.simplicia.json" | grep -q "2 s at 30 fps: 61 frames" && pass || fail "exaggerate --at: duration"
    python3 -c "
import json,sys
p=json.load(open('$work/grow.simplicia.json'))
f=[f for f in p['features'] if f['id']=='nose-tip'][0]
assert [k['t'] for k in f['target']]==[0,2], f['target']
assert f['target'][0]['from']=='grace_hopper'
" && pass || fail "exaggerate --at: keys"
else
    fail "exaggerate --at failed"
fi
"$bin" exaggerate "$work/hopper.simplicia.json" --region ears=2 -o "$work/none.json" >/dev/null 2>"$work/err"
[ $? -eq 2 ] && grep -q "ears" "$work/err" && [ ! -e "$work/none.json" ] && pass || fail "bad region: $(cat "$work/err")"

# landmarks --factor: a caricature project in one command, the same as landmarks then exaggerate (file equality:
# the same computation, so the same numbers); a bad region is refused before anything is written.
if "$bin" landmarks "$hopper" --factor 4 --region nose=5 -o "$work/one-step.simplicia.json" -q &&
    "$bin" exaggerate "$work/hopper.simplicia.json" --factor 4 --region nose=5 -o "$work/two-step.simplicia.json" -q; then
    cmp -s "$work/one-step.simplicia.json" "$work/two-step.simplicia.json" && pass ||
        fail "landmarks --factor 4 --region nose=5 differs from landmarks then exaggerate"
else
    fail "landmarks --factor failed"
fi
"$bin" landmarks "$hopper" --region ears=2 -o "$work/none2.json" >/dev/null 2>"$work/err"
[ $? -eq 2 ] && grep -q "ears" "$work/err" && [ ! -e "$work/none2.json" ] && pass || fail "landmarks bad region: $(cat "$work/err")"

# morph: the first frame is the first photo; the last is the second photo as placed on the canvas.
# an output folder that does not exist is refused like `render` refuses it
"$bin" morph "$hopper" "$collins" -o "$work/nowhere/frame_%02d.png" --duration 1 -q >/dev/null 2>"$work/err"
[ $? -eq 2 ] && [ "$(wc -l <"$work/err")" -eq 1 ] && pass || fail "morph into a missing folder: $(cat "$work/err")"
mkdir -p "$work/morph"
if "$bin" morph "$hopper" "$collins" -o "$work/morph/frame_%02d.png" --duration 1 --fps 12 \
    --save "$work/morph.simplicia.json" -q 2>"$work/morph.err"; then
    [ "$(ls "$work/morph" | wc -l)" -eq 13 ] && pass || fail "morph: $(ls "$work/morph" | wc -l) frames, expected 13"
    p0=$(psnr "$work/morph/frame_00.png" "$hopper")
    at_least "$p0" 40 && pass || fail "morph: first frame vs the first photo: PSNR $p0 dB < 40"
    # The second photo alone, placed as the morph placed it, with no features: the reference for the last frame.
    python3 - "$work/morph.simplicia.json" "$work/placed_b.simplicia.json" <<'PY'
import json, sys
p = json.load(open(sys.argv[1]))
b = p["images"][1]
ref = {"format": "simplicia", "version": 1, "canvas": p["canvas"], "images": [b], "features": [], "defaults": p["defaults"]}
json.dump(ref, open(sys.argv[2], "w"))
PY
    "$bin" render "$work/placed_b.simplicia.json" -o "$work/placed_b.png" --backend cpu -q
    p1=$(psnr "$work/morph/frame_12.png" "$work/placed_b.png")
    at_least "$p1" 40 && pass || fail "morph: last frame vs the second photo as placed: PSNR $p1 dB < 40"
    # The saved project renders the same frames as the morph did.
    "$bin" render "$work/morph.simplicia.json" -o "$work/mid.png" --frame 6 -q
    at_least "$(psnr "$work/mid.png" "$work/morph/frame_06.png")" 45 && pass || fail "morph: saved project differs"
else
    fail "morph failed: $(cat "$work/morph.err")"
fi
# and as a clip: first and last frames of the MP4 against the stills (H.264 loss: 30 dB)
if "$bin" morph "$hopper" "$collins" -o "$work/morph.mp4" --duration 1 --fps 12 -q 2>"$work/mp4.err"; then
    mkdir -p "$work/mp4"
    ffmpeg -loglevel error -y -i "$work/morph.mp4" "$work/mp4/%02d.png"
    n=$(ls "$work/mp4" | wc -l)
    [ "$n" -eq 13 ] && pass || fail "morph.mp4: $n frames, expected 13"
    q0=$(psnr "$work/mp4/01.png" "$hopper")
    q1=$(psnr "$work/mp4/13.png" "$work/placed_b.png")
    at_least "$q0" 30 && at_least "$q1" 30 && pass || fail "morph.mp4: first $q0 dB, last $q1 dB (< 30)"
else
    fail "morph to mp4 failed: $(cat "$work/mp4.err")"
fi
"$bin" morph "$hopper" -o "$work/none.mp4" >/dev/null 2>"$work/err"
[ $? -eq 2 ] && [ ! -e "$work/none.mp4" ] && pass || fail "morph with one image: $(cat "$work/err")"

echo "test_faces: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
