#!/usr/bin/env bash
# A three-image chain (A -> B -> C) is one project: it renders, and its first and last frames equal the first and
# last images warped to their own geometry (identity warps, so the images themselves).
# usage: bash test_video_chain.sh SIMPLICIA SOURCE_DIR WORK_DIR
set -uo pipefail
SIMPLICIA=$1 SRC=$2 WORK=$3
source "$SRC/tests/cli/video_lib.sh"
rm -rf "$WORK" && mkdir -p "$WORK/chain" && cd "$WORK" || exit 1

ffmpeg -v error -y -f lavfi -i testsrc2=size=96x96 -frames:v 1 a.png
ffmpeg -v error -y -f lavfi -i mandelbrot=size=128x128 -frames:v 1 b.png
ffmpeg -v error -y -f lavfi -i smptebars=size=96x96 -frames:v 1 c.png
cat >chain.simplicia.json <<'JSON'
{
  "format": "simplicia", "version": 1, "fps": 10, "duration": 2,
  "canvas": {"width": 96, "height": 96, "background": [0, 0, 0, 1]},
  "images": [
    {"id": "a", "path": "a.png"},
    {"id": "b", "path": "b.png", "placement": {"scale": 0.75, "rotate": 3, "translate": [2, -1]}},
    {"id": "c", "path": "c.png"}
  ],
  "defaults": {"weight": {"kind": "exp", "mu": 20}, "grid_spacing": 4},
  "features": [
    {"id": "eye", "kind": "point", "source": {"a": [[30, 35]], "b": [[50, 40]], "c": [[34, 30]]},
     "target": [{"t": 0, "from": "a"}, {"t": 1, "from": "b", "interp": "smooth"}, {"t": 2, "from": "c", "interp": "smooth"}]},
    {"id": "mouth", "kind": "line", "source": {"a": [[30, 70], [66, 70]], "b": [[40, 90], [90, 85]], "c": [[28, 64], [70, 68]]},
     "target": [{"t": 0, "from": "a"}, {"t": 1, "from": "b", "motion": "rigid"}, {"t": 2, "from": "c", "motion": "rigid"}]},
    {"id": "cheek", "kind": "triangle",
     "source": {"a": [[60, 30], [80, 40], [65, 55]], "b": [[80, 30], [110, 45], [90, 70]], "c": [[62, 28], [84, 38], [66, 56]]},
     "target": [{"t": 0, "from": "a"}, {"t": 1, "from": "b", "motion": "rigid"}, {"t": 2, "from": "c", "interp": "ease"}]}
  ],
  "blend": [{"t": 0, "weights": {"a": 1}}, {"t": 1, "weights": {"b": 1}}, {"t": 2, "weights": {"c": 1}}]
}
JSON
"$SIMPLICIA" render chain.simplicia.json -o chain/f_%02d.png -q || fail "chain render exited $?"
expect_eq "chain frames" "$(ls chain | wc -l)" 21
"$SIMPLICIA" render chain.simplicia.json -o chain.mp4 -q || fail "chain mp4 exited $?"
expect_eq "chain mp4 frames" "$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 chain.mp4)" 21

raw() { ffmpeg -v error -y -i "$1" -f rawvideo -pix_fmt rgb24 "$2"; }
raw chain/f_00.png first.rgb
raw chain/f_20.png last.rgb
raw a.png a.rgb
raw c.png c.rgb
d0=$(python3 "$SRC/tests/cli/video_compare.py" maxdiff first.rgb a.rgb)
d1=$(python3 "$SRC/tests/cli/video_compare.py" maxdiff last.rgb c.rgb)
echo "max difference (0-255): first frame vs A $d0, last frame vs C $d1"
((d0 <= 1)) || fail "the first frame is not image A (max difference $d0 > 1/255)"
((d1 <= 1)) || fail "the last frame is not image C (max difference $d1 > 1/255)"
# the middle frame is B's layer alone (blend weight 1) on its own geometry: not A, not C
raw chain/f_10.png mid.rgb
dm=$(python3 "$SRC/tests/cli/video_compare.py" maxdiff mid.rgb a.rgb)
((dm > 32)) || fail "the middle frame looks like A (max difference $dm)"
finish
