#!/usr/bin/env bash
# Configures and builds Simplicia (Release) into build/ after installing what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSIMPLICIA_WERROR=ON "$@" >/dev/null
cmake --build build -j"$(nproc)"
