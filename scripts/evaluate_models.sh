#!/usr/bin/env bash
# The evaluation in eval/default_model/ (Tables 1-3 and the drift of Figure 9), after
# scripts/train_models.sh:
#   scripts/evaluate_models.sh [DATA_DIR] [RUNS_DIR] [OUT_DIR]   (defaults /work/data/smf_v4, runs/, eval/default_model)
# OUT_DIR/metrics.{md,csv}     L2-V, L2-dV, L2-J, L2-N per set and per motion category: SMF 3D and 2D,
#                              no Kinetic Codes, per-frame, learned weights alone, keypoint skinning (all bones
#                              and bones seen), rest pose
# OUT_DIR/kinetic_codes.{md,csv}  Kinetic Codes reconstruction error, seen vs unseen motions
# OUT_DIR/render/*.png         the first sequence of each set: truth | each method coloured by vertex error
# OUT_DIR/drift.{md,csv,png}   per-frame L2-V over all 4511 frames of CMU 01_03 (120 fps, as recorded)
# OUT_DIR/drift_30fps/         the same clip resampled to the training data's 30 fps (1128 frames)
# OUT_DIR/md2_all/{sydney,faerie}/  every animation of the two Quake II characters (16 each, 198 frames),
#                              artist-animated meshes no model trained on (faerie.md2 is nowhere in training)
set -euo pipefail
cd "$(dirname "$0")/.."
data="${1:-/work/data/smf_v4}"
runs="${2:-runs}"
out="${3:-eval/default_model}"
bash scripts/build.sh evaluate
models=(--model "SMF (3D)=models/smf_3d.smfc" --model "SMF (2D)=models/smf_2d.smfc")
# The ablations, where scripts/train_models.sh (or a part of it) made them.
for ablation in "no Kinetic Codes=$runs/nokc.smfc" "per-frame (no temporal)=$runs/perframe.smfc" \
  "learned weights alone (no corrective)=$runs/weights_only.smfc"; do
  if [ -f "${ablation#*=}" ]; then models+=(--model "$ablation"); else echo "evaluate_models: ${ablation#*=} missing, its row left out" >&2; fi
done
models+=(--keypoint-skinning --keypoint-skinning-seen --rest-pose)
bvh=/usr/share/assimp/models/BVH/01_03.bvh
OMP_NUM_THREADS=1 ./build/examples/evaluate --dataset "$data" "${models[@]}" --md2 /usr/share/assimp/models/MD2/sydney.md2 \
  --md2-annotation data/annotations/sydney.json --max-sequences 8 --drift-bvh "$bvh" --render --out "$out" &
a=$!
OMP_NUM_THREADS=1 ./build/examples/evaluate --dataset "$data" "${models[@]}" --no-sets --no-codes --drift-bvh "$bvh" \
  --drift-fps 30 --out "$out/drift_30fps" &
b=$!
wait $a
wait $b
for c in sydney faerie; do
  OMP_NUM_THREADS=1 ./build/examples/evaluate --dataset "$data" "${models[@]}" --sets md2 --no-codes --max-sequences 1000 \
    --md2 /usr/share/assimp/models/MD2/$c.md2 --md2-annotation data/annotations/$c.json --out "$out/md2_all/$c" &
done
wait
python3 scripts/compress_png.py "$out"/render/*.png  # the heat maps, a few hundred KB -> tens
echo "evaluate_models: wrote $out/{metrics,kinetic_codes,drift}.md, $out/drift_30fps/drift.md and $out/md2_all/{sydney,faerie}/metrics.md"
