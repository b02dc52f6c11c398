"""Shared helpers of the figure scripts: output folder, a scenario run with its log, saving."""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path
from concurrent.futures import ThreadPoolExecutor
from typing import Any, Callable, Dict, List, Sequence, Tuple

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import impedance_control as imp  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
DEFAULT_OUT = REPO / "figures"
_TMP = tempfile.TemporaryDirectory(prefix="impedance-figures-")

# Durations [s] that replace a scenario's default in `all.py --check`, the test command's check
# that every script still draws: compliant-base's 75 runs (the figure's 12 and the map's 63, 6 s
# each) are most of the figures' time; 1.5 s keeps the reference step at 0.5 s and one second of
# the response. The committed figures come from full-length runs (`all.py` without --check).
CHECK_DURATIONS: Dict[str, float] = {}


def check_duration(name: str, params: Dict[str, Any]) -> Dict[str, Any]:
    """`params` with scenario `name`'s duration of `all.py --check` where it has one and
    `params` names none."""
    if name in CHECK_DURATIONS:
        params.setdefault("duration", CHECK_DURATIONS[name])
    return params


def run(name: str, tag: str, **params: Any) -> imp.Result:
    """Run scenario `name` with `params`, keeping its MCAP log in a temporary folder; says what
    it runs and how long it took (some take a minute)."""
    check_duration(name, params)
    shown = ", ".join(f"{k}={v}" for k, v in params.items())
    print(f"    {name} ({shown or 'defaults'}) …", end="", flush=True, file=sys.stderr)
    t0 = time.perf_counter()
    r = imp.run(name, out=Path(_TMP.name) / f"{name}-{tag}.mcap", **params)
    print(f" {time.perf_counter() - t0:.1f} s", flush=True, file=sys.stderr)
    return r


def run_all(name: str, runs: Sequence[Tuple[str, Dict[str, Any]]], jobs: int = 2) -> List[imp.Result]:
    """`run(name, tag, **params)` for each `(tag, params)`, `jobs` at a time (a run releases the
    GIL), in the order given; each log is read in the worker too."""

    def one(job: Tuple[str, Dict[str, Any]]) -> imp.Result:
        r = run(name, job[0], **job[1])
        r.log  # read here, in parallel, not later one by one
        return r

    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        return list(pool.map(one, runs))


def save(fig: "plt.Figure", out: Path, name: str, tight: bool = True) -> Path:
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"{name}.png"
    if tight:
        fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    print(f"wrote {path}")
    return path


def main(make: Callable[[Path], None]) -> None:
    parser = argparse.ArgumentParser(description=make.__doc__)
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT, help="folder for the PNG files (default: figures/)")
    make(parser.parse_args().out)
