"""S0's selected axes from Python: the `selection` keyword, a force axis' torque against its
closed form through the model's Jacobian, the integral in the step's terms, the setpoint and
the modes changed at run time, and the typed errors."""

from __future__ import annotations

import numpy as np
import pytest

import impedance_control as imp

GEN3 = imp.Model.builtin("kinova_gen3")
Q = np.array([0.1, 0.4, 0.3, -1.2, 0.3, 0.9, 1.2])
QD = np.array([0.3, -0.2, 0.4, 0.1, -0.5, 0.2, 0.3])
DT = 1e-3


def s0(**kw: object) -> imp.CartesianImpedance:
    return imp.CartesianImpedance(GEN3, k_t=[300.0, 500.0, 400.0], k_o=25.0, joint_damping=0.3, **kw)


def target() -> np.ndarray:
    x = GEN3.forward_kinematics(Q)
    x[:3, 3] += [0.03, -0.02, 0.025]
    return x


def test_a_force_axis_replaces_the_spring_by_its_command() -> None:
    wrench = np.array([4.0, -2.5, 6.0, 0.3, -0.2, 0.5])
    sel = {"modes": ["impedance", "impedance", "force", "impedance", "impedance", "free"],
           "frame": "base", "force": [0.0, 0.0, 8.0, 0.0, 0.0, 0.0],
           "force_proportional": 0.5, "force_integral": 0.0}
    plain = s0().update(Q, QD, target(), dt=DT, wrench=wrench)
    hybrid = s0(selection=sel).update(Q, QD, target(), dt=DT, wrench=wrench)
    w = plain.terms["wrench_world"]
    want = w.copy()
    want[2] = 8.0 + 0.5 * (8.0 - wrench[2])
    want[5] = 0.0
    j = GEN3.jacobian(Q)
    np.testing.assert_allclose(hybrid.tau, plain.tau + j.T @ (want - w), atol=1e-9)
    np.testing.assert_allclose(hybrid.terms["wrench_world"], want, atol=1e-9)
    assert "force_integral" not in plain.terms


def test_the_integral_the_setpoint_and_the_modes_at_run_time() -> None:
    law = s0(selection={"modes": ["force"] + ["impedance"] * 5, "frame": "base",
                        "force": 10.0, "force_integral": 20.0, "force_integral_limit": 3.0})
    wrench = np.array([4.0, 0, 0, 0, 0, 0])
    for n in range(1, 6):
        out = law.update(Q, QD, target(), dt=DT, wrench=wrench)
        assert out.terms["force_integral"][0] == pytest.approx(20.0 * 6.0 * DT * n, abs=1e-12)
    law.set_force_setpoint([12.0, 5.0, 0, 0, 0, 0])
    assert law.params["selection"]["force"][0] == 12.0
    p = law.params
    modes = list(p["selection"]["modes"])
    modes[1] = "force"
    p["selection"]["modes"] = modes
    law.set_params(**p)
    out = law.update(Q, QD, target(), dt=DT, wrench=wrench)
    # x kept its integral and went on (e = 8 N now); y starts from zero (e = 5 N).
    assert out.terms["force_integral"][0] == pytest.approx(0.6 + 20.0 * 8.0 * DT, abs=1e-12)
    assert out.terms["force_integral"][1] == pytest.approx(20.0 * 5.0 * DT, abs=1e-12)
    law.reset()
    assert law.update(Q, QD, target(), dt=DT, wrench=wrench).terms["force_integral"][0] == pytest.approx(20.0 * 8.0 * DT)


def test_bad_selections_are_parameter_errors() -> None:
    with pytest.raises(imp.ParameterError, match="selection"):
        s0(selection={"modes": ["push"] * 6})
    with pytest.raises(imp.ParameterError):
        s0(selection={"modes": ["force"] * 5})
    with pytest.raises(imp.ParameterError, match="force_integral"):
        s0(selection={"modes": ["force"] * 6, "force_integral": -1.0})
    with pytest.raises(imp.ParameterError, match="force_setpoint"):
        s0().set_force_setpoint(np.zeros(6))
    law = s0(selection={"modes": ["force"] * 6})
    with pytest.raises(imp.ImpedanceError):
        law.set_force_setpoint([np.nan] * 6)
    with pytest.raises(imp.ImpedanceError):
        law.set_force_setpoint(np.zeros(5))
