#!/usr/bin/env bash
# End-to-end: footage in, a caricatured clip with its sound out (docs/faces.md "Footage", docs/video.md "Footage in
# a project"). On the bundled talking-head footage (examples/footage/talking_hopper.mp4, made by
# scripts/make_footage.sh from Grace Hopper's portrait, with noise and H.264 recompression): `landmarks` tracks it
# against the known motion, `exaggerate` and `render` turn it into a caricature with the clip's frames and sound.
# On still footage the tracked landmarks hold within a quarter pixel RMS. Needs dlib's model (libdlib-data) and
# the ffmpeg CLI: FAILS without them.
# Usage: test_footage.sh SIMPLICIA SOURCE_DIR WORK_DIR
set -u
bin=$1
src=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
source "$src/tests/cli/video_lib.sh"
clip="$src/examples/footage/talking_hopper.mp4"
truth="$src/examples/footage/talking_hopper_truth.simplicia.json"
cd "$work" || exit 1

# 1. Track the footage: a project keyed on every frame, and the raw points.
"$bin" landmarks "$clip" -o clip.simplicia.json --points-csv points.csv -q --stats 2>stats.txt
expect_eq "landmarks exit" "$?" 0
grep -q "76 frames tracked" stats.txt && echo "ok: $(cat stats.txt)" || fail "stats: $(cat stats.txt)"
python3 - "$truth" <<'PY' || fail "the project or the CSV is not what landmarks promises"
import csv, json, sys
p = json.load(open("clip.simplicia.json"))
img = p["images"][0]
assert img["video"] == {"fps": 25, "frames": 76, "width": 512, "height": 600}, img["video"]
assert p["fps"] == 25 and abs(p["duration"] - 3.0) < 1e-9, (p["fps"], p["duration"])
assert len(img["landmarks"]) == 76 and all(len(k["points"]) == 68 for k in img["landmarks"])
keyed = [f for f in p["features"] if f.get("landmark_ids")]
assert keyed and all(len(f["source"][img["id"]]) == 76 for f in keyed)
assert all(f["target"] == [{"t": 0, "from": img["id"]}] for f in keyed)
rows = list(csv.reader(open("points.csv")))
assert rows[0] == ["frame", "point", "x", "y"], rows[0]
assert len(rows) == 1 + 76 * 68, len(rows)
assert [int(r[0]) for r in rows[1::68]] == list(range(76)) and [int(r[1]) for r in rows[1:69]] == list(range(68))
print("ok: project keyed on 76 frames, CSV of 76 x 68 points")
PY
# Against the truth: the footage's own targets at the features' landmark ids, which the warp carries each landmark
# to (within the blend's error). The truth starts from dlib's landmarks on the still portrait, which on this face
# are several pixels off its jaw (the tracker's fits sit on it: docs/faces.md), so what is measured is the motion:
# each point's displacement from frame 0 against the truth's, RMS over every vertex and frame. Bound 3 px
# (1.95 measured): the shape predictor's answer on this face moves with its box by a pixel or two as the head turns.
rms=$(python3 - "$truth" <<'PY'
import csv, json, math, sys
truth = json.load(open(sys.argv[1]))
pts = {}
for r in list(csv.reader(open("points.csv")))[1:]:
    pts[(int(r[0]), int(r[1]))] = (float(r[2]), float(r[3]))
se, n = 0.0, 0
for f in truth["features"]:
    ids = f.get("landmark_ids") or []
    if not ids or any(i >= 68 for i in ids):
        continue
    first = f["target"][0]["points"]
    for k, key in enumerate(f["target"]):
        for j, (i, (x, y)) in enumerate(zip(ids, key["points"])):
            px, py = pts[(k, i)]
            qx, qy = pts[(0, i)]
            se += ((px - qx) - (x - first[j][0])) ** 2 + ((py - qy) - (y - first[j][1])) ** 2
            n += 1
print(f"{math.sqrt(se / n):.3f}")
PY
)
awk -v r="$rms" 'BEGIN { exit !(r != "" && r + 0 > 0 && r + 0 <= 3) }' &&
    echo "ok: tracked motion within $rms px RMS of the true motion" ||
    fail "tracked motion is $rms px RMS from the true motion (bound 3)"

