#!/usr/bin/env bash
# The end-to-end cost of the automatic annotation: the evaluation sets run twice, with the data
# set's exact annotations and with each character's `annotate --auto` one (the characters it
# refuses keep their exact annotation, and are listed). Three ways to drive them: the exact keypoints
# as they are (the motion's joints, as mocap gives them: only the target's annotation changes);
# fitted first to the bone lengths of the annotation's rest keypoints (evaluate --fit-motion), as
# `transfer` drives a character (which also turns the motion to the character's facing; the
# ground truth keeps the motion's, so the evaluation does not turn it); and the motion in the
# automatic annotation's own keypoints (evaluate --keypoints-from-truth: extracted from the truth
# meshes through it), the cost of where the keypoints sit apart from their disagreement with the
# motion's; and turned bone by bone from the motion's rest keypoints onto the annotation's
# (evaluate --fit-relative, with --annotations), which needs the motion's rest pose. Last, as a user's
# transfer is driven: by the skeleton's joints (evaluate --joints, as mocap measures the motion), turned
# bone by bone onto the joints read back from each annotation (--fit-relative): neither annotation holds the motion.
#   bash eval/annotation/end_to_end.sh [BUILD_DIR] [DATA_DIR] [OUT_DIR [NAME=MODEL.smfc ...]]
#   (further models beside the bundled SMF (3D), each a row of the table)
#   (defaults build, /work/data/smf_v2 (bodies in the T-pose, which --auto reads: on smf_v4 it
#   refuses 22 of the 60 humans in idle poses), eval/annotation/end_to_end; about 2 minutes on two cores)
# Then sydney.md2 and faerie.md2 on every animation, with their hand annotations, --auto's and --from's,
# and BCN_Epileptic.X on its animation with its rig's annotation, --auto's and --from's.
set -euo pipefail
cd "$(dirname "$0")/../.."
build="${1:-build}" data="${2:-/work/data/smf_v2}" out="${3:-eval/annotation/end_to_end}"
models=(--model "SMF (3D)=models/smf_3d.smfc")
for m in "${@:4}"; do models+=(--model "$m"); done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out" "$tmp/auto" "$tmp/annotations"
python3 - "$data" "$tmp" "$build/examples/annotate" > "$out/annotations.txt" <<'PY'
import json, os, subprocess, sys
data, tmp, annotate = sys.argv[1:4]
auto = {}
for seq in sorted(os.listdir(data)):
    meta_path = os.path.join(data, seq, "meta.json")
    if not os.path.isfile(meta_path):
        continue
    meta = json.load(open(meta_path))
    c = meta["character"]
    if c not in auto:
        target = os.path.join(tmp, "annotations", c + ".json")
        r = subprocess.run([annotate, "--auto", os.path.join(data, seq, "rest.obj"), target], capture_output=True, text=True)
        auto[c] = json.load(open(target)) if r.returncode == 0 else None
        print(c, "annotated" if r.returncode == 0 else "refused, exact kept: " + r.stderr.strip().splitlines()[-1])
    d = os.path.join(tmp, "auto", seq)
    os.makedirs(d)
    for f in os.listdir(os.path.join(data, seq)):
        if f != "meta.json":
            os.symlink(os.path.join(data, seq, f), os.path.join(d, f))
    if auto[c] is not None:
        meta["annotation"] = auto[c]
    json.dump(meta, open(os.path.join(d, "meta.json"), "w"))
for f in os.listdir(data):
    if os.path.isfile(os.path.join(data, f)):
        os.symlink(os.path.join(data, f), os.path.join(tmp, "auto", f))
