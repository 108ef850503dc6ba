#!/usr/bin/env python3
# Fits two rules of auto_annotation.hpp from trunk_trace.cpp's CSVs, and reports each file's residuals
# (cm, mean / worst) against the rule it replaced:
#  - spine2's depth in front of its section's back from the section's depth and the waist's width
#    (kSpine2Depth, kSpine2Waist; fitted on the spine-fit files), against spine1's rule on spine2's
#    own width (kLowerSpineDepth, kLowerSpineWidth);
#  - the shoulder's height above the arm's axis: 1.1 cm + kShoulderHang x the upper arm's hang
#    (fitted on the shoulder-fit files), against 1.1 cm;
#  - the shoulder's depth below the surface over it: kShoulderTop - kShoulderTopHang x the hang
#    (fitted on the top-fit files), and the shoulder's height as the mean of the two rules'
#    (auto_annotation.hpp), against the axis's rule alone.
#   python3 eval/probes/trunk_trace_fit.py SPINE_FIT.csv,... SHOULDER_FIT.csv,... TOP_FIT.csv,... REPORT.csv ...
# e.g. spine fit t-poses (seeds 1-8, 41-80), shoulder fit t- and a-poses of those seeds, top fit
# t-, a- and idle poses of those seeds.
import csv, sys

def load(path):
    return [r for r in csv.DictReader(open(path))]

def lstsq2(X, y):  # two unknowns, normal equations
    a = sum(x[0] * x[0] for x in X); b = sum(x[0] * x[1] for x in X); d = sum(x[1] * x[1] for x in X)
    p = sum(x[0] * t for x, t in zip(X, y)); q = sum(x[1] * t for x, t in zip(X, y))
    det = a * d - b * b
    return (d * p - b * q) / det, (a * q - b * p) / det

num = lambda r, n: float(r[n])
spine_fit = [r for p in sys.argv[1].split(",") for r in load(p) if r["k"] == "6"]
shoulder_fit = [r for p in sys.argv[2].split(",") for r in load(p) if r["k"] in ("16", "17")]
c_depth, c_waist = lstsq2([[num(r, "depth"), num(r, "waist")] for r in spine_fit], [num(r, "joint_minus_back") for r in spine_fit])
hang = sum((num(r, "above_axis") - 1.1) * num(r, "hang") for r in shoulder_fit) / sum(num(r, "hang") ** 2 for r in shoulder_fit)
top_fit = [r for p in sys.argv[3].split(",") for r in load(p) if r["k"] in ("16", "17")]
top0, top_hang = lstsq2([[1.0, num(r, "hang")] for r in top_fit], [num(r, "below_top") for r in top_fit])
print(f"spine2: {c_depth:.3f} x depth + {c_waist:.3f} x waist ({len(spine_fit)} rows); shoulder: 1.1 + {hang / 100:.4f} m x hang ({len(shoulder_fit)} rows)"
      f"; below the top: {top0 / 100:.4f} - {-top_hang / 100:.4f} m x hang ({len(top_fit)} rows)")
axis_rule = lambda r: 1.1 + 0.0152 * 100 * num(r, "hang") - num(r, "above_axis")  # the header's rule's error (cm)
top_rule = lambda r: num(r, "below_top") - (5.96 - 1.11 * num(r, "hang"))  # the header's constants

def report(rows, predict, target):
    e = [abs(predict(r) - num(r, target)) for r in rows]
    return f"{sum(e) / len(e):.2f} / {max(e):.2f}" if e else "-"

# the axis rule's weight in the mean that least squares gives, with both rules' constants as they are
axis_weight = -sum(top_rule(r) * (axis_rule(r) - top_rule(r)) for r in top_fit) / sum((axis_rule(r) - top_rule(r)) ** 2 for r in top_fit)
print(f"the axis rule's weight in the shoulder's height: {axis_weight:.2f} by least squares on the top-fit files (0.5 used)")

def report_error(rows, error):
    e = [abs(error(r)) for r in rows]
    return f"{sum(e) / len(e):.2f} / {max(e):.2f}" if e else "-"

for path in sys.argv[4:]:
    rows = load(path)
    s2 = [r for r in rows if r["k"] == "6"]
    sh = [r for r in rows if r["k"] in ("16", "17")]
    print(f"{path}: spine2 by own width {report(s2, lambda r: 0.126 * num(r, 'depth') + 0.256 * num(r, 'width'), 'joint_minus_back')}"
          f", by the waist {report(s2, lambda r: c_depth * num(r, 'depth') + c_waist * num(r, 'waist'), 'joint_minus_back')}"
          f"; shoulder 1.1 cm {report(sh, lambda r: 1.1, 'above_axis')}"
          f", with the hang {report(sh, lambda r: 1.1 + hang * num(r, 'hang'), 'above_axis')}"
          f"; the header's: axis alone {report_error(sh, axis_rule)}, with the top {report_error(sh, lambda r: 0.5 * axis_rule(r) + 0.5 * top_rule(r))}")
