"""Result classes: NumPy arrays under the field names of the CLI's JSON and CSV, with
``json()`` (the CLI's ``--json`` object), ``to_pandas()`` and ``to_arrow()`` (the CLI's CSV
columns; pandas and pyarrow are imported only when asked for)."""

from __future__ import annotations

import json as _json
import math
from typing import Any, Dict, List, Optional

import numpy as np

FLIGHT = ("x", "y", "z", "vx", "vy", "vz", "v", "gamma", "chi")
START = ("x", "y", "z", "v", "gamma", "chi")
PLAYERS = ("pursuer", "evader")


def _flight_dict(row: np.ndarray) -> Dict[str, float]:
    return {k: float(v) for k, v in zip(FLIGHT, row)}


def _pair_dict(rows: np.ndarray) -> Dict[str, Dict[str, float]]:
    return {p: _flight_dict(rows[i]) for i, p in enumerate(PLAYERS)}


def _pandas():
    try:
        import pandas
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("to_pandas() needs pandas: pip install pandas") from e
    return pandas


def _arrow():
    try:
        import pyarrow
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("to_arrow() needs pyarrow: pip install pyarrow") from e
    return pyarrow


class _Table:
    """Shared ``to_pandas`` / ``to_arrow`` from ``columns()`` (name -> 1-D array)."""

    def columns(self) -> Dict[str, np.ndarray]:  # pragma: no cover - abstract
        raise NotImplementedError

    def to_pandas(self):
        """The CSV's columns as a pandas DataFrame."""
        return _pandas().DataFrame(self.columns())

    def to_arrow(self):
        """The CSV's columns as a pyarrow Table."""
        pa = _arrow()
        return pa.table({k: pa.array(v) for k, v in self.columns().items()})


class BackwardResult(_Table):
    """A backward minimax path (``dogfight backward``), from t_f back to the start.

    Attributes: ``t`` (n,) time from capture (<= 0); ``pursuer``, ``evader`` (n, 9) with the
    CSV's flight columns x, y, z, vx, vy, vz, v, gamma, chi (``FLIGHT``); ``costates`` (n, 2,
    N) (lambda of the model's state, Eqs 4-45..4-50, 4-57..4-63); ``controls`` (n, 2, 2 or 3)
    (C_L and mu, or the vectogram's l1..l3; Eqs 4-17, 4-18, 6-14); ``hamiltonian`` (n,)
    H = 1 + H_P + H_E (zero along a minimax path, Eq. 4-57), ``h_p``, ``h_e``; ``start`` and
    ``terminal_state`` as in the JSON; ``stop``, ``stop_detail``, ``duration``, ``terminal``
    (S1..S7), ``invariants``, ``stats``, ``entered_capture_sphere``, ``model``; ``settings``: the game,
    aircraft, integrator and limits it was made with, under the scenario's keys (what a replay
    by ``simulate`` needs, as the JSON carries them).
    """

    def __init__(self, d: Dict[str, Any], terminal: List[float]):
        self.model: str = d["model"]
        self.terminal: List[float] = terminal
        self.duration: float = d["duration"]
        self.stop: str = d["stop"]
        self.stop_detail: str = d["stop_detail"]
        self.entered_capture_sphere: Optional[float] = d["entered_capture_sphere"]
        self.t: np.ndarray = d["t"]
        self.pursuer: np.ndarray = d["flights"][:, 0, :]
        self.evader: np.ndarray = d["flights"][:, 1, :]
        self.costates: np.ndarray = d["costates"]
        self.controls: np.ndarray = d["controls"]
        self.hamiltonian: np.ndarray = d["hamiltonian"]
        self.h_p: np.ndarray = d["h_p"]
        self.h_e: np.ndarray = d["h_e"]
        self.state_names: List[str] = list(d["state_names"])
        self.control_names: List[str] = list(d["control_names"])
        self.start: Dict[str, Dict[str, float]] = _pair_dict(d["start"])
        self.terminal_state: Dict[str, Dict[str, float]] = _pair_dict(d["terminal_state"])
        self.invariants: Dict[str, float] = dict(d["invariants"])
        self.stats: Dict[str, int] = dict(d["stats"])
        # The game, aircraft, integrator and limits the path was made with (what a replay by
        # ``simulate`` needs), under the scenario's keys, as the CLI's JSON carries them.
        self.settings: Dict[str, Any] = _json.loads(d.get("replay_json", "{}"))

    def json(self) -> Dict[str, Any]:
        """The object ``dogfight backward --json`` prints."""
        return {
            **self.settings,
            "model": self.model,
            "duration": self.duration,
            "stop": self.stop,
            "stop_detail": self.stop_detail,
            "entered_capture_sphere": self.entered_capture_sphere,
            "terminal": list(self.terminal),
            "start": self.start,
            "terminal_state": self.terminal_state,
            "invariants": dict(self.invariants),
            "stats": dict(self.stats),
        }

    def columns(self) -> Dict[str, np.ndarray]:
        """The columns of ``dogfight backward --csv``."""
        cols: Dict[str, np.ndarray] = {"t": self.t}
        for i, (p, rows) in enumerate((("p", self.pursuer), ("e", self.evader))):
            for k, name in enumerate(FLIGHT):
                cols[f"{p}_{name}"] = rows[:, k]
            for k, name in enumerate(self.state_names):
                cols[f"{p}_lambda_{name}"] = self.costates[:, i, k]
            for k, name in enumerate(self.control_names):
                cols[f"{p}_{name}"] = self.controls[:, i, k]
        cols["h"] = self.hamiltonian
        cols["h_p"] = self.h_p
        cols["h_e"] = self.h_e
        return cols

    def __repr__(self) -> str:
        return (
            f"BackwardResult(model={self.model!r}, stop={self.stop!r}, "
            f"duration={self.duration:.6g}, samples={len(self.t)})"
        )


