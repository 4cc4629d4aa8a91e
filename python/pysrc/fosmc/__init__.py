"""fosmc — fractional-order iterative sliding-mode control of a two-link arm, from Python.

The numbers come from the same Rust code as the ``fosmc`` command (``fosmc reproduce``, ``fosmc sweep``),
with the GIL released while it computes:

- :func:`run` — one method's tracking experiment: per-trial metrics rows and the trajectory as numpy arrays.
- :func:`sweep_runs` — the runs a sweep spec expands to (stable ids, complete configurations).
- :func:`sweep` — a whole sweep, on all local cores or on a Dask cluster; rows exactly as in ``runs.csv``.

Bad input raises :class:`ValueError` with the message the command line prints.
"""

from __future__ import annotations

import math
import os
from typing import Any, Callable, Dict, List, Mapping, Optional, Union

import numpy as np

from . import _native

__all__ = ["run", "sweep_runs", "sweep", "TRAJECTORY_COLUMNS"]

#: Columns of the trajectory, as in the trajectory CSV files of ``fosmc reproduce``.
TRAJECTORY_COLUMNS: List[str] = list(_native.TRAJECTORY_COLUMNS)

Spec = Union[str, "os.PathLike[str]", Mapping[str, Any]]


def _spec(spec: Spec) -> "_native.Sweep":
    if isinstance(spec, Mapping):
        return _native.Sweep(dict(spec))
    return _native.Sweep(os.fspath(spec))


def run(config: Mapping[str, Any]) -> Dict[str, Any]:
    """Run one method's tracking experiment.

    ``config`` holds any field of ``fosmc reproduce``'s TOML configuration as nested dicts
    (``{"trials": 3, "controller": {"beta": 0.6}, "plant": {"disturbance": {"enabled": False}}}``) plus
    ``"method"`` (or ``"methods"`` with exactly one name, as in the ``config`` of :func:`sweep_runs`).

    Returns a dict with ``"method"``; ``"metrics"``, a list of rows ``{"method", "trial", "joint",
    "max_abs_e", "max_abs_de", "rmse_e", "tv_u", "hf_rms_u"}`` as in ``metrics.csv``; ``"trajectory"``,
    a dict of numpy arrays named by :data:`TRAJECTORY_COLUMNS` (``trial`` as int64, the rest float64;
    every sample of every finished trial); and ``"diverged"``, ``None`` or ``{"trial", "time"}`` when a
    state or torque became non-finite (the trials before it are returned).
    """
    result = _native.run(dict(config))
    trajectory = {}
    for name, raw in result["trajectory"].items():
        column = np.frombuffer(raw, dtype="<f8")
        trajectory[name] = column.astype(np.int64) if name == "trial" else column
    result["trajectory"] = trajectory
    return result


def sweep_runs(spec: Spec) -> List[Dict[str, Any]]:
    """The runs of a sweep spec (a TOML file path, or a dict with the file's structure).

    Each run is ``{"run": id, "method": name, "values": {axis path: value}, "config": dict}``, in id
    order; ``config`` is the run's complete configuration (``run(config)`` computes its metrics).
    """
    return _spec(spec).runs()


def _batches(ids: List[int], size: int) -> List[List[int]]:
    return [ids[i : i + size] for i in range(0, len(ids), size)]


def _dask_batch(payloads: List[str]) -> List[str]:
    """A Dask task: compute the runs of ``payloads`` on the worker; their ``runs.csv`` blocks."""
    return _native.run_payloads(payloads)


def _on_dask(
    sw: "_native.Sweep",
    client: Any,
    pending: List[int],
    append: Callable[[str], None],
    batch_size: Optional[int],
    progress: Optional[Callable[[int, int], None]],
    done: int,
) -> None:
    from distributed import as_completed

    if not pending:
        return
    if batch_size is None:
        workers = max(1, len(client.scheduler_info().get("workers", {})))
        batch_size = max(1, min(64, math.ceil(len(pending) / (4 * workers))))
    batches = _batches(pending, batch_size)
    futures = client.map(_dask_batch, [sw.payloads(b) for b in batches], pure=True)
    total = sw.run_count()
    for future in as_completed(futures):
        for block in future.result():
            append(block)
            done += 1
        if progress is not None:
            progress(done, total)
        future.release()


def sweep(
    spec: Spec,
    client: Any = None,
    out: Union[str, "os.PathLike[str]", None] = None,
    *,
    threads: int = 0,
    batch_size: Optional[int] = None,
    progress: Optional[Callable[[int, int], None]] = None,
) -> List[Dict[str, Any]]:
    """Run a sweep and return its rows, exactly as in ``runs.csv``.

    ``spec`` is a TOML file path or a dict of the same structure. Without ``client`` the runs go to all
    local cores (``threads`` to limit them), in Rust. With ``client`` a ``distributed.Client`` they are
    mapped over its cluster in batches of ``batch_size`` runs (default: about four batches per worker,
    at most 64 runs each); a batch lost with its worker is recomputed by Dask, and each run is written
    once. With ``out`` the rows go to ``out/runs.csv`` (and ``out/summary.md``, ``out/sweep.toml``) as
    ``fosmc sweep --config spec --out out`` writes them, byte for byte, resuming a directory left by an
    interrupted sweep; the PNG maps come from ``fosmc sweep`` (run on the finished directory, it computes
    nothing and draws them). ``progress(done, total)`` is called after every batch (Dask only).

    Each row is a dict with the keys of the header: ``run``, ``method``, one per axis path, ``trial``,
    ``joint``, ``max_abs_e``, ``max_abs_de``, ``rmse_e``, ``tv_u``, ``hf_rms_u``, ``diverged_at``; empty
    cells are ``None``.
    """
    sw = _spec(spec)
    if client is None:
        text = sw.run_local(None if out is None else os.fspath(out), threads)
        return sw.rows(text)
    if out is not None:
        store = _native.Store(sw, os.fspath(out))
        finished = set(store.finished())
        pending = [i for i in range(sw.run_count()) if i not in finished]
        _on_dask(sw, client, pending, store.append, batch_size, progress, len(finished))
        return sw.rows(store.finish(sw))
    blocks: Dict[int, str] = {}

    def keep(block: str) -> None:
        blocks[int(block.split(",", 1)[0])] = block

    _on_dask(sw, client, list(range(sw.run_count())), keep, batch_size, progress, 0)
    text = sw.header() + "\n" + "".join(blocks[i] for i in sorted(blocks))
    return sw.rows(text)
