#!/usr/bin/env bash
# eval.sh OUT MODEL... (label=path): validation (seed 7), sydney all 16, faerie all 16, [test sets if TEST=1]
cd /work/main; out=/work/runs/big/$1; shift; m=(); for x in "$@"; do m+=(--model "$x"); done
E="./build/examples/evaluate --keypoint-skinning ${SEEN:+--keypoint-skinning-seen} --no-codes"
export OMP_NUM_THREADS=${T:-1}
$E --dataset /work/data/val_seed7 "${m[@]}" --max-sequences 16 --sets unseen_motion,unseen_character,unseen_both,quadruped --out $out/val > $out.val.log 2>&1
$E --dataset /work/data/valrp_seed7 "${m[@]}" --max-sequences 16 --sets unseen_motion,unseen_character,unseen_both,quadruped --out $out/valrp > $out.valrp.log 2>&1
$E --dataset /work/data/smf_v2 "${m[@]}" --sets md2 --max-sequences 1000 --md2 /usr/share/assimp/models/MD2/sydney.md2 --md2-annotation data/annotations/sydney.json --out $out/sydney > $out.syd.log 2>&1
$E --dataset /work/data/smf_v2 "${m[@]}" --sets md2 --max-sequences 1000 --md2 /usr/share/assimp/models/MD2/faerie.md2 --md2-annotation data/annotations/faerie.json --out $out/faerie > $out.fae.log 2>&1
[ "${TEST:-0}" = 1 ] && $E --dataset /work/data/smf_v2 "${m[@]}" --max-sequences 8 --out $out/test > $out.test.log 2>&1
for s in val valrp sydney faerie test; do [ -f $out/$s/metrics.csv ] && grep '^set' $out/$s/metrics.csv | cut -d, -f2,5,6,8,9; done
