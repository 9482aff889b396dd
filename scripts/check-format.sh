#!/usr/bin/env bash
# The format check: every tracked C++ file (src, ui, tests, bench) is as clang-format 14 writes it with the
# project's .clang-format. Prints the files that differ and how to fix them; exit 1 if any does.
#   bash scripts/check-format.sh          check
#   bash scripts/check-format.sh --fix    rewrite the files in place
set -euo pipefail
cd "$(dirname "$0")/.."
tool=$(command -v clang-format-14 || true)
if [ -z "$tool" ]; then
    echo "check-format: clang-format is missing (scripts/setup.sh installs it)" >&2
    exit 1
fi
mapfile -t files < <(git ls-files 'src/*.cpp' 'src/*.h' 'src/*.inc' 'ui/*.cpp' 'ui/*.h' 'tests/*.cpp' 'tests/*.h' \
    'bench/*.cpp' 'bench/*.h')
if [ "${1:-}" = "--fix" ]; then
    "$tool" -i --style=file "${files[@]}"
    exit 0
fi
bad=0
for f in "${files[@]}"; do
    if ! "$tool" --style=file "$f" | cmp -s - "$f"; then
        echo "check-format: $f is not formatted (bash scripts/check-format.sh --fix)" >&2
        bad=$((bad + 1))
    fi
done
if [ "$bad" -gt 0 ]; then
    echo "check-format: $bad of ${#files[@]} files differ from .clang-format" >&2
    exit 1
fi
echo "check-format: ${#files[@]} files formatted"
