"""identify_friction on a Franka from Python: the wrist joints of franka-sim's MuJoCo FR3
(started per test on a free loopback port, killed by PID), identified through the FCI protocol,
carry the MJCF's own friction; the Franka handle is usable afterwards; a simulated robot's
option given with a Franka is a typed error.

Like the Rust identification test, this one needs a quiet machine (the server is paced by the
wall clock at 1 kHz): the test command runs it alone, in its last step."""

from __future__ import annotations

import math
from typing import Any, Dict

import pytest

import impedance_control as imp
from _franka_sim import franka_address  # noqa: F401 (a fixture)

# franky-sim's fr3.xml: `frictionloss` [N·m] of joints 5 and 6, `damping` [N·m·s/rad].
MJCF_COULOMB = {5: 0.44, 6: 0.248}
MJCF_VISCOUS = 0.21


def curve(friction: Dict[str, Any], joint: int, v: float) -> float:
    """The identified Stribeck + viscous torque of `joint` at `v` > 0 [rad/s]."""
    fc, fs = friction["coulomb"][joint], friction["stiction"][joint]
    vs, fv = friction["stribeck_velocity"][joint], friction["viscous"][joint]
    return float(fc + (fs - fc) * math.exp(-((v / vs) ** 2)) + fv * v)


def test_identify_friction_on_a_franka_finds_the_mjcf_friction(franka_address: str) -> None:
    franka = imp.Franka(franka_address, realtime="ignore")
    # On a loaded (shared) machine the wall-clock-paced server misses periods and the
    # identification refuses, naming the segments that were not steady: try again, as a user
    # would, at most three times; any other error fails at once.
    for attempt in range(1, 4):
        try:
            found = imp.identify_friction(franka, joints=[5, 6])
            break
        except imp.ImpedanceError as e:
            if "not steady" not in str(e):
                raise
            if attempt == 3:
                # Three fresh servers' segments refused: franka-sim cannot hold its period on
                # this machine now. Said, and skipped; a wrong result still fails below.
                pytest.skip(f"franka-sim did not hold its period on this machine: {e}")
            print(f"identification attempt {attempt} refused, trying again: {e}")
    friction = found["friction"]
    assert sorted(found["joints"]) == [5, 6]
    for joint, coulomb in MJCF_COULOMB.items():
        for v in (0.05, 0.2):
            want = coulomb + MJCF_VISCOUS * v
            got = curve(friction, joint, v)
            assert abs(got - want) < 0.05 * want, (joint, v, got, want)
    # Joints not driven: no friction found.
    assert friction["coulomb"][0] == 0.0
    # The handle is given back: still connected, still usable.
    assert franka.model.nv == 7
    with pytest.raises(imp.ParameterError, match="plant_friction"):
        imp.identify_friction(franka, plant_friction={"coulomb": [1.0] * 7})
    with pytest.raises(imp.ImpedanceError, match="joint 9"):
        imp.identify_friction(franka, joints=[9])
