"""Scenario runs from Python: :func:`run`, :class:`Result`, and MCAP logs as numpy arrays."""

from __future__ import annotations

import json
import os
import shutil
import tempfile
import warnings
import weakref
from pathlib import Path
from typing import Any, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _impedance
from .errors import DivergedError, LogError, RunHealthWarning, TruncatedLogWarning

__all__ = ["Result", "run", "scenarios", "describe", "read_log"]

Log = Mapping[str, Dict[str, Any]]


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


class LazyLog(Mapping[str, Dict[str, Any]]):
    """A log's topics, each decoded into its arrays on first access (a run's log holds tens
    of topics; a figure or a check reads a few of them)."""

    def __init__(self, raw: Dict[str, Tuple[List[float], str]]) -> None:
        self._raw = raw
        self._decoded: Dict[str, Dict[str, Any]] = {}

    def __getitem__(self, topic: str) -> Dict[str, Any]:
        table = self._decoded.get(topic)
        if table is None:
            times, text = self._raw[topic]
            rows: List[Any] = json.loads(text)
            if not all(isinstance(r, dict) for r in rows):
                raise LogError(f"topic {topic!r}: a message is not a JSON object")
            keys: Dict[str, None] = {}
            for r in rows:
                keys.update(dict.fromkeys(r))
            table = {"log_time": np.array(times, dtype=np.float64)}
            for k in keys:
                # A field of the message named like a column of ours keeps its value under
                # "message.<name>"; the column stays the log's own time.
                name = f"message.{k}" if k == "log_time" else k
                table[name] = _column([r.get(k) for r in rows])
            self._decoded[topic] = table
        return table

    def __iter__(self) -> Iterator[str]:
        return iter(self._raw)

    def __len__(self) -> int:
        return len(self._raw)

    def __repr__(self) -> str:
        return f"LazyLog({', '.join(self._raw)})"


def read_log(path: Union[str, os.PathLike[str]]) -> Log:
    """Read an MCAP log written by the simulator into ``{topic: {field: array}}``.

    Each topic has ``"log_time"`` (seconds; a message field of that name is kept as
    ``"message.log_time"``) and one entry per JSON field of its messages:
    numbers become ``(n,)`` float64 arrays, equal-length number lists ``(n, k)`` arrays, booleans
    bool arrays; anything else (nested objects such as ``/tf``) stays a list. The file is read
    at once; a topic's arrays are built when it is first looked up.

    A truncated file (a run killed before it finalised its log: ``<name>.partial-<pid>-<n>``)
    gives every message of its complete chunks and a :class:`TruncatedLogWarning` saying how
    many were recovered.
    """
    topics, note = _impedance.read_log(os.fspath(path))
    if note is not None:
        warnings.warn(f"{os.fspath(path)}: {note}", TruncatedLogWarning, stacklevel=2)
    return LazyLog({topic: (times, text) for topic, times, text in topics})


class Result:
    """The outcome of :func:`run`: ``metrics`` (the same dict as ``impedance run NAME --json``)
    and ``log`` (the primary run's MCAP log as arrays, read on first access)."""

    def __init__(
        self,
        metrics: Dict[str, Any],
        log_path: Optional[Path] = None,
        log: Optional[Log] = None,
        out_dir: Optional[Path] = None,
    ) -> None:
        self.metrics: Dict[str, Any] = metrics
        self.log_path: Optional[Path] = log_path
        self.out_dir: Optional[Path] = out_dir
        self._log: Optional[Log] = log

    @property
    def manifest(self) -> Dict[str, Any]:
        """``out_dir/manifest.json``: ``runs`` (each ``id``, ``log``, ``parameters``,
        ``metrics``), the scenario's ``parameters`` and ``metrics``."""
        if self.out_dir is None:
            raise ValueError("this result has no output folder (run with out_dir=...)")
        with open(self.out_dir / "manifest.json", encoding="utf-8") as f:
            data: Dict[str, Any] = json.load(f)
        return data

    def run_log(self, run_id: str) -> Log:
        """The log of run ``run_id`` of the output folder (see :attr:`manifest`)."""
        ids = [r["id"] for r in self.manifest["runs"]]
        if run_id not in ids:
            raise KeyError(f"no run {run_id!r}; runs: {', '.join(ids)}")
        assert self.out_dir is not None
        return read_log(self.out_dir / f"{run_id}.mcap")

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


