#!/usr/bin/env bash
# The speed and memory figures of eval/speed/ (issue "evaluation", DESIGN.md performance targets):
#   scripts/bench_speed.sh [OUT_DIR]      (default eval/speed; ~15 minutes on 2 idle cores)
# inference.txt   frames/s and one-time preprocessing vs mesh size (1k, 5k, 15k, 30k faces), default
#                 and fast presets, 1 and 2 threads, with the FLOP rate against the fp32 roofline
#                 and against raw Eigen GEMM timed in the same run
# memory.txt      peak memory (VmHWM) of a 100- and a 10,000-frame motion on a 5k-face target, and
#                 of a 100- and a 1,000-frame motion on 1k, 15k and 30k faces (fast preset); the
#                 default preset at 30k faces (100 and 200 frames)
# train_step.txt  one training step on a 2k-face mesh (window of 32 frames), 1 and 2 threads
# Run it on an idle machine: every figure is a wall-clock time.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-eval/speed}"
bash scripts/build.sh bench_inference bench_train_step
mkdir -p "$out"
b=./build/benchmarks
{
  for threads in 1 2; do
    OMP_NUM_THREADS=$threads $b/bench_inference --presets fast,default --memory-faces 0
  done
} | tee "$out/inference.txt"
{
  OMP_NUM_THREADS=1 $b/bench_inference --faces "" --memory-faces 5000 --short 100 --long 10000
  for faces in 1000 15000 30000; do
    OMP_NUM_THREADS=1 $b/bench_inference --faces "" --memory-faces $faces --short 100 --long 1000
  done
  OMP_NUM_THREADS=1 $b/bench_inference --faces "" --memory-preset default --memory-faces 30000 --short 100 --long 200
} | tee "$out/memory.txt"
{
  for threads in 1 2; do
    echo "OMP_NUM_THREADS=$threads"
    OMP_NUM_THREADS=$threads $b/bench_train_step 2000
  done
} | tee "$out/train_step.txt"
