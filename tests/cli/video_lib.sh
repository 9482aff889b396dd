# Shared by the tests/cli/test_video*.sh scripts: `source` it after setting SIMPLICIA, SRC and WORK.
# Each check prints what failed and counts it; `finish` exits non-zero when any failed.
FAILURES=0
fail() {
    echo "FAIL: $*" >&2
    FAILURES=$((FAILURES + 1))
}
expect_eq() { # what actual expected
    if [[ "$2" != "$3" ]]; then fail "$1: got '$2', expected '$3'"; else echo "ok: $1 = $2"; fi
}
probe() { # file entry (e.g. stream=codec_name) [stream selector]
    ffprobe -v error -select_streams "${3:-v:0}" -show_entries "$2" -of default=noprint_wrappers=1:nokey=1 "$1" | head -1
}
finish() {
    if ((FAILURES > 0)); then
        echo "$FAILURES check(s) failed" >&2
        exit 1
    fi
    echo "all checks passed"
}
