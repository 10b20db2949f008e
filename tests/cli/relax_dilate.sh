#!/usr/bin/env bash
# CLI: relax --dilate opens every contact of a state (cell lengths and positions times
# 1 + d: Phi / (1 + d)^3 exactly, z = 0) and the bounded contraction jams it again;
# --checkpoint-seconds rewrites OUT during the DEM run, and relax OUT goes on from it.
source "$(dirname "$0")/d150_fixture.bash" "$1"

"$gp" analyze "$in" --json > "$tmp/in.json"
# No step: the dilated state as written.
"$gp" relax "$in" -p 1e4 --dilate 0.005 --max-steps 0 -o "$tmp/open.gps" --json --quiet > "$tmp/open.json" || [ $? -eq 3 ]
# The contraction at I <= 1e-3, with a checkpoint every 0.01 s of wall time.
"$gp" relax "$in" -p 1e4 --dilate 0.005 --imax 1e-3 --checkpoint-seconds 0.01 -o "$tmp/jam.gps" --json --quiet > "$tmp/jam.json"
python3 - "$tmp/in.json" "$tmp/open.json" "$tmp/jam.json" <<'PY'
import json, sys
a, o, j = (json.load(open(f)) for f in sys.argv[1:4])
assert abs(o["phi"] / (a["phi"] / 1.005**3) - 1) < 1e-12, (o["phi"], a["phi"])
assert o["z"] == 0 and o["equilibrium"] is False, o
assert j["equilibrium"] is True, j["message"]
assert j["dem_steps"] > 1000, j["dem_steps"]               # it had to contract
assert o["phi"] < j["phi"] < 0.66, (o["phi"], j["phi"])    # jammed again, denser than open
assert 4.0 < j["z_star"] < 5.2, j["z_star"]                # a frictional network (mu = 0.3)
assert abs(j["pressure"] / 1e4 - 1) < 1e-4, j["pressure"]
PY

# Stopped half way (out of steps, exit 3): OUT holds the state; relax OUT finishes.
status=0
"$gp" relax "$in" -p 1e4 --dilate 0.005 --imax 1e-3 --max-steps 3000 -o "$tmp/half.gps" --quiet > /dev/null || status=$?
[ $status -eq 3 ] || fail "relax out of steps must exit 3, got $status"
"$gp" relax "$tmp/half.gps" -p 1e4 --imax 1e-3 -o "$tmp/rest.gps" --json --quiet > "$tmp/rest.json"
python3 - "$tmp/open.json" "$tmp/rest.json" <<'PY'
import json, sys
o, r = (json.load(open(f)) for f in sys.argv[1:3])
assert r["equilibrium"] is True and o["phi"] < r["phi"], (o["phi"], r["phi"])
PY

# Killed outright (SIGKILL) during a slow contraction: the last checkpoint is in OUT.
"$gp" relax "$in" -p 1e4 --dilate 0.005 --imax 1e-5 --checkpoint-seconds 0.1 -o "$tmp/kill.gps" --quiet > /dev/null &
pid=$!
sleep 1  # the whole contraction takes 3.3 s in Release
kill -9 $pid 2> /dev/null || fail "the slow contraction ended within 1 s: the kill test needs a longer run"
wait $pid 2> /dev/null || true
[ -s "$tmp/kill.gps" ] || fail "no checkpoint written in 1 s with --checkpoint-seconds 0.1"
"$gp" analyze "$tmp/kill.gps" --json > "$tmp/kill.json"
python3 - "$tmp/open.json" "$tmp/kill.json" <<'PY'
import json, sys
o, k = (json.load(open(f)) for f in sys.argv[1:3])
assert k["n"] == o["n"] and k["phi"] > o["phi"], (o["phi"], k["phi"])   # contracting
PY

# --agitate alone is refused with a message.
status=0
"$gp" relax "$in" -p 1e4 --agitate 1 -o "$tmp/x.gps" --quiet 2> "$tmp/err.txt" > /dev/null || status=$?
[ $status -eq 1 ] || fail "--agitate without --dilate must exit 1, got $status"
grep -q -- "--agitate needs --dilate" "$tmp/err.txt" || fail "no message for --agitate alone: $(cat "$tmp/err.txt")"
echo "relax_dilate: ok"
