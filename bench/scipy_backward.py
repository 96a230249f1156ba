#!/usr/bin/env python3
"""SciPy baseline for the backward minimax integration of the standard model.

The same state + costate system as dogfight-core's `MinimaxSystem<Standard>` (Eqs 3-14..3-19,
4-45..4-50 corrected, optimal controls 4-24..4-41 with the terminal limit 4-98..4-101),
integrated with plain `scipy.integrate.solve_ivp(method="DOP853")` at rtol 1e-10, atol 1e-12,
10 s backward from a thesis run. Prints the start state (for a cross-check against
`dogfight backward --json`) and the median wall time per trajectory.

    python3 bench/scipy_backward.py [--run 1..4] [--repeat 20]
    python3 bench/scipy_backward.py --sweep FILE.csv [--rows 50]

With --sweep, the first ROWS completed rows of a `dogfight sweep backward` CSV are integrated
instead (each for its own duration): the per-trajectory baseline of the sweep benchmark, and
a cross-check of the sweep's start states.
"""
import csv
import argparse
import json
import math
import statistics
import time

import numpy as np
from scipy.integrate import solve_ivp

KT, KD, K0, KI, CLMAX, G, R = 13.416, 0.0002, 0.04, 0.2, 0.75, 32.174, 5000.0
RUNS = [
    [1200.0, 0.001, 0.001, 0.001, 1100.0, -0.001, -0.001],
    [1200.0, 0.001, 0.001, 0.001, 1100.0, 0.1, 0.1],
    [1200.0, 0.1, 0.1, 0.1, 1100.0, -0.1, -0.1],
    [900.0, 0.1, 0.1, 0.1, 700.0, -0.1, -0.1],
]


def control(sign, x, lam):
    """Optimal (C_L, mu); sign +1 pursuer (min H), -1 evader (max H)."""
    v, cg = x[3], math.cos(x[4])
    lv, a, b = lam[3], lam[4], lam[5] / cg
    rho = math.hypot(a, b)
    if rho == 0.0 and lv == 0.0:
        return 0.0, 0.0
    c = min(rho / (2.0 * abs(lv) * KI * v), CLMAX) if sign * lv < 0.0 else CLMAX
    if rho == 0.0:
        return c, 0.0
    d0, d1 = -sign * a / rho, -sign * b / rho
    if d0 >= 0.0:
        return c, math.atan2(d1, d0)
    return -c, math.atan2(-d1, -d0)


def dynamics(x, cl, mu):
    v, gm, ch = x[3], x[4], x[5]
    sg, cg, sc, cc, sm, cm = math.sin(gm), math.cos(gm), math.sin(ch), math.cos(ch), math.sin(mu), math.cos(mu)
    lift = KD * v * cl
    return [v * cg * cc, v * cg * sc, v * sg,
            KT - KD * (K0 + KI * cl * cl) * v * v - G * sg,
            lift * cm - G * cg / v, lift * sm / cg]


def costate_rate(x, l, cl, mu):
    v, gm, ch = x[3], x[4], x[5]
    sg, cg, sc, cc, sm, cm = math.sin(gm), math.cos(gm), math.sin(ch), math.cos(ch), math.sin(mu), math.cos(mu)
    lx, ly, lz, lv, lg, lc = l
    cd = K0 + KI * cl * cl
    dv = -(lx * cg * cc + ly * cg * sc + lz * sg - 2.0 * lv * KD * cd * v
           + lg * (KD * cl * cm + G * cg / (v * v)) + lc * KD * cl * sm / cg)
    dg = (lx * v * sg * cc + ly * v * sg * sc - lz * v * cg + lv * G * cg
          - lg * G * sg / v - lc * KD * v * cl * sm * sg / (cg * cg))
    dc = lx * v * cg * sc - ly * v * cg * cc
    return [0.0, 0.0, 0.0, dv, dg, dc]


def control_limit(sign, x, lam):
    if lam[3] == 0.0 and lam[4] == 0.0 and lam[5] == 0.0:
        rate = costate_rate(x, lam, 0.0, 0.0)
        lam = [lam[0], lam[1], lam[2], -rate[3], -rate[4], -rate[5]]
    return control(sign, x, lam)


def rhs(_t, y):
    xp, lp, xe, le = y[0:6], y[6:12], y[12:18], y[18:24]
    clp, mup = control_limit(1.0, xp, lp)
    cle, mue = control_limit(-1.0, xe, le)
    return (dynamics(xp, clp, mup) + costate_rate(xp, lp, clp, mup)
            + dynamics(xe, cle, mue) + costate_rate(xe, le, cle, mue))


def terminal(s):
    s1, s2, s3, s4, s5, s6, s7 = s
    xp = [0.0, 0.0, 0.0, s1, s2, 0.0]
    xe = [R * math.cos(s3) * math.cos(s4), R * math.cos(s3) * math.sin(s4), R * math.sin(s3), s5, s6, s7]
    vel = lambda x: [x[3] * math.cos(x[4]) * math.cos(x[5]), x[3] * math.cos(x[4]) * math.sin(x[5]), x[3] * math.sin(x[4])]
    r = [xe[i] - xp[i] for i in range(3)]
    dv = [a - b for a, b in zip(vel(xe), vel(xp))]
    two_nu = -1.0 / sum(a * b for a, b in zip(r, dv))
    lp = [-two_nu * r[i] for i in range(3)] + [0.0, 0.0, 0.0]
    le = [two_nu * r[i] for i in range(3)] + [0.0, 0.0, 0.0]
    return np.array(xp + lp + xe + le)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--run", type=int, default=1)
    ap.add_argument("--repeat", type=int, default=20)
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--sweep", help="a `dogfight sweep backward` CSV")
    ap.add_argument("--rows", type=int, default=50)
    a = ap.parse_args()
    if a.sweep:
        return sweep(a.sweep, a.rows)
    y0 = terminal(RUNS[a.run - 1])
    times = []
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        sol = solve_ivp(rhs, (0.0, -a.duration), y0, method="DOP853", rtol=1e-10, atol=1e-12)
        times.append(time.perf_counter() - t0)
    y = sol.y[:, -1]
    print(json.dumps({
        "run": a.run, "status": sol.status, "nfev": int(sol.nfev), "steps": int(sol.t.size - 1),
        "median_s": statistics.median(times), "min_s": min(times), "repeat": a.repeat,
        "pursuer_start": list(y[0:6]), "evader_start": list(y[12:18]),
    }, indent=1))


def sweep(path, rows):
    picked = [r for r in csv.DictReader(open(path)) if r["stop"] == "completed"][:rows]
    times, worst = [], 0.0
    for r in picked:
        s = [float(r[f"s{k}"]) for k in range(1, 8)]
        t0 = time.perf_counter()
        sol = solve_ivp(rhs, (0.0, -float(r["duration"])), terminal(s), method="DOP853",
                        rtol=1e-10, atol=1e-12)
        times.append(time.perf_counter() - t0)
        y = sol.y[:, -1]
        ours = [float(r[f"{p}_{c}"]) for p in "pe" for c in ("x", "y", "z", "v", "gamma", "chi")]
        theirs = list(y[0:6]) + list(y[12:18])
        for a_, b_ in zip(ours, theirs):
            worst = max(worst, abs(a_ - b_) / max(1.0, abs(a_)))
    print(json.dumps({
        "sweep": path, "rows": len(picked), "median_s": statistics.median(times),
        "mean_s": statistics.fmean(times),
        "max_relative_start_difference": worst,
    }, indent=1))


if __name__ == "__main__":
    main()
