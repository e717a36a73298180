#!/usr/bin/env bash
# DEM settling benchmark (the deck of scripts/bench/dem_settling): psy and LIGGGHTS on the same
# initial states, in the same invocation, serial (or THREADS: psy on THREADS OpenMP threads,
# LIGGGHTS on THREADS MPI ranks through Debian's openmpi mpirun). psy runs twice on each deck:
# through the benchmark driver (the engine alone) and as the `psy` executable on the deck's
# case file (case.py: case reading, set-up, the energy guard, the health check, the automatic
# checkpoints and the result file, at the case's defaults). Prints particle-steps/s of each,
# both ratios against LIGGGHTS, the executable's CPU time over the driver's, and the peak
# memory of each process (/usr/bin/time -v), in MB and in bytes per grain.
# Each size runs REPEAT times, driver, executable and LIGGGHTS alternated; the table gives the
# medians, and the lines under each row the CPU ratio of each alternated triple with its median.
# Not a CI gate.
#
# Usage: scripts/bench_dem_settling.sh [SIZES...]    SIZES from 1k 10k 50k 200k 1M
#        (default: 1k 10k 50k 200k 1M)
# Env:   BENCH_DIR (default scripts/bench/dem_settling), NSTEPS (default per size: 5000
#        up to 50k, 2000 at 200k, 1000 at 1M: the large beds are then still falling onto
#        the floor, so they have fewer contacts per grain; the line under each row says how
#        many), REPEAT (default 3), BUILD_DIR (default build-psy), LIGGGHTS (default liggghts),
#        THREADS (default 1), CSV (also write the table to this file), SPATIAL_ORDER (on, off:
#        psy's grain order in memory; default automatic, see psy/src/reorder.cpp),
#        NEIGHBOR_SKIN (the driver's skin: auto, psy's automatic Verlet skin, or a skin in m;
#        default the deck's 2 mm, LIGGGHTS' skin; the executable runs the case as written,
#        whose skin is automatic).
# CSV rows end with the command that made them.
# With THREADS > 1 the CPU time is that of all threads or ranks together (busy waits included):
# its rate is per core-second; the wall-time rate is what a user waits, on a loaded machine
# mostly a measure of the other jobs.
# 200k = 100x100x20 grains in a 1.2 m box, 1M = 224x224x20 in 2.688 m (the 50k bed's depth).
# psy runs through scripts/bench_dem_driver.cpp, which builds the scene of case.py as a
# SceneDef directly (no case-file parsing or result writing). Rates are N x steps over the
# whole process of each code (setup included, as in psy/README.md's peer table), once over wall
# time and once over CPU time (user + sys from /usr/bin/time): on a shared, loaded machine
# the CPU-time rate is the fairer comparison, the wall-time one what a user waits.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BENCH_DIR=${BENCH_DIR:-$ROOT/scripts/bench/dem_settling}
REPEAT=${REPEAT:-3}
THREADS=${THREADS:-1}
CSV=${CSV:-}
BUILD_DIR=${BUILD_DIR:-$ROOT/build-psy}
LIGGGHTS=${LIGGGHTS:-liggghts}
SIZES=("$@")
[ ${#SIZES[@]} -eq 0 ] && SIZES=(1k 10k 50k 200k 1M)
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

if ! command -v "$LIGGGHTS" >/dev/null && [ "$LIGGGHTS" = liggghts ] && command -v apt-get >/dev/null; then
  echo "bench_dem_settling: installing Debian's liggghts" >&2  # the peer, as setup.sh installs the rest
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends liggghts >/dev/null
fi
command -v "$LIGGGHTS" >/dev/null || { echo "LIGGGHTS not found ($LIGGGHTS)" >&2; exit 1; }
LAUNCH=()
if [ "$THREADS" -gt 1 ]; then
  command -v mpirun >/dev/null || { echo "mpirun not found (Debian openmpi-bin)" >&2; exit 1; }
  LAUNCH=(mpirun -np "$THREADS" --bind-to none)
  [ "$(id -u)" -eq 0 ] && LAUNCH+=(--allow-run-as-root)
fi
cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD_DIR" --target psy psy_exe -j2 >/dev/null
EXE=$BUILD_DIR/bin/psy
COMMAND="BUILD_DIR=${BUILD_DIR#"$ROOT"/} REPEAT=$REPEAT THREADS=$THREADS${NSTEPS:+ NSTEPS=$NSTEPS}${NEIGHBOR_SKIN:+ NEIGHBOR_SKIN=$NEIGHBOR_SKIN}${SPATIAL_ORDER:+ SPATIAL_ORDER=$SPATIAL_ORDER} scripts/bench_dem_settling.sh $*"
LIB=$(find "$BUILD_DIR" -name libpsy.a | head -1)
EIGEN=$(pkg-config --cflags eigen3 2>/dev/null || echo -I/usr/include/eigen3)
# shellcheck disable=SC2086
g++ -std=c++20 -O3 -DNDEBUG -fopenmp -I"$ROOT/psy/include" $EIGEN \
    "$ROOT/scripts/bench_dem_driver.cpp" "$LIB" -o "$WORK/driver"

field() { awk -F': ' -v k="$2" '$1 ~ k {print $2}' "$1"; }
cpu_s() { awk -v u="$(field "$1" "User time")" -v s="$(field "$1" "System time")" 'BEGIN {print u + s}'; }
wall_s() { field "$1" "Elapsed" | awk -F: '{t = 0; for (i = 1; i <= NF; i++) t = 60 * t + $i; print t}'; }
peak_kb() { field "$1" "Maximum resident"; }
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}'; }
rate() { awk -v n="$1" -v s="$steps" -v t="$2" 'BEGIN {printf "%.3g", n * s / t / 1e6}'; }
per_grain() { awk -v k="$1" -v n="$2" 'BEGIN {printf "%.0f", k * 1024 / n}'; }

echo "particle-steps/s in millions (median of $REPEAT, psy's driver, psy's executable and LIGGGHTS alternated;" \
  "$THREADS thread(s) / MPI rank(s)); peak RSS of the largest process"
echo "load average at the start: $(cut -d' ' -f1-3 /proc/loadavg)"
[ -n "$CSV" ] && echo "N,steps,threads,psy_wall,psy_cpu,psy_MB,psy_B_per_grain,exe_wall,exe_cpu,exe_MB,liggghts_wall,liggghts_cpu,liggghts_MB,liggghts_B_per_grain,ratio_wall,ratio_cpu,exe_ratio_wall,exe_ratio_cpu,exe_over_driver_cpu,load,command" >"$CSV"
printf "%-8s %5s | %-23s | %-17s | %-17s %5s %5s | %-23s | %s\n" "" "" "psy driver [M p-st/s]" \
  "psy executable" "LIGGGHTS" "" "" "ratio driver, exe" "exe/driver"
printf "%-8s %5s | %8s %8s %5s | %8s %8s | %8s %8s %5s %5s | %5s %5s %5s %5s | %s\n" N steps wall cpu MB \
  wall cpu wall cpu MB B/gr wall cpu wall cpu cpu
for size in "${SIZES[@]}"; do
  case $size in
    1k)   dims=(10 10 10);   L=0.12;  default_steps=5000 ;;
    10k)  dims=(25 25 16);   L=0.30;  default_steps=5000 ;;
    50k)  dims=(50 50 20);   L=0.60;  default_steps=5000 ;;
    200k) dims=(100 100 20); L=1.2;   default_steps=2000 ;;
    1M)   dims=(224 224 20); L=2.688; default_steps=1000 ;;
    *) echo "unknown size $size" >&2; exit 2 ;;
  esac
  steps=${NSTEPS:-$default_steps}
  lat=$WORK/lat$size
  /usr/bin/python3 "$BENCH_DIR/lattice.py" "${dims[@]}" "$lat" >/dev/null
  n=$((dims[0] * dims[1] * dims[2]))
  /usr/bin/python3 "$BENCH_DIR/case.py" "$lat.txt" $L $L "$steps" "$WORK/case$size.json"
  pw=(); pc=(); pm=(); ew=(); ec=(); em=(); lw=(); lc=(); lm=()
  for r in $(seq "$REPEAT"); do
    OMP_NUM_THREADS=$THREADS /usr/bin/time -v "$WORK/driver" "$lat.txt" $L $L "$steps" \
      >"$WORK/psy$size.out" 2>"$WORK/psy$size.time"
    OMP_NUM_THREADS=$THREADS /usr/bin/time -v "$EXE" "$WORK/case$size.json" --threads "$THREADS" \
      --output "$WORK/result$size.h5" >"$WORK/exe$size.out" 2>"$WORK/exe$size.err" \
      || { cat "$WORK/exe$size.err" >&2; exit 1; }
    sed -n '/Command being timed/,$p' "$WORK/exe$size.err" >"$WORK/exe$size.time"
    (cd "$BENCH_DIR" && /usr/bin/time -v "${LAUNCH[@]}" "$LIGGGHTS" -in settling.in -var data "$lat.data" \
        -var lx $L -var ly $L -var nsteps "$steps" -var thermo "$steps" \
        -var post post_none.in -var final "$WORK/final" -log none -screen none \
        -nocite) 2>"$WORK/lig$size.time"
    pw+=("$(wall_s "$WORK/psy$size.time")"); pc+=("$(cpu_s "$WORK/psy$size.time")")
    pm+=("$(peak_kb "$WORK/psy$size.time")")
    ew+=("$(wall_s "$WORK/exe$size.time")"); ec+=("$(cpu_s "$WORK/exe$size.time")")
    em+=("$(peak_kb "$WORK/exe$size.time")")
    lw+=("$(wall_s "$WORK/lig$size.time")"); lc+=("$(cpu_s "$WORK/lig$size.time")")
    lm+=("$(peak_kb "$WORK/lig$size.time")")
  done
  pwm=$(median "${pw[@]}"); pcm=$(median "${pc[@]}"); pmm=$(median "${pm[@]}")
  lwm=$(median "${lw[@]}"); lcm=$(median "${lc[@]}"); lmm=$(median "${lm[@]}")
  ewm=$(median "${ew[@]}"); ecm=$(median "${ec[@]}"); emm=$(median "${em[@]}")
  ratio() { awk -v a="$1" -v b="$2" 'BEGIN {printf "%.2f", a / b}'; }
  row=("$n" "$steps" "$(rate $n "$pwm")" "$(rate $n "$pcm")"
       "$(awk -v k="$pmm" 'BEGIN {printf "%.0f", k / 1024}')" "$(per_grain "$pmm" $n)"
       "$(rate $n "$ewm")" "$(rate $n "$ecm")" "$(awk -v k="$emm" 'BEGIN {printf "%.0f", k / 1024}')"
       "$(rate $n "$lwm")" "$(rate $n "$lcm")"
       "$(awk -v k="$lmm" 'BEGIN {printf "%.0f", k / 1024}')" "$(per_grain "$lmm" $n)"
       "$(ratio "$lwm" "$pwm")" "$(ratio "$lcm" "$pcm")" "$(ratio "$lwm" "$ewm")" "$(ratio "$lcm" "$ecm")"
       "$(awk -v a="$ecm" -v b="$pcm" 'BEGIN {printf "%.3f", a / b}')")
  printf "%-8s %5s | %8s %8s %5s | %8s %8s | %8s %8s %5s %5s | %5s %5s %5s %5s | %s\n" \
    "${row[0]}" "${row[1]}" "${row[2]}" "${row[3]}" "${row[4]}" "${row[6]}" "${row[7]}" "${row[9]}" \
    "${row[10]}" "${row[11]}" "${row[12]}" "${row[13]}" "${row[14]}" "${row[15]}" "${row[16]}" "${row[17]}"
  load=$(cut -d' ' -f1 /proc/loadavg)
  [ -n "$CSV" ] && (IFS=,; echo "${row[*]:0:2},$THREADS,${row[*]:2},$load,\"$COMMAND\"") >>"$CSV"
  echo "    load average $load"
  # each run and the LIGGGHTS run of the same repetition share the machine's state of that
  # moment: the ratio per repetition, less sensitive to the machine's drift than that of the medians
  pairs=(); exe_pairs=(); over=(); for r in $(seq 0 $((REPEAT - 1))); do
    pairs+=("$(awk -v a="${lc[$r]}" -v b="${pc[$r]}" 'BEGIN {printf "%.3f", a / b}')")
    exe_pairs+=("$(awk -v a="${lc[$r]}" -v b="${ec[$r]}" 'BEGIN {printf "%.3f", a / b}')")
    over+=("$(awk -v a="${ec[$r]}" -v b="${pc[$r]}" 'BEGIN {printf "%.3f", a / b}')"); done
  echo "    CPU ratio driver/LIGGGHTS of each repetition: ${pairs[*]} (median $(median "${pairs[@]}"))"
  echo "    CPU ratio executable/LIGGGHTS of each repetition: ${exe_pairs[*]} (median $(median "${exe_pairs[@]}"))"
  echo "    CPU time executable/driver of each repetition: ${over[*]} (median $(median "${over[@]}"))"
  sed 's/^/    /' "$WORK/psy$size.out"
  grep -e 'skin' -e '^cost' "$WORK/exe$size.err" "$WORK/exe$size.out" | sed 's/^[^:]*:/    exe: /' || true
done
