#!/usr/bin/python3
"""How well trajectories agree, step by step, with scan-to-scan ICP, and the reference among them.

    /usr/bin/python3 bench/reference_consistency.py LOG.log REF.tum EST.tum [EST.tum ...]

LOG is the CARMEN log whose FLASER scans the trajectories were estimated from (a *-corrected.log or
*-noisy-odom.log: the scans are the same). For each pair of consecutive scans, a point-to-line ICP
between the two scans alone (no map, no odometry) gives the laser's motion; it is run from two
starts (the reference's step and the first estimate's step) and kept only where both starts reach
the same answer (1 mm, 0.006 deg) with an inlier rms below 2 cm over at least 80 % of the points.
Every trajectory's step is then compared with the ICP step: rms heading difference (deg) and median
and mean translation difference (m). ICP's own error enters every row alike, so a row well above
another says that trajectory's steps are less consistent with the scans.

With three independent measurements of the same steps (ICP, the reference, an estimate) the pairwise
mean squared differences give each one's own step noise (the "three-cornered hat": noise(a)^2 =
(d(a,b)^2 + d(a,c)^2 - d(b,c)^2) / 2); the last table prints it for ICP, the reference and each
estimate, in heading (deg rms) and translation (m rms). It assumes the three errors independent.

Why: the sub-map criterion scores relative poses against the reference, which is itself a SLAM
result; this measures how much of the disagreement is the reference's own step-to-step noise.
"""
import math
import sys

import numpy as np


def read_tum(path):
    poses = {}
    for line in open(path):
        if line.startswith('#') or not line.strip():
            continue
        v = [float(x) for x in line.split()]
        poses[round(v[0], 4)] = (v[1], v[2], 2.0 * math.atan2(v[6], v[7]))
    return poses


def read_scans(path, max_range=20.0):
    """FLASER scans by stamp as (N, 2) laser-frame points, and the laser's forward offset."""
    scans, offset = {}, 0.0
    for line in open(path):
        if line.startswith('PARAM robot_frontlaser_offset'):
            offset = float(line.split()[2])
        if not line.startswith('FLASER'):
            continue
        v = line.split()
        n = int(v[1])
        r = np.array([float(x) for x in v[2:2 + n]])
        step = math.pi / (n - 1 if n % 2 else n)  # the log's beam convention (datasets/README.md)
        a = -math.pi / 2 + step * np.arange(n)
        ok = (r > 0.05) & (r < max_range)
        scans[round(float(v[2 + n + 6]), 4)] = np.stack([r[ok] * np.cos(a[ok]), r[ok] * np.sin(a[ok])], 1)
    return scans, offset


def compose(a, b):
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], a[2] + b[2])


def between(a, b):
    dx, dy = b[0] - a[0], b[1] - a[1]
    c, s = math.cos(a[2]), math.sin(a[2])
    return (c * dx + s * dy, -s * dx + c * dy, math.atan2(math.sin(b[2] - a[2]), math.cos(b[2] - a[2])))


def normals(points):
    """Unit normal of each point from its four nearest neighbours (smallest principal axis)."""
    d2 = ((points[:, None, :] - points[None, :, :]) ** 2).sum(-1)
    near = np.argsort(d2, 1)[:, :5]
    out = np.empty_like(points)
    for i, idx in enumerate(near):
        q = points[idx] - points[idx].mean(0)
        out[i] = np.linalg.eigh(q.T @ q)[1][:, 0]
    return out


