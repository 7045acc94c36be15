#!/usr/bin/python3
"""Which relative pose of each sub-map pair the scans themselves support: the estimate's or the
reference's.

    /usr/bin/python3 bench/submap_support.py LOG REF.tum RUN_DIR [RUN_DIR ...]

LOG is what the runs mapped: a CARMEN log (its FLASER scans) or a bag (its /scan messages, the laser
mount from /tf_static; REF.tum is then the ground_truth.tum that offline_mapper writes for a bag
with /ground_truth/odom, which checks the method: against an exact reference the reference must
come out nearer the scan match, and the difference of squares must equal the estimate's own
error against it). Each RUN_DIR is an offline_mapper output
folder (its submaps.json: the start poses as each sub-map froze them). For every pair of consecutive sub-maps, the two start
scans are matched against each other alone (no map, no odometry, no trajectory): the second scan's
endpoints are scored in a likelihood field of the first's (Gaussian of the distance to the nearest
endpoint, sigma 2 cm, 1 cm cells, log floored at 3 sigma), and a brute-force search, coarse to fine,
finds the best relative pose in a window that holds both the estimate's and the reference's
relative pose. That scan match is a third measurement of the pair, made from the two scans alone.

Printed per run:
- how many pairs pass the sub-map criterion (within 0.05 m and 1 deg of the reference, as
  evaluate_submaps counts them), how many the estimate passes against the scan match, and how many
  the reference does;
- the rms distance of the estimate and of the reference to the scan match (translation m, heading
  deg). The difference of their squares is the estimate's own mean squared error minus the
  reference's, whatever the scan match's own error is and however the estimate's and the
  reference's errors correlate. It assumes only that the scan match's error is no more correlated
  with one of them than with the other: both are scan-matching results on the same scans;
- on the pairs that fail the criterion: whose relative pose gives the scans the higher score;
- the three-cornered hat of the three measurements (each one's own rms error, assuming the three
  independent; the estimate and the reference are not quite: intel's noisy odometry was made from
  the reference, so both of their figures are low by that correlation).

Why: the sub-map criterion scores the estimate against intel-reference.tum, itself a SLAM result.
A pair that fails could be the estimate's error or the reference's; the scans can tell which.
"""
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from reference_consistency import between, compose, read_scans, read_tum  # noqa: E402

SIGMA = 0.02
CELL = 0.01
LOG_FLOOR = -4.5  # log of the field 3 sigma from every endpoint
TOLERANCE = (0.05, 1.0)  # the sub-map criterion: metres, degrees


def read_bag_scans(path, max_range):
    """/scan messages of a bag by stamp as (N, 2) laser-frame points, and the laser's mount (x, y,
    heading) on base_link from /tf_static."""
    import rosbag  # Debian's python3-rosbag, only needed for a bag
    scans, frame, mounts = {}, None, {}
    with rosbag.Bag(path) as bag:
        for topic, message, _ in bag.read_messages(topics=['/scan', '/tf_static']):
            if topic == '/tf_static':
                for t in message.transforms:
                    q = t.transform.rotation
                    mounts[(t.header.frame_id, t.child_frame_id)] = (
                        t.transform.translation.x, t.transform.translation.y,
                        2.0 * math.atan2(q.z, q.w))
                continue
            frame = message.header.frame_id
            r = np.array(message.ranges, float)
            a = message.angle_min + message.angle_increment * np.arange(len(r))
            ok = np.isfinite(r) & (r >= message.range_min) & (r <= min(message.range_max, max_range))
            scans[round(message.header.stamp.to_sec(), 4)] = np.stack([r[ok] * np.cos(a[ok]), r[ok] * np.sin(a[ok])], 1)
    if ('base_link', frame) not in mounts:
        sys.exit('submap_support: %s has no /tf_static base_link -> %s' % (path, frame))
    return scans, mounts[('base_link', frame)]


def likelihood_field(points):
    """exp(-d^2 / 2 sigma^2) of the distance d to the nearest point, on a grid; and its origin."""
    reach = int(math.ceil(3 * SIGMA / CELL))
    origin = points.min(0) - (reach + 1) * CELL
    size = np.ceil((points.max(0) - origin) / CELL).astype(int) + reach + 2
    hit = np.zeros(size, bool)
    cells = np.floor((points - origin) / CELL).astype(int)
    hit[cells[:, 0], cells[:, 1]] = True
    field = np.zeros(size, np.float32)
    for dx in range(-reach, reach + 1):
        for dy in range(-reach, reach + 1):
            value = math.exp(-(dx * dx + dy * dy) * CELL * CELL / (2 * SIGMA * SIGMA))
            if math.log(value) < LOG_FLOOR:
                continue
            source = hit[max(0, -dx):size[0] - max(0, dx), max(0, -dy):size[1] - max(0, dy)]
            target = field[max(0, dx):size[0] - max(0, -dx), max(0, dy):size[1] - max(0, -dy)]
            np.maximum(target, np.where(source, np.float32(value), np.float32(0)), out=target)
    return np.log(np.maximum(field, math.exp(LOG_FLOOR))), origin


def scores(log_field, origin, points, heading, offsets):
    """Mean floored log field of points turned by heading and moved by each of offsets (K, 2)."""
    c, s = math.cos(heading), math.sin(heading)
    turned = points @ np.array([[c, s], [-s, c]])
    cells = np.floor((turned[None, :, :] + offsets[:, None, :] - origin) / CELL).astype(int)
    inside = ((cells >= 0) & (cells < np.array(log_field.shape))).all(-1)
    values = np.full(inside.shape, LOG_FLOOR, np.float32)
    values[inside] = log_field[cells[inside][:, 0], cells[inside][:, 1]]
    return values.mean(1)


