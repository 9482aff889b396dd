#!/usr/bin/env bash
# Coverage-guided fuzzing with AFL++ under GCC (Debian's afl++; afl-g++ classic instrumentation, since the
# packaged GCC plugin of afl-g++-fast does not load with Debian 12's current GCC build).
#   bash tests/fuzz/run.sh [SECONDS] [TARGET...]     default: 60 s each for the targets project and field
# Configures build-fuzz/ with afl-g++, builds the fuzz targets, runs afl-fuzz on each for SECONDS from the seed
# corpus tests/fuzz/corpus/<target>/, prints executions, corpus size, crashes and hangs, and exits non-zero if
# any crash or hang was found (the inputs are in build-fuzz/findings/<target>/default/{crashes,hangs}; replay
# one with build/tests/fuzz/simplicia_fuzz_<target> FILE). docs/release.md has the longer run.
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-60}
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then targets=(project field); fi
if ! command -v afl-fuzz >/dev/null || ! command -v afl-g++ >/dev/null; then
    echo "fuzz: afl++ is not installed (scripts/setup.sh installs it)" >&2
    exit 1
fi
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=afl-g++ \
    -DSIMPLICIA_BUILD_BENCH=OFF >/dev/null
for t in "${targets[@]}"; do
    AFL_QUIET=1 cmake --build build-fuzz -j2 --target "simplicia_fuzz_$t" >/dev/null
done

# No UI, no CPU pinning (the machine is shared), and no need for core dumps to be piped (core_pattern).
export AFL_NO_UI=1 AFL_SKIP_CPUFREQ=1 AFL_NO_AFFINITY=1 AFL_I_DONT_CARE_ABOUT_MISSING_CRASHES=1
export AFL_SKIP_CRASHES=1 AFL_NO_WARN_INSTABILITY=1
status=0
for t in "${targets[@]}"; do
    out="build-fuzz/findings/$t"
    rm -rf "$out"
    mkdir -p "$out"
    # -t 2000: an input taking over 2 s is a hang; -m none: the field target's cache may take a few MB.
    afl-fuzz -V "$seconds" -t 2000 -m none -i "tests/fuzz/corpus/$t" -o "$out" -- "build-fuzz/tests/fuzz/simplicia_fuzz_$t" \
        >"$out/afl.log" 2>&1 || { echo "fuzz: afl-fuzz failed for $t:"; tail -20 "$out/afl.log"; status=1; continue; }
    stats="$out/default/fuzzer_stats"
    get() { awk -F' *: *' -v k="$1" '$1 == k { print $2 }' "$stats"; }
    crashes=$(find "$out/default/crashes" -type f -name 'id:*' | wc -l)
    hangs=$(find "$out/default/hangs" -type f -name 'id:*' | wc -l)
    echo "fuzz: $t: $(get run_time) s, $(get execs_done) execs ($(get execs_per_sec)/s), corpus $(get corpus_count)," \
        "edges $(get edges_found), crashes $crashes, hangs $hangs"
    if [ "$crashes" -ne 0 ] || [ "$hangs" -ne 0 ]; then
        echo "fuzz: $t: findings in $out/default/crashes and hangs"
        status=1
    fi
done
exit "$status"