def icp(target, target_normals, source, start, iterations=40, gate=0.2):
    """Pose of source's frame in target's frame (point-to-line, Gauss-Newton); None if it fails."""
    p = np.array(start, float)
    for _ in range(iterations):
        c, s = math.cos(p[2]), math.sin(p[2])
        world = source @ np.array([[c, s], [-s, c]]) + p[:2]
        d2 = ((world[:, None, :] - target[None, :, :]) ** 2).sum(-1)
        j = d2.argmin(1)
        inlier = np.sqrt(d2[np.arange(len(source)), j]) < gate
        if inlier.sum() < 30:
            return None
        n, q = target_normals[j[inlier]], world[inlier]
        residual = ((q - target[j[inlier]]) * n).sum(1)
        lever = np.stack([-(q[:, 1] - p[1]), q[:, 0] - p[0]], 1)
        jac = np.stack([n[:, 0], n[:, 1], (lever * n).sum(1)], 1)
        h = jac.T @ jac
        if np.linalg.cond(h) > 1e6:
            return None  # degenerate (a straight corridor): the step along it is not observed
        delta = -np.linalg.solve(h, jac.T @ residual)
        p += delta
        if np.abs(delta[:2]).max() < 1e-5 and abs(delta[2]) < 1e-6:
            break
    return p, math.sqrt((residual ** 2).mean()), inlier.mean()


def difference(a, b):
    """(heading difference in deg, translation difference in m) of two steps."""
    return (math.degrees(math.atan2(math.sin(a[2] - b[2]), math.cos(a[2] - b[2]))), math.hypot(a[0] - b[0], a[1] - b[1]))


def mean_squares(differences):
    e = np.array(differences)
    return (e[:, 0] ** 2).mean(), (e[:, 1] ** 2).mean()


def main(argv):
    if len(argv) < 4:
        sys.exit(__doc__)
    scans, offset = read_scans(argv[1])
    names = ['reference'] + argv[3:]
    trajectories = [read_tum(f) for f in argv[2:]]
    mount = (offset, 0.0, 0.0)
    stamps = sorted(set(scans).intersection(*[set(t) for t in trajectories]))
    steps = {name: [] for name in names}
    against_reference = {name: [] for name in names[1:]}
    kept = 0
    for a, b in zip(stamps, stamps[1:]):
        laser_steps = [between(compose(t[a], mount), compose(t[b], mount)) for t in trajectories]
        target_normals = normals(scans[a])
        fits = [icp(scans[a], target_normals, scans[b], laser_steps[k]) for k in (0, 1)]
        if any(f is None for f in fits):
            continue
        (p, rms, inliers), (p2, _, _) = fits
        if rms > 0.02 or inliers < 0.8 or abs(p[2] - p2[2]) > 1e-4 or np.abs(p[:2] - p2[:2]).max() > 1e-3:
            continue
        kept += 1
        for name, step in zip(names, laser_steps):
            steps[name].append(difference(step, p))
            if name != 'reference':
                against_reference[name].append(difference(step, laser_steps[0]))
    print('consecutive scan pairs: %d, kept (ICP converged alike from both starts): %d' % (len(stamps) - 1, kept))
    print('%-50s %12s %14s %12s' % ('trajectory', 'rot_rms_deg', 'trans_med_m', 'trans_mean_m'))
    for name in names:
        e = np.array(steps[name])
        rot = math.sqrt((e[:, 0] ** 2).mean())
        print('%-50s %12.3f %14.4f %12.4f' % (name, rot, np.median(e[:, 1]), e[:, 1].mean()))
        print('RESULT trajectory=%s pairs=%d rot_rms_deg=%.3f trans_median_m=%.4f' % (name, kept, rot, np.median(e[:, 1])))
    print('own step noise (three-cornered hat with ICP and the reference):')
    print('%-50s %9s %9s %9s %9s %9s %9s' % ('estimate', 'icp_deg', 'ref_deg', 'est_deg', 'icp_m', 'ref_m', 'est_m'))
    icp_ref = mean_squares(steps['reference'])
    for name in names[1:]:
        icp_est, ref_est = mean_squares(steps[name]), mean_squares(against_reference[name])
        own = [[math.sqrt(max(0.0, (a + b - c) / 2.0)) for a, b, c in
                ((icp_ref[k], icp_est[k], ref_est[k]), (icp_ref[k], ref_est[k], icp_est[k]),
                 (icp_est[k], ref_est[k], icp_ref[k]))] for k in (0, 1)]
        print('%-50s %9.3f %9.3f %9.3f %9.4f %9.4f %9.4f' % ((name,) + tuple(own[0]) + tuple(own[1])))


if __name__ == '__main__':
    main(sys.argv)
