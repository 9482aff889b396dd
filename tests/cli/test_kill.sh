#!/usr/bin/env bash
# Nothing lost: SIGKILL in the middle of saving and of exporting, many times.
#  - save: simplicia_save_loop (tests/kill/save_loop.cpp) saves generations of a big project with saveProject;
#    after each kill the project file must parse and be exactly the last generation reported saved or the next.
#  - export: `simplicia render` to .mp4 and to a PNG sequence, killed at random moments: nothing may stand at
#    the output path unless it is complete; a temporary left behind is `.NAME.simplicia-tmp-PID.EXT`, beside
#    the target, with the killed process's id.
#  - an unwritable folder (as user nobody; root ignores permissions) and a full disk (a 1 MiB tmpfs, where
#    mounting is allowed) fail with exit 2, one line, and nothing left behind.
# Usage: test_kill.sh SIMPLICIA SOURCE_DIR WORK_DIR. SIMPLICIA_KILL_ITERATIONS (default 20) per scenario;
# SIMPLICIA_KILL_DELAY_SCALE (default 1) multiplies the random kill delays, for a build whose processes are slower
# (scripts/test-sanitize.sh sets it: under ASan a process starts and renders about 3x slower, so the usual delays
# would kill most renders before their first frame);
# SIMPLICIA_SAVE_LOOP overrides the path of simplicia_save_loop (default: beside the build's tests/).
set -u
bin=$1
src=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
failures=0
passes=0
pass() { passes=$((passes + 1)); }
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
iterations=${SIMPLICIA_KILL_ITERATIONS:-20}
build=$(cd "$(dirname "$bin")/../.." && pwd)
save_loop=${SIMPLICIA_SAVE_LOOP:-$build/tests/kill/simplicia_save_loop}
example="$src/examples/hopper_animated.simplicia.json"
delay_scale=${SIMPLICIA_KILL_DELAY_SCALE:-1}
# A random delay in seconds between $1 and $2 (milliseconds), times SIMPLICIA_KILL_DELAY_SCALE.
delay() {
    awk -v lo="$1" -v hi="$2" -v r="$RANDOM" -v k="$delay_scale" \
        'BEGIN { printf "%.3f", k * (lo + (hi - lo) * r / 32767) / 1000 }'
}

# --- save ---------------------------------------------------------------------------------------------------
if [ ! -x "$save_loop" ]; then
    fail "simplicia_save_loop not found at $save_loop"
else
    project="$work/save/big.simplicia.json"
    mkdir -p "$work/save"
    killed_mid=0
    for i in $(seq 1 "$iterations"); do
        "$save_loop" "$project" >"$work/save/log" 2>"$work/save/err" &
        pid=$!
        # Let the first save finish (slow under ASan), then kill at a random moment of the following ones.
        for _ in $(seq 1 600); do
            grep -q saved "$work/save/log" 2>/dev/null && break
            sleep 0.1
        done
        sleep "$(delay 0 600)"
        kill -KILL "$pid" 2>/dev/null
        wait "$pid" 2>/dev/null
        last=$(grep -o '[0-9]*$' "$work/save/log" | tail -1)
        if [ ! -e "$project" ]; then
            # Killed before the first rename: acceptable only if no save was reported.
            [ -z "$last" ] && pass || fail "save $i: project missing after 'saved $last'"
            continue
        fi
        got=$("$save_loop" --check "$project" 2>"$work/save/check.err")
        if [ $? -ne 0 ]; then
            fail "save $i: project file corrupt after SIGKILL: $(cat "$work/save/check.err")"
            cp "$project" "$work/save/corrupt-$i.json"
        elif [ -n "$last" ] && [ "$got" -ne "$last" ] && [ "$got" -ne $((last + 1)) ]; then
            fail "save $i: file is generation $got, last reported saved $last"
        else
            pass
        fi
        for t in "$work"/save/.big.simplicia.simplicia-tmp-*.json; do
            [ -e "$t" ] || continue
            killed_mid=$((killed_mid + 1))
            case "$t" in
                *"-tmp-$pid.json") rm -f "$t" ;;
                *) fail "save $i: temporary $t does not carry the killed process id $pid" ;;
            esac
        done
    done
    echo "test_kill: save: $iterations kills, $killed_mid inside a save (temporary present)"
fi

