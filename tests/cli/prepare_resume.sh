#!/usr/bin/env bash
# An unfinished preparation resumes when the same command runs again: prepare (step budget
# used up; killed with SIGKILL after a checkpoint) and ensemble --sample (its prepare.json).
# Usage: prepare_resume.sh PATH/TO/granpack
set -euo pipefail
GP=$1
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# 1. Step budget used up: exit 3, the state and its record stay; the rerun resumes.
PREP=(prepare --protocol D --n 80 --pressure 1e4 -o "$T/d.gps" --json)
set +e
"$GP" "${PREP[@]}" --seed 4 --max-steps 4000 > "$T/a.json" 2> "$T/a.err"; rc=$?
set -e
[ $rc -eq 3 ] || fail "budget: exit $rc, expected 3: $(cat "$T/a.err")"
[ -s "$T/d.gps" ] || fail "no unfinished state"
grep -q '"termination": "no_convergence"' "$T/d.gps.resume.json" || fail "record: $(cat "$T/d.gps.resume.json")"
grep -q '"phase": "recompression"' "$T/d.gps.resume.json" || fail "record has no stage"
"$GP" "${PREP[@]}" --seed 4 > "$T/b.json" 2> "$T/b.err" || fail "resume: $(cat "$T/b.err")"
grep -q "resuming the preparation recorded in $T/d.gps.resume.json (tap 0, recompression, 4000 DEM steps done)" "$T/b.err" \
  || fail "no resume line: $(cat "$T/b.err")"
[ ! -e "$T/d.gps.resume.json" ] || fail "record left after convergence"
[ ! -e "$T/d.gps.resume-a.gps" ] && [ ! -e "$T/d.gps.resume-b.gps" ] || fail "checkpoint slots left"
python3 - "$T/b.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
assert j["equilibrium"] is True and j["termination"] == "converged", j
assert j["steps"] > 4000, j["steps"]  # the steps before the resume are counted
PY

# 2. Other parameters: a record that does not match is not resumed.
"$GP" "${PREP[@]}" --seed 4 --max-steps 4000 > /dev/null 2>&1 || true
"$GP" "${PREP[@]}" --seed 9 > /dev/null 2> "$T/c.err" || fail "new seed: $(cat "$T/c.err")"
grep -q "starting over: .*d.gps.resume.json records a preparation that cannot be resumed (other parameters)" "$T/c.err" \
  || fail "no starting-over line: $(cat "$T/c.err")"

# 3. SIGKILL after a checkpoint: the record says "running"; the rerun resumes from it.
# (n = 120: a loose D packing's creep after the resume is chaotic in length, and at n = 300
# it took from 20 s to over 10 min with one round-off or another. The whole run takes
# 0.55 s in Release, so the first checkpoint comes early and is looked for often.)
"$GP" prepare --protocol D --n 120 --seed 5 --pressure 1e4 -o "$T/k.gps" --checkpoint-seconds 0.05 -q &
pid=$!
for _ in $(seq 1 1500); do
  grep -qs '"termination": "running"' "$T/k.gps.resume.json" && break
  sleep 0.02
done
kill -9 $pid 2> /dev/null || fail "the preparation ended before its first checkpoint"
wait $pid 2> /dev/null || true
grep -q '"termination": "running"' "$T/k.gps.resume.json" || fail "no checkpoint record"
"$GP" prepare --protocol D --n 120 --seed 5 --pressure 1e4 -o "$T/k.gps" --checkpoint-seconds 0.05 \
  --json > "$T/k.json" 2> "$T/k.err" || fail "resume after kill: $(cat "$T/k.err")"
grep -q "resuming the preparation" "$T/k.err" || fail "no resume after kill: $(cat "$T/k.err")"
grep -q '"equilibrium": true' "$T/k.json" || fail "not in equilibrium after the resume"

