#!/usr/bin/env bash
# eval/probes/seed2/run.sh (run from anywhere; writes to /work/runs/seed2): the seed study: smf3d and perframe of scripts/train_models.sh with --seed 2, then S1-S5 L2-dV beside the seed-1 models
cd /work/main
data=/work/data/smf_v4; runs=/work/runs/seed2
base='"area_weighted_jacobian_loss":true,"window_state":"reset","displacement_origin":"rest","skinning_weights":"learned","skinning_bones":"seen","sw_mirror":true'
small_lr="{$base,\"lr\":1e-4,\"kc_lr\":1e-3,\"jacobian_weight\":1e-4,\"rest_gate\":0.05,\"velocity_weight\":50}"
train() { local name="$1"; shift
  OMP_NUM_THREADS=1 ./build/examples/train --dataset "$data" --out "$runs/$name" --preset fast --kc-steps 1500 --kc-batch 8 \
    --window-count 1 --val-every 500 --ckpt-every 200 --max-val 4 --seed 2 --prior skinning --rest-every 8 "$@" > "$runs/$name.out" 2>&1; }
train smf3d --steps 2000 --config "$small_lr" & a=$!
train perframe --no-temporal --steps 2000 --config "$small_lr" & b=$!
wait $a; wait $b
./build/examples/export_model $runs/smf3d/model.smfc $runs/smf3d.smfc --window-state reset --corrective-smoothing 0.9 --corrective-scale 0.25
./build/examples/export_model $runs/perframe/model.smfc $runs/perframe.smfc --window-state reset --corrective-scale 0.25
OMP_NUM_THREADS=2 ./build/examples/evaluate --dataset $data --no-codes --max-sequences 8 --sets unseen_motion,unseen_character,unseen_both,unseen_genus1,quadruped \
  --model "SMF (3D) s1=models/smf_3d.smfc" --model "per-frame s1=runs/perframe.smfc" \
  --model "SMF (3D) s2=$runs/smf3d.smfc" --model "per-frame s2=$runs/perframe.smfc" --out $runs/eval > $runs/eval.log 2>&1
grep '^set' $runs/eval/metrics.csv | cut -d, -f2,5,8,9
