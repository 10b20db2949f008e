# The C and D tables of docs/validation.md ("C's and D's compaction over a cycle") from the cycle
# tables of idown_C.sh and idown_D.sh; run it in their output directory (runs/idown).
import csv, os, statistics as st
def load(f):
    return list(csv.DictReader(open(f))) if os.path.exists(f) else []
def dphi(r):
    up={round(float(x['pressure'])):float(x['phi']) for x in r if x['branch']=='up'}
    dn={round(float(x['pressure'])):float(x['phi']) for x in r if x['branch']=='down'}
    return up, dn
out=[]
# C table
ps=[31622777,10000000,3162278,1000000,316228,100000,31623,10000]
out.append('| sample | ' + ' | '.join('%.3g Pa'%p for p in ps) + ' | cycle wall |')
out.append('|---|' + '---|'*(len(ps)+1))
i4all=[]
for k in range(5):
    a=load(f'C-i4/sample-{k}/cycle.csv'); b=load(f'C-i5/sample-{k}/cycle.csv')
    if a and len(a)==17: i4all.append(float(a[-1]['phi'])-float(a[0]['phi']))
    if not (a and b and len(b)==17): continue
    ua,da=dphi(a); ub,db=dphi(b)
    out.append(f'| C {k} | ' + ' | '.join('%+.2e → %+.2e'%(da[p]-ua[p], db[p]-ub[p]) for p in ps) +
               ' | %.0f → %.0f s |'%(sum(float(x['wall_seconds']) for x in a), sum(float(x['wall_seconds']) for x in b)))
ctab='\n'.join(out)
ci4='+%.2e ± %.1e (five samples, all positive)'%(st.mean(i4all), st.stdev(i4all)) if len(i4all)>1 else ''
# D table
out=['| sample | Φ(1 kPa, start) | ΔΦ_irr(10 kPa): 1e-4 → 1e-5 | ΔΦ_irr(3.16 kPa) | Φ(end) − Φ(start) | z*, x0 at the end | cycle wall |','|---|---|---|---|---|---|---|']
for k in range(3):
    a=load(f'D1k-i4/sample-{k}/cycle.csv'); b=load(f'D1k-i5/sample-{k}/cycle.csv')
    if not a: continue
    ua,da=dphi(a)
    row=f'| D {k} | {float(a[0]["phi"]):.4f} | '
    if b and len(b)==21:
        ub,db=dphi(b)
        row+='%+.2e → %+.2e | %+.2e → %+.2e | %+.2e → %+.2e | %.3f, %.1f %% → %.3f, %.1f %% | %.0f → %.0f s |'%(
            da[10000]-ua[10000], db[10000]-ub[10000], da[3162]-ua[3162], db[3162]-ub[3162],
            float(a[-1]['phi'])-float(a[0]['phi']), float(b[-1]['phi'])-float(b[0]['phi']),
            float(a[-1]['z_star']), 100*float(a[-1]['x0']), float(b[-1]['z_star']), 100*float(b[-1]['x0']),
            sum(float(x['wall_seconds']) for x in a), sum(float(x['wall_seconds']) for x in b))
    else:
        row+='%+.2e → (running) | %+.2e → | %+.2e → | %.3f, %.1f %% → | %.0f → s |'%(da[10000]-ua[10000], da[3162]-ua[3162], float(a[-1]['phi'])-float(a[0]['phi']), float(a[-1]['z_star']), 100*float(a[-1]['x0']), sum(float(x['wall_seconds']) for x in a))
    out.append(row)
dtab='\n'.join(out)
print(ctab); print(ci4); print(dtab)
