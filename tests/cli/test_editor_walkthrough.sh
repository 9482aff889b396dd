# End-to-end test of a newcomer's walk through `simplicia edit` under Xvfb, driven by xdotool, on half-size photos
# (Grace Hopper 256x300, Eileen Collins 256x256) and 1 s clips at 10 fps, so that it stays cheap:
#  1. A photo as a new project (its image named after the file). The usual first mistake, Ctrl+] before there is a
#     face: the error popup says what to do and stays until Enter. Ctrl+L finds the face; a duration of 1 s and
#     10 fps typed into the timeline; End, Ctrl+] four times (exaggeration 3, keyed at 1 s); a hand-placed line;
#     Ctrl+O with unsaved changes asks (Esc: stay); Ctrl+S asks for a name (walk); Ctrl+E, Enter: the MP4.
#  2. A morph: Ctrl+O the first photo, File > Add image the second, 1 s at 10 fps, Ctrl+L (both faces, keyed from
#     one to the other), Ctrl+S (morph), Ctrl+E, Enter.
# Checks both MP4s with ffprobe (11 frames of 256x300 at 10 fps, first and last frames different), the saved
# projects, and that every error popup shown was dismissed (one: the deliberate mistake).
# Usage: bash test_editor_walkthrough.sh SIMPLICIA_BIN SOURCE_DIR WORK_DIR
set -euo pipefail

source "$(dirname "$(realpath "$0")")/editor_lib.sh"

if [ "${1:-}" = "--inner" ]; then
    editor_inner_begin "$SIMPLICIA_WORK/photos/hopper.jpg"
    wait_log() { editor_wait_log "$LOG" "$1" "$2" "${3:-30}"; }
    count() { editor_count "$1"; }
    wait_count() { editor_wait_count "$1" "$2" "$3" 240; } # PATTERN N WHAT
    at_widget() { editor_at_widget "$1"; } # NAME
    click_canvas() { editor_click_canvas "$@"; } # pane x y
    type_into() { # WIDGET TEXT: click a timeline field, type over it, Enter
        at_widget "$1"
        xdotool click 1
        sleep 0.3
        xdotool key --clearmodifiers ctrl+a
        xdotool type --delay 30 "$2"
        xdotool key --clearmodifiers Return
        sleep 0.4
    }
    in_browser() { # TEXT: type a name into the browser that just opened, Enter
        xdotool type --delay 20 "$1"
        xdotool key --clearmodifiers Return
    }
    clip() { # 1 s at 10 fps
        type_into duration 1
        type_into fps 10
        xdotool key --clearmodifiers End
        wait_log "^time 1.000000 frame 10" "the clip is not 1 s at 10 fps"
    }

    # 1. A caricature of one photo, animated, exported.
    xdotool key --clearmodifiers ctrl+bracketright
    wait_log "^error shown Exaggerate: no face features; use Face > Detect face first" \
        "Ctrl+] before Detect face did not say what to do"
    sleep 0.5
    [ "$(count "^error dismissed")" = 0 ] || { echo "FAIL: the error popup closed by itself" >&2; exit 1; }
    import -window root "$WORK/mistake.png"
    xdotool key --clearmodifiers Return
    wait_log "^error dismissed" "Enter did not dismiss the error"
    xdotool key --clearmodifiers ctrl+l
    wait_log "^face detected 1 images" "Ctrl+L found no face"
    clip
    xdotool key --clearmodifiers --delay 200 ctrl+bracketright ctrl+bracketright ctrl+bracketright ctrl+bracketright
    wait_log "^face exaggerated hopper factor 3.0000 at 1.0" "four Ctrl+] at 1 s did not key exaggeration 3"
    xdotool key --clearmodifiers l
    click_canvas source 95 165
    click_canvas source 104 190
    wait_log "^selection line$" "the hand-placed line was not added"
    xdotool key --clearmodifiers ctrl+o
    wait_log "^browser opened" "Ctrl+O opened no browser"
    in_browser collins.jpg
    wait_log "^prompt unsaved open" "opening with unsaved changes did not ask"
    sleep 0.3
    xdotool key --clearmodifiers Escape
    sleep 0.5
    import -window root "$WORK/caricature.png"
    xdotool key --clearmodifiers ctrl+s
    wait_count "^browser opened" 2 "Ctrl+S on a new project asked for no name"
    in_browser walk
    wait_log "^saved $WORK/photos/walk.simplicia.json" "the caricature was not saved"
    wait_count "^browser closed" 2 "the Save browser stayed open"
    xdotool key --clearmodifiers ctrl+e
    wait_log "^export dialog opened video $WORK/photos/walk.mp4" "Ctrl+E opened no export dialog"
    wait_log "^export folds " "the export dialog did not look for folds"
    xdotool key --clearmodifiers Return
    wait_count "^export done " 1 "the caricature's export did not finish" 120
    grep -q "^export done ok" "$LOG" || { echo "FAIL: $(grep '^export done' "$LOG")" >&2; exit 1; }
    xdotool key --clearmodifiers Escape
    wait_log "^export dialog closed" "Esc did not close the export dialog"

    # 2. A morph of the two photos.
    xdotool key --clearmodifiers ctrl+o
    wait_count "^browser opened" 3 "Ctrl+O opened no browser"
    in_browser hopper.jpg
    wait_count "^opened $WORK/photos/hopper.jpg" 1 "the photo did not open (the caricature was saved: no prompt)"
    at_widget menu-file
    xdotool click 1
    sleep 0.5
    at_widget menu-add-image
    xdotool click 1
    wait_count "^browser opened" 4 "File > Add image opened no browser"
    in_browser collins.jpg
    wait_count "^browser closed" 4 "the second photo was not added"
    clip
    xdotool key --clearmodifiers ctrl+l
    wait_log "^face detected 2 images" "Ctrl+L did not find both faces"
    sleep 0.5
    import -window root "$WORK/morph.png"
    xdotool key --clearmodifiers ctrl+s
    wait_count "^browser opened" 5 "Ctrl+S on the morph asked for no name"
    in_browser morph
    wait_log "^saved $WORK/photos/morph.simplicia.json" "the morph was not saved"
    wait_count "^browser closed" 5 "the Save browser stayed open"
    xdotool key --clearmodifiers ctrl+e
    wait_log "^export dialog opened video $WORK/photos/morph.mp4" "Ctrl+E opened no export dialog for the morph"
    xdotool key --clearmodifiers Return
    wait_count "^export done " 2 "the morph's export did not finish" 120
    xdotool key --clearmodifiers Escape
    wait_count "^export dialog closed" 2 "Esc did not close the export dialog"
    editor_quit "after the walk"
    shown=$(count "^error shown")
    dismissed=$(count "^error dismissed")
    echo "error popups: $shown shown, $dismissed dismissed"
    [ "$shown" = 1 ] && [ "$dismissed" = 1 ] || { echo "FAIL: an error popup went unseen or unexpected" >&2; exit 1; }
    echo "walkthrough session done"
    exit 0
