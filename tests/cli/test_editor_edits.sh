# End-to-end test of editing in `simplicia edit` under Xvfb, driven by xdotool, as a new user meets it:
#  1. A new pair does not snap the face back: a line placed by two clicks at 1.2 s on the animated caricature
#     example, where the warp moves the face most, moves the picture (measured on a coordinate ramp, in pixels) at
#     most half as much as the same line with its target at its source, at 1.2 s and at 2.5 s, and adds no folds.
#  2. A typed vertex coordinate (Ctrl+click, "235", Enter) is one undo step and one key, applied once; Esc drops a
#     typed value. Renaming a feature keeps it selected.
#  3. Folds are said: the export dialog lists the frames that fold (the same as `simplicia render --stats`), the
#     status bar and the result pane mark them (screenshot).
#  4. Lost and stale input: at 120 ms frames, "morph_tesx", BackSpace, "t" typed fast into Save as comes out
#     morph_test.simplicia.json, and five quick Right presses step five frames. Ctrl+] twice then Ctrl+Z says the
#     exaggeration it went back to; Ctrl+] stops at the sliders' maximum (8); in a morph half way between two faces the
#     Face sliders show no factor, at a key they do.
#  5. Smaller things: the view fits the face when there is one (Shift+F the canvas), result only re-fits, H hides
#     the handles, Esc and Ctrl+E act while a menu is open.
# Usage: bash test_editor_edits.sh SIMPLICIA_BIN SOURCE_DIR WORK_DIR
set -euo pipefail

source "$(dirname "$(realpath "$0")")/editor_lib.sh"

