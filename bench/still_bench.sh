#!/usr/bin/env bash
# One-off still benchmark (bench/README.md, "Stills on the CPU"): `simplicia render` of BM_Still2048's still (2048^2,
# 100 mixed features, a 2048^2 noise PNG), forward (the one-off still's grid) and inverse (the per-pixel warp FBIM)
# alternated ROUNDS times, each in a fresh process as a user runs it; the render time is the --stats line's (the
# frame alone: startup, image decoding and the PNG's encoding excluded).
# usage: bash bench/still_bench.sh [BUILD_DIR] [WORK_DIR]   (run from the repository; nothing else running)
set -euo pipefail
SRC=$(cd "$(dirname "$0")/.." && pwd)
BUILD=$(realpath "${1:-$SRC/build}")
WORK=${2:-/tmp/simplicia-still-bench}
ROUNDS=${ROUNDS:-8}
BACKEND=${BACKEND:-cpu}
rm -rf "$WORK" && mkdir -p "$WORK"
"$BUILD/bench/simplicia_bench_perf" --write-still2048 "$WORK"
cd "$WORK"
frame_ms() { # PROJECT: the --stats line's milliseconds
    "$BUILD/src/app/simplicia" render "$1" -o out.png --time 1 --backend "$BACKEND" --stats 2>&1 |
        sed -n 's/^frame t=[^:]*: .*, \([0-9.]*\) ms .*/\1/p'
}
forward=() inverse=()
for _ in $(seq "$ROUNDS"); do
    forward+=("$(frame_ms forward.simplicia.json)")
    inverse+=("$(frame_ms inverse.simplicia.json)")
done
python3 - "${forward[*]}" "${inverse[*]}" <<'PY'
import statistics, sys
f = [float(x) for x in sys.argv[1].split()]
i = [float(x) for x in sys.argv[2].split()]
print("forward (one-off still), ms:", " ".join(f"{x:.1f}" for x in f))
print("inverse (per-pixel FBIM), ms:", " ".join(f"{x:.1f}" for x in i))
mf, mi = statistics.median(f), statistics.median(i)
print(f"medians: forward {mf:.1f} ms, inverse {mi:.1f} ms, ratio {mi / mf:.2f}x")
PY
