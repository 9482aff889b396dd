# End-to-end test of the editor's timeline under Xvfb, driven by xdotool: open a copy of examples/hopper_animated,
# step to frame 15 (Right x15, t = 0.5 s), drag the anchor-left target in the result pane (auto-key adds its key at
# 0.5 s), drag the mouth's key from 1.5 s to 2 s on the timeline, click the nose's key at 1.5 s and delete it (Del),
# click the mouth's key at 2 s, copy it (Ctrl+C) and paste it at the playhead (Ctrl+V, 0.5 s), play for a second (Enter, Enter) and check that the playhead followed the wall clock, take a screenshot of the
# timeline at work, save, quit; check the saved JSON.
# Usage: bash test_editor_timeline.sh SIMPLICIA_BIN SOURCE_DIR WORK_DIR
set -euo pipefail

source "$(dirname "$(realpath "$0")")/editor_lib.sh"

if [ "${1:-}" = "--inner" ]; then
    editor_inner_begin "$SIMPLICIA_WORK/hopper.simplicia.json"
    screen() { editor_screen "$LOG" "$@"; } # pane x y
    moveto() { # pane x y
        read -r sx sy < <(screen "$1" "$2" "$3")
        xdotool mousemove --window "$WID" "$sx" "$sy"
        sleep 0.2
    }
    key() {
        xdotool key --clearmodifiers "$1"
        sleep 0.3
    }

    # 1. Scrub by the keyboard to frame 15.
    moveto result 300 400
    for _ in $(seq 15); do
        xdotool key --clearmodifiers Right
        sleep 0.1
    done
    # Each step warps a new frame: a slow build (the sanitizers) takes seconds to work through the queued keys.
    editor_wait_log "$LOG" "^time 0.500000 frame 15" "the playhead is not at frame 15 after 15 Right presses" 120
    # 2. Drag the anchor's target: auto-key adds a key at 0.5 s.
    moveto result 40 250
    xdotool mousedown 1
    sleep 0.3
    for i in 1 2 3 4 5 6; do
        moveto result "$((40 + 5 * i))" "$(awk -v i="$i" 'BEGIN { print 250 + 20 * i / 6 }')"
    done
    sleep 0.3
    xdotool mouseup 1
    sleep 0.5
    # 3. Drag the mouth's key at 1.5 s to 2 s on the timeline; select the nose's key at 1.5 s and delete it (Del).
    keypos() { # row t
        grep "^timeline " "$LOG" | tail -1 | awk -v r="$1" -v t="$2" \
            '{ printf "%d %d\n", $2 + t / $4 * $3 + 0.5, $5 + (r + 0.5) * $6 + 0.5 }'
    }
    read -r kx ky < <(keypos 1 1.5)
    xdotool mousemove --window "$WID" "$kx" "$ky"
    sleep 0.3
    xdotool mousedown 1
    sleep 0.3
    for i in 1 2 3 4 5; do
        read -r kx ky < <(keypos 1 "$(awk -v i="$i" 'BEGIN { print 1.5 + 0.1 * i }')")
        xdotool mousemove --window "$WID" "$kx" "$ky"
        sleep 0.15
    done
    sleep 0.3
    xdotool mouseup 1
    sleep 0.5
    read -r kx ky < <(keypos 0 1.5)
    xdotool mousemove --window "$WID" "$kx" "$ky"
    sleep 0.3
    xdotool click 1
    sleep 0.4
    key Delete
    # Copy the mouth's key at 2 s; paste it at the playhead (0.5 s).
    read -r kx ky < <(keypos 1 2.0)
    xdotool mousemove --window "$WID" "$kx" "$ky"
    sleep 0.3
    xdotool click 1
    sleep 0.4
    key ctrl+c
    key ctrl+v
    import -window root "$WORK/pasted.png"
    # 4. Play for about a second.
    key Return
    sleep 1
    key Return
    sleep 0.5
    key o # onion skin on for the screenshot
    sleep 0.5
    import -window root "$WORK/timeline.png"
    key ctrl+s
    sleep 1
    editor_quit "after saving"
    echo "timeline session done"
    exit 0
fi

editor_prepare "$1" "$2" "$3"
cp "$SRC/examples/hopper_animated.simplicia.json" "$WORK/hopper.simplicia.json"
cp "$SRC/examples/faces/grace_hopper.jpg" "$WORK/faces/"
cp "$WORK/hopper.simplicia.json" "$WORK/original.json"
editor_run_inner "$0"

python3 - "$WORK/original.json" "$WORK/hopper.simplicia.json" "$WORK/editor.log" <<'PY'
import json, math, sys
before = json.load(open(sys.argv[1]))
after = json.load(open(sys.argv[2]))
f = next(g for g in after["features"] if g["id"] == "anchor-left")
assert len(f.get("target", [])) == 1, f"auto-key should have given the anchor one key: {f}"
key = f["target"][0]
assert abs(key["t"] - 0.5) < 1e-9, key
p = key["points"][0]
assert math.hypot(p[0] - 70, p[1] - 270) <= 4.0, f"the key holds {p}, expected about (70, 270)"
times = lambda feats, i: [k["t"] for k in next(g for g in feats if g["id"] == i)["target"]]
assert times(after["features"], "mouth") == [0, 0.5, 2, 3], ("the mouth key was not dragged to 2 s and pasted at 0.5 s", times(after["features"], "mouth"))
assert times(after["features"], "nose") == [0, 3], ("the nose key at 1.5 s was not deleted", times(after["features"], "nose"))
b_mouth = next(g for g in before["features"] if g["id"] == "mouth")["target"]
a_mouth = next(g for g in after["features"] if g["id"] == "mouth")["target"]
strip = lambda keys: [{k: v for k, v in key.items() if k != "t"} for key in keys]
assert strip(a_mouth[1:2]) == strip(a_mouth[2:3]), ("the pasted key differs from the copied one", a_mouth[1], a_mouth[2])
assert strip(a_mouth[:1] + a_mouth[2:]) == strip(b_mouth), "a key drag changes only the time"
same = lambda feats: [g for g in feats if g["id"] not in ("anchor-left", "mouth", "nose")]
assert same(after["features"]) == same(before["features"])
# Playback: frames advanced by the wall clock, about 30 per second, from frame 15.
playing = [l.split() for l in open(sys.argv[3]) if l.startswith("time ") and l.rstrip().endswith("playing")]
assert playing, "no frame was shown while playing"
last = int(playing[-1][3])
assert 15 + 20 <= last <= 15 + 60, f"after about a second of play the playhead is at frame {last}"
print("auto-key ok:", key, "; played to frame", last, "with", len(playing), "frames shown")
PY
echo "PASS"