def gain_guidance(name: str, **params: Any) -> Dict[str, Any]:
    """Gain guidance for a scenario's Cartesian impedance, as ``impedance check-gains`` prints it:
    ``axes`` (six dicts: ``axis``, ``mass``, ``damping``, ``stiffness``, ``stable_below``,
    ``well_sampled_up_to``, ``overshoot_free_up_to``, ``damping_too_large``, ``stable``,
    ``passive``, ``findings``), ``law``, ``dt`` and ``mass_source``; ``params`` as :func:`run`
    takes them. Scenarios without a Cartesian impedance raise :class:`ParameterError`."""
    return _impedance.gain_guidance(name, [(k, _cli_value(v)) for k, v in params.items()])


def run(
    name: str,
    *,
    out: Optional[Union[str, os.PathLike[str]]] = None,
    out_dir: Optional[Union[str, os.PathLike[str]]] = None,
    variant: Optional[str] = None,
    duration: Optional[float] = None,
    seed: Optional[int] = None,
    log: bool = True,
    topics: Optional[Sequence[str]] = None,
    physics: Optional[str] = None,
    **params: Any,
) -> Result:
    """Run one of the papers' scenarios (``impedance_control.scenarios()``) with parameter overrides.

    ``params`` are the scenario's parameters (``describe(name)["params"]``); lists become the
    CLI's comma-separated values; ``variant`` starts from a named parameter set
    (``describe(name)["variants"]``). ``out`` keeps the primary run's MCAP log there;
    ``out_dir`` keeps every run's log and ``manifest.json`` in that folder
    (:attr:`Result.manifest`, :meth:`Result.run_log`); otherwise, with ``log=True``, the
    primary run's log goes to a temporary file that lives as long as the result. ``topics``
    logs only those topics and the ones below each (``["/ee/pose", "/wrench/contact"]``;
    ``/ee/pose`` includes ``/ee/pose/arm1``; ``docs/logs.md``): the run is the same, its logs
    smaller. A name that is no topic of the log raises :class:`ParameterError`. ``physics``
    chooses the engine that integrates the arms, ``"core"`` or ``"rapier"`` (the CLI's
    ``--backend``; ``None``: the scenario's default, the fastest that runs it); the metrics'
    ``backend`` says which ran.
    """
    if isinstance(topics, str):
        raise TypeError("topics= is a list of topic names, e.g. ['/ee/pose'], not one string")
    if out is not None and out_dir is not None:
        raise ValueError("give one of out= (the primary run's log) and out_dir= (every run's), not both")
    tmpdir: Optional[str] = None
    path: Optional[Path]
    folder = Path(out_dir) if out_dir is not None else None
    if folder is not None:
        path = None
    elif out is not None:
        path = Path(out)
    elif log:
        tmpdir = tempfile.mkdtemp(prefix="impedance-")
        path = Path(tmpdir) / f"{name}.mcap"
    else:
        path = None
    sets = [(k, _cli_value(v)) for k, v in params.items()]
    try:
        text = _impedance.run_scenario(
            name,
            sets,
            out=None if path is None else os.fspath(path),
            out_dir=None if folder is None else os.fspath(folder),
            variant=variant,
            duration=duration,
            seed=seed,
            topics=None if topics is None else list(topics),
            physics=physics,
        )
    except DivergedError as e:
        # The diverged run's log is finalised and kept (also a temporary one): it shows why.
        e.log_path = path if path is not None and path.exists() else None
        raise
    except BaseException:
        if tmpdir is not None:
            shutil.rmtree(tmpdir, ignore_errors=True)
        raise
    result = Result(json.loads(text), path, out_dir=folder)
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
