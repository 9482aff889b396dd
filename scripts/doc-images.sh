#!/usr/bin/env bash
# Renders the pictures of docs/tutorial.md and docs/faces.md with Simplicia itself (needs a build and
# libdlib-data): bash scripts/doc-images.sh [build/src/app/simplicia]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=$(realpath "${1:-build/src/app/simplicia}")
out=$(pwd)/docs/images
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp examples/faces/grace_hopper.jpg tests/data/einstein_solvay1927.png "$work/"
size=(--size 220x258 --quiet --backend cpu)
(
    cd "$work"
    "$bin" landmarks grace_hopper.jpg --id hopper -o hopper.simplicia.json -q
    for k in 0 1 3; do
        "$bin" exaggerate hopper.simplicia.json --factor $k -o k$k.simplicia.json
        "$bin" render k$k.simplicia.json -o "$out/faces_k$k.png" "${size[@]}"
    done
    # Forward against flow at high K on a small face (docs/faces.md): 180x220, shown at twice its size.
    for mapping in forward flow; do
        for k in 4 8; do
            "$bin" landmarks einstein_solvay1927.png -o e.simplicia.json --factor $k --mapping $mapping -q
            "$bin" render e.simplicia.json -o "$out/faces_einstein_${mapping}_k$k.png" --size 360x440 --quiet --backend cpu
        done
    done
)
cd examples
"$bin" render hopper_exaggerated.simplicia.json -o "$out/faces_caricature.png" --time 2.5 "${size[@]}"
"$bin" render chain_hopper_collins_mona.simplicia.json -o "$out/faces_chain_36.png" --frame 36 "${size[@]}"
"$bin" render chain_hopper_collins_mona.simplicia.json -o "$out/faces_chain_72.png" --frame 72 "${size[@]}"
for t in 0.8 1.7 2.5; do
    "$bin" render twirl.simplicia.json -o "$out/twirl_${t/./_}.png" --time $t "${size[@]}"
done
echo "doc-images: wrote $out"
