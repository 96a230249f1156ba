#!/usr/bin/env python3
"""NumPy/SciPy baseline for one forward engagement, pseudo-optimal law against itself.

The same loop as dogfight-core's `solve::engage::simulate` with `strategy::pseudo::Pseudo`
(variant `pseudo`) for both players on the standard model (Eqs 3-14..3-19):

* the start state is reached by 10 s of backward minimax integration from a thesis run's
  terminal parameters (bench/scipy_backward.py, not timed);
* at every update (dt = 0.01 s) both players solve the vectogram quartic (6-95) with
  F = k_D V^2 C_Lmax (Eq. 7-6) using `numpy.roots`, take the smallest positive root with
  R + D tau^2/2 > 0, the direction l = (r + v tau)/|r + v tau| (line of sight r/|r| when there
  is no valid root), and fly the lift along the part of l normal to V with
  C_L = C_Lmax |l x V^| (Eqs 7-1..7-9);
* the controls are held over [t, t + dt] and both aircraft are integrated with
  `scipy.integrate.solve_ivp(method="DOP853")` at rtol 1e-10, atol 1e-12, with a terminal
  capture event |r_E - r_P|^2 / R^2 - 1 (falling); max_time 60 s.

Prints the capture time and the median wall time per engagement (for comparison with
`cargo run --release -p dogfight-core --example chapter7`, "run 1 pseudo ... capture 9.956").

    python3 bench/numpy_engage.py [--run 1..4] [--repeat 5] [--dt 0.01]
"""
import argparse
import json
import math
import os
import statistics
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scipy_backward as sb  # noqa: E402  (constants, terminal(), rhs(), dynamics())

KD, CLMAX, R = sb.KD, sb.CLMAX, sb.R
MAX_SPEED, MIN_SPEED, MAX_ABS_GAMMA = 3000.0, 10.0, math.radians(89.9)  # solve::limits


def velocity(x):
    v, gm, ch = x[3], x[4], x[5]
    return [v * math.cos(gm) * math.cos(ch), v * math.cos(gm) * math.sin(ch), v * math.sin(gm)]


def relative(xp, xe):
    """r = r_E - r_P and v = v_E - v_P (Eqs 6-73, 6-74)."""
    vp, ve = velocity(xp), velocity(xe)
    return [xe[i] - xp[i] for i in range(3)], [ve[i] - vp[i] for i in range(3)]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def unit(a):
    n = math.sqrt(dot(a, a))
    return [a[0] / n, a[1] / n, a[2] / n] if n > 0.0 and math.isfinite(n) else None


def time_to_go(r, v, d):
    """Smallest positive real root tau of the quartic (6-95) with R + D tau^2/2 > 0, or None.

    (D^2/4) tau^4 + (D R - v.v) tau^2 - 2 (r.v) tau + (R^2 - r.r) = 0 (descending for np.roots).
    """
    roots = np.roots([0.25 * d * d, 0.0, d * R - dot(v, v), -2.0 * dot(r, v), R * R - dot(r, r)])
    real = sorted(z.real for z in roots if abs(z.imag) <= 1e-9 * max(1.0, abs(z.real)))
    for tau in real:
        if tau > 0.0 and R + 0.5 * d * tau * tau > 0.0:
            return tau
    return None


def lift_from_direction(c, d0, d1):
    """Signed C_L and mu in [-pi/2, pi/2] of a unit lift direction (Eqs 4-17, 4-18)."""
    if d0 >= 0.0:
        return c, math.atan2(d1, d0)
    return -c, math.atan2(-d1, -d0)


