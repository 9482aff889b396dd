#!/usr/bin/env bash
# The first README command: install, build, and render the bundled examples into out/: each animated example to
# MP4 (H.264), each still (duration 0) to PNG.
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
echo "demo: rendered into $(pwd)/out/"
