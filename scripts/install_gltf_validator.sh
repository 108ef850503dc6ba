#!/usr/bin/env bash
# The Khronos glTF validator (npm gltf-validator, pinned) into .tools/node_modules, for the
# output check tests/blender/check_glb.sh; nothing to do when it is there or npm is not.
# Never fails: without it that check is skipped, with the reason printed.
cd "$(dirname "$0")/.."
[ -d .tools/node_modules/gltf-validator ] && exit 0
command -v npm > /dev/null || exit 0
echo "smf: installing gltf-validator (npm) into .tools/" >&2
timeout 120 npm install --silent --no-audit --no-fund --prefix .tools gltf-validator@2.0.0-dev.3.10 ||
  echo "smf: gltf-validator not installed (no registry?), its check is skipped" >&2
exit 0
