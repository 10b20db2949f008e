#!/usr/bin/env bash
# One sample of a granpack ensemble per array task (docs/cycle.md, "An ensemble on a
# cluster"): task K runs `granpack ensemble --sample K` into DIR/sample-K/, resuming it if
# the task runs again. Submit with submit.sh, or by hand:
#   sbatch --array=0-999 ensemble-array.sbatch DIR [ensemble options]
# The options are those of `granpack ensemble` (protocol, n, pressures, DEM options); every
# task of one study must get the same ones. GRANPACK names the binary (default: granpack
# on PATH).
#SBATCH --job-name=granpack-sample
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --output=granpack-sample-%A_%a.out
set -euo pipefail
dir=$1
shift
exec "${GRANPACK:-granpack}" ensemble --out "$dir" --sample "$SLURM_ARRAY_TASK_ID" --quiet "$@"
