#!/usr/bin/env bash
# Cost of each shipped case on this machine at its defaults: CPU seconds (user + sys), wall
# seconds, status and the run's cost line (paper: 6.1 took ~20 s on a desktop).
# Targets: 6.1 < 0.5 s, 6.2 < 2 min, each 10 s sieving run < 120 s on one core.
#
# Usage: scripts/bench_paper_cases.sh [--threads N] [--set PTR=VALUE]... [case...]
#   case: a folder under cases/ (e.g. paper/6.1_elastic, 14_cantilever_vibration) or a paper
#   case name (6.1_elastic); default: the paper's cases; "all": every shipped case.
#   --set applies to every case (e.g. --set /time/end=1 for a sieve window).
# Env: GIRAFFE (the executable, default build/bin/giraffe), OUT_DIR (default out/bench),
#      CSV (a file the rows are also written to).
# Each case's log and result go to OUT_DIR; CPU time is what to compare on a shared machine.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${GIRAFFE:-build/bin/giraffe}
threads=1
sets=()
while [ $# -gt 0 ]; do
  case $1 in
    --threads) threads=$2; shift 2 ;;
    --set) sets+=(--set "$2"); shift 2 ;;
    *) break ;;
  esac
done
cases=("$@")
if [ ${#cases[@]} -eq 0 ]; then
  cases=(6.1_elastic 6.1_damped 6.2_grass 6.3_sieve_shaken_sample1 6.3_sieve_shaken_sample2
    6.3_sieve_gravity_sample1 6.3_sieve_gravity_sample2)
elif [ "${cases[0]}" = all ]; then
  cases=()
  for f in cases/*/case.json cases/paper/*/case.json; do
    d=${f%/case.json}
    cases+=("${d#cases/}")
  done
fi
out=${OUT_DIR:-out/bench}
mkdir -p "$out"
[ -n "${CSV:-}" ] && echo "case,cpu_s,wall_s,status,settings" >"$CSV"
printf '%-36s %9s %9s %8s\n' case "CPU [s]" "wall [s]" status
for c in "${cases[@]}"; do
  dir=cases/$c
  [ -f "$dir/case.json" ] || dir=cases/paper/$c
  name=${c//\//_}
  if /usr/bin/time -f '%U %S %e' -o "$out/$name.time" "$bin" --quiet --threads "$threads" "${sets[@]}" \
       -o "$out/$name.h5" "$dir/case.json" >"$out/$name.log" 2>&1
  then status=ok; else status="rc=$?"; fi
  read -r user sys wall < <(tail -1 "$out/$name.time")
  cpu=$(echo "$user + $sys" | bc)
  printf '%-36s %9.2f %9.2f %8s\n' "$c" "$cpu" "$wall" "$status"
  [ -n "${CSV:-}" ] && echo "$c,$cpu,$wall,$status,\"${sets[*]:-}\"" >>"$CSV"
  grep '^cost:' "$out/$name.log" | sed 's/^/    /' || true  # Newton iterations, components, pairs
done
