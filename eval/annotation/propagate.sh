#!/usr/bin/env bash
# Keypoint error of propagated annotations (annotate --from SOURCE SOURCE.json TARGET TARGET.json)
# against the exact ones, in cm with the target scaled to 1.7 m: generated characters of seeds and
# tessellations not used to tune it (tuning used seeds 1-8), human to human across builds and
# tessellations, to genus-1 humans, to humans with detached parts (a hat above the head and
# glasses in front of the face, separate boxes appended to the OBJ), to humans standing in A-poses
# and idle rest poses (arms down; seeds 81-88 as run.sh poses them), to sydney.md2 and faerie.md2
# (against their hand annotations, data/annotations/), and quadruped to quadruped.
# The exact annotation of a generated character is the generator's own (make_character's
# annotation.json). Refused targets are listed on stderr and counted; the sydney.md2 column
# and quadruped columns "forced" are the same runs with --min-confidence 0 (nothing refused), to
# show what the refusals hide.
#   bash eval/annotation/propagate.sh [BUILD_DIR]   (default build; needs make_character and annotate)
# Prints the markdown table of eval/annotation/README.md.
source "$(dirname "$0")/common.sh" "$@"
# name|source kind|source faces|source seeds|target kind|target faces|target seeds (target: "sydney" for sydney.md2)
SETS=("human 2000 → human 3000|human|2000|$(seq -s' ' 11 18)|human|3000|$(seq -s' ' 21 28)"
      "human 1200 → human 6000|human|1200|$(seq -s' ' 31 35)|human|6000|$(seq -s' ' 36 40)"
      "human 6000 → human 1200|human|6000|$(seq -s' ' 36 40)|human|1200|$(seq -s' ' 31 35)"
      "human 2000 → genus 1, 2000|human|2000|$(seq -s' ' 11 18)|holed|2000|$(seq -s' ' 21 28)"
      "human 2000 → human 2000 + detached hat, glasses|human|2000|$(seq -s' ' 11 18)|detached|2000|$(seq -s' ' 21 28)"
      "human 2000 → human 2000 in an A-pose|human|2000|$(seq -s' ' 11 18)|a-pose|2000|$(seq -s' ' 81 88)"
      "human 2000 → human 2000 in an idle pose|human|2000|$(seq -s' ' 11 18)|idle|2000|$(seq -s' ' 81 88)"
      "human 2000 → sydney.md2|human|2000|$(seq -s' ' 11 15)|sydney|0|1 1 1 1 1"
      "human 2000 → sydney.md2, forced|human|2000|$(seq -s' ' 11 15)|sydney|0|1 1 1 1 1"
      "human 2000 → faerie.md2|human|2000|$(seq -s' ' 11 15)|faerie|0|1 1 1 1 1"
      "quadruped 2000 → quadruped 3000|quadruped|2000|$(seq -s' ' 11 18)|quadruped|3000|$(seq -s' ' 21 28)"
      "quadruped 2000 → quadruped 3000, forced|quadruped|2000|$(seq -s' ' 11 18)|quadruped|3000|$(seq -s' ' 21 28)")
