#!/bin/bash
# Bond-orientational order of the states named on the command line: one row each
# (state, P, Phi, z*, Q6, mean q6, crystal-like grains, bonds per grain) for
# docs/validation.md. Usage: [GRANPACK=build/granpack] tools/bench/bond_order_table.sh STATE...
GP=${GRANPACK:-build/granpack}
for f in "$@"; do
  "$GP" analyze "$f" --bond-order --json | /usr/bin/python3 -c '
import json, sys
j = json.load(sys.stdin); b = j["bond_order"]
print("| %s | %.3g | %.5f | %.3f | %.4f | %.4f | %d (%.2f %%) | %.2f |" % (sys.argv[1], j["pressure"],
      j["phi"], j["z_star"], b["Q6"], b["mean_q6"], b["crystal_like"], 100 * b["crystal_fraction"],
      b["mean_neighbors"]))' "$f"
done
