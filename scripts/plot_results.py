#!/usr/bin/env python3
"""Draw the paper's Section V figures (Figs. 7-9 and 11-13) from simulate_scenarios' CSVs.

Usage:  /usr/bin/python3 scripts/plot_results.py RESULTS_DIR

Reads RESULTS_DIR/summary.json and, for each scenario in it, RESULTS_DIR/<scenario>/
truth.csv, raw_gps.csv, raw_compass.csv, fused_ukf.csv and rmse_over_time.csv (required), plus
fused_ekf.csv / fused_paper_ukf.csv (optional, not drawn in the track figures). Writes per scenario:

  fig_trajectory.png  Figs. 7 / 11: truth (black), GPS fixes (blue dots), fused UKF (green), with a
                      ~40 m zoomed inset (mid-route, or at the sharpest turn if the route turns)
  fig_heading.png     Figs. 8 / 12: compass, fused and true heading over time, and the heading errors
  fig_rmse.png        Figs. 9 / 13: position and heading RMSE across seeds in 1 s bins

and RESULTS_DIR/fig_summary.png (mean RMSE bars, raw vs fused, both scenarios). Uses only numpy,
matplotlib (Agg) and the standard library. Exits 1 with a message if a required file is missing.
"""

import csv
import json
import os
import sys
import warnings

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

DPI = 150
C_TRUTH = "black"
C_RAW = "tab:blue"
C_UKF = "tab:green"
C_EKF = "tab:orange"
C_PAPER = "tab:purple"
INSET_M = 40.0  # side of the trajectory zoom window [m]

plt.rcParams.update({
    "font.size": 9,
    "axes.titlesize": 10,
    "axes.labelsize": 9,
    "legend.fontsize": 8,
    "axes.grid": True,
    "grid.alpha": 0.3,
})


class MissingInput(Exception):
    pass


def read_csv(path, required=True):
    """Columns of a CSV with a header row, as {name: float array}; empty fields become NaN.

    Returns None for a missing optional file; raises MissingInput for a missing required one."""
    if not os.path.isfile(path):
        if required:
            raise MissingInput("required file missing: %s" % path)
        return None
    with open(path, newline="") as f:
        header = next(csv.reader(f), None)
    if not header:
        raise MissingInput("empty CSV (no header): %s" % path)
    header = [h.strip() for h in header]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # a header-only file is an empty series, not an error
        try:  # fast path: every field present
            data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        except ValueError:  # empty fields -> NaN
            data = np.genfromtxt(path, delimiter=",", skip_header=1, filling_values=np.nan)
            data = np.atleast_2d(data)
    if data.size == 0:
        data = np.empty((0, len(header)))
    if data.shape[1] != len(header):
        raise MissingInput("%s: %d columns in the header, %d in the data" % (path, len(header), data.shape[1]))
    return {h: data[:, i] for i, h in enumerate(header)}


def need(cols, path, names):
    missing = [n for n in names if n not in cols]
    if missing:
        raise MissingInput("%s lacks column(s) %s" % (path, ", ".join(missing)))


def has_data(a):
    return a is not None and a.size > 0 and np.isfinite(a).any()


def pretty(name):
    """'scenario1' -> 'Scenario 1'."""
    if name.startswith("scenario") and name[len("scenario"):].isdigit():
        return "Scenario " + name[len("scenario"):]
    return name


def wrap180(d):
    return (np.asarray(d) + 180.0) % 360.0 - 180.0


def unwrap_deg(d):
    return np.degrees(np.unwrap(np.radians(d)))


def rms(a):
    a = a[np.isfinite(a)]
    return float(np.sqrt(np.mean(a * a))) if a.size else float("nan")


def sget(d, *keys):
    """Nested dict lookup that returns None instead of raising."""
    for k in keys:
        if not isinstance(d, dict) or k not in d:
            return None
        d = d[k]
    return d


def fnum(x):
    return isinstance(x, (int, float)) and np.isfinite(x)


# ----------------------------------------------------------------------------------------------
# Fig. 7 / 11: trajectory