class SimulateResult(_Table):
    """A forward engagement (``dogfight simulate``), one row per control update.

    Attributes: ``outcome`` (captured, escaped, timeout, stopped), ``capture_time`` (None
    unless captured), ``min_range``, ``min_range_time``, ``end_time``, ``started_inside``,
    ``stop_detail``, ``model``, ``laws`` (pursuer's, evader's), ``dt``; per update ``t`` (n,),
    ``pursuer``, ``evader`` (n, 9) flight columns, ``controls`` (n, 2, k), ``range`` (n,),
    ``time_to_go`` (n, 2) and ``roots`` (n, 2, 4) of each law's quartic (6-95) (NaN where a
    law has none), ``fallback`` (n, 2); ``final_state`` (the JSON-style pair at
    ``end_time``).
    """

    def __init__(self, d: Dict[str, Any]):
        self.outcome: str = d["outcome"]
        self.capture_time: Optional[float] = d["capture_time"]
        self.min_range: float = d["min_range"]
        self.min_range_time: float = d["min_range_time"]
        self.end_time: float = d["end_time"]
        self.started_inside: bool = d["started_inside"]
        self.stop_detail: Optional[str] = d["stop_detail"]
        self.model: str = d["model"]
        self.laws = (d["pursuer"], d["evader"])
        self.dt: float = d["dt"]
        self.t: np.ndarray = d["t"]
        self.pursuer: np.ndarray = d["flights"][:, 0, :]
        self.evader: np.ndarray = d["flights"][:, 1, :]
        self.controls: np.ndarray = d["controls"]
        self.control_names: List[str] = list(d["control_names"])
        self.range: np.ndarray = d["range"]
        self.time_to_go: np.ndarray = d["time_to_go"]
        self.roots: np.ndarray = d["roots"]
        self.fallback: np.ndarray = d["fallback"].astype(bool)
        self.final_state: Dict[str, Dict[str, float]] = _pair_dict(d["final_state"])

    def json(self) -> Dict[str, Any]:
        """The object ``dogfight simulate --json`` prints."""
        return {
            "outcome": self.outcome,
            "capture_time": self.capture_time,
            "min_range": self.min_range,
            "min_range_time": self.min_range_time,
            "end_time": self.end_time,
            "started_inside": self.started_inside,
            "stop_detail": self.stop_detail,
            "model": self.model,
            "pursuer": self.laws[0],
            "evader": self.laws[1],
            "dt": self.dt,
            "fallbacks": {who: self.fallbacks(k) for k, who in enumerate(("pursuer", "evader"))},
        }

    def fallbacks(self, player: int) -> Dict[str, Any]:
        """How often player 0 (pursuer) or 1 (evader) used its law's fallback: the number of
        updates and the time of the first (None when none), as the CLI's JSON has it."""
        hits = np.flatnonzero(self.fallback[:, player])
        return {"updates": int(hits.size), "first": float(self.t[hits[0]]) if hits.size else None}

    def columns(self) -> Dict[str, np.ndarray]:
        """The columns of ``dogfight simulate --csv`` (empty cells are NaN)."""
        cols: Dict[str, np.ndarray] = {"t": self.t}
        for i, (p, rows) in enumerate((("p", self.pursuer), ("e", self.evader))):
            for k, name in enumerate(FLIGHT):
                cols[f"{p}_{name}"] = rows[:, k]
            for k, name in enumerate(self.control_names):
                cols[f"{p}_{name}"] = self.controls[:, i, k]
        cols["range"] = self.range
        for i, p in enumerate(("p", "e")):
            cols[f"{p}_time_to_go"] = self.time_to_go[:, i]
            for k in range(4):
                cols[f"{p}_root{k + 1}"] = self.roots[:, i, k]
        return cols

    def __repr__(self) -> str:
        return (
            f"SimulateResult({self.laws[0]} vs {self.laws[1]}: {self.outcome}, "
            f"capture_time={self.capture_time}, min_range={self.min_range:.1f})"
        )


