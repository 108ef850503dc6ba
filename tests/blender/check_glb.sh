#!/usr/bin/env bash
# motion.glb in real clients: transfer 100 frames of CMU 01_01 onto a generated character with the
# bundled model, then
#   validator  the Khronos glTF validator (npm gltf-validator, in SOURCE_DIR/.tools or NODE_PATH)
#              reports 0 errors (scripts/validate_gltf.js);
#   blender    Blender (background) imports it and matches frames.npy at 5 frames, two groups (check_glb.py).
# Exit 77 (skipped, with the reason) where the tool is not installed: scripts/install_deps.sh --output-checks.
#   check_glb.sh validator|blender MAKE_CHARACTER TRANSFER SOURCE_DIR WORK_DIR
set -euo pipefail
mode="$1" make_character="$2" transfer="$3" src="$4" work="$5"
export NODE_PATH="$src/.tools/node_modules${NODE_PATH:+:$NODE_PATH}"
case "$mode" in
  validator)
    if ! command -v node > /dev/null || ! node -e "require('gltf-validator')" 2> /dev/null; then
      echo "gltf_validator: skipped, node or the npm package gltf-validator is missing (scripts/install_deps.sh --output-checks)"
      exit 77
    fi ;;
  blender)
    if ! command -v blender > /dev/null ||
      ! blender --background --factory-startup --python-exit-code 1 --python-expr "import numpy" > /dev/null 2>&1; then
      echo "blender_glb: skipped, blender or python3-numpy (its glTF importer needs it) is missing (scripts/install_deps.sh --output-checks)"
      exit 77
    fi ;;
  *) echo "check_glb.sh: mode must be validator or blender, got '$mode'"; exit 2 ;;
esac
rm -rf "$work"
"$make_character" "$work/character" --seed 7 --faces 800 > /dev/null
"$transfer" --checkpoint "$src/models/smf_3d.smfc" --mesh "$work/character/rest.obj" \
  --annotation "$work/character/annotation.json" --motion /usr/share/assimp/models/BVH/01_01.bvh \
  --fps 30 --frames 100 --no-obj --out "$work/out" 2> "$work/transfer.log" || { cat "$work/transfer.log"; exit 1; }
if [ "$mode" = validator ]; then
  node "$src/scripts/validate_gltf.js" "$work/out/motion.glb"
  exit
fi
status=0
blender --background --factory-startup --python-exit-code 1 --python "$src/tests/blender/check_glb.py" -- \
  "$work/out/motion.glb" "$work/out/frames.npy" 30 0 1 63 64 99 > "$work/blender.log" 2>&1 || status=$?
if [ "$status" -ne 0 ]; then cat "$work/blender.log"; else grep "blender_check_glb:" "$work/blender.log"; fi
exit "$status"
