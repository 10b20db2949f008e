#!/usr/bin/env bash
# Set up, build, and run the default example: a small packing prepared by protocol D
# (granular gas compressed with mu = 0.3 to 10 kPa), relaxed again at 100 kPa, analysed.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
bash examples/quick/run.sh
