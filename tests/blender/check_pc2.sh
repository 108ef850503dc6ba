#!/usr/bin/env bash
# The point cache in a real client: transfer 60 frames of CMU 01_01 onto a generated character
# with the bundled model, then Blender (background) plays motion.pc2 on rest.obj through its Mesh
# Cache modifier and compares with frames.npy (check_pc2.py). Exit 77 (skipped) without blender.
#   check_pc2.sh MAKE_CHARACTER TRANSFER SOURCE_DIR WORK_DIR
set -euo pipefail
if ! command -v blender > /dev/null; then
  echo "blender_pc2: skipped, blender is not installed (apt-get install blender)"
  exit 77
fi
make_character="$1" transfer="$2" src="$3" work="$4"
rm -rf "$work"
"$make_character" "$work/character" --seed 7 --faces 800 > /dev/null
"$transfer" --checkpoint "$src/models/smf_3d.smfc" --mesh "$work/character/rest.obj" \
  --annotation "$work/character/annotation.json" --motion /usr/share/assimp/models/BVH/01_01.bvh \
  --fps 30 --frames 60 --no-obj --out "$work/out" 2> /dev/null
blender --background --factory-startup --python "$src/tests/blender/check_pc2.py" -- "$work/out" 2>&1 | grep "check_pc2:"
exit "${PIPESTATUS[0]}"
