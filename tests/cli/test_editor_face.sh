# End-to-end test of the editor's Face actions under Xvfb, driven by xdotool: open a project of Grace Hopper's
# portrait with no features, Ctrl+L (Detect face: the 68 landmarks in a background thread, then the face
# features as one undo step), Ctrl+S; lock the nose group and hide the jaw group (Features panel), try to drag the
# nose tip's and the chin tip's targets, Ctrl+S; then Ctrl+] four times (exaggeration 1 -> 3), Ctrl+S; Ctrl+Z once
# (back to 2.5), Ctrl+S. Checks each saved project against the command line:
#  - after detection: the same landmarks (to 1e-6 px) and the same face features (ids, landmark ids, sources) as
#    `simplicia landmarks` of the same image, plus border anchors;
#  - after the drags: nothing moved (a locked and a hidden group's handles do not take the mouse);
#  - after the four steps: every target equal (to 1e-6 px) to `simplicia exaggerate --factor 3` of the first save,
#    except the locked nose's, which stay as detected;
#  - after the undo: equal to `--factor 2.5`, the nose still as detected.
# Usage: bash test_editor_face.sh SIMPLICIA_BIN SOURCE_DIR WORK_DIR
set -euo pipefail

source "$(dirname "$(realpath "$0")")/editor_lib.sh"

