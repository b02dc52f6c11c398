"""Sweeps from Python: :func:`sweep` runs every combination of a parameter grid of one of the
papers' scenarios on a pool of Rust threads and returns a :class:`SweepTable`."""

from __future__ import annotations

import csv
import json
import os
from typing import Any, Dict, Iterator, List, Mapping, Optional, Sequence, Union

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


def sweep(
    scenario: str,
    grid: Mapping[str, GridValues],
    *,
    jobs: Optional[int] = None,
    seed: Optional[int] = 0,
    duration: Optional[float] = None,
    variant: Optional[str] = None,
    params: Optional[Mapping[str, Any]] = None,
    log_dir: Optional[Union[str, "os.PathLike[str]"]] = None,
    progress: bool = False,
) -> SweepTable:
    """Run scenario ``scenario`` at every combination of ``grid`` and return the table.

    ``grid`` maps a parameter to its values: a sequence (``[1, 2, 5]``, any values ``--set``
    takes) or a ``"start:stop:step"`` range (stop included when on the grid). ``params`` are
    fixed for every run; every run uses ``seed`` (``None``: the scenario's default), so runs
    differ by their parameters only and the table is the same for any ``jobs`` (threads;
    ``None``: every core). ``log_dir`` also logs each run (``run-<index>.mcap``). The GIL is
    released while the Rust pool runs; Ctrl-C stops it and raises ``KeyboardInterrupt``. A run
    that fails (an invalid value, a divergence) is a row with its ``status`` and ``error``;
    an unknown scenario or a malformed grid raises ``ParameterError``.
    """
    if not grid:
        from .errors import ParameterError

        raise ParameterError("a sweep needs at least one grid parameter")
    axes = []
    for key, values in grid.items():
        if isinstance(values, str):
            axes.append((str(key), [values] if ":" in values else [v.strip() for v in values.split(",")]))
        else:
            axes.append((str(key), [_text(v) for v in values]))
    fixed = [(str(k), _text(v)) for k, v in (params or {}).items()]
    columns, rows = _impedance.sweep(
        scenario,
        axes,
        params=fixed,
        jobs=0 if jobs is None else int(jobs),
        seed=seed,
        duration=duration,
        variant=variant,
        log_dir=None if log_dir is None else os.fspath(log_dir),
        progress=progress,
    )
    return SweepTable(columns, json.loads(rows))
