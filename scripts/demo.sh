#!/usr/bin/env bash
# The first README command: install, build, and render the bundled examples into out/: each animated example to
# MP4 (H.264), each still (duration 0) to PNG, and the footage example caricatured to MP4 with its sound.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
mkdir -p out
for project in examples/*.simplicia.json; do
    name=$(basename "$project" .simplicia.json)
    if grep -Eq '"duration"[[:space:]]*:[[:space:]]*0(\.0*)?[[:space:]]*[,}]' "$project" ||
        ! grep -q '"duration"' "$project"; then
        ./build/src/app/simplicia render "$project" -o "out/$name.png" --stats
    else
        ./build/src/app/simplicia render "$project" -o "out/$name.mp4"
    fi
done
# The footage example: a talking head (made by scripts/make_footage.sh) tracked, caricatured and rendered with its
# sound.
bin=./build/src/app/simplicia
"$bin" landmarks examples/footage/talking_hopper.mp4 -o out/talking_hopper.simplicia.json --stats
"$bin" exaggerate out/talking_hopper.simplicia.json --factor 3 -o out/talking_hopper_caricature.simplicia.json
"$bin" render out/talking_hopper_caricature.simplicia.json -o out/talking_hopper_caricature.mp4
echo "demo: rendered into $(pwd)/out/"
