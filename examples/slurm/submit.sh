#!/usr/bin/env bash
# An ensemble of SAMPLES samples on a Slurm cluster: a job array with one task per sample
# (ensemble-array.sbatch), then the aggregation as a job that depends on the whole array
# (aggregate.sbatch, --dependency=afterok). DIR must be on a file system every node sees.
#
#   examples/slurm/submit.sh DIR SAMPLES [ensemble options]
#   examples/slurm/submit.sh runs/D-1000 1000 --protocol D --n 4000 --pressure 1e3 \
#       --pmax 1e8 --imax-down 1e-5
#
# Prints the two job ids ("array JOBID", "aggregate JOBID"). GRANPACK_ARRAY_LIMIT (e.g. 100)
# bounds the tasks that run at once (--array=0-999%100). Extra sbatch options go in the
# usual SBATCH_* environment variables (SBATCH_PARTITION, SBATCH_TIMELIMIT, ...).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
dir=$1
samples=$2
shift 2
mkdir -p "$dir"
range="0-$((samples - 1))${GRANPACK_ARRAY_LIMIT:+%$GRANPACK_ARRAY_LIMIT}"
array=$(sbatch --parsable --array="$range" --chdir="$dir" "$here/ensemble-array.sbatch" \
  "$(cd "$dir" && pwd)" "$@")
array=${array%%;*}  # --parsable prints "JOBID" or "JOBID;CLUSTER"
aggregate=$(sbatch --parsable --dependency="afterok:$array" --chdir="$dir" \
  "$here/aggregate.sbatch" "$(cd "$dir" && pwd)")
echo "array ${array}"
echo "aggregate ${aggregate%%;*}"
