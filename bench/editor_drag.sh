#!/usr/bin/env bash
# The editor's drag benchmark: a 1024x1024 portrait with 50 features (points, lines, triangles), opened in
# the real editor under a 1600x1000 Xvfb; xdotool drags one target handle, then one source handle, 60 mouse moves
# each; the editor writes one line per frame (SIMPLICIA_FRAME_LOG) and this script prints the medians of the
# frames drawn during each drag: field (lattice and field at every vertex), upload, draw (warp, waited for), the
# panels, present (ImGui's draw, waited for, and the buffer swap), the whole frame, and the redraw rate.
#
#   bash bench/editor_drag.sh [build/src/app/simplicia] [work folder, default /tmp/simplicia-editor-bench]
#
# SIMPLICIA_BENCH_MAPPING=flow draws the same project in the flow mapping (default: forward).
#
# Needs what the editor's end-to-end tests need (xvfb-run, xauth, xdotool, imagemagick; scripts/setup.sh installs
# them): it drives the editor through their harness, tests/cli/editor_lib.sh.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
source "$here/tests/cli/editor_lib.sh"

if [ "${1:-}" != "--inner" ]; then
    editor_prepare "${1:-$here/build/src/app/simplicia}" "$here" "${2:-/tmp/simplicia-editor-bench}" convert
    work=$WORK
    convert "$here/examples/faces/eileen_collins.jpg" -resize 1024x1024 "$work/face1024.png"
    python3 - "$work" "${SIMPLICIA_BENCH_MAPPING:-forward}" <<'EOF'
import json, random, sys
work = sys.argv[1]
mapping = sys.argv[2]
rng = random.Random(7)
features = []
kinds = ["point", "line", "triangle"]
for i in range(50):
    kind = kinds[i % 3]
    cx, cy = rng.uniform(150, 874), rng.uniform(150, 874)
    if kind == "triangle":
        src = [[cx - 25, cy + 15], [cx + 25, cy + 15], [cx, cy - 25]]
    elif kind == "line":
        src = [[cx - 30, cy], [cx + 30, cy + 6]]
    else:
        src = [[cx, cy]]
    dst = [[x + rng.uniform(-12, 12), y + rng.uniform(-12, 12)] for x, y in src]
    features.append({"id": "f%02d" % i, "kind": kind, "source": {"face": src}, "target": [{"t": 0, "points": dst}]})
# The dragged feature: a point in the middle, alone in its neighbourhood so that its handles are easy to hit.
features[0] = {"id": "drag", "kind": "point", "source": {"face": [[512, 600]]},
               "target": [{"t": 0, "points": [[520, 590]]}]}
project = {"format": "simplicia", "version": 1, "fps": 30, "duration": 0,
           "images": [{"id": "face", "path": "face1024.png"}],
           "defaults": {"weight": {"kind": "exp", "mu": 60}, "mapping": mapping, "grid_spacing": 4,
                        "border": "clamp"},
           "features": features}
json.dump(project, open(work + "/bench.simplicia.json", "w"), indent=1)
EOF
    editor_run_inner "$0"
    exit $?
fi

work=$SIMPLICIA_WORK
log="$work/editor.log"
SIMPLICIA_FRAME_LOG="$work/frames.tsv" editor_start "$log" "$work/bench.simplicia.json"
editor_wait_log "$log" "^view result" "the editor logged no result view" 20
trap 'kill $PID 2>/dev/null || true' EXIT
sleep 1

drag() { # pane x y: 60 moves of 2 px, 10 ms apart (faster than the editor draws: the rate measures the editor)
    read -r sx sy < <(editor_screen "$log" "$1" "$2" "$3")
    xdotool mousemove --window "$WID" "$sx" "$sy"
    sleep 0.5
    xdotool mousedown 1
    sleep 0.3
    # One xdotool process for all the moves (a process per move would limit the input to ~15 moves a second).
    local chain=() i
    for i in $(seq 60); do
        chain+=(mousemove --window "$WID" "$((sx + 2 * i))" "$((sy + i))" sleep 0.01)
    done
    xdotool "${chain[@]}"
    sleep 0.3
    xdotool mouseup 1
    sleep 1.5
}
drag result 520 590
cut=$(wc -l <"$work/frames.tsv")
drag source 512 600
kill $PID 2>/dev/null || true # the project is not saved; nothing to keep
wait $PID 2>/dev/null || true
trap - EXIT

python3 - "$work/frames.tsv" "$cut" <<'EOF'
import statistics, sys
rows = [r for r in (l.rstrip("\n").split("\t") for l in open(sys.argv[1])) if len(r) == 12][1:]
cut = int(sys.argv[2]) - 1
def report(name, part):
    drag = [list(map(float, r)) for r in part if r[1] == "1" and float(r[3]) > 0]
    if len(drag) < 5:
        print(f"{name}: only {len(drag)} frames drawn during the drag: the handle was missed")
        return
    span = (drag[-1][0] - drag[0][0]) / 1000.0
    med = lambda c: statistics.median(r[c] for r in drag)
    print(f"{name}: {len(drag)} frames drawn in {span:.2f} s = {(len(drag) - 1) / span:.1f} Hz; medians (ms): "
          f"field {med(6):.2f}, upload {med(7):.2f}, draw {med(8):.2f}, pictures {med(3):.2f}, ui {med(4):.2f}, "
          f"present {med(5):.2f} (ImGui's draw {med(9):.2f}), frame {med(2):.2f}")
report("target drag", rows[:cut])
report("source drag", rows[cut:])
EOF
