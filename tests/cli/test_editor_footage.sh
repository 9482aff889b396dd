# End-to-end test of footage in the editor under Xvfb, driven by xdotool, on the bundled talking-head footage (76
# frames of 512x600 at 25 fps) opened bare: `simplicia edit talking_hopper.mp4` opens it as a new project on its
# first frame. Ctrl+L (Detect face) tracks the clip in the background: its progress bar shows frames done, Cancel
# stops it and the project saved then (Ctrl+S, the browser) has no face features; Ctrl+L again tracks it to the
# end, Ctrl+S. Right x20 brings the footage to frame 20 (the source pane and the result show it); the nose tip's
# source handle is dragged there by (+8, +6) canvas pixels; Ctrl+S; Ctrl+E, Enter exports the clip. Checks the
# saved projects: the one tracked by the editor has the keyed sources, landmark keys and lost frames that
# `simplicia landmarks` writes for the clip (to 1e-6 px); after the drag the nose tip's key at frame 20 moved by
# the drag, the keys up to 5 frames away by the raised cosine (1 + cos(pi d / 6)) / 2 of it, the rest not at all,
# landmark 30 the same way, one undo step; the editor's own picture of the result at frame 20
# (--test-capture-on-save) is `simplicia render --time 0.8` of the saved project (PSNR >= 35 dB) and not its frame 0
# (the footage's frame is uploaded, not the first one held); the MP4 has the clip's 76 frames. Then Ctrl+L and
# Ctrl+Q while it tracks: a clean exit (status 0), the tracking not applied.
# Usage: bash test_editor_footage.sh SIMPLICIA_BIN SOURCE_DIR WORK_DIR
set -euo pipefail

source "$(dirname "$(realpath "$0")")/editor_lib.sh"

