#!/usr/bin/env bash
# Builds the test binaries and the example programs, runs the whole test suite through ctest, then
# the engine layers' suites built with AddressSanitizer + UBSan (scripts/test_sanitized.sh).
# (Benchmarks are built by scripts/build.sh with no arguments; they are never part of the tests.)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh --tests     # clang for the fuzz test and the sanitized suites, beside what the build needs
bash scripts/install_gltf_validator.sh  # for the output checks, where npm is there (a skipped check otherwise)
bash scripts/install_viewer.sh          # three.js for viewer/index.html and its check, likewise
SMF_CMAKE_ARGS="-DSMF_BUILD_BENCHMARKS=OFF" bash scripts/build.sh
# Side by side where the tests allow it (a layer's suite takes both cores and runs alone: PROCESSORS 2).
ctest --test-dir build --output-on-failure -j"$(nproc)"
# The engine's layers again, built with AddressSanitizer + UBSan by clang (build-asan/, about 5
# minutes on 2 cores); data and model take 15 more, beyond CI's time: scripts/test_sanitized.sh.
bash scripts/test_sanitized.sh io tensor nn geom ode eval