# 2. Caricature it and render it: the clip's 76 frames at 25 fps, with its 3.04 s of sound.
"$bin" exaggerate clip.simplicia.json --factor 3 -o caricature.simplicia.json -q
expect_eq "exaggerate exit" "$?" 0
"$bin" render caricature.simplicia.json -o caricature.mp4 -q --backend cpu
expect_eq "render exit" "$?" 0
expect_eq "frames" "$(probe caricature.mp4 stream=nb_frames)" 76
expect_eq "rate" "$(probe caricature.mp4 stream=r_frame_rate)" "25/1"
expect_eq "size" "$(probe caricature.mp4 stream=width)x$(probe caricature.mp4 stream=height)" "512x600"
expect_eq "sound" "$(probe caricature.mp4 stream=codec_name a:0)" aac
audio=$(probe caricature.mp4 stream=duration a:0)
awk -v d="$audio" 'BEGIN { exit !(d != "" && d + 0 >= 3.0 && d + 0 <= 3.08) }' && echo "ok: sound lasts $audio s" ||
    fail "sound lasts $audio s, expected the clip's 3.04 s (within an AAC frame)"
# The caricature moves the face and leaves the border: frame 40's face region differs from the footage's, its
# corner does not (PSNR of 8-bit crops, ImageMagick).
ffmpeg -nostdin -v error -i caricature.mp4 -vf "select=eq(n\,40)" -fps_mode passthrough -frames:v 1 car40.png
ffmpeg -nostdin -v error -i "$clip" -vf "select=eq(n\,40)" -fps_mode passthrough -frames:v 1 in40.png
crop_psnr() { # GEOMETRY
    convert car40.png -crop "$1" +repage a.png && convert in40.png -crop "$1" +repage b.png &&
        compare -metric PSNR a.png b.png null: 2>&1 | awk '{print $1}'
}
face=$(crop_psnr 120x120+196+220)
corner=$(crop_psnr 60x60+0+0)
awk -v f="$face" 'BEGIN { exit !(f != "" && f + 0 < 25) }' && echo "ok: the face is caricatured ($face dB against the footage)" ||
    fail "the face region is $face dB from the footage: not caricatured"
awk -v c="$corner" 'BEGIN { exit !(c == "inf" || (c != "" && c + 0 > 30)) }' && echo "ok: the corner is kept ($corner dB)" ||
    fail "the corner is $corner dB from the footage (expected > 30)"

# 3. Still footage, 40 frames with fresh noise of strength 6 on each, H.264 at CRF 23: every landmark holds within
# a quarter pixel RMS about its own mean. Eileen Collins's portrait (her face cropped and scaled to about 180 px;
# 0.12 px measured) and the bundled footage's first frame, Grace Hopper's face at about 190 px with glasses, the
# harder face (0.21 px measured).
ffmpeg -nostdin -v error -loop 1 -i "$src/examples/faces/eileen_collins.jpg" \
    -vf "crop=256:256:120:20,scale=512:512,noise=alls=6:allf=t,format=yuv420p" \
    -frames:v 40 -r 25 -c:v libx264 -preset veryfast -crf 23 still_collins.mp4
ffmpeg -nostdin -v error -i "$clip" -frames:v 1 hopper0.png
ffmpeg -nostdin -v error -loop 1 -i hopper0.png -vf "noise=alls=6:allf=t,format=yuv420p" \
    -frames:v 40 -r 25 -c:v libx264 -preset veryfast -crf 23 still_hopper.mp4
for face in collins hopper; do
    "$bin" landmarks "still_$face.mp4" -o "still_$face.simplicia.json" --points-csv "still_$face.csv" -q
    expect_eq "landmarks on still footage ($face)" "$?" 0
    jitter=$(python3 - "still_$face.csv" <<'PY'
import csv, math, sys
pts = {}
for r in list(csv.reader(open(sys.argv[1])))[1:]:
    pts.setdefault(int(r[1]), []).append((float(r[2]), float(r[3])))
se, n = 0.0, 0
for track in pts.values():
    mx = sum(p[0] for p in track) / len(track)
    my = sum(p[1] for p in track) / len(track)
    se += sum((p[0] - mx) ** 2 + (p[1] - my) ** 2 for p in track)
    n += len(track)
print(f"{math.sqrt(se / n):.3f}")
PY
    )
    awk -v j="$jitter" 'BEGIN { exit !(j != "" && j + 0 <= 0.25) }' && echo "ok: still footage ($face) jitter $jitter px RMS" ||
        fail "still footage ($face) jitter $jitter px RMS (bound 0.25)"
done

# 4. A project on the footage reports it in `info`.
"$bin" info clip.simplicia.json >info.txt
expect_eq "info exit" "$?" 0
grep -q "footage: 76 frames at 25 fps, landmarks tracked" info.txt && echo "ok: info names the footage" ||
    fail "info: $(cat info.txt)"
finish
