"""Type stubs of the Python module ``fosmc`` (see the docstrings of the functions)."""

import os
from typing import Any, Callable, Dict, List, Mapping, Optional, TypedDict, Union

import numpy as np
import numpy.typing as npt

from . import _native as _native

Spec = Union[str, os.PathLike[str], Mapping[str, Any]]

TRAJECTORY_COLUMNS: List[str]

class MetricsRow(TypedDict):
    method: str
    trial: int
    joint: int
    max_abs_e: float
    max_abs_de: float
    rmse_e: float
    tv_u: float
    hf_rms_u: float

class Divergence(TypedDict):
    trial: int
    time: float

class RunResult(TypedDict):
    method: str
    metrics: List[MetricsRow]
    trajectory: Dict[str, npt.NDArray[Any]]
    diverged: Optional[Divergence]

class SweepRun(TypedDict):
    run: int
    method: str
    values: Dict[str, Any]
    config: Dict[str, Any]

def run(config: Mapping[str, Any]) -> RunResult: ...
def sweep_runs(spec: Spec) -> List[SweepRun]: ...
def sweep(
    spec: Spec,
    client: Any = None,
    out: Union[str, os.PathLike[str], None] = None,
    *,
    threads: int = 0,
    batch_size: Optional[int] = None,
    progress: Optional[Callable[[int, int], None]] = None,
) -> List[Dict[str, Any]]: ...
