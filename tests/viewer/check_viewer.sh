#!/usr/bin/env bash
# viewer/index.html in headless Chromium: transfer 40 frames of CMU 01_01 onto a generated character
# with the bundled model (as tests/blender/check_glb.sh does), serve the page and the .glb on
# 127.0.0.1, screenshot it with that file in both viewports at two frames, and judge the pictures
# (check_screenshots.py): the mesh and its keypoints drawn in each viewport, the two viewports alike,
# the mesh moved between the frames.
# Exit 77 (skipped, with the reason) without chromium or without three.js in viewer/three/
# (scripts/install_deps.sh --output-checks; scripts/install_viewer.sh).
#   check_viewer.sh MAKE_CHARACTER TRANSFER SOURCE_DIR WORK_DIR
# To see it fail: SMF_VIEWER_FRAMES="0 0" (the same frame twice) or SMF_VIEWER_GLB=missing.glb (a blank page).
set -euo pipefail
make_character="$1" transfer="$2" src="$3" work="$4"
read -r -a frames <<< "${SMF_VIEWER_FRAMES:-0 39}"
glb="${SMF_VIEWER_GLB:-motion.glb}"
chromium="$(command -v chromium || command -v chromium-browser || true)"
if [ -z "$chromium" ]; then
  echo "viewer_chromium: skipped, chromium is missing (scripts/install_deps.sh --output-checks)"
  exit 77
fi
if [ ! -f "$src/viewer/three/build/three.module.js" ]; then
  echo "viewer_chromium: skipped, three.js is not in $src/viewer/three/ (scripts/install_viewer.sh)"
  exit 77
fi
rm -rf "$work"
mkdir -p "$work/site"
"$make_character" "$work/character" --seed 7 --faces 800 > /dev/null
"$transfer" --checkpoint "$src/models/smf_3d.smfc" --mesh "$work/character/rest.obj" \
  --annotation "$work/character/annotation.json" --motion /usr/share/assimp/models/BVH/01_01.bvh \
  --fps 30 --frames 40 --no-obj --out "$work/out" 2> "$work/transfer.log" || { cat "$work/transfer.log"; exit 1; }
ln -s "$src/viewer" "$work/site/viewer"
ln -s ../out/motion.glb "$work/site/motion.glb"
python3 -u -m http.server 0 --bind 127.0.0.1 --directory "$work/site" > "$work/server.log" 2>&1 &
server=$!
trap 'kill "$server" 2> /dev/null || true' EXIT
port=""
for _ in $(seq 100); do
  port="$(grep -o 'port [0-9]*' "$work/server.log" | head -1 | cut -d' ' -f2 || true)"
  [ -n "$port" ] && break
  sleep 0.1
done
[ -n "$port" ] || { echo "viewer_chromium: the web server did not start"; cat "$work/server.log"; exit 1; }
shots=()
for f in "${frames[@]}"; do
  url="http://127.0.0.1:$port/viewer/index.html?a=../$glb&b=../$glb&frame=$f"
  # WebGL on the CPU (SwiftShader); --no-sandbox as root; virtual time runs until the page is idle.
  timeout 90 "$chromium" --headless --no-sandbox --no-first-run --user-data-dir="$work/profile" \
    --use-angle=swiftshader --enable-unsafe-swiftshader --hide-scrollbars --window-size=900,480 \
    --virtual-time-budget=5000 --screenshot="$work/frame_$f.png" "$url" > "$work/chromium_$f.log" 2>&1 ||
    { echo "viewer_chromium: chromium failed on $url"; cat "$work/chromium_$f.log"; exit 1; }
  [ -f "$work/frame_$f.png" ] || { echo "viewer_chromium: no screenshot of $url"; cat "$work/chromium_$f.log"; exit 1; }
  echo "viewer_chromium: $url -> $work/frame_$f.png"
  shots+=("$work/frame_$f.png")
done
python3 "$src/tests/viewer/check_screenshots.py" "${shots[@]}"