def latlon_to_en(truth):
    """Affine fit lat/lon -> east/north from the truth track (the local plane is near-linear over a
    few km), used only to place the waypoints of summary.json. None if the fit is not possible."""
    if "lat" not in truth or "lon" not in truth or truth["lat"].size < 3:
        return None
    lat0, lon0 = float(np.mean(truth["lat"])), float(np.mean(truth["lon"]))
    dla, dlo = truth["lat"] - lat0, truth["lon"] - lon0  # centred, for a well-conditioned fit
    A = np.column_stack([dla, dlo, np.ones_like(dla)])
    if not np.isfinite(A).all():
        return None
    ce, *_ = np.linalg.lstsq(A, truth["east"], rcond=None)
    cn, *_ = np.linalg.lstsq(A, truth["north"], rcond=None)

    def f(lat, lon):
        a, b = lat - lat0, lon - lon0
        return ce[0] * a + ce[1] * b + ce[2], cn[0] * a + cn[1] * b + cn[2]
    return f


def zoom_centre(truth):
    """(index of the truth sample at the centre of the zoom, whether it is a turn): the fastest
    heading change if the route turns (> 0.5 deg/s averaged over 10 s), else mid-route."""
    t, h = truth["t"], truth["heading_deg"]
    n = t.size
    if n < 20:
        return n // 2, False
    hu = unwrap_deg(h)
    dt = np.median(np.diff(t))
    win = max(1, int(round(10.0 / dt)))  # rate over ~10 s, robust to heading jitter
    rate = np.abs(hu[win:] - hu[:-win]) / (t[win:] - t[:-win])
    i = int(np.argmax(rate))
    if rate[i] > 0.5:  # deg/s: a real turn, not a drift
        return i + win // 2, True
    return n // 2, False


def inset_side_in(aw, ah):
    """Side of the square zoom inset [in] for an axes of aw x ah inches."""
    return min(0.46 * min(aw, ah), 0.42 * max(aw, ah))


def choose_inset_slot(aw, ah, fx, fy, wt):
    """Axes-fraction rectangle [x, y, w, h] of the square inset that covers the least weight of
    points (fx, fy in axes fractions, weights wt), with room for its tick labels and title.
    Returns (rect, score)."""
    side = inset_side_in(aw, ah)
    w, h = side / aw, side / ah
    lm, bm, tm = 0.55 / aw, 0.32 / ah, 0.25 / ah  # the inset's y labels, x labels, title
    best, best_k = None, None
    for cx in np.linspace(lm + 0.01, 0.99 - w, 11):
        for cy in np.linspace(bm + 0.01, 0.99 - h - tm, 11):
            c = 0.02
            inside = (fx > cx - lm) & (fx < cx + w + c) & (fy > cy - bm) & (fy < cy + h + tm)
            k = float(np.sum(wt[inside]))
            if best_k is None or k < best_k:
                best, best_k = [cx, cy, w, h], k
    return best, best_k


LEGEND_IN = (2.4, 1.15)  # approximate size of the trajectory legend [in]


def legend_corner(aw, ah, fx, fy, wt, slot):
    """The axes corner for the legend: clear of the inset, over the least weight of points.
    Returns (loc, score)."""
    lw, lh = LEGEND_IN[0] / aw, LEGEND_IN[1] / ah
    best, best_k = "upper right", None
    for loc, (lx, ly) in (("upper right", (1 - lw, 1 - lh)), ("upper left", (0.0, 1 - lh)),
                          ("lower right", (1 - lw, 0.0)), ("lower left", (0.0, 0.0))):
        bx, by = (lx, lx + lw), (ly, ly + lh)
        overlap = not (bx[1] < slot[0] or bx[0] > slot[0] + slot[2] or by[1] < slot[1] or by[0] > slot[1] + slot[3])
        k = float(np.sum(wt[(fx > bx[0]) & (fx < bx[1]) & (fy > by[0]) & (fy < by[1])])) + (1e12 if overlap else 0)
        if best_k is None or k < best_k:
            best, best_k = loc, k
    return best, best_k


