#!/usr/bin/env bash
# The main job: install what is missing, build, and run the bundled default.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/examples/train_toy
