#!/usr/bin/env bash
# Wall time of each paper case on this machine (paper: 6.1 took ~20 s on a desktop).
# Targets: 6.1 < 0.5 s, 6.2 < 2 min, each 10 s sieving run < 5 min on 2 cores.
# Usage: scripts/bench_paper_cases.sh [--threads N] [case names...]   (default: all, 2 threads)
# Each case's run log and result go to out/bench/; its cost line is printed under its time.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${GIRAFFE:-build/bin/giraffe}
threads=2
if [ "${1:-}" = "--threads" ]; then threads=$2; shift 2; fi
cases=("$@")
[ ${#cases[@]} -gt 0 ] || cases=(6.1_elastic 6.1_damped 6.2_grass 6.3_sieve_shaken_sample1
  6.3_sieve_shaken_sample2 6.3_sieve_gravity_sample1 6.3_sieve_gravity_sample2)
out=${OUT_DIR:-out/bench}
mkdir -p "$out"
printf '%-28s %10s %8s  %s\n' case "wall [s]" status target
for c in "${cases[@]}"; do
  case $c in 6.1*) target="< 0.5 s" ;; 6.2*) target="< 120 s" ;; *) target="< 300 s" ;; esac
  start=$(date +%s.%N)
  if "$bin" --quiet --threads "$threads" -o "$out/$c.h5" "cases/paper/$c/case.json" >"$out/$c.log" 2>&1
  then status=ok; else status="rc=$?"; fi
  wall=$(echo "$(date +%s.%N) - $start" | bc)
  printf '%-28s %10.2f %8s  %s\n' "$c" "$wall" "$status" "$target"
  grep '^cost:' "$out/$c.log" | sed 's/^/    /' || true  # Newton iterations, components, pairs
done
