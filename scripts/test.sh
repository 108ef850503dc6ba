#!/usr/bin/env bash
# Builds the test binaries and the example programs, then runs the whole test suite through ctest.
# (Benchmarks are built by scripts/build.sh with no arguments; they are never part of the tests.)
set -euo pipefail
cd "$(dirname "$0")/.."
# The glTF validator the output checks use, where npm is there and it is not yet (a skipped check otherwise).
if [ ! -d .tools/node_modules/gltf-validator ] && command -v npm > /dev/null; then
  timeout 120 npm install --silent --no-audit --no-fund --prefix .tools gltf-validator@2.0.0-dev.3.10 ||
    echo "test.sh: gltf-validator not installed (no registry?), its check is skipped" >&2
fi
SMF_CMAKE_ARGS="-DSMF_BUILD_BENCHMARKS=OFF" bash scripts/build.sh
ctest --test-dir build --output-on-failure -j1
