"""dogfight: the three-dimensional two-aircraft pursuit-evasion differential game of
S.M.D. Williamson-Noble, *Toward a Differential Game Solution to a Practical Two-Aircraft
Pursuit-Evasion Problem in Three-Dimensional Space* (AFIT GA/MC/71-5, 1971), in Python.

Solvers (NumPy results with the field names of the ``dogfight`` command line's JSON and CSV):

- :func:`backward`: open-loop minimax paths from the terminal parameters S1..S7 (Ch. IV-VI);
- :func:`simulate`: forward engagements of feedback laws (Ch. VII);
- :func:`solve`: the minimax extremal through a given start, by shooting (Ch. IV, VIII);
- :func:`backward_batch`: many backward paths at once, in parallel (``sweep backward``);
- :func:`capture_region`: the vectogram game of kind over a grid (Eq. 6-95);
- :func:`envelope`: the standard model's Value over a slice of starts (``dogfight envelope``).

Environments (registered with Gymnasium on import): ``gymnasium.make(
"dogfight/PursuitEvasion-v0")`` and its native vector form, and the PettingZoo
:func:`dogfight.envs.parallel_env`. Units: ft, s, rad.
"""

from ._core import Error
from ._thesis import THESIS_RUNS
from ._envelope import Envelope, envelope
from ._api import (
    backward,
    backward_batch,
    capture_region,
    random_terminals,
    simulate,
    solve,
    strategies,
)
from ._results import (
    BackwardBatch,
    BackwardResult,
    CaptureRegion,
    Extremal,
    SimulateResult,
    SolveResult,
)

__all__ = [
    "Error",
    "THESIS_RUNS",
    "backward",
    "backward_batch",
    "capture_region",
    "envelope",
    "Envelope",
    "random_terminals",
    "simulate",
    "solve",
    "strategies",
    "BackwardBatch",
    "BackwardResult",
    "CaptureRegion",
    "Extremal",
    "SimulateResult",
    "SolveResult",
]


def _register() -> None:
    """Registers ``dogfight/PursuitEvasion-v0`` with Gymnasium (once)."""
    import gymnasium

    if "dogfight/PursuitEvasion-v0" not in gymnasium.registry:
        gymnasium.register(
            id="dogfight/PursuitEvasion-v0",
            entry_point="dogfight.envs:PursuitEvasionEnv",
            vector_entry_point="dogfight.envs:PursuitEvasionVectorEnv",
        )


_register()
