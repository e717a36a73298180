#!/usr/bin/env bash
# Sets everything up (scripts/setup.sh) and runs a case: by default the paper's example 6.1
# (a grain shot at a clamped rod). Usage: scripts/run-example.sh [CASE.json [giraffe options]]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
case_file=${1:-cases/paper/6.1_elastic/case.json}
[ $# -gt 0 ] && shift
name=$(basename "$(dirname "$case_file")")
mkdir -p out
build/bin/giraffe "$case_file" -o "out/$name.h5" "$@"
echo
echo "Results: out/$name.h5 (layout in cases/README.md, section 'Result files')"
echo "Open in ParaView: paraview out/$name.xmf   (particles as points: Glyph filter, scale by radius)"
if [ "$name" = "6.1_elastic" ] || [ "$name" = "6.1_damped" ]; then
  /usr/bin/python3 scripts/plot_paper_6_1.py "out/$name.h5" -o "out/$name.png" >/dev/null
  echo "Plot (particle position, velocity, base reaction as in the paper's Fig. 12): out/$name.png"
fi
echo "Inspect: /usr/bin/python3 -c \"import h5py; f = h5py.File('out/$name.h5'); f.visit(print)\""
