"""The solver functions. Each mirrors the ``dogfight`` command of the same name: same
problem, same defaults (except where noted), same one-line error messages."""

from __future__ import annotations

from typing import Any, Dict, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _core
from ._core import Error
from ._results import (
    START,
    BackwardBatch,
    BackwardResult,
    CaptureRegion,
    SimulateResult,
    SolveResult,
)

Initial = Union[BackwardResult, Mapping[str, Any]]


def _numbers(values: Any, field: str, n: Optional[int] = None) -> list:
    try:
        out = [float(v) for v in values]
    except (TypeError, ValueError):
        raise Error(f"{field}: must be a sequence of numbers, got {values!r}") from None
    if n is not None and len(out) != n:
        raise Error(f"{field}: needs exactly {n} numbers, got {len(out)}")
    return out


def _number(v: Any, field: str) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)):
        raise Error(f"{field}: must be a number, got {v!r}")
    return float(v)


def backward(
    terminal: Sequence[float],
    duration: float,
    model: str = "standard",
    clmax: float = 0.75,
    through_capture_sphere: bool = False,
    sample_dt: Optional[float] = None,
) -> BackwardResult:
    """The open-loop minimax path ending at the terminal state of S1..S7 (Fig. 2,
    Eqs 4-82..4-93), integrated backward for ``duration`` s: states and costates with the
    transversality conditions (Eqs 4-57..4-63, 4-69) and the control limit at t_f
    (Eqs 4-98..4-101), as ``dogfight backward --json --csv``. ``model``: ``standard``
    (Eqs 3-14..3-19), ``zero-g`` (3-20..3-24) or ``vectogram`` (3-25..3-30). ``sample_dt``
    records every DT s of backward time (default: every integrator step)."""
    t = _numbers(terminal, "terminal")
    d = _core.backward(
        t,
        _number(duration, "duration"),
        model,
        _number(clmax, "clmax"),
        bool(through_capture_sphere),
        None if sample_dt is None else _number(sample_dt, "sample_dt"),
    )
    return BackwardResult(d, t)


def _initial(initial: Initial) -> Tuple[list, Optional[str], Optional[list], Optional[float]]:
    """(flights [[x, y, z, v, gamma, chi]] x 2, model, terminal, duration) of an initial
    state: a :class:`BackwardResult`, the JSON of ``dogfight backward --json`` (its
    ``start``), or ``{"pursuer": {x, y, z, v, gamma, chi}, "evader": {...}}``."""
    if isinstance(initial, BackwardResult):
        flights = [[initial.start[p][k] for k in START] for p in ("pursuer", "evader")]
        return flights, initial.model, list(initial.terminal), initial.duration
    if not isinstance(initial, Mapping):
        raise Error(
            "initial: must be a backward result or a dict with 'pursuer' and 'evader' "
            f"(x, y, z, v, gamma, chi), got {type(initial).__name__}"
        )
    if "start" in initial:
        start, prefix = initial["start"], "start"
        model = initial.get("model")
        term = initial.get("terminal")
        terminal = None if term is None else _numbers(term, "terminal", 7)
        dur = initial.get("duration")
        duration = None if dur is None else _number(dur, "duration")
    else:
        start, prefix, model, terminal, duration = initial, "initial", None, None, None
    flights = []
    for who in ("pursuer", "evader"):
        a = start.get(who) if isinstance(start, Mapping) else None
        if a is None:
            raise Error(f"{prefix}.{who}: missing")
        row = []
        for k in START:
            if k not in a:
                raise Error(f"{prefix}.{who}.{k}: missing")
            row.append(_number(a[k], f"{prefix}.{who}.{k}"))
        flights.append(row)
    return flights, model, terminal, duration


def simulate(
    initial: Initial,
    pursuer: str = "pseudo",
    evader: str = "pseudo",
    dt: float = 0.01,
    max_time: float = 40.0,
    model: Optional[str] = None,
    clmax: float = 0.75,
) -> SimulateResult:
    """A forward engagement from ``initial`` of two feedback laws (Ch. VII), controls
    recomputed every ``dt`` s and held, the motion integrated by DOP853 and capture
    |r_E - r_P| = R (Eq. 2-13) located inside the interval, as ``dogfight simulate --json
    --csv``. ``model`` defaults to the initial's (a backward result's), else ``standard``;
    laws: :func:`strategies`. ``open-loop`` replays a backward result's controls."""
    flights, init_model, terminal, duration = _initial(initial)
    d = _core.simulate(
        flights,
        model or init_model or "standard",
        terminal,
        duration,
        pursuer,
        evader,
        _number(dt, "dt"),
        _number(max_time, "max_time"),
        _number(clmax, "clmax"),
    )
    return SimulateResult(d)


def solve(
    initial: Initial,
    all: bool = False,
    clmax: float = 0.75,
    deadline: Optional[float] = None,
    max_iterations: Optional[int] = None,
) -> SolveResult:
    """The open-loop minimax extremal of the standard model through ``initial``: S1..S7 and
    T by shooting (Newton on the start's invariants, continuation; Ch. IV, VIII), verified
    by forward replay, as ``dogfight solve --json``. With ``all`` every extremal found and
    the saddle point among them (the fold-free one, ``SADDLE_RULE``). The search is bounded by
    ``max_iterations`` (Newton iterations) and evaluation counts, never by the clock, so the
    answer depends only on the input; ``deadline`` (seconds) is an optional outer guard that,
    when it fires, raises an error saying so."""
    flights, model, _, _ = _initial(initial)
    if model is not None and model != "standard":
        raise Error(f"model: solve is for the standard model, the initial state names {model}")
    if max_iterations is not None and (
        isinstance(max_iterations, bool) or not isinstance(max_iterations, (int, np.integer))
        or max_iterations < 0
    ):
        raise Error(f"max_iterations: must be a non-negative integer, got {max_iterations!r}")
    d = _core.solve(
        flights,
        _number(clmax, "clmax"),
        bool(all),
        None if deadline is None else _number(deadline, "deadline"),
        None if max_iterations is None else int(max_iterations),
    )
    return SolveResult(d)


