"""Scenario runs from Python: :func:`run`, :class:`Result`, and MCAP logs as numpy arrays."""

from __future__ import annotations

import json
import os
import shutil
import tempfile
import warnings
import weakref
from pathlib import Path
from typing import Any, Dict, List, Optional, Union

import numpy as np

from . import _impedance
from .errors import DivergedError, RunHealthWarning, TruncatedLogWarning

__all__ = ["Result", "run", "scenarios", "describe", "read_log"]

Log = Dict[str, Dict[str, Any]]


def _column(values: List[Any]) -> Any:
    """A numpy array when the values are numbers (or equal-length lists of numbers), else the list."""
    if not values:
        return np.zeros(0)
    first = values[0]
    if isinstance(first, bool) and all(isinstance(v, bool) for v in values):
        return np.array(values, dtype=bool)
    if isinstance(first, (int, float)) and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
        return np.array(values, dtype=np.float64)
    if isinstance(first, list) and all(isinstance(v, list) and len(v) == len(first) for v in values):
        if all(isinstance(x, (int, float)) and not isinstance(x, bool) for v in values for x in v):
            return np.array(values, dtype=np.float64)
    return values


def read_log(path: Union[str, os.PathLike[str]]) -> Log:
    """Read an MCAP log written by the simulator into ``{topic: {field: array}}``.

    Each topic has ``"log_time"`` (seconds) and one entry per JSON field of its messages:
    numbers become ``(n,)`` float64 arrays, equal-length number lists ``(n, k)`` arrays, booleans
    bool arrays; anything else (nested objects such as ``/tf``) stays a list.

    A truncated file (a run killed before it finalised its log: ``<name>.partial-<pid>-<n>``)
    gives every message of its complete chunks and a :class:`TruncatedLogWarning` saying how
    many were recovered.
    """
    messages, note = _impedance.read_log(os.fspath(path))
    if note is not None:
        warnings.warn(f"{os.fspath(path)}: {note}", TruncatedLogWarning, stacklevel=2)
    grouped: Dict[str, List[Any]] = {}
    times: Dict[str, List[float]] = {}
    for topic, time, text in messages:
        grouped.setdefault(topic, []).append(json.loads(text))
        times.setdefault(topic, []).append(time)
    out: Log = {}
    for topic, rows in grouped.items():
        keys: List[str] = []
        for r in rows:
            for k in r:
                if k not in keys:
                    keys.append(k)
        table: Dict[str, Any] = {"log_time": np.array(times[topic], dtype=np.float64)}
        for k in keys:
            table[k] = _column([r.get(k) for r in rows])
        out[topic] = table
    return out


class Result:
    """The outcome of :func:`run`: ``metrics`` (the same dict as ``impedance run NAME --json``)
    and ``log`` (the primary run's MCAP log as arrays, read on first access)."""

    def __init__(self, metrics: Dict[str, Any], log_path: Optional[Path] = None, log: Optional[Log] = None) -> None:
        self.metrics: Dict[str, Any] = metrics
        self.log_path: Optional[Path] = log_path
        self._log: Optional[Log] = log

    @property
    def log(self) -> Log:
        """``{topic: {field: numpy array}}`` of the primary run (see :func:`read_log`)."""
        if self._log is None:
            if self.log_path is None:
                raise ValueError("this result has no log (run with log=True or out=...)")
            self._log = read_log(self.log_path)
        return self._log

    @classmethod
    def from_mcap(cls, path: Union[str, os.PathLike[str]]) -> "Result":
        """A result from a log written earlier (``metrics`` is empty: the log holds the signals)."""
        p = Path(path)
        log = read_log(p)
        return cls({}, p, log)

    def __repr__(self) -> str:
        name = self.metrics.get("scenario", "?")
        return f"Result(scenario={name!r}, metrics={len(self.metrics)} keys, log={str(self.log_path) if self.log_path else None})"


def _cli_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple, np.ndarray)):
        return ",".join(_cli_value(x) for x in list(v))
    return str(v)


def run(
    name: str,
    *,
    out: Optional[Union[str, os.PathLike[str]]] = None,
    duration: Optional[float] = None,
    seed: Optional[int] = None,
    log: bool = True,
    **params: Any,
) -> Result:
    """Run one of the papers' scenarios (``impedance.scenarios()``) with parameter overrides.

    ``params`` are the scenario's parameters (``describe(name)["params"]``); lists become the
    CLI's comma-separated values. ``out`` keeps the MCAP log there; otherwise, with ``log=True``,
    it goes to a temporary file that lives as long as the result.
    """
    tmpdir: Optional[str] = None
    path: Optional[Path]
    if out is not None:
        path = Path(out)
    elif log:
        tmpdir = tempfile.mkdtemp(prefix="impedance-")
        path = Path(tmpdir) / f"{name}.mcap"
    else:
        path = None
    sets = [(k, _cli_value(v)) for k, v in params.items()]
    try:
        text = _impedance.run_scenario(name, sets, out=None if path is None else os.fspath(path), duration=duration, seed=seed)
    except DivergedError as e:
        # The diverged run's log is finalised and kept (also a temporary one): it shows why.
        e.log_path = path if path is not None and path.exists() else None
        raise
    except BaseException:
        if tmpdir is not None:
            shutil.rmtree(tmpdir, ignore_errors=True)
        raise
    result = Result(json.loads(text), path)
    for w in result.metrics.get("warnings", []):
        warnings.warn(f"{name}: {w}", RunHealthWarning, stacklevel=2)
    if tmpdir is not None:
        weakref.finalize(result, shutil.rmtree, tmpdir, True)
    return result


def scenarios() -> List[str]:
    """Names of the papers' scenarios."""
    return list(_impedance.scenarios_list())


def describe(name: str) -> Dict[str, Any]:
    """A scenario's paper, summary, default duration and parameters (key, default, help)."""
    return dict(_impedance.describe(name))
