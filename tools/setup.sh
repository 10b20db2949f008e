#!/usr/bin/env bash
# Installs what granpack needs from Debian's packages (when missing) and builds it
# (Release) into build/. Used by tools/demo.sh and tools/test.sh; safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake pkg-config libeigen3-dev libsuitesparse-dev libspectra-dev libnlopt-dev
          libnlopt-cxx-dev coinor-libipopt-dev libgsl-dev doctest-dev libcli11-dev
          nlohmann-json3-dev libopenblas0-serial liblapack-dev python3 python3-matplotlib python3-numpy
          pybind11-dev python3-pybind11 python3-pytest python3-vtk9 xvfb xauth)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  if [ "$(id -u)" -ne 0 ]; then sudo=sudo; else sudo=; fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >&2
cmake --build build -j "$jobs" >&2
