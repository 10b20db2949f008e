"""Table I's D row (gas compressed with friction, 10 kPa) for three friction coefficients:
z* and Phi against mu, plotted to table1_mu.png.

    PYTHONPATH=build/python python3 examples/python/table1_mu.py [N] [OUT.png]

N grains per state (default 1000; the paper's D row is n = 4000 at mu = 0.3).
"""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import granpack

n = int(sys.argv[1]) if len(sys.argv) > 1 else 1000
out = sys.argv[2] if len(sys.argv) > 2 else "table1_mu.png"
mus = [0.1, 0.3, 0.6]
rows = []
for mu in mus:
    state, r = granpack.prepare(protocol="D", n=n, seed=1, pressure=1e4, mu_d=mu)
    rows.append(r)
    print(f"mu {mu}: Phi {r['phi']:.4f}  z* {r['z_star']:.3f}  x0 {100 * r['x0']:.1f} %  "
          f"equilibrium {r['equilibrium']}")

fig, (a, b) = plt.subplots(1, 2, figsize=(8, 3.2))
a.plot(mus, [r["z_star"] for r in rows], "o-")
a.set(xlabel="mu", ylabel="z*", title=f"D, n = {n}, 10 kPa")
b.plot(mus, [r["phi"] for r in rows], "s-")
b.set(xlabel="mu", ylabel="Phi")
fig.tight_layout()
fig.savefig(out, dpi=120)
print("wrote", out)
