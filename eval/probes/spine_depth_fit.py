#!/usr/bin/env python3
# Least-squares rules for a spine joint's depth in front of the back, from spine_depth.cpp's CSV:
# fitted on TUNE, residuals (cm) on TUNE and MEASURED, against --auto's earlier rule (the section's
# centroid less 0.6 cm).  python3 eval/probes/spine_depth_fit.py TUNE.csv MEASURED.csv [K ...]
import csv, sys

def rows(path, ks):
    return [r for r in csv.DictReader(open(path)) if int(r["k"]) in ks]

def solve(X, y):  # normal equations by Gaussian elimination (a few unknowns)
    n = len(X[0])
    A = [[sum(x[i] * x[j] for x in X) for j in range(n)] + [sum(x[i] * t for x, t in zip(X, y))] for i in range(n)]
    for i in range(n):
        for j in range(i + 1, n):
            f = A[j][i] / A[i][i]
            A[j] = [a - f * b for a, b in zip(A[j], A[i])]
    c = [0.0] * n
    for i in reversed(range(n)):
        c[i] = (A[i][n] - sum(A[i][k] * c[k] for k in range(i + 1, n))) / A[i][i]
    return c

tune_path, measured_path = sys.argv[1:3]
ks = [int(k) for k in sys.argv[3:]] or [3, 6]
tune, measured = rows(tune_path, ks), rows(measured_path, ks)
target = lambda r: float(r["joint_minus_back"])
def report(name, predict):
    for label, rs in (("tune", tune), ("measured", measured)):
        e = [abs(predict(r) - target(r)) for r in rs]
        print(f"  {name:40s} {label:8s} mean {sum(e) / len(e):.2f} worst {max(e):.2f} cm")
print(f"spine joints {ks}: {len(tune)} tuning rows, {len(measured)} measured")
report("centroid - 0.6 cm", lambda r: float(r["centroid_minus_back"]) - 0.6)
for names in (["centroid_minus_back"], ["depth"], ["width"], ["depth", "width"]):
    c = solve([[float(r[n]) for n in names] for r in tune], [target(r) for r in tune])
    report(" + ".join(f"{a:.3f} {n}" for a, n in zip(c, names)), lambda r: sum(a * float(r[n]) for a, n in zip(c, names)))
