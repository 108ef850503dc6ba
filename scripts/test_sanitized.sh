#!/usr/bin/env bash
# The layer test suites built with AddressSanitizer + UBSan (-O1 -g, into build-asan/) and run; any
# sanitizer report fails the run (scripts/test.sh calls this after the suite).
#   scripts/test_sanitized.sh [ctest -R regex, default: every layer suite]
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p build-asan
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DSMF_SANITIZE=ON \
  -DSMF_BUILD_EXAMPLES=OFF -DSMF_BUILD_BENCHMARKS=OFF > build-asan/build.log 2>&1 || { cat build-asan/build.log; exit 1; }
cmake --build build-asan -j"$(nproc)" >> build-asan/build.log 2>&1 || { tail -60 build-asan/build.log; exit 1; }
# OpenMP's runtime keeps thread pools alive at exit: leak detection would report those.
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir build-asan -R "${1:-^(io|tensor|nn|geom|ode|data|model|eval)$}" --output-on-failure -j1
