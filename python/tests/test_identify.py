"""Friction identification from Python: on a simulated arm with known friction, the fitted
curve is within 5 % of the truth and is the `friction` keyword a law takes as it is."""

from __future__ import annotations

import numpy as np
import pytest

import impedance_control as imp

TRUTH = {
    "coulomb": [1.0, 0.8, 0.5],
    "stiction": [1.5, 1.2, 0.7],
    "stribeck_velocity": [0.06, 0.08, 0.1],
    "viscous": [0.4, 0.3, 0.2],
}


def test_identified_friction_is_the_truth_and_a_laws_keyword() -> None:
    r = imp.identify_friction("beyhan_3dof", plant_friction=TRUTH, joints=[0, 1])
    found = r["friction"]
    for key, want in TRUTH.items():
        np.testing.assert_allclose(found[key][:2], want[:2], rtol=0.05, err_msg=key)
    assert found["coulomb"][2] == 0.0  # not driven
    assert set(r["joints"]) == {0, 1} and r["joints"][0]["rms"] < 0.05
    model = imp.Model.builtin("beyhan_3dof")
    law = imp.JointPid(model, kp=100.0, ki=0.0, kd=5.0, friction=found)
    np.testing.assert_allclose(law.params["friction"]["coulomb"], found["coulomb"])


def test_bad_identification_arguments_raise() -> None:
    with pytest.raises(imp.ImpedanceError):
        imp.identify_friction("no_such_robot")
    with pytest.raises(imp.ParameterError, match="plant_friction"):
        imp.identify_friction("beyhan_3dof", plant_friction={"coulomb": [1.0]})
    with pytest.raises(imp.ImpedanceError, match="speeds"):
        imp.identify_friction("beyhan_3dof", joints=[0], speeds=[0.1])
