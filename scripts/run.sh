#!/usr/bin/env bash
# The main job: install what is missing, build, and transfer CMU mocap (01_01, from Debian's
# assimp-testmodels) with the bundled model onto two characters it never saw: a generated
# character of another build, and Quake II's sydney.md2. Writes an OBJ sequence, frames.npy, a
# point cache (motion.pc2 with rest.obj) and a glTF animation (motion.glb) for each under out/,
# and a preview picture of 8 frames (out/*.png).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh make_character transfer
model=models/smf_3d.smfc
motion=/usr/share/assimp/models/BVH/01_01.bvh
./build/examples/make_character out/character --seed 101 --faces 1500 --girth 1.35 --belly 0.9 --legs 0.9
./build/examples/transfer --checkpoint "$model" --mesh out/character/rest.obj \
  --annotation out/character/annotation.json --motion "$motion" --fps 30 --frames 300 --out out/character_01_01 \
  --preview out/character_01_01.png
./build/examples/transfer --checkpoint "$model" --mesh /usr/share/assimp/models/MD2/sydney.md2 \
  --annotation data/annotations/sydney.json --motion "$motion" --fps 30 --frames 300 --out out/sydney_01_01 \
  --preview out/sydney_01_01.png
echo "smf: wrote out/character_01_01 and out/sydney_01_01 (frame_0000.obj ..., frames.npy, motion.pc2 with rest.obj, motion.glb), previews out/character_01_01.png and out/sydney_01_01.png"
