"""Training an evader against the pseudo-optimal pursuer (Ch. VII) with NumPy only: the
cross-entropy method over a linear policy, on the native vector environment, scored by
the mean of (capture time - Value) over evaluation episodes: 0 is optimal play by the
evader (the Value is the time to capture under minimax play from each start), negative is
worse than optimal, positive means the pursuer's law is being exploited.

    python examples/cem_evader.py            # a few minutes on 2 cores
    python examples/cem_evader.py --short    # the CI version (seconds)

The policy: action = tanh(W obs + b), W (2 x 15), b (2,), 32 parameters. Each CEM
iteration samples ``--population`` parameter vectors from a diagonal Gaussian, plays each
on ``--episodes`` training starts (a fixed set per iteration, common random numbers) and
refits the Gaussian to the best ``--elite`` fraction by mean return (the return is the
time to capture, in s, minus exit penalties).
"""

import argparse
import time

import gymnasium as gym
import numpy as np

import dogfight  # noqa: F401  (registers the environment)

ap = argparse.ArgumentParser()
ap.add_argument("--short", action="store_true", help="a quick run for CI")
ap.add_argument("--iterations", type=int, default=25)
ap.add_argument("--population", type=int, default=48)
ap.add_argument("--episodes", type=int, default=16)
ap.add_argument("--elite", type=float, default=0.2)
ap.add_argument("--eval", type=int, default=256, help="evaluation episodes")
ap.add_argument("--seed", type=int, default=0)
args = ap.parse_args()
if args.short:
    args.iterations, args.population, args.episodes, args.eval = 3, 12, 4, 32

OBS, ACT = 15, 2
N_PARAMS = ACT * OBS + ACT
MAX_TIME = 20.0


def act(theta: np.ndarray, obs: np.ndarray) -> np.ndarray:
    """Actions of a batch: obs (B, 15), theta (B, 32) -> (B, 2)."""
    w = theta[:, : ACT * OBS].reshape(-1, ACT, OBS)
    b = theta[:, ACT * OBS:]
    return np.tanh(np.einsum("bij,bj->bi", w, obs) + b)


def play(thetas: np.ndarray, seeds: np.ndarray):
    """Plays parameter set k on start seeds[k] (one episode each, all in one vector env).
    Returns (returns, capture time - Value; NaN where not captured)."""
    n = len(thetas)
    envs = gym.make_vec("dogfight/PursuitEvasion-v0", num_envs=n, vectorization_mode="vector_entry_point",
                        agent="evader", opponent="pseudo", max_time=MAX_TIME)
    obs, info = envs.reset(seed=[int(s) for s in seeds])
    value = info["value"].copy()
    ret = np.zeros(n)
    excess = np.full(n, np.nan)
    done = np.zeros(n, dtype=bool)
    while not done.all():
        obs, r, te, tr, info = envs.step(act(thetas, obs).astype(np.float32))
        ret += np.where(done, 0.0, r)
        ended = (te | tr) & ~done
        if ended.any():
            cap = np.where(te & ended, info.get("capture_time", np.nan), np.nan)
            excess = np.where(ended, cap - value, excess)
            done |= ended
    envs.close()
    return ret, excess


rng = np.random.default_rng(args.seed)
mean, std = np.zeros(N_PARAMS), np.full(N_PARAMS, 0.5)
n_elite = max(2, int(args.elite * args.population))
t0 = time.time()
# Evaluation starts: seeds from a range disjoint from the training ones.
eval_seeds = 1_000_000 + np.arange(args.eval)
_, base = play(np.zeros((args.eval, N_PARAMS)), eval_seeds)
print(f"straight-and-level evader (zero policy): mean(capture - Value) = {np.nanmean(base):+.3f} s "
      f"over {np.isfinite(base).sum()} captured of {args.eval}")
for it in range(args.iterations):
    pop = mean + std * rng.standard_normal((args.population, N_PARAMS))
    seeds = rng.integers(0, 1_000_000, size=args.episodes)
    thetas = np.repeat(pop, args.episodes, axis=0)
    ret, _ = play(thetas, np.tile(seeds, args.population))
    score = ret.reshape(args.population, args.episodes).mean(axis=1)
    elite = pop[np.argsort(score)[-n_elite:]]
    mean, std = elite.mean(axis=0), elite.std(axis=0) + 0.02
    print(f"iteration {it + 1:3d}: mean return {score.mean():7.3f} s, best {score.max():7.3f} s "
          f"({time.time() - t0:6.1f} s)")
ret, excess = play(np.tile(mean, (args.eval, 1)), eval_seeds)
captured = np.isfinite(excess)
print(f"trained evader: mean(capture - Value) = {np.nanmean(excess):+.3f} s over {captured.sum()} "
      f"captured of {args.eval} evaluation episodes; mean return {ret.mean():.3f} s "
      f"({time.time() - t0:.1f} s in all)")
