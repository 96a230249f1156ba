"""Type stubs of the Rust extension module ``dogfight._core`` (python/src/*.rs)."""

from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

class Error(ValueError):
    """Bad input to a dogfight solver: a one-line message naming the field and the reason."""

Flights = Sequence[Sequence[float]]

def backward(
    terminal: Sequence[float],
    duration: float,
    model: str = ...,
    clmax: float = ...,
    through_capture_sphere: bool = ...,
    sample_dt: Optional[float] = ...,
) -> Dict[str, Any]: ...
def simulate(
    flights: Flights,
    model: str,
    terminal: Optional[Sequence[float]],
    backward_duration: Optional[float],
    pursuer: str,
    evader: str,
    dt: float,
    max_time: float,
    clmax: float,
) -> Dict[str, Any]: ...
def solve(
    flights: Flights,
    clmax: float,
    all: bool,
    deadline: Optional[float],
    max_iterations: Optional[int],
) -> Dict[str, Any]: ...
def backward_batch(
    terminals: npt.NDArray[np.float64],
    durations: npt.NDArray[np.float64],
    model: str = ...,
    clmax: float = ...,
    threads: Optional[int] = ...,
) -> Dict[str, Any]: ...
def random_terminals(n: int, seed: int = ...) -> npt.NDArray[np.float64]: ...
def capture_region(
    fp: float,
    fe: float,
    radius: float,
    rho: Tuple[float, float, int],
    v_r: Tuple[float, float, int],
    v_t: Tuple[float, float, int],
) -> Dict[str, Any]: ...
def strategies() -> List[Tuple[str, List[str], str]]: ...
def envelope(
    scenario: Union[str, Dict[str, Any]],
    threads: Optional[int] = ...,
) -> Dict[str, Any]:
    """``dogfight envelope`` without the files: keys ``x``, ``y`` (the axes), flat per-cell
    arrays in the order of envelope.csv (x fastest) ``cell_x``, ``cell_y``, ``class``,
    ``value``, ``folds``, ``s`` (N, 7), ``method``, ``wave``, ``reason``, ``capturing_law``,
    ``law_times`` (N, len(laws)), ``losses`` (N, len(laws), 6: pursuer_loss, evader_loss,
    pursuer_time, evader_time, pursuer_fallback, evader_fallback), ``vectogram`` (Eq. 6-95); ``laws``; ``summary`` (the text of
    summary.json)."""

class EnvBatch:
    def __init__(
        self,
        num_envs: int,
        agent: str,
        opponent: Optional[str],
        control_dt: float,
        max_time: float,
        clmax: float,
        durations: Tuple[float, float],
        start: Optional[Flights],
        path: Optional[Tuple[Sequence[float], float]],
        exit_penalty: float,
        autoreset: bool,
        threads: Optional[int],
        acmi_path: Optional[str],
    ) -> None: ...
    def reset(self, seeds: Sequence[Optional[int]], mask: Sequence[bool]) -> npt.NDArray[np.float32]: ...
    def step(
        self, actions: npt.NDArray[np.float64]
    ) -> Tuple[
        npt.NDArray[np.float32],
        npt.NDArray[np.float64],
        npt.NDArray[np.bool_],
        npt.NDArray[np.bool_],
        npt.NDArray[np.bool_],
        npt.NDArray[np.bool_],
    ]: ...
    def step1(self, a0: float, a1: float) -> Tuple[npt.NDArray[np.float32], float, bool, bool, bool]: ...
    def info(
        self,
    ) -> Tuple[
        npt.NDArray[np.float64],
        npt.NDArray[np.float64],
        List[int],
        List[int],
        npt.NDArray[np.float64],
        npt.NDArray[np.float64],
        npt.NDArray[np.float64],
        List[int],
    ]: ...
    def flights(self, j: int) -> Tuple[npt.NDArray[np.float64], float]: ...
    def minimax_action(self, j: int, who: str, t: float) -> Optional[Tuple[float, float]]: ...
