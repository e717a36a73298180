#!/usr/bin/env bash
# The sieve's retained fraction against the screen's mesh (issue 11 §4, the drain rate): the
# case run with N quadratic elements per rod for each N given, the welds moved to the crossing
# nodes of that mesh (N a multiple of 10: three, four, five... node spacings per 0.077 m gap);
# N:P runs N elements with the grain-rod penalty eps_n = P N/m instead of the case's.
# The grain-rod contact acts between each grain and each node sphere (Sect. 4), so the mesh sets
# both the ridges between the spheres and how many penalty springs a grain presses at once.
# Writes mesh_retained.csv, mesh_retained.png (every 0.5 s) and mesh_cost.csv (N, CPU s from the
# result's /stats, grain-rod contacts per step, retained at the end) into the case folder.
# Not a CI gate (each run is minutes).
#
# Usage: scripts/sieve_mesh_study.sh [CASE_DIR] [END] [N | N:P ...]
#        (default cases/paper/6.3_sieve_gravity_sample2, its own /time/end, N = 30 60 120)
# Env:   BIN (default build/bin/giraffe), RESULTS (folder for the cases and result files;
#        default a temporary one; an N whose result file exists there is not run again)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
CASE_DIR=${1:-$ROOT/cases/paper/6.3_sieve_gravity_sample2}
END=${2:-}
shift $(( $# > 2 ? 2 : $# ))
MESHES=("$@")
[ ${#MESHES[@]} -eq 0 ] && MESHES=(30 60 120)
BIN=${BIN:-$ROOT/build/bin/giraffe}
RESULTS=${RESULTS:-$(mktemp -d)}
mkdir -p "$RESULTS"
files=() labels=()
run_name() { local n=${1%%:*}; [[ $1 == *:* ]] && echo "e${n}_p${1#*:}" || echo "e$n"; }
for m in "${MESHES[@]}"; do
  n=${m%%:*} name=$(run_name "$m")
  case_file="$RESULTS/$name.json"
  /usr/bin/python3 - "$CASE_DIR/case.json" "$m" "$case_file" <<'PY'
import json, sys
src, spec, out = sys.argv[1], sys.argv[2], sys.argv[3]
n = int(spec.split(":")[0])
case = json.load(open(src))
if ":" in spec:
    case.setdefault("contact", {}).setdefault("grain_rod", {})["penalty"] = float(spec.split(":")[1])
old = {r["name"]: r["elements"] for r in case["rods"]}
for r in case["rods"]:
    r["elements"] = n
for joint in case.get("joints", []):
    for member in joint["weld"]:
        if "node" in member:
            scaled = member["node"] * n
            if scaled % old[member["rod"]]:
                sys.exit(f"{n} elements per rod: weld node {member['node']} of rod {member['rod']} is not a node")
            member["node"] = scaled // old[member["rod"]]
json.dump(case, open(out, "w"), indent=1)
PY
  result="$RESULTS/$name.h5"
  if [ ! -f "$result" ]; then
    sets=()
    [ -n "$END" ] && sets+=(--set "/time/end=$END")
    "$BIN" "$case_file" "${sets[@]}" --threads 1 --quiet -o "$result" 2> "$RESULTS/$name.log"
  fi
  label="$n elements per rod"
  [[ $m == *:* ]] && label+=", eps_n ${m#*:} N/m"
  files+=("$result") labels+=(--label "$label")
done
/usr/bin/python3 "$ROOT/scripts/sieve_retained.py" "${files[@]}" "${labels[@]}" \
  --csv "$CASE_DIR/mesh_retained.csv" --png "$CASE_DIR/mesh_retained.png" > /dev/null
{
  echo "elements_per_rod,node_spacing_m,penalty_n_per_m,penalty_per_length_n_per_m2,cpu_s,grain_rod_contacts_per_step,retained_10s_percent,end_s,retained_end_percent"
  for m in "${MESHES[@]}"; do
    name=$(run_name "$m")
    /usr/bin/python3 - "$ROOT/scripts" "$RESULTS/$name.h5" "$RESULTS/$name.json" <<'PY'
import json, sys
sys.path.insert(0, sys.argv[1])
import h5py
import numpy as np
from sieve_retained import retained
path, case = sys.argv[2], json.load(open(sys.argv[3]))
rod = case["rods"][0]
n = rod["elements"]
spacing = np.linalg.norm(np.subtract(rod["to"], rod["from"])) / (2 * n)  # quadratic: 2 nodes per element
penalty = case.get("contact", {}).get("grain_rod", {}).get("penalty", "auto")
numeric = isinstance(penalty, (int, float))
per_length = f"{penalty / spacing:.4g}" if numeric else ""
penalty = f"{penalty:g}" if numeric else penalty
t, frac, _ = retained(path)
at10 = frac[np.searchsorted(t, 10.0 - 1e-9)] if t[-1] >= 10.0 - 1e-9 else float("nan")
with h5py.File(path, "r") as f:
    k = len(f["time"]) - 1
    cpu = f["stats/step_cpu_seconds"][k]
    contacts = f["stats/active_contacts"][k] / int(f.attrs["steps"])
print(f"{n},{spacing:.5f},{penalty},{per_length},{cpu:.1f},{contacts:.0f},{100 * at10:.2f},{t[-1]:.1f},"
      f"{100 * frac[-1]:.2f}")
PY
  done
} > "$CASE_DIR/mesh_cost.csv"
cat "$CASE_DIR/mesh_cost.csv"
