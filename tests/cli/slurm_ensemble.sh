#!/usr/bin/env bash
# An ensemble on a real batch scheduler: a single-node Slurm (munged, slurmctld, slurmd,
# started here with their state in a temporary directory, stopped on exit) runs
# examples/slurm/submit.sh: a 3-task job array, one `ensemble --sample K` each, then
# `aggregate` as a job that depends on the array. mean.csv and prepare-mean.csv must hold
# the same numbers as the same ensemble run with --jobs: every sample is the same
# computation (same binary, options and seed, one DEM thread) in another process, so every
# column agrees to the last digit written except wall_seconds (a time, not a result).
# Installs Debian's slurm-wlm and munge when missing (tools/apt_install.sh: root or sudo, and
# apt-get; it waits for the dpkg lock, as another test may be installing); skips, with the
# reason, when they cannot be installed (ctest: exit 77 = skipped).
# Usage: slurm_ensemble.sh PATH/TO/granpack
set -euo pipefail
GP=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
HERE=$(cd "$(dirname "$0")" && pwd)
SUBMIT=$HERE/../../examples/slurm/submit.sh
fail() { echo "FAIL: $*" >&2; exit 1; }
skip() { echo "SKIP: slurm_ensemble: $*" >&2; exit 77; }

need=()
for c in slurmctld slurmd sbatch squeue scontrol munged mungekey; do
  command -v "$c" > /dev/null || need+=("$c")
done
if [ ${#need[@]} -gt 0 ]; then
  bash "$(dirname "$0")/../../tools/apt_install.sh" slurm-wlm munge ||
    skip "${need[*]} missing and apt-get cannot install slurm-wlm munge (tools/apt_install.sh says why above)"
fi
# slurmd must start jobs as their user (root here, as in CI); another user's slurmd could not.
[ "$(id -u)" -eq 0 ] || skip "slurmd runs jobs only as root here, and this is uid $(id -u)"

T=$(mktemp -d)
chmod 700 "$T"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2> /dev/null || true; done
  rm -rf "$T"
}
trap cleanup EXIT
logs() { tail -n 20 "$T"/*.log >&2 || true; }

# munge: its own key and socket, so that no system munged is needed or disturbed.
mkdir -p "$T/munge"
chmod 700 "$T/munge"
mungekey --create --keyfile="$T/munge/munge.key" > /dev/null
munged --foreground --force --socket="$T/munge/munge.socket" --key-file="$T/munge/munge.key" \
  --pid-file="$T/munge/munged.pid" --seed-file="$T/munge/seed" --log-file="$T/munged.log" \
  > "$T/munged.out" 2>&1 &
pids+=($!)

# One node: this host at 127.0.0.1 with its CPUs, no accounting, no cgroups.
host=$(hostname -s)
port=$((20000 + RANDOM % 20000))
export SLURM_CONF=$T/slurm.conf
cat > "$SLURM_CONF" <<CONF
ClusterName=granpacktest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$T/munge/munge.socket
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/pgid
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
MailProg=/bin/true
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
mkdir -p "$T/state" "$T/spool"
for k in $(seq 50); do [ -S "$T/munge/munge.socket" ] && break; sleep 0.1; done
[ -S "$T/munge/munge.socket" ] || { logs; fail "munged did not start"; }
slurmctld -D -i -f "$SLURM_CONF" > "$T/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$host" > "$T/slurmd.out" 2>&1 &
pids+=($!)
for k in $(seq 60); do
  state=$(sinfo -h -n "$host" -o %T 2> /dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "$state" = idle ] || { logs; fail "the node did not come up (state '$state')"; }

# The same tiny D series both ways: n = 120, 10 kPa -> 32 kPa -> 10 kPa (3 levels).
OPTS=(--protocol D --n 120 --seed 21 --pressure 1e4 --pmax 3.2e4 --factor 3.2 --threads 1)
mkdir -p "$T/slurm"
ids=$(GRANPACK=$GP "$SUBMIT" "$T/slurm" 3 "${OPTS[@]}") || { logs; fail "submit: $ids"; }
array=$(echo "$ids" | awk '$1 == "array" {print $2}')
aggregate=$(echo "$ids" | awk '$1 == "aggregate" {print $2}')
[ -n "$array" ] && [ -n "$aggregate" ] || fail "submit printed '$ids'"
scontrol show job "$aggregate" | grep -q "Dependency=afterok:${array}" ||
  fail "the aggregation does not depend on the array: $(scontrol show job "$aggregate")"
for k in $(seq 240); do
  [ -z "$(squeue -h -j "$array,$aggregate" 2> /dev/null)" ] && break
  sleep 0.5
done
[ -z "$(squeue -h -j "$array,$aggregate")" ] || { logs; fail "jobs still queued after 120 s"; }
for t in 0 1 2; do
  scontrol show job "${array}_$t" | grep -q "JobState=COMPLETED" ||
    fail "array task $t: $(scontrol show job "${array}_$t" | grep -o 'JobState=[A-Z_]*')"
done
scontrol show job "$aggregate" | grep -q "JobState=COMPLETED" ||
  fail "aggregate job: $(scontrol show job "$aggregate" | grep -o 'JobState=[A-Z_]*'); $(cat "$T"/slurm/granpack-aggregate-*.out)"
grep -q "3 samples with a cycle table (3 complete), 3 prepared; 3 levels" \
  "$T"/slurm/granpack-aggregate-*.out || fail "aggregate: $(cat "$T"/slurm/granpack-aggregate-*.out)"

"$GP" ensemble --out "$T/jobs" --samples 3 --jobs 2 --quiet "${OPTS[@]}" > /dev/null
# Every column but wall_seconds_mean, wall_seconds_sd.
results() {
  awk -F, 'NR == 1 {for (k = 1; k <= NF; ++k) if ($k !~ /^wall_seconds/) keep[k] = 1}
           {s = ""; for (k = 1; k <= NF; ++k) if (k in keep) s = s $k ","; print s}' "$1"
}
for f in mean.csv prepare-mean.csv; do
  [ -s "$T/slurm/$f" ] || fail "no $f from the Slurm run"
  diff <(results "$T/jobs/$f") <(results "$T/slurm/$f") > "$T/diff" ||
    fail "$f differs between --jobs and Slurm: $(cat "$T/diff")"
done
[ "$(wc -l < "$T/slurm/mean.csv")" -eq 4 ] || fail "mean.csv: expected 3 levels"
echo "slurm_ensemble: ok (array $array, aggregate $aggregate)"
