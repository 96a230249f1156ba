"""Reinforcement-learning environments on dogfight's engine.

- :class:`PursuitEvasionEnv`: ``gymnasium.make("dogfight/PursuitEvasion-v0", agent=...,
  opponent=..., control_dt=0.1, max_time=60.0, start="value")``, one learning aircraft
  (standard model, Eqs 3-14..3-19) against a built-in law;
- :class:`PursuitEvasionVectorEnv`: ``gymnasium.make_vec(..., num_envs=N,
  vectorization_mode="vector_entry_point")``, all N engagements stepped in Rust in one call
  with the GIL released, in parallel, with Gymnasium 1.x's next-step autoreset;
- :func:`parallel_env`: a PettingZoo ``ParallelEnv`` with agents ``pursuer`` and ``evader``
  and a zero-sum reward.

Spaces, reward and episode ends: :mod:`dogfight.envs._common`.

Starts (``start="value"``, the default): each episode begins at the start of an open-loop
minimax extremal drawn as the sweeps draw them and kept only when fold-free
(``dogfight_core::episode``), so ``info["value"]`` at reset is the exact Value of the game
from that start, and ``info["capture_time"] - info["value"]`` at the end scores the
episode against optimal play. Episode i after ``reset(seed=s)`` is a function of (s, i)
alone. A fixed start is given as a :class:`dogfight.BackwardResult`, the JSON of ``dogfight
backward --json`` or ``{"pursuer": {x, y, z, v, gamma, chi}, "evader": {...}}``.
"""

from __future__ import annotations

import math
from typing import Any, Dict, List, Optional, Tuple

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from .._core import Error
from ._common import (
    AGENTS,
    OBS_SIZE,
    action_space,
    ansi,
    check_action,
    end_info,
    make_batch,
    observation_space,
    reset_info,
)

__all__ = [
    "PursuitEvasionEnv",
    "PursuitEvasionVectorEnv",
    "ParallelPursuitEvasion",
    "parallel_env",
    "OBS_SIZE",
]

_SEED_LIMIT = 2**64


def _check_seed(seed: Any) -> int:
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= seed < _SEED_LIMIT:
        raise Error(f"seed: must be an integer in [0, 2^64), got {seed!r}")
    return int(seed)


def _render_mode(render_mode: Optional[str]) -> Optional[str]:
    if render_mode not in (None, "ansi"):
        raise Error(f"render_mode: unknown render mode {render_mode!r} (expected None or 'ansi')")
    return render_mode


class PursuitEvasionEnv(gym.Env):
    """One learning aircraft against a built-in law (module docs).

    Parameters: ``agent`` ("evader" or "pursuer"), ``opponent`` (a law of the standard
    model: pseudo, pseudo-bang, pseudo-energy (Ch. VII as printed), pseudo-valid,
    pseudo-bang-valid, pseudo-energy-valid (under the validity rule), app-b, optimal,
    pure-pursuit, open-loop; see ``dogfight.strategies()``),
    ``control_dt`` (s between decisions), ``max_time`` (s), ``start``, ``render_mode``
    (None or "ansi"), ``acmi_path`` (Tacview ACMI recording of every finished episode;
    ``{episode}`` and ``{seed}`` in the path are replaced), ``clmax``, ``durations`` (T range
    of Value starts, s), ``exit_penalty``.
    """

    metadata = {"render_modes": ["ansi"], "render_fps": 10}

    def __init__(
        self,
        agent: str = "evader",
        opponent: str = "pseudo",
        control_dt: float = 0.1,
        max_time: float = 60.0,
        start: Any = "value",
        render_mode: Optional[str] = None,
        acmi_path: Optional[str] = None,
        clmax: float = 0.75,
        durations: Tuple[float, float] = (2.0, 8.0),
        exit_penalty: float = 10.0,
    ):
        self.render_mode = _render_mode(render_mode)
        if agent not in AGENTS:
            raise Error(f"agent: unknown agent '{agent}' (expected pursuer or evader)")
        self.agent = agent
        self.opponent = opponent
        self.control_dt = control_dt
        self._batch = make_batch(1, agent, opponent, control_dt, max_time, start, clmax,
                                 durations, exit_penalty, False, None, acmi_path)
        self.observation_space = observation_space()
        self.action_space = action_space()
        self._started = False
        self._value = math.nan

    def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None):
        """Draws the next start (episode 0 of ``seed`` when given). ``info``: ``value`` (the
        Value of the start, NaN when unknown), ``terminal`` (S1..S7), ``seed``, ``episode``."""
        if seed is not None:
            seed = _check_seed(seed)
        super().reset(seed=seed)
        if seed is None and not self._started:
            seed = int(self.np_random.integers(0, 2**63))
        obs = self._batch.reset([seed], [True])
        self._started = True
        info = reset_info(self._batch.info(), 0)
        self._value = info["value"]
        return obs[0, 0], info

    def step(self, action):
        """Holds ``action`` over one control interval. At the episode's end ``info`` has
        ``outcome``, ``capture_time`` (NaN unless captured), ``value``, ``min_range``, ``t``."""
        if not self._started:
            raise Error("step: call reset before step")
        try:
            a0, a1 = action
            a0, a1 = float(a0), float(a1)
        except (TypeError, ValueError):
            raise Error(f"action: must be two numbers (C_L / C_Lmax, bank / 90 deg), got {action!r}") from None
        obs, rew, term, trunc, ended = self._batch.step1(a0, a1)
        return obs, rew, term, trunc, (end_info(self._batch.info(), 0) if ended else {})

    def render(self) -> Optional[str]:
        """``render_mode="ansi"``: one line with the time, the range and both aircraft."""
        if self.render_mode != "ansi" or not self._started:
            return None
        return ansi(self._batch, 0, self._value)

    def minimax_action(self, t: Optional[float] = None, agent: Optional[str] = None) -> Optional[np.ndarray]:
        """The action that replays ``agent``'s (default: the learner's) open-loop minimax
        control of the start's extremal at time ``t`` since the start (default: now), or
        None when the start has no backward path."""
        if not self._started:
            raise Error("minimax_action: call reset first")
        if t is None:
            t = float(self._batch.flights(0)[1])
        a = self._batch.minimax_action(0, agent or self.agent, float(t))
        return None if a is None else np.asarray(a, dtype=np.float32)

    def close(self) -> None:
        """Nothing to release: recordings are written when each episode ends."""
        super().close()