# Appends two closed boxes (12 faces each) to a character's OBJ: a hat 2% of the height above the
# head, glasses 1% in front of the face. The annotation's face indices stay valid.
add_detached_parts() {  # in.obj out.obj
  awk '
    function box(cx, cy, cz, hx, hy, hz,   i, b) {
      b = nv
      for (i = 0; i < 8; i++) printf "v %.6f %.6f %.6f\n", cx + (i % 2 ? hx : -hx), cy + (int(i / 2) % 2 ? hy : -hy), cz + (int(i / 4) ? hz : -hz)
      nv += 8
      # outward-facing quads (0-based corners: x bit 1, y bit 2, z bit 4), two triangles each
      quad(b, 0, 2, 3, 1); quad(b, 4, 5, 7, 6); quad(b, 0, 1, 5, 4); quad(b, 2, 6, 7, 3); quad(b, 0, 4, 6, 2); quad(b, 1, 3, 7, 5)
    }
    function quad(b, p, q, r, s) { faces = faces sprintf("f %d %d %d\nf %d %d %d\n", b + p + 1, b + q + 1, b + r + 1, b + p + 1, b + r + 1, b + s + 1) }
    FNR == NR { if ($1 == "v") { n++; y[n] = $3; z[n] = $4; x[n] = $2; if (n == 1 || $3 > top) top = $3; if (n == 1 || $3 < bot) bot = $3 } next }
    { print; if ($1 == "v") nv++ }
    END {
      h = top - bot; front = -1e9
      for (i = 1; i <= n; i++) if (y[i] > top - 0.08 * h && z[i] > front && x[i] * x[i] < (0.03 * h) ^ 2) front = z[i]
      box(0, top + 0.02 * h + 0.015 * h, 0, 0.06 * h, 0.015 * h, 0.06 * h)
      box(0, top - 0.065 * h, front + 0.01 * h + 0.004 * h, 0.045 * h, 0.01 * h, 0.004 * h)
      printf "%s", faces
    }' "$1" "$1" > "$2"
}
run_one() {  # set_index source.obj source.json target target_exact.json label [min_confidence]
  record "$1" "$6" "$BUILD/examples/annotate" --from "$2" "$3" "$4" "$tmp/out.json" --against "$5" --min-confidence "${7:-0.5}"
}
header="| keypoint |"; rule="|---|"
for i in "${!SETS[@]}"; do
  IFS='|' read -r name skind sfaces sseeds tkind tfaces tseeds <<< "${SETS[$i]}"
  header+=" $name |"; rule+="---|"
  read -r -a ss <<< "$sseeds"; read -r -a ts <<< "$tseeds"
  for j in "${!ss[@]}"; do
    "$BUILD/examples/make_character" "$tmp/s" --kind "$skind" --seed "${ss[$j]}" --faces "$sfaces" > /dev/null
    case $tkind in
      sydney) target=$SYDNEY; exact=$ROOT/data/annotations/sydney.json ;;
      faerie) target=$FAERIE; exact=$ROOT/data/annotations/faerie.json ;;
      a-pose|idle) posing=(--a-pose "${ts[$j]}"); [ "$tkind" = idle ] && posing=(--rest-pose "${ts[$j]}")
                   "$BUILD/examples/make_character" "$tmp/t" --kind human --seed "${ts[$j]}" --faces "$tfaces" "${posing[@]}" > /dev/null
                   target=$tmp/t/rest.obj; exact=$tmp/t/annotation.json ;;
      detached) "$BUILD/examples/make_character" "$tmp/t" --kind human --seed "${ts[$j]}" --faces "$tfaces" > /dev/null
                add_detached_parts "$tmp/t/rest.obj" "$tmp/t/detached.obj"
                target=$tmp/t/detached.obj; exact=$tmp/t/annotation.json ;;
      *) "$BUILD/examples/make_character" "$tmp/t" --kind "$tkind" --seed "${ts[$j]}" --faces "$tfaces" > /dev/null
         target=$tmp/t/rest.obj; exact=$tmp/t/annotation.json ;;
    esac
    label="$name: seed ${ss[$j]} → $([[ $tkind == sydney || $tkind == faerie ]] && echo "$tkind.md2" || echo "seed ${ts[$j]}")"
    if [[ $name == *forced ]]; then run_one "$i" "$tmp/s/rest.obj" "$tmp/s/annotation.json" "$target" "$exact" "$label" 0
    else run_one "$i" "$tmp/s/rest.obj" "$tmp/s/annotation.json" "$target" "$exact" "$label"; fi
  done
done
echo "$header"
echo "$rule"
awk -v nsets=${#SETS[@]} -f "$ROOT/eval/annotation/table.awk" "$tmp/count" "$tmp/errors"
