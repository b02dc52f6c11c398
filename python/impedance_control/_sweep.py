"""Sweeps from Python: :func:`sweep` runs every combination of a parameter grid of one of the
papers' scenarios on a pool of Rust threads (``backend="threads"``) or as chunks of runs on a
Ray cluster (``backend="ray"``), and returns a :class:`SweepTable`."""

from __future__ import annotations

import csv
import json
import logging
import math
import operator
import os
import sys
import time
from typing import Any, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _impedance

__all__ = ["sweep", "SweepTable"]

GridValues = Union[str, Sequence[Any]]


class SweepTable:
    """A sweep's results: one row per run, in grid order (the first parameter varies slowest).

    Columns: the grid's parameters, the run's scalar metrics (nested ones as ``a.b``, lists as
    JSON text), ``status`` (``ok``, ``invalid``, ``diverged``, ``interrupted``, ``failed``)
    and ``error`` (``None`` for a run that completed). ``table["k_t"]`` is a column (a float64
    array when every value is a number or missing, NaN where missing; else a list);
    ``table.rows`` the rows as dicts; ``to_pandas()`` a ``DataFrame`` (pandas needed);
    ``to_csv(path)`` the same CSV as ``impedance sweep --out``.
    """

    def __init__(self, columns: List[str], rows: List[List[Any]]) -> None:
        self.columns = list(columns)
        self._rows = rows

    def __len__(self) -> int:
        return len(self._rows)

    def __iter__(self) -> Iterator[Dict[str, Any]]:
        return iter(self.rows)

    def __repr__(self) -> str:
        ok = sum(1 for r in self.rows if r["status"] == "ok")
        return f"SweepTable({len(self)} runs, {ok} ok, columns={self.columns!r})"

    @property
    def rows(self) -> List[Dict[str, Any]]:
        """Every row as ``{column: value}``."""
        return [dict(zip(self.columns, r)) for r in self._rows]

    def __getitem__(self, column: str) -> Any:
        if column not in self.columns:
            raise KeyError(f"no column {column!r} (columns: {', '.join(self.columns)})")
        i = self.columns.index(column)
        values = [r[i] for r in self._rows]
        if all(v is None or (isinstance(v, (int, float)) and not isinstance(v, bool)) for v in values):
            return np.array([np.nan if v is None else float(v) for v in values], dtype=np.float64)
        return values

    def to_pandas(self) -> Any:
        """The table as a ``pandas.DataFrame`` (raises ``ImportError`` without pandas)."""
        import pandas as pd  # type: ignore[import-untyped,import-not-found,unused-ignore]

        return pd.DataFrame(self._rows, columns=self.columns)

    def to_csv(self, path: Union[str, "os.PathLike[str]"]) -> None:
        """Write the table as CSV (empty cells for missing values)."""
        with open(path, "w", newline="", encoding="utf-8") as f:
            w = csv.writer(f)
            w.writerow(self.columns)
            for r in self._rows:
                w.writerow(["" if v is None else v for v in r])


