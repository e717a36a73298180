#!/usr/bin/env bash
# psy on 1 and on 2 MPI ranks (psy/include/psy/domain/distributed_world.hpp) on the DEM
# settling deck (scripts/bench/dem_settling: lattice.py, case.py), the psy
# executable with one OpenMP thread per rank and no result file, REPEAT runs alternated;
# medians of wall and CPU time (/usr/bin/time), the speed-up of 2 ranks over 1 and psy's cost
# line of the last 2-rank run (communication share, load imbalance). Not a CI gate.
#
# Usage: scripts/bench_mpi_settling.sh [SIZES...]    SIZES from 10k 50k 200k 648k (default 50k 200k)
# Env:   NSTEPS (default 1000),
#        REPEAT (default 3), BUILD_DIR (default build), RANKS (default 2), FRAMES (1: the runs
#        write a result file with a frame every 5 steps, and the cost line gives the time of
#        each frame's gather to rank 0; default 0: no result file)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
DECK=$ROOT/scripts/bench/dem_settling
REPEAT=${REPEAT:-3}
NSTEPS=${NSTEPS:-1000}
RANKS=${RANKS:-2}
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
SIZES=("$@")
[ ${#SIZES[@]} -eq 0 ] && SIZES=(50k 200k)
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
PSY=$BUILD_DIR/bin/psy
# ranks waiting in MPI yield their core instead of spinning on it (Open MPI's mpi_yield_when_idle)
LAUNCH=(mpirun -np "$RANKS" --bind-to none --mca mpi_yield_when_idle 1)
[ "$(id -u)" -eq 0 ] && LAUNCH+=(--allow-run-as-root)
[ "$RANKS" -gt "$(nproc)" ] && LAUNCH+=(--oversubscribe)

field() { awk -F': ' -v k="$2" '$1 ~ k {print $2}' "$1"; }
cpu_s() { awk -v u="$(field "$1" "User time")" -v s="$(field "$1" "System time")" 'BEGIN {print u + s}'; }
wall_s() { field "$1" "Elapsed" | awk -F: '{t = 0; for (i = 1; i <= NF; i++) t = 60 * t + $i; print t}'; }
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}'; }

echo "psy, 1 rank against $RANKS ranks (one thread each), $NSTEPS steps, median of $REPEAT alternated runs"
echo "load average at the start: $(cut -d' ' -f1-3 /proc/loadavg)"
printf "%-6s | %9s %9s | %9s %9s | %7s %7s\n" N "1 wall" "1 cpu" "$RANKS wall" "$RANKS cpu" "x wall" "x cpu"
for size in "${SIZES[@]}"; do
  case $size in
    10k)  dims=(25 25 16);   L=0.30 ;;
    50k)  dims=(50 50 20);   L=0.60 ;;
    200k) dims=(100 100 20); L=1.2 ;;
    648k) dims=(180 180 20); L=2.16 ;;
    *) echo "unknown size $size" >&2; exit 2 ;;
  esac
  /usr/bin/python3 "$DECK/lattice.py" "${dims[@]}" "$WORK/lat$size" >/dev/null
  /usr/bin/python3 "$DECK/case.py" "$WORK/lat$size.txt" $L $L "$NSTEPS" "$WORK/case$size.json"
  out=(--no-output)
  [ "${FRAMES:-0}" = 1 ] && out=(-o "$WORK/out.h5" --set /time/output_interval=2.5e-4)
  sw=(); sc=(); mw=(); mc=()
  for r in $(seq "$REPEAT"); do
    /usr/bin/time -v "$PSY" --threads 1 --quiet "${out[@]}" "$WORK/case$size.json" \
      >/dev/null 2>"$WORK/one.time"
    /usr/bin/time -v "${LAUNCH[@]}" "$PSY" --threads 1 --quiet "${out[@]}" "$WORK/case$size.json" \
      >"$WORK/many.out" 2>"$WORK/many.time"
    sw+=("$(wall_s "$WORK/one.time")"); sc+=("$(cpu_s "$WORK/one.time")")
    mw+=("$(wall_s "$WORK/many.time")"); mc+=("$(cpu_s "$WORK/many.time")")
  done
  a=$(median "${sw[@]}"); b=$(median "${sc[@]}"); c=$(median "${mw[@]}"); d=$(median "${mc[@]}")
  printf "%-6s | %9s %9s | %9s %9s | %7s %7s\n" "$size" "$a" "$b" "$c" "$d" \
    "$(awk -v x="$a" -v y="$c" 'BEGIN {printf "%.2f", x / y}')" \
    "$(awk -v x="$b" -v y="$d" 'BEGIN {printf "%.2f", x / y}')"
  echo "    load average $(cut -d' ' -f1 /proc/loadavg); $(grep '^cost:' "$WORK/many.out" || true)"
done
