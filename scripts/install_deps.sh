#!/usr/bin/env bash
# Installs the Debian packages smf needs, only those missing. Idempotent; needs root or sudo.
#   scripts/install_deps.sh [--tests] [--output-checks]
# --tests also installs clang, whose libFuzzer the suite's fuzz_readers test builds with and which
# builds the sanitized suites (scripts/test.sh passes it; without clang that test is skipped).
# --output-checks also installs the real clients the output tests use where present (Blender with
# NumPy for its glTF importer, node with the Khronos glTF validator from npm into .tools/, Chromium
# with three.js from npm for viewer/index.html).
set -euo pipefail
cd "$(dirname "$0")/.."
packages=(build-essential cmake libeigen3-dev doctest-dev libtinyobjloader-dev nlohmann-json3-dev
          libspectra-dev libsuitesparse-dev libassimp-dev assimp-testmodels libcli11-dev libdnnl-dev
          ocl-icd-opencl-dev)  # libdnnl-dev's CMake config requires OpenCL (only recommended by the package)
checks=false
if [ "${1:-}" = "--tests" ]; then
  packages+=(clang libclang-rt-14-dev libomp-dev)  # the runtimes (libFuzzer, ASan; OpenMP) are only recommended by clang
  shift
fi
if [ "${1:-}" = "--output-checks" ]; then
  checks=true
  packages+=(blender python3-numpy chromium)
  command -v npm > /dev/null || packages+=(nodejs npm)  # a node from elsewhere (nodesource) brings its own npm
fi
validator() { if $checks; then bash scripts/install_gltf_validator.sh; bash scripts/install_viewer.sh; fi; }
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  validator
  exit 0
fi
echo "smf: installing ${missing[*]}" >&2
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
validator
