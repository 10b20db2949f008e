#!/usr/bin/env bash
# CLI: impossible inputs are refused by every reader and every option (docs/cli.md, exit
# statuses; docs/state-format.md): a non-finite pressure in a .gps, .xyz or .data header,
# a grain 1e300 m away, a NaN or infinite number option, a word where a number goes; the
# messages say what and where, numbers in %g, exit 1 with "granpack: error:".
source "$(dirname "$0")/d150_fixture.bash" "$1"

expect_refusal() {  # WANT COMMAND...: exit 1, "granpack: error:", WANT in the message
  local want=$1; shift
  set +e; "$gp" "$@" > "$tmp/out" 2> "$tmp/err"; local rc=$?; set -e
  [ "$rc" -eq 1 ] || fail "$*: exit $rc, expected 1 ($(cat "$tmp/err"))"
  grep -q "^granpack: error: " "$tmp/err" || fail "$*: no 'granpack: error:' prefix: $(cat "$tmp/err")"
  grep -qF -- "$want" "$tmp/err" || fail "$*: message $(cat "$tmp/err"), expected '$want'"
  if grep -qE '[0-9]{30}' "$tmp/err"; then fail "$*: a number printed with 30 digits: $(cat "$tmp/err")"; fi
}

# pressure inf: .gps header, .xyz comment line, .data title.
sed 's/^pressure .*/pressure inf/' "$in" > "$tmp/inf.gps"
expect_refusal "pressure = inf" analyze "$tmp/inf.gps"
"$gp" convert "$in" "$tmp/s.xyz"
"$gp" convert "$in" "$tmp/s.data"
sed '2s/pressure=[^ ]*/pressure=inf/' "$tmp/s.xyz" > "$tmp/inf.xyz"
expect_refusal "pressure = inf" analyze "$tmp/inf.xyz"
sed '1s/pressure = [^,]*/pressure = inf/' "$tmp/s.data" > "$tmp/inf.data"
expect_refusal "pressure = inf" analyze "$tmp/inf.data"
sed 's/^material.young .*/material.young inf/' "$in" > "$tmp/young.gps"
expect_refusal "Material::young = inf" analyze "$tmp/young.gps"
sed 's/^cell.length .*/cell.length 0.005 inf 0.005/' "$in" > "$tmp/cell.gps"
expect_refusal "cell length L2 = inf" analyze "$tmp/cell.gps"
# A grain at x = -1e300: refused (P would be nan and kappa inf).
awk '/^3 / { $3 = "-1e300" } { print }' "$in" > "$tmp/far.gps"
expect_refusal "grain 3: position" analyze "$tmp/far.gps"

# Number options: nan, inf and words are refused with the option's name.
expect_refusal "--mu: nan is not a finite number" relax "$in" --pressure 1e4 --mu nan -o "$tmp/x.gps"
expect_refusal "--pressure: inf is not a finite number" relax "$in" --pressure inf -o "$tmp/x.gps"
expect_refusal "--pressure: abc is not a number" relax "$in" --pressure abc -o "$tmp/x.gps"
expect_refusal "--tol-force: nan is not a finite number" relax "$in" --pressure 1e4 --tol-force nan -o "$tmp/x.gps"
expect_refusal "--pmax: 1e400 is not a finite number" cycle "$in" --pmax 1e400 --out "$tmp/c"
expect_refusal "--pressure: -5 must be > 0" relax "$in" --pressure -5 -o "$tmp/x.gps"
expect_refusal "--dt-fraction: Value 0.9 not in range (0 < x < 0.5)" relax "$in" --pressure 1e4 --dt-fraction 0.9 -o "$tmp/x.gps"
# Usage errors: exit 1 with the prefix too.
expect_refusal "--bogus" relax "$in" --pressure 1e4 --bogus -o "$tmp/x.gps"
expect_refusal "required" relax "$in" -o "$tmp/x.gps"
# --json: one JSON object with error and termination, also for a usage error.
set +e; "$gp" relax "$in" --pressure abc -o "$tmp/x.gps" --json > "$tmp/out.json" 2> /dev/null; set -e
python3 -c "import json,sys; j=json.load(open(sys.argv[1])); assert j['termination']=='usage_error' and 'not a number' in j['error'], j" "$tmp/out.json" \
  || fail "--json usage error: $(cat "$tmp/out.json")"
[ ! -e "$tmp/x.gps" ] || fail "a refused run wrote its output"
echo "impossible_inputs: ok"
