#!/usr/bin/env bash
# Reproduces the bundled models and the ablations they are evaluated against, on 2 cores:
#   scripts/train_models.sh [DATA_DIR] [RUNS_DIR]      (defaults /work/data/smf_v2, runs/)
# 1. generates the data set (16 characters: 14 humans, one with holes, one quadruped; 1000-1600
#    faces; 10 procedural motion categories and CMU 01_01; 96 frames each; seed 1; ~15 s),
# 2. trains four models with the same budget, two at a time, one thread each (OpenMP's two threads
#    gain less than two runs side by side): SMF 3D and "no Kinetic Codes", then per-frame (no
#    temporal module) and SMF 2D. Each is 2000 Kinetic Codes steps + 1900 motion-field steps
#    (~28 minutes), the `fast` preset, seed 1.
# 3. exports the weights (window_state reset; see config.hpp) to models/smf_3d.smfc and
#    models/smf_2d.smfc with their logs, the ablations (and SMF 3D with window_state carry) to
#    RUNS_DIR/*.smfc for scripts/evaluate_models.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
data="${1:-/work/data/smf_v2}"
runs="${2:-runs}"
bash scripts/build.sh make_dataset train export_model
[ -f "$data/split.json" ] || ./build/examples/make_dataset "$data" --seed 1 --characters 16 --holed 1 --quadrupeds 1 \
  --faces 1000:1600 --frames 96 --bvh /usr/share/assimp/models/BVH/01_01.bvh
mkdir -p "$runs"
train() {  # name, extra options
  local name="$1"
  shift
  OMP_NUM_THREADS=1 ./build/examples/train --dataset "$data" --out "$runs/$name" --preset fast --kc-steps 2000 --kc-batch 8 \
    --window-count 1 --val-every 300 --ckpt-every 100 --max-val 4 --seed 1 --steps 1900 "$@" > "$runs/$name.out" 2>&1
}
pair() {  # two trainings side by side; fails if either does
  train $1 & local a=$!
  train $2 & local b=$!
  wait $a || { echo "train_models: $1 failed, see $runs/${1%% *}.out" >&2; exit 1; }
  wait $b || { echo "train_models: $2 failed, see $runs/${2%% *}.out" >&2; exit 1; }
}
pair "smf3d" "nokc --no-kinetic-codes"
pair "perframe --no-temporal" "smf2d --keypoint-dim 2"
export_to() { ./build/examples/export_model "$runs/$1/model.smfc" "$2" --window-state "$3"; }
export_to smf3d models/smf_3d.smfc reset
export_to smf2d models/smf_2d.smfc reset
export_to smf3d "$runs/smf3d_carry.smfc" carry
export_to nokc "$runs/nokc.smfc" reset
export_to perframe "$runs/perframe.smfc" reset
cp "$runs/smf3d/train_log.csv" models/smf_3d_train_log.csv
cp "$runs/smf3d/train_log.png" models/smf_3d_train_log.png
cp "$runs/smf3d/train_log_cm.png" models/smf_3d_train_log_cm.png
cp "$runs/smf2d/train_log.csv" models/smf_2d_train_log.csv
tail -n 3 "$runs"/*.out
