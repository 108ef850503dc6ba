#!/usr/bin/env bash
# Seed S of SMF 3D and its per-frame ablation, same recipe as scripts/train_models.sh (issue 16: is the S6 L2-dV gap systematic?)
# (scripts/train_models.sh is seed 1; the bundled model and eval/default_model are that run.) ~50 minutes on one core.
set -euo pipefail
cd "$(dirname "$0")/../.."
seed="${1:?usage: train_seed.sh SEED [RUNS_DIR]}"; runs="${2:-/work/runs/seed$seed}"; mkdir -p "$runs"; data=/work/data/smf_v2
base='"area_weighted_jacobian_loss":true,"window_state":"reset","displacement_origin":"rest","skinning_weights":"learned"'
small_lr="{$base,\"lr\":1e-4,\"kc_lr\":1e-3,\"jacobian_weight\":1e-4,\"rest_gate\":0.05,\"velocity_weight\":50}"
train() { local name="$1"; shift
  OMP_NUM_THREADS=1 nice -n 5 ./build/examples/train --dataset "$data" --out "$runs/$name" --preset fast --kc-steps 1500 --kc-batch 8 \
    --window-count 1 --val-every 500 --ckpt-every 200 --max-val 4 --seed "$seed" --prior skinning --rest-every 8 "$@" > "$runs/$name.out" 2>&1; }
train smf3d --steps 2000 --config "$small_lr"
./build/examples/export_model $runs/smf3d/model.smfc $runs/smf3d.smfc --window-state reset --corrective-smoothing 0.9
train perframe --no-temporal --steps 2000 --config "$small_lr"
./build/examples/export_model $runs/perframe/model.smfc $runs/perframe.smfc --window-state reset
OMP_NUM_THREADS=1 nice -n 5 ./build/examples/evaluate --dataset $data --model "SMF 3D seed $seed=$runs/smf3d.smfc" --model "per-frame seed $seed=$runs/perframe.smfc" \
  --no-codes --max-sequences 8 --md2 /usr/share/assimp/models/MD2/sydney.md2 --md2-annotation data/annotations/sydney.json \
  --out $runs/eval > $runs/eval.out 2>&1
