#!/usr/bin/env python3
"""How often can ANY filter beat the at-sea "floor" (criterion 1)?

usage: PATH=/usr/bin:$PATH python3 scripts/gm_floor_bound.py [--runs N] [--seed S]

The floor of a run is the RMS, over its fixes, of the simulated GPS error's Gauss-Markov part g
(eval/at_sea.hpp). Criterion 1 asks that the fused position RMSE be at most the floor on every
seed. This script runs, per axis and 1 Hz epoch, the optimal Kalman filter for the simulator's
error model (docs/scenarios.md, "At sea"):

    truth     p(k+1) = p(k) + v dt                       (any motion: the filter knows it through v)
    GM error  g(k+1) = phi g(k) + sqrt(1 - phi^2) sigma_g w,  phi = exp(-dt / tau), g(0) stationary
    fix       z(k)   = p(k) + g(k) + sigma_w e            (white part, sigma_w = 1 m x HDOP)
    velocity  v_m(k) = v + sigma_v e'                     (GPS velocity, 0.1 m/s per axis)

state [p, g], prediction p += v_m dt, exact F, Q, H = [1 1]. This is the best any filter can do
with these sensors (an IMU adds nothing about g: g looks like motion only through the fixes).
Parameters are drawn per run as the at-sea study draws them: sigma_g U(1, 1.5) m, tau U(60, 180)
s, HDOP U(0.9, 1.3); durations of scenario 1 (1363 s), the survey (1804 s) and scenario 2
(2207 s). Two filters: "exact" knows each run's sigma_g, tau and white std; "engine" uses the
embedded defaults' fixed model (gps.error_std_m 1.25, gps.error_tau_s 120, white 1.5 m x HDOP).

Printed per duration: the ratio fused RMSE / floor (2-D, both axes) over the runs, its mean,
90th percentile and maximum, the fraction of runs above 1, and the probability that 20
independent seeds all stay at or below 1 ((1 - fraction)^20).
"""
import argparse
import sys

import numpy as np


def run_axis(rng, n_runs, steps, sg, tau, sw, sv, f_sg, f_tau, f_sw, dt=1.0):
    """One axis of n_runs runs (arrays of per-run truth parameters sg, tau, sw and filter
    parameters f_*). Returns (sum of squared fused errors, sum of squared g) per run."""
    phi = np.exp(-dt / tau)
    g = rng.normal(0.0, 1.0, n_runs) * sg
    f_phi = np.exp(-dt / f_tau)
    f_q = f_sg * f_sg * (1.0 - f_phi * f_phi)
    # estimate of the position error e = p_hat - p and of g; the motion cancels (known through v_m)
    z0 = g + rng.normal(0.0, 1.0, n_runs) * sw
    e, gh = z0.copy(), np.zeros(n_runs)  # p_hat = z0, g_hat = 0
    p11 = f_sw * f_sw + f_sg * f_sg
    p12 = -f_sg * f_sg
    p22 = f_sg * f_sg
    err_ss = e * e
    g_ss = g * g
    qv = (sv * dt) ** 2
    for _ in range(1, steps):
        # truth
        g = phi * g + np.sqrt(1.0 - phi * phi) * sg * rng.normal(0.0, 1.0, n_runs)
        # predict: p_hat += v_m dt  ->  e += sigma_v dt noise
        e = e + sv * dt * rng.normal(0.0, 1.0, n_runs)
        gh = f_phi * gh
        p11, p12, p22 = p11 + qv, f_phi * p12, f_phi * f_phi * p22 + f_q
        # update with z - H x_hat = (p + g + w) - (p_hat + g_hat) = g - e - g_hat + w
        innov = g + rng.normal(0.0, 1.0, n_runs) * sw - e - gh
        s = p11 + 2.0 * p12 + p22 + f_sw * f_sw
        k1, k2 = (p11 + p12) / s, (p12 + p22) / s
        e = e + k1 * innov
        gh = gh + k2 * innov
        h1, h2 = p11 + p12, p12 + p22  # P H^T
        p11, p12, p22 = p11 - k1 * h1, p12 - k1 * h2, p22 - k2 * h2
        err_ss += e * e
        g_ss += g * g
    return err_ss, g_ss


def study(rng, runs, duration_s, engine_model):
    sg = rng.uniform(1.0, 1.5, runs)
    tau = rng.uniform(60.0, 180.0, runs)
    hdop = rng.uniform(0.9, 1.3, runs)
    sw = 1.0 * hdop
    sv = 0.1
    if engine_model:
        f_sg, f_tau, f_sw = np.full(runs, 1.25), np.full(runs, 120.0), 1.5 * hdop
    else:
        f_sg, f_tau, f_sw = sg, tau, sw
    steps = int(duration_s)
    e_ss, g_ss = np.zeros(runs), np.zeros(runs)
    for _ in range(2):  # east, north
        a, b = run_axis(rng, runs, steps, sg, tau, sw, sv, f_sg, f_tau, f_sw)
        e_ss += a
        g_ss += b
    return np.sqrt(e_ss / g_ss)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=2000, help="runs per duration and filter (default 2000)")
    ap.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    a = ap.parse_args(argv[1:])
    rng = np.random.default_rng(a.seed)
    print("fused position RMSE / floor (2-D) of the optimal filter, %d runs each" % a.runs)
    print("| filter | run | duration s | mean | p90 | max | runs above 1 | P(20 seeds all <= 1) |")
    print("|---|---|---|---|---|---|---|---|")
    for engine_model in (False, True):
        for name, dur in (("scenario 1", 1363), ("survey", 1804), ("scenario 2", 2207)):
            r = study(rng, a.runs, dur, engine_model)
            frac = float(np.mean(r > 1.0))
            print("| %s | %s | %d | %.3f | %.3f | %.3f | %.1f %% | %.3f |" % (
                "engine's fixed model" if engine_model else "exact model", name, dur, r.mean(),
                np.percentile(r, 90), r.max(), 100.0 * frac, (1.0 - frac) ** 20))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
