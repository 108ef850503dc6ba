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
  --fps 30 --frames 60 --no-obj --out "$work/out" 2> "$work/transfer.log" || { cat "$work/transfer.log"; exit 1; }
# Blender's own output only when it fails (a Python error, a missing operator).
status=0
blender --background --factory-startup --python-exit-code 1 --python "$src/tests/blender/check_pc2.py" -- "$work/out" > "$work/blender.log" 2>&1 || status=$?
if [ "$status" -ne 0 ]; then cat "$work/blender.log"; else grep "check_pc2:" "$work/blender.log"; fi
exit "$status"