fi

editor_prepare "$1" "$2" "$3" ffprobe ffmpeg convert
if ! "$BIN" --help 2>&1 | grep -q "landmarks"; then
    echo "FAIL: this simplicia was built without dlib (CI installs libdlib-dev and libdlib-data)" >&2
    exit 1
fi
mkdir -p "$WORK/photos"
convert "$SRC/examples/faces/grace_hopper.jpg" -resize 256x300 "$WORK/photos/hopper.jpg"
convert "$SRC/examples/faces/eileen_collins.jpg" -resize 256x256 "$WORK/photos/collins.jpg"
editor_run_inner "$0"

for clip in walk morph; do
    mp4=$WORK/photos/$clip.mp4
    read -r w h rate frames < <(ffprobe -v error -select_streams v:0 -count_frames \
        -show_entries stream=width,height,r_frame_rate,nb_read_frames -of csv=p=0 "$mp4" | tr , ' ')
    ffmpeg -v error -i "$mp4" -f framemd5 "$WORK/$clip.md5"
    first=$(grep -v '^#' "$WORK/$clip.md5" | head -1 | awk -F, '{ print $6 }')
    last=$(grep -v '^#' "$WORK/$clip.md5" | tail -1 | awk -F, '{ print $6 }')
    echo "$clip.mp4: ${w}x${h}, $rate fps, $frames frames"
    [ "$w" = 256 ] && [ "$h" = 300 ] && [ "$rate" = 10/1 ] && [ "$frames" = 11 ] ||
        { echo "FAIL: $clip.mp4 is not 11 frames of 256x300 at 10 fps" >&2; exit 1; }
    [ "$first" != "$last" ] || { echo "FAIL: $clip.mp4 does not move (first frame = last frame)" >&2; exit 1; }
done
python3 - "$WORK/photos" <<'PY'
import json, sys
d = sys.argv[1]
walk = json.load(open(f"{d}/walk.simplicia.json"))
morph = json.load(open(f"{d}/morph.simplicia.json"))
assert [i["id"] for i in walk["images"]] == ["hopper"], walk["images"]
assert [i["id"] for i in morph["images"]] == ["hopper", "collins"], morph["images"]
assert walk["duration"] == 1 and walk["fps"] == 10 and morph["duration"] == 1 and morph["fps"] == 10
face = [f for f in walk["features"] if f.get("landmark_ids")]
assert face and all([k["t"] for k in f["target"]] == [0, 1] for f in face), "the caricature is not keyed at 0 and 1 s"
line = [f for f in walk["features"] if f["id"] == "line"]
assert len(line) == 1 and [k["t"] for k in line[0]["target"]] == [0, 1], line
assert [b["t"] for b in morph["blend"]] == [0, 1], morph["blend"]
print(f"walk: {len(face)} face features keyed at 0 and 1 s and the hand-placed line; morph: hopper -> collins")
PY
echo "test_editor_walkthrough: passed"