# --- export ---------------------------------------------------------------------------------------------------
# check_temps DIR PID: every simplicia temporary in DIR carries PID; they are then removed.
check_temps() {
    local dir=$1 pid=$2 t
    for t in "$dir"/.*.simplicia-tmp-*; do
        [ -e "$t" ] || continue
        case "$t" in
            *".simplicia-tmp-$pid."*) rm -f "$t" ;;
            *) fail "temporary $t does not carry the killed process id $pid" ;;
        esac
    done
}

mkdir -p "$work/mp4" "$work/seq"
complete_mp4=0
for i in $(seq 1 "$iterations"); do
    out="$work/mp4/clip.mp4"
    rm -f "$out"
    "$bin" render "$example" -o "$out" --backend cpu --quiet >/dev/null 2>"$work/mp4/err" &
    pid=$!
    sleep "$(delay 100 1500)"
    kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
    rc=$?
    if [ -e "$out" ]; then
        # Only a finished render may leave the file, and then it is whole.
        frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames \
            -of csv=p=0 "$out" 2>/dev/null)
        if [ "$rc" -eq 0 ] && [ "$frames" = "91" ]; then
            complete_mp4=$((complete_mp4 + 1))
            pass
        else
            fail "mp4 $i: $out stands after SIGKILL (exit $rc, $frames frames)"
        fi
    else
        pass
    fi
    check_temps "$work/mp4" "$pid"
done
echo "test_kill: mp4: $iterations kills ($complete_mp4 renders had finished first)"

stood=0
for i in $(seq 1 "$iterations"); do
    rm -f "$work"/seq/frame_*.png # each kill's frames are judged on their own
    "$bin" render "$example" -o "$work/seq/frame_%04d.png" --backend cpu --quiet >/dev/null 2>"$work/seq/err" &
    pid=$!
    sleep "$(delay 100 1500)"
    kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
    # Every frame file present is a whole PNG of the canvas size that decodes (its size and its pixels' statistics,
    # in one oiiotool run).
    for f in "$work"/seq/frame_*.png; do
        [ -e "$f" ] || continue
        stood=$((stood + 1))
        info=$(oiiotool --info -v --stats "$f" 2>&1)
        if ! grep -q "512 x  600" <<<"$info"; then
            fail "seq $i: $f is not a whole 512x600 image"
        elif ! grep -q "Stats Avg" <<<"$info"; then
            fail "seq $i: $f does not decode"
        fi
    done
    check_temps "$work/seq" "$pid"
    pass
done
echo "test_kill: png sequence: $iterations kills, $stood frames stood after them"

# After all that, a full render still works and leaves no temporary.
if "$bin" render "$example" -o "$work/mp4/final.mp4" --backend cpu --quiet && [ -s "$work/mp4/final.mp4" ] &&
    ! ls -a "$work/mp4" | grep -q simplicia-tmp; then
    pass
else
    fail "a full render after the kills failed or left a temporary"
fi

# A stale temporary of a process that is gone is cleared by the next render into that folder (render's planning
# calls removeStaleTemporaries, src/core/file_io.h); a live process's temporary is kept.
sleep 30 &
live=$!
dead=$(sh -c 'echo $$')
: >"$work/mp4/.old.simplicia-tmp-$dead.mp4"
: >"$work/mp4/.busy.simplicia-tmp-$live.mp4"
"$bin" render "$src/examples/hopper_caricature.simplicia.json" -o "$work/mp4/still.png" --backend cpu --quiet
if [ -e "$work/mp4/.old.simplicia-tmp-$dead.mp4" ]; then
    fail "a stale temporary (dead process $dead) was not cleared"
elif [ ! -e "$work/mp4/.busy.simplicia-tmp-$live.mp4" ]; then
    fail "a live process's temporary was removed"
else
    pass
fi
kill "$live" 2>/dev/null
wait "$live" 2>/dev/null
rm -f "$work/mp4/.busy.simplicia-tmp-$live.mp4"

