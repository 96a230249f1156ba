"""What the dogfight environments share: spaces, the start argument, the core batch.

Observation (``Box`` of 15 float32, each scaled to O(1)), for the aircraft ``me`` with the
other one ``opp``; angles in rad, R = 5000 ft the capture radius:

====  ==========================================================================
 0    own speed V / 1000 ft/s
 1    own flight-path angle gamma / (pi/2)
 2    opponent's speed V / 1000 ft/s
 3    opponent's flight-path angle gamma / (pi/2)
 4    cos(chi_opp - chi_me)   (relative heading)
 5    sin(chi_opp - chi_me)
 6-8  opponent's position minus own, in own heading frame (x ahead, y left, z up) / R
 9-11 opponent's velocity minus own, same frame / 1000 ft/s
 12   range |r_E - r_P| / R  (capture at 1, Eq. 2-13)
 13   range rate d|r|/dt / 1000 ft/s  (negative: closing, Eq. 6-75)
 14   time since the start / max_time
====  ==========================================================================

Bounds: speeds [0, 4], angles and the heading pair [-1, 1], velocities and range rate
[-6, 6] (two aircraft below 3000 ft/s), positions and range within ``FAR`` = 1000 R, time
[0, 1].

The standard model has no altitude dependence and the game is invariant under translation
and rotation about the vertical (Ch. IV), so absolute position and heading are left out.

Action (``Box`` of 2 float32 in [-1, 1], clipped): C_L / C_Lmax (signed lift coefficient,
Eq. 3-13) and bank angle mu / 90 deg (Eqs 3-18, 3-19), held over the control interval.

Reward per step: the time advanced (the payoff is the time to capture, Ch. II): +dt to the
evader, -dt to the pursuer, the last step's dt cut at capture. Terminal term: the aircraft
that leaves the domain (speed outside (10, 3000) ft/s or |gamma| >= 89.9 deg) loses
``exit_penalty`` (default 10, in seconds of payoff), the other gains it. Episodes end at
capture (terminated), at ``max_time`` or on leaving the domain (truncated).
"""

from __future__ import annotations

from typing import Any, Mapping, Optional, Tuple

import numpy as np
from gymnasium import spaces

from .. import _core
from .._api import _initial
from .._core import Error
from .._results import BackwardResult

OBS_SIZE = 15
#: Bound of the position components (in R): 5,000,000 ft, beyond reach in any engagement
#: shorter than about 800 s (two aircraft below the 3000 ft/s speed limit).
FAR = 1000.0
AGENTS = ("pursuer", "evader")
OUTCOMES = ("running", "captured", "timeout", "left_domain", "integrator_failure")


def observation_space() -> spaces.Box:
    """The observation space of one aircraft (module docs)."""
    high = np.array([4.0, 1.0, 4.0, 1.0, 1.0, 1.0, FAR, FAR, FAR, 6.0, 6.0, 6.0, FAR, 6.0, 1.0],
                    dtype=np.float32)
    low = -high
    low[[0, 2, 12, 14]] = 0.0
    return spaces.Box(low=low, high=high, dtype=np.float32)


def action_space() -> spaces.Box:
    """The action space of one aircraft: (C_L / C_Lmax, bank / 90 deg) in [-1, 1]^2."""
    return spaces.Box(low=-1.0, high=1.0, shape=(2,), dtype=np.float32)