class PursuitEvasionVectorEnv(VectorEnv):
    """N engagements of :class:`PursuitEvasionEnv` stepped together in Rust (module docs).
    Sub-environment j after ``reset(seed=s)`` plays the episodes of a single environment
    reset with seed ``s + j``, bit for bit. Autoreset: next step (Gymnasium 1.x's default):
    the step after an episode ends resets that engagement, ignores its action and returns
    its first observation with reward 0."""

    metadata = {"render_modes": ["ansi"], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self,
        num_envs: int = 1,
        agent: str = "evader",
        opponent: str = "pseudo",
        control_dt: float = 0.1,
        max_time: float = 60.0,
        start: Any = "value",
        render_mode: Optional[str] = None,
        acmi_path: Optional[str] = None,
        clmax: float = 0.75,
        durations: Tuple[float, float] = (2.0, 8.0),
        exit_penalty: float = 10.0,
        threads: Optional[int] = None,
    ):
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or num_envs < 1:
            raise Error(f"num_envs: must be a positive integer, got {num_envs!r}")
        if agent not in AGENTS:
            raise Error(f"agent: unknown agent '{agent}' (expected pursuer or evader)")
        self.render_mode = _render_mode(render_mode)
        self.num_envs = int(num_envs)
        self.agent = agent
        self._batch = make_batch(self.num_envs, agent, opponent, control_dt, max_time, start,
                                 clmax, durations, exit_penalty, True, threads, acmi_path)
        self.single_observation_space = observation_space()
        self.single_action_space = action_space()
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._started = False
        self._shape = (self.num_envs, 1, 2)

    def reset(self, *, seed: Any = None, options: Optional[Dict[str, Any]] = None):
        """Resets every engagement: ``seed`` an int s (engagement j gets s + j), a list of
        one seed (or None) per engagement, or None (next episodes)."""
        if seed is None:
            seeds: List[Optional[int]] = [None] * self.num_envs
        elif isinstance(seed, (int, np.integer)) and not isinstance(seed, bool):
            seeds = [_check_seed(int(seed) + j) for j in range(self.num_envs)]
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise Error(f"seed: needs one seed per environment ({self.num_envs}), got {len(seeds)}")
            seeds = [None if s is None else _check_seed(s) for s in seeds]
        super().reset(seed=seeds[0] if isinstance(seed, (int, np.integer)) else None)
        if not self._started:
            seeds = [int(self.np_random.integers(0, 2**63)) if s is None else s for s in seeds]
        obs = self._batch.reset(seeds, [True] * self.num_envs)
        self._started = True
        info = self._batch.info()
        mask = np.ones(self.num_envs, dtype=bool)
        return obs[:, 0], self._reset_infos({}, info, mask)

    def _reset_infos(self, infos: Dict[str, Any], info: Tuple[Any, ...], mask: np.ndarray) -> Dict[str, Any]:
        value, terminal, seed, episode = info[:4]
        for k, v in (("value", value), ("terminal", terminal),
                     ("seed", np.asarray(seed, dtype=np.uint64)),
                     ("episode", np.asarray(episode, dtype=np.int64))):
            infos[k] = np.where(mask.reshape((-1,) + (1,) * (v.ndim - 1)), v, 0).astype(v.dtype)
            infos["_" + k] = mask.copy()
        return infos

    def step(self, actions):
        if not self._started:
            raise Error("step: call reset before step")
        obs, rew, term, trunc, ended, reset = self._batch.step(check_action(actions, self._shape))
        infos: Dict[str, Any] = {}
        if ended.any() or reset.any():
            info = self._batch.info()
            if ended.any():
                from ._common import OUTCOMES

                value, _, _, _, t, capture, min_range, outcome = info
                infos["outcome"] = np.array([OUTCOMES[o] if e else "" for o, e in zip(outcome, ended)],
                                            dtype=object)
                for k, v in (("capture_time", capture), ("min_range", min_range), ("t", t),
                             ("final_value", value)):
                    infos[k] = np.where(ended, v, 0.0)
                for k in ("outcome", "capture_time", "min_range", "t", "final_value"):
                    infos["_" + k] = ended.copy()
            if reset.any():
                self._reset_infos(infos, info, reset)
        return obs[:, 0], rew[:, 0], term, trunc, infos

    def render(self) -> Optional[Tuple[str, ...]]:
        """``render_mode="ansi"``: one line per engagement."""
        if self.render_mode != "ansi" or not self._started:
            return None
        value = self._batch.info()[0]
        return tuple(ansi(self._batch, j, value[j]) for j in range(self.num_envs))

    def close_extras(self, **kwargs: Any) -> None:
        """Nothing to release."""


