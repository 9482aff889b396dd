# End-to-end test of autosave and crash recovery in `simplicia edit`, under Xvfb, driven by xdotool: open a copy of
# an example, add a point (P, click), wait for the autosave (SIMPLICIA_AUTOSAVE_SECONDS=1), kill the editor with
# SIGKILL, start it again on the same project, accept the recovery prompt (Enter), save (Ctrl+S), and check that the
# saved JSON has the point. Also: a second start after the save offers nothing (the recovery file is gone).
# Then a project that was never saved: open the bare image (a new project), add a point, wait for the autosave
# (untitled.simplicia.json), SIGKILL; `simplicia edit` with no file offers it; Enter recovers the image and the
# point, unsaved (Ctrl+Q then asks instead of quitting).
# Usage: bash test_editor_recovery.sh SIMPLICIA_BIN SOURCE_DIR WORK_DIR
set -euo pipefail

source "$(dirname "$(realpath "$0")")/editor_lib.sh"

if [ "${1:-}" = "--inner" ]; then
    WORK=$SIMPLICIA_WORK
    start_editor() { # LOG [INPUT ...] (default: the project; --none: no file)
        local log=$1
        shift
        if [ "$#" -eq 0 ]; then set -- "$WORK/hopper.simplicia.json"; fi
        [ "$1" = "--none" ] && shift
        editor_start "$log" "$@"
    }
    screen() { editor_screen "$@"; } # LOG pane x y
    key() { editor_key "$1"; }
    trap 'kill -9 "$PID" 2>/dev/null || true' EXIT

    # 1. A change, the autosave, and a crash.
    start_editor "$WORK/first.log"
    read -r sx sy < <(screen "$WORK/first.log" source 400 520)
    xdotool mousemove --window "$WID" "$sx" "$sy"
    sleep 0.3
    key p
    xdotool click 1
    sleep 0.5
    for _ in $(seq 50); do
        grep -q "^autosaved " "$WORK/first.log" && break
        sleep 0.2
    done
    grep -q "^autosaved " "$WORK/first.log" || { echo "FAIL: no autosave" >&2; exit 1; }
    sleep 0.3
    kill -9 "$PID"
    wait "$PID" 2>/dev/null || true
    ls "$XDG_STATE_HOME/simplicia/recovery/"

    # 2. The next start offers the recovery; Enter accepts it; Ctrl+S saves it.
    start_editor "$WORK/second.log"
    import -window root "$WORK/recovery-prompt.png"
    key Return
    sleep 0.5
    key ctrl+s
    sleep 1
    editor_quit "after saving the recovered project"
    test -z "$(ls -A "$XDG_STATE_HOME/simplicia/recovery/")" || { echo "FAIL: the save left the recovery file" >&2; exit 1; }

    # 3. A project that was never saved: the image alone, a point, the autosave, a crash.
    start_editor "$WORK/third.log" "$WORK/faces/grace_hopper.jpg"
    read -r sx sy < <(screen "$WORK/third.log" source 300 200)
    xdotool mousemove --window "$WID" "$sx" "$sy"
    sleep 0.3
    key p
    xdotool click 1
    sleep 0.5
    for _ in $(seq 50); do
        grep -q "^autosaved .*untitled.simplicia.json" "$WORK/third.log" && break
        sleep 0.2
    done
    grep -q "^autosaved .*untitled.simplicia.json" "$WORK/third.log" || { echo "FAIL: no untitled autosave" >&2; exit 1; }
    sleep 0.3
    kill -9 "$PID"
    wait "$PID" 2>/dev/null || true
    # The next start, with no file, offers it; Enter recovers it.
    start_editor "$WORK/fourth.log" --none
    import -window root "$WORK/recovery-untitled-prompt.png"
    key Return
    sleep 0.5
    grep -q "^recovered features 1 images 1 dirty$" "$WORK/fourth.log" ||
        { echo "FAIL: the untitled project was not recovered: $(grep '^recovered' "$WORK/fourth.log")" >&2; exit 1; }
    key ctrl+q
    sleep 1
    kill -0 "$PID" 2>/dev/null || { echo "FAIL: the recovered, unsaved project quit without asking" >&2; exit 1; }
    kill -9 "$PID"
    wait "$PID" 2>/dev/null || true
    echo "recovery session done"
    exit 0
fi

editor_prepare "$1" "$2" "$3"
cp "$SRC/examples/hopper_caricature.simplicia.json" "$WORK/hopper.simplicia.json"
cp "$SRC/examples/faces/grace_hopper.jpg" "$WORK/faces/"
cp "$WORK/hopper.simplicia.json" "$WORK/original.json"
export SIMPLICIA_AUTOSAVE_SECONDS=1
editor_run_inner "$0"

python3 - "$WORK/original.json" "$WORK/hopper.simplicia.json" <<'PY'
import json, math, sys
before = json.load(open(sys.argv[1]))
after = json.load(open(sys.argv[2]))
old = {f["id"] for f in before["features"]}
new = [f for f in after["features"] if f["id"] not in old]
assert len(new) == 1 and new[0]["kind"] == "point", f"expected the recovered point, got {new}"
p = new[0]["source"]["hopper"][0]
assert math.hypot(p[0] - 400, p[1] - 520) <= 2.5, p
assert after["images"] == before["images"], ("image paths changed", after["images"])
assert [f for f in after["features"] if f["id"] in old] == before["features"]
print("recovered and saved:", new[0]["id"], p)
PY
echo "PASS"
