#!/usr/bin/env bash
# three.js (npm three, pinned) into .tools/node_modules, and the files viewer/index.html imports
# copied beside it into viewer/three/ (git-ignored), so that the page loads nothing from the network.
# Idempotent; nothing to do when viewer/three/ holds this version. Never fails: without three.js the
# page says so and the check tests/viewer/check_viewer.sh is skipped, with the reason printed.
cd "$(dirname "$0")/.."
version=0.187.0
files=(LICENSE build/three.module.js build/three.core.js examples/jsm/loaders/GLTFLoader.js
       examples/jsm/controls/OrbitControls.js examples/jsm/utils/BufferGeometryUtils.js examples/jsm/utils/SkeletonUtils.js)
[ "$(cat viewer/three/VERSION 2> /dev/null)" = "$version" ] && exit 0
src=.tools/node_modules/three
if ! grep -q "\"version\": \"$version\"" "$src/package.json" 2> /dev/null; then
  if ! command -v npm > /dev/null; then
    echo "smf: npm is missing, so viewer/ has no three.js (scripts/install_deps.sh --output-checks installs npm)" >&2
    exit 0
  fi
  echo "smf: installing three@$version (npm) into .tools/" >&2
  if ! timeout 120 npm install --silent --no-audit --no-fund --prefix .tools "three@$version"; then
    echo "smf: three.js not installed (no registry?): viewer/ has no three.js and its check is skipped" >&2
    exit 0
  fi
fi
rm -rf viewer/three.tmp
for f in "${files[@]}"; do
  mkdir -p "viewer/three.tmp/$(dirname "$f")"
  if ! cp "$src/$f" "viewer/three.tmp/$f"; then
    echo "smf: $src/$f is missing (three@$version changed its layout?): viewer/ has no three.js" >&2
    rm -rf viewer/three.tmp
    exit 0
  fi
done
echo "$version" > viewer/three.tmp/VERSION
rm -rf viewer/three && mv viewer/three.tmp viewer/three
echo "smf: three.js $version copied into viewer/three/" >&2
exit 0