def label_box(fxw, fyw, label, aw, ah, rx, ry):
    """Where to draw a waypoint label: the side (right/left x above/below the point) that covers
    the fewest route points (rx, ry; axes fractions) and stays inside the axes.
    Returns (right, above, sample points x, sample points y)."""
    lines = label.split("\n")
    wi = 0.058 * max(len(x) for x in lines) + 0.1  # 7 pt text [in]
    hi = 0.14 * len(lines) + 0.08
    best = None
    for right in (True, False):
        for above in (True, False):
            x0 = fxw + (0.1 / aw if right else -(wi + 0.1) / aw)
            y0 = fyw + (0.07 / ah if above else -(hi + 0.07) / ah)
            x1, y1 = x0 + wi / aw, y0 + hi / ah
            k = int(np.count_nonzero((rx > x0) & (rx < x1) & (ry > y0) & (ry < y1)))  # route and earlier labels
            k += 10 ** 6 * (x0 < 0 or x1 > 1 or y0 < 0 or y1 > 1)
            if best is None or k < best[0]:
                best = (k, right, above, x0, y0, x1, y1)
    _, right, above, x0, y0, x1, y1 = best
    gx, gy = np.meshgrid(np.linspace(x0, x1, 8), np.linspace(y0, y1, 3))
    return right, above, gx.ravel(), gy.ravel()


def short_name(nm, width=30):
    """Waypoint name on at most two lines, without the textwrap module."""
    nm = " ".join(str(nm).split())
    if len(nm) <= width:
        return nm
    cut = nm.rfind(" ", 0, width)
    if cut <= 0:
        cut = width
    rest = nm[cut:].strip()
    if len(rest) > width:
        rest = rest[:width - 3] + "..."
    return nm[:cut] + "\n" + rest


def waypoints_en(truth, summ):
    """[(east, north, label)] of summary.json's waypoints, placed with the truth's lat/lon fit."""
    to_en = latlon_to_en(truth)
    wps = summ.get("waypoints") if isinstance(summ.get("waypoints"), list) else []
    res = []
    if to_en is None:
        return res
    for k, wp in enumerate(wps):
        try:
            e, n = to_en(float(wp["lat"]), float(wp["lon"]))
        except (KeyError, TypeError, ValueError):
            continue
        nm = str(wp.get("name", "")).strip() if isinstance(wp, dict) else ""
        res.append((e, n, "WP%d" % (k + 1) + (": " + short_name(nm) if nm else "")))
    return res


