#!/usr/bin/env bash
# eval/probes/bones_seen/train.sh NAME WEIGHTS (learned | keypoint): scripts/train_models.sh's smf3d recipe on
# smf_v2 with the bones-seen prior ("skinning_bones":"seen"); runs in $RUNS (default /work/runs/bones_seen), ~12 min
cd "$(dirname "$0")/../../.."
mkdir -p "${RUNS:-/work/runs/bones_seen}"
name=$1; weights=$2
base="\"area_weighted_jacobian_loss\":true,\"window_state\":\"reset\",\"displacement_origin\":\"rest\",\"skinning_weights\":\"$weights\",\"skinning_bones\":\"seen\""
small_lr="{$base,\"lr\":1e-4,\"kc_lr\":1e-3,\"jacobian_weight\":1e-4,\"rest_gate\":0.05,\"velocity_weight\":50}"
OMP_NUM_THREADS=1 ./build/examples/train --dataset /work/data/smf_v2 --out ${RUNS:-/work/runs/bones_seen}/$name --preset fast --kc-steps 1500 --kc-batch 8 \
  --window-count 1 --val-every 500 --ckpt-every 200 --max-val 4 --seed 1 --prior skinning --rest-every 8 --steps 2000 --config "$small_lr" > ${RUNS:-/work/runs/bones_seen}/$name.out 2>&1
./build/examples/export_model ${RUNS:-/work/runs/bones_seen}/$name/model.smfc ${RUNS:-/work/runs/bones_seen}/$name.smfc --window-state reset --corrective-smoothing 0.9 >> ${RUNS:-/work/runs/bones_seen}/$name.out 2>&1
