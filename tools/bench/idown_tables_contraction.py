# The D series (n = 1000, from 1 kPa) unloaded three ways: I <= 1e-4 both ways (D1k-i4),
# 1e-5 both ways (D1k-i5), 1e-5 with the contraction at 1e-3 (D1k-i5c). Run from
# runs/idown (or docs/bench/unloading_bound, with the copied tables); prints a markdown table.
import csv, json, os, sys
def load(f):
    return list(csv.DictReader(open(f))) if os.path.exists(f) else []
def table(d, k):
    for f in (f'{d}/sample-{k}/cycle.csv', f'{d}-sample-{k}.csv'):
        r = load(f)
        if r: return r
    return []
print('| sample | unloading | Φ(end) − Φ(start) | ΔΦ_irr(10 kPa) | collapsed levels | z*, x0 at the end | DEM steps down |')
print('|---|---|---|---|---|---|---|')
for k in range(3):
    for d, name in (('D1k-i4', 'I ≤ 1e-4 both ways'), ('D1k-i5', 'I ≤ 1e-5 both ways'),
                    ('D1k-i5c', 'I ≤ 1e-5, contraction ≤ 1e-3')):
        r = table(d, k)
        if len(r) != 21:
            print(f'| D {k} | {name} | (running: {len(r)} of 21 levels) | | | | |'); continue
        up = {round(float(x['pressure'])): float(x['phi']) for x in r if x['branch'] == 'up'}
        dn = {round(float(x['pressure'])): float(x['phi']) for x in r if x['branch'] == 'down'}
        # a collapse: the level's stress fell below 0.01 P (min_stress_ratio, where
        # recorded), else a level that re-jammed denser by > 1e-3 in one step down
        col = []
        for i, x in enumerate(r):
            m = x.get('min_stress_ratio', '')
            if m not in ('', None):
                if float(m) < 0.01: col.append(i)
            elif x['branch'] == 'down' and float(x['phi']) - float(r[i-1]['phi']) > 1e-3:
                col.append(i)
        steps = sum(int(x['dem_steps']) for x in r if x['branch'] == 'down')
        print(f'| D {k} | {name} | {float(r[-1]["phi"]) - float(r[0]["phi"]):+.2e} | '
              f'{dn[10000] - up[10000]:+.2e} | {", ".join(map(str, col)) or "none"} | '
              f'{float(r[-1]["z_star"]):.3f}, {100*float(r[-1]["x0"]):.1f} % | ' + f'{steps:,}'.replace(',', ' ') + ' |')