if [ "${1:-}" = "--inner" ]; then
    WORK=$SIMPLICIA_WORK
    trap 'kill -9 "$PID" 2>/dev/null || true' EXIT
    key() { editor_key "$1"; }
    wait_log() { editor_wait_log "$LOG" "$1" "$2" "${3:-30}"; }
    count() { editor_count "$1"; }
    wait_count() { editor_wait_count "$1" "$2" "$3"; } # PATTERN N WHAT
    last() { grep -E "$1" "$LOG" | tail -1; }
    at_canvas() { editor_at_canvas "$@"; } # pane x y: move there
    click_canvas() { editor_click_canvas "$@"; }
    at_widget() { editor_at_widget "$1"; } # NAME
    saves=0
    save_copy() { # NAME [KEYS]: KEYS (xdotool key arguments; default Ctrl+S), then a copy of the project as saved
        saves=$((saves + 1))
        xdotool key --clearmodifiers ${2:-ctrl+s}
        wait_count "^saved " "$saves" "save $saves"
        sleep 0.3 # the capture is written after the log line
        cp "$PROJECT" "$WORK/$1"
    }
    start() { # LOG PROJECT [ARGS]
        LOG=$1
        PROJECT=$2
        saves=0
        shift 2
        editor_start "$LOG" "$PROJECT" "$@"
    }
    quit_discarding() { # WHAT: Ctrl+Q on unsaved changes, D(iscard) on the prompt
        xdotool key --clearmodifiers ctrl+q
        wait_log "^prompt unsaved quit" "Ctrl+Q did not ask about the unsaved changes ($1)"
        sleep 0.3
        xdotool key --clearmodifiers d
        for _ in $(seq 50); do
            kill -0 "$PID" 2>/dev/null || return 0
            sleep 0.2
        done
        echo "FAIL: the editor did not quit on Discard ($1)" >&2
        exit 1
    }
    history_undo() { last "^history undo " | awk '{ print $3 }'; }

    # A line on the caricature, to edit.
    start "$WORK/caricature.log" "$WORK/caricature.simplicia.json"
    key l
    click_canvas source 205 250
    click_canvas source 232 268
    wait_log "^selection line$" "the line was not added"
    save_copy caricature-line.json
    # 2. Typing a coordinate: one step, one command; Esc drops a typed value; renaming keeps the selection.
    steps=$(history_undo)
    at_widget dst0-x
    xdotool keydown ctrl click 1 keyup ctrl
    sleep 0.4
    xdotool key --clearmodifiers ctrl+a
    xdotool type --delay 60 235
    sleep 0.5
    [ "$(history_undo)" = "$steps" ] || { echo "FAIL: typing applied before Enter" >&2; exit 1; }
    xdotool key --clearmodifiers Return
    wait_log "^history undo $((steps + 1)) " "Enter did not apply the typed value"
    save_copy typed.json
    at_widget dst1-x
    xdotool keydown ctrl click 1 keyup ctrl
    sleep 0.4
    xdotool key --clearmodifiers ctrl+a
    xdotool type --delay 60 999
    xdotool key --clearmodifiers Escape
    sleep 0.6
    [ "$(history_undo)" = "$((steps + 1))" ] || { echo "FAIL: Esc applied the typed value" >&2; exit 1; }
    key ctrl+z
    wait_log "^history undo $steps " "one Ctrl+Z did not undo the typed value"
    save_copy untyped.json
    at_widget feature-id
    xdotool click 1
    sleep 0.4
    xdotool key --clearmodifiers ctrl+a
    xdotool type --delay 30 cheek
    # Enter and Ctrl+S at once: the shortcut typed right after the field lets the keyboard go still saves.
    save_copy renamed.json "--delay 0 Return ctrl+s"
    wait_log "^selection cheek$" "the renamed feature is not selected"
    # 5. H hides the handles; Tab Tab: result only, fitted again; a menu takes Esc and Ctrl+E.
    key h
    wait_log "^handles off" "H did not hide the handles"
    zoom_before=$(last "^view result " | awk '{ print $7 }')
    at_canvas source 256 300
    key Tab
    key Tab
    sleep 0.5
    zoom_after=$(last "^view result " | awk '{ print $7 }')
    key 1 # 1:1, then F: the fit of the result-only pane
    key f
    zoom_fit=$(last "^view result " | awk '{ print $7 }')
    [ "$zoom_after" = "$zoom_fit" ] && [ "$zoom_after" != "$zoom_before" ] ||
        { echo "FAIL: result only did not fit again (zoom $zoom_before -> $zoom_after, its fit $zoom_fit)" >&2; exit 1; }
    import -window root "$WORK/result-only.png"
    key Tab
    key h
    at_widget menu-file
    xdotool click 1
    sleep 0.5
    key Escape
    wait_log "^closed menus" "Esc did not close the File menu"
    xdotool click 1
    sleep 0.5
    key ctrl+e
    wait_count "^closed menus" 2 "Ctrl+E did not close the File menu"
    wait_log "^export dialog opened video" "Ctrl+E did nothing while the menu was open"
    key Escape

    # 3. The folds of the animated example's clip (opened in the same window: nothing is unsaved).
    key ctrl+o
    wait_log "^browser opened" "Ctrl+O opened no browser"
    xdotool type --delay 20 animated.simplicia.json
    xdotool key --clearmodifiers Return
    wait_log "^opened $WORK/animated.simplicia.json" "the animated example did not open"
    sleep 0.5
    at_canvas result 256 300
    scans=$(count "^export folds ")
    key ctrl+e
    wait_count "^export folds " $((scans + 1)) "the export dialog did not look for folds"
    last "^export folds " >"$WORK/dialog-folds.txt"
    key Escape
    xdotool key --clearmodifiers --delay 30 $(printf 'Right %.0s' $(seq 21))
    wait_log "^time 2.100000 frame 21" "the playhead did not reach 2.1 s"
    wait_log "^folds [1-9]" "the status knows no folds at 2.1 s"
    sleep 0.5
    import -window root "$WORK/folds.png"
    editor_quit "after the folds"

    # 4. Input at 120 ms frames: nothing lost.
    SIMPLICIA_TEST_FRAME_MS=120 start "$WORK/slow.log" "$WORK/animated.simplicia.json"
    xdotool key --clearmodifiers --delay 15 Right Right Right Right Right
    wait_log "^time 0.500000 frame 5" "five quick Right presses did not step five frames" 10
    xdotool key --clearmodifiers ctrl+shift+s
    xdotool type --delay 15 morph_tesx
    xdotool key --clearmodifiers --delay 15 BackSpace t Return
    wait_log "^saved $WORK/morph_test.simplicia.json" "fast typing at slow frames lost input"
    wait_log "^browser closed" "the Save browser stayed open"
    editor_quit "after the slow frames"

    # 4 and 5 with a face: the fit, stale status, the sliders' maximum; and 1, a line placed at 1.2 s where the
    # face is exaggerated most (the right cheek moves some 25 px at 1.2 s, 50 px at 2.5 s).
    start "$WORK/face.log" "$WORK/exaggerated.simplicia.json"
    face_zoom=$(last "^view source " | awk '{ print $7 }')
    at_canvas result 256 300
    xdotool key --clearmodifiers --delay 20 $(printf 'Right %.0s' $(seq 36))
    wait_log "^time 1.200000 frame 36" "the playhead did not reach 1.2 s"
    key l
    click_canvas source 400 180
    click_canvas source 415 225
    wait_log "^selection line$" "the line was not added"
    save_copy exaggerated-line.json
    key shift+f
    sleep 0.5
    canvas_zoom=$(last "^view source " | awk '{ print $7 }')
    awk -v f="$face_zoom" -v c="$canvas_zoom" 'BEGIN { exit !(f > 1.3 * c) }' ||
        { echo "FAIL: the view did not fit the face (face zoom $face_zoom, canvas $canvas_zoom)" >&2; exit 1; }
    key f
    import -window root "$WORK/face-fit.png"
    key ctrl+bracketright
    key ctrl+bracketright
    wait_count "^face exaggerated " 2 "Ctrl+] did not exaggerate"
    before=$(grep "^face exaggerated " "$LOG" | tail -2 | head -1 | sed 's/.*factor \([0-9.]*\).*/\1/')
    key ctrl+z
    wait_log "^status undid Exaggerate: exaggeration " "Ctrl+Z said nothing of the exaggeration"
    said=$(last "^status undid " | sed 's/.*exaggeration //')
    awk -v a="$said" -v b="$before" 'BEGIN { exit !(a - b < 0.006 && b - a < 0.006) }' ||
        { echo "FAIL: after Ctrl+Z the status says $said, the face is at $before" >&2; exit 1; }
    xdotool key --clearmodifiers --delay 100 $(printf 'ctrl+bracketright %.0s' $(seq 16))
    wait_log "^status Exaggeration 8.00: the top of the sliders" "Ctrl+] did not stop at the top of the sliders"
    top=$(grep "^face exaggerated " "$LOG" | sed 's/.*factor \([0-9.]*\).*/\1/' | sort -g | tail -1)
    [ "$top" = 8.0000 ] || { echo "FAIL: Ctrl+] reached $top, the sliders end at 8" >&2; exit 1; }

    # 4. A morph's Face sliders: factors at a key, none half way (opened over the unsaved face: Discard).
    xdotool key --clearmodifiers ctrl+o
    wait_log "^browser opened" "Ctrl+O opened no browser"
    xdotool type --delay 20 chain.simplicia.json
    xdotool key --clearmodifiers Return
    wait_log "^prompt unsaved open" "opening over unsaved changes did not ask"
    sleep 0.3
    xdotool key --clearmodifiers d
    wait_log "^opened $WORK/chain.simplicia.json" "Discard did not open the morph"
    sleep 1
    xdotool key --clearmodifiers ctrl+bracketright ctrl+z # opens the Face section (and leaves the project)
    wait_log "^face sliders all=1.00" "at 0 s the morph's sliders do not read the face itself"
    for _ in $(seq 22); do
        xdotool key --clearmodifiers Right
        sleep 0.05
    done
    wait_log "^face sliders all=- " "half way between two faces the sliders still show factors"
    import -window root "$WORK/morph-face.png"
    editor_quit "after the morph"
    echo "edits session done"
    exit 0
