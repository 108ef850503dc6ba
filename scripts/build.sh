#!/usr/bin/env bash
# Configures and builds smf (Release) into build/: the given targets, or everything.
# Idempotent: a second run only rebuilds what changed. The log is build/build.log.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
mkdir -p build
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release ${SMF_CMAKE_ARGS:-} > build/build.log 2>&1 || { cat build/build.log; exit 1; }
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build build -j"$(nproc)" "${targets[@]}" >> build/build.log 2>&1 || { tail -60 build/build.log; exit 1; }
