#!/usr/bin/env bash
# Installs what is missing (Debian 12 packages), then configures and builds Release in ./build.
# Idempotent and quiet when everything is present. Used by run-example.sh and run-tests.sh.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(cmake g++ make git libeigen3-dev libsuitesparse-dev nlohmann-json3-dev catch2 libhdf5-dev
          python3-h5py python3-numpy python3-matplotlib python3-jsonschema
          pybind11-dev python3-pybind11 python3-dev python3-pytest
          openmpi-bin libopenmpi-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
if ! cmake --build build -j"$jobs" >build/build.log 2>&1; then
  grep -E "error|Error" build/build.log | head -n 30
  echo "setup: the build failed; the full log is build/build.log"
  exit 1
fi
grep -E "warning" build/build.log || true
