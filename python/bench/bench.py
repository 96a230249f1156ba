"""Benchmarks of the Python package (issue 15), one session, medians of repeated runs:

1. ``backward_batch`` vs ``dogfight sweep backward`` in trajectories per second (2,000
   random terminal sets, seed 5, 10 s; the Python side includes drawing the terminals);
2. one Gymnasium env stepped from a plain Python loop (control_dt 0.1 s, pseudo opponent),
   with a fixed start (stepping only) and with the default Value starts (resets included);
3. the native vector env (``vectorization_mode="vector_entry_point"``), agent-steps per
   second, fixed start and Value starts;
4. a JSBSim F-16 (the ``jsbsim`` package's ``f16``) stepped at the same control interval
   from a Python loop with a gym-style step (controls set, 12 FDM steps at 120 Hz, 15
   properties read), as the reference point of aircraft RL environments.

    python bench/bench.py --cli target/release/dogfight [--repeat 5] [--json out.json]
"""

import argparse
import json
import os
import platform
import statistics
import subprocess
import tempfile
import time

import gymnasium as gym
import numpy as np

import dogfight

ID = "dogfight/PursuitEvasion-v0"
FIXED = {"pursuer": {"x": 0.0, "y": 0.0, "z": 0.0, "v": 1000.0, "gamma": 0.0, "chi": 0.0},
         "evader": {"x": 40000.0, "y": 3000.0, "z": 0.0, "v": 950.0, "gamma": 0.0, "chi": 0.3}}


def median_rate(f, repeat):
    rates = [f() for _ in range(repeat)]
    return statistics.median(rates), rates


def bench_sweep(cli, n=2000):
    def sweep():
        with tempfile.TemporaryDirectory() as d:
            t0 = time.perf_counter()
            subprocess.run([cli, "sweep", "backward", "--random", str(n), "--seed", "5", "--duration", "10",
                            "--out", os.path.join(d, "s.csv")], check=True, capture_output=True)
            return n / (time.perf_counter() - t0)

    def batch():
        t0 = time.perf_counter()
        dogfight.backward_batch(dogfight.random_terminals(n, seed=5), 10.0)
        return n / (time.perf_counter() - t0)

    return sweep, batch


def bench_single(start, steps=20000):
    def run():
        env = gym.make(ID, opponent="pseudo", control_dt=0.1, start=start, max_time=60.0)
        env.reset(seed=0)
        a = np.zeros(2, dtype=np.float32)
        t0 = time.perf_counter()
        for _ in range(steps):
            _, _, te, tr, _ = env.step(a)
            if te or tr:
                env.reset()
        return steps / (time.perf_counter() - t0)

    return run


def bench_vector(start, n_envs=1024, steps=200):
    def run():
        envs = gym.make_vec(ID, num_envs=n_envs, vectorization_mode="vector_entry_point",
                            opponent="pseudo", control_dt=0.1, start=start, max_time=60.0)
        envs.reset(seed=0)
        a = np.zeros((n_envs, 2), dtype=np.float32)
        t0 = time.perf_counter()
        for _ in range(steps):
            envs.step(a)
        return n_envs * steps / (time.perf_counter() - t0)

    return run


def bench_vector_cpu(opponent, n_envs=1024, steps=100):
    """CPU time (process_time) per agent-step on one worker thread, in microseconds: a
    figure that a loaded machine inflates far less than wall-clock time."""
    def run():
        envs = gym.make_vec(ID, num_envs=n_envs, vectorization_mode="vector_entry_point",
                            opponent=opponent, control_dt=0.1, start=FIXED, max_time=60.0, threads=1)
        envs.reset(seed=0)
        a = np.zeros((n_envs, 2), dtype=np.float32)
        t0 = time.process_time()
        for _ in range(steps):
            envs.step(a)
        return (time.process_time() - t0) / (n_envs * steps) * 1e6

    return run


class JSBSimF16:
    """A minimal gym-style JSBSim F-16 environment: action (aileron, elevator) in [-1, 1],
    held for 0.1 s (12 steps at 120 Hz), observation of 15 properties."""

    PROPS = ["position/h-sl-ft", "attitude/phi-rad", "attitude/theta-rad", "attitude/psi-rad",
             "velocities/u-fps", "velocities/v-fps", "velocities/w-fps", "velocities/p-rad_sec",
             "velocities/q-rad_sec", "velocities/r-rad_sec", "aero/alpha-rad", "aero/beta-rad",
             "velocities/vt-fps", "position/lat-gc-rad", "position/long-gc-rad"]

    def __init__(self):
        import jsbsim

        self.fdm = jsbsim.FGFDMExec(None)
        self.fdm.set_debug_level(0)
        self.fdm.load_model("f16")
        self.fdm.set_dt(1.0 / 120.0)
        self.reset()

    def reset(self):
        f = self.fdm
        for k, v in (("ic/h-sl-ft", 20000.0), ("ic/u-fps", 900.0), ("ic/psi-true-deg", 0.0),
                     ("ic/lat-gc-deg", 39.8), ("ic/long-gc-deg", -84.0)):
            f[k] = v
        f.run_ic()
        f["propulsion/engine/set-running"] = 1
        f["fcs/throttle-cmd-norm"] = 0.8
        self.steps = 0
        return self._obs()

    def _obs(self):
        return np.array([self.fdm[p] for p in self.PROPS], dtype=np.float32)

    def step(self, action):
        self.fdm["fcs/aileron-cmd-norm"] = float(action[0])
        self.fdm["fcs/elevator-cmd-norm"] = float(action[1])
        for _ in range(12):
            self.fdm.run()
        self.steps += 1
        return self._obs(), 0.0, False, self.steps >= 600, {}


def bench_jsbsim(steps=2000):
    def run():
        env = JSBSimF16()
        a = np.zeros(2)
        t0 = time.perf_counter()
        for _ in range(steps):
            _, _, te, tr, _ = env.step(a)
            if te or tr:
                env.reset()
        return steps / (time.perf_counter() - t0)

    return run


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", required=True, help="the dogfight binary")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--json", help="write the figures here")
    args = ap.parse_args()
    out = {"machine": f"{platform.machine()}, {os.cpu_count()} cores, {platform.python_version()}",
           "load_before": os.getloadavg()}
    sweep, batch = bench_sweep(args.cli)
    cases = [
        ("sweep backward (CLI), trajectories/s", sweep),
        ("backward_batch, trajectories/s", batch),
        ("single env, fixed start, steps/s", bench_single(FIXED)),
        ("single env, Value starts, steps/s", bench_single("value")),
        ("vector env 1024, fixed start, agent-steps/s", bench_vector(FIXED)),
        ("vector env 1024, Value starts, agent-steps/s", bench_vector("value")),
        ("vector env, pseudo, CPU us per agent-step (1 thread)", bench_vector_cpu("pseudo")),
        ("vector env, pure-pursuit, CPU us per agent-step (1 thread)", bench_vector_cpu("pure-pursuit")),
        ("JSBSim F-16 env, steps/s", bench_jsbsim()),
    ]
    for name, f in cases:
        med, rates = median_rate(f, args.repeat)
        out[name] = {"median": med, "runs": rates}
        print(f"{name:58s} {med:12.4g}   (runs: {', '.join(f'{r:.4g}' for r in rates)})", flush=True)
    out["load_after"] = os.getloadavg()
    ratio = out["backward_batch, trajectories/s"]["median"] / out["sweep backward (CLI), trajectories/s"]["median"]
    print(f"backward_batch / sweep backward = {ratio:.3f}; load {out['load_before']} -> {out['load_after']}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
