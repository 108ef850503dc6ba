#!/usr/bin/env bash
# The cross-fitted priors experiment (issue 16; eval/probes/README.md): scripts/train_models.sh's
# recipe for SMF (3D) and its per-frame ablation plus --sw-folds 4, side by side, one thread each.
#   bash eval/probes/cross_fit/train.sh [DATA_DIR] [RUNS_DIR]   (defaults /work/data/smf_v2, runs/)
set -euo pipefail
cd "$(dirname "$0")/../../.."
data="${1:-/work/data/smf_v2}"
runs="${2:-runs}"
bash scripts/build.sh train
mkdir -p "$runs"
base='"area_weighted_jacobian_loss":true,"window_state":"reset","displacement_origin":"rest","skinning_weights":"learned"'
small_lr="{$base,\"lr\":1e-4,\"kc_lr\":1e-3,\"jacobian_weight\":1e-4,\"rest_gate\":0.05,\"velocity_weight\":50}"
train() {
  local name="$1"
  shift
  OMP_NUM_THREADS=1 ./build/examples/train --dataset "$data" --out "$runs/$name" --preset fast --kc-steps 1500 --kc-batch 8 \
    --window-count 1 --val-every 500 --ckpt-every 200 --max-val 4 --seed 1 --prior skinning --rest-every 8 "$@" > "$runs/$name.out" 2>&1
}
train smf3d_cv --steps 2000 --sw-folds 4 --config "$small_lr" & a=$!
train perframe_cv --no-temporal --steps 2000 --sw-folds 4 --config "$small_lr" & b=$!
wait $a
wait $b