def _text(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return ",".join(_text(v) for v in value)
    return str(value)



def _integer(name: str, value: Any, low: int, high: Optional[int], expected: str) -> Optional[int]:
    """``value`` as an ``int`` within ``[low, high]`` (numpy integers too), ``None`` kept;
    anything else raises ``ParameterError`` naming ``name``."""
    from .errors import ParameterError

    if value is None:
        return None
    try:
        if isinstance(value, bool) or type(value).__name__ in ("bool", "bool_"):
            raise TypeError
        n = operator.index(value)
    except TypeError:
        raise ParameterError(f"`{name}` must be {expected}, got {value!r}") from None
    if n < low or (high is not None and n > high):
        raise ParameterError(f"`{name}` must be {expected}, got {value!r}")
    return n

def sweep(
    scenario: str,
    grid: Mapping[str, GridValues],
    *,
    backend: str = "threads",
    jobs: Optional[int] = None,
    seed: Optional[int] = 0,
    duration: Optional[float] = None,
    variant: Optional[str] = None,
    params: Optional[Mapping[str, Any]] = None,
    log_dir: Optional[Union[str, "os.PathLike[str]"]] = None,
    topics: Optional[Sequence[str]] = None,
    progress: bool = False,
    physics: Optional[str] = None,
) -> SweepTable:
    """Run scenario ``scenario`` at every combination of ``grid`` and return the table.

    ``grid`` maps a parameter to its values: a sequence (``[1, 2, 5]``, any values ``--set``
    takes) or a ``"start:stop:step"`` range (stop included when on the grid). ``params`` are
    fixed for every run; every run uses ``seed`` (``None``: the scenario's default), so runs
    differ by their parameters only and the table is the same for any ``jobs`` and backend.
    ``log_dir`` also logs each run (``run-<index>.mcap``; with Ray, on the node that ran it),
    ``topics`` only those topics and those below them (``["/ee/pose", "/wrench"]``).

    ``backend="threads"``: the Rust pool in this process, ``jobs`` threads (``None``: every
    core), the GIL released. ``backend="ray"``: chunks of runs as Ray tasks (each chunk at
    least ≈ 100 ms of work, run by the Rust pool of the worker, one thread per task's CPU); on
    the cluster of an earlier ``ray.init(address=...)``, or a local one started here; ``jobs``
    is then the number of chunks in flight (``None``: the cluster's CPUs). Workers need this
    package: ``ray.init(runtime_env={"pip": ["impedance-control"]})`` (or the wheel's path).

    ``physics`` runs every run on that engine, ``"core"`` or ``"rapier"`` (``None``: the
    scenario's default; ``backend`` is where the runs run, ``physics`` what integrates them).

    Ctrl-C stops the sweep (Ray: cancels its tasks) and raises ``KeyboardInterrupt``. A run
    that fails (an invalid value, a divergence) is a row with its ``status`` and ``error``; an
    unknown scenario, backend or a malformed grid raises ``ParameterError``.
    """
    from .errors import ParameterError

    if not grid:
        raise ParameterError("a sweep needs at least one grid parameter")
    axes = []
    for key, values in grid.items():
        if isinstance(values, str):
            axes.append((str(key), [values] if ":" in values else [v.strip() for v in values.split(",")]))
        else:
            axes.append((str(key), [_text(v) for v in values]))
    fixed = [(str(k), _text(v)) for k, v in (params or {}).items()]
    if duration is not None and not (duration > 0 and math.isfinite(duration)):
        raise ParameterError("`duration` must be positive [s]")
    jobs = _integer("jobs", jobs, 1, None, "a positive integer or None (every core)")
    seed = _integer("seed", seed, 0, 2**64 - 1, "an integer from 0 to 2**64 - 1 or None")
    if backend == "threads":
        columns, rows = _impedance.sweep(
            scenario,
            axes,
            params=fixed,
            jobs=0 if jobs is None else jobs,
            seed=seed,
            duration=duration,
            variant=variant,
            log_dir=None if log_dir is None else os.fspath(log_dir),
            topics=None if topics is None else list(topics),
            progress=progress,
            physics=physics,
        )
    elif backend == "ray":
        if topics is not None and log_dir is None:
            raise ParameterError("`topics` chooses what `log_dir` logs: give `log_dir` too")
        columns, rows = _ray_sweep(scenario, axes, fixed, jobs, seed, duration, variant, log_dir, None if topics is None else list(topics), progress, physics)
    else:
        raise ParameterError(f"backend must be 'threads' or 'ray', got {backend!r}")
    return SweepTable(columns, json.loads(rows))


Outcome = Tuple[Optional[str], Optional[str], Optional[str]]


def _chunk(scenario: str, runs: List[List[Tuple[str, str]]], seed: Optional[int], duration: Optional[float], variant: Optional[str], log_dir: Optional[str], topics: Optional[List[str]], first: int, physics: Optional[str]) -> List[Outcome]:
    """One Ray task: a chunk of runs on this worker's Rust pool (one thread per CPU it holds)."""
    import ray  # type: ignore[import-not-found,unused-ignore]

    from impedance_control import _impedance as ext

    held = ray.get_runtime_context().get_assigned_resources()  # type: ignore[no-untyped-call,unused-ignore]
    cpus = max(1, int(held.get("CPU", 1)))
    return list(ext.batch(scenario, runs, jobs=cpus, seed=seed, duration=duration, variant=variant, log_dir=log_dir, topics=topics, first_index=first, physics=physics))


def _ray_sweep(
    scenario: str,
    axes: List[Tuple[str, List[str]]],
    fixed: List[Tuple[str, str]],
    jobs: Optional[int],
    seed: Optional[int],
    duration: Optional[float],
    variant: Optional[str],
    log_dir: Optional[Union[str, "os.PathLike[str]"]],
    topics: Optional[List[str]],
    progress: bool,
    physics: Optional[str],
) -> Tuple[List[str], str]:
    try:
        import ray  # type: ignore[import-not-found,unused-ignore]
    except ImportError as e:  # pragma: no cover - depends on the environment
        from .errors import ParameterError

        raise ParameterError("backend='ray' needs Ray: pip install 'ray>=2.9'") from e
    points = _impedance.sweep_points(axes, params=fixed)
    # One run here first: it checks the scenario and sizes the chunks (≥ ~100 ms of work each).
    t0 = time.perf_counter()
    first = _impedance.batch(scenario, points[:1], jobs=1, seed=seed, duration=duration, variant=variant, log_dir=None if log_dir is None else os.fspath(log_dir), topics=topics, first_index=0, physics=physics)
    per_run = max(time.perf_counter() - t0, 1e-4)
    if not ray.is_initialized():
        ray.init(logging_level=logging.ERROR, log_to_driver=False)
    cpus = max(1, int(ray.cluster_resources().get("CPU", 1)))
    rest = points[1:]
    size = max(1, math.ceil(0.1 / per_run), math.ceil(len(rest) / (4 * cpus)) if rest else 1)
    chunks = [(1 + i, rest[i : i + size]) for i in range(0, len(rest), size)]
    task = ray.remote(num_cpus=1)(_chunk)
    in_flight = cpus if jobs is None else max(1, int(jobs))
    outcomes: Dict[int, List[Outcome]] = {0: list(first)}
    pending: Dict[Any, int] = {}
    queue = list(chunks)
    done_runs = 1
    started = time.perf_counter()
    logs = None if log_dir is None else os.fspath(log_dir)
    try:
        while queue or pending:
            while queue and len(pending) < in_flight:
                start, runs = queue.pop(0)
                pending[task.remote(scenario, runs, seed, duration, variant, logs, topics, start, physics)] = start
            ready, _ = ray.wait(list(pending), num_returns=1)
            for ref in ready:
                start = pending.pop(ref)
                outcomes[start] = ray.get(ref)
                done_runs += len(outcomes[start])
            if progress:
                rate = done_runs / max(time.perf_counter() - started, 1e-9)
                print(f"\r  {done_runs}/{len(points)} runs  {rate:.1f} runs/s  ETA {(len(points) - done_runs) / max(rate, 1e-9):.0f} s   ", end="", flush=True, file=sys.stderr)
    except KeyboardInterrupt:
        for ref in pending:
            ray.cancel(ref, force=True)
        raise
    if progress:
        print(file=sys.stderr)
    ordered: List[Outcome] = [o for start in sorted(outcomes) for o in outcomes[start]]
    return _impedance.sweep_table(axes, ordered)