# 4. ensemble --sample: an unfinished preparation resumes from its sample folder.
ENS=(ensemble --protocol D --n 80 --seed 4 --pressure 1e4 --pmax 1e4 --sample 0 --out "$T/ens")
set +e
"$GP" "${ENS[@]}" --max-steps 4000 > /dev/null 2> "$T/e1.err"; rc=$?
set -e
[ $rc -eq 3 ] || fail "ensemble budget: exit $rc: $(cat "$T/e1.err")"
[ -s "$T/ens/sample-0/initial-unfinished.gps" ] || fail "no initial-unfinished.gps"
"$GP" "${ENS[@]}" > /dev/null 2> "$T/e2.err" || fail "ensemble resume: $(cat "$T/e2.err")"
grep -q "sample-0 prepare D: resuming the preparation recorded in" "$T/e2.err" || fail "ensemble: $(cat "$T/e2.err")"
[ -s "$T/ens/sample-0/initial.gps" ] || fail "no initial.gps"
[ ! -e "$T/ens/sample-0/initial-unfinished.gps" ] || fail "initial-unfinished.gps left"
grep -q '"termination": "converged"' "$T/ens/sample-0/prepare.json" || fail "prepare.json"
# One name per field: prepare and ensemble record the same parameters (schema 2), each
# under the name of the option that sets it in both commands (two are set by the program).
"$GP" "${PREP[@]}" --seed 4 --max-steps 10 > /dev/null 2>&1 || true
"$GP" prepare --help > "$T/prepare.help"
"$GP" ensemble --help > "$T/ensemble.help"
python3 - "$T/d.gps.resume.json" "$T/ens/sample-0/prepare.json" "$T/prepare.help" "$T/ensemble.help" <<'PY'
import json, sys
prep, ens = (json.load(open(f)) for f in sys.argv[1:3])
assert prep["schema"] == 2 and ens["schema"] == 2, (prep.get("schema"), ens.get("schema"))
keys = set(prep["parameters"])
assert keys == set(ens["parameters"]), keys ^ set(ens["parameters"])
for f in sys.argv[3:5]:
    words = open(f).read().replace(",", " ").split()
    missing = [k for k in keys - {"check_interval", "quench_free_grains"}
               if "--" + k.replace("_", "-") not in words]
    assert not missing, (f, missing)
PY

# 5. A record of an older build (no stage, no state slot) resumes from initial-unfinished.gps;
#    a sample still preparing does not count as prepared in the aggregate.
ENS1=(ensemble --protocol D --n 80 --seed 3 --pressure 1e4 --pmax 1e4 --sample 1 --out "$T/ens")
"$GP" "${ENS1[@]}" --max-steps 4000 > /dev/null 2>&1 || true
python3 - "$T/ens/sample-1/prepare.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
for k in ("stage", "state"):
    j.pop(k)
json.dump(j, open(sys.argv[1], "w"))
PY
"$GP" aggregate "$T/ens" > "$T/agg.out"
grep -q "1 samples\{0,1\} with a cycle table (1 complete), 1 prepared;" "$T/agg.out" || fail "an unfinished sample counted as prepared: $(cat "$T/agg.out")"
"$GP" "${ENS1[@]}" > /dev/null 2> "$T/e3.err" || fail "old record: $(cat "$T/e3.err")"
grep -q "resuming the preparation recorded in .*(tap 0, recompression, 4000 DEM steps done)" "$T/e3.err" \
  || fail "old record not resumed: $(cat "$T/e3.err")"

# 6. The default gas is 0.45; a record made at another phi0 (here the former default 0.35)
#    is resumed with its own phi0 when --phi0 is not given, and says so in one line; with
#    --phi0 given it is not (other parameters).
OLD=(prepare --protocol D --n 80 --seed 4 --pressure 1e4 -o "$T/g.gps")
"$GP" "${OLD[@]}" --phi0 0.35 --max-steps 2000 > /dev/null 2>&1 || true
grep -q '"phi0": 0.35' "$T/g.gps.resume.json" || fail "no phi0 0.35 record: $(cat "$T/g.gps.resume.json")"
"$GP" "${OLD[@]}" --max-steps 2001 > /dev/null 2> "$T/g.err" || true
grep -q "records a gas at phi0 = 0.35; resuming with it (--phi0 0.45 starts over)" "$T/g.err" \
  || fail "no phi0 line: $(cat "$T/g.err")"
grep -q "resuming the preparation recorded in" "$T/g.err" || fail "not resumed: $(cat "$T/g.err")"
grep -q '"phi0": 0.35' "$T/g.gps.resume.json" || fail "record lost its phi0"
"$GP" "${OLD[@]}" --phi0 0.45 --max-steps 10 > /dev/null 2> "$T/h.err" || true
grep -q "starting over: .*(other parameters)" "$T/h.err" || fail "--phi0 0.45 resumed: $(cat "$T/h.err")"
ENSG=(ensemble --protocol D --n 80 --seed 4 --pressure 1e4 --pmax 1e4 --sample 0 --out "$T/ensg")
"$GP" "${ENSG[@]}" --phi0 0.35 --max-steps 2000 > /dev/null 2>&1 || true
"$GP" "${ENSG[@]}" --max-steps 2001 > /dev/null 2> "$T/i.err" || true
grep -q "ensemble: .*sample-0/prepare.json records a gas at phi0 = 0.35; resuming with it" "$T/i.err" \
  || fail "ensemble: no phi0 line: $(cat "$T/i.err")"
if grep -q "other parameters" "$T/i.err"; then fail "ensemble refused its own phi0: $(cat "$T/i.err")"; fi
echo "prepare_resume: ok"
