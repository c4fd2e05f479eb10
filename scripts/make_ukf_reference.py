#!/usr/bin/env python3
"""Reference vectors for test/test_ukf_filterpy.cpp, made with FilterPy 2.0.0.

Runs FilterPy's UnscentedKalmanFilter + MerweScaledSigmaPoints on the paper's planar USV
model (state eq. 2, process eq. 4 discretised as in include/usv_fusion/models/usv_model.hpp,
measurements eq. 5 plus GPS velocity) over a few hundred mixed predict/update steps whose
heading crosses +-180 deg in both directions, with several updates at one time step, and
writes every input and the filter's x and P after every step to test/data/ukf_reference.json.

Usage (FilterPy 2.0.0 in a venv that sees Debian's numpy/scipy):
  /usr/bin/python3 -m venv --system-site-packages /tmp/fpvenv
  /tmp/fpvenv/bin/pip install filterpy==2.0.0
  /tmp/fpvenv/bin/python scripts/make_ukf_reference.py [--out test/data/ukf_reference.json]

Differences from FilterPy's defaults, all through its documented hooks:
  * sigma points are regenerated from the current (x, P) before every update (the paper's
    eqs. 15-17); FilterPy 2.0.0's update() would otherwise use self.sigmas_f, which after a
    first update at one time step still describes the pre-update state;
  * angle-aware hooks: MerweScaledSigmaPoints(subtract=...), x_mean_fn / z_mean_fn,
    residual_x / residual_z and state_add wrap the heading to (-pi, pi]; the means are the
    weighted mean of wrapped differences about sigma point 0 (docs/design.md, The filter's numerics).
"""
import argparse
import json
import math
import os

import numpy as np
import filterpy
from filterpy.kalman import MerweScaledSigmaPoints, UnscentedKalmanFilter

PX, PY, VX, VY, TH = range(5)


def wrap_pi(a):
    """(-pi, pi], the same operations as usv_fusion::wrap_pi."""
    if -math.pi < a <= math.pi:
        return a
    a = math.remainder(a, 2.0 * math.pi)
    if a <= -math.pi:
        a += 2.0 * math.pi
    return a


# ---- the model (eq. 4 discretised with the heading at the interval's midpoint) ----
def fx(x, dt, u):
    ax, ay, w = u
    th_mid = x[TH] + 0.5 * w * dt
    c, s = math.cos(th_mid), math.sin(th_mid)
    anx = c * ax - s * ay  # eq. 1
    any_ = s * ax + c * ay
    dt2 = 0.5 * dt * dt
    return np.array([x[PX] + x[VX] * dt + anx * dt2,
                     x[PY] + x[VY] * dt + any_ * dt2,
                     x[VX] + anx * dt,
                     x[VY] + any_ * dt,
                     wrap_pi(x[TH] + w * dt)])


def process_noise(dt, q, qg):
    Q = np.zeros((5, 5))
    for p, v in ((PX, VX), (PY, VY)):
        Q[p, p] = q * dt ** 3 / 3.0
        Q[p, v] = Q[v, p] = q * dt ** 2 / 2.0
        Q[v, v] = q * dt
    Q[TH, TH] = qg * dt
    return Q


def make_angle_hooks(angle_idx):
    """residual, add and mean functions for vectors whose components angle_idx are angles."""
    def residual(a, b):
        d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
        for i in angle_idx:
            d[i] = wrap_pi(d[i])
        return d

    def add(a, b):
        y = np.asarray(a, dtype=float) + np.asarray(b, dtype=float)
        for i in angle_idx:
            y[i] = wrap_pi(y[i])
        return y

    def mean(sigmas, Wm):
        m = np.dot(Wm, sigmas)  # linear components: sum_i Wm_i chi_i (eq. 10 / 19)
        ref = sigmas[0]
        for i in angle_idx:
            acc = sum(Wm[k] * wrap_pi(sigmas[k][i] - ref[i]) for k in range(1, len(sigmas)))
            m[i] = wrap_pi(ref[i] + acc)
        return m

    return residual, add, mean


MEAS = {
    # name: (indices of the state it observes, indices (in z) that are angles)
    "gps_position": ([PX, PY], []),
    "compass_yaw": ([TH], [0]),
    "gps_position_yaw": ([PX, PY, TH], [2]),  # eq. 5
    "gps_velocity": ([VX, VY], []),
}


