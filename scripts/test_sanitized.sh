#!/usr/bin/env bash
# Layer test suites built with AddressSanitizer + UBSan (-O1, line tables; into build-asan/) and
# run; any sanitizer report fails the run.
#   scripts/test_sanitized.sh [LAYER ...]     (default: every layer: io tensor nn geom ode eval data model)
# Built with clang where it is installed (install_deps.sh --tests; the fuzzers' compiler, and a
# second compiler beside the Release build's gcc: a result that depends on the compiler fails
# here), else with the default compiler. scripts/test.sh (CI) runs io tensor nn geom ode eval (5
# minutes with the build); all eight take 9 minutes to build and 11 to run on 2 cores (README).
set -euo pipefail
cd "$(dirname "$0")/.."
layers=("$@")
[ ${#layers[@]} -gt 0 ] || layers=(io tensor nn geom ode eval data model)
compiler=()
debug="-g1"
if command -v clang++ > /dev/null; then
  compiler=(-DCMAKE_CXX_COMPILER=clang++)
  debug="-gline-tables-only"
fi
mkdir -p build-asan
cmake -S . -B build-asan "${compiler[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 $debug" \
  -DSMF_SANITIZE=ON -DSMF_BUILD_EXAMPLES=OFF -DSMF_BUILD_BENCHMARKS=OFF > build-asan/build.log 2>&1 || { cat build-asan/build.log; exit 1; }
targets=()
for l in "${layers[@]}"; do targets+=(--target "smf_test_$l"); done
cmake --build build-asan -j"$(nproc)" "${targets[@]}" >> build-asan/build.log 2>&1 || { tail -60 build-asan/build.log; exit 1; }
# OpenMP's runtime keeps thread pools alive at exit: leak detection would report those.
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
regex="^($(IFS='|'; echo "${layers[*]}"))\$"
ctest --test-dir build-asan -R "$regex" --output-on-failure -j1
