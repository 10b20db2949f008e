#!/usr/bin/env bash
# Installs what granpack needs from Debian's packages (when missing) and builds it
# (Release) into build/. Used by tools/demo.sh and tools/test.sh; safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake pkg-config libeigen3-dev libsuitesparse-dev libspectra-dev libnlopt-dev
          libnlopt-cxx-dev coinor-libipopt-dev libgsl-dev doctest-dev libcli11-dev
          nlohmann-json3-dev libopenblas0-serial liblapack-dev python3 python3-matplotlib python3-numpy
          pybind11-dev python3-pybind11 python3-pytest python3-vtk9 xvfb xauth)
bash tools/apt_install.sh "${packages[@]}"

jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >&2
cmake --build build -j "$jobs" >&2
