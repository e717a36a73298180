#!/usr/bin/env bash
# The library tests (psy, giraffe, coupling) built with AddressSanitizer and
# UndefinedBehaviorSanitizer in ./build-sanitize (-O1 -g1) and run as CTest label `sanitize`.
# Any finding (memory error, leak, signed overflow, misaligned access...) aborts its test.
# Builds the libraries, the three test executables and the two executables (for a short fuzz
# pass of checks and runs at the end). CI runs it after run-tests.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh  # the packages (and the Release build the CLI tests use)
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRANULAR_RODS_SANITIZE=ON >/dev/null
if ! cmake --build build-sanitize -j"$jobs" --target test_psy test_giraffe test_coupling psy_exe giraffe_exe \
     >build-sanitize/build.log 2>&1; then
  grep -E "error|Error" build-sanitize/build.log | head -n 30
  echo "run-sanitized-tests: the build failed; the full log is build-sanitize/build.log"
  exit 1
fi
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export OMP_WAIT_POLICY=passive
ctest --test-dir build-sanitize --output-on-failure -j"$jobs" -L sanitize
# A short fuzz pass through the sanitized executables: --check of mutants, short runs, restarts
# of damaged checkpoints and faulty output targets (HDF5's own allocations at exit are not ours:
# no leak check here).
ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 /usr/bin/python3 tests/cli/fuzz_cases.py build-sanitize/bin \
  --mutants 80 --runs 6 --faults 4 --seed 29
