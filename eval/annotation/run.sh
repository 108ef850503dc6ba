#!/usr/bin/env bash
# Keypoint error of the automatic humanoid annotation (annotate --auto) against the exact one, in
# cm with the mesh scaled to 1.7 m: generated humans of seeds and tessellations not used to tune it
# (tuning used seeds 1-8 at 1500 faces; the upper arm's length check idle poses of seeds 41-80),
# genus-1 ones, humans in A-poses and in idle rest poses, and sydney.md2 and faerie.md2 against their
# hand annotations.
# The exact annotation of a generated character is the generator's own (make_character's
# annotation.json: what the model is trained and evaluated with).
#   bash eval/annotation/run.sh [BUILD_DIR]      (default build; needs make_character and annotate)
#   POSED_SEEDS="$(seq -s' ' 41 80)" bash eval/annotation/run.sh   the A-pose and idle columns on the
#                                                tuning poses instead (default seeds 81-120)
# Prints the markdown table of eval/annotation/README.md.
source "$(dirname "$0")/common.sh" "$@"
# name|kind|faces|seeds|pose (t: the T-pose; a: an A-pose of the seed's; idle: an idle rest pose of the seed's, arms down)
SETS=("humans 2000 faces|human|2000|$(seq -s' ' 11 20)|t"
      "humans 1200 faces|human|1200|$(seq -s' ' 21 30)|t"
      "humans 6000 faces|human|6000|$(seq -s' ' 31 35)|t"
      "genus 1, 2000 faces|holed|2000|$(seq -s' ' 11 18)|t"
      "A-poses, 2000 faces|human|2000|${POSED_SEEDS:-$(seq -s' ' 81 120)}|a"
      "idle poses, 2000 faces|human|2000|${POSED_SEEDS:-$(seq -s' ' 81 120)}|idle")
run_one() {  # set_index mesh exact label
  record "$1" "$4" "$BUILD/examples/annotate" --auto "$2" "$tmp/auto.json" --against "$3"
}
header="| keypoint |"; rule="|---|"
for i in "${!SETS[@]}"; do
  IFS='|' read -r name kind faces seeds pose <<< "${SETS[$i]}"
  header+=" $name |"; rule+="---|"
  for s in $seeds; do
    posing=()
    [ "$pose" = idle ] && posing=(--rest-pose "$s")
    [ "$pose" = a ] && posing=(--a-pose "$s")
    "$BUILD/examples/make_character" "$tmp/c" --kind "$kind" --seed "$s" --faces "$faces" "${posing[@]}" > /dev/null
    run_one "$i" "$tmp/c/rest.obj" "$tmp/c/annotation.json" "$name, seed $s"
  done
done
n=${#SETS[@]}
header+=" sydney.md2 | faerie.md2 |"; rule+="---|---|"
run_one "$n" "$SYDNEY" "$ROOT/data/annotations/sydney.json" sydney.md2
run_one "$((n + 1))" "$FAERIE" "$ROOT/data/annotations/faerie.json" faerie.md2
echo "$header"
echo "$rule"
awk -v nsets=$((n + 2)) -f "$ROOT/eval/annotation/table.awk" "$tmp/count" "$tmp/errors"
