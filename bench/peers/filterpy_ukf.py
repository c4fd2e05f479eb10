#!/usr/bin/env python3
"""Peer benchmark: FilterPy 2.0.0's UnscentedKalmanFilter on the paper's 5-state model
with the steps of ukf_steps.csv (bench/peers/make_stream.cpp): the same model (eqs. 1-4, heading at
the interval's midpoint, as include/usv_fusion/models/usv_model.hpp), noise and steps as
bench_peer_ukf. Sigma points: MerweScaledSigmaPoints(alpha=1, beta=2, kappa=0), the library's
defaults, with heading-aware residual / mean hooks and sigma points regenerated before each update
(as scripts/make_ukf_reference.py does for test_ukf_filterpy).
    filterpy_ukf.py STEPS_CSV REPETITIONS
Prints one JSON object: steps, steps per CPU second (time.process_time) of every repetition,
and the final state."""
import json
import math
import sys
import time

import numpy as np
import filterpy
from filterpy.kalman import MerweScaledSigmaPoints, UnscentedKalmanFilter

PX, PY, VX, VY, TH = range(5)
ACCEL_PSD, YAW_RATE_PSD, GPS_STD, COMPASS_STD_DEG = 0.05, 1e-4, 2.5, 1.5


def wrap_pi(a):
    if -math.pi < a <= math.pi:
        return a
    a = math.remainder(a, 2.0 * math.pi)
    return a + 2.0 * math.pi if a <= -math.pi else a


def fx(x, dt, u):
    ax, ay, w = u
    th_mid = x[TH] + 0.5 * w * dt
    c, s = math.cos(th_mid), math.sin(th_mid)
    anx, any_ = c * ax - s * ay, s * ax + c * ay
    h = 0.5 * dt * dt
    return np.array([x[PX] + x[VX] * dt + anx * h, x[PY] + x[VY] * dt + any_ * h,
                     x[VX] + anx * dt, x[VY] + any_ * dt, wrap_pi(x[TH] + w * dt)])


def process_noise(dt):
    Q = np.zeros((5, 5))
    for p, v in ((PX, VX), (PY, VY)):
        Q[p, p] = ACCEL_PSD * dt ** 3 / 3.0
        Q[p, v] = Q[v, p] = ACCEL_PSD * dt ** 2 / 2.0
        Q[v, v] = ACCEL_PSD * dt
    Q[TH, TH] = YAW_RATE_PSD * dt
    return Q


def residual_x(a, b):
    d = np.subtract(a, b)
    d[TH] = wrap_pi(d[TH])
    return d


def add_x(a, b):
    y = np.add(a, b)
    y[TH] = wrap_pi(y[TH])
    return y


def mean_x(sigmas, wm):
    m = np.dot(wm, sigmas)
    ref = sigmas[0][TH]
    m[TH] = wrap_pi(ref + sum(wm[k] * wrap_pi(sigmas[k][TH] - ref) for k in range(1, len(sigmas))))
    return m


def residual_yaw(a, b):
    return np.array([wrap_pi(a[0] - b[0])])


def mean_yaw(sigmas, wm):
    ref = sigmas[0][0]
    return np.array([wrap_pi(ref + sum(wm[k] * wrap_pi(sigmas[k][0] - ref) for k in range(1, len(sigmas))))])


def load(path):
    x0 = P0 = None
    steps = []
    with open(path) as f:
        for line in f:
            tag, *v = line.strip().split(",")
            v = [float(a) for a in v]
            if tag == "x0":
                x0 = np.array(v)
            elif tag == "P0":
                P0 = np.diag(v)
            else:
                steps.append((tag, v))
    return x0, P0, steps


def run(x0, P0, steps):
    pts = MerweScaledSigmaPoints(5, alpha=1.0, beta=2.0, kappa=0.0, subtract=residual_x)
    ukf = UnscentedKalmanFilter(dim_x=5, dim_z=2, dt=0.02, hx=None, fx=fx, points=pts,
                                x_mean_fn=mean_x, residual_x=residual_x, state_add=add_x)
    ukf.x = x0.copy()
    ukf.P = P0.copy()
    R_gps = np.eye(2) * GPS_STD ** 2
    R_cmp = np.array([[math.radians(COMPASS_STD_DEG) ** 2]])
    h_gps = lambda x: x[[PX, PY]]
    h_cmp = lambda x: np.array([x[TH]])
    for tag, v in steps:
        if tag == "p":
            dt, ax, ay, w = v
            ukf.Q = process_noise(dt)
            ukf.predict(dt=dt, u=(ax, ay, w))
        else:
            # the paper's eqs. 15-17: sigma points from the current (x, P) before each update
            ukf.sigmas_f = ukf.points_fn.sigma_points(ukf.x, ukf.P)
            if tag == "g":
                ukf.residual_z, ukf.z_mean = np.subtract, None
                ukf.update(np.array(v), R=R_gps, hx=h_gps)
            else:
                ukf.residual_z, ukf.z_mean = residual_yaw, mean_yaw
                ukf.update(np.array(v), R=R_cmp, hx=h_cmp)
    return ukf.x


def main():
    path, reps = sys.argv[1], int(sys.argv[2])
    x0, P0, steps = load(path)
    rates, x = [], None
    for _ in range(reps):
        t0 = time.process_time()
        x = run(x0, P0, steps)
        rates.append(len(steps) / (time.process_time() - t0))
    print(json.dumps({"file": path, "steps": len(steps), "filterpy": filterpy.__version__,
                      "steps_per_s": [round(r, 1) for r in rates], "final_x": [float(a) for a in x]}))


if __name__ == "__main__":
    main()
