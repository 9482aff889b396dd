#!/usr/bin/env bash
# Footage benchmark (bench/README.md, "Footage"): the bundled talking head (512x600, as many pixels as 640x480)
# looped to 304 frames, then
#  1. `simplicia landmarks` on it: tracking frames/s end to end (decode and track; its --stats line, without the
#     model's load) and the whole command's wall time;
#  2. `exaggerate --factor 3`, then `render` of the caricature to MP4 (preset medium, CRF 20, with the sound) on
#     the CPU backend and on auto;
#  3. the ffmpeg CLI's x264 alone encoding the same 304 frames (decoded from 2. to raw YUV first) at that preset
#     and CRF, with the lookahead and threads Simplicia gives x264: the render's speed against it, in ROUNDS
#     (default 3) alternated rounds of the two renders and x264, and the median of the rounds' ratios.
# usage: bash bench/footage_bench.sh [SIMPLICIA] [WORK_DIR]   (run from the repository; nothing else running)
set -euo pipefail
SRC=$(cd "$(dirname "$0")/.." && pwd)
SIMPLICIA=$(realpath "${1:-$SRC/build/src/app/simplicia}")
WORK=${2:-/tmp/simplicia-footage-bench}
rm -rf "$WORK" && mkdir -p "$WORK" && cd "$WORK"
ffmpeg -nostdin -v error -y -stream_loop 3 -i "$SRC/examples/footage/talking_hopper.mp4" -c:v libx264 -preset veryfast \
    -crf 20 -c:a aac footage.mp4
now() { date +%s.%N; }
t0=$(now)
"$SIMPLICIA" landmarks footage.mp4 -o clip.simplicia.json --stats -q 2>landmarks.txt
t1=$(now)
"$SIMPLICIA" exaggerate clip.simplicia.json --factor 3 -o caricature.simplicia.json -q
t2=$(now)
# Rounds of (render on the CPU backend, render on auto, x264 alone), alternated, so that a slow spell of the host
# falls on all three: each round's ratios, then their medians.
ROUNDS=${ROUNDS:-3}
"$SIMPLICIA" render caricature.simplicia.json -o cpu.mp4 --backend cpu -q
frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 cpu.mp4)
ffmpeg -v error -y -i cpu.mp4 -f rawvideo -pix_fmt yuv420p raw.yuv
rounds=""
for ((r = 1; r <= ROUNDS; r++)); do
    a=$(now)
    "$SIMPLICIA" render caricature.simplicia.json -o cpu.mp4 --backend cpu -q
    b=$(now)
    "$SIMPLICIA" render caricature.simplicia.json -o auto.mp4 -q
    c=$(now)
    ffmpeg -v error -y -f rawvideo -pix_fmt yuv420p -s 512x600 -r 25 -i raw.yuv -c:v libx264 -preset medium -crf 20 \
        -x264-params rc-lookahead=40:sync-lookahead=0 -threads "$(nproc)" -pix_fmt yuv420p x264.mp4
    d=$(now)
    rounds="$rounds $a $b $c $d"
done
rm -f raw.yuv
awk -v a="$t0" -v b="$t1" -v c="$t2" -v n="$frames" -v rounds="$rounds" -v track="$(cat landmarks.txt)" '
function median(v, k,    i, j, t) {
    for (i = 1; i <= k; i++) for (j = i + 1; j <= k; j++) if (v[j] < v[i]) { t = v[i]; v[i] = v[j]; v[j] = t }
    return k % 2 ? v[(k + 1) / 2] : (v[k / 2] + v[k / 2 + 1]) / 2
}
BEGIN {
    printf "frames %d\n%s\n", n, track
    printf "landmarks (whole command, model load included): %.2f s, %.1f frames/s\n", b - a, n / (b - a)
    printf "exaggerate: %.2f s\n", c - b
    k = split(rounds, t, " ") / 4
    for (r = 1; r <= k; r++) {
        cpu = t[4 * r - 2] - t[4 * r - 3]; auto = t[4 * r - 1] - t[4 * r - 2]; x = t[4 * r] - t[4 * r - 1]
        rc[r] = x / cpu; ra[r] = x / auto
        printf "round %d: render cpu %.2f s (%.1f fps), render auto %.2f s, x264 alone %.2f s (%.1f fps): cpu %.2f, auto %.2f\n", \
            r, cpu, n / cpu, auto, x, n / x, rc[r], ra[r]
    }
    printf "render / x264 speed, median of %d rounds: cpu %.2f, auto %.2f\n", k, median(rc, k), median(ra, k)
}'