if [ "${1:-}" = "--inner" ]; then
    # Each tracked frame takes at least 25 ms (2 s for the clip), so that Cancel comes while it runs on any machine.
    export SIMPLICIA_TEST_TRACK_FRAME_MS=25
    editor_inner_begin "$SIMPLICIA_WORK/talking_hopper.mp4" --test-capture-on-save "$SIMPLICIA_WORK/capture.png"
    editor_wait_log "$LOG" "^opened .*talking_hopper.mp4" "the bare footage did not open" 30
    editor_wait_log "$LOG" "^footage 0 frame 0 " "the footage's first frame was not shown" 30
    save_as() { # Ctrl+S on the untitled project: the browser, the name typed over, Enter
        xdotool key --clearmodifiers ctrl+s
        editor_wait_log "$LOG" "^browser opened" "Ctrl+S on an untitled project opened no browser" 20
        sleep 0.5
        xdotool key --clearmodifiers ctrl+a
        xdotool type --delay 20 "$1"
        sleep 0.3
        xdotool key --clearmodifiers Return
    }
    # Detect face tracks the footage in the background; Cancel stops it and leaves the project as it was.
    editor_key ctrl+l
    editor_wait_log "$LOG" "^face detection started \(tracking\)" "Ctrl+L did not start tracking the footage" 20
    editor_wait_log "$LOG" "^face progress [1-9][0-9]* of 76" "the tracking showed no progress" 60
    import -window root "$WORK/editor-tracking.png"
    editor_click_widget face-cancel
    editor_wait_log "$LOG" "^face tracking cancelled at [0-9]+ of 76" "Cancel did not stop the tracking" 20
    asked_at=$(grep "^face cancel asked at" "$LOG" | awk '{ print $5 }')
    cancelled_at=$(grep "^face tracking cancelled" "$LOG" | awk '{ print $5 }')
    echo "Cancel clicked at frame $asked_at, the tracking stopped at $cancelled_at of 76"
    [ "$cancelled_at" -lt 76 ] || { echo "FAIL: the tracking ran to the end before it was cancelled" >&2; exit 1; }
    [ "$cancelled_at" -le $((asked_at + 2)) ] ||
        { echo "FAIL: the tracking went on for $((cancelled_at - asked_at)) frames after Cancel" >&2; exit 1; }
    if grep -q "^history undo [1-9]" "$LOG"; then
        echo "FAIL: the cancelled tracking changed the project" >&2
        exit 1
    fi
    save_as clip.simplicia.json
    editor_wait_log "$LOG" "^saved .*clip.simplicia.json" "the cancelled project was not saved" 20
    editor_wait_log "$LOG" "^browser closed" "the browser stayed open after the save" 20
    sleep 0.5
    cp "$WORK/clip.simplicia.json" "$WORK/cancelled.simplicia.json"
    # Tracked to the end: one undo step, saved.
    editor_key ctrl+l
    editor_wait_log "$LOG" "^face tracked 76 frames" "the tracking did not finish" 120
    grep "^face tracked" "$LOG"
    editor_wait_log "$LOG" "^history undo 1 redo 0" "the tracked face was not one undo step" 20
    editor_key ctrl+s
    editor_wait_count "^saved .*clip.simplicia.json" 2 "Ctrl+S did not save the tracked project"
    cp "$WORK/clip.simplicia.json" "$WORK/editor-tracked.simplicia.json"
    read -r x0 y0 < <(python3 -c "
import json, sys
p = json.load(open(sys.argv[1]))
f = next(f for f in p['features'] if f['id'] == 'nose-tip')
print(*f['source']['talking_hopper'][20]['points'][0])" "$WORK/clip.simplicia.json")
    editor_at_canvas source 256 300
    xdotool key --clearmodifiers --repeat 20 --delay 80 Right
    editor_wait_log "$LOG" "^time 0.800000 frame 20" "the playhead is not at frame 20 after 20 Right presses" 60
    editor_wait_log "$LOG" "^footage 0 frame 20 " "the footage was not brought to frame 20" 30
    sleep 1
    import -window root "$WORK/editor-footage.png"
    # Drag the nose tip's handle at frame 20 by (+8, +6) canvas pixels, in steps.
    editor_at_canvas source "$x0" "$y0"
    xdotool mousedown 1
    sleep 0.3
    for i in 1 2 3 4; do
        editor_at_canvas source "$(awk -v x="$x0" -v i="$i" 'BEGIN { print x + 2 * i }')" \
            "$(awk -v y="$y0" -v i="$i" 'BEGIN { print y + 1.5 * i }')"
    done
    sleep 0.3
    xdotool mouseup 1
    sleep 0.5
    editor_wait_log "$LOG" "^history undo 2 redo 0" "the drag was not one undo step" 20
    editor_key ctrl+s
    editor_wait_count "^saved .*clip.simplicia.json" 3 "Ctrl+S did not save the drag"
    xdotool key --clearmodifiers ctrl+e
    sleep 1
    xdotool key --clearmodifiers Return
    editor_wait_log "$LOG" "^export done" "the export did not finish" 120
    grep -q "^export done ok" "$LOG" || { echo "FAIL: the export failed" >&2; grep "^export" "$LOG" >&2; exit 1; }
    # Frames decoded while stepping: one each, never the clip again.
    decoded=$(grep "^footage 0 frame 20 " "$LOG" | tail -1 | awk '{ print $6 }')
    echo "footage frames decoded to reach frame 20: $decoded"
    [ "$decoded" -le 25 ] || { echo "FAIL: $decoded frames decoded for 21 shown" >&2; exit 1; }
    # The exaggeration on footage (Ctrl+], as the sliders): a target key per frame, no error shown.
    editor_key ctrl+bracketright
    editor_wait_log "$LOG" "^face exaggerated talking_hopper factor" "Ctrl+] did not exaggerate the footage" 60
    if grep -q "^error shown" "$LOG"; then
        echo "FAIL: the editor showed an error: $(grep "^error shown" "$LOG" | head -1)" >&2
        exit 1
    fi
    editor_key ctrl+z # back to the saved project, so that Quit has nothing to ask
    editor_wait_log "$LOG" "^history undo 2 redo 1" "Ctrl+Z did not undo the exaggeration" 20
    # Quitting while the footage is tracked again (the project saved) cancels and joins the tracking: a clean exit,
    # status 0, nothing applied.
    tracked_before=$(editor_count "^face tracked")
    progress_before=$(editor_count "^face progress [1-9]")
    xdotool key --clearmodifiers ctrl+l
    editor_wait_count "^face detection started" 3 "the third Ctrl+L did not start tracking"
    editor_wait_count "^face progress [1-9]" $((progress_before + 1)) "the third tracking showed no progress" 240
    editor_quit "while tracking"
    wait "$PID" || { echo "FAIL: quitting while tracking exited with status $?" >&2; exit 1; }
    [ "$(editor_count "^face tracked")" = "$tracked_before" ] ||
        { echo "FAIL: the tracking was applied after Quit" >&2; exit 1; }
    echo "PASS: quitting while tracking cancels it and exits cleanly"
    echo "footage session done"
    exit 0
fi

editor_prepare "$1" "$2" "$3" ffprobe
cp "$SRC/examples/footage/talking_hopper.mp4" "$WORK/"
"$BIN" landmarks "$WORK/talking_hopper.mp4" -o "$WORK/tracked.simplicia.json" 2>"$WORK/landmarks.err"
editor_run_inner "$0"

# The editor's tracking is `simplicia landmarks` on the same clip: every keyed source, the landmark keys and the
# lost frames, to 1e-6 px; the project saved after Cancel has no face features.
python3 - "$WORK/tracked.simplicia.json" "$WORK/editor-tracked.simplicia.json" "$WORK/cancelled.simplicia.json" <<'EOF'
import json, sys
cli, editor, cancelled = (json.load(open(f)) for f in sys.argv[1:4])

def fail(msg):
    print("FAIL: " + msg, file=sys.stderr)
    sys.exit(1)

if any("landmark_ids" in f for f in cancelled["features"]) or "landmarks" in cancelled["images"][0]:
    fail("the project saved after Cancel has face features or landmarks")
if "video" not in cancelled["images"][0]:
    fail("the bare footage's project has no video record")

worst = 0.0
def compare(a, b, what):
    global worst
    if not isinstance(a, list) or not isinstance(b, list):
        fail(f"{what} is not keyed")
    if len(a) != len(b):
        fail(f"{what}: {len(b)} keys in the editor's project, {len(a)} in simplicia landmarks'")
    for ka, kb in zip(a, b):
        if abs(ka["t"] - kb["t"]) > 1e-9 or len(ka["points"]) != len(kb["points"]):
            fail(f"{what}: key at t={kb['t']} differs from t={ka['t']}")
        for u, v in zip(ka["points"], kb["points"]):
            worst = max(worst, abs(u[0] - v[0]), abs(u[1] - v[1]))

ci, ei = cli["images"][0], editor["images"][0]
compare(ci["landmarks"], ei["landmarks"], "the image's landmarks")
if ci["video"] != ei["video"]:
    fail(f"video record {ei['video']} differs from simplicia landmarks' {ci['video']}")
if (cli.get("fps"), cli.get("duration")) != (editor.get("fps"), editor.get("duration")):
    fail("fps or duration differ")
face = [f for f in cli["features"] if "landmark_ids" in f]
mine = {f["id"]: f for f in editor["features"]}
for f in face:
    g = mine.get(f["id"])
    if g is None:
        fail(f"no feature {f['id']} in the editor's project")
    compare(f["source"]["talking_hopper"], g["source"]["talking_hopper"], f["id"])
    if f.get("landmark_ids") != g.get("landmark_ids") or f.get("target") != g.get("target"):
        fail(f"{f['id']}: landmark ids or target differ")
if sorted(f["id"] for f in cli["features"]) != sorted(mine):
    fail("the editor's project has other features than simplicia landmarks'")
print(f"{len(face)} face features, {len(ei['landmarks'])} landmark keys, lost {ei['video'].get('lost', [])}: "
      f"largest difference to simplicia landmarks {worst:.2e} px (tolerance 1e-6)")
if worst > 1e-6:
    fail(f"the editor's tracking differs from simplicia landmarks' by {worst} px")
print("PASS: Detect face on footage tracks the clip as simplicia landmarks does; Cancel leaves the project unchanged")
EOF

python3 - "$WORK/tracked.simplicia.json" "$WORK/clip.simplicia.json" <<'EOF'
import json, math, sys
before, after = (json.load(open(f)) for f in sys.argv[1:3])

def keys(p, fid):
    f = next(f for f in p["features"] if f["id"] == fid)
    return [k["points"][0] for k in f["source"]["talking_hopper"]]

def fail(msg):
    print("FAIL: " + msg, file=sys.stderr)
    sys.exit(1)

b, a = keys(before, "nose-tip"), keys(after, "nose-tip")
if len(a) != 76:
    fail(f"the nose tip has {len(a)} keys after the drag, not 76")
d = (a[20][0] - b[20][0], a[20][1] - b[20][1])
print(f"frame 20 moved by ({d[0]:.3f}, {d[1]:.3f}) px (dragged by (8, 6) canvas px)")
# The mouse lands on whole screen pixels: within 1.5 px of the drag at the editor's fitted zoom (above 1/2).
if abs(d[0] - 8) > 1.5 or abs(d[1] - 6) > 1.5:
    fail(f"frame 20 moved by {d}, expected about (8, 6)")
bl = [k["points"][30] for k in before["images"][0]["landmarks"]]
al = [k["points"][30] for k in after["images"][0]["landmarks"]]
for j in range(76):
    w = 0.5 * (1 + math.cos(math.pi * abs(j - 20) / 6)) if abs(j - 20) < 6 else 0.0
    for name, x, y in (("nose-tip", b, a), ("landmark 30", bl, al)):
        got = (y[j][0] - x[j][0], y[j][1] - x[j][1])
        if abs(got[0] - w * d[0]) > 1e-6 or abs(got[1] - w * d[1]) > 1e-6:
            fail(f"{name} at frame {j} moved by {got}, expected {w:.4f} x {d}")
others = [f["id"] for f in before["features"] if f["id"] != "nose-tip" and f != next(g for g in after["features"] if g["id"] == f["id"])]
if others:
    fail(f"features that do not hold landmark 30 changed: {others}")
print("PASS: the correction at frame 20 eases out over +-6 frames (raised cosine), landmark 30 with it")
EOF

test -s "$WORK/clip.mp4" || { echo "FAIL: no $WORK/clip.mp4" >&2; exit 1; }
frames=$(ffprobe -v error -select_streams v:0 -count_frames -show_entries stream=nb_read_frames,width,height -of csv=p=0 "$WORK/clip.mp4")
echo "exported: $frames (width,height,frames)"
[ "$frames" = "512,600,76" ] || { echo "FAIL: expected 512,600,76, got $frames" >&2; exit 1; }
echo "PASS: the editor exports the footage project's 76 frames"

# The editor's result at frame 20 is the footage's frame 20 warped, as `simplicia render` draws it.
test -s "$WORK/capture.png" || { echo "FAIL: the editor wrote no capture on save" >&2; exit 1; }
"$BIN" render "$WORK/clip.simplicia.json" -o "$WORK/render20.png" --time 0.8 --quiet
"$BIN" render "$WORK/clip.simplicia.json" -o "$WORK/render0.png" --time 0 --quiet
for f in capture render20 render0; do
    convert "$WORK/$f.png" -alpha off -depth 8 "$WORK/$f.ppm"
done
python3 - "$WORK/capture.ppm" "$WORK/render20.ppm" "$WORK/render0.ppm" <<'EOF'
import math, sys
def read_ppm(path):
    data = open(path, "rb").read()
    fields, pos = [], 0
    while len(fields) < 4:  # P6 width height maxval (convert writes no comments)
        while data[pos:pos + 1].isspace():
            pos += 1
        start = pos
        while not data[pos:pos + 1].isspace():
            pos += 1
        fields.append(data[start:pos])
    assert fields[0] == b"P6" and fields[3] == b"255", fields
    return int(fields[1]), int(fields[2]), data[pos + 1:]
def psnr(a, b):
    assert a[:2] == b[:2], f"{a[:2]} vs {b[:2]}"
    se = sum((x - y) * (x - y) for x, y in zip(a[2], b[2]))
    return float("inf") if se == 0 else 10 * math.log10(255 * 255 / (se / len(a[2])))
capture, at20, at0 = (read_ppm(p) for p in sys.argv[1:4])
p20, p0 = psnr(capture, at20), psnr(capture, at0)
print(f"capture at frame 20 vs render --time 0.8: PSNR {p20:.2f} dB (need >= 35); vs --time 0: {p0:.2f} dB")
assert p20 >= 35.0, f"PSNR {p20:.2f} dB < 35 dB"
assert p0 < p20 - 6.0, "the capture is as close to frame 0 as to frame 20"
EOF
echo "PASS: the editor shows the footage's frame at the playhead, warped as simplicia render draws it"
