#!/usr/bin/env bash
# annotate --from with step 1b's turned limb bones given the target's lengths as well as its
# directions (a variant of annotation_transfer.hpp's limbs_turned_onto, built from a copy of the
# header), against the header as it is: mean / worst cm per pair and over the pairs, sources of
# seeds 1-8 onto A-poses and idle poses of seeds 41-48 (the tuning poses), and the pair 17 -> 87.
#   bash eval/probes/from_limb_lengths.sh [BUILD_DIR]    (needs make_character and annotate; ~4 minutes)
set -euo pipefail
cd "$(dirname "$0")/../.."
build="${1:-build}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/inc/smf/data/keypoints"
header=include/smf/data/keypoints/annotation_transfer.hpp
sed 's/(turn ? Eigen::RowVector3d(bone.norm() \* target.normalized()) : bone)/(turn ? target : bone)/' "$header" \
  > "$tmp/inc/smf/data/keypoints/annotation_transfer.hpp"
if cmp -s "$header" "$tmp/inc/smf/data/keypoints/annotation_transfer.hpp"; then echo "from_limb_lengths: the header's line changed; fix the sed" >&2; exit 1; fi
g++ -std=c++17 -O2 -march=native -DNDEBUG -fopenmp -I"$tmp/inc" -Iinclude -Iexamples -I/usr/include/eigen3 examples/annotate.cpp \
  -o "$tmp/annotate_lengths" -lassimp -ltinyobjloader
pairs() {  # annotate, make_character's posing option, source seeds, target seeds
  local ann=$1 pose=$2 ss ts
  read -r -a ss <<< "$3"; read -r -a ts <<< "$4"
  for j in "${!ss[@]}"; do
    "$build/examples/make_character" "$tmp/s" --seed "${ss[$j]}" --faces 2000 > /dev/null
    "$build/examples/make_character" "$tmp/t" --seed "${ts[$j]}" --faces 2000 "$pose" "${ts[$j]}" > /dev/null
    { "$ann" --from "$tmp/s/rest.obj" "$tmp/s/annotation.json" "$tmp/t/rest.obj" "$tmp/t/out.json" --against "$tmp/t/annotation.json" 2>&1 || true; } |
      awk -v p="${ss[$j]} -> ${ts[$j]}" '/error_cm/ {n++; m += $NF; if ($NF > w) w = $NF} /cannot propagate/ {print p, "refused"}
                                       END {if (n) printf "%s mean %.2f worst %.2f\n", p, m / n, w}'
  done | awk '{print} / mean / {m += $5; if ($7 > w) w = $7; n++} END {if (n) printf "over %d annotated: mean %.2f worst %.2f\n", n, m / n, w}'
}
for ann in "$build/examples/annotate" "$tmp/annotate_lengths"; do
  echo "== $([ "$ann" = "$build/examples/annotate" ] && echo "lengths kept (the header)" || echo "the target's lengths")"
  echo "A-poses:"; pairs "$ann" --a-pose "$(seq -s' ' 1 8)" "$(seq -s' ' 41 48)"
  echo "idle poses:"; pairs "$ann" --rest-pose "$(seq -s' ' 1 8)" "$(seq -s' ' 41 48)"
  echo "17 -> 87, A-pose:"; pairs "$ann" --a-pose 17 87
done
