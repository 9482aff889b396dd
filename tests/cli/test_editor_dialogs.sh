# End-to-end test of the editor's dialogs under Xvfb, driven by xdotool, on a small project (a 255x299 copy of
# Grace Hopper's portrait: odd sizes, no duration):
#  - Open a text file named .jpg with Enter in the name field: the browser stays open and says why (one error
#    line on stderr, not three); Save as into a path that cannot be written, Enter: the same. Renaming a feature to
#    a taken id with Enter: the error popup stays up until Enter is pressed again.
#  - Open with unsaved changes: Save / Discard / Cancel (Esc cancels; D discards and opens; Enter saves, then
#    opens).
#  - Save as into the parent folder (the browser's Up): saved, the image path rewritten relative to it.
#  - Export: the dialog says 255 x 299 becomes 256 x 300 (yuv420p); Enter on a project without duration asks, and
#    Enter exports the frame as a PNG still; exporting it again asks before replacing it (Esc keeps the file, Enter
#    replaces it); "A one-frame video" exports an MP4 of one 256x300 frame; Esc closes the dialog.
# Checks the saved JSON, the PNG and (ffprobe) the MP4.
# Usage: bash test_editor_dialogs.sh SIMPLICIA_BIN SOURCE_DIR WORK_DIR
set -euo pipefail

source "$(dirname "$(realpath "$0")")/editor_lib.sh"

if [ "${1:-}" = "--inner" ]; then
    editor_inner_begin "$SIMPLICIA_WORK/proj/hopper.simplicia.json"
    key() { editor_key "$1"; }
    wait_log() { editor_wait_log "$LOG" "$1" "$2" "${3:-30}"; }
    count() { editor_count "$1"; }
    wait_count() { editor_wait_count "$1" "$2" "$3"; } # PATTERN N WHAT
    click_widget() { editor_click_widget "$1"; } # NAME
    click_canvas() { editor_click_canvas "$@"; } # pane x y
    type_name() { # select the name field's text and type over it
        xdotool key --clearmodifiers ctrl+a
        xdotool type --delay 20 "$1"
        sleep 0.3
    }
    # still_up SECONDS PATTERN WHAT: PATTERN does not appear in the log for that long.
    still_up() {
        sleep "$1"
        if grep -Eq "$2" "$LOG"; then
            echo "FAIL: $3" >&2
            exit 1
        fi
    }

    # 1. Errors nobody saw: Enter in the Open and Save dialogs' name field.
    key ctrl+o
    wait_log "^browser opened" "Ctrl+O opened no browser"
    type_name bad.jpg
    xdotool key --clearmodifiers Return
    wait_log "^browser error .*bad.jpg.*cannot read image" "the browser did not say why bad.jpg does not open"
    still_up 0.6 "^browser closed" "the Open browser closed on the error"
    key Escape
    wait_log "^browser closed" "Esc did not close the browser"
    key ctrl+shift+s
    wait_count "^browser opened" 2 "Ctrl+Shift+S opened no browser"
    type_name bad.jpg/x.simplicia.json
    xdotool key --clearmodifiers Return
    wait_log "^browser error Cannot save" "the browser did not say why the project cannot be saved there"
    sleep 0.6
    [ "$(count "^browser closed")" = 1 ] || { echo "FAIL: the Save browser closed on the error" >&2; exit 1; }
    key Escape
    wait_count "^browser closed" 2 "Esc did not close the Save browser"
    # The error popup of a command run by Enter in a field (rename "nose" to the taken "mouth") stays up.
    click_canvas source 131 106
    wait_log "^selection nose$" "clicking the nose's handle did not select it"
    click_widget feature-id
    type_name mouth
    xdotool key --clearmodifiers Return
    wait_log "^error shown Rename: " "renaming to a taken id showed no error"
    still_up 0.6 "^error dismissed" "the error popup closed by the Enter that raised it"
    import -window root "$WORK/error-popup.png"
    key Return
    wait_log "^error dismissed" "Enter did not dismiss the error popup"

    # 5. Opening with unsaved changes asks: Esc cancels, D discards, Enter saves first.
    key p
    click_canvas source 200 250
    wait_log "^history undo [1-9]" "the point was not added"
    open_other() {
        key ctrl+o
        type_name "$1"
        xdotool key --clearmodifiers Return
    }
    open_other other.simplicia.json
    wait_log "^prompt unsaved open" "opening with unsaved changes did not ask"
    key Escape
    still_up 0.5 "^opened .*other" "Esc on the prompt opened the other project"
    open_other other.simplicia.json
    wait_count "^prompt unsaved open" 2 "the second open did not ask"
    key d
    wait_log "^opened .*/proj/other.simplicia.json" "Discard did not open the other project"
    open_other hopper.simplicia.json
    wait_count "^opened .*/proj/hopper.simplicia.json" 2 "a project without changes did not open at once"
    [ "$(count "^prompt unsaved")" = 2 ] || { echo "FAIL: opening without changes asked" >&2; exit 1; }
    key p
    click_canvas source 180 240
    wait_count "^history undo 1" 2 "the second point was not added"
    open_other other.simplicia.json
    wait_count "^prompt unsaved open" 3 "the third open did not ask"
    key Return
    wait_log "^saved .*/proj/hopper.simplicia.json rewritten 0" "Save on the prompt did not save"
    wait_count "^opened .*/proj/other.simplicia.json" 2 "Save on the prompt did not go on to open"
    cp "$WORK/proj/hopper.simplicia.json" "$WORK/prompt-saved.json"

    # 2. Save as into the parent folder: the image path is rewritten for it.
    key ctrl+shift+s
    wait_count "^browser opened" 6 "Ctrl+Shift+S opened no browser"
    click_widget browser-up
    type_name up.simplicia.json
    xdotool key --clearmodifiers Return
    wait_log "^saved $WORK/up.simplicia.json rewritten 1" "saving into the parent folder was refused"

    # 6. Export: the even-size notice, the question for a project without duration, replacing, Esc.
    key ctrl+e
    wait_log "^export dialog opened video $WORK/up.mp4" "Ctrl+E opened no export dialog"
    wait_log "^export notice even 255x299 256x300" "the dialog did not say that 255x299 is encoded as 256x300"
    key Return
    wait_log "^export question no-duration" "exporting a project without duration did not ask"
    sleep 0.5
    import -window root "$WORK/export-question.png"
    key Return
    wait_log "^export started still $WORK/up-frame0000.png" "Enter on the question did not export a still"
    wait_count "^export done ok" 1 "the still export did not finish"
    inode=$(stat -c %i "$WORK/up-frame0000.png") # a replaced file is a new one (written aside, then renamed)
    key Return
    wait_log "^export question replace $WORK/up-frame0000.png" "exporting over the PNG did not ask"
    key Escape
    sleep 0.5
    [ "$(count "^export started")" = 1 ] || { echo "FAIL: Esc on the replace question exported" >&2; exit 1; }
    key Return
    wait_count "^export question replace" 2 "the second export over the PNG did not ask"
    key Return
    wait_count "^export done ok" 2 "Replace did not export"
    [ "$(stat -c %i "$WORK/up-frame0000.png")" != "$inode" ] || { echo "FAIL: the PNG was not replaced" >&2; exit 1; }
    key Escape
    wait_log "^export dialog closed" "Esc did not close the export dialog"
    key ctrl+e
    wait_count "^export dialog opened video" 2 "the second Ctrl+E opened no dialog"
    key Return
    wait_count "^export question no-duration" 2 "the video export did not ask again"
    click_widget export-one-frame-video
    wait_log "^export started video $WORK/up.mp4" "A one-frame video did not export"
    wait_count "^export done ok" 3 "the one-frame video did not finish"
    key Escape
    wait_count "^export dialog closed" 2 "Esc did not close the dialog after the video"
    editor_quit "after the exports"
    echo "dialogs session done"
    exit 0