if [ "${1:-}" = "--inner" ]; then
    editor_inner_begin "$SIMPLICIA_WORK/hopper.simplicia.json"
    wait_log() { editor_wait_log "$LOG" "$1" "$2"; }
    # save_as NAME: Ctrl+S, then keep a copy of what was saved.
    saves=0
    save_as() {
        saves=$((saves + 1))
        xdotool key --clearmodifiers ctrl+s
        for _ in $(seq 100); do
            [ "$(grep -c '^saved ' "$LOG" || true)" -ge "$saves" ] && break
            sleep 0.1
        done
        [ "$(grep -c '^saved ' "$LOG" || true)" -ge "$saves" ] || { echo "FAIL: save $saves was not logged" >&2; exit 1; }
        cp "$WORK/hopper.simplicia.json" "$WORK/$1"
    }
    xdotool key --clearmodifiers ctrl+l
    wait_log "^face detected 1 images features [0-9]+" "Detect face did not finish"
    sleep 0.5
    save_as detected.json
    # Lock the nose and hide the jaw (the Features panel's group buttons), then try to drag the nose tip's and the
    # chin tip's targets in the result pane: neither may move.
    wait_log "^group nose " "the features panel logged no group buttons"
    click_at() {
        xdotool mousemove --window "$WID" "$1" "$2"
        sleep 0.3
        xdotool click 1
        sleep 0.4
    }
    read -r _ _ _ _ lx ly < <(grep "^group nose " "$LOG" | tail -1)
    click_at "$lx" "$ly"
    read -r _ _ hx hy _ _ < <(grep "^group jaw " "$LOG" | tail -1)
    click_at "$hx" "$hy"
    for id in nose-tip chin-tip; do
        read -r px py < <(python3 -c "
import json, sys
f = next(f for f in json.load(open('$WORK/detected.json'))['features'] if f['id'] == '$id')
print(*f['source']['hopper'][0])")
        read -r sx sy < <(editor_screen "$LOG" result "$px" "$py")
        xdotool mousemove --window "$WID" "$sx" "$sy"
        sleep 0.3
        xdotool mousedown 1
        for i in 1 2 3 4 5 6; do
            xdotool mousemove --window "$WID" "$((sx + 6 * i))" "$((sy + 4 * i))"
            sleep 0.1
        done
        xdotool mouseup 1
        sleep 0.4
    done
    import -window root "$WORK/face-locked.png"
    save_as dragged.json
    for _ in 1 2 3 4; do
        xdotool key --clearmodifiers ctrl+bracketright
        sleep 0.4
    done
    wait_log "^face exaggerated hopper factor 3.0000" "the fourth Ctrl+] did not reach factor 3"
    sleep 1.0
    import -window root "$WORK/face-exaggerated.png"
    save_as factor3.json
    xdotool key --clearmodifiers ctrl+z
    sleep 0.5
    save_as undone.json
    editor_quit "after the last save"
    echo "face session done"
    exit 0
fi

editor_prepare "$1" "$2" "$3"
if ! "$BIN" --help 2>&1 | grep -q "landmarks"; then
    echo "FAIL: this simplicia was built without dlib (CI installs libdlib-dev and libdlib-data)" >&2
    exit 1
fi
cp "$SRC/examples/faces/grace_hopper.jpg" "$WORK/faces/"
cat >"$WORK/hopper.simplicia.json" <<'JSON'
{
  "format": "simplicia",
  "version": 1,
  "fps": 30,
  "duration": 0,
  "images": [{"id": "hopper", "path": "faces/grace_hopper.jpg"}],
  "features": []
}
JSON
editor_run_inner "$0"

"$BIN" landmarks "$WORK/faces/grace_hopper.jpg" --id hopper -o "$WORK/cli-landmarks.json" --quiet
"$BIN" exaggerate "$WORK/detected.json" --factor 3 -o "$WORK/cli-factor3.json" --quiet
"$BIN" exaggerate "$WORK/detected.json" --factor 2.5 -o "$WORK/cli-factor2.5.json" --quiet
python3 - "$WORK" <<'PY'
import json, sys
work = sys.argv[1]
def load(name):
    with open(f"{work}/{name}") as f:
        return json.load(f)
def close(a, b, tol=1e-6):
    if isinstance(a, list):
        return isinstance(b, list) and len(a) == len(b) and all(close(x, y, tol) for x, y in zip(a, b))
    return abs(a - b) <= tol
failures = []
detected, cli = load("detected.json"), load("cli-landmarks.json")
if not close(detected["images"][0].get("landmarks", []), cli["images"][0]["landmarks"]):
    failures.append("the editor's landmarks differ from `simplicia landmarks`")
face = {f["id"]: f for f in detected["features"] if f.get("landmark_ids")}
want = {f["id"]: f for f in cli["features"] if f.get("landmark_ids")}
if sorted(face) != sorted(want):
    failures.append(f"face features {sorted(face)} != {sorted(want)}")
for fid, f in want.items():
    g = face.get(fid)
    if g is None:
        continue
    if g["landmark_ids"] != f["landmark_ids"] or g["kind"] != f["kind"] or g.get("group") != f.get("group"):
        failures.append(f"{fid}: kind, group or landmark ids differ")
    if not close(g["source"]["hopper"], f["source"]["hopper"]):
        failures.append(f"{fid}: sources differ")
anchors = [f for f in detected["features"] if f.get("group") == "anchors"]
if len(anchors) != 4:
    failures.append(f"{len(anchors)} border anchors, expected 4")
if load("dragged.json")["features"] != detected["features"]:
    failures.append("dragging the locked nose tip or the hidden chin tip changed the project")
for saved, reference in (("factor3.json", "cli-factor3.json"), ("undone.json", "cli-factor2.5.json")):
    got = {f["id"]: f for f in load(saved)["features"]}
    for f in load(reference)["features"]:
        if not f.get("landmark_ids"):
            continue
        g = got.get(f["id"])
        if f.get("group") == "nose":
            if g is None or g["target"] != face[f["id"]]["target"]:
                failures.append(f"{saved}: the locked {f['id']} was exaggerated")
                break
        elif g is None or not close(g["target"][0]["points"], f["target"][0]["points"]):
            failures.append(f"{saved}: {f['id']} target differs from {reference}")
            break
print(f"editor face: {len(face)} face features, {len(anchors)} anchors; locked and hidden handles held; "
      "factor 3 and undo to 2.5 match the CLI, the locked nose kept")
if failures:
    for m in failures:
        print("FAIL:", m, file=sys.stderr)
    sys.exit(1)
PY
echo "test_editor_face: passed"
