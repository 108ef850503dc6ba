#!/usr/bin/env bash
# Every public header compiles on its own (a user includes just the one they need): each is
# compiled alone, syntax only, with the include paths and definitions of the Release build.
#   scripts/check_headers.sh        (after scripts/build.sh; about 5 minutes on 2 cores)
# Lists the headers that do not, with their first error, and fails then. Not part of the test
# command (CI's time); the unity-built suites include headers after others and cannot see it.
set -euo pipefail
cd "$(dirname "$0")/.."
flags=build/examples/CMakeFiles/make_dataset.dir/flags.make
[ -f "$flags" ] || { echo "check_headers: build first (bash scripts/build.sh)" >&2; exit 1; }
defines=$(sed -n 's/^CXX_DEFINES = //p' "$flags")
includes=$(sed -n 's/^CXX_INCLUDES = //p' "$flags")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
check() {  # header path under include/
  local unit="$tmp/$(echo "$1" | tr / _).cpp"
  echo "#include \"$1\"" > "$unit"
  # shellcheck disable=SC2086  # the build's flags, split as make splits them
  if ! c++ -std=c++17 -fsyntax-only -fopenmp $defines $includes "$unit" > "$unit.log" 2>&1; then
    echo "check_headers: $1 does not compile alone: $(grep -m1 'error' "$unit.log")"
    return 1
  fi
}
export -f check
export tmp defines includes
count=$(cd include && find smf -name '*.hpp' | wc -l)
if (cd include && find smf -name '*.hpp' | sort) | xargs -P"$(nproc)" -I{} bash -c 'cd include && check {}'; then
  echo "check_headers: all $count headers compile on their own"
else
  exit 1
fi