def make_batch(
    num_envs: int,
    agent: str,
    opponent: Optional[str],
    control_dt: float,
    max_time: float,
    start: Any,
    clmax: float,
    durations: Tuple[float, float],
    exit_penalty: float,
    autoreset: bool,
    threads: Optional[int],
    acmi_path: Optional[str],
) -> _core.EnvBatch:
    """The Rust batch of ``num_envs`` engagements; ``start`` is ``"value"`` (fresh starts of
    known Value, :mod:`dogfight_core::episode`), a :class:`BackwardResult`, the JSON of
    ``dogfight backward --json``, or ``{"pursuer": {...}, "evader": {...}}``."""
    if agent not in AGENTS and agent != "both":
        raise Error(f"agent: unknown agent '{agent}' (expected pursuer or evader)")
    if opponent is not None and not isinstance(opponent, str):
        raise Error(f"opponent: must be a strategy name, got {opponent!r}")
    flights, path = None, None
    if isinstance(start, str):
        if start != "value":
            raise Error(f"start: unknown start '{start}' (expected 'value', a backward result or a dict)")
    elif isinstance(start, (BackwardResult, Mapping)):
        flights, model, terminal, duration = _initial(start)
        if model is not None and model != "standard":
            raise Error(f"start: the learning aircraft flies the standard model, the start names {model}")
        if terminal is not None and duration is not None:
            path = (terminal, duration)
    else:
        raise Error(f"start: must be 'value', a backward result or a dict, got {type(start).__name__}")
    try:
        lo, hi = durations
    except (TypeError, ValueError):
        raise Error(f"durations: must be (min, max) seconds, got {durations!r}") from None
    for name, v in (("control_dt", control_dt), ("max_time", max_time), ("clmax", clmax),
                    ("exit_penalty", exit_penalty), ("durations.min", lo), ("durations.max", hi)):
        if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)):
            raise Error(f"{name}: must be a number, got {v!r}")
    if threads is not None and (isinstance(threads, bool) or not isinstance(threads, (int, np.integer))):
        raise Error(f"threads: must be an integer, got {threads!r}")
    if acmi_path is not None:
        acmi_path = str(acmi_path)
    return _core.EnvBatch(
        int(num_envs), agent, opponent, float(control_dt), float(max_time), float(clmax),
        (float(lo), float(hi)), flights, path, float(exit_penalty), bool(autoreset),
        None if threads is None else int(threads), acmi_path,
    )


def check_action(action: Any, shape: Tuple[int, ...]) -> np.ndarray:
    """The action as float64 of ``shape``, or ``dogfight.Error`` naming it."""
    try:
        a = np.asarray(action, dtype=np.float64)
    except (TypeError, ValueError):
        raise Error(f"action: must be numbers of shape {shape}, got {action!r}") from None
    if a.shape != shape:
        if a.size == int(np.prod(shape)) and a.ndim <= len(shape):
            a = a.reshape(shape)
        else:
            raise Error(f"action: must have shape {shape}, got {a.shape}")
    return a


def ansi(batch: _core.EnvBatch, j: int, value: float) -> str:
    """One line: time, range, both aircraft's speed, flight-path angle and heading."""
    rows, t = batch.flights(j)
    p, e = rows
    rng = float(np.linalg.norm(e[:3] - p[:3]))

    def one(name: str, a: np.ndarray) -> str:
        return (f"{name} V {a[6]:7.1f} ft/s gamma {np.degrees(a[7]):6.1f} deg "
                f"chi {np.degrees(a[8]):7.1f} deg")

    v = "" if np.isnan(value) else f" (Value {value:.3f} s)"
    return f"t {t:7.3f} s{v} range {rng:8.1f} ft | {one('P', p)} | {one('E', e)}"


def end_info(info_tuple: Tuple[Any, ...], j: int) -> dict:
    """The info of engagement j at the end of its episode."""
    value, _, _, _, t, capture, min_range, outcome = info_tuple
    return {
        "outcome": OUTCOMES[outcome[j]],
        "capture_time": float(capture[j]),
        "value": float(value[j]),
        "min_range": float(min_range[j]),
        "t": float(t[j]),
    }


def reset_info(info_tuple: Tuple[Any, ...], j: int) -> dict:
    """The info of engagement j at the start of its episode."""
    value, terminal, seed, episode = info_tuple[:4]
    return {
        "value": float(value[j]),
        "terminal": terminal[j].copy(),
        "seed": int(seed[j]),
        "episode": int(episode[j]),
    }