def fig_trajectory(name, d, summ, out):
    truth, gps, ukf = d["truth"], d["gps"], d["ukf"]
    te, tn = truth["east"], truth["north"]
    span_e = max(np.ptp(te), 1.0)
    span_n = max(np.ptp(tn), 1.0)
    # wide routes get a wide figure (the inset goes beside/under the route), tall ones a squarer one
    figsize = (11.0, 7.0) if span_n / span_e < 0.55 else (8.5, 7.4)
    fig, ax = plt.subplots(figsize=figsize)
    ax.plot(gps["east"], gps["north"], ".", color=C_RAW, ms=1.6, alpha=0.6, label="GPS raw fixes", zorder=1)
    ax.plot(te, tn, "-", color=C_TRUTH, lw=1.6, label="true trajectory", zorder=2)
    ax.plot(ukf["east"], ukf["north"], "-", color=C_UKF, lw=0.9, label="fused (UKF)", zorder=3)
    ax.plot(te[0], tn[0], "^", color=C_TRUTH, ms=7, mfc="white", zorder=4)
    ax.plot(te[-1], tn[-1], "s", color=C_TRUTH, ms=6, mfc="white", zorder=4)
    ax.set_xlabel("east [m]")
    ax.set_ylabel("north [m]")
    ax.set_title("%s: whole trajectory (seed 0)\n%s" % (pretty(name), summ.get("description", "")))

    # layout: equal aspect; the spare room (on the axis the route does not fill) goes where the
    # zoom inset covers least of the route
    pad = 0.06 * max(span_e, span_n)
    e0, e1, n0, n1 = te.min() - pad, te.max() + pad, tn.min() - pad, tn.max() + pad
    ax.set_xlim(e0, e1)
    ax.set_ylim(n0, n1)
    fig.tight_layout()
    bb = ax.get_position()
    fw, fh = fig.get_size_inches()
    aw, ah = bb.width * fw, bb.height * fh
    scale = max((e1 - e0) / aw, (n1 - n0) / ah)  # metres per inch
    xr, yr = scale * aw, scale * ah
    ex, ey = xr - (e1 - e0), yr - (n1 - n0)
    wps = waypoints_en(truth, summ)
    step = max(1, te.size // 3000)
    px = np.concatenate([te[::step], [w[0] for w in wps]])
    py = np.concatenate([tn[::step], [w[1] for w in wps]])
    best = None
    for fxo in (0.5, 0.0, 1.0):
        for fyo in (0.5, 0.0, 1.0):
            lim = (e0 - fxo * ex, e0 - fxo * ex + xr, n0 - fyo * ey, n0 - fyo * ey + yr)
            fx = (px - lim[0]) / xr
            fy = (py - lim[2]) / yr
            fxs, fys, wts = [fx], [fy], [np.ones(fx.size)]
            sides = []
            for k, (_, _, label) in enumerate(wps):  # keep the waypoint labels clear too
                right, above, bx, by = label_box(fx[fx.size - len(wps) + k], fy[fy.size - len(wps) + k], label,
                                                 aw, ah, np.concatenate(fxs), np.concatenate(fys))
                sides.append((right, above))
                fxs.append(bx)
                fys.append(by)
                wts.append(np.full(bx.size, 20.0))
            fxa, fya, wta = np.concatenate(fxs), np.concatenate(fys), np.concatenate(wts)
            slot, s_in = choose_inset_slot(aw, ah, fxa, fya, wta)
            loc, s_leg = legend_corner(aw, ah, fxa, fya, wta, slot)
            score = s_in + s_leg
            if best is None or score < best[0] - 1e-9:
                best = (score, lim, slot, loc, sides)
    _, lim, slot, loc, sides = best
    ax.set_xlim(lim[0], lim[1])
    ax.set_ylim(lim[2], lim[3])
    ax.set_aspect("equal", adjustable="datalim")

    for (e, n, label), (right, above) in zip(wps, sides):
        ax.plot(e, n, "o", color="0.35", ms=3, zorder=4)
        ax.annotate(label, (e, n), xytext=(7 if right else -7, 5 if above else -5), textcoords="offset points",
                    ha="left" if right else "right", va="bottom" if above else "top", fontsize=7, color="0.25",
                    zorder=5, bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.7))

    # zoomed inset (~40 m window)
    ic, at_turn = zoom_centre(truth)
    ce, cn = te[ic], tn[ic]
    h = INSET_M / 2.0
    axins = ax.inset_axes(slot)
    for series, kw in (
        (gps, dict(ls="none", marker="o", color=C_RAW, ms=3.5, alpha=0.8, zorder=1)),
        (truth, dict(ls="-", color=C_TRUTH, lw=2.0, zorder=2)),
        (ukf, dict(ls="-", color=C_UKF, lw=1.4, zorder=3)),
    ):
        # only what lies near the window (keeps the inset cheap and the clipping clean)
        m = (np.abs(series["east"] - ce) < 3 * h) & (np.abs(series["north"] - cn) < 3 * h)
        axins.plot(series["east"][m], series["north"][m], **kw)
    axins.set_xlim(ce - h, ce + h)
    axins.set_ylim(cn - h, cn + h)
    axins.set_aspect("equal", adjustable="box")
    axins.tick_params(labelsize=6.5)
    axins.set_title("zoom %.0f m x %.0f m %s (t = %.0f s)" % (INSET_M, INSET_M, "at a turn" if at_turn else "mid-route",
                                                            truth["t"][ic]), fontsize=7.5)
    axins.grid(True, alpha=0.3)
    ax.indicate_inset_zoom(axins, edgecolor="0.3", lw=0.8)

    pe = rms(ukf["pos_err"]) if "pos_err" in ukf else float("nan")
    ge = rms(gps["pos_err"]) if "pos_err" in gps else float("nan")
    handles, labels = ax.get_legend_handles_labels()
    labels = [lb + (" (RMSE %.2f m)" % ge if lb.startswith("GPS") and np.isfinite(ge) else "")
              + (" (RMSE %.2f m)" % pe if lb.startswith("fused") and np.isfinite(pe) else "") for lb in labels]
    handles += [Line2D([], [], ls="none", marker="^", color=C_TRUTH, mfc="white"),
                Line2D([], [], ls="none", marker="s", color=C_TRUTH, mfc="white")]
    labels += ["start", "end"]
    leg = ax.legend(handles, labels, loc=loc, framealpha=0.9)
    for lh in getattr(leg, "legend_handles", None) or getattr(leg, "legendHandles", []):
        if getattr(lh, "get_marker", lambda: None)() == ".":
            lh.set_markersize(6)
    fig.savefig(os.path.join(out, "fig_trajectory.png"), dpi=DPI)
    plt.close(fig)