# --- unwritable folder and full disk -------------------------------------------------------------------------
# expect_refused NAME DIR -- CMD...: exit 2 (or 1 when $allow_internal is set: a write that fails midway is
# reported as an internal failure by the video path), one line on stderr, DIR unchanged (no output, no temporary).
allow_internal=""
# listing DIR: what is in DIR, names and sizes (not the folder's own mtime, which a created-and-removed temporary
# moves, so a plain `ls -la` differs whenever the minute turns during the command).
listing() {
    find "$1" -mindepth 1 -printf '%P %s %y\n' | sort
}
expect_refused() {
    local name=$1 dir=$2
    shift 3
    local before after rc lines
    before=$(listing "$dir")
    "$@" >"$work/refused.out" 2>"$work/refused.err"
    rc=$?
    after=$(listing "$dir")
    lines=$(wc -l <"$work/refused.err")
    if [ "$rc" -ne 2 ] && { [ -z "$allow_internal" ] || [ "$rc" -ne 1 ]; }; then
        fail "$name: exit $rc, expected 2: $(head -c 400 "$work/refused.err")"
    elif [ "$lines" -ne 1 ]; then
        fail "$name: $lines lines on stderr: $(head -c 400 "$work/refused.err")"
    elif [ "$before" != "$after" ]; then
        fail "$name: the folder changed: $after"
    else
        pass
    fi
}

runas=""
if [ "$(id -u)" -eq 0 ] && command -v setpriv >/dev/null; then
    runas="setpriv --reuid=65534 --regid=65534 --clear-groups"
fi
if [ -n "$runas" ] || [ "$(id -u)" -ne 0 ]; then
    ro="$work/readonly"
    mkdir -p "$ro/out"
    cp -r "$src/examples/." "$ro/"
    chmod -R a+rX "$ro"
    chmod 0555 "$ro/out"
    chmod a+x "$work" "$(dirname "$work")" 2>/dev/null
    # The folders above WORK_DIR must be searchable by nobody; when they are not, say so and skip.
    if $runas test -r "$ro/hopper_animated.simplicia.json"; then
        expect_refused "readonly png" "$ro/out" -- $runas "$bin" render "$ro/hopper_caricature.simplicia.json" -o "$ro/out/still.png" --backend cpu
        expect_refused "readonly mp4" "$ro/out" -- $runas "$bin" render "$ro/hopper_animated.simplicia.json" -o "$ro/out/clip.mp4" --backend cpu
        expect_refused "readonly seq" "$ro/out" -- $runas "$bin" render "$ro/hopper_animated.simplicia.json" -o "$ro/out/frame_%04d.png" --backend cpu --frames 0-2
    else
        echo "test_kill: skipped the read-only folder test: nobody cannot read $ro"
    fi
fi

full="$work/full"
mkdir -p "$full"
if [ "$(id -u)" -eq 0 ] && mount -t tmpfs -o size=1m tmpfs "$full" 2>/dev/null; then
    # 1 MiB, 960 KiB of it taken: the video (about 330 KB), a 1200x1200 still (a 270 KB JPEG, more in the other
    # formats) and the project do not fit.
    dd if=/dev/zero of="$full/filler" bs=1k count=960 2>/dev/null
    allow_internal=1
    expect_refused "full disk mp4" "$full" -- "$bin" render "$example" -o "$full/clip.mp4" --backend cpu --quiet
    for ext in tif png jpg exr; do
        expect_refused "full disk $ext" "$full" -- "$bin" render "$src/examples/hopper_caricature.simplicia.json" -o "$full/still.$ext" --size 1200x1200 --backend cpu --quiet
        # The message says why (a full disk), not only that the write failed.
        grep -q "No space left on device" "$work/refused.err" && pass || fail "full disk $ext: $(cat "$work/refused.err")"
    done
    # the save path: a project too big for the disk
    if [ -x "$save_loop" ]; then
        before=$(listing "$full")
        timeout 300 "$save_loop" "$full/big.simplicia.json" >/dev/null 2>"$work/full.err"
        rc=$?
        after=$(listing "$full")
        if [ "$rc" -eq 1 ] && grep -q "cannot write project file" "$work/full.err" && [ "$before" = "$after" ]; then
            pass
        else
            fail "full disk save: exit $rc, $(cat "$work/full.err"), left: $after"
        fi
        rm -f "$full/filler"
    fi
    allow_internal=""
    umount "$full"
else
    echo "test_kill: skipped the full-disk test: cannot mount a tmpfs here (not root, or no CAP_SYS_ADMIN)"
fi

echo "test_kill: $passes passed, $failures failed ($iterations iterations per scenario)"
[ "$failures" -eq 0 ]
