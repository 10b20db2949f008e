#!/usr/bin/env bash
# CLI: what the readers say (docs/state-format.md): a UTF-8 byte order mark is skipped;
# binary garbage is escaped (\xNN) and a long excerpt cut, never echoed raw; a key given
# twice is refused in every format (.gps, .xyz, .data, .dump); analyze reports the
# largest Hertz contact pressure and shear stress (paper eqs. 8-9), and relax warns once
# past the grains' elastic limit.
source "$(dirname "$0")/d150_fixture.bash" "$1"

expect_refusal() {  # WANT FILE: analyze FILE exits 1 and says WANT
  set +e; "$gp" analyze "$2" > /dev/null 2> "$tmp/err"; local rc=$?; set -e
  [ "$rc" -eq 1 ] || fail "analyze $2: exit $rc, expected 1"
  grep -qF -- "$1" "$tmp/err" || fail "analyze $2: message $(cat "$tmp/err"), expected '$1'"
}

# BOM
{ printf '\xef\xbb\xbf'; cat "$in"; } > "$tmp/bom.gps"
"$gp" analyze "$tmp/bom.gps" > /dev/null || fail "a UTF-8 BOM must be skipped"
"$gp" convert "$in" "$tmp/s.xyz"
{ printf '\xef\xbb\xbf'; cat "$tmp/s.xyz"; } > "$tmp/bom.xyz"
"$gp" analyze "$tmp/bom.xyz" > /dev/null || fail "a UTF-8 BOM must be skipped in .xyz"

# Binary garbage: escaped, no control byte reaches the terminal; a long token is cut.
{ head -n 3 "$in"; printf 'cell.strain_rate \x1b[31m\x01\xff 0 0\n'; } > "$tmp/bin.gps"
expect_refusal '\x1b' "$tmp/bin.gps"
if LC_ALL=C grep -q $'[\x01-\x08\x0b-\x1f\x7f\xff]' "$tmp/err"; then fail "raw control bytes in: $(cat -v "$tmp/err")"; fi
{ head -n 3 "$in"; printf 'cell.strain_rate %s 0 0\n' "$(head -c 20000 /dev/zero | tr '\0' 'x')"; } > "$tmp/long.gps"
expect_refusal "..." "$tmp/long.gps"
[ "$(wc -c < "$tmp/err")" -lt 1000 ] || fail "a 20 kB token was echoed whole"

# Keys given twice, in every format.
awk '{ print } /^pressure / { print }' "$in" > "$tmp/twice.gps"
expect_refusal "given twice" "$tmp/twice.gps"
sed '2s/pressure=/pressure=1 pressure=/' "$tmp/s.xyz" > "$tmp/twice.xyz"
expect_refusal "given twice" "$tmp/twice.xyz"
"$gp" convert "$in" "$tmp/s.data"
awk '{ print } / atoms$/ { print }' "$tmp/s.data" > "$tmp/twice.data"
expect_refusal "the 'atoms' line is given twice" "$tmp/twice.data"
sed '1s/pressure = /pressure = 5, pressure = /' "$tmp/s.data" > "$tmp/title.data"
expect_refusal "title: 'pressure' is given twice" "$tmp/title.data"
"$gp" convert "$in" "$tmp/s.dump"
awk '{ print } /^ITEM: NUMBER OF ATOMS/ { getline n; print n; print; print n }' "$tmp/s.dump" > "$tmp/twice.dump"
expect_refusal "'ITEM: NUMBER OF ATOMS' is given twice" "$tmp/twice.dump"
sed 's/^ITEM: ATOMS id /ITEM: ATOMS id id /' "$tmp/s.dump" > "$tmp/col.dump"
expect_refusal "column 'id' is given twice" "$tmp/col.dump"

# Contact stresses: p_max and tau_max = 0.31 p_max, and relax's warning past the limit.
"$gp" analyze "$in" --json > "$tmp/a.json"
python3 - "$tmp/a.json" <<'PY' || fail "analyze p_max/tau_max: $(cat "$tmp/a.json")"
import json, sys
j = json.load(open(sys.argv[1]))
p, t = j["p_max"], j["tau_max"]
# 10 kPa glass: kappa^(-1/2) = 0.0051, p_max ~ 0.85 E~ kappa^(-1/2) (N/<N>)^(1/3): 0.3-1 GPa
assert 1e8 < p < 2e9, p
assert abs(t - 0.31 * p) < 1e-9 * p, (p, t)
PY
"$gp" analyze "$in" | grep -q "p_max = " || fail "analyze text lacks p_max"
"$gp" relax "$in" -p 1e4 --max-steps 10 --elastic-limit 1e6 -o "$tmp/r.gps" -q > /dev/null 2> "$tmp/err" || true
[ "$(grep -c "granpack: warning: .*elastic limit" "$tmp/err")" -eq 1 ] || fail "relax warning: $(cat "$tmp/err")"
"$gp" relax "$in" -p 1e4 --max-steps 10 -o "$tmp/r.gps" -q > /dev/null 2> "$tmp/err" || true
if grep -q "elastic limit" "$tmp/err"; then fail "a 10 kPa state passes glass's limit: $(cat "$tmp/err")"; fi
echo "reader_messages: ok"
