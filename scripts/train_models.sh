#!/usr/bin/env bash
# Reproduces the bundled models and the ablations they are evaluated against, on 2 cores:
#   scripts/train_models.sh [DATA_DIR] [RUNS_DIR]      (defaults /work/data/smf_v4, runs/)
# 1. generates the data set (64 characters: 56 humans, 4 with holes, 4 quadrupeds, three in four of
#    them standing in an idle rest pose rather than the T-pose, as artist meshes do (arms down,
#    elbows and knees bent; rest_pose.hpp); 1000-1600 faces; 10 procedural motion categories and
#    CMU 01_01; 96 frames each; 6 characters held out; seed 1; ~1 minute, 550 MB),
# 2. trains five models, two at a time, one thread each (OpenMP's two threads gain less than two
#    runs side by side). All use the `fast` preset, seed 1, the skinning prior with
#    learned skinning weights (stage 0: SkinningWeightNet, 1000 full-batch steps on every frame, trained
#    once as "learned weights alone" and taken by SMF 3D and its two ablations: --skin-weights-from), 1500
#    Kinetic Codes steps, the skinning prior's vertices following the bones they see through the
#    body (skinning_bones seen), the weight net left-right symmetric (sw_mirror; both:
#    eval/probes/README.md, "Training bodies in idle rest poses"), the area-weighted Jacobian loss,
#    window_state reset in training as in use,
#    displacements from the character's rest keypoints (displacement_origin rest, as transfer uses
#    them), and one motion-field step in 8 on a character's rest pose held still (the identity the
#    tests check). SMF 3D and its ablations (per-frame: no temporal module; no Kinetic Codes) then
#    take 2000 motion-field steps of the small-lr recipe (lr 1e-4, Kinetic Codes at 1e-3, Jacobian
#    weight 1e-4: eval/corrective_experiments/) with the rest gate 0.05 (below) and the velocity term
#    (config velocity_weight 50: against the gate alone, L2-dV 4-13% lower on S1-S5 and equal on S6,
#    L2-V lower on every set); "learned weights alone" stops after stage 0 (the
#    corrective untrained: the prior by itself). SMF 2D (its skinning weights fitted to the 3D
#    keypoints) takes 4000 motion-field steps at lr 1e-3, with stage 0's edge-vector term (weight 100:
#    the mean squared edge-vector error beside the vertex error) and the rest gate 0.05 (the correction
#    zero where the prior leaves a face as at rest, config.hpp rest_gate: its identity exact). The 3D
#    models take the gate but not the edge term (with it their L2-V rose: eval/skinning_weights/README.md).
# 3. exports the weights to models/smf_3d.smfc and models/smf_2d.smfc with their logs, the
#    ablations to RUNS_DIR/*.smfc for scripts/evaluate_models.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
data="${1:-/work/data/smf_v4}"
runs="${2:-runs}"
bash scripts/build.sh make_dataset train export_model
[ -f "$data/split.json" ] || ./build/examples/make_dataset "$data" --seed 1 --characters 64 --holed 4 --quadrupeds 4 \
  --faces 1000:1600 --frames 96 --bvh /usr/share/assimp/models/BVH/01_01.bvh --test-characters 0.1 --rest-poses 0.75
mkdir -p "$runs"
train() {  # name, extra options (Kinetic Codes steps from KC_STEPS, default 1500: CLI11 takes an option once)
  local name="$1"
  shift
  OMP_NUM_THREADS=1 ./build/examples/train --dataset "$data" --out "$runs/$name" --preset fast --kc-steps "${KC_STEPS:-1500}" --kc-batch 8 \
    --window-count 1 --val-every 500 --ckpt-every 200 --max-val 4 --seed 1 --prior skinning --rest-every 8 "$@" > "$runs/$name.out" 2>&1
}
base='"area_weighted_jacobian_loss":true,"window_state":"reset","displacement_origin":"rest","skinning_weights":"learned","skinning_bones":"seen","sw_mirror":true'
small_lr="{$base,\"lr\":1e-4,\"kc_lr\":1e-3,\"jacobian_weight\":1e-4,\"rest_gate\":0.05,\"velocity_weight\":50}"
pair() {  # two trainings side by side (each a quoted option list); fails if either does
  eval "train $1" & local a=$!
  eval "train $2" & local b=$!
  wait $a || { echo "train_models: $1 failed, see $runs/${1%% *}.out" >&2; exit 1; }
  wait $b || { echo "train_models: $2 failed, see $runs/${2%% *}.out" >&2; exit 1; }
}
# Stage 0 once, the prior the 3D model and its ablations share (trained in each run, the net was
# initialised after the other modules, whose presence moved it: eval/probes/README.md, "The ablations' shared prior")
KC_STEPS=0 train weights_only --steps 0 --config "{$base}"
shared="--skin-weights-from '$runs/weights_only/model.smfc'"
pair "smf3d --steps 2000 $shared --config '$small_lr'" "smf2d --keypoint-dim 2 --steps 4000 --sw-edge-weight 100 --config '{$base,\"rest_gate\":0.05}'"
pair "perframe --no-temporal --steps 2000 $shared --config '$small_lr'" "nokc --no-kinetic-codes --steps 2000 $shared --config '$small_lr'"
export_to() { ./build/examples/export_model "$runs/$1/model.smfc" "$2" --window-state "$3" "${@:4}"; }
# the models with a corrective filter it over frames (config.hpp corrective_smoothing; eval/probes/);
# the per-frame ablation stays per frame, and learned weights alone have no corrective
# the 3D models apply a quarter of their learned correction (config.hpp corrective_scale): on the two
# validation sets of eval/probes/README.md ("Training bodies in idle rest poses") the whole of it was
# 0.5-3% worse on new humans and 29-51% on new quadrupeds than a quarter
export_to smf3d models/smf_3d.smfc reset --corrective-smoothing 0.9 --corrective-scale 0.25
export_to smf2d models/smf_2d.smfc reset --corrective-smoothing 0.9
export_to nokc "$runs/nokc.smfc" reset --corrective-smoothing 0.9 --corrective-scale 0.25
export_to perframe "$runs/perframe.smfc" reset --corrective-scale 0.25
export_to weights_only "$runs/weights_only.smfc" reset
cp "$runs/smf3d/train_log.csv" models/smf_3d_train_log.csv
cp "$runs/smf3d/train_log.png" models/smf_3d_train_log.png
cp "$runs/smf3d/train_log_cm.png" models/smf_3d_train_log_cm.png
python3 scripts/compress_png.py models/smf_3d_train_log.png models/smf_3d_train_log_cm.png  # 460 KB -> a few KB
cp "$runs/smf2d/train_log.csv" models/smf_2d_train_log.csv
tail -n 3 "$runs"/*.out
