#!/usr/bin/env bash
# Keypoint error of the automatic humanoid annotation (annotate --auto) against the exact one, in
# cm with the mesh scaled to 1.7 m: generated humans of seeds and tessellations not used to tune it
# (tuning used seeds 1-8 at 1500 faces), genus-1 ones, and sydney.md2 against its hand annotation.
# The exact annotation of a generated character is the generator's own (make_character's
# annotation.json: what the model is trained and evaluated with).
#   bash eval/annotation/run.sh [BUILD_DIR]      (default build; needs make_character and annotate)
# Prints the markdown table of eval/annotation/README.md.
set -euo pipefail
BUILD=${1:-build}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
SYDNEY=/usr/share/assimp/models/MD2/sydney.md2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# name|kind|faces|seeds
SETS=("humans 2000 faces|human|2000|$(seq -s' ' 11 20)"
      "humans 1200 faces|human|1200|$(seq -s' ' 21 30)"
      "humans 6000 faces|human|6000|$(seq -s' ' 31 35)"
      "genus 1, 2000 faces|holed|2000|$(seq -s' ' 11 18)")
run_one() {  # set_index mesh exact
  local out
  if out=$("$BUILD/examples/annotate" --auto "$2" "$tmp/auto.json" --against "$3" 2>&1); then
    echo "$out" | awk -v s="$1" '$0 ~ /error_cm/ {print s, $1, $NF}' >> "$tmp/errors"
    echo "$1 ok" >> "$tmp/count"
  else
    echo "$1 refused" >> "$tmp/count"
    echo "refused: $2: $(echo "$out" | tail -1)" >&2
  fi
}
: > "$tmp/errors"; : > "$tmp/count"
header="| keypoint |"; rule="|---|"
for i in "${!SETS[@]}"; do
  IFS='|' read -r name kind faces seeds <<< "${SETS[$i]}"
  header+=" $name |"; rule+="---|"
  for s in $seeds; do
    "$BUILD/examples/make_character" "$tmp/c" --kind "$kind" --seed "$s" --faces "$faces" > /dev/null
    run_one "$i" "$tmp/c/rest.obj" "$tmp/c/annotation.json"
  done
done
n=${#SETS[@]}
header+=" sydney.md2 |"; rule+="---|"
run_one "$n" "$SYDNEY" "$ROOT/data/annotations/sydney.json"
echo "$header"
echo "$rule"
awk -v nsets=$((n + 1)) '
  FNR == NR { if ($2 == "ok") ok[$1]++; else bad[$1]++; next }
  { k = $2; s = $1; if (!(k in seen)) { seen[k] = 1; order[++nk] = k }
    sum[s, k] += $3; cnt[s, k]++; if ($3 > mx[s, k]) mx[s, k] = $3
    tot[s] += $3; tn[s]++; if ($3 > worst[s]) worst[s] = $3 }
  END {
    for (i = 1; i <= nk; i++) { k = order[i]; line = "| " k " |"
      for (s = 0; s < nsets; s++) line = line sprintf(" %.1f / %.1f |", cnt[s, k] ? sum[s, k] / cnt[s, k] : 0, mx[s, k])
      print line }
    line = "| **mean / worst** |"
    for (s = 0; s < nsets; s++) line = line sprintf(" **%.1f / %.1f** |", tn[s] ? tot[s] / tn[s] : 0, worst[s])
    print line
    line = "| annotated / refused |"
    for (s = 0; s < nsets; s++) line = line sprintf(" %d / %d |", ok[s], bad[s])
    print line
  }' "$tmp/count" "$tmp/errors"