def parallel_env(**kwargs: Any) -> "ParallelPursuitEvasion":
    """The PettingZoo ``ParallelEnv``: both aircraft learn (``ParallelPursuitEvasion``)."""
    return ParallelPursuitEvasion(**kwargs)


def _parallel_base():
    try:
        from pettingzoo import ParallelEnv
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("dogfight.envs.parallel_env needs pettingzoo: pip install pettingzoo") from e
    return ParallelEnv


class _LazyParallel(type):
    """Resolves the PettingZoo base class on first use, so that pettingzoo stays optional."""

    _cls = None

    def __call__(cls, *args: Any, **kwargs: Any):
        if _LazyParallel._cls is None:
            _LazyParallel._cls = _make_parallel(_parallel_base())
        return _LazyParallel._cls(*args, **kwargs)


def _make_parallel(base):
    class ParallelPursuitEvasion(base):
        """Pursuer and evader both learn; same spaces as the Gymnasium environment and a
        zero-sum reward (the pursuer's is minus the evader's)."""

        metadata = {
            "name": "dogfight_pursuit_evasion_v0",
            "render_modes": ["ansi"],
            "is_parallelizable": True,
            "render_fps": 10,
        }

        def __init__(
            self,
            control_dt: float = 0.1,
            max_time: float = 60.0,
            start: Any = "value",
            render_mode: Optional[str] = None,
            acmi_path: Optional[str] = None,
            clmax: float = 0.75,
            durations: Tuple[float, float] = (2.0, 8.0),
            exit_penalty: float = 10.0,
        ):
            self.render_mode = _render_mode(render_mode)
            self.possible_agents = list(AGENTS)
            self.agents: List[str] = []
            self._batch = make_batch(1, "both", None, control_dt, max_time, start, clmax,
                                     durations, exit_penalty, False, None, acmi_path)
            self._obs_space = observation_space()
            self._act_space = action_space()
            self.observation_spaces = {a: self._obs_space for a in AGENTS}
            self.action_spaces = {a: self._act_space for a in AGENTS}
            self._started = False
            self._value = math.nan

        def observation_space(self, agent: str):
            return self._obs_space

        def action_space(self, agent: str):
            return self._act_space

        def reset(self, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None):
            if seed is not None:
                seed = _check_seed(seed)
            elif not self._started:
                seed = int(np.random.default_rng().integers(0, 2**63))
            obs = self._batch.reset([seed], [True])
            self._started = True
            self.agents = list(AGENTS)
            info = reset_info(self._batch.info(), 0)
            self._value = info["value"]
            return ({a: obs[0, i] for i, a in enumerate(AGENTS)},
                    {a: dict(info) for a in AGENTS})

        def step(self, actions: Dict[str, Any]):
            if not self.agents:
                raise Error("step: the episode is over, call reset")
            a = np.zeros((1, 2, 2))
            for i, name in enumerate(AGENTS):
                if name not in actions:
                    raise Error(f"action: missing for agent '{name}'")
                a[0, i] = check_action(actions[name], (2,))
            obs, rew, term, trunc, ended, _ = self._batch.step(a)
            info = end_info(self._batch.info(), 0) if ended[0] else {}
            out = (
                {n: obs[0, i] for i, n in enumerate(AGENTS)},
                {n: float(rew[0, i]) for i, n in enumerate(AGENTS)},
                {n: bool(term[0]) for n in AGENTS},
                {n: bool(trunc[0]) for n in AGENTS},
                {n: dict(info) for n in AGENTS},
            )
            if ended[0]:
                self.agents = []
            return out

        def render(self) -> Optional[str]:
            if self.render_mode != "ansi" or not self._started:
                return None
            return ansi(self._batch, 0, self._value)

        def close(self) -> None:
            pass

    return ParallelPursuitEvasion


class ParallelPursuitEvasion(metaclass=_LazyParallel):
    """PettingZoo ``ParallelEnv`` of the game (built on first use; see :func:`parallel_env`)."""
