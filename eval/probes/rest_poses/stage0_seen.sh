#!/usr/bin/env bash
# stage0_seen.sh DATA NAME SEED: learned weights alone, on keypoint skinning with bones seen
# (EXTRA: more config fields, e.g. EXTRA=',"sw_mirror":true', which stage0_mirror.sh sets)
cd /work/main
base='"area_weighted_jacobian_loss":true,"window_state":"reset","displacement_origin":"rest","skinning_weights":"learned","skinning_bones":"seen"'
OMP_NUM_THREADS=1 ./build/examples/train --dataset "$1" --out /work/runs/big/$2 --preset fast --kc-steps 0 --kc-batch 8 \
  --window-count 1 --val-every 250 --ckpt-every 200 --max-val 4 --seed $3 --prior skinning --rest-every 8 --steps 0 \
  --config "{$base${EXTRA:-}}" > /work/runs/big/$2.out 2>&1
./build/examples/export_model /work/runs/big/$2/model.smfc /work/runs/big/$2.smfc --window-state reset >> /work/runs/big/$2.out 2>&1
