#!/usr/bin/env bash
# PNG sequences: numbered by global frame index; two --frames shards equal the unsplit render; STMap output.
# usage: bash test_video_sequence.sh SIMPLICIA SOURCE_DIR WORK_DIR
set -uo pipefail
SIMPLICIA=$1 SRC=$2 WORK=$3
source "$SRC/tests/cli/video_lib.sh"
rm -rf "$WORK" && mkdir -p "$WORK"/{full,shards,uv} && cd "$WORK" || exit 1
EX="$SRC/examples/hopper_animated.simplicia.json" # 91 frames

"$SIMPLICIA" render "$EX" -o full/frame_%04d.png --frames 40-51 --size 128x150 -q || fail "full render exited $?"
"$SIMPLICIA" render "$EX" -o shards/frame_%04d.png --frames 40-45 --size 128x150 -q || fail "shard 1 exited $?"
"$SIMPLICIA" render "$EX" -o shards/frame_%04d.png --frames 46-51 --size 128x150 -q || fail "shard 2 exited $?"
expect_eq "frames written" "$(ls full | tr '\n' ' ')" "$(printf 'frame_%04d.png ' $(seq 40 51))"
for f in full/*.png; do
    cmp -s "$f" "shards/$(basename "$f")" || fail "shard frame $(basename "$f") differs from the unsplit render"
done
expect_eq "shards hold the same files" "$(ls shards | tr '\n' ' ')" "$(ls full | tr '\n' ' ')"

# --- STMap: uv_%04d.exr per frame, 32-bit float RGBA at the canvas size; an anchored corner maps to itself
"$SIMPLICIA" render "$EX" -o seq_%d.png --frames 45-46 --stmap uv/uv_%04d.exr -q || fail "stmap render exited $?"
expect_eq "stmap files" "$(ls uv | tr '\n' ' ')" "uv_0045.exr uv_0046.exr "
expect_eq "sequence without padding" "$(ls seq_*.png | tr '\n' ' ')" "seq_45.png seq_46.png "
expect_eq "stmap pix_fmt" "$(probe uv/uv_0045.exr stream=pix_fmt)" gbrapf32le
expect_eq "stmap size" "$(probe uv/uv_0045.exr stream=width)x$(probe uv/uv_0045.exr stream=height)" 512x600
ffmpeg -v error -y -i uv/uv_0045.exr -f rawvideo -pix_fmt gbrapf32le uv.raw || fail "decoding the stmap"
python3 - <<'PY' || fail "stmap values"
import struct, sys
w, h = 512, 600
d = open("uv.raw", "rb").read()
plane = w * h * 4
def at(p, x, y):  # planes: G, B, R, A
    return struct.unpack_from("<f", d, p * plane + (y * w + x) * 4)[0]
bad = 0
# Pixel (2, 598), near the bottom-left corner: nearly still (anchors), u ~ (x+0.5)/w, v ~ 1 - (y+0.5)/h (bottom-up).
u, v, a = at(2, 2, 598), at(0, 2, 598), at(3, 2, 598)
print(f"stmap at (2, 598): u={u:.5f} v={v:.5f} a={a}")
if abs(u - 2.5 / w) > 2.0 / w or abs(v - (1 - 598.5 / h)) > 2.0 / h or a != 1.0:
    bad += 1
# the nose moved down: a pixel below it shows a source point above it (larger v, bottom-up)
u2, v2 = at(2, 266, 280), at(0, 266, 280)
print(f"stmap at (266, 280): u={u2:.5f} v={v2:.5f} (rest v={1 - 280.5 / h:.5f})")
if not v2 > 1 - 280.5 / h:
    bad += 1
sys.exit(bad)
PY

# --- a sequence that is cancelled keeps its finished frames (checked in test_video_cancel.sh); a bad pattern fails
"$SIMPLICIA" render "$EX" -o "bad_%s.png" -q 2>bad.err
expect_eq "bad pattern exit" "$?" 2
finish
