#!/usr/bin/env bash
# Seed S of SMF 3D and its per-frame ablation, with the 3D recipe of scripts/train_models.sh (kept in
# step with it by hand; that script is seed 1: the bundled model and eval/default_model), side by side
# on two cores (about 20 minutes), exported as train_models.sh exports them and evaluated on the
# same sets and on all 16 of sydney.md2's animations (issue 16: are the L2-dV gaps systematic?); since
# 2026-12-25 both take one stage 0 (learned weights alone, trained first: --skin-weights-from), as there:
#   bash eval/probes/train_seed.sh SEED [RUNS_DIR] [DATA_DIR]   (defaults /work/runs/seedS, /work/data/smf_v4)
set -euo pipefail
cd "$(dirname "$0")/../.."
seed="${1:?usage: train_seed.sh SEED [RUNS_DIR] [DATA_DIR]}"; runs="${2:-/work/runs/seed$seed}"; data="${3:-/work/data/smf_v4}"
mkdir -p "$runs"
base='"area_weighted_jacobian_loss":true,"window_state":"reset","displacement_origin":"rest","skinning_weights":"learned","skinning_bones":"seen","sw_mirror":true'
small_lr="{$base,\"lr\":1e-4,\"kc_lr\":1e-3,\"jacobian_weight\":1e-4,\"rest_gate\":0.05,\"velocity_weight\":50}"
train() { local name="$1"; shift
  OMP_NUM_THREADS=1 ./build/examples/train --dataset "$data" --out "$runs/$name" --preset fast --kc-steps "${KC_STEPS:-1500}" --kc-batch 8 \
    --window-count 1 --val-every 500 --ckpt-every 200 --max-val 4 --seed "$seed" --prior skinning --rest-every 8 "$@" > "$runs/$name.out" 2>&1; }
KC_STEPS=0 train weights_only --steps 0 --config "{$base}"
shared=(--skin-weights-from "$runs/weights_only/model.smfc")
train smf3d --steps 2000 "${shared[@]}" --config "$small_lr" & a=$!
train perframe --no-temporal --steps 2000 "${shared[@]}" --config "$small_lr" & b=$!
wait $a && wait $b
./build/examples/export_model "$runs/smf3d/model.smfc" "$runs/smf3d.smfc" --window-state reset --corrective-smoothing 0.9 --corrective-scale 0.25
./build/examples/export_model "$runs/perframe/model.smfc" "$runs/perframe.smfc" --window-state reset --corrective-scale 0.25
models=(--model "SMF 3D seed $seed=$runs/smf3d.smfc" --model "per-frame seed $seed=$runs/perframe.smfc")
OMP_NUM_THREADS=1 ./build/examples/evaluate --dataset "$data" "${models[@]}" --no-codes --max-sequences 8 \
  --md2 /usr/share/assimp/models/MD2/sydney.md2 --md2-annotation data/annotations/sydney.json --out "$runs/eval" > "$runs/eval.out" 2>&1 &
a=$!
OMP_NUM_THREADS=1 ./build/examples/evaluate --dataset "$data" "${models[@]}" --sets md2 --no-codes --max-sequences 1000 \
  --md2 /usr/share/assimp/models/MD2/sydney.md2 --md2-annotation data/annotations/sydney.json --out "$runs/eval_sydney_all" > "$runs/eval_sydney_all.out" 2>&1
wait $a
echo "train_seed: $runs/eval/metrics.md, $runs/eval_sydney_all/metrics.md"
