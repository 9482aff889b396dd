#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer (+ LeakSanitizer): configures build-asan/
# (RelWithDebInfo with -g1, -DSIMPLICIA_SANITIZE=address,undefined), builds, and runs every ctest test (unit tests,
# GL unit tests on Mesa's llvmpipe, the editor's Xvfb sessions, the CLI, kill, package, hostile and faces scripts,
# the fuzz corpus replays) with every report fatal. Nothing is excluded. Extra arguments go to ctest (e.g. -R core).
# scripts/test.sh runs this after the normal suite. docs/release.md has the coverage, the suppressions and the
# wall times.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
root=$(pwd)
jobs=$(nproc)
if [ "$jobs" -gt 2 ]; then jobs=2; fi

# RelWithDebInfo with -g1 rather than -g: line tables and inlined frames (all that a sanitizer report prints) without
# the variables' debug information, which is about a quarter of the compile time (cmd_render.cpp: 32 s instead of
# 42 s of CPU) and half the object size.
build_start=$(date +%s)
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
    -DSIMPLICIA_WERROR=ON -DSIMPLICIA_SANITIZE=address,undefined -DSIMPLICIA_BUILD_BENCH=OFF >/dev/null
cmake --build build-asan -j"$jobs"

supp="$root/tests/sanitizer-suppressions"
# keep_loaded.so (tests/sanitizer-suppressions/keep_loaded.c): in a process that carries ASan, dlclose() leaves the
# library mapped. Mesa dlcloses its DRI driver (swrast_dri.so, llvmpipe) in eglTerminate and at glvnd's teardown,
# before LeakSanitizer's check at exit; the driver's globals then vanish, the memory they pointed to (llvmpipe's
# u_mmInit heap) is reported as leaked, and its allocation frames show as "<unknown module>", which no
# suppression can name. Kept mapped, the driver's globals are scanned like any library's and its frames are named.
# Other processes (bash, python3, ffmpeg, Xvfb, ...) get the real dlclose. It is preloaded into every process of
# the run, so ASan's check that its runtime comes first in the library list is off (verify_asan_link_order=0):
# the preload defines dlclose only, nothing that ASan intercepts.
"${CC:-cc}" -O2 -Wall -Wextra -Werror -shared -fPIC -o build-asan/keep_loaded.so "$supp/keep_loaded.c" -ldl
export LD_PRELOAD="$root/build-asan/keep_loaded.so${LD_PRELOAD:+:$LD_PRELOAD}"
echo "test-sanitize: build took $(( $(date +%s) - build_start )) s"

# detect_leaks: LSan at exit; halt_on_error/abort: the first report fails the test. Stack-use-after-return
# detection is off: it makes every frame a heap allocation and doubles the run time for a class of bug that
# the rest of ASan's checks and the review of lambdas capturing by reference cover here. The fast (frame-pointer)
# unwinder stays on for malloc: the slow one (fast_unwind_on_malloc=0) deadlocks at the first GL draw, in libgcc's
# _Unwind_Find_FDE under LLVM's registerEHFrames (the unwinder's lock is held while it mallocs, and ASan's malloc
# unwinds again), so its deeper stacks are not available with llvmpipe.
# intercept_tls_get_addr=0: GCC 12's runtime, in its __tls_get_addr interceptor, takes a dynamic TLS block whose
# address is 16 bytes past a 4 KiB boundary for a glibc <= 2.18 block and reads its "header" (the 16 bytes
# before it, under ASan the allocator's own chunk header) as the block's start and size; LeakSanitizer's
# tracer then scans that range at exit and dies ("Tracer caught signal 11", seen once in a GL unit test:
# libLLVM and Mesa use dynamic TLS). Without the interceptor, dynamic TLS blocks (heap chunks that the
# thread's DTV points to) are still scanned through the heap's reachability.
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=1:strict_string_checks=1:check_initialization_order=1:detect_stack_use_after_return=0:allocator_may_return_null=0:verify_asan_link_order=0:intercept_tls_get_addr=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$supp/ubsan.supp"
# print_suppressions=0: the CLI tests count the lines on stderr.
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"

# The kill tests under ASan: 5 kills per scenario instead of 20 (the normal suite runs the 20 that test the file
# protocol; here the point is the save, export and clean-up code under the sanitizers, and each ASan kill costs
# about 9 s in the save scenario: 3.5 s to the first save, 5 s for the check), and kill delays 3x as long, since
# an ASan process starts and renders about 3x slower (hopper_animated to MP4: 6.6 s vs 2.1 s) and the usual 0.1-1.5 s
# would mostly kill it before its first frame.
export SIMPLICIA_KILL_ITERATIONS="${SIMPLICIA_KILL_ITERATIONS:-5}"
export SIMPLICIA_KILL_DELAY_SCALE="${SIMPLICIA_KILL_DELAY_SCALE:-3}"

start=$(date +%s)
cd build-asan
status=0
ctest --output-on-failure -j"$jobs" --timeout 1800 "$@" || status=$?
echo "test-sanitize: ctest took $(( $(date +%s) - start )) s (status $status)"
exit "$status"