def best_relative_pose(log_field, origin, points, centre, half_width, half_angle):
    """Brute-force search around centre, refined three times by a factor of four."""
    best, best_score = np.array(centre, float), -np.inf
    step, angle_step = half_width / 4, half_angle / 4
    for _ in range(4):
        grid = np.arange(-4, 5)
        offsets = np.stack(np.meshgrid(grid * step, grid * step), -1).reshape(-1, 2) + best[:2]
        centre_now = best.copy()
        for k in grid:
            heading = centre_now[2] + k * angle_step
            values = scores(log_field, origin, points, heading, offsets)
            i = int(values.argmax())
            if values[i] > best_score:
                best_score, best = float(values[i]), np.array([offsets[i, 0], offsets[i, 1], heading])
        step, angle_step = step / 4, angle_step / 4
    return tuple(best), best_score


def error(a, b):
    """(translation m, |heading| deg) of the pose b seen from a."""
    d = between(a, b)
    return math.hypot(d[0], d[1]), abs(math.degrees(d[2]))


def within(e):
    return e[0] <= TOLERANCE[0] and e[1] <= TOLERANCE[1]


def rms(errors):
    e = np.array(errors)
    return math.sqrt((e[:, 0] ** 2).mean()), math.sqrt((e[:, 1] ** 2).mean())


def hat(d_ab, d_ac, d_bc):
    """Own rms error of a from the rms differences of three measurements a, b, c."""
    return math.sqrt(max(0.0, (d_ab ** 2 + d_ac ** 2 - d_bc ** 2) / 2))


def analyse(scans, mount, reference, run_dir):
    estimate = {}  # the start poses as the sub-maps froze them, which is what the criterion scores
    for submap in json.load(open(os.path.join(run_dir, 'submaps.json')))['submaps']:
        start = submap['start']
        estimate[round(start['stamp'], 4)] = (start['x'], start['y'], start['theta'])
    starts = sorted(estimate)
    pairs = []
    for a, b in zip(starts, starts[1:]):
        if not all(s in scans and s in reference and s in estimate for s in (a, b)):
            continue
        laser = lambda t, s: compose(t[s], mount)
        t_ref, t_est = between(laser(reference, a), laser(reference, b)), between(laser(estimate, a), laser(estimate, b))
        log_field, origin = likelihood_field(scans[a])
        points = scans[b]
        centre = [(t_ref[k] + t_est[k]) / 2 for k in range(3)]
        spread = error(t_ref, t_est)
        t_match, _ = best_relative_pose(log_field, origin, points, centre, max(0.08, spread[0]),
                                        math.radians(max(2.0, spread[1])))
        score = lambda t: scores(log_field, origin, points, t[2], np.array([t[:2]]))[0]
        pairs.append({'criterion': error(t_ref, t_est), 'estimate': error(t_match, t_est),
                      'reference': error(t_match, t_ref), 'estimate_scores_higher': score(t_est) > score(t_ref)})
    return pairs


def report(run_dir, pairs):
    n = len(pairs)
    count = lambda key, subset=pairs: sum(within(p[key]) for p in subset)
    failing = [p for p in pairs if not within(p['criterion'])]
    print('%s: %d pairs' % (run_dir, n))
    print('  within 0.05 m and 1 deg: estimate vs reference (the criterion) %d, estimate vs scan match %d, '
          'reference vs scan match %d' % (count('criterion'), count('estimate'), count('reference')))
    d_er, d_em, d_rm = rms([p['criterion'] for p in pairs]), rms([p['estimate'] for p in pairs]), rms([p['reference'] for p in pairs])
    print('  rms to the scan match: estimate %.4f m %.3f deg, reference %.4f m %.3f deg' % (d_em + d_rm))
    print('  estimate minus reference, own mean squared error: %+.6f m^2 %+.4f deg^2'
          % (d_em[0] ** 2 - d_rm[0] ** 2, d_em[1] ** 2 - d_rm[1] ** 2))
    print('  failing pairs %d: the scans score the estimate higher on %d; estimate within the scan match %d, '
          'reference %d' % (len(failing), sum(p['estimate_scores_higher'] for p in failing),
                            count('estimate', failing), count('reference', failing)))
    print('  three-cornered hat, own rms: estimate %.4f m %.3f deg, reference %.4f m %.3f deg, scan match %.4f m %.3f deg'
          % tuple(hat(x[k], y[k], z[k]) for x, y, z in
                  ((d_er, d_em, d_rm), (d_er, d_rm, d_em), (d_em, d_rm, d_er)) for k in (0, 1)))
    print('RESULT run=%s pairs=%d criterion=%d estimate_vs_match=%d reference_vs_match=%d failing=%d '
          'failing_estimate_higher=%d' % (run_dir, n, count('criterion'), count('estimate'), count('reference'),
                                          len(failing), sum(p['estimate_scores_higher'] for p in failing)))


def main(argv):
    if len(argv) < 4:
        sys.exit(__doc__)
    if argv[1].endswith('.bag'):
        scans, mount = read_bag_scans(argv[1], max_range=12.0)
    else:
        scans, offset = read_scans(argv[1], max_range=12.0)
        mount = (offset, 0.0, 0.0)
    reference = read_tum(argv[2])
    for run_dir in argv[3:]:
        report(run_dir, analyse(scans, mount, reference, run_dir))


if __name__ == '__main__':
    main(sys.argv)
