# The shared harness of the editor's end-to-end tests (test_editor*.sh), sourced by them: the outer part prepares a
# work folder and runs the script again inside xvfb-run; the inner part starts the editor with --test-log and
# drives it with xdotool. Every failure prints one FAIL line and exits 1.

# editor_prepare BIN SRC WORK TOOL...: checks that this simplicia has the editor and that the tools are there,
# makes a fresh WORK with faces/, config/ and state/, and exports BIN, SRC, WORK (absolute), XDG_CONFIG_HOME,
# XDG_STATE_HOME and SIMPLICIA_BIN / SIMPLICIA_WORK / SIMPLICIA_SOURCE for the inner part.
editor_prepare() {
    BIN=$(realpath "$1")
    SRC=$(realpath "$2")
    WORK=$3
    shift 3
    if ! "$BIN" --help 2>&1 | grep -q "edit"; then
        echo "FAIL: this simplicia was built without the editor (CI builds it: GLFW, Dear ImGui, the GL renderer)" >&2
        exit 1
    fi
    for tool in xvfb-run xdotool import python3 "$@"; do
        if ! command -v "$tool" >/dev/null; then
            echo "FAIL: $tool is missing (scripts/setup.sh installs it)" >&2
            exit 1
        fi
    done
    rm -rf "$WORK"
    mkdir -p "$WORK/faces" "$WORK/config" "$WORK/state"
    WORK=$(realpath "$WORK")
    export XDG_CONFIG_HOME="$WORK/config" XDG_STATE_HOME="$WORK/state"
    export SIMPLICIA_BIN="$BIN" SIMPLICIA_WORK="$WORK" SIMPLICIA_SOURCE="$SRC"
}

# editor_run_inner SCRIPT: runs SCRIPT --inner under a 1600x1000 Xvfb.
editor_run_inner() {
    xvfb-run -a -s "-screen 0 1600x1000x24" bash "$(realpath "$1")" --inner
}

# editor_start LOG ARG...: starts `simplicia edit ARG... --width 1600 --height 1000 --test-log` with its stdout in
# LOG (stderr appended to $WORK/editor.err), waits for its window and its first view log, focuses it. Sets PID
# and WID.
editor_start() {
    local log=$1
    shift
    "$SIMPLICIA_BIN" edit "$@" --width 1600 --height 1000 --test-log >"$log" 2>>"$SIMPLICIA_WORK/editor.err" &
    PID=$!
    WID=$(timeout 30 xdotool search --sync --onlyvisible --name "Simplicia" | head -1)
    editor_wait_log "$log" "^view source" "the editor logged no view" 20
    sleep 1
    xdotool windowfocus --sync "$WID" 2>/dev/null || true
}

# editor_wait_log LOG PATTERN WHAT [SECONDS=60]: waits for a line matching PATTERN (grep -E) in LOG.
editor_wait_log() {
    local log=$1 pattern=$2 what=$3 seconds=${4:-60}
    local i
    for ((i = 0; i < seconds * 4; ++i)); do
        grep -Eq "$pattern" "$log" && return 0
        sleep 0.25
    done
    echo "FAIL: $what (no '$pattern' in the log)" >&2
    tail -5 "$SIMPLICIA_WORK/editor.err" >&2 || true
    exit 1
}

# editor_screen LOG PANE X Y: window coordinates of canvas point (X, Y) in pane source|result, from the last view
# line of LOG ("view PANE RECT_X RECT_Y OFFSET_X OFFSET_Y ZOOM": screen = rect + (canvas - offset) * zoom).
editor_screen() {
    grep "^view $2 " "$1" | tail -1 | awk -v x="$3" -v y="$4" \
        '{ printf "%d %d\n", $3 + (x - $5) * $7 + 0.5, $4 + (y - $6) * $7 + 0.5 }'
}

# editor_key KEY: one key press (xdotool syntax), then a short wait for the editor to draw.
editor_key() {
    xdotool key --clearmodifiers "$1"
    sleep 0.5
}

# editor_quit WHAT: Ctrl+Q, then waits up to 10 s for the editor ($PID) to exit.
editor_quit() {
    xdotool key --clearmodifiers ctrl+q
    local i
    for ((i = 0; i < 50; ++i)); do
        kill -0 "$PID" 2>/dev/null || return 0
        sleep 0.2
    done
    echo "FAIL: the editor did not quit ($1)" >&2
    exit 1
}

# editor_inner_begin ARG...: the inner part's start: WORK and LOG ($WORK/editor.log) set, the editor started on
# ARG... (editor_start), and killed when the script exits.
editor_inner_begin() {
    WORK=$SIMPLICIA_WORK
    LOG=$WORK/editor.log
    editor_start "$LOG" "$@"
    trap 'kill -9 "$PID" 2>/dev/null || true' EXIT
}

# editor_count PATTERN: how many lines of $LOG match PATTERN (grep -E).
editor_count() {
    grep -Ec "$1" "$LOG" || true
}

# editor_wait_count PATTERN N WHAT [TRIES=120]: waits (TRIES x 0.25 s) until $LOG has N lines matching PATTERN.
editor_wait_count() {
    local tries=${4:-120}
    for _ in $(seq "$tries"); do
        [ "$(editor_count "$1")" -ge "$2" ] && return 0
        sleep 0.25
    done
    echo "FAIL: $3 ($(editor_count "$1") lines matching '$1', expected $2)" >&2
    exit 1
}

# editor_at_canvas PANE X Y: moves the mouse onto canvas point (X, Y) of pane source|result (the last view line of
# $LOG). editor_click_canvas PANE X Y: and clicks there.
editor_at_canvas() {
    local sx sy
    read -r sx sy < <(editor_screen "$LOG" "$1" "$2" "$3")
    xdotool mousemove --window "$WID" "$sx" "$sy"
    sleep 0.3
}
editor_click_canvas() {
    editor_at_canvas "$@"
    xdotool click 1
    sleep 0.4
}

# editor_at_widget NAME: moves the mouse onto the widget's last "widget NAME X Y" line of $LOG.
# editor_click_widget NAME: and clicks it.
editor_at_widget() {
    local x y
    read -r x y < <(grep -E "^widget $1 " "$LOG" | tail -1 | awk '{ print $3, $4 }')
    [ -n "$x" ] || { echo "FAIL: widget $1 was not logged" >&2; exit 1; }
    xdotool mousemove --window "$WID" "$x" "$y"
    sleep 0.3
}
editor_click_widget() {
    editor_at_widget "$1"
    xdotool click 1
    sleep 0.4
}
