#!/usr/bin/env bash
# The sieve with its screen exact, linear and rigid (the chart of cases/paper/README.md): retained fraction over
# time and the cost of each, one thread. Runs the case three times with every rod's /model set,
# then writes model_full.csv (model, CPU s, Newton iterations, factorisations, retained at the
# end, the time all grains had passed), model_full_retained.csv (every 0.5 s) and model_full_retained.png into the case folder.
# Not a CI gate (each run is minutes).
#
# Usage: scripts/sieve_model_chart.sh [CASE_DIR] [END]
#        (default cases/paper/6.3_sieve_shaken_sample1, its own /time/end)
# Env:   BIN (default build/bin/giraffe), RESULTS (folder for the result files and their
#        .cost lines; default a temporary one; runs whose .cost exists there are not redone)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
CASE_DIR=${1:-$ROOT/cases/paper/6.3_sieve_shaken_sample1}
END=${2:-}
BIN=${BIN:-$ROOT/build/bin/giraffe}
RESULTS=${RESULTS:-$(mktemp -d)}
mkdir -p "$RESULTS"
rods=$(/usr/bin/python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['rods']))" "$CASE_DIR/case.json")
for model in exact linear rigid; do
  [ -f "$RESULTS/${model}_screen.cost" ] && continue
  sets=()
  for ((i = 0; i < rods; ++i)); do sets+=(--set "/rods/$i/model=\"$model\""); done
  [ -n "$END" ] && sets+=(--set "/time/end=$END")
  /usr/bin/time -f "cpu_s %U" "$BIN" "$CASE_DIR/case.json" "${sets[@]}" --threads 1 --quiet \
    -o "$RESULTS/${model}_screen.h5" 2> "$RESULTS/${model}_screen.log"
  grep -E "^cost: rods|^cpu_s" "$RESULTS/${model}_screen.log" > "$RESULTS/${model}_screen.cost"
done
labels=() files=()
{
  echo "model,cpu_s,newton_iterations,factorisations,retained_final_percent,all_passed_at_s"
  for model in exact linear rigid; do
    c="$RESULTS/${model}_screen.cost"
    cpu=$(awk '/^cpu_s/ {print $2}' "$c")
    it=$(grep -o '[0-9]* Newton iterations' "$c" | awk '{print $1}')
    fa=$(grep -o '[0-9]* LU factorisations' "$c" | awk '{print $1}')
    ret=$(/usr/bin/python3 - "$ROOT/scripts" "$RESULTS/${model}_screen.h5" <<'PY'
import sys
sys.path.insert(0, sys.argv[1])
from sieve_retained import retained
t, frac, n = retained(sys.argv[2])
passed = [ti for ti, fi in zip(t, frac) if fi == 0.0]
print(f"{100 * frac[-1]:.2f},{passed[0]:.2f}" if passed else f"{100 * frac[-1]:.2f},")
PY
)
    echo "$model,$cpu,$it,$fa,$ret"
    labels+=(--label "$model screen ($cpu s CPU)")
    files+=("$RESULTS/${model}_screen.h5")
  done
} > "$CASE_DIR/model_full.csv"
/usr/bin/python3 "$ROOT/scripts/sieve_retained.py" "${files[@]}" "${labels[@]}" --every 0.5 \
  --csv "$CASE_DIR/model_full_retained.csv" --png "$CASE_DIR/model_full_retained.png" > /dev/null
cat "$CASE_DIR/model_full.csv"
