#!/usr/bin/env python3
# Judges two screenshots of viewer/index.html?a=G&b=G&frame=F (the same .glb in both viewports, two
# frames F0, F1), as tests/viewer/check_viewer.sh takes them:
#   check_screenshots.py FRAME0.png FRAME1.png
# In each screenshot and each half (viewport A, viewport B): the mesh is drawn (enough of its blue
# pixels, centred in the half) with its keypoints (red dots), and B shows what A shows. Between the
# two screenshots the mesh moved (its pixels differ). Prints the measures; exits 1 naming what failed.
# Only the standard library: PNG read with zlib (8-bit RGB or RGBA, not interlaced, as Chromium writes).
import struct
import sys
import zlib

BAR = 60  # bottom rows skipped: the page's control bar


def read_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(f"check_screenshots: {path} is not a PNG")
    at, idat = 8, b""
    while at < len(data):
        n, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + n]
        if kind == b"IHDR":
            w, h, depth, color, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or color not in (2, 6) or interlace:
                sys.exit(f"check_screenshots: {path}: only 8-bit RGB(A) non-interlaced PNGs, got depth {depth} colour {color}")
        elif kind == b"IDAT":
            idat += body
        at += 12 + n
    bpp = 3 if color == 2 else 4
    raw, stride = zlib.decompress(idat), w * bpp
    rows, prev = [], bytearray(stride)
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        if f == 1:
            for i in range(bpp, stride): line[i] = (line[i] + line[i - bpp]) & 255
        elif f == 2:
            line = bytearray((a + b) & 255 for a, b in zip(line, prev))
        elif f == 3:
            for i in range(stride): line[i] = (line[i] + ((line[i - bpp] if i >= bpp else 0) + prev[i]) // 2) & 255
        elif f == 4:
            for i in range(stride):
                a, b, c = (line[i - bpp] if i >= bpp else 0), prev[i], (prev[i - bpp] if i >= bpp else 0)
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return w, h, bpp, rows


def classify(path):
    """Per pixel: 1 mesh (blue: the page's material), 2 keypoint (red), 0 anything else."""
    w, h, bpp, rows = read_png(path)
    out = []
    for line in rows[:h - BAR]:
        px = []
        for x in range(w):
            r, g, b = line[x * bpp], line[x * bpp + 1], line[x * bpp + 2]
            px.append(1 if b > r + 25 and b > 80 else 2 if r > 180 and r > b + 80 and r > g + 80 else 0)
        out.append(px)
    return w, out


def half(cls, w, side):
    x0 = side * (w // 2)
    return [row[x0:x0 + w // 2] for row in cls]


def measure(px):
    n, sx, kp = 0, 0, 0
    for row in px:
        for x, c in enumerate(row):
            if c == 1: n, sx = n + 1, sx + x
            elif c == 2: kp += 1
    return n, (sx / n if n else -1), kp


def differing(p, q, kind=1):
    return sum((a == kind) != (b == kind) for ra, rb in zip(p, q) for a, b in zip(ra, rb))


failures = []
shots = []
for path in sys.argv[1:3]:
    w, cls = classify(path)
    halves = [half(cls, w, s) for s in (0, 1)]
    area = len(halves[0]) * len(halves[0][0])
    for side, px in enumerate(halves):
        n, cx, kp = measure(px)
        name = f"{path} viewport {'AB'[side]}"
        print(f"check_screenshots: {name}: mesh {n} px ({100 * n / area:.1f}%), centre x {cx / len(px[0]):.2f}, keypoints {kp} px")
        if n < 0.02 * area: failures.append(f"{name}: the mesh is not drawn ({n} px, want >= 2% of the viewport)")
        elif not 0.25 < cx / len(px[0]) < 0.75: failures.append(f"{name}: the mesh is off centre (x {cx / len(px[0]):.2f} of the viewport)")
        if kp < 40: failures.append(f"{name}: the keypoints are not drawn ({kp} red px, want >= 40)")
    d = differing(halves[0], halves[1])
    if d > 0.02 * max(1, measure(halves[0])[0]): failures.append(f"{path}: viewports A and B differ ({d} px) on the same file")
    shots.append(halves[0])
moved = differing(shots[0], shots[1])
mesh = max(1, measure(shots[0])[0])
print(f"check_screenshots: between the frames {moved} mesh px differ ({100 * moved / mesh:.1f}% of the mesh)")
if moved < 0.05 * mesh: failures.append(f"the mesh does not move between the two frames ({moved} px differ, want >= 5% of its {mesh})")
for f in failures: print(f"check_screenshots: FAIL {f}")
sys.exit(1 if failures else 0)
