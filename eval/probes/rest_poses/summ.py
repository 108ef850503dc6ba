import csv, sys, collections
# summ.py EVALDIR...: sequence-weighted L2-V per model over val, valrp; sydney; faerie
for d in sys.argv[1:]:
    res = collections.OrderedDict()
    for part in ['val', 'valrp', 'sydney', 'faerie', 'test']:
        try: rows = list(csv.DictReader(open(f'{d}/{part}/metrics.csv')))
        except FileNotFoundError: continue
        rows = [r for r in rows if r['scope'] == 'set']
        agg = collections.defaultdict(lambda: [0.0, 0])
        for r in rows:
            k = r['method'] if 'method' in r else r['model']
            n = int(r['sequences']); v = float(r['l2_v_cm'])
            if part == 'test': res.setdefault(k, {})[r['set']] = v; continue
            agg[k][0] += n * v; agg[k][1] += n
        for k, (s, n) in agg.items(): res.setdefault(k, {})[part] = s / n
    print(d)
    for k, v in res.items(): print(f'  {k:32s} ' + ' '.join(f'{p} {x:.3f}' for p, x in v.items()))
