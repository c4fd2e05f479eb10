#!/usr/bin/python3
"""Scores localisation outputs recorded in a bag against the truth of scenario_to_bag.

    score_bag.py RECORDED.bag --fix /fix/filtered --odom /odometry/filtered [--label NAME] [--settle S]

Position: the fused NavSatFix (--fix) against /truth/fix, in metres (local East/North); its NEES
from the message's ENU covariance. Heading: the odometry's yaw (--odom) against /truth, with
the yaw variance of its pose covariance. Velocity: the odometry's twist (base frame) against the
true body velocity (forward speed, no sideslip). Errors count from --settle seconds after the
first output. The truth is interpolated linearly at each output stamp (it is recorded at the
IMU rate). The raw GPS fixes (/fix) are scored too, as the baseline.
"""
import argparse
import bisect
import math
import sys

import rosbag

R_EARTH = 6378137.0


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def wrap(a):
    return (a + math.pi) % (2.0 * math.pi) - math.pi


class Truth:
    def __init__(self, bag):
        self.t, self.lat, self.lon, self.yaw, self.speed = [], [], [], [], []
        fixes = {}
        for _, m, _ in bag.read_messages(topics=["/truth/fix"]):
            fixes[m.header.stamp.to_nsec()] = (m.latitude, m.longitude)
        for _, m, _ in bag.read_messages(topics=["/truth"]):
            k = m.header.stamp.to_nsec()
            if k not in fixes:
                continue
            self.t.append(m.header.stamp.to_sec())
            self.lat.append(fixes[k][0])
            self.lon.append(fixes[k][1])
            self.yaw.append(yaw_of(m.pose.pose.orientation))
            self.speed.append(m.twist.twist.linear.x)
        if not self.t:
            sys.exit("score_bag: no /truth and /truth/fix in the bag (record them from scenario_to_bag's bag)")
        self.lat0 = self.lat[0]

    def at(self, t):
        i = bisect.bisect_left(self.t, t)
        if i <= 0 or i >= len(self.t):
            return None
        a = (t - self.t[i - 1]) / (self.t[i] - self.t[i - 1])
        lerp = lambda v: v[i - 1] + a * (v[i] - v[i - 1])
        yaw = self.yaw[i - 1] + a * wrap(self.yaw[i] - self.yaw[i - 1])
        return lerp(self.lat), lerp(self.lon), wrap(yaw), lerp(self.speed)

    def en(self, lat, lon, lat_ref, lon_ref):
        """East/North metres of (lat, lon) from a nearby reference (equirectangular, < 1 mm over km)."""
        k = math.pi / 180.0 * R_EARTH
        return ((lon - lon_ref) * k * math.cos(math.radians(self.lat0)), (lat - lat_ref) * k)


def inv2(c):
    a, b, c2, d = c
    det = a * d - b * c2
    return (d / det, -b / det, -c2 / det, a / det) if det > 0 else None


def score_fix(bag, truth, topic, settle):
    first, n, se, nees, n_nees = None, 0, 0.0, 0.0, 0
    for _, m, _ in bag.read_messages(topics=[topic]):
        if m.status.status < 0:
            continue
        t = m.header.stamp.to_sec()
        first = t if first is None else first
        if t < first + settle:
            continue
        tr = truth.at(t)
        if tr is None:
            continue
        e, nn = truth.en(m.latitude, m.longitude, tr[0], tr[1])
        se += e * e + nn * nn
        n += 1
        c = m.position_covariance
        if m.position_covariance_type > 0:
            ic = inv2((c[0], c[1], c[3], c[4]))
            if ic:
                nees += e * (ic[0] * e + ic[1] * nn) + nn * (ic[2] * e + ic[3] * nn)
                n_nees += 1
    return n, math.sqrt(se / n) if n else float("nan"), nees / n_nees if n_nees else float("nan")


def score_odom(bag, truth, topic, settle):
    first, n, sh, sv, nees_h = None, 0, 0.0, 0.0, 0.0
    for _, m, _ in bag.read_messages(topics=[topic]):
        t = m.header.stamp.to_sec()
        first = t if first is None else first
        if t < first + settle:
            continue
        tr = truth.at(t)
        if tr is None:
            continue
        eh = wrap(yaw_of(m.pose.pose.orientation) - tr[2])
        ev = (m.twist.twist.linear.x - tr[3], m.twist.twist.linear.y)
        sh += eh * eh
        sv += ev[0] ** 2 + ev[1] ** 2
        var = m.pose.covariance[35]
        nees_h += eh * eh / var if var > 0 else float("nan")
        n += 1
    if not n:
        return 0, float("nan"), float("nan"), float("nan")
    return n, math.degrees(math.sqrt(sh / n)), math.sqrt(sv / n), nees_h / n


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("bag")
    p.add_argument("--fix", default="/fix/filtered")
    p.add_argument("--odom", default="/odometry/filtered")
    p.add_argument("--label", default="")
    p.add_argument("--settle", type=float, default=30.0)
    a = p.parse_args()
    with rosbag.Bag(a.bag) as bag:
        truth = Truth(bag)
        label = a.label or a.odom
        n, rmse, nees = score_fix(bag, truth, a.fix, a.settle)
        n_o, hdg, vel, nees_h = score_odom(bag, truth, a.odom, a.settle)
        n_raw, raw, _ = score_fix(bag, truth, "/fix", 0.0)
        print(f"{label}: position RMSE {rmse:.3f} m over {n} fixes (NEES {nees:.2f}, dim 2); "
              f"heading RMSE {hdg:.3f} deg (NEES {nees_h:.2f}, dim 1), body velocity RMSE {vel:.3f} m/s "
              f"over {n_o} odometry messages; raw GPS {raw:.3f} m over {n_raw} fixes")


if __name__ == "__main__":
    main()