def pseudo(me, xp, xe):
    """The `pseudo` law's (C_L, mu) for player `me` (0 pursuer, 1 evader)."""
    r, v = relative(xp, xe)
    d = KD * xp[3] ** 2 * CLMAX - KD * xe[3] ** 2 * CLMAX  # D = F_P - F_E, F = k_D V^2 C_Lmax
    tau = time_to_go(r, v, d)
    l = unit([r[i] + v[i] * tau for i in range(3)]) if tau is not None else None
    if l is None:
        l = unit(r) or [1.0, 0.0, 0.0]  # fallback: line of sight
    x = xp if me == 0 else xe
    sg, cg, sc, cc = math.sin(x[4]), math.cos(x[4]), math.sin(x[5]), math.cos(x[5])
    a = l[0] * (-sg * cc) + l[1] * (-sg * sc) + l[2] * cg  # component along n_up
    b = l[0] * (-sc) + l[1] * cc  # component along n_side
    n = math.hypot(a, b)  # |l x V^|
    if n == 0.0:
        return CLMAX * n, 0.0
    cl, mu = lift_from_direction(1.0, a / n, b / n)
    return cl * CLMAX * n, mu


def capture(_t, y):
    r = [y[6] - y[0], y[7] - y[1], y[8] - y[2]]
    return dot(r, r) / (R * R) - 1.0


capture.terminal = True
capture.direction = -1


def in_domain(x):
    return MIN_SPEED < x[3] < MAX_SPEED and abs(x[4]) < MAX_ABS_GAMMA


def escaped(xp, xe, time_left):
    """engage.rs `escaped`: range opening and no valid time-to-go within the time left."""
    r, v = relative(xp, xe)
    if dot(r, v) <= 0.0:
        return False
    tau = time_to_go(r, v, KD * xp[3] ** 2 * CLMAX - KD * xe[3] ** 2 * CLMAX)
    return tau is None or tau > time_left


def engage(y0, dt=0.01, max_time=60.0):
    """Flies one engagement from y0 = x_P + x_E (12 values). Returns (outcome, t_end, updates)."""
    y = [float(c) for c in y0]
    rr = [y[6] - y[0], y[7] - y[1], y[8] - y[2]]
    if dot(rr, rr) <= R * R:
        return "captured", 0.0, 1
    n_updates = math.ceil(max_time / dt)
    t, h = 0.0, None
    for k in range(1, n_updates + 1):
        xp, xe = y[0:6], y[6:12]
        clp, mup = pseudo(0, xp, xe)
        cle, mue = pseudo(1, xp, xe)

        def rhs(_t, s):
            return sb.dynamics(s[0:6], clp, mup) + sb.dynamics(s[6:12], cle, mue)

        t_next = min(k * dt, max_time)
        sol = solve_ivp(rhs, (t, t_next), y, method="DOP853", rtol=1e-10, atol=1e-12,
                        events=capture, first_step=None if h is None else min(h, t_next - t))
        if sol.status < 0:
            return "stopped", t, k
        if sol.t.size > 1:
            h = sol.t[-1] - sol.t[-2]  # as engage.rs: the next interval starts with the last step
        if sol.status == 1:
            return "captured", float(sol.t_events[0][0]), k
        t, y = float(sol.t[-1]), [float(c) for c in sol.y[:, -1]]
        if not (in_domain(y[0:6]) and in_domain(y[6:12])):
            return "stopped", t, k
        if escaped(y[0:6], y[6:12], max_time - t):
            return "escaped", t, k
    return "timeout", t, n_updates


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--run", type=int, default=1)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--dt", type=float, default=0.01)
    ap.add_argument("--max-time", type=float, default=60.0)
    a = ap.parse_args()
    back = solve_ivp(sb.rhs, (0.0, -10.0), sb.terminal(sb.RUNS[a.run - 1]), method="DOP853",
                     rtol=1e-10, atol=1e-12)
    yb = back.y[:, -1]
    y0 = np.concatenate([yb[0:6], yb[12:18]])
    times = []
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        outcome, t_end, updates = engage(y0, a.dt, a.max_time)
        times.append(time.perf_counter() - t0)
    med = statistics.median(times)
    print(json.dumps({
        "run": a.run, "law": "pseudo", "dt": a.dt, "outcome": outcome,
        "capture_time": t_end if outcome == "captured" else None, "end_time": t_end,
        "updates": updates, "median_s": med, "min_s": min(times), "repeat": a.repeat,
        "per_update_s": med / updates,
        "pursuer_start": list(y0[0:6]), "evader_start": list(y0[6:12]),
    }, indent=1))


if __name__ == "__main__":
    main()