PY
run() {  # which: exact|auto[_fitted|_own|_relative|_joints|_joints_fitted]
  local which=$1 src="$data" opts=()
  case "$which" in auto_relative|auto_joints*) opts=(--annotations "$tmp/annotations") ;; auto*) src="$tmp/auto" ;; esac
  case "$which" in
    *_joints_fitted) opts+=(--joints --fit-motion) ;; *_joints) opts+=(--joints --fit-relative) ;;
    *_fitted) opts=(--fit-motion) ;; *_own) opts=(--keypoints-from-truth) ;; *_relative) opts+=(--fit-relative) ;;
  esac
  OMP_NUM_THREADS=1 "$build/examples/evaluate" --dataset "$src" "${models[@]}" --keypoint-skinning \
    --no-codes --max-sequences 8 --wks-cache "$tmp/wks_$which" "${opts[@]}" --out "$tmp/$which" > "$tmp/$which.log" 2>&1 || { cat "$tmp/$which.log"; exit 1; }
  cp "$tmp/$which/metrics.csv" "$out/metrics_$which.csv"
}
# The two Quake II characters on every one of their animations, driven by the keypoints of the
# annotation they are measured with (the hand one's, --auto's, or --from's from a generated human of
# seed 11 at 2000 faces: each extracted from the animation).
# BCN_Epileptic.X, an artist-rigged human in pieces, on its skeletal animation (30 fps), its
# reference the annotation its rig's joints make by the radius rule (data/annotations/README.md).
md2s=(sydney faerie BCN_Epileptic)
declare -A mesh=([sydney]=/usr/share/assimp/models/MD2/sydney.md2 [faerie]=/usr/share/assimp/models/MD2/faerie.md2
                 [BCN_Epileptic]=/usr/share/assimp/models/X/BCN_Epileptic.X)
declare -A reference=([sydney]=data/annotations/sydney.json [faerie]=data/annotations/faerie.json
                      [BCN_Epileptic]=data/annotations/BCN_Epileptic_rig.json)
"$build/examples/make_character" "$tmp/source" --seed 11 --faces 2000 > /dev/null
for c in "${md2s[@]}"; do
  "$build/examples/annotate" --auto "${mesh[$c]}" "$tmp/annotations/$c.json" > "$tmp/annotate_$c.log" 2>&1 ||
    { cat "$tmp/annotate_$c.log"; exit 1; }
  "$build/examples/annotate" --from "$tmp/source/rest.obj" "$tmp/source/annotation.json" "${mesh[$c]}" \
    "$tmp/annotations/${c}_from.json" > "$tmp/annotate_${c}_from.log" 2>&1 || { cat "$tmp/annotate_${c}_from.log"; exit 1; }
done
run_md2() {  # character, hand|auto|from
  local ann="${reference[$1]}"
  [ "$2" = auto ] && ann="$tmp/annotations/$1.json"
  [ "$2" = from ] && ann="$tmp/annotations/$1_from.json"
  OMP_NUM_THREADS=1 "$build/examples/evaluate" --dataset "$data" "${models[@]}" --keypoint-skinning --sets md2 --no-codes \
    --max-sequences 1000 --md2 "${mesh[$1]}" --md2-annotation "$ann" --out "$tmp/md2_$1_$2" > "$tmp/md2_$1_$2.log" 2>&1 ||
    { cat "$tmp/md2_$1_$2.log"; exit 1; }
  cp "$tmp/md2_$1_$2/metrics.csv" "$out/metrics_md2_$1_$2.csv"
}
for pair in "exact auto" "exact_fitted auto_fitted" "auto_own exact_relative" "auto_relative md2:sydney:hand" "exact_joints auto_joints" "exact_joints_fitted auto_joints_fitted" \
            "md2:sydney:auto md2:faerie:hand" "md2:faerie:auto md2:sydney:from" "md2:faerie:from md2:BCN_Epileptic:hand" \
            "md2:BCN_Epileptic:auto md2:BCN_Epileptic:from"; do  # two at a time, one core each
  pids=()
  for which in $pair; do
    case "$which" in md2:*) IFS=: read -r _ c w <<< "$which"; run_md2 "$c" "$w" & ;; *) run "$which" & ;; esac
    pids+=($!)
  done
  for pid in "${pids[@]}"; do wait "$pid"; done  # a failed run fails the script (set -e)
done
python3 - "$out" <<'PY' | tee "$out/README.md"
import csv, sys
out = sys.argv[1]
rows = {w: {(r["set"], r["model"]): float(r["l2_v_cm"]) for r in csv.DictReader(open(f"{out}/metrics_{w}.csv")) if r["scope"] == "set"}
        for w in ("exact", "auto", "exact_fitted", "auto_fitted", "auto_own", "exact_relative", "auto_relative", "exact_joints", "auto_joints",
                  "exact_joints_fitted", "auto_joints_fitted")}
