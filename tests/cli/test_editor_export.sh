# End-to-end test of the editor's export dialog under Xvfb, driven by xdotool: open a copy of
# examples/hopper_animated, Ctrl+E (export video; the default is PROJECT.mp4 at the project's size, fps and
# quality 75), Enter (export); the editor runs the export library call (src/export/export.h) on a worker thread,
# the same call as `simplicia render`. Checks the MP4 with ffprobe (91 frames, 30 fps), that the dialog showed
# progress, and that the file is byte for byte (cmp) the one `simplicia render` writes for the same project, its
# decoded frames too (framemd5). Then End (the last frame, 3 s, where the warp is at its strongest) and
# Ctrl+Shift+C (copy the frame): the X clipboard offers image/png (xclip reads it while the editor runs), and that
# PNG equals `simplicia render --time 3` of the project: the renderer `render` takes, with its defaults.
# Usage: bash test_editor_export.sh SIMPLICIA_BIN SOURCE_DIR WORK_DIR
set -euo pipefail

source "$(dirname "$(realpath "$0")")/editor_lib.sh"

if [ "${1:-}" = "--inner" ]; then
    editor_inner_begin "$SIMPLICIA_WORK/hopper.simplicia.json"
    xdotool key --clearmodifiers ctrl+e
    sleep 1
    xdotool key --clearmodifiers Return
    sleep 2
    import -window root "$WORK/export-dialog.png"
    for _ in $(seq 1200); do
        grep -q "^export done" "$LOG" && break
        sleep 0.25
    done
    grep "^export done" "$LOG" || { echo "FAIL: the export did not finish" >&2; cat "$WORK/editor.err" >&2; exit 1; }
    grep -q "^export done ok" "$LOG" || { echo "FAIL: the export failed" >&2; exit 1; }
    # The dialog showed the export's progress while it ran.
    grep -Eq "^export progress [1-9][0-9]*/91$" "$LOG" || { echo "FAIL: no progress was shown" >&2; grep "^export" "$LOG" >&2; exit 1; }
    # Copy the last frame (End moves the playhead there) to the clipboard; read it back with xclip.
    xdotool key --clearmodifiers End
    sleep 0.5
    xdotool key --clearmodifiers ctrl+shift+c
    for _ in $(seq 100); do
        grep -q "^clipboard frame" "$LOG" && break
        sleep 0.1
    done
    grep -q "^clipboard frame 3.000000 " "$LOG" ||
        { echo "FAIL: Ctrl+Shift+C copied no frame at 3 s: $(grep "^clipboard" "$LOG")" >&2; cat "$WORK/editor.err" >&2; exit 1; }
    timeout 10 xclip -selection clipboard -t TARGETS -o >"$WORK/targets.txt"
    grep -qx "image/png" "$WORK/targets.txt" || { echo "FAIL: the clipboard offers $(cat "$WORK/targets.txt")" >&2; exit 1; }
    timeout 10 xclip -selection clipboard -t image/png -o >"$WORK/clipboard.png"
    # The editor stayed responsive: it still draws and quits on Ctrl+Q (nothing unsaved).
    editor_quit "after the export"
    echo "export session done"
    exit 0
fi

editor_prepare "$1" "$2" "$3" ffprobe ffmpeg xclip
cp "$SRC/examples/hopper_animated.simplicia.json" "$WORK/hopper.simplicia.json"
cp "$SRC/examples/faces/grace_hopper.jpg" "$WORK/faces/"
editor_run_inner "$0"

test -s "$WORK/hopper.mp4" || { echo "FAIL: no $WORK/hopper.mp4" >&2; exit 1; }
frames=$(ffprobe -v error -select_streams v:0 -count_frames -show_entries stream=nb_read_frames -of csv=p=0 "$WORK/hopper.mp4")
rate=$(ffprobe -v error -select_streams v:0 -show_entries stream=r_frame_rate -of csv=p=0 "$WORK/hopper.mp4")
echo "exported: $frames frames at $rate"
[ "$frames" = 91 ] || { echo "FAIL: expected 91 frames, got $frames" >&2; exit 1; }
[ "$rate" = "30/1" ] || { echo "FAIL: expected 30 fps, got $rate" >&2; exit 1; }
"$BIN" render "$WORK/hopper.simplicia.json" -o "$WORK/reference.mp4" --quiet
if ! cmp "$WORK/hopper.mp4" "$WORK/reference.mp4"; then
    echo "FAIL: the exported file differs from simplicia render's" >&2
    exit 1
fi
echo "PASS: the editor's export is byte for byte simplicia render's"
ffmpeg -v error -i "$WORK/hopper.mp4" -f framemd5 "$WORK/export.md5"
ffmpeg -v error -i "$WORK/reference.mp4" -f framemd5 "$WORK/reference.md5"
if ! diff <(grep -v '^#' "$WORK/export.md5") <(grep -v '^#' "$WORK/reference.md5") >/dev/null; then
    echo "FAIL: the exported frames differ from simplicia render's" >&2
    exit 1
fi
echo "PASS: the editor's export equals simplicia render frame for frame"

# The clipboard's PNG is the still `simplicia render` draws at 3 s: the same renderer with the same defaults.
"$BIN" render "$WORK/hopper.simplicia.json" -o "$WORK/still0.png" --time 3 --quiet
identify "$WORK/clipboard.png" >/dev/null || { echo "FAIL: the clipboard did not hold a PNG" >&2; exit 1; }
diff_pixels=$(compare -metric AE "$WORK/clipboard.png" "$WORK/still0.png" null: 2>&1 || true)
echo "clipboard vs render --time 3: $diff_pixels differing pixels"
[ "$diff_pixels" = 0 ] || { echo "FAIL: the clipboard's frame differs from simplicia render's still" >&2; exit 1; }
echo "PASS: the clipboard holds the frame simplicia render draws"