fi

editor_prepare "$1" "$2" "$3" convert compare
cp "$SRC/examples/faces/grace_hopper.jpg" "$SRC/examples/faces/eileen_collins.jpg" "$SRC/examples/faces/mona_lisa.jpg" \
    "$WORK/faces/"
cp "$SRC/examples/hopper_caricature.simplicia.json" "$WORK/caricature.simplicia.json"
cp "$SRC/examples/chain_hopper_collins_mona.simplicia.json" "$WORK/chain.simplicia.json"
# In the forward mapping: the animated example at 10 fps (31 frames to look through), where it folds; the
# exaggerated one, whose forward field is where a new pair's target starts (warpPoints).
python3 - "$SRC/examples" "$WORK" <<'PY'
import json, sys
src, work = sys.argv[1], sys.argv[2]
for name, out, fps in (("hopper_animated", "animated", 10), ("hopper_exaggerated", "exaggerated", None)):
    p = json.load(open(f"{src}/{name}.simplicia.json"))
    p.setdefault("defaults", {})["mapping"] = "forward"
    if fps:
        p["fps"] = fps
    json.dump(p, open(f"{work}/{out}.simplicia.json", "w"), indent=1)
PY
cp "$WORK/exaggerated.simplicia.json" "$WORK/exaggerated-original.json"
editor_run_inner "$0"

