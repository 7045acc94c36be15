#!/usr/bin/env python3
"""Rewrites the odometry of a CARMEN log without its systematic errors, for robustness runs.

    /usr/bin/python3 bench/odometry_variant.py IN.log REF.tum OUT.log {scale,drift,both} [SCALE DRIFT]

The Radish *-noisy-odom.log files were made from the reference by adding odometry drift. Fitted
against REF.tum over consecutive FLASER lines (stamps matched within 0.01 s), their odometry has a
scale error (step length = scale x the reference's) and a heading drift per metre driven (heading
change = the reference's + drift x step length + a constant). This writes OUT.log with the same
lines, but each FLASER's odometry re-integrated from steps with the chosen term taken out: `scale`
divides each step's translation by the scale, `drift` subtracts drift x step length from its
heading change, `both` does both; SCALE and DRIFT (rad/m), when given, replace the fitted values (to
see how a residual bias of either sign acts). The laser pose keeps its offset from the odometry pose; ranges,
stamps and every other line are copied. Prints the fitted terms. Not a dataset: the output is made
at run time in a scratch folder and never stored in the repository.
"""
import math
import sys


def flaser_fields(line):
    """(fields, index of the laser pose x) of a FLASER line, or None."""
    fields = line.split()
    if not fields or fields[0] != "FLASER":
        return None
    return fields, 2 + int(fields[1])


def step(a, b):
    """The step from pose a to pose b in a's frame: (forward, left, heading change)."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    c, s = math.cos(a[2]), math.sin(a[2])
    return c * dx + s * dy, -s * dx + c * dy, math.remainder(b[2] - a[2], 2 * math.pi)


def compose(a, d):
    c, s = math.cos(a[2]), math.sin(a[2])
    return a[0] + c * d[0] - s * d[1], a[1] + s * d[0] + c * d[1], math.remainder(a[2] + d[2], 2 * math.pi)


def read_reference(path):
    poses = []
    for line in open(path):
        f = line.split()
        if not f or f[0].startswith("#"):
            continue
        qz, qw = float(f[6]), float(f[7])
        poses.append((float(f[0]), (float(f[1]), float(f[2]), 2.0 * math.atan2(qz, qw))))
    return sorted(poses)


def nearest(reference, stamp):
    lo, hi = 0, len(reference)
    while lo < hi:
        mid = (lo + hi) // 2
        if reference[mid][0] < stamp:
            lo = mid + 1
        else:
            hi = mid
    best = min((i for i in (lo - 1, lo) if 0 <= i < len(reference)), key=lambda i: abs(reference[i][0] - stamp))
    return reference[best] if abs(reference[best][0] - stamp) <= 0.01 else None


def fit(odometry, reference):
    """Scale (least squares through the origin of the odometry's forward steps on the reference's)
    and drift per metre (least squares of the heading error on the step length, with a constant)."""
    sxy = sxx = 0.0
    rows = []
    for (t0, o0), (t1, o1) in zip(odometry, odometry[1:]):
        r0, r1 = nearest(reference, t0), nearest(reference, t1)
        if r0 is None or r1 is None:
            continue
        so, sr = step(o0, o1), step(r0[1], r1[1])
        sxy += so[0] * sr[0]
        sxx += sr[0] * sr[0]
        rows.append((math.hypot(sr[0], sr[1]), math.remainder(so[2] - sr[2], 2 * math.pi)))
    if len(rows) < 10 or sxx == 0.0:
        sys.exit("odometry_variant: fewer than 10 steps of the log match the reference's stamps")
    n = len(rows)
    mean_l = sum(l for l, _ in rows) / n
    mean_e = sum(e for _, e in rows) / n
    var_l = sum((l - mean_l) ** 2 for l, _ in rows)
    drift = sum((l - mean_l) * (e - mean_e) for l, e in rows) / var_l
    return sxy / sxx, drift, n


def main():
    if len(sys.argv) not in (5, 7) or sys.argv[4] not in ("scale", "drift", "both"):
        sys.exit(__doc__)
    src, ref_path, dst, remove = sys.argv[1:5]
    lines = open(src).read().splitlines(keepends=True)
    odometry = []
    for line in lines:
        parsed = flaser_fields(line)
        if parsed:
            f, k = parsed
            odometry.append((float(f[k + 6]), tuple(float(v) for v in f[k + 3:k + 6])))
    scale, drift, matched = fit(odometry, read_reference(ref_path))
    print("odometry_variant: %d steps matched; scale %.5f, heading drift %.5f rad/m" % (matched, scale, drift))
    if len(sys.argv) == 7:
        scale, drift = float(sys.argv[5]), float(sys.argv[6])
    print("odometry_variant: removing %s (scale %.5f, drift %.5f rad/m)" % (remove, scale, drift))
    divide = scale if remove in ("scale", "both") else 1.0
    per_metre = drift if remove in ("drift", "both") else 0.0
    out = open(dst, "w")
    previous = current = None
    for line in lines:
        parsed = flaser_fields(line)
        if not parsed:
            out.write(line)
            continue
        f, k = parsed
        laser = tuple(float(v) for v in f[k:k + 3])
        odom = tuple(float(v) for v in f[k + 3:k + 6])
        if previous is None:
            current = odom
        else:
            forward, left, turn = step(previous, odom)
            forward, left = forward / divide, left / divide
            current = compose(current, (forward, left, turn - per_metre * math.hypot(forward, left)))
        previous = odom
        new_laser = compose(current, step(odom, laser))
        values = ["%.6f" % v for v in new_laser + current]
        out.write(" ".join(f[:k] + values + f[k + 6:]) + "\n")


if __name__ == "__main__":
    main()
