#!/usr/bin/env bash
# The editor's drag benchmark (issue 6): a 1024x1024 portrait with 50 features (points, lines, triangles), opened in
# the real editor under a 1600x1000 Xvfb; xdotool drags one target handle, then one source handle, 60 mouse moves
# each; the editor writes one line per frame (SIMPLICIA_FRAME_LOG) and this script prints the medians of the
# frames drawn during each drag: field (lattice and field at every vertex), upload, draw (warp, waited for), the
# panels, present (ImGui's draw, waited for, and the buffer swap), the whole frame, and the redraw rate.
#
#   bash bench/editor_drag.sh [build/src/app/simplicia] [work folder, default /tmp/simplicia-editor-bench]
#
# Needs xvfb-run, xauth, xdotool and imagemagick's convert (scripts/setup.sh installs them).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=$(realpath "${1:-$here/build/src/app/simplicia}")
work=${2:-/tmp/simplicia-editor-bench}

if [ "${1:-}" != "--inner" ] && [ "${BENCH_INNER:-0}" != "1" ]; then
    rm -rf "$work"
    mkdir -p "$work/config" "$work/state"
    work=$(realpath "$work")
    convert "$here/examples/faces/eileen_collins.jpg" -resize 1024x1024 "$work/face1024.png"
    python3 - "$work" <<'EOF'
import json, random, sys
work = sys.argv[1]
rng = random.Random(7)
features = []
kinds = ["point", "line", "triangle"]
for i in range(50):
    kind = kinds[i % 3]
    cx, cy = rng.uniform(150, 874), rng.uniform(150, 874)
    n = {"point": 1, "line": 2, "triangle": 3}[kind]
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
           "defaults": {"weight": {"kind": "exp", "mu": 60}, "mapping": "forward", "grid_spacing": 4,
                        "border": "clamp"},
           "features": features}
json.dump(project, open(work + "/bench.simplicia.json", "w"), indent=1)
EOF
    XDG_CONFIG_HOME="$work/config" XDG_STATE_HOME="$work/state" BENCH_INNER=1 \
        xvfb-run -a -s "-screen 0 1600x1000x24" bash "$0" "$bin" "$work"
    exit $?
fi

log="$work/editor.log"
SIMPLICIA_FRAME_LOG="$work/frames.tsv" "$bin" edit "$work/bench.simplicia.json" --width 1600 --height 1000 --test-log \
    >"$log" 2>"$work/editor.err" &
pid=$!
trap 'kill $pid 2>/dev/null || true' EXIT
wid=$(timeout 30 xdotool search --sync --onlyvisible --name "Simplicia" | head -1)
for _ in $(seq 80); do grep -q "^view result" "$log" && break; sleep 0.25; done
sleep 2
xdotool windowfocus --sync "$wid" 2>/dev/null || true

screen() { # pane x y -> window coordinates, from the last view line
    grep "^view $1 " "$log" | tail -1 | awk -v x="$2" -v y="$3" \
        '{ printf "%d %d\n", $3 + (x - $5) * $7 + 0.5, $4 + (y - $6) * $7 + 0.5 }'
}
drag() { # pane x y: 60 moves of 2 px, 10 ms apart (faster than the editor draws: the rate measures the editor)
    read -r sx sy < <(screen "$1" "$2" "$3")
    xdotool mousemove --window "$wid" "$sx" "$sy"
    sleep 0.5
    xdotool mousedown 1
    sleep 0.3
    # One xdotool process for all the moves (a process per move would limit the input to ~15 moves a second).
    local chain=() i
    for i in $(seq 60); do
        chain+=(mousemove --window "$wid" "$((sx + 2 * i))" "$((sy + i))" sleep 0.01)
    done
    xdotool "${chain[@]}"
    sleep 0.3
    xdotool mouseup 1
    sleep 1.5
}
drag result 520 590
cut=$(wc -l <"$work/frames.tsv")
drag source 512 600
kill $pid 2>/dev/null || true # the project is not saved; nothing to keep
wait $pid 2>/dev/null || true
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
