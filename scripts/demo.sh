#!/usr/bin/env bash
# The first README command: install, build, and render the bundled examples into out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
mkdir -p out
for project in examples/*.simplicia.json; do
    name=$(basename "$project" .simplicia.json)
    ./build/src/app/simplicia render "$project" -o "out/$name.png" --stats
done
echo "demo: rendered into $(pwd)/out/"
