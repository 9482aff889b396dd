# The interactive part of test_editor.sh, run inside xvfb-run. Environment: SIMPLICIA_BIN, SIMPLICIA_WORK,
# SIMPLICIA_SOURCE (editor_prepare in editor_lib.sh sets them).
set -euo pipefail
source "$SIMPLICIA_SOURCE/tests/cli/editor_lib.sh"
WORK=$SIMPLICIA_WORK
LOG=$WORK/editor.log

# The window, and the panes' view transforms from --test-log.
editor_start "$LOG" "$WORK/hopper.simplicia.json" --test-capture-on-save "$WORK/capture.png"
cleanup() {
    if kill -0 "$PID" 2>/dev/null; then
        kill "$PID" 2>/dev/null || true
    fi
}
trap cleanup EXIT

# screen POINT: window coordinates of canvas point (x, y) in pane source|result.
screen() { editor_screen "$LOG" "$@"; }
move() { # pane x y
    read -r sx sy < <(screen "$1" "$2" "$3")
    xdotool mousemove --window "$WID" "$sx" "$sy"
    sleep 0.3
}
click() { # pane x y
    move "$@"
    xdotool click 1
    sleep 0.4
}
key() {
    xdotool key --clearmodifiers "$1"
    sleep 0.5
}

# 1. The line tool (L), then two clicks on the source image.
move source 300 560
key l
click source 90 140
click source 150 130
# 2. Save, to read where the new line's target starts (where the caricature's warp shows its source), then drag
#    its second target vertex in the result pane by (30, 25) canvas pixels, in steps.
key ctrl+s
sleep 0.5
cp "$WORK/hopper.simplicia.json" "$WORK/placed.json"
read -r tx ty < <(python3 -c "
import json
f = json.load(open('$WORK/placed.json'))['features'][-1]
print(*f['target'][0]['points'][1])")
move result "$tx" "$ty"
xdotool mousedown 1
sleep 0.3
for i in 1 2 3 4 5 6; do
    read -r sx sy < <(screen result "$(awk -v x="$tx" -v i="$i" 'BEGIN { print x + 5 * i }')" \
        "$(awk -v y="$ty" -v i="$i" 'BEGIN { print y + 25 * i / 6 }')")
    xdotool mousemove --window "$WID" "$sx" "$sy"
    sleep 0.15
done
sleep 0.3
xdotool mouseup 1
sleep 0.5
# 3. Undo the drag and save (the test checks that file), redo it and save again, take the screenshot, quit.
key ctrl+z
key ctrl+s
sleep 0.5
cp "$WORK/hopper.simplicia.json" "$WORK/undone.json"
key ctrl+shift+z
key ctrl+s
sleep 1
import -window root "$WORK/shot.png"
# 4. Unsaved changes keep the window open: add a point, Ctrl+Q asks (the editor stays), Esc cancels the prompt;
#    undoing the point is the saved state again, so Ctrl+Q quits.
key p
click source 400 520
key ctrl+q
sleep 1
kill -0 "$PID" 2>/dev/null || { echo "FAIL: the editor quit with unsaved changes" >&2; exit 1; }
key Escape
key ctrl+z
key ctrl+q
for _ in $(seq 50); do
    kill -0 "$PID" 2>/dev/null || break
    sleep 0.2
done
if kill -0 "$PID" 2>/dev/null; then
    echo "FAIL: the editor did not quit on Ctrl+Q" >&2
    exit 1
fi
wait "$PID" || { echo "FAIL: the editor exited with status $?" >&2; cat "$WORK/editor.err" >&2; exit 1; }
echo "editor session done"