class Extremal:
    """An open-loop minimax extremal found by :func:`dogfight.solve`: ``terminal`` (S1..S7),
    ``duration`` (T), ``residual``, ``iterations``, ``method``, ``folds`` (sign changes of
    det d(start)/d(S, t) along the path), ``conjugate_points``, ``open_loop_saddle``,
    ``verification`` (forward replay and invariants), ``controls`` at the start."""

    def __init__(self, d: Dict[str, Any]):
        self._d = d
        self.terminal: List[float] = list(d["terminal"])
        self.duration: float = d["duration"]
        self.residual: float = d["residual"]
        self.iterations: int = d["iterations"]
        self.method: str = d["method"]
        self.folds: Optional[int] = d["folds"]
        self.conjugate_points: Optional[Dict[str, int]] = d["conjugate_points"]
        self.open_loop_saddle: Optional[bool] = d["open_loop_saddle"]
        self.verification: Optional[Dict[str, Any]] = d["verification"]
        self.controls: Dict[str, Dict[str, float]] = d["controls"]
        self.converged = True

    def json(self) -> Dict[str, Any]:
        """The extremal as the CLI's JSON has it."""
        return {
            "terminal": self.terminal,
            "duration": self.duration,
            "residual": self.residual,
            "iterations": self.iterations,
            "method": self.method,
            "folds": self.folds,
            "conjugate_points": self.conjugate_points,
            "open_loop_saddle": self.open_loop_saddle,
            "verification": self.verification,
            "controls": self.controls,
        }

    def __repr__(self) -> str:
        return f"Extremal(T={self.duration:.9g}, folds={self.folds}, method={self.method!r})"


class SolveResult:
    """What :func:`dogfight.solve` found: ``converged``; when converged the ``extremals``
    (one, or every one with ``all=True``), the ``saddle`` index among them (None when every
    one has passed a fold) and the chosen extremal's fields (``terminal``, ``duration``,
    ``folds``, ``verification``, ...); otherwise ``reason`` and ``message``."""

    def __init__(self, d: Dict[str, Any]):
        self.converged: bool = d["converged"]
        self.seconds: float = d["seconds"]
        self.saddle_rule: str = d["saddle_rule"]
        self.reason: Optional[str] = d.get("reason")
        self.message: Optional[str] = d.get("message")
        self.extremals: List[Extremal] = [Extremal(e) for e in d.get("extremals", [])]
        self.saddle: Optional[int] = d.get("saddle")
        self.extremal: Optional[Extremal] = (
            self.extremals[self.saddle or 0] if self.extremals else None
        )

    def __getattr__(self, name: str) -> Any:
        if name in ("terminal", "duration", "folds", "verification", "residual", "iterations",
                    "method", "controls", "conjugate_points", "open_loop_saddle"):
            e = self.__dict__.get("extremal")
            return None if e is None else getattr(e, name)
        raise AttributeError(name)

    def json(self) -> Dict[str, Any]:
        """The object ``dogfight solve --json`` prints (``seconds`` is wall-clock time)."""
        if not self.converged:
            return {
                "converged": False,
                "reason": self.reason,
                "message": self.message,
                "seconds": self.seconds,
            }
        v = self.extremal.json()
        v["converged"] = True
        v["seconds"] = self.seconds
        v["saddle"] = self.saddle
        v["saddle_rule"] = self.saddle_rule
        v["extremals"] = [e.json() for e in self.extremals]
        return v

    def __repr__(self) -> str:
        if not self.converged:
            return f"SolveResult(converged=False, reason={self.reason!r})"
        return f"SolveResult(T={self.duration:.9g}, folds={self.folds}, extremals={len(self.extremals)})"