# 1. How far the new line moved the picture, against the line pinned at its source (what a new pair used to start
# as): the projects rendered on a coordinate ramp (16-bit r = x / 511, g = y / 599), whose pixels say where each
# pixel of the picture comes from, so that two renders differ by how far the warp moved, in pixels.
python3 - "$WORK" <<'PY'
import json, struct, sys
w = sys.argv[1]
with open(f"{w}/ramp.ppm", "wb") as f:
    f.write(b"P6\n512 600\n65535\n")
    xs = [round(x / 511 * 65535) for x in range(512)]
    for y in range(600):
        g = round(y / 599 * 65535)
        f.write(b"".join(struct.pack(">HHH", x, g, 0) for x in xs))
before = json.load(open(f"{w}/exaggerated-original.json"))
line = json.load(open(f"{w}/exaggerated-line.json"))
pinned = json.loads(json.dumps(line))
f = pinned["features"][-1]
(image, source), = f["source"].items()
f["target"] = [{"t": 1.2, "points": source}] # the old start: one key at the playhead, equal to the source
print("the new line's keys:", [k["t"] for k in line["features"][-1]["target"]])
for name, p in (("before", before), ("line", line), ("pinned", pinned)):
    for img in p["images"]:
        img["path"] = f"{w}/ramp.ppm"
    json.dump(p, open(f"{w}/ramp-{name}.json", "w"))
PY
# Each ramp render at half size (its pixels still say where they come from), with its folded triangles (the lattice
# is the 512x600 image's, as for the photo) in ramp-NAME-T.folds.
for t in 1.2 2.5; do
    for name in before line pinned; do
        "$BIN" render "$WORK/ramp-$name.json" -o "$WORK/ramp-$name-$t.tif" --time "$t" --size 256x300 --backend cpu \
            --stats 2>&1 \
            >/dev/null | sed -n 's/.* \([0-9]*\) folded.*/\1/p' >"$WORK/ramp-$name-$t.folds"
        convert "$WORK/ramp-$name-$t.tif" -depth 16 "$WORK/ramp-$name-$t.ppm"
    done
done
# 3. The frames `simplicia render --stats` finds folding, for the export dialog's list.
"$BIN" render "$WORK/animated.simplicia.json" -o "$WORK/stats-%04d.png" --size 32x38 --backend cpu --stats >/dev/null \
    2>"$WORK/stats.txt"