def backward_batch(
    terminals: Any,
    duration: Union[float, Sequence[float], np.ndarray],
    model: str = "standard",
    threads: Optional[int] = None,
    clmax: float = 0.75,
) -> BackwardBatch:
    """``dogfight sweep backward`` on an (N, 7) array of S1..S7: one summary row per
    backward path, bit for bit the sweep's rows, computed in parallel (``threads``
    workers, default all cores) with the GIL released. Rows off the usable part
    (Eq. 4-97) are reported ``not_usable``, as the sweep does."""
    t = np.ascontiguousarray(terminals, dtype=np.float64)
    if t.ndim != 2 or t.shape[1] != 7:
        raise Error(f"terminals: must have shape (N, 7) (S1..S7 per row), got {t.shape}")
    d = np.asarray(duration, dtype=np.float64)
    if d.ndim == 0:
        d = np.full(t.shape[0], float(d))
    elif d.ndim != 1:
        raise Error(f"duration: must be a number or an (N,) array, got shape {d.shape}")
    if threads is not None and (isinstance(threads, bool) or not isinstance(threads, (int, np.integer))):
        raise Error(f"threads: must be an integer, got {threads!r}")
    if threads is not None and threads < 1:
        raise Error("threads: must be at least 1")
    out = _core.backward_batch(t, np.ascontiguousarray(d), model, _number(clmax, "clmax"), threads)
    out["stop"] = np.asarray(out["stop"])
    return BackwardBatch(out)


def random_terminals(n: int, seed: int = 1) -> np.ndarray:
    """Rows 0..n of the sweep's random design (``sweep backward --random n --seed seed``):
    S1..S7 uniform over the default ranges (S1, S5 in [700, 1400] ft/s; S2, S3, S6 within
    0.3 rad; S4, S7 within 0.5 rad) restricted to the usable part, row i from ChaCha8 stream
    i of the seed."""
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0:
        raise Error(f"n: must be a non-negative integer, got {n!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise Error(f"seed: must be a non-negative integer, got {seed!r}")
    return _core.random_terminals(int(n), int(seed))


def _run_forces(run: int) -> Tuple[float, float]:
    from ._thesis import THESIS_RUNS

    s = THESIS_RUNS[run - 1]
    k_d, cl_max = 0.0002, 0.75
    return k_d * s[0] ** 2 * cl_max, k_d * s[4] ** 2 * cl_max


def capture_region(
    fp: Optional[float] = None,
    fe: Optional[float] = None,
    ratio: Optional[float] = None,
    run: Optional[int] = None,
    radius: float = 5000.0,
    rho: Tuple[float, float, int] = (6000.0, 30000.0, 5),
    v_r: Tuple[float, float, int] = (-3000.0, 1000.0, 201),
    v_t: Tuple[float, float, int] = (0.0, 3000.0, 151),
) -> CaptureRegion:
    """The vectogram model's game of kind (``dogfight capture-region``): each start
    (rho, v_r, v_t) classified by the valid positive roots of Eq. 6-95 with
    D = F_P - F_E, its Value (the smallest) and, for D <= 0, the capture margin. Forces:
    ``fp`` and ``fe``; or ``ratio`` = F_P / F_E (F_E from ``fe``, default 181.5 ft/s^2, the
    evader of Runs 1-3); or ``run`` N (F = k_D V(t_f)^2 C_Lmax of thesis Run N). Each axis
    is (min, max, n)."""
    given = (fp is not None, fe is not None, ratio is not None, run is not None)
    if given == (False, False, False, True):
        if run not in (1, 2, 3, 4):
            raise Error(f"run: must be 1, 2, 3 or 4, got {run!r}")
        fp_, fe_ = _run_forces(run)
    elif given == (True, True, False, False):
        fp_, fe_ = _number(fp, "fp"), _number(fe, "fe")
    elif given[2] and not given[0] and not given[3]:
        k = _number(ratio, "ratio")
        if not (np.isfinite(k) and k > 0):
            raise Error(f"ratio: must be a positive number, got {k}")
        fe_ = _number(fe, "fe") if fe is not None else _run_forces(1)[1]
        fp_ = k * fe_
    elif not any(given):
        raise Error("forces: give fp and fe, ratio (optionally with fe), or run")
    else:
        raise Error("forces: give exactly one of: fp with fe, ratio (optionally with fe), run")

    def axis(a: Any, name: str) -> Tuple[float, float, int]:
        try:
            lo, hi, n = a
        except (TypeError, ValueError):
            raise Error(f"{name}: must be (min, max, n), got {a!r}") from None
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0:
            raise Error(f"{name}: the count must be a non-negative integer, got {n!r}")
        return _number(lo, f"{name}.min"), _number(hi, f"{name}.max"), int(n)

    out = _core.capture_region(
        fp_, fe_, _number(radius, "radius"), axis(rho, "rho"), axis(v_r, "v_r"), axis(v_t, "v_t")
    )
    out["forces"] = (fp_, fe_)
    out["radius"] = float(radius)
    return CaptureRegion(out)


def strategies() -> Dict[str, Dict[str, Any]]:
    """The feedback laws by name: the models each fits and what it does."""
    return {n: {"models": list(m), "description": d} for n, m, d in _core.strategies()}
