#!/usr/bin/env bash
# eval/probes/bones_seen/evaluate.sh OUT NAME=MODEL...: the test sets (8 each, S6 sydney), sydney and faerie all 16,
# the seed-7 validation set (eval/probes/README.md); both keypoint skinnings; a line per model
cd "$(dirname "$0")/../../.."; mkdir -p "$1"; out=$1; shift; m=(); for x in "$@"; do m+=(--model "$x"); done
E="./build/examples/evaluate --keypoint-skinning --keypoint-skinning-seen --no-codes"
export OMP_NUM_THREADS=${T:-1}
$E --dataset /work/data/smf_v2 "${m[@]}" --max-sequences 8 --md2 /usr/share/assimp/models/MD2/sydney.md2 --md2-annotation data/annotations/sydney.json --out $out/test > $out.test.log 2>&1 &
$E --dataset /work/data/val_seed7 "${m[@]}" --max-sequences 16 --sets unseen_motion,unseen_character,unseen_both,quadruped --out $out/val > $out.val.log 2>&1
wait
$E --dataset /work/data/smf_v2 "${m[@]}" --sets md2 --max-sequences 1000 --md2 /usr/share/assimp/models/MD2/sydney.md2 --md2-annotation data/annotations/sydney.json --out $out/sydney > $out.syd.log 2>&1 &
$E --dataset /work/data/smf_v2 "${m[@]}" --sets md2 --max-sequences 1000 --md2 /usr/share/assimp/models/MD2/faerie.md2 --md2-annotation data/annotations/faerie.json --out $out/faerie > $out.fae.log 2>&1
wait
python3 - $out <<'PY'
import csv,sys
out=sys.argv[1]
tab={}
for part in ['test','val','sydney','faerie']:
    for r in csv.DictReader(open(f'{out}/{part}/metrics.csv')):
        if r['scope']!='set': continue
        key=part+':'+r['set']
        tab.setdefault(r['model'],{})[key]=(float(r['l2_v_cm']),float(r['l2_dv_cm']),int(r['sequences']))
for m,d in tab.items():
    val=[v for k,v in d.items() if k.startswith('val:')]
    vm=sum(a*n for a,_,n in val)/sum(n for *_,n in val)
    t=[d.get('test:'+s,(float('nan'),0,0))[0] for s in ['unseen_motion','unseen_character','unseen_both','unseen_genus1','quadruped','md2']]
    print(f"{m:40s} S1-S6 "+' '.join(f'{x:.3f}' for x in t)+f" | dV S6 {d['test:md2'][1]:.3f} | sydney {d['sydney:md2'][0]:.3f} dV {d['sydney:md2'][1]:.3f} | faerie {d['faerie:md2'][0]:.3f} | val {vm:.3f}")
PY
