"""The engagement envelope (``dogfight envelope``, issue 16) as NumPy arrays."""

from __future__ import annotations

import json as _json
import os
from typing import Any, Dict, List, Mapping, Optional, Union

import numpy as np

from . import _core
from ._core import Error
from ._results import _Table

Scenario = Union[str, "os.PathLike[str]", Mapping[str, Any]]

#: Each law's losses against the optimal opponent, columns ``NAME_LAW`` of envelope.csv.
LOSS_COLUMNS = (
    "pursuer_loss",
    "evader_loss",
    "pursuer_time",
    "evader_time",
    "pursuer_fallback",
    "evader_fallback",
)

#: The classes of a start, in the order of ``summary.json``.
CLASS_NAMES = ("captured", "late", "inside", "not_captured", "undetermined")


class Envelope(_Table):
    """The standard model's Value (Eqs 3-14..3-19) over a slice of starts: at each start
    (the evader at ``(x[i], y[j])`` ft from the pursuer, heading and height as the
    ``[envelope]`` table says), the time T of the fold-free open-loop minimax extremal
    through it (the backward solution of Chs. IV-VI, Eqs 4-82..4-93, reached by shooting
    from S1..S7 and T), found by warm starts from solved neighbours or a cold solve.

    Per-cell arrays have shape ``(len(y), len(x))`` (row j is ``y[j]``):

    - ``value``: T, s (NaN without an extremal);
    - ``class_`` (also ``self["class"]``): ``captured`` (T <= max_time), ``late``
      (T > max_time), ``inside`` (in the capture sphere), ``not_captured`` (no extremal
      and no law played captures: evidence by play, not a proof), ``undetermined`` (no
      extremal although a law captures: the solver's gap, ``reason`` says why);
    - ``folds`` and ``wave`` (-1 without an extremal), ``s1`` .. ``s7`` (the terminal
      parameters, NaN without), ``s`` (all seven, last axis), ``method`` (``seed``,
      ``warm``, ``continuation``, ``cold``, ``cold_after_play``; empty without), ``reason``,
      ``capturing_law``;
    - ``law_times[name]``: the capture time with both sides flying the comparison law
      ``name`` (the pseudo law of Ch. VII, pure pursuit, ...), NaN where it does not capture
      within max_time; also ``self["law_NAME"]``;
    - ``vectogram``: the vectogram model's closed-form Value from the start (Eq. 6-95 with
      F = k_D V^2 C_Lmax at the start speeds, Eq. 7-6, as the pseudo law takes it), and
      ``vectogram_minus_value``;
    - at the cells of the loss subsample (NaN elsewhere), each law's losses against the
      optimal opponent: ``self["pursuer_loss_NAME"]`` (t_P - Value: the law pursuing the
      optimal evader, NaN where it did not capture within max_time), ``evader_loss_NAME``
      (Value - t_E: the optimal pursuer against the law evading), the capture times
      ``pursuer_time_NAME``, ``evader_time_NAME``, and the share of the optimal side's
      updates that fell back to the pseudo law (no extremal found from the state) in each
      play, ``pursuer_fallback_NAME``, ``evader_fallback_NAME``: where it is not 0 the
      opponent was not optimal throughout.

    ``summary`` is ``summary.json`` as a dict (class shares, methods, gaps, the
    verification; ``timings`` the only part that depends on the machine). ``columns()``,
    ``to_pandas()`` and ``to_arrow()`` give the rows of ``envelope.csv``, x fastest, with
    its column names (empty cells NaN or "")."""

    def __init__(self, d: Dict[str, Any]):
        self.x: np.ndarray = d["x"]
        self.y: np.ndarray = d["y"]
        shape = (len(self.y), len(self.x))
        self.shape = shape
        self.laws: List[str] = list(d["laws"])
        self.summary: Dict[str, Any] = _json.loads(d["summary"])
        self._flat: Dict[str, np.ndarray] = {
            "x": d["cell_x"],
            "y": d["cell_y"],
            "class": np.array(d["class"], dtype=object),
            "value": d["value"],
            "folds": d["folds"],
        }
        for k in range(7):
            self._flat[f"s{k + 1}"] = d["s"][:, k].copy()
        self._flat["method"] = np.array(d["method"], dtype=object)
        self._flat["wave"] = d["wave"]
        self._flat["reason"] = np.array(d["reason"], dtype=object)
        self._flat["capturing_law"] = np.array(d["capturing_law"], dtype=object)
        for k, name in enumerate(self.laws):
            self._flat[f"law_{name}"] = d["law_times"][:, k].copy()
        self._flat["vectogram"] = d["vectogram"]
        self._flat["vectogram_minus_value"] = d["vectogram"] - d["value"]
        for k, name in enumerate(self.laws):
            for m, c in enumerate(LOSS_COLUMNS):
                self._flat[f"{c}_{name}"] = d["losses"][:, k, m].copy()
        self.s: np.ndarray = d["s"].reshape(shape + (7,))
        self.law_times: Dict[str, np.ndarray] = {
            name: self[f"law_{name}"] for name in self.laws
        }

    def __getitem__(self, name: str) -> np.ndarray:
        """A per-cell array by its CSV column name, shape ``(len(y), len(x))``."""
        if name not in self._flat or name in ("x", "y"):
            raise KeyError(name)
        return self._flat[name].reshape(self.shape)

    def __getattr__(self, name: str) -> np.ndarray:
        key = "class" if name == "class_" else name
        flat = self.__dict__.get("_flat", {})
        if key in flat and key not in ("x", "y"):
            return flat[key].reshape(self.shape)
        raise AttributeError(name)

    def keys(self) -> List[str]:
        """The per-cell arrays' names."""
        return [k for k in self._flat if k not in ("x", "y")]

    def columns(self) -> Dict[str, np.ndarray]:
        """The columns of ``envelope.csv``: ``x, y, class, value, folds, s1..s7, method``,
        then ``wave, reason, capturing_law``, ``law_NAME`` per law, ``vectogram``,
        ``vectogram_minus_value``, and per law the six loss columns; a row per start, x fastest. Missing numbers are NaN
        (``folds`` and ``wave`` as floats for that), missing text "" ."""
        out: Dict[str, np.ndarray] = {}
        for k, v in self._flat.items():
            if k in ("folds", "wave"):
                v = np.where(v < 0, np.nan, v.astype(np.float64))
            out[k] = v
        return out

    def share(self, cls: str) -> float:
        """The share of starts of class ``cls`` (as in ``summary["classes"]``)."""
        if cls not in CLASS_NAMES:
            raise Error(f"cls: must be one of {', '.join(CLASS_NAMES)}, got {cls!r}")
        return float(np.mean(self._flat["class"] == cls))

    def __repr__(self) -> str:
        c = self.summary["classes"]
        return (
            f"Envelope({len(self.x)} x {len(self.y)} starts, laws {self.laws}, captured "
            f"{100 * c['captured']['share']:.1f} %, undetermined "
            f"{100 * c['undetermined']['share']:.1f} %)"
        )


def envelope(scenario: Scenario, threads: Optional[int] = None) -> Envelope:
    """The engagement envelope of ``dogfight envelope --scenario FILE`` (issue 16):
    the standard model's Value over a slice of starts, each start's class, extremal
    (S1..S7, folds, method), each comparison law's capture time and the vectogram
    model's closed-form Value (Eq. 6-95), with the verification of ``summary.json``.

    ``scenario``: the path of a TOML file with an ``[envelope]`` table, or a dict of the
    same tables (``{"envelope": {...}, "pursuer": {"k_t": 20.0}}``); it is validated as
    the command line validates it, and bad input raises :class:`dogfight.Error` (a
    ``ValueError``) with the command line's one-line message. ``threads``: the worker
    threads (default all cores); the results do not depend on it. The GIL is released
    while it solves."""
    if threads is not None and (
        isinstance(threads, bool) or not isinstance(threads, (int, np.integer))
    ):
        raise Error(f"threads: must be a positive integer, got {threads!r}")
    if threads is not None and threads < 1:
        raise Error("threads: must be at least 1")
    if isinstance(scenario, os.PathLike):
        scenario = os.fspath(scenario)
    return Envelope(_core.envelope(scenario, None if threads is None else int(threads)))
