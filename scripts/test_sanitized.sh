#!/usr/bin/env bash
# Layer test suites built with AddressSanitizer + UBSan (-O1 -g, into build-asan/) and run; any
# sanitizer report fails the run.
#   scripts/test_sanitized.sh [LAYER ...]     (default: io tensor nn geom ode data model eval)
# Not part of scripts/test.sh (CI): its build would about double CI's time (README, "Fuzzing the
# readers"); data and model take about 40 more minutes so on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
layers=("$@")
[ ${#layers[@]} -gt 0 ] || layers=(io tensor nn geom ode data model eval)
mkdir -p build-asan
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DSMF_SANITIZE=ON \
  -DSMF_BUILD_EXAMPLES=OFF -DSMF_BUILD_BENCHMARKS=OFF > build-asan/build.log 2>&1 || { cat build-asan/build.log; exit 1; }
targets=()
for l in "${layers[@]}"; do targets+=(--target "smf_test_$l"); done
cmake --build build-asan -j"$(nproc)" "${targets[@]}" >> build-asan/build.log 2>&1 || { tail -60 build-asan/build.log; exit 1; }
# OpenMP's runtime keeps thread pools alive at exit: leak detection would report those.
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
regex="^($(IFS='|'; echo "${layers[*]}"))\$"
ctest --test-dir build-asan -R "$regex" --output-on-failure -j1
