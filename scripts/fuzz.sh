#!/usr/bin/env bash
# Fuzzes the file readers with clang's libFuzzer under ASan + UBSan (tests/fuzz/fuzz_readers.cpp):
#   scripts/fuzz.sh [SECONDS per target, default 60] [TARGET ...]   (default: all of them)
# Seeds come from the repository, Debian's assimp-testmodels and a one-character data set made by
# build/examples/make_dataset when it is there; corpora grow in build/fuzz/corpus/, findings land in
# build/fuzz/findings/ and fail the script. Needs clang (apt-get install clang): without it the
# script exits 77 (ctest's skip; the fuzz_readers test runs it for 10 s per reader).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(npy npy_rows bvh joint_map md2 obj annotation coco openpose checkpoint dataset_split
                                      sequence_meta assimp_gltf assimp_dae)
command -v clang++ > /dev/null || { echo "fuzz: clang++ not installed (apt-get install clang): skipped" >&2; exit 77; }
out=build/fuzz
mkdir -p "$out/findings"
bin="$out/fuzz_readers"
if [ ! -x "$bin" ] || [ -n "$(find include tests/fuzz -newer "$bin" -name '*.[hc]pp' | head -1)" ]; then
  echo "fuzz: building $bin" >&2
  clang++ -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -DSMF_HAVE_ASSIMP \
    -Iinclude -I/usr/include/eigen3 tests/fuzz/fuzz_readers.cpp -o "$bin.tmp" -ltinyobjloader -lassimp
  mv "$bin.tmp" "$bin"
fi
seed_data="$out/seed_dataset"
if [ ! -f "$seed_data/split.json" ] && [ -x build/examples/make_dataset ]; then
  build/examples/make_dataset "$seed_data" --characters 1 --holed 0 --quadrupeds 0 --faces 300:300 --frames 2 \
    --motions walk --secondary-motion 1 > /dev/null 2>&1 || true
fi
seed() {  # target -> seed files
  case "$1" in
    npy|npy_rows) ls /work/data/smf_v2/*/keypoints.npy 2>/dev/null | head -2; find tests -name '*.npy' | head -2 ;;
    bvh) echo tests/data/files/three_joints.bvh ;;
    joint_map) find data -name '*joint*map*.json' | head -2 ;;
    md2) echo /usr/share/assimp/models/MD2/sydney.md2 ;;
    obj) ls /usr/share/assimp/models/OBJ/*.obj 2>/dev/null | head -3 ;;
    annotation) ls data/annotations/*.json | head -2 ;;
    coco) echo tests/data/files/coco_results.json ;;
    openpose) ls tests/data/files/*openpose*.json 2>/dev/null ;;
    checkpoint) echo models/smf_3d.smfc ;;
    dataset_split) echo "$seed_data/split.json" ;;
    sequence_meta) ls "$seed_data"/*/meta.json 2>/dev/null | head -1 ;;
    # whole files under -max_len (a truncated XML or JSON file only reaches assimp's error path,
    # which is not instrumented: the fuzzer would see no coverage to follow); glTF with its buffers
    # embedded, as a lone input file cannot bring its .bin along
    assimp_gltf) find /usr/share/assimp/models/glTF2 -path "*Embedded*" -name "*.gltf" -size -60k 2>/dev/null | sort
                 find /usr/share/assimp/models/glTF2 -name "*.gltf" 2>/dev/null | sort | head -3 ;;
    assimp_dae) find /usr/share/assimp/models/Collada -iname "*.dae" -size -60k 2>/dev/null | sort ;;
  esac
}
status=0
for t in "${targets[@]}"; do
  corpus="$out/corpus/$t"
  mkdir -p "$corpus"
  for f in $(seed "$t"); do [ -f "$f" ] && cp -n "$f" "$corpus/" 2>/dev/null || true; done
  echo "fuzz: $t for ${seconds}s" >&2
  # Debian's libassimp (uninstrumented, outside the project) leaks on some damaged glTF files:
  # its leaks are not findings; its crashes and everything in smf still are.
  leaks=1
  case "$t" in assimp_*) leaks=0 ;; esac
  if ! ASAN_OPTIONS="detect_leaks=$leaks" SMF_FUZZ_TARGET="$t" "$bin" -detect_leaks="$leaks" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
      -artifact_prefix="$out/findings/$t-" -print_final_stats=1 "$corpus" > "$out/$t.log" 2>&1; then
    echo "fuzz: $t FOUND something: $out/$t.log, $out/findings/$t-*" >&2
    status=1
  fi
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb|cov:" "$out/$t.log" | tail -3 >&2 || true
done
exit $status
