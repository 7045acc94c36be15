#!/usr/bin/python3
"""How well each trajectory puts the scans of a place seen twice on top of each other; no reference.

    /usr/bin/python3 bench/revisit_consistency.py [--apart SECONDS] LOG.log TRAJ.tum [TRAJ.tum ...]

LOG is the CARMEN log whose FLASER scans the trajectories were estimated from. Each trajectory
places every scan it has a pose for (stamp within 0.05 s) in the world. The log's time is cut into
12 equal chunks; every endpoint of a chunk is scored by its distance to the nearest endpoint of the
scans more than 60 s (--apart) away from the chunk on either side, that is of the visits before and after
(on a lattice of 2 cm cells, searched out to 10 cm). It prints the share of endpoints within 2, 4
and 6 cm of another visit's endpoint and the mean distance of those within 10 cm. The share within
2 cm is the figure to compare: a trajectory that places a revisited wall where it placed it before
scores higher.

Why: ATE against a *-reference.tum scores the reference's own errors too. This needs only the scans,
so it can rank an estimate and the reference on the same footing. It does not see a smooth warp of
the whole map (every visit moves alike), only visits that disagree.
"""
import math
import sys

import numpy as np

from reference_consistency import compose, read_scans, read_tum

CELL = 0.02          # m
REACH = 5            # cells searched around an endpoint (10 cm)
CHUNKS = 12
APART = 60.0         # s between a chunk and the visits it is scored against (default of --apart)


def world_points(scans, offset, trajectory):
    """Endpoints in the world frame, (N, 2), and each one's scan stamp."""
    points, stamps = [], []
    known = np.array(sorted(trajectory))
    for stamp, laser_points in scans.items():
        j = int(np.argmin(np.abs(known - stamp)))
        if abs(known[j] - stamp) > 0.05:
            continue
        x, y, theta = compose(trajectory[known[j]], (offset, 0.0, 0.0))
        c, s = math.cos(theta), math.sin(theta)
        points.append(np.stack([x + c * laser_points[:, 0] - s * laser_points[:, 1],
                                y + s * laser_points[:, 0] + c * laser_points[:, 1]], 1))
        stamps.append(np.full(len(laser_points), stamp))
    return np.vstack(points), np.concatenate(stamps)


def revisit_distances(points, stamps, apart):
    """Each endpoint's distance (m) to the nearest endpoint of another visit; inf beyond REACH."""
    cells = np.floor(points / CELL).astype(int)
    cells -= cells.min(0) - REACH
    width, height = cells.max(0) + 1 + REACH
    edges = np.linspace(stamps.min(), stamps.max() + 1e-6, CHUNKS + 1)
    offsets = [(dx, dy, math.hypot(dx, dy)) for dx in range(-REACH, REACH + 1) for dy in range(-REACH, REACH + 1)
               if math.hypot(dx, dy) <= REACH]
    offsets.sort(key=lambda o: o[2])
    distance = np.full(len(points), np.inf)
    for c in range(CHUNKS):
        inside = (stamps >= edges[c]) & (stamps < edges[c + 1])
        others = (stamps < edges[c] - apart) | (stamps >= edges[c + 1] + apart)
        occupied = np.zeros((width, height), bool)
        occupied[cells[others, 0], cells[others, 1]] = True
        query = cells[inside]
        best = np.full(len(query), np.inf)
        for dx, dy, d in offsets:  # nearest first: the first hit is the distance
            hit = np.isinf(best) & occupied[query[:, 0] + dx, query[:, 1] + dy]
            best[hit] = d
        distance[inside] = best * CELL
    return distance


def main(argv):
    args = argv[1:]
    apart = APART
    if len(args) >= 2 and args[0] == '--apart':
        apart = float(args[1])
        args = args[2:]
    if len(args) < 2:
        sys.exit(__doc__)
    scans, offset = read_scans(args[0])
    print('%-50s %8s %8s %8s %12s %9s' % ('trajectory', 'in_2cm', 'in_4cm', 'in_6cm', 'mean_m(<10)', 'endpoints'))
    failed = False
    for path in args[1:]:
        d = revisit_distances(*world_points(scans, offset, read_tum(path)), apart)
        near = d[np.isfinite(d)]
        if len(near) == 0:
            print('%s: no endpoint has another visit within 10 cm; the log may be too short for visits %.0f s '
                  'apart (--apart)' % (path, apart))
            failed = True
            continue
        shares = [float(np.mean(d <= r + 1e-9)) for r in (0.02, 0.04, 0.06)]
        print('%-50s %8.3f %8.3f %8.3f %12.4f %9d' % ((path[-50:],) + tuple(shares) + (near.mean(), len(d))))
        print('RESULT trajectory=%s within_2cm=%.3f within_4cm=%.3f mean_m=%.4f' % (path, shares[0], shares[1],
                                                                                   near.mean()))
    sys.exit(1 if failed else 0)


if __name__ == '__main__':
    main(sys.argv)
