#!/usr/bin/env bash
# Video export: ffprobe on MP4 / WebM (with alpha) / GIF, and decoded MP4 frames against still renders.
# usage: bash test_video.sh SIMPLICIA SOURCE_DIR WORK_DIR
set -uo pipefail
SIMPLICIA=$1 SRC=$2 WORK=$3
source "$SRC/tests/cli/video_lib.sh"
rm -rf "$WORK" && mkdir -p "$WORK" && cd "$WORK" || exit 1
EX="$SRC/examples/hopper_animated.simplicia.json" # 3 s at 30 fps: 91 frames, 512x600

# --- MP4: whole clip, scaled to fit 256x300 (same aspect: no bars)
"$SIMPLICIA" render "$EX" -o clip.mp4 --size 256x300 -q || fail "render clip.mp4 exited $?"
expect_eq "mp4 codec" "$(probe clip.mp4 stream=codec_name)" h264
expect_eq "mp4 pix_fmt" "$(probe clip.mp4 stream=pix_fmt)" yuv420p
expect_eq "mp4 color_primaries" "$(probe clip.mp4 stream=color_primaries)" bt709
expect_eq "mp4 color_transfer" "$(probe clip.mp4 stream=color_transfer)" bt709
expect_eq "mp4 color_space" "$(probe clip.mp4 stream=color_space)" bt709
expect_eq "mp4 color_range" "$(probe clip.mp4 stream=color_range)" tv
expect_eq "mp4 width" "$(probe clip.mp4 stream=width)" 256
expect_eq "mp4 height" "$(probe clip.mp4 stream=height)" 300
expect_eq "mp4 frames" "$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 clip.mp4)" 91
expect_eq "mp4 duration" "$(probe clip.mp4 stream=duration)" 3.033333
expect_eq "mp4 r_frame_rate" "$(probe clip.mp4 stream=r_frame_rate)" 30/1
# faststart: the index (moov) comes before the media data (mdat)
head -c 4096 clip.mp4 | grep -q moov || fail "mp4: moov atom is not at the front (+faststart)"
ffprobe -v error clip.mp4 2>probe.err >/dev/null
[[ -s probe.err ]] && fail "ffprobe complains about clip.mp4: $(cat probe.err)"
# x264's settings as it wrote them into the stream (its SEI): the preset's own lookahead for a small frame, a
# bounded one and one thread per core at 1920x1080 (docs/video.md, "x264's memory")
x264opt() { grep -ao "\b$1=[0-9]*" "$2" | head -1; }
expect_eq "mp4 lookahead at 256x300" "$(x264opt rc_lookahead clip.mp4)" rc_lookahead=40
"$SIMPLICIA" render "$EX" -o big.mp4 --frames 0-1 --size 1920x1080 -q || fail "render big.mp4 exited $?"
expect_eq "mp4 lookahead at 1920x1080" "$(x264opt rc_lookahead big.mp4)" rc_lookahead=10
expect_eq "mp4 x264 threads" "$(x264opt threads big.mp4)" "threads=${SIMPLICIA_THREADS:-$(getconf _NPROCESSORS_ONLN)}"

# --- decoded MP4 frames against still renders at the same times (PSNR >= 35 dB at the default quality), at the
# canvas size (512x600). PSNR is over 8-bit RGB, so it includes the loss of 4:2:0 chroma subsampling.
"$SIMPLICIA" render "$EX" -o native.mp4 -q || fail "render native.mp4 exited $?"
W=512 H=600
for k in 0 30 45 70 90; do
    "$SIMPLICIA" render "$EX" -o "still_$k.png" --frame "$k" -q || fail "still $k exited $?"
    ffmpeg -v error -y -i "still_$k.png" -f rawvideo -pix_fmt rgb24 - >>stills.rgb
done
ffmpeg -v error -y -i native.mp4 -vf "select='eq(n\,0)+eq(n\,30)+eq(n\,45)+eq(n\,70)+eq(n\,90)',scale=in_color_matrix=bt709:in_range=tv,format=rgb24" \
    -vsync 0 -f rawvideo -pix_fmt rgb24 decoded.rgb || fail "decoding native.mp4"
