"""S0's admittance from a wrist sensor from Python: the `admittance` keyword with a sensor
model, the compensated contact wrench and the compliant frame in the step's terms, and the
typed errors."""

from __future__ import annotations

import numpy as np
import pytest

import impedance_control as imp

GEN3 = imp.Model.builtin("kinova_gen3")
Q = np.array([0.1, 0.4, 0.3, -1.2, 0.3, 0.9, 1.2])
DT = 1e-3
G = np.array([0.0, 0.0, -9.81])


def law(**sensor: object) -> imp.CartesianImpedance:
    return imp.CartesianImpedance(
        GEN3, k_t=1500.0, k_o=60.0, joint_damping=0.5,
        admittance={"mass": [2, 2, 2, 0.05, 0.05, 0.05], "stiffness": [200, 200, 200, 10, 10, 10],
                    "frame": "base", "sensor": sensor},
    )


def test_the_reading_is_compensated_and_displaces_the_reference() -> None:
    x = GEN3.forward_kinematics(Q)
    r_we = x[:3, :3]
    offset = np.array([1.5, -2.0, 0.7, 0.12, -0.05, 0.09])
    mass, com_s = 0.9, np.array([0.02, 0.01, 0.08])
    exerted = np.array([3.0, -4.0, 7.5, 0.0, 0.0, 0.0])  # what the tool exerts, world, about E
    # The sensor (at E) passes the tool what it exerts less its weight, in its own axes.
    weight = mass * G
    f_s = r_we.T @ (exerted[:3] - weight) + offset[:3]
    m_s = r_we.T @ (exerted[3:] - np.cross(r_we @ com_s, weight)) + offset[3:]
    a = law(offset=offset.tolist(), tool={"mass": mass, "com": com_s.tolist()})
    out = a.update(Q, np.zeros(7), x, dt=DT, wrench=np.concatenate([f_s, m_s]))
    np.testing.assert_allclose(out.terms["contact_wrench"], exerted, atol=1e-12)
    # The environment pushes back on the tool: the compliant frame moves against `exerted`.
    for _ in range(200):
        out = a.update(Q, np.zeros(7), x, dt=DT, wrench=np.concatenate([f_s, m_s]))
    moved = out.terms["compliant_pose"][:3, 3] - x[:3, 3]
    assert np.dot(moved, -exerted[:3]) > 0.5 * np.linalg.norm(moved) * np.linalg.norm(exerted[:3])
    # Uncompensated, the same reading is another wrench.
    raw = law().update(Q, np.zeros(7), x, dt=DT, wrench=np.concatenate([f_s, m_s]))
    assert np.abs(raw.terms["contact_wrench"] - exerted).max() > 1.0
    tool = a.params["admittance"]["sensor"]["tool"]
    assert tool["mass"] == 0.9 and list(tool["com"]) == [0.02, 0.01, 0.08]


def test_bad_admittances_are_parameter_errors() -> None:
    with pytest.raises(imp.ParameterError, match="damping"):
        imp.CartesianImpedance(GEN3, k_t=1500.0, k_o=60.0, admittance={"mass": 2.0})
    with pytest.raises(imp.ParameterError, match="mass"):
        imp.CartesianImpedance(GEN3, k_t=1500.0, k_o=60.0, admittance={"mass": 0.0, "stiffness": 100.0})
    with pytest.raises(imp.ParameterError):
        imp.CartesianImpedance(GEN3, k_t=1500.0, k_o=60.0,
                               admittance={"mass": 2.0, "stiffness": 100.0, "sensor": {"tool": "hammer"}})
    ok = imp.CartesianImpedance(GEN3, k_t=1500.0, k_o=60.0, admittance={"mass": 2.0, "damping": 20.0})
    assert ok.params["admittance"]["damping"] == [20.0] * 6


def test_an_admittance_on_the_observer_needs_the_observer_and_no_sensor() -> None:
    """Without a wrist sensor (a Franka on FCI) the admittance reads the contact observer."""
    adm = {"mass": 2.0, "stiffness": 200.0, "frame": "base", "force_source": "observer"}
    with pytest.raises(imp.ParameterError, match="observer"):
        imp.CartesianImpedance(GEN3, k_t=1500.0, k_o=60.0, admittance=adm)
    with pytest.raises(imp.ParameterError, match="sensor"):
        imp.CartesianImpedance(GEN3, k_t=1500.0, k_o=60.0, supervision={"observer": {"gain": 50.0}},
                               admittance={**adm, "sensor": {}})
    a = imp.CartesianImpedance(GEN3, k_t=1500.0, k_o=60.0, supervision={"observer": {"gain": 50.0}},
                               admittance=adm)
    assert a.params["admittance"]["force_source"] == "observer"
    # The reference 2 cm off: the law's torque at a constant state is what the observer reads
    # as contact, and it is that estimate (the step before's) which moves the compliant frame,
    # whatever the wrench input says.
    x = GEN3.forward_kinematics(Q)
    target = x.copy()
    target[0, 3] += 0.02
    huge = np.array([500.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    first = a.update(Q, np.zeros(7), target, dt=DT, wrench=huge)
    np.testing.assert_array_equal(first.terms["contact_wrench"], np.zeros(6))
    for _ in range(5):  # the observer's estimate starts from zero
        seen = a.update(Q, np.zeros(7), target, dt=DT, wrench=huge).terms["contact_wrench"]
    assert 0.0 < np.linalg.norm(seen[:3]) < 50.0, seen