# ----------------------------------------------------------------------------------------------
# Fig. 8 / 12: heading


def shade_dead_reckoning(ax, ukf, label):
    if "dead_reckoning" not in ukf or ukf["t"].size < 2:
        return
    dr = np.nan_to_num(ukf["dead_reckoning"]) > 0.5
    if not dr.any():
        return
    t = ukf["t"]
    edges = np.flatnonzero(np.diff(np.concatenate([[0], dr.astype(np.int8), [0]])))
    for k, (a, b) in enumerate(zip(edges[::2], edges[1::2])):
        ax.axvspan(t[a], t[min(b, t.size - 1)], color="0.6", alpha=0.25, lw=0,
                   label=label if k == 0 else None, zorder=0)


def fig_heading(name, d, summ, out):
    truth, comp, ukf = d["truth"], d["compass"], d["ukf"]
    tt = truth["t"]
    true_u = unwrap_deg(truth["heading_deg"])
    # Put every heading on the truth's unwrapped branch, so a 0/360 crossing draws no vertical jump
    # and the three curves never sit 360 deg apart.
    comp_u = np.interp(comp["t"], tt, true_u)
    comp_u = comp_u + wrap180(comp["heading_deg"] - comp_u)
    ukf_ref = np.interp(ukf["t"], tt, true_u)
    ukf_u = ukf_ref + wrap180(ukf["heading_deg"] - ukf_ref)
    comp_err = comp["hdg_err_deg"] if "hdg_err_deg" in comp else wrap180(comp["heading_deg"] - np.interp(comp["t"], tt, true_u))
    ukf_err = ukf["hdg_err_deg"] if "hdg_err_deg" in ukf else wrap180(ukf_u - ukf_ref)

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9.0, 6.6), sharex=True, gridspec_kw=dict(height_ratios=[1.25, 1.0]))
    a1.plot(comp["t"], comp_u, "-", color=C_RAW, lw=0.5, alpha=0.8, label="compass (raw)")
    a1.plot(tt, true_u, "-", color=C_TRUTH, lw=1.6, label="true heading")
    a1.plot(ukf["t"], ukf_u, "-", color=C_UKF, lw=0.9, label="fused (UKF)")
    a1.set_ylabel("heading [deg]")
    # keep the axis readable: labels modulo 360 if the unwrapped range leaves [0, 360)
    lo, hi = np.nanmin(true_u), np.nanmax(true_u)
    if lo < 0 or hi >= 360:
        a1.yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: "%g" % (v % 360)))
        a1.set_ylabel("heading [deg, mod 360]")
    if hi - lo < 10:  # a straight leg: keep some room so the noise band is visible but not exaggerated
        mid = 0.5 * (lo + hi)
        a1.set_ylim(mid - 8, mid + 8)
    lo1, hi1 = a1.get_ylim()
    a1.set_ylim(lo1, hi1 + 0.18 * (hi1 - lo1))  # headroom for the legend
    a1.legend(loc="upper right", ncol=3, framealpha=0.9)
    a1.set_title("%s: compass headings and fused headings (seed 0)" % pretty(name))

    # error panel: the compass's ~1.5 deg noise against the fused error
    a2.plot(comp["t"], comp_err, "-", color=C_RAW, lw=0.4, alpha=0.55,
            label="compass error (RMSE %.2f deg)" % rms(comp_err), zorder=1)
    if "std_heading_deg" in ukf and has_data(ukf["std_heading_deg"]):
        s2 = 2.0 * ukf["std_heading_deg"]
        a2.fill_between(ukf["t"], -s2, s2, color="palegreen", alpha=0.55, lw=0,
                        label="fused ±2σ (filter's own)", zorder=2)
    a2.plot(ukf["t"], ukf_err, "-", color=C_UKF, lw=0.9, label="fused error (RMSE %.2f deg)" % rms(ukf_err), zorder=3)
    a2.axhline(0.0, color=C_TRUTH, lw=0.8, zorder=4)
    shade_dead_reckoning(a2, ukf, "GPS outage (dead reckoning)")
    # robust limits: injected compass jumps (tens of degrees) must not flatten the noise
    fin = np.abs(comp_err[np.isfinite(comp_err)])
    p997 = np.percentile(fin, 99.7) if fin.size else 5.0
    lim = max(1.0, 1.05 * fin.max() if fin.size and fin.max() < 2.5 * p997 else 1.2 * p997)
    a2.set_ylim(-lim, 1.45 * lim)  # headroom for the legend
    if fin.size and fin.max() > lim:
        a2.text(0.995, 0.02, "compass errors beyond ±%.1f deg clipped (max %.0f deg)" % (lim, fin.max()),
                transform=a2.transAxes, ha="right", va="bottom", fontsize=7, color="0.3")
    a2.set_ylabel("heading error [deg]")
    a2.set_xlabel("time [s]")
    a2.legend(loc="upper right", ncol=3, framealpha=0.9)
    a2.set_xlim(tt[0], tt[-1])
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig_heading.png"), dpi=DPI)
    plt.close(fig)