python3 "$SRC/tests/cli/video_compare.py" psnr decoded.rgb stills.rgb $W $H >psnr.txt || fail "psnr: $(cat psnr.txt)"
echo "PSNR per frame (dB): $(tr '\n' ' ' <psnr.txt)"
while read -r p; do
    [[ "$p" == inf ]] && continue
    python3 -c "import sys; sys.exit(0 if float('$p') >= 35 else 1)" || fail "mp4 frame PSNR $p dB < 35"
done <psnr.txt
[[ $(wc -l <psnr.txt) -eq 5 ]] || fail "psnr: expected 5 frames, got $(wc -l <psnr.txt)"

# --- odd size: padded to even with a one-line notice
"$SIMPLICIA" render "$EX" -o odd.mp4 --frames 0-4 --size 201x151 2>odd.err >/dev/null || fail "odd.mp4 exited $?"
grep -q "padded to 202x152" odd.err || fail "no padding notice for an odd size: $(cat odd.err)"
expect_eq "odd mp4 size" "$(probe odd.mp4 stream=width)x$(probe odd.mp4 stream=height)" 202x152

# --- WebM: VP9; a transparent background keeps alpha (yuva420p, alpha_mode 1)
sed -e 's/"fps": 30,/"fps": 30, "canvas": {"width": 640, "height": 700, "background": [0, 0, 0, 0]},/' \
    -e 's/"border": "clamp"/"border": "transparent"/' \
    -e "s#faces/grace_hopper.jpg#$SRC/examples/faces/grace_hopper.jpg#" "$EX" >alpha.simplicia.json
"$SIMPLICIA" render alpha.simplicia.json -o clip.webm --frames 0-14 -q || fail "render clip.webm exited $?"
expect_eq "webm codec" "$(probe clip.webm stream=codec_name)" vp9
expect_eq "webm alpha_mode" "$(probe clip.webm stream_tags=alpha_mode)" 1
# decoded with libvpx (which reads the alpha side channel), the corners (transparent canvas) have alpha 0
ffmpeg -v error -y -c:v libvpx-vp9 -i clip.webm -frames:v 1 -f rawvideo -pix_fmt rgba webm_rgba.raw || fail "decoding clip.webm"
python3 -c "
import sys
d = open('webm_rgba.raw', 'rb').read()
alphas = d[3::4]
sys.exit(0 if len(d) == 640 * 700 * 4 and min(alphas) == 0 and max(alphas) == 255 else 1)" ||
    fail "webm: alpha did not survive (expected transparent and opaque pixels)"
expect_eq "webm color_space" "$(probe clip.webm stream=color_space)" bt709
expect_eq "webm frames" "$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 clip.webm)" 15
expect_eq "webm duration" "$(probe clip.webm format=duration)" 0.500000
"$SIMPLICIA" render "$EX" -o opaque.webm --frames 0-4 --size 128x150 -q || fail "render opaque.webm exited $?"
expect_eq "opaque webm has no alpha" "$(probe opaque.webm stream_tags=alpha_mode)" ""

# --- GIF: a palette over sampled frames, every frame present
"$SIMPLICIA" render "$EX" -o clip.gif --frames 0-19 --size 128x150 -q || fail "render clip.gif exited $?"
expect_eq "gif codec" "$(probe clip.gif stream=codec_name)" gif
expect_eq "gif frames" "$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 clip.gif)" 20
expect_eq "gif size" "$(probe clip.gif stream=width)x$(probe clip.gif stream=height)" 128x150

# --- audio: muxed (AAC in MP4), trimmed to the clip
ffmpeg -v error -y -f lavfi -i sine=frequency=440:duration=10 -ac 2 tone.wav
"$SIMPLICIA" render "$EX" -o audio.mp4 --frames 30-59 --size 128x150 --audio tone.wav -q || fail "audio.mp4 exited $?"
expect_eq "mp4 audio codec" "$(probe audio.mp4 stream=codec_name a:0)" aac
python3 -c "import sys; d=float('$(probe audio.mp4 stream=duration a:0)'); sys.exit(0 if abs(d - 1.0) < 0.05 else 1)" ||
    fail "audio not trimmed to the 1 s clip: $(probe audio.mp4 stream=duration a:0)"
"$SIMPLICIA" render "$EX" -o audio.webm --frames 0-14 --size 128x150 --audio tone.wav -q || fail "audio.webm exited $?"
expect_eq "webm audio codec" "$(probe audio.webm stream=codec_name a:0)" opus

ls -a | grep -q simplicia-tmp && fail "temporary files left behind: $(ls -a | grep simplicia-tmp)"
finish
