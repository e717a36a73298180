#!/usr/bin/env bash
# Example 6.1 (elastic): energy conservation and dt convergence (dt, dt/4, dt/16), see
# scripts/paper_6_1_convergence.py. Builds the host first if needed.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${GIRAFFE:-build/bin/giraffe}
if [ ! -x "$bin" ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build build --target giraffe_exe -j"$(nproc)"
fi
exec /usr/bin/python3 scripts/paper_6_1_convergence.py --giraffe "$bin" "$@"
