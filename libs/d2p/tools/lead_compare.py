#!/usr/bin/python3
"""Sync error and corner overshoot of square flights, one run per setpoint-lead mode, side by side.

Each argument is LABEL=DIR, DIR holding `vdt export --csv` of a scenario's recording. For each run, over the
engaged window (LinkStatus ENGAGED):
  - position sync error |aircraft(t) - twin(t)| (twin interpolated to the aircraft's stamps): RMS and max;
  - the velocity lag of the aircraft behind the twin (best alignment, 0..1.5 s in 10 ms steps);
  - per corner of the square: how far the aircraft ran on past the twin along the leg it was leaving
    (max of aircraft . d_old minus max of twin . d_old, within 6 s of the twin turning). Legs are found from
    the twin's horizontal velocity (above 2 m/s, along a NED axis).
Prints a Markdown table.

    vdt export --csv DIR/csv RUN/recording/*.mcap --force   (per run)
    libs/d2p/tools/lead_compare.py off=DIR1/csv adaptive=DIR2/csv
"""
import csv
import sys

import numpy as np


def load(path, cols):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return rows, {c: np.array([float(r[c]) for r in rows]) for c in cols}


def engaged_windows(csv_dir):
    rows, _ = load(f"{csv_dir}/vdt_d2p_link_status.csv", [])
    windows, start = [], None
    for r in rows:
        t = int(r["stamp_ns"])
        if r["engagement"] == "ENGAGEMENT_ENGAGED" and start is None:
            start = t
        elif r["engagement"] != "ENGAGEMENT_ENGAGED" and start is not None:
            windows.append((start, t))
            start = None
    if start is not None:
        windows.append((start, int(rows[-1]["stamp_ns"])))
    return windows


def states(csv_dir, topic):
    cols = ["stamp_ns"] + [f"{k}_ned_m{'' if k == 'position' else 'ps'}.{a}" for k in ("position", "velocity")
                           for a in "xyz"]
    cols = ["stamp_ns", "position_ned_m.x", "position_ned_m.y", "position_ned_m.z",
            "velocity_ned_mps.x", "velocity_ned_mps.y", "velocity_ned_mps.z"]
    _, c = load(f"{csv_dir}/{topic}.csv", cols)
    order = np.argsort(c["stamp_ns"])
    t = (c["stamp_ns"][order] - 0) * 1e-9
    p = np.stack([c[f"position_ned_m.{a}"][order] for a in "xyz"], axis=1)
    v = np.stack([c[f"velocity_ned_mps.{a}"][order] for a in "xyz"], axis=1)
    return t, p, v


def interp(t_src, x_src, t):
    return np.stack([np.interp(t, t_src, x_src[:, i]) for i in range(x_src.shape[1])], axis=1)


def corners(t, v):
    """(time, old direction) at each change of leg of the twin."""
    legs = []
    for ti, vi in zip(t, v):
        h = vi[:2]
        if np.linalg.norm(h) < 2.0:
            continue
        axis = int(np.argmax(np.abs(h)))
        d = np.zeros(3)
        d[axis] = np.sign(h[axis])
        if not legs or not np.array_equal(legs[-1][1], d):
            legs.append((ti, d))
    return [(legs[i + 1][0], legs[i][1]) for i in range(len(legs) - 1)]


def analyse(csv_dir):
    windows = [(a * 1e-9, b * 1e-9) for a, b in engaged_windows(csv_dir)]
    tt, tp, tv = states(csv_dir, "vdt_twin_vehicle_state")
    at, ap, av = states(csv_dir, "vdt_physical_vehicle_state")
    inside = np.zeros(len(at), dtype=bool)
    for a, b in windows:
        inside |= (at >= a) & (at <= b)
    at, ap, av = at[inside], ap[inside], av[inside]
    err = np.linalg.norm(ap - interp(tt, tp, at), axis=1)
    best = (None, np.inf)
    for lag_ms in range(0, 1501, 10):
        lag = lag_ms * 1e-3
        ok = at - lag >= tt[0]
        if ok.sum() < len(at) // 2:
            break
        e = np.sqrt(np.mean(np.sum((av[ok] - interp(tt, tv, at[ok] - lag)) ** 2, axis=1)))
        if e < best[1]:
            best = (lag, e)
    over = []
    for tc, d in corners(tt, tv):
        if not any(a <= tc <= b for a, b in windows):
            continue
        w_t = (tt >= tc - 6) & (tt <= tc + 6)
        w_a = (at >= tc - 6) & (at <= tc + 6)
        if w_a.sum() < 10:
            continue
        over.append(np.max(ap[w_a] @ d) - np.max(tp[w_t] @ d))
    return {
        "rms": float(np.sqrt(np.mean(err ** 2))),
        "max": float(err.max()),
        "lag": best[0],
        "corners": over,
        "samples": int(len(at)),
    }


def main(argv):
    if len(argv) < 2 or any("=" not in a for a in argv[1:]):
        sys.exit(__doc__)
    print("| lead | samples | position sync RMS (m) | max (m) | aircraft lag behind the twin (s) | corner overshoot per corner (m) | mean (m) |")
    print("|---|---|---|---|---|---|---|")
    for arg in argv[1:]:
        label, d = arg.split("=", 1)
        r = analyse(d)
        corners_text = ", ".join(f"{x:.2f}" for x in r["corners"]) or "-"
        mean = f"{np.mean(r['corners']):.2f}" if r["corners"] else "-"
        print(f"| {label} | {r['samples']} | {r['rms']:.3f} | {r['max']:.3f} | {r['lag']:.2f} | {corners_text} | {mean} |")


if __name__ == "__main__":
    main(sys.argv)
