#!/usr/bin/env bash
# Makes the bundled test footage examples/footage/talking_hopper.mp4 with Simplicia itself: Grace Hopper's portrait
# animated as a talking head (scripts/make_footage.py), rendered, then given film-like noise, recompressed as
# H.264 at CRF 26 and given a sound track (a 220 Hz tone whose loudness follows the mouth). Needs dlib's model
# (libdlib-data) for the landmarks.
# usage: scripts/make_footage.sh [SIMPLICIA]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-./build/src/app/simplicia}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin" landmarks examples/faces/grace_hopper.jpg -o "$work/hopper.simplicia.json" -q
python3 scripts/make_footage.py "$work/hopper.simplicia.json" "$work/talking.simplicia.json"
"$bin" render "$work/talking.simplicia.json" -o "$work/raw.mp4" --quality 100 --preset veryfast -q
ffmpeg -nostdin -v error -y -i "$work/raw.mp4" \
    -f lavfi -i "sine=frequency=220:duration=3.04,volume='0.2+0.8*max(0,sin(2*PI*2.5*t))':eval=frame" \
    -map 0:v -map 1:a -vf "noise=alls=6:allf=t" -c:v libx264 -preset medium -crf 26 -pix_fmt yuv420p \
    -c:a aac -b:a 96k -shortest -movflags +faststart examples/footage/talking_hopper.mp4
cp "$work/talking.simplicia.json" examples/footage/talking_hopper_truth.simplicia.json
sed -i 's#"path": "[^"]*grace_hopper.jpg"#"path": "../faces/grace_hopper.jpg"#' \
    examples/footage/talking_hopper_truth.simplicia.json
echo "examples/footage/talking_hopper.mp4"
