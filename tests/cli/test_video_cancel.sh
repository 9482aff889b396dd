#!/usr/bin/env bash
# Cancellation (SIGINT / SIGTERM: exit 130, nothing at the output path, no temporary file) and errors before work.
# usage: bash test_video_cancel.sh SIMPLICIA SOURCE_DIR WORK_DIR
set -uo pipefail
SIMPLICIA=$1 SRC=$2 WORK=$3
source "$SRC/tests/cli/video_lib.sh"
rm -rf "$WORK" && mkdir -p "$WORK/seq" && cd "$WORK" || exit 1
EX="$SRC/examples/hopper_animated.simplicia.json"

# wait until the render has started (progress lines are off a terminal every 5 s, so watch for the temp file)
wait_for() { # glob, seconds
    for _ in $(seq 1 $(($2 * 10))); do
        compgen -G "$1" >/dev/null && return 0
        sleep 0.1
    done
    return 1
}

for sig in INT TERM; do
    "$SIMPLICIA" render "$EX" -o "cancel_$sig.mp4" --fps 240 -q &
    pid=$!
    wait_for ".cancel_$sig.simplicia-tmp-*.mp4" 60 || fail "SIG$sig: the render did not start"
    sleep 0.5
    start=$(date +%s.%N)
    kill -"$sig" "$pid"
    wait "$pid"
    rc=$?
    took=$(python3 -c "print(f'{$(date +%s.%N) - $start:.2f}')")
    expect_eq "SIG$sig exit status" "$rc" 130
    echo "SIG$sig: stopped after $took s"
    [[ -e "cancel_$sig.mp4" ]] && fail "SIG$sig: the output file exists"
    compgen -G ".cancel_$sig.simplicia-tmp-*" >/dev/null && fail "SIG$sig: temporary file left: $(ls -a | grep tmp)"
done

# a cancelled sequence keeps the frames it finished, and no partial frame
"$SIMPLICIA" render "$EX" -o seq/f_%04d.png --fps 240 -q &
pid=$!
wait_for "seq/f_0002.png" 120 || fail "sequence: no frames"
kill -INT "$pid"
wait "$pid"
expect_eq "sequence cancel exit" "$?" 130
n=$(ls seq | grep -c '^f_.*\.png$')
((n >= 3 && n < 721)) || fail "sequence cancel: $n frames kept"
ls -a seq | grep -q simplicia-tmp && fail "sequence cancel: temporary frame left"
echo "sequence cancelled with $n finished frames kept"

# errors before work: exit 2, one line, nothing written
check_error() { # description, expected text, args...
    local what=$1 text=$2
    shift 2
    "$SIMPLICIA" render "$EX" "$@" >out.txt 2>err.txt
    local rc=$?
    expect_eq "$what: exit" "$rc" 2
    [[ $(wc -l <err.txt) -eq 1 ]] || fail "$what: expected one line on stderr, got: $(cat err.txt)"
    grep -q -- "$text" err.txt || fail "$what: message lacks '$text': $(cat err.txt)"
}
check_error "unknown extension" "unknown output format" -o clip.xyz
check_error "missing folder" "does not exist" -o nowhere/clip.mp4
chmod 555 seq && touch seq/probe 2>/dev/null && { rm -f seq/probe; echo "(running as a user that ignores permissions: skipping the unwritable check)"; } ||
    check_error "unwritable folder" "not writable" -o seq/clip.mp4
chmod 755 seq
check_error "frame range outside" "outside the clip" -o clip.mp4 --frames 80-91
check_error "reversed frame range" "outside the clip" -o clip.mp4 --frames 5-2
echo "not audio" >noise.txt
check_error "unreadable audio" "--audio" -o clip.mp4 --audio noise.txt
check_error "missing audio" "--audio" -o clip.mp4 --audio missing.wav
check_error "frames on a still" "--frames" -o still.png --frames 0-3
[[ -e clip.mp4 || -e clip.xyz ]] && fail "an error left an output file"
ls -a | grep -q simplicia-tmp && fail "an error left a temporary file"
finish
