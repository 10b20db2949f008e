#!/usr/bin/env bash
# CLI: run directories are locked (docs/cli.md, locks). Two cycles started into one
# directory at once: one runs, the other refuses at once naming the first's pid, and the
# first's results are complete; a cycle killed outright (SIGKILL) does not block its
# resume; two prepares onto one OUT: the second refuses.
source "$(dirname "$0")/d150_fixture.bash" "$1"

cycle=(cycle "$in" --pmax 1e5 --factor 3.1622776601683795 -q)
"$gp" "${cycle[@]}" --out "$tmp/c" > "$tmp/first.out" 2> "$tmp/first.err" &
first=$!
for _ in $(seq 1 600); do  # the lock file holds the first run's pid once it has the lock
  [ "$(cat "$tmp/c/.granpack.lock" 2> /dev/null)" = "$first" ] && break
  sleep 0.05
done
set +e
"$gp" "${cycle[@]}" --out "$tmp/c" > /dev/null 2> "$tmp/second.err"
rc=$?
wait "$first"
first_rc=$?
set -e
[ "$rc" -eq 1 ] || fail "the second cycle into one directory: exit $rc, expected 1"
grep -q "is locked by process $first" "$tmp/second.err" || fail "second run's message: $(cat "$tmp/second.err")"
[ "$first_rc" -eq 0 ] || fail "the first cycle: exit $first_rc ($(cat "$tmp/first.err"))"
python3 -c "import json,sys; s=json.load(open(sys.argv[1])); assert s['complete'] and s['status']=='complete', s" \
  "$tmp/c/summary.json" || fail "the first run's summary is not complete"

# A run killed outright leaves a lock file whose flock died with it: the resume runs.
"$gp" "${cycle[@]}" --out "$tmp/k" > /dev/null 2>&1 &
victim=$!
for _ in $(seq 1 600); do
  [ -s "$tmp/k/cycle.csv" ] && [ "$(wc -l < "$tmp/k/cycle.csv")" -ge 2 ] && break
  sleep 0.05
done
kill -KILL "$victim"
wait "$victim" 2> /dev/null || true
[ "$(cat "$tmp/k/.granpack.lock")" = "$victim" ] || fail "the lock file does not name the killed run"
"$gp" "${cycle[@]}" --out "$tmp/k" > "$tmp/resume.out" || fail "resume after SIGKILL: $(cat "$tmp/resume.out")"
grep -q "5 of 5 levels done" "$tmp/resume.out" || fail "resume: $(cat "$tmp/resume.out")"

# prepare: the lock is OUT.lock, removed at the end.
"$gp" prepare --protocol D --n 100 --seed 2 --pressure 1e4 -o "$tmp/p.gps" -q > /dev/null &
prep=$!
for _ in $(seq 1 600); do [ -e "$tmp/p.gps.lock" ] && break; sleep 0.02; done
set +e
"$gp" prepare --protocol D --n 100 --seed 2 --pressure 1e4 -o "$tmp/p.gps" -q > /dev/null 2> "$tmp/prep.err"
rc=$?
wait "$prep"
set -e
if [ -e "$tmp/p.gps.lock" ]; then fail "prepare left its lock file"; fi
[ "$rc" -eq 1 ] && grep -q "p.gps.lock is locked by process $prep" "$tmp/prep.err" \
  || fail "second prepare: exit $rc, $(cat "$tmp/prep.err")"
echo "run_locks: ok"