print("# End-to-end cost of `annotate --auto` (eval/annotation/end_to_end.sh)\n")
print("L2-V in cm per evaluation set, the data set's exact annotations against each character's automatic one")
print("(characters refused keep the exact one: annotations.txt); at most 8 sequences per set. unseen_genus1 is the")
print("holed human evaluate generates with its exact annotation, and the quadruped is refused: both rows are")
print("unchanged by construction. As is: the exact keypoints drive the target, as a motion's joints would;")
print("fitted: brought first to the bone lengths of the annotation's rest keypoints (evaluate --fit-motion), as")
print("`transfer` drives a character (not turned to its facing: the ground truth keeps the motion's); own keypoints:")
print("the motion in the automatic annotation's keypoints (extracted from the truth meshes through it,")
print("evaluate --keypoints-from-truth), against the exact annotation as is; relative: turned and stretched bone by bone")
print("from the motion's rest keypoints onto the annotation's (evaluate --fit-relative).\n")
print("| set | method | as is: exact | auto | auto / exact | fitted: exact | auto | auto / exact | own keypoints: auto | auto / exact | relative: exact | auto | auto / exact |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for (s, m), v in rows["exact"].items():
    a, ef, af, ao = rows["auto"][(s, m)], rows["exact_fitted"][(s, m)], rows["auto_fitted"][(s, m)], rows["auto_own"][(s, m)]
    er, ar = rows["exact_relative"][(s, m)], rows["auto_relative"][(s, m)]
    print(f"| {s} | {m} | {v:.2f} | {a:.2f} | {a / v:.2f} | {ef:.2f} | {af:.2f} | {af / ef:.2f} | {ao:.2f} | {ao / v:.2f} | {er:.2f} | {ar:.2f} | {ar / er:.2f} |")
print("\nAs a user's transfer is driven: by the skeleton's joints (the generated motions' joints.npy, as mocap")
print("measures a motion; evaluate --joints), onto the joints each annotation's faces were made from (read back by")
print("the depth-radius rule, inside the body: joints_from_annotation), each keypoint's offset from its joint turned")
print("with the bone leaving the joint. Fitted: the target's joints along the motion's bones with their own lengths")
print("(--fit-motion: fit_keypoints_to_target_by_joints, as `transfer` drives a character by a BVH); relative: turned")
print("and stretched bone by bone from the skeleton's rest joints (--fit-relative: fit_keypoints_by_joints, as")
print("`transfer --fit-relative` does). Neither annotation holds the motion here: the ratio is what a user pays for")
print("`annotate --auto`, whose joints are its own estimate, against the exact annotation's true ones.\n")
print("| set | method | joints, fitted: exact | auto | auto / exact | joints, relative: exact | auto | auto / exact |")
print("|---|---|---|---|---|---|---|---|")
for (s, m), ej in rows["exact_joints"].items():
    aj, ejf, ajf = rows["auto_joints"][(s, m)], rows["exact_joints_fitted"][(s, m)], rows["auto_joints_fitted"][(s, m)]
    print(f"| {s} | {m} | {ejf:.2f} | {ajf:.2f} | {ajf / ejf:.2f} | {ej:.2f} | {aj:.2f} | {aj / ej:.2f} |")
print("\nThe Quake II characters, artist-made and animated, on all 16 of their animations (198 frames), and")
print("BCN_Epileptic.X (Debian's assimp-testmodels: rigged, modelled in pieces) on its skeletal animation at 30 fps,")
print("each driven by the keypoints of the annotation it is measured with, extracted from its animation: the")
print("reference (the MD2s' hand annotations of data/annotations/; for BCN_Epileptic.X the one its rig's joints make")
print("by the radius rule) against `annotate --auto`'s and `annotate --from`'s (propagated from a generated human,")
print("seed 11 at 2000 faces, with its exact annotation); L2-V in cm, L2-dV in cm per frame.\n")
print("| character | method | reference: L2-V | auto: L2-V | auto / reference | from: L2-V | from / reference | reference: L2-dV | auto: L2-dV | auto / reference |")
print("|---|---|---|---|---|---|---|---|---|---|")
for c, name in (("sydney", "sydney.md2"), ("faerie", "faerie.md2"), ("BCN_Epileptic", "BCN_Epileptic.X")):
    md2 = {w: {r["model"]: (float(r["l2_v_cm"]), float(r["l2_dv_cm"])) for r in csv.DictReader(open(f"{out}/metrics_md2_{c}_{w}.csv"))
               if r["scope"] == "set"} for w in ("hand", "auto", "from")}
    for m, (hv, hd) in md2["hand"].items():
        (av, ad), fv = md2["auto"][m], md2["from"][m][0]
        print(f"| {name} | {m} | {hv:.3f} | {av:.3f} | {av / hv:.3f} | {fv:.3f} | {fv / hv:.3f} | {hd:.3f} | {ad:.3f} | {ad / hd:.3f} |")
PY
echo; cat "$out/annotations.txt"