class BackwardBatch(dict):
    """:func:`dogfight.backward_batch`'s arrays: ``terminal`` (N, 7), ``duration`` (N,)
    integrated, ``stop`` (N,) stop reasons, ``start`` (N, 2, 6) (pursuer then evader, each x,
    y, z, v, gamma, chi), the invariants ``hamiltonian_max_abs``,
    ``pursuer_hamiltonian_drift``, ``evader_hamiltonian_drift``, ``entered_capture_sphere``
    (NaN where none) and ``rhs_evaluations``, under the sweep's column names."""

    def columns(self) -> Dict[str, np.ndarray]:
        """The columns of ``dogfight sweep backward`` (empty cells are NaN)."""
        n = len(self["duration"])
        cols: Dict[str, np.ndarray] = {"index": np.arange(n, dtype=np.int64)}
        for k in range(7):
            cols[f"s{k + 1}"] = self["terminal"][:, k]
        cols["duration"] = self["duration"]
        cols["stop"] = self["stop"]
        for i, p in enumerate(("p", "e")):
            for k, name in enumerate(START):
                cols[f"{p}_{name}"] = self["start"][:, i, k]
        for k in ("hamiltonian_max_abs", "pursuer_hamiltonian_drift", "evader_hamiltonian_drift",
                  "entered_capture_sphere", "rhs_evaluations"):
            cols[k] = self[k]
        return cols

    def to_pandas(self):
        """The sweep's rows as a pandas DataFrame."""
        return _pandas().DataFrame(self.columns())

    def to_arrow(self):
        """The sweep's rows as a pyarrow Table."""
        pa = _arrow()
        return pa.table({k: pa.array(v) for k, v in self.columns().items()})


CLASS_NAMES = ("inside", "escape", "one", "two", "three", "undefined")
TANGENCY_NAMES = ("", "barrier", "jump", "fold", "cusp")


class CaptureRegion(dict):
    """:func:`dogfight.capture_region`'s grids: axes ``rho``, ``v_r``, ``v_t``; per cell
    (n_rho, n_vr, n_vt): ``class`` (codes of ``CLASS_NAMES``: the number of valid positive
    roots of Eq. 6-95), ``valid_positive``, ``value`` (the smallest valid root, NaN on
    escape), ``capture_margin`` (D <= 0 only), ``tangency`` (codes of ``TANGENCY_NAMES``);
    ``d`` = F_P - F_E, ``forces`` and ``radius``."""

    def columns(self) -> Dict[str, np.ndarray]:
        """Rows in the order of the CLI's ``classification.csv`` (rho, then v_t, then v_r)."""
        order = (0, 2, 1)
        g = np.meshgrid(self["rho"], self["v_r"], self["v_t"], indexing="ij")
        take = lambda a: np.transpose(a, order).reshape(-1)  # noqa: E731
        cls = take(self["class"]).astype(np.int64)
        tan = take(self["tangency"]).astype(np.int64)
        return {
            "rho": take(g[0]),
            "v_r": take(g[1]),
            "v_t": take(g[2]),
            "class": np.array([CLASS_NAMES[c] for c in cls]),
            "valid_positive": take(self["valid_positive"]).astype(np.int64),
            "value": take(self["value"]),
            "capture_margin": take(self["capture_margin"]),
            "tangency": np.array([TANGENCY_NAMES[c] for c in tan]),
        }

    def to_pandas(self):
        """One row per grid cell as a pandas DataFrame."""
        return _pandas().DataFrame(self.columns())

    def to_arrow(self):
        """One row per grid cell as a pyarrow Table."""
        pa = _arrow()
        return pa.table({k: pa.array(v) for k, v in self.columns().items()})


def _is_nan(x: Any) -> bool:
    return isinstance(x, float) and math.isnan(x)
