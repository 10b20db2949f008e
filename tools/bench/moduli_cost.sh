#!/bin/bash
# Cost of `granpack moduli` (full tensor and the stability certificate's eigenvalues) on
# the states named on the command line, pinned to one core, for docs/performance.md:
# one row each (state, contacts, unknowns, assembly, factorisation, 6 solves,
# eigenvalues, total wall time in s, K, G, K_V, G_V in MPa).
# Usage: [GRANPACK=build/granpack] [BENCH_CORE=0] [CONTACTS=stick] tools/bench/moduli_cost.sh STATE...
# A state as in docs/performance.md: build/granpack prepare --protocol D --n 4000 -o D4000.gps
GP=${GRANPACK:-build/granpack}
CORE=${BENCH_CORE:-0}
CONTACTS=${CONTACTS:-stick}
out=$(mktemp)
trap 'rm -f "$out"' EXIT
for f in "$@"; do
  start=$(date +%s.%N)
  taskset -c "$CORE" "$GP" moduli "$f" --contacts "$CONTACTS" --json > "$out" || [ $? -eq 3 ]
  end=$(date +%s.%N)
  /usr/bin/python3 - "$f" "$CONTACTS" "$start" "$end" "$out" <<'PY'
import json, sys
name, contacts, t0, t1, path = sys.argv[1:6]
j = json.load(open(path)); s = j["seconds"]
mpa = lambda x: "-" if x is None else "%.1f" % (x / 1e6)
print("| %s | %s | %d | %.2f | %.2f | %.2f | %.2f | %.2f | %s | %s | %s | %s | %s |" % (
    name, contacts, j["unknowns"], s["assembly"], s["factorization"], s["solves"], s["eigenvalues"],
    float(t1) - float(t0), mpa(j["bulk_modulus"]), mpa(j["shear_modulus"]),
    mpa(j["bulk_modulus_voigt"]), mpa(j["shear_modulus_voigt"]), "rigid" if j["rigid"] else j["message"]))
PY
done
