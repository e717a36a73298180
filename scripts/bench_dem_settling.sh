#!/usr/bin/env bash
# DEM settling benchmark (/work/shared/bench/dem-settling): psy and LIGGGHTS on the same
# initial states, in the same invocation, serial. Prints particle-steps/s of both, their ratio
# and the peak memory of each process (/usr/bin/time -v). Not a CI gate.
#
# Usage: scripts/bench_dem_settling.sh [SIZES...]    SIZES from 1k 10k 50k (default: all)
# Env:   BENCH_DIR (default /work/shared/bench/dem-settling), NSTEPS (default 5000),
#        BUILD_DIR (default build-psy), LIGGGHTS (default liggghts).
# psy runs through scripts/bench_dem_driver.cpp, which builds the scene of to_case.py as a
# SceneDef directly (no case-file parsing or result writing). Rates are N x steps over the
# whole process of each code (setup included, as in the README's peer table), once over wall
# time and once over CPU time (user + sys from /usr/bin/time): on a shared, loaded machine
# the CPU-time rate is the fairer comparison, the wall-time one what a user waits.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BENCH_DIR=${BENCH_DIR:-/work/shared/bench/dem-settling}
NSTEPS=${NSTEPS:-5000}
BUILD_DIR=${BUILD_DIR:-$ROOT/build-psy}
LIGGGHTS=${LIGGGHTS:-liggghts}
SIZES=("$@")
[ ${#SIZES[@]} -eq 0 ] && SIZES=(1k 10k 50k)
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

command -v "$LIGGGHTS" >/dev/null || { echo "LIGGGHTS not found ($LIGGGHTS)" >&2; exit 1; }
cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD_DIR" --target psy -j2 >/dev/null
LIB=$(find "$BUILD_DIR" -name libpsy.a | head -1)
EIGEN=$(pkg-config --cflags eigen3 2>/dev/null || echo -I/usr/include/eigen3)
# shellcheck disable=SC2086
g++ -std=c++20 -O3 -DNDEBUG -fopenmp -I"$ROOT/psy/include" $EIGEN \
    "$ROOT/scripts/bench_dem_driver.cpp" "$LIB" -o "$WORK/driver"

field() { awk -F': ' -v k="$2" '$1 ~ k {print $2}' "$1"; }
cpu_s() { awk -v u="$(field "$1" "User time")" -v s="$(field "$1" "System time")" 'BEGIN {print u + s}'; }
wall_s() { field "$1" "Elapsed" | awk -F: '{t = 0; for (i = 1; i <= NF; i++) t = 60 * t + $i; print t}'; }
peak_mb() { awk -v k="$(field "$1" "Maximum resident")" 'BEGIN {printf "%.0f", k / 1024}'; }
rate() { awk -v n="$1" -v s="$NSTEPS" -v t="$2" 'BEGIN {printf "%.3g", n * s / t}'; }

printf "%-6s | %-21s %5s | %-21s %5s | %-11s\n" "" "psy [p-steps/s]" "" "LIGGGHTS [p-steps/s]" "" "psy/LIGGGHTS"
printf "%-6s | %10s %10s %5s | %10s %10s %5s | %5s %5s\n" N wall cpu MB wall cpu MB wall cpu
for size in "${SIZES[@]}"; do
  case $size in
    1k)  dims=(10 10 10); L=0.12 ;;
    10k) dims=(25 25 16); L=0.30 ;;
    50k) dims=(50 50 20); L=0.60 ;;
    *) echo "unknown size $size" >&2; exit 2 ;;
  esac
  lat=$WORK/lat$size
  /usr/bin/python3 "$BENCH_DIR/gen_lattice.py" "${dims[@]}" "$lat" >/dev/null
  n=$((dims[0] * dims[1] * dims[2]))

  OMP_NUM_THREADS=1 /usr/bin/time -v "$WORK/driver" "$lat.txt" $L $L "$NSTEPS" \
    >"$WORK/psy$size.out" 2>"$WORK/psy$size.time"
  (cd "$BENCH_DIR" && /usr/bin/time -v "$LIGGGHTS" -in liggghts/bench.in -var data "$lat.data" \
      -var lx $L -var ly $L -var nsteps "$NSTEPS" -var ntail 0 -var thermo "$NSTEPS" \
      -var post liggghts/post_none.in -var final "$WORK/final" -log none -screen none \
      -nocite) 2>"$WORK/lig$size.time"

  pw=$(rate $n "$(wall_s "$WORK/psy$size.time")"); pc=$(rate $n "$(cpu_s "$WORK/psy$size.time")")
  lw=$(rate $n "$(wall_s "$WORK/lig$size.time")"); lc=$(rate $n "$(cpu_s "$WORK/lig$size.time")")
  printf "%-6s | %10s %10s %5s | %10s %10s %5s | %5.2f %5.2f\n" "$n" "$pw" "$pc" \
    "$(peak_mb "$WORK/psy$size.time")" "$lw" "$lc" "$(peak_mb "$WORK/lig$size.time")" \
    "$(awk -v a="$pw" -v b="$lw" 'BEGIN {print a / b}')" "$(awk -v a="$pc" -v b="$lc" 'BEGIN {print a / b}')"
  sed 's/^/    /' "$WORK/psy$size.out"
done
