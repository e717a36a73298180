#!/usr/bin/env bash
# Time per Newton iteration of a cantilever of 10..10,000 quadratic rod elements, split into
# assembly and factorisation (KLU and UMFPACK), and its growth with size. Not a CI gate.
# Usage: scripts/bench_rod_newton.sh [build-dir] [--aligned] [--reuse] [elements...]
# (--aligned: the original axis-aligned set-up; --reuse: modified Newton; threads: OMP_NUM_THREADS)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build-bench}"
shift || true
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --target bench_rod_newton -j"$(nproc)" >/dev/null
"$build/bin/bench_rod_newton" "$@"
