#!/usr/bin/env python3
"""Writes a bag whose laser is mounted a little turned, for robustness runs.

    /usr/bin/python3 bench/scan_yaw_variant.py IN.bag OUT.bag DEGREES

Every /scan message's angle_min and angle_max move by DEGREES (counter-clockwise positive); every
other message, the mount in /tf_static included, is copied as it is. To a mapper this is a laser
whose real mount is turned by DEGREES from the one the robot description gives: the scans and the
odometry then disagree about which way the robot drives by that angle, as they do on a robot whose
laser was bolted on a little crooked. The output's base_link heading is that of the scans, so a
trajectory from it is off the reference's heading by DEGREES: its relation errors grow by about
that angle times the pair's distance (0.087 m at 10 m for 0.5 deg), while the ATE, which aligns
positions only, does not see the offset. Not a dataset: the output goes to a scratch folder, never
into the repository. Needs Debian's python3-rosbag (installed with the ROS packages).
"""
import math
import os
import sys

import rosbag


def fail(partial, message):
    """Exits with the message, removing the half-written output `partial` (None: nothing written)."""
    if partial is not None and os.path.exists(partial):
        os.remove(partial)
    sys.exit("scan_yaw_variant: " + message)


def main(argv):
    if len(argv) != 4:
        sys.exit("usage: scan_yaw_variant.py IN.bag OUT.bag DEGREES")
    source, target = argv[1], argv[2]
    try:
        turn = math.radians(float(argv[3]))
    except ValueError:
        sys.exit("scan_yaw_variant: DEGREES must be a number, got %r" % argv[3])
    if source == target:
        sys.exit("scan_yaw_variant: OUT.bag must differ from IN.bag")
    scans = 0
    written = False  # whether OUT.bag was opened, so that a failed run removes it
    try:
        with rosbag.Bag(source) as bag:
            with rosbag.Bag(target, "w") as out:
                written = True
                for topic, message, stamp in bag.read_messages():
                    if topic == "/scan":
                        message.angle_min += turn
                        message.angle_max += turn
                        scans += 1
                    out.write(topic, message, stamp)
    except (OSError, rosbag.ROSBagException) as error:
        fail(target if written else None, "%s (reading %s, writing %s)" % (error, source, target))
    if scans == 0:
        fail(target, "%s has no /scan message" % source)
    print("scan_yaw_variant: %d scans turned by %s deg into %s" % (scans, argv[3], target))


if __name__ == "__main__":
    main(sys.argv)