# ----------------------------------------------------------------------------------------------
# Fig. 9 / 13: RMSE over time


def fig_rmse(name, d, summ, out):
    r = d["rmse"]
    path = d["rmse_path"]
    need(r, path, ["t", "raw_pos", "ukf_pos", "raw_hdg", "ukf_hdg"])
    t = r["t"]
    seeds = summ.get("seeds")

    def mean_of(kind, q):
        if kind == "raw":
            return summ.get("%s_rmse_raw" % q)
        if kind == "ukf":
            v = summ.get("%s_rmse_fused" % q)
            return v if v is not None else sget(summ, "ukf", "%s_rmse" % q, "mean")
        return sget(summ, {"ekf": "ekf", "paper": "paper_model_ukf"}[kind], "%s_rmse" % q, "mean")

    series = [
        ("raw", None, dict(color=C_RAW, lw=0.9, zorder=2)),
        ("ukf", "fused UKF", dict(color=C_UKF, lw=1.6, zorder=3)),
        ("ekf", "EKF (same model)", dict(color=C_EKF, lw=0.9, ls=(0, (4, 3)), zorder=5)),
        ("paper", "paper's 5-state UKF", dict(color=C_PAPER, lw=0.9, ls=(0, (1.5, 1.5)), zorder=4)),
    ]
    fig, axes = plt.subplots(2, 1, figsize=(9.0, 6.6), sharex=True)
    for ax, q, col, unit in ((axes[0], "pos", "pos", "m"), (axes[1], "hdg", "hdg", "deg")):
        top = 0.0
        for kind, label, kw in series:
            y = r.get("%s_%s" % (kind, col))
            if not has_data(y):
                continue
            m = mean_of(kind, q)
            if label is None:
                label = "raw GPS" if q == "pos" else "raw compass"
            if kind == "ekf" and has_data(r.get("ukf_%s" % col)):
                u = r["ukf_%s" % col]
                if np.nanmax(np.abs(y - u)) < 0.02 * max(np.nanmean(u), 1e-9):
                    label += ", on top of UKF"
            lab = label + (" (mean %s %s)" % ("%.2f" % m if q == "pos" else "%.3f" % m, unit) if fnum(m) else "")
            ax.plot(t, y, label=lab, **kw)
            fy = y[np.isfinite(y)]
            top = max(top, np.percentile(fy, 99.5) if fy.size else 0.0)
        ax.set_ylim(0, 1.3 * top if top > 0 else 1.0)
        shade_dead_reckoning(ax, d["ukf"], "GPS outage (seed 0 dead-reckoning)")
        ax.set_ylabel("%s RMSE [%s]" % ("position" if q == "pos" else "heading", unit))
        ax.legend(loc="upper right", ncol=2, framealpha=0.9)
    axes[1].set_xlabel("time [s]")
    axes[1].set_xlim(t[0], t[-1] if t.size > 1 else t[0] + 1)

    def f(x, fmt):
        return fmt % x if fnum(x) else "?"
    title = "%s: RMSE across %s seeds (1 s bins)" % (pretty(name), seeds if seeds is not None else "?")
    title += "\nposition raw %s m -> fused %s m,  heading raw %s deg -> fused %s deg" % (
        f(summ.get("pos_rmse_raw"), "%.2f"), f(summ.get("pos_rmse_fused"), "%.2f"),
        f(summ.get("hdg_rmse_raw"), "%.2f"), f(summ.get("hdg_rmse_fused"), "%.2f"))
    axes[0].set_title(title)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig_rmse.png"), dpi=DPI)
    plt.close(fig)