fi

editor_prepare "$1" "$2" "$3" ffprobe convert
mkdir -p "$WORK/proj/faces"
convert "$SRC/examples/faces/grace_hopper.jpg" -resize '255x299!' "$WORK/proj/faces/hopper_small.png"
echo "not an image" >"$WORK/proj/bad.jpg"
# The caricature example at half size on the 255x299 image.
python3 - "$SRC/examples/hopper_caricature.simplicia.json" "$WORK/proj/hopper.simplicia.json" <<'PY'
import json, sys
p = json.load(open(sys.argv[1]))
p["images"][0]["path"] = "faces/hopper_small.png"
half = lambda pts: [[round(x * 0.5, 3), round(y * 0.5, 3)] for x, y in pts]
for f in p["features"]:
    f["source"] = {k: half(v) for k, v in f["source"].items()}
    for k in f.get("target", []):
        k["points"] = half(k["points"])
    if "weight" in f:
        f["weight"]["mu"] = f["weight"]["mu"] * 0.5
p["defaults"]["weight"]["mu"] = p["defaults"]["weight"]["mu"] * 0.5
json.dump(p, open(sys.argv[2], "w"), indent=1)
PY
cp "$WORK/proj/hopper.simplicia.json" "$WORK/proj/other.simplicia.json"
editor_run_inner "$0"

python3 - "$WORK" <<'PY'
import json, sys
work = sys.argv[1]
saved = json.load(open(f"{work}/prompt-saved.json"))
assert len(saved["features"]) == 13, f"Save on the prompt wrote {len(saved['features'])} features, expected 12 + 1 point"
up = json.load(open(f"{work}/up.simplicia.json"))
assert up["images"][0]["path"] == "proj/faces/hopper_small.png", up["images"][0]
other = json.load(open(f"{work}/proj/other.simplicia.json"))
assert len(other["features"]) == 12, "the discarded point reached other.simplicia.json"
print("prompt: Save wrote the point, Discard kept nothing; Save as into the parent: path", up["images"][0]["path"])
PY
errors=$(grep -c "bad.jpg.*cannot read image" "$WORK/editor.err" || true)
[ "$errors" = 1 ] || { echo "FAIL: the bad.jpg error went to stderr $errors times, expected once" >&2; exit 1; }
"$BIN" render "$WORK/up.simplicia.json" -o "$WORK/up-render.png" --quiet # the rewritten path resolves
[ "$(identify -format %wx%h "$WORK/up-frame0000.png")" = 255x299 ] || { echo "FAIL: the still is not 255x299" >&2; exit 1; }
read -r w h frames < <(ffprobe -v error -select_streams v:0 -count_frames \
    -show_entries stream=width,height,nb_read_frames -of csv=p=0 "$WORK/up.mp4" | tr , ' ')
echo "one-frame video: ${w}x${h}, $frames frame(s)"
[ "$w" = 256 ] && [ "$h" = 300 ] && [ "$frames" = 1 ] || { echo "FAIL: expected one 256x300 frame" >&2; exit 1; }
echo "test_editor_dialogs: passed"