python3 - "$WORK" <<'PY'
import array, json, math, re, sys
w = sys.argv[1]
failures = []
def read(path):
    data = open(path, "rb").read()
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        start = pos
        while not data[pos:pos + 1].isspace():
            pos += 1
        fields.append(data[start:pos])
    n, m = int(fields[1]) * int(fields[2]), int(fields[3])
    a = array.array("H")
    a.frombytes(data[pos + 1:pos + 1 + n * 6])
    a.byteswap()
    return m, a
def moved(x, y):
    """Mean and 99th percentile of how far apart the pixels of two ramp renders come from, in source pixels."""
    m, a = read(x)
    _, b = read(y)
    sx, sy = 511 / m, 599 / m
    d = sorted(math.hypot((a[i] - b[i]) * sx, (a[i + 1] - b[i + 1]) * sy) for i in range(0, len(a), 3))
    return sum(d) / len(d), d[int(0.99 * len(d))]
# 1. At the playhead (1.2 s) and at the last key (2.5 s): at most half the pinned line's 99th percentile and 70 % of
# its mean, and the folds as they were.
for t in ("1.2", "2.5"):
    r = lambda n: f"{w}/ramp-{n}-{t}.ppm"
    folds = {n: open(f"{w}/ramp-{n}-{t}.folds").read().strip() for n in ("before", "line")}
    lm, lp = moved(r("before"), r("line"))
    pm, pp = moved(r("before"), r("pinned"))
    print(f"t = {t} s: the new line moves the picture by {lm:.3f} px on average, {lp:.2f} px at the 99th "
          f"percentile; pinned at its source {pm:.3f} / {pp:.2f} px; folds before {folds['before']}, after {folds['line']}")
    if not (lp <= 0.5 * pp and lm <= 0.7 * pm):
        failures.append(f"at {t} s the new line moves the picture about as much as one pinned at its source")
    if folds["before"] != folds["line"]:
        failures.append(f"at {t} s the new line changed the folds")
# 2. The typed coordinate: one key (at 0 s) with x = 235, undone by one Ctrl+Z; the rename kept the selection.
load = lambda n: json.load(open(f"{w}/{n}"))
line = load("typed.json")["features"][-1]
if not (len(line["target"]) == 1 and line["target"][0]["t"] == 0 and line["target"][0]["points"][0][0] == 235):
    failures.append(f"the typed value is not one key with x = 235: {line['target']}")
if load("untyped.json")["features"] != load("caricature-line.json")["features"]:
    failures.append("one Ctrl+Z did not undo the typed value")
if load("renamed.json")["features"][-1]["id"] != "cheek":
    failures.append("the rename was not saved")
print("typed 235: one key, x = 235, one undo step; Esc dropped 999; renamed to cheek, still selected")
# 3. The export dialog's list of folding frames is that of `simplicia render --stats`.
folds = [int(m.group(1)) for m in re.finditer(r"(\d+) folded", open(f"{w}/stats.txt").read())]
frames = [k for k, f in enumerate(folds) if f > 0]
ranges, start = [], None
for i, k in enumerate(frames):
    start = k if start is None else start
    if i + 1 == len(frames) or frames[i + 1] != k + 1:
        ranges.append(f"{start}-{k}" if k > start else f"{start}")
        start = None
cli = f"folds {len(frames)} of {len(folds)} frames" + (": " + ", ".join(ranges) if frames else "")
dialog = open(f"{w}/dialog-folds.txt").read().strip().removeprefix("export ")
print(f"export dialog: {dialog}; simplicia render --stats: {cli}")
if dialog != cli:
    failures.append("the dialog's folds differ from simplicia render's")
if not frames:
    failures.append("the animated example should fold (it did when this test was written)")
for f in failures:
    print("FAIL:", f, file=sys.stderr)
sys.exit(1 if failures else 0)
PY
echo "test_editor_edits: passed"
