#!/usr/bin/env bash
# Video export benchmark (bench/README.md, "Video export"):
#  1. end-to-end `simplicia render` of a 5 s, 30 fps, 1280x720 clip of examples/hopper_animated (151 frames),
#  2. the `ffmpeg` CLI encoding the same 151 raw 720p frames (decoded from 1.) at the same preset and CRF: once with
#     x264's own settings for the preset, once with the lookahead and threads Simplicia gives x264 (docs/video.md),
#  3. peak memory (/usr/bin/time -v) of a 1920x1080 export.
# usage: bash bench/video_bench.sh [SIMPLICIA] [WORK_DIR]   (run from the repository; -j2 machines: nothing else running)
set -euo pipefail
SRC=$(cd "$(dirname "$0")/.." && pwd)
SIMPLICIA=$(realpath "${1:-$SRC/build-video/src/app/simplicia}")
WORK=${2:-/tmp/simplicia-video-bench}
BACKEND=${BACKEND:-auto}
PRESET=medium
CRF=20 # --quality 75, the default: round(51 - 0.41 * 75)
rm -rf "$WORK" && mkdir -p "$WORK" && cd "$WORK"

# The example on a WxH canvas: the image placed (scaled to the canvas height, centred) and every target carried
# by the same similarity, 5 s long.
make_project() { # W H OUT
    python3 - "$SRC/examples/hopper_animated.simplicia.json" "$1" "$2" "$3" "$SRC/examples/faces/grace_hopper.jpg" <<'PY'
import json, sys
src, w, h, out, image = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4], sys.argv[5]
p = json.load(open(src))
s = h / 600.0
tx = (w - 512 * s) / 2
p["duration"] = 5
p["canvas"] = {"width": w, "height": h, "background": [0, 0, 0, 1]}
p["images"][0]["path"] = image
p["images"][0]["placement"] = {"scale": s, "translate": [tx, 0]}
for f in p["features"]:
    for k in f.get("target", []):
        if "points" in k:
            k["points"] = [[x * s + tx, y * s] for x, y in k["points"]]
    if "weight" in f and f["weight"].get("kind") == "exp":
        f["weight"]["mu"] *= s
p["defaults"]["weight"]["mu"] *= s
p["defaults"]["grid_spacing"] = 4
json.dump(p, open(out, "w"))
PY
}
make_project 1280 720 p720.simplicia.json
make_project 1920 1080 p1080.simplicia.json

now() { date +%s.%N; }
t0=$(now)
"$SIMPLICIA" render p720.simplicia.json -o sim720.mp4 --backend "$BACKEND" --preset $PRESET -q
t1=$(now)
frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 sim720.mp4)
ffmpeg -v error -y -i sim720.mp4 -f rawvideo -pix_fmt yuv420p raw720.yuv
t2=$(now)
ffmpeg -v error -y -f rawvideo -pix_fmt yuv420p -s 1280x720 -r 30 -i raw720.yuv -c:v libx264 -preset $PRESET -crf $CRF \
    -pix_fmt yuv420p ff720.mp4
t3=$(now)
# The lookahead Simplicia uses at 720p for this preset, and one thread per core (docs/video.md).
LOOKAHEAD=${LOOKAHEAD:-22}
ffmpeg -v error -y -f rawvideo -pix_fmt yuv420p -s 1280x720 -r 30 -i raw720.yuv -c:v libx264 -preset $PRESET -crf $CRF \
    -x264-params rc-lookahead=$LOOKAHEAD:sync-lookahead=0 -threads "$(nproc)" -pix_fmt yuv420p ff720b.mp4
t4=$(now)
rm -f raw720.yuv
/usr/bin/time -v "$SIMPLICIA" render p1080.simplicia.json -o sim1080.mp4 --frames 0-59 --backend "$BACKEND" -q 2>time1080.txt
peak=$(awk -F: '/Maximum resident set size/ {gsub(/ /, "", $2); print $2}' time1080.txt)

python3 - "$t0" "$t1" "$t2" "$t3" "$t4" "$frames" "$peak" "$LOOKAHEAD" <<'PY'
import sys
t0, t1, t2, t3, t4 = map(float, sys.argv[1:6])
frames, peak_kb, la = int(sys.argv[6]), int(sys.argv[7]), sys.argv[8]
sim, ff, ffb = t1 - t0, t3 - t2, t4 - t3
print(f"simplicia render, 1280x720, {frames} frames: {sim:.2f} s ({frames / sim:.1f} fps)")
print(f"ffmpeg -c:v libx264 -preset medium -crf 20, same {frames} raw frames: {ff:.2f} s ({frames / ff:.1f} fps)")
print(f"ffmpeg, the same with rc-lookahead={la}:sync-lookahead=0 and one thread per core: {ffb:.2f} s ({frames / ffb:.1f} fps)")
print(f"ratio (simplicia fps / ffmpeg fps): {ff / sim:.2f} against the preset's own settings, {ffb / sim:.2f} against the same settings")
print(f"peak memory, 1920x1080 export (60 frames): {peak_kb / 1024:.0f} MB")
PY
