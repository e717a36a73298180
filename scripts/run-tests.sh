#!/usr/bin/env bash
# Sets everything up (scripts/setup.sh) and runs the whole test suite with CTest.
# Pass a label to run one library's tests only: scripts/run-tests.sh psy|giraffe|coupling|cli|python|mpi
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
jobs=$(nproc 2>/dev/null || echo 2)
label=()
[ $# -gt 0 ] && label=(-L "$1")
ctest --test-dir build --output-on-failure -j"$jobs" "${label[@]}"
