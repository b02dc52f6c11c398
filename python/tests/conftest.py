"""Shared fixtures: our URDF files, seeded random configurations, Pinocchio counterparts."""

from __future__ import annotations

from pathlib import Path
from typing import Iterator

import numpy as np
import pytest

import impedance_control as imp

REPO = Path(__file__).resolve().parents[2]
URDF_DIR = REPO / "urdf"
URDFS = sorted(p.stem for p in URDF_DIR.glob("*.urdf"))


@pytest.fixture(params=URDFS)
def urdf_name(request: pytest.FixtureRequest) -> str:
    return str(request.param)


def urdf_path(name: str) -> Path:
    return URDF_DIR / f"{name}.urdf"


def random_q(model: imp.Model, rng: np.random.Generator) -> np.ndarray:
    lo = np.where(np.isfinite(model.lower), model.lower, -np.pi)
    hi = np.where(np.isfinite(model.upper), model.upper, np.pi)
    return rng.uniform(lo, hi)


@pytest.fixture
def rng() -> Iterator[np.random.Generator]:
    yield np.random.default_rng(20261213)


@pytest.fixture
def gen3() -> imp.Model:
    return imp.Model.builtin("kinova_gen3")


Q_HOME_GEN3 = np.deg2rad([0.0, 15.0, 180.0, -130.0, 0.0, 55.0, 90.0])


# The longest tests start first, in this order, so that on two pytest-xdist workers (which
# take the first tests in turn) they run side by side rather than one after the other at the
# end: the README's Rust crate compiled from scratch, python/verify, mypy, the README's shell
# lines. Every other test keeps its place.
LONGEST_FIRST = [
    "test_readme.py::test_rust_block_is_a_crate_that_builds_and_runs_with_the_readme_dependency",
    "test_verify.py::test_every_summary_number_recomputes_from_the_logs",
    "test_typing_and_cli.py::test_mypy_strict",
    "test_readme.py::test_every_shell_line_runs",
]


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    def rank(item: pytest.Item) -> int:
        name = item.nodeid.rpartition("/")[2]
        return LONGEST_FIRST.index(name) if name in LONGEST_FIRST else len(LONGEST_FIRST)

    items.sort(key=rank)
