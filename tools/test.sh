#!/usr/bin/env bash
# Set up, build, and run the whole test suite (doctest units + CLI tests) with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cd build
ctest --output-on-failure -j "$(nproc 2>/dev/null || echo 2)" --timeout 900
