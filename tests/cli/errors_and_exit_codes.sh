#!/usr/bin/env bash
# CLI: exit statuses (0 done, 1 error, 3 not converged with output written), error
# messages naming file and line, --help on every subcommand.
set -uo pipefail
gp=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

for sub in "" prepare relax analyze; do
  "$gp" $sub --help > "$tmp/help.txt" 2>&1 || fail "--help of '$sub' exits non-zero"
  grep -q -- "--help" "$tmp/help.txt" || fail "--help of '$sub' prints no options"
done
grep -q -- "--tol-force" <<< "$("$gp" relax --help)" || fail "relax --help lacks --tol-force"
grep -q -- "--max-steps" <<< "$("$gp" relax --help)" || fail "relax --help lacks --max-steps"

"$gp" prepare --protocol D --n 100 --seed 1 --pressure 1e4 -o "$tmp/s.gps" --quiet --max-steps 50 > /dev/null
status=$?
[ $status -eq 3 ] || fail "a run out of steps must exit 3, got $status"
[ -s "$tmp/s.gps" ] || fail "a run out of steps must still write its output"

"$gp" relax "$tmp/s.gps" --pressure 1e4 --max-steps 10 -o "$tmp/r.gps" --quiet --json > "$tmp/r.json"
status=$?
[ $status -eq 3 ] || fail "relax out of steps must exit 3, got $status"
[ -s "$tmp/r.gps" ] || fail "relax out of steps must still write OUT"
grep -q '"equilibrium": false' "$tmp/r.json" || fail "JSON must say equilibrium false"

# A broken grain line: the message names the file and the line.
head -n 20 "$tmp/s.gps" > "$tmp/bad.gps"
echo "7 0.0005 1 2" >> "$tmp/bad.gps"
"$gp" analyze "$tmp/bad.gps" > /dev/null 2> "$tmp/err.txt"
status=$?
[ $status -eq 1 ] || fail "a bad file must exit 1, got $status"
grep -q "bad.gps:21" "$tmp/err.txt" || fail "error must name bad.gps:21, got: $(cat "$tmp/err.txt")"

"$gp" relax "$tmp/missing.gps" --pressure 1e4 -o "$tmp/x.gps" 2> "$tmp/err.txt"
[ $? -ne 0 ] || fail "a missing input must fail"
grep -qi "missing.gps" "$tmp/err.txt" || fail "error must name the missing file"

"$gp" relax "$tmp/s.gps" --pressure -5 -o "$tmp/x.gps" 2> "$tmp/err.txt"
[ $? -ne 0 ] || fail "a negative pressure must be refused"
grep -qi "pressure" "$tmp/err.txt" || fail "error must name --pressure"
# --newton-divergence: 0 (off) or a ratio above 1; anything else refused at the command line.
for bad in 0.5 abc; do
  "$gp" relax "$tmp/s.gps" --pressure 1e4 --newton-divergence "$bad" -o "$tmp/x.gps" 2> "$tmp/err.txt"
  [ $? -ne 0 ] || fail "--newton-divergence $bad must be refused"
  grep -q -- "--newton-divergence" "$tmp/err.txt" || fail "error must name --newton-divergence, got: $(cat "$tmp/err.txt")"
done
# --newton-backbone-threshold: a fraction of the mean normal force in [0, 1).
for bad in 1 -1e-4; do
  "$gp" relax "$tmp/s.gps" --pressure 1e4 --newton-backbone-threshold "$bad" -o "$tmp/x.gps" 2> "$tmp/err.txt"
  [ $? -ne 0 ] || fail "--newton-backbone-threshold $bad must be refused"
  grep -q -- "--newton-backbone-threshold" "$tmp/err.txt" \
    || fail "error must name --newton-backbone-threshold, got: $(cat "$tmp/err.txt")"
done
"$gp" relax "$tmp/s.gps" --pressure 1e4 --max-steps 10 --newton-divergence 0 --preconditioner completed \
  -o "$tmp/x.gps" --quiet > /dev/null 2> "$tmp/err.txt"
[ $? -eq 3 ] || fail "--newton-divergence 0 --preconditioner completed must be accepted: $(cat "$tmp/err.txt")"
echo "errors_and_exit_codes: ok"