# ----------------------------------------------------------------------------------------------
# summary bars


def fig_summary(summary, names, out):
    kinds = [
        ("raw sensor (GPS / compass)", C_RAW,
         lambda s, q: (s.get("%s_rmse_raw" % q), s.get("%s_rmse_raw_std" % q))),
        ("fused UKF", C_UKF,
         lambda s, q: (s.get("%s_rmse_fused" % q), s.get("%s_rmse_fused_std" % q))),
        ("EKF (same model)", C_EKF,
         lambda s, q: (sget(s, "ekf", "%s_rmse" % q, "mean"), sget(s, "ekf", "%s_rmse" % q, "std"))),
        ("paper's 5-state UKF", C_PAPER,
         lambda s, q: (sget(s, "paper_model_ukf", "%s_rmse" % q, "mean"),
                       sget(s, "paper_model_ukf", "%s_rmse" % q, "std"))),
    ]
    # drop a model no scenario has
    kinds = [k for k in kinds if any(fnum(k[2](summary[n], "pos")[0]) or fnum(k[2](summary[n], "hdg")[0]) for n in names)]
    seeds = sorted({summary[n].get("seeds") for n in names if summary[n].get("seeds") is not None})
    fig, axes = plt.subplots(1, 2, figsize=(9.0, 4.3))
    w = 0.8 / max(1, len(kinds))
    x = np.arange(len(names))
    for ax, q, unit, lab in ((axes[0], "pos", "m", "position"), (axes[1], "hdg", "deg", "heading")):
        top = 0.0
        for j, (label, color, get) in enumerate(kinds):
            vals, errs = [], []
            for n in names:
                m, s = get(summary[n], q)
                vals.append(m if fnum(m) else np.nan)
                errs.append(s if fnum(s) else 0.0)
            vals, errs = np.array(vals, float), np.array(errs, float)
            xs = x + (j - (len(kinds) - 1) / 2.0) * w
            ok = np.isfinite(vals)
            ax.bar(xs[ok], vals[ok], w * 0.92, yerr=errs[ok], color=color, capsize=2.5,
                   error_kw=dict(lw=0.8), label=label, zorder=2)
            for xi, v, e in zip(xs[ok], vals[ok], errs[ok]):
                ax.text(xi, v + e + 0.015 * max(1e-9, np.nanmax(vals)), ("%.2f" if q == "pos" else "%.3f") % v,
                        ha="center", va="bottom", fontsize=6.5)
            if ok.any():
                top = max(top, np.nanmax(vals + errs))
        ax.set_xticks(x)
        ax.set_xticklabels([pretty(n) for n in names])
        ax.set_ylabel("mean %s RMSE [%s]" % (lab, unit))
        ax.set_ylim(0, 1.15 * top if top > 0 else 1.0)
        ax.grid(True, axis="y", alpha=0.3)
        ax.grid(False, axis="x")
        ax.set_title("%s" % lab.capitalize())
    h, lb = axes[0].get_legend_handles_labels()
    fig.legend(h, lb, loc="lower center", ncol=len(kinds), frameon=False)
    fig.suptitle("Raw sensors vs fusion: mean RMSE over %s seeds (error bars: std across seeds)"
                 % ("/".join(str(s) for s in seeds) if seeds else "?"), fontsize=10)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    fig.savefig(os.path.join(out, "fig_summary.png"), dpi=DPI)
    plt.close(fig)


# ----------------------------------------------------------------------------------------------


def load_scenario(root, name):
    sd = os.path.join(root, name)
    if not os.path.isdir(sd):
        raise MissingInput("scenario folder missing: %s" % sd)
    p = lambda f: os.path.join(sd, f)  # noqa: E731
    d = {
        "truth": read_csv(p("truth.csv")),
        "gps": read_csv(p("raw_gps.csv")),
        "compass": read_csv(p("raw_compass.csv")),
        "ukf": read_csv(p("fused_ukf.csv")),
        "rmse": read_csv(p("rmse_over_time.csv")),
        "rmse_path": p("rmse_over_time.csv"),
    }
    need(d["truth"], p("truth.csv"), ["t", "east", "north", "heading_deg"])
    need(d["gps"], p("raw_gps.csv"), ["t", "east", "north"])
    need(d["compass"], p("raw_compass.csv"), ["t", "heading_deg"])
    need(d["ukf"], p("fused_ukf.csv"), ["t", "east", "north", "heading_deg"])
    for k in ("truth", "compass", "ukf"):
        if d[k]["t"].size < 2:
            raise MissingInput("%s/%s: fewer than two rows" % (sd, k))
    return d


