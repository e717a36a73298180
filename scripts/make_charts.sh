#!/usr/bin/env bash
# Regenerate the speed-against-accuracy charts, each beside its case: NAME.csv (the
# rows scripts/study.py wrote), NAME_work_precision.png, NAME_convergence.png. Not run in CI.
#
# Usage: scripts/make_charts.sh [CHART...]   CHART from: hertz elastica bend vibration 6.1 6.2 6.3 linear
#                                            tolerance (/time/tolerance on 6.1, 15, 14 and a 6.2 window)
#                                            (default: all; about 15 min of CPU)
# Env:   REPEAT (default 3: costs are the median of 3 runs), BUILD_DIR (default build).
# Every run is serial (--jobs 1, --threads 1): the cost charted is CPU seconds (user + sys) of
# the child process, which a shared machine disturbs far less than wall time.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
BIN=$BUILD_DIR/bin
REPEAT=${REPEAT:-3}
CHARTS=("$@")
[ ${#CHARTS[@]} -eq 0 ] && CHARTS=(hertz elastica bend vibration 6.1 6.2 6.3 linear tolerance)
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
export OMP_WAIT_POLICY=passive
cd "$ROOT"  # quantities name scripts by relative paths (they are the CSV's column names)

cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD_DIR" --target psy_exe giraffe_exe -j2 >/dev/null

# study CASE_DIR NAME STUDY_ARGS...: one study, its CSV and charts copied beside the case.
study() {
  local dir=$ROOT/$1 name=$2
  echo "== $1/$name"
  shift 2
  /usr/bin/python3 "$ROOT/scripts/study.py" "$dir/case.json" --bin "$BIN" --repeat "$REPEAT" \
    --jobs 1 --out "$WORK/$name" "$@"
  cp "$WORK/$name/study.csv" "$dir/$name.csv"
  cp "$WORK/$name/work_precision.png" "$dir/${name}_work_precision.png"
  cp "$WORK/$name/convergence.png" "$dir/${name}_convergence.png"
}

# reference CASE_DIR NAME OVERRIDES...: one fine giraffe run, the reference of a study.
reference() {
  local case=$ROOT/$1/case.json out=$WORK/$2.h5
  shift 2
  local sets=()
  for o in "$@"; do sets+=(--set "$o"); done
  echo "== reference $out: $*"
  "$BIN/giraffe" --quiet --threads 1 "${sets[@]}" -o "$out" "$case" >/dev/null
}

for chart in "${CHARTS[@]}"; do
  case $chart in
    hertz)  # psy against LIGGGHTS, dt = t_c/5 .. t_c/500, closed-form Hertz reference
      /usr/bin/python3 "$ROOT/scripts/chart_hertz_impact.py" --repeat "$REPEAT" --bin "$BIN" ;;
    elastica)  # tip against the extensible, shearable elastica; 2- and 3-node elements
      study cases/10_elastica elements --sweep /rods/0/elements=1,2,4,8,16,32,64,128 \
        --family 3-node /rods/0/element=quadratic --family 2-node /rods/0/element=linear \
        --quantity rods/position:-1@end \
        --reference "$(/usr/bin/python3 "$ROOT/scripts/reissner_tip.py" "$ROOT/cases/10_elastica/case.json")" ;;
    bend)  # 45-degree bend, tip against Richardson of the three finest 3-node meshes
      study cases/12_bathe_bend elements --sweep /rods/0/elements=1,2,4,8,16,32,64,128 \
        --family 3-node /rods/0/element=quadratic --family 2-node /rods/0/element=linear \
        --quantity rods/position:-1@end --reference richardson ;;
    vibration)  # trapezoidal Newmark against generalized-alpha, reference Richardson
      study cases/14_cantilever_vibration dt \
        --sweep /time/dt=2e-3,1e-3,5e-4,2.5e-4,1.25e-4,6.25e-5,3.125e-5 \
        --family trapezoidal --family "alpha 0.9" /solver/newmark/rho_inf=0.9 \
        --family "alpha 0.5" /solver/newmark/rho_inf=0.5 \
        --quantity rods/position:-1 --quantity energy/total --reference richardson ;;
    6.1)  # grain velocity history and base reaction; the dt families against a run at dt/64
      # on the same mesh (the time-integration error), the meshes against the finest mesh
      reference cases/paper/6.1_elastic ref61 /time/dt=6.25e-8 /solver/newton/reuse_factorization=false
      study cases/paper/6.1_elastic dt --reference "$WORK/ref61.h5" \
        --sweep /time/dt=4e-6,2e-6,1e-6,5e-7,2.5e-7,1.25e-7 \
        --family "modified Newton" /solver/newton/reuse_factorization=true \
        --family "full Newton" /solver/newton/reuse_factorization=false \
        --family "dem_substeps at dt 4e-6" /time/dt=4e-6 /coupling/dem_substeps=1,2,4 \
        --quantity particles/velocity:0 --quantity supports/reaction:0:1
      study cases/paper/6.1_elastic elements --sweep /rods/0/elements=5,10,20,40,80 \
        --set /time/dt=2.5e-7 --quantity particles/velocity:0 --quantity supports/reaction:0:1 ;;
    6.2)  # a 5 ms window (first hit at 0.63 ms): bead kinetic energy, the total energy's drift
      study cases/paper/6.2_grass dt --set /time/end=0.005 --repeat 1 \
        --sweep /time/dt=4e-6,2e-6,1e-6,5e-7 \
        --family dt --family "dem_substeps at dt 4e-6" /time/dt=4e-6 /coupling/dem_substeps=1,2,4 \
        --quantity energy/grain_kinetic --quantity energy/total ;;
    6.3)  # the small screen (6 x 6 voids, 108 grains, 2 s): the retained fraction's history
      study cases/paper/6.3_sieve_small_shaken_sample1 dt --repeat 1 \
        --sweep /time/dt=2e-3,1e-3,5e-4,2.5e-4 \
        --family "dem_substeps 4" /coupling/dem_substeps=4 \
        --family "dem_substeps at dt 1e-3" /time/dt=1e-3 /coupling/dem_substeps=1,2,4,8 \
        --family "other seeds at dt 1e-3" /time/dt=1e-3 /particles/generate/seed=2,3,4,5 \
        --quantity scripts/sieve_retained.py:retained --quantity scripts/sieve_retained.py:retained@end \
        --quantity energy/total ;;
    tolerance)  # error-controlled steps (cases/README.md "Error-controlled steps"): the tolerance
      # swept over three decades against fixed steps, each against a fine fixed run; then the
      # adaptive cost over the fixed one at equal error (scripts/adaptive_vs_fixed.py)
      adaptive=(/coupling/dem_substeps=auto /solver/min_dt=1e-7 /time/tolerance=1e-3,1e-4,1e-5,1e-6)
      reference cases/paper/6.1_elastic ref61 /time/dt=6.25e-8 /solver/newton/reuse_factorization=false
      study cases/paper/6.1_elastic tolerance --reference "$WORK/ref61.h5" \
        --sweep /time/dt=4e-6,2e-6,1e-6,5e-7,2.5e-7 --family "fixed dt" \
        --family "tolerance, dt <= 5e-6" /time/dt=5e-6 "${adaptive[@]}" \
        --quantity particles/velocity:0 --quantity supports/reaction:0:1
      reference cases/15_grain_on_steel_rod ref15 /time/dt=6.25e-7
      study cases/15_grain_on_steel_rod tolerance --reference "$WORK/ref15.h5" \
        --sweep /time/dt=2e-5,1e-5,5e-6,2.5e-6,1.25e-6 --family "fixed dt" \
        --family "tolerance, dt <= 1e-4" /time/dt=1e-4 "${adaptive[@]}" \
        --quantity particles/velocity:0 --quantity rods/position:-1
      reference cases/14_cantilever_vibration ref14 /time/dt=7.8125e-6
      study cases/14_cantilever_vibration tolerance --reference "$WORK/ref14.h5" \
        --sweep /time/dt=1e-3,5e-4,2.5e-4,1.25e-4,6.25e-5 --family "fixed dt" \
        --family "tolerance, dt <= 2e-3" /time/dt=2e-3 "${adaptive[@]:1}" \
        --quantity rods/position:-1 --quantity energy/total
      reference cases/paper/6.2_grass ref62 /time/end=0.002 /time/dt=5e-7
      study cases/paper/6.2_grass tolerance --reference "$WORK/ref62.h5" --set /time/end=0.002 --repeat 1 \
        --sweep /time/dt=4e-6,2e-6,1e-6 --family "fixed dt" \
        --family "tolerance, dt <= 5e-6" /time/dt=5e-6 "${adaptive[@]:0:2}" /time/tolerance=1e-4,1e-5,1e-6,1e-7 \
        --quantity energy/grain_kinetic --quantity energy/total
      for dir in cases/paper/6.1_elastic cases/15_grain_on_steel_rod cases/14_cantilever_vibration cases/paper/6.2_grass; do
        /usr/bin/python3 "$ROOT/scripts/adaptive_vs_fixed.py" "$dir/tolerance.csv" --fixed "fixed dt" \
          --adaptive "$(grep -o 'tolerance, dt <= [0-9e.-]*' "$dir/tolerance.csv" | head -1)" \
          --quantity "$(head -1 "$dir/tolerance.csv" | grep -o 'error:[^,]*' | head -1 | cut -d: -f2-)" || true
      done ;;
    linear)  # where a linear rod stops being good enough: picks the default linear_limit;
      # then 6.1 (large deflection) solved linear against exact, both against a fine exact run
      /usr/bin/python3 "$ROOT/scripts/linear_limit_chart.py" --bin "$BIN"
      reference cases/paper/6.1_elastic ref61_exact /time/dt=2.5e-7 '/rods/0/model="exact"'
      study cases/paper/6.1_elastic model --reference "$WORK/ref61_exact.h5" \
        --sweep /time/dt=4e-6,2e-6,1e-6,5e-7 --family exact '/rods/0/model="exact"' \
        --family linear '/rods/0/model="linear"' \
        --quantity particles/velocity:0 --quantity rods/position:-1
      # the small sieve: retained fraction and cost with every rod of the screen exact, linear or rigid
      local_exact=() local_linear=() local_rigid=()
      for i in $(seq 0 13); do
        local_exact+=("/rods/$i/model=\"exact\""); local_linear+=("/rods/$i/model=\"linear\"")
        local_rigid+=("/rods/$i/model=\"rigid\"")
      done
      study cases/paper/6.3_sieve_small_shaken_sample1 model --repeat 1 --sweep /time/dt=2e-3,1e-3,5e-4 \
        --family "exact screen" "${local_exact[@]}" --family "linear screen" "${local_linear[@]}" \
        --family "rigid screen" "${local_rigid[@]}" \
        --quantity scripts/sieve_retained.py:retained --quantity energy/total ;;
    *) echo "unknown chart $chart" >&2; exit 2 ;;
  esac
done
