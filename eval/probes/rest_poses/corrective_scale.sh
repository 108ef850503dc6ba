#!/usr/bin/env bash
# corrective_scale.sh: the bundled 3D model's share of its learned correction, chosen on the two
# validation sets (eval/probes/README.md, "The bundled 3D model's correction, chosen on validation";
# set rows in corrective_scale.csv). Run after scripts/train_models.sh, from the repository root.
set -euo pipefail
out=/work/runs/big
for s in 1 0.5 0.25; do
  ./build/examples/export_model runs/smf3d/model.smfc $out/cs$s.smfc --window-state reset --corrective-smoothing 0.9 --corrective-scale $s > /dev/null
done
m=(--model full=$out/cs1.smfc --model cs0.5=$out/cs0.5.smfc --model cs0.25=$out/cs0.25.smfc --model w=runs/weights_only.smfc)
for v in val_seed7 valrp_seed7; do
  OMP_NUM_THREADS=1 ./build/examples/evaluate --dataset /work/data/$v "${m[@]}" --no-codes --max-sequences 16 \
    --sets unseen_motion,unseen_character,unseen_both,quadruped --out $out/cs_$v > /dev/null 2>&1
done