# ----------------------------------------------------------------------------------------------
# at sea: one seed's errors over time

def fig_at_sea(root, sea):
    """RESULTS_DIR/at_sea/fig_at_sea_seed0.png: per scenario, seed 0's raw GPS error, the norm of
    its Gauss-Markov part (the floor is its RMS) and the fused error, over time."""
    names = sorted(k for k, v in sea.items() if isinstance(v, dict))
    d = os.path.join(root, "at_sea")
    data = []
    for n in names:
        fp, gp = os.path.join(d, "%s_seed0_fused.csv" % n), os.path.join(d, "%s_seed0_gps.csv" % n)
        fu, gp_ = read_csv(fp), read_csv(gp)
        need(fu, fp, ["t", "pos_err"])
        need(gp_, gp, ["t", "raw_err", "gm_err"])
        data.append((n, fu, gp_))
    if not data:
        return None
    fig, axes = plt.subplots(len(data), 1, figsize=(9.0, 3.3 * len(data)), squeeze=False)
    for ax, (n, fu, g) in zip(axes[:, 0], data):
        ax.plot(g["t"], g["raw_err"], ".", color=C_RAW, ms=1.5, alpha=0.5,
                label="raw GPS (RMS %.2f m)" % rms(g["raw_err"]))
        ax.plot(g["t"], g["gm_err"], "-", color="0.4", lw=1.0,
                label="its Gauss-Markov part (RMS = floor %.2f m)" % rms(g["gm_err"]))
        ax.plot(fu["t"], fu["pos_err"], "-", color=C_UKF, lw=1.1,
                label="fused (RMS %.2f m)" % rms(fu["pos_err"]))
        ax.set_ylabel("position error [m]")
        top = np.percentile(g["raw_err"][np.isfinite(g["raw_err"])], 99.5) if has_data(g["raw_err"]) else 1.0
        ax.set_ylim(0, 1.2 * top)
        ax.set_xlim(0, max(fu["t"][-1], g["t"][-1]))
        ax.set_title("At sea, %s, seed 0 (all effects, %s)" % (pretty(n), sea.get("engine", "?")))
        ax.legend(loc="upper right", ncol=3, framealpha=0.9)
    axes[-1, 0].set_xlabel("time [s]")
    fig.tight_layout()
    out = os.path.join(d, "fig_at_sea_seed0.png")
    fig.savefig(out, dpi=DPI)
    plt.close(fig)
    return out


def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        sys.stderr.write("usage: %s RESULTS_DIR\n" % os.path.basename(argv[0]))
        return 2
    root = argv[1]
    sp = os.path.join(root, "summary.json")
    if not os.path.isfile(sp):
        raise MissingInput("required file missing: %s" % sp)
    with open(sp) as f:
        summary = json.load(f)
    names = sorted(k for k, v in summary.items() if isinstance(v, dict) and k != "at_sea")  # at_sea: the at-sea table
    if not names:
        raise MissingInput("%s lists no scenario" % sp)
    data = {n: load_scenario(root, n) for n in names}  # check every input before drawing anything
    for n in names:
        out = os.path.join(root, n)
        fig_trajectory(n, data[n], summary[n], out)
        fig_heading(n, data[n], summary[n], out)
        fig_rmse(n, data[n], summary[n], out)
        print("plot_results: wrote %s/fig_trajectory.png, fig_heading.png, fig_rmse.png" % out)
    fig_summary(summary, names, root)
    print("plot_results: wrote %s" % os.path.join(root, "fig_summary.png"))
    sea = summary.get("at_sea")
    if isinstance(sea, dict) and sea.get("seed0_tracks"):
        out = fig_at_sea(root, sea)
        if out:
            print("plot_results: wrote %s" % out)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv))
    except MissingInput as e:
        sys.stderr.write("plot_results: %s\n" % e)
        sys.exit(1)
    except (OSError, ValueError, json.JSONDecodeError) as e:
        sys.stderr.write("plot_results: cannot read the results: %s\n" % e)
        sys.exit(1)
