#!/usr/bin/env bash
# The second README command: install, build, check the format (scripts/check-format.sh, .clang-format), and run the
# whole test suite; then the same suite under
# AddressSanitizer + UndefinedBehaviorSanitizer (scripts/test-sanitize.sh, build-asan/), then a short bounded
# AFL++ run of each fuzz target (tests/fuzz/run.sh, build-fuzz/; SIMPLICIA_FUZZ_SECONDS per target, default 60).
# SIMPLICIA_SKIP_SANITIZE=1 / SIMPLICIA_SKIP_FUZZ=1 leave those out (for a quick local run; CI runs everything).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
bash scripts/check-format.sh
(cd build && ctest --output-on-failure -j"$(nproc)" --timeout 900)
if [ "${SIMPLICIA_SKIP_SANITIZE:-0}" != "1" ]; then
    bash scripts/test-sanitize.sh
fi
if [ "${SIMPLICIA_SKIP_FUZZ:-0}" != "1" ]; then
    bash tests/fuzz/run.sh "${SIMPLICIA_FUZZ_SECONDS:-60}"
fi
