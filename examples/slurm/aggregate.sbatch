#!/usr/bin/env bash
# The aggregation of an ensemble (DIR/mean.csv, DIR/prepare-mean.csv), submitted by
# submit.sh to start once every task of the array has succeeded:
#   sbatch --dependency=afterok:ARRAY_JOB_ID aggregate.sbatch DIR
#SBATCH --job-name=granpack-aggregate
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --output=granpack-aggregate-%j.out
set -euo pipefail
exec "${GRANPACK:-granpack}" aggregate "$1"
