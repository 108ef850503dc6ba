#!/usr/bin/env python3
"""How far each generated human's hands reach beyond its wrist keypoints (cm at 1.7 m), along the
forearm (elbow keypoint to wrist keypoint), from a data set's rest meshes and exact annotations:
a hand worn away by decimation reaches much less than the median.
    python3 eval/probes/hand_reach.py /work/data/smf_v4"""
import json, math, os, sys

root = sys.argv[1]
reach = {}
for seq in sorted(os.listdir(root)):
    meta_path = os.path.join(root, seq, "meta.json")
    if not os.path.isfile(meta_path):
        continue
    meta = json.load(open(meta_path))
    c = meta["character"]
    if c in reach or "quadruped" in c:
        continue
    V, F = [], []
    for line in open(os.path.join(root, seq, "rest.obj")):
        p = line.split()
        if p and p[0] == "v":
            V.append([float(x) for x in p[1:4]])
        elif p and p[0] == "f":
            F.append([int(x.split("/")[0]) - 1 for x in p[1:4]])
    def keypoint(name):  # the mean of its faces' centroids
        C = [[sum(V[F[f][i]][d] for i in range(3)) / 3 for d in range(3)] for f in meta["annotation"][name]]
        return [sum(x[d] for x in C) / len(C) for d in range(3)]
    height = max(v[1] for v in V) - min(v[1] for v in V)
    sides = []
    for side in ("left", "right"):
        e, w = keypoint(side + "_elbow"), keypoint(side + "_wrist")
        n = math.dist(e, w)
        u = [(w[i] - e[i]) / n for i in range(3)]
        sides.append(max(sum((v[i] - w[i]) * u[i] for i in range(3)) for v in V) * 170 / height)
    reach[c] = min(sides)
ordered = sorted(reach.items(), key=lambda kv: kv[1])
print(f"{len(ordered)} humans; the shorter hand's reach beyond its wrist keypoint, cm at 1.7 m: median "
      f"{sorted(reach.values())[len(reach) // 2]:.1f}")
print("shortest:", ", ".join(f"{c} {r:.1f}" for c, r in ordered[:10]))
