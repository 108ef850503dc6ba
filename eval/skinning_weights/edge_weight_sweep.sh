#!/usr/bin/env bash
# Stage-0-only variants with the edge-vector term, for the table in README.md:
#   bash eval/skinning_weights/edge_weight_sweep.sh 3 10 30 100   (writes ${RUNS:-/work/runs}/edge/; ~3 min per weight)
cd "$(dirname "$0")/../.."
out="${RUNS:-/work/runs}/edge"  # RUNS=DIR to write elsewhere
mkdir -p "$out"
base='"area_weighted_jacobian_loss":true,"window_state":"reset","displacement_origin":"rest","skinning_weights":"learned"'
for w in "$@"; do
  OMP_NUM_THREADS=1 ./build/examples/train --dataset /work/data/smf_v2 --out $out/w$w --preset fast --kc-steps 0 --kc-batch 8 \
    --window-count 1 --val-every 500 --ckpt-every 200 --max-val 4 --seed 1 --prior skinning --rest-every 8 --steps 0 --sw-edge-weight $w \
    --config "{$base}" > $out/w$w.out 2>&1
  ./build/examples/export_model $out/w$w/model.smfc $out/w$w.smfc --window-state reset >/dev/null
  OMP_NUM_THREADS=1 ./build/examples/evaluate --dataset /work/data/smf_v2 --model w$w=$out/w$w.smfc --no-codes --max-sequences 8 \
    --md2 /usr/share/assimp/models/MD2/sydney.md2 --md2-annotation data/annotations/sydney.json --wks-cache /work/runs/wks_eval --out $out/eval_w$w > $out/eval_w$w.log 2>&1
done