def scenario(rng):
    """A list of events. Heading starts at 170 deg turning left (crosses +180 -> -180),
    later turns right back across it; a long gap, a zero dt, bursts of updates."""
    events = []
    truth = np.array([10.0, -5.0, 2.0, 0.5, math.radians(170.0)])
    q, qg = 0.05, 1e-4
    n_pred = 260
    for k in range(n_pred):
        dt = 0.02 + 0.004 * rng.standard_normal()
        if k == 120:
            dt = 1.0          # a gap
        if k == 200:
            dt = 0.0          # duplicate stamp
        if k < 90:
            w = 0.35          # left turn across +180 deg
        elif k < 150:
            w = 0.0
        else:
            w = -0.45         # right turn back across -180 / +180 deg
        ax = 0.3 * math.sin(0.05 * k) + 0.05 * rng.standard_normal()
        ay = w * math.hypot(truth[VX], truth[VY]) + 0.05 * rng.standard_normal()
        u = [ax, ay, w + 0.01 * rng.standard_normal()]
        truth = fx(truth, dt, [ax, ay, w])
        events.append({"op": "predict", "dt": dt, "u": u, "accel_psd": q, "yaw_rate_psd": qg})

        def meas(name, sig):
            idx, ang = MEAS[name]
            z = truth[idx] + sig * rng.standard_normal(len(idx))
            for i in ang:
                z[i] = wrap_pi(z[i])
            R = np.diag(np.full(len(idx), sig * sig))
            if len(idx) > 1:  # a correlated R for the GPS ones
                R[0, 1] = R[1, 0] = 0.3 * sig * sig
            events.append({"op": "update", "model": name, "z": z.tolist(), "R": R.flatten().tolist()})

        if k % 4 == 0:
            meas("compass_yaw", math.radians(2.0))
        if k % 10 == 3:
            meas("gps_position", 2.5)
        if k % 25 == 7:   # several updates at one time step, all models
            meas("gps_position_yaw", 2.0)
            meas("gps_velocity", 0.2)
            meas("compass_yaw", math.radians(1.5))
            meas("gps_position", 3.0)
        if k % 15 == 11:
            meas("gps_velocity", 0.15)
    return events


def run_case(name, alpha, beta, kappa, events):
    res_x, add_x, mean_x = make_angle_hooks([TH])
    points = MerweScaledSigmaPoints(5, alpha=alpha, beta=beta, kappa=kappa, subtract=res_x)
    ukf = UnscentedKalmanFilter(dim_x=5, dim_z=2, dt=0.02, hx=None, fx=fx, points=points,
                                x_mean_fn=mean_x, residual_x=res_x, state_add=add_x)
    x0 = np.array([9.0, -4.0, 1.8, 0.6, math.radians(168.0)])
    P0 = np.diag([9.0, 9.0, 0.3, 0.3, math.radians(6.0) ** 2])
    P0[0, 2] = P0[2, 0] = 0.2
    ukf.x = x0.copy()
    ukf.P = P0.copy()
    steps = []
    crossings = 0
    last_th = ukf.x[TH]
    for ev in events:
        ev = dict(ev)
        if ev["op"] == "predict":
            ukf.Q = process_noise(ev["dt"], ev["accel_psd"], ev["yaw_rate_psd"])
            ukf.predict(dt=ev["dt"], u=ev["u"])
        else:
            idx, ang = MEAS[ev["model"]]
            res_z, _, mean_z = make_angle_hooks(ang)
            ukf.residual_z = res_z
            ukf.z_mean = mean_z
            # the paper's eqs. 15-17: sigma points regenerated from the current m-, P-
            ukf.sigmas_f = ukf.points_fn.sigma_points(ukf.x, ukf.P)
            z = np.array(ev["z"])
            R = np.array(ev["R"]).reshape(len(idx), len(idx))
            ukf.update(z, R=R, hx=lambda s, idx=idx: np.array([s[i] for i in idx]))
        th = ukf.x[TH]
        if abs(th - last_th) > math.pi:
            crossings += 1
        last_th = th
        ev["x"] = ukf.x.tolist()
        ev["P"] = ukf.P.flatten().tolist()  # row-major
        steps.append(ev)
    assert crossings >= 2, "the scenario must cross +-180 deg"
    return {"name": name, "alpha": alpha, "beta": beta, "kappa": kappa,
            "x0": x0.tolist(), "P0": P0.flatten().tolist(), "heading_wraps": crossings,
            "steps": steps}


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(here, "..", "test", "data", "ukf_reference.json"))
    args = ap.parse_args()
    assert filterpy.__version__ == "2.0.0", filterpy.__version__
    events = scenario(np.random.default_rng(20240603))
    cases = [run_case("default_alpha1", 1.0, 2.0, 0.0, events),
             run_case("alpha0.1_kappa1", 0.1, 2.0, 1.0, events)]
    doc = {"generator": "scripts/make_ukf_reference.py", "filterpy": filterpy.__version__,
           "numpy": np.__version__, "cases": cases}
    with open(args.out, "w") as f:
        json.dump(doc, f, indent=None, separators=(",", ":"))
        f.write("\n")
    for c in cases:
        n_pred = sum(1 for s in c["steps"] if s["op"] == "predict")
        print(f"{c['name']}: {len(c['steps'])} steps ({n_pred} predicts), "
              f"{c['heading_wraps']} heading wraps -> {args.out}")


if __name__ == "__main__":
    main()
