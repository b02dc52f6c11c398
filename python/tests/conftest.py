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
