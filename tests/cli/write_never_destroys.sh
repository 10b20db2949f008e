#!/usr/bin/env bash
# CLI: a write never destroys (docs/cli.md, exit statuses; docs/state-format.md). A relax
# that fails numerically leaves OUT byte-identical (also when OUT is the input) and says
# numerical_failure with the step; a state that cannot be read back is never written;
# -o onto a FIFO or a directory is refused and the node stays; /dev/null and /dev/stdout
# are written in place.
source "$(dirname "$0")/d150_fixture.bash" "$1"

# The 1e300 step of the issue: OUT is the input, and stays byte-identical.
cp "$in" "$tmp/s.gps"
cp "$in" "$tmp/orig.gps"
set +e
"$gp" relax "$tmp/s.gps" --pressure 1e300 -o "$tmp/s.gps" --quiet --json > "$tmp/out.json" 2> "$tmp/err"
rc=$?
set -e
[ "$rc" -eq 1 ] || fail "relax -p 1e300: exit $rc, expected 1"
cmp -s "$tmp/s.gps" "$tmp/orig.gps" || fail "relax -p 1e300 changed its input/output file"
grep -q "granpack: error: relax: numerical failure at step" "$tmp/err" || fail "message: $(cat "$tmp/err")"
python3 - "$tmp/out.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
assert j["termination"] == "numerical_failure", j
assert "numerical failure" in j["error"], j
PY
[ "$(ls "$tmp" | grep -c tmp)" -eq 0 ] || fail "a temporary file was left: $(ls "$tmp")"

# Two grains at the same position: refused or failed, never an unreadable output.
cp "$in" "$tmp/good.gps"
awk 'BEGIN { done = 0 } /^1 / && !done { split(prev, a, " "); $3 = a[3]; $4 = a[4]; $5 = a[5]; done = 1 }
     { prev = $0; print }' "$in" > "$tmp/twin.gps"
set +e
"$gp" relax "$tmp/twin.gps" --pressure 1e4 --max-steps 2000 -o "$tmp/good.gps" --quiet > /dev/null 2> "$tmp/err"
set -e
"$gp" analyze "$tmp/good.gps" > /dev/null || fail "the output of a relax from coincident grains cannot be read: $(cat "$tmp/err")"

# A NaN strain rate in the header: refused on reading; the existing output is untouched.
sed 's/^cell.strain_rate .*/cell.strain_rate nan 0 0/' "$in" > "$tmp/nan.gps"
cp "$in" "$tmp/kept.gps"
set +e
"$gp" relax "$tmp/nan.gps" --pressure 1e4 -o "$tmp/kept.gps" --quiet > /dev/null 2> "$tmp/err"
rc=$?
set -e
[ "$rc" -eq 1 ] || fail "cell.strain_rate nan: exit $rc"
grep -q "strain rate" "$tmp/err" || fail "message must name the strain rate: $(cat "$tmp/err")"
cmp -s "$tmp/kept.gps" "$in" || fail "the existing output changed"

# Special files: a FIFO is refused and stays a FIFO; a directory is refused.
mkfifo "$tmp/f.gps"
set +e
timeout 20 "$gp" convert "$in" "$tmp/f.gps" 2> "$tmp/err"
rc=$?
set -e
[ "$rc" -eq 1 ] || fail "convert onto a FIFO: exit $rc"
[ -p "$tmp/f.gps" ] || fail "the FIFO was replaced"
grep -q "a FIFO, not a regular file" "$tmp/err" || fail "FIFO message: $(cat "$tmp/err")"
mkdir "$tmp/d.gps"
set +e
"$gp" convert "$in" "$tmp/d.gps" 2> "$tmp/err"
rc=$?
set -e
[ "$rc" -eq 1 ] && [ -d "$tmp/d.gps" ] || fail "convert onto a directory: exit $rc"

# /dev/null and /dev/stdout are written in place (never renamed over).
"$gp" convert "$in" /dev/null || fail "convert to /dev/null"
[ -c /dev/null ] || fail "/dev/null is no longer a device"
"$gp" convert "$in" /dev/stdout > "$tmp/stdout.gps" || fail "convert to /dev/stdout"
"$gp" analyze /dev/stdin < "$tmp/stdout.gps" > /dev/null || fail "/dev/stdout got no readable state"
echo "write_never_destroys: ok"
