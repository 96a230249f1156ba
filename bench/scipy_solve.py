#!/usr/bin/env python3
"""SciPy baseline for the boundary-value solver of the standard model (issue 5).

The same shooting problem as dogfight-core's `solve::shoot`: unknowns S1..S7 and T, the
backward path of `scipy_backward.py` (solve_ivp DOP853 at rtol 1e-10, atol 1e-10), and the
eight invariants of its start under translation and rotation about the vertical (relative
position in the pursuer's heading frame, V_P, gamma_P, V_E, gamma_E, chi_E - chi_P), scaled
as in Rust (positions by R, speeds by 1000 ft/s). Solved with `scipy.optimize.root`
(MINPACK hybrd, finite-difference Jacobian) to xtol 1e-12.

- cold: Run 4's 10 s start, from the guess that the Rust solver's first stage uses (the
  capture state of the pseudo-optimal flight, hard-coded below);
- --warm: the state 9.99 s before capture on Run 4's extremal, from the exact S and
  T = 9.99 + 1e-4 s (as the `warm_offset` criterion bench).

    python3 bench/scipy_solve.py [--warm] [--repeat 5]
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
from scipy.optimize import root

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from scipy_backward import RUNS, R, rhs, terminal  # noqa: E402

RTOL, ATOL = 1e-10, 1e-10
# The first guess of the Rust cold solve for Run 4 (pseudo-vs-pseudo capture state).
GUESS_RUN4 = [924.9941600453382, 0.1486471272991651, -0.06656706468794614, 0.26994614336410233,
              762.8701439642887, -0.2776652664977359, -0.149276953581249, 10.058302681157338]


def start(s, duration):
    sol = solve_ivp(rhs, (0.0, -duration), terminal(s), method="DOP853", rtol=RTOL, atol=ATOL)
    y = sol.y[:, -1]
    return y[0:6], y[12:18]


def invariants(xp, xe):
    d = xe[0:3] - xp[0:3]
    s, c = math.sin(xp[5]), math.cos(xp[5])
    return np.array([c * d[0] + s * d[1], c * d[1] - s * d[0], d[2],
                     xp[3], xp[4], xe[3], xe[4], xe[5] - xp[5]])


SCALE = np.array([R, R, R, 1000.0, 1.0, 1000.0, 1.0, 1.0])


def residual(x, q_target, counter):
    counter[0] += 1
    if x[7] <= 0.0 or x[0] <= 0.0 or x[4] <= 0.0:
        return np.full(8, 1e3)
    xp, xe = start(list(x[:7]), x[7])
    f = (invariants(xp, xe) - q_target) / SCALE
    f[7] = (f[7] + math.pi) % (2.0 * math.pi) - math.pi
    return f


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--warm", action="store_true")
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    s = RUNS[3]
    if a.warm:
        duration, x0 = 9.99, np.array(s + [9.99 + 1e-4])
    else:
        duration, x0 = 10.0, np.array(GUESS_RUN4)
    q = invariants(*start(s, duration))
    times, out = [], None
    for _ in range(a.repeat):
        counter = [0]
        t0 = time.perf_counter()
        out = root(residual, x0, args=(q, counter), method="hybr", options={"xtol": 1e-12})
        times.append(time.perf_counter() - t0)
    f = residual(out.x, q, [0])
    print(json.dumps({
        "case": "warm" if a.warm else "cold", "success": bool(out.success), "message": out.message,
        "nfev": counter[0], "median_s": statistics.median(times), "min_s": min(times),
        "repeat": a.repeat, "x": list(out.x), "residual_inf": float(np.max(np.abs(f))),
        "s_error": float(np.max(np.abs(out.x[:7] - np.array(s)))),
        "t_error": float(abs(out.x[7] - duration)),
    }, indent=1))


if __name__ == "__main__":
    main()
