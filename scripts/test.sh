#!/usr/bin/env bash
# Builds the test binaries and the example programs, then runs the whole test suite through ctest.
# (Benchmarks are built by scripts/build.sh with no arguments; they are never part of the tests.)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh --tests     # clang for the fuzz test, beside what the build needs
bash scripts/install_gltf_validator.sh  # for the output checks, where npm is there (a skipped check otherwise)
bash scripts/install_viewer.sh          # three.js for viewer/index.html and its check, likewise
SMF_CMAKE_ARGS="-DSMF_BUILD_BENCHMARKS=OFF" bash scripts/build.sh
# Side by side where the tests allow it (a layer's suite takes both cores and runs alone: PROCESSORS 2).
ctest --test-dir build --output-on-failure -j"$(nproc)"
