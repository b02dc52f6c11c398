"""What a robot changes at run time, from Python: the stiffness frame and posture of S0's
law, S1's stiffness, payloads on laws (the Rust tests check the numbers in depth)."""

from __future__ import annotations

import numpy as np
import pytest

import impedance_control as imp


@pytest.fixture
def gen3() -> imp.Model:
    return imp.Model.builtin("kinova_gen3")


def rot_z(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def test_base_axes_meet_a_pure_translation_with_the_base_stiffness(gen3: imp.Model) -> None:
    q = np.array([0.3, 0.4, 2.9, -2.0, 0.2, 0.9, 1.2])
    qd = np.zeros(7)
    tip = gen3.forward_kinematics(q)
    delta = np.array([0.01, -0.02, 0.015])
    target = tip.copy()
    target[:3, 3] -= delta
    k = np.array([100.0, 1000.0, 10.0])
    forces = {}
    for frame in ["tip", "base", rot_z(0.7)]:
        law = imp.CartesianImpedance(gen3, k_t=k, k_o=5.0, gravity_compensation=False,
                                     stiffness_frame=frame)
        key = frame if isinstance(frame, str) else "user"
        forces[key] = law.update(q, qd, target, dt=1e-3).terms["wrench_world"][:3]
    np.testing.assert_allclose(forces["base"], -k * delta, rtol=1e-9, atol=1e-12)
    r = rot_z(0.7)
    np.testing.assert_allclose(forces["user"], -(r @ np.diag(k) @ r.T) @ delta, rtol=1e-9, atol=1e-12)
    assert np.linalg.norm(forces["tip"] - forces["base"]) > 1.0


def test_a_frame_change_is_spread_over_its_duration(gen3: imp.Model) -> None:
    q = np.array([0.3, 0.4, 2.9, -2.0, 0.2, 0.9, 1.2])
    tip = gen3.forward_kinematics(q)
    target = tip.copy()
    target[:3, 3] -= [0.02, -0.03, 0.01]
    law = imp.CartesianImpedance(gen3, k_t=[100.0, 1000.0, 10.0], k_o=5.0)
    first = law.update(q, np.zeros(7), target, dt=1e-3).tau
    law.set_stiffness_frame("base", duration=0.01)
    taus = [law.update(q, np.zeros(7), target, dt=1e-3).tau for _ in range(12)]
    steps = [np.max(np.abs(b - a)) for a, b in zip([first] + taus[:-1], taus)]
    total = np.max(np.abs(taus[-1] - first))
    assert total > 0.1
    assert max(steps) <= total / 10 * (1 + 1e-9)
    with pytest.raises(imp.ParameterError):
        law.set_stiffness_frame("sideways")
    with pytest.raises(imp.ParameterError):
        law.set_stiffness_frame(np.diag([1.0, 2.0, 1.0]))
    with pytest.raises(imp.ParameterError):
        law.set_stiffness_frame("base", duration=-1.0)


def test_posture_is_set_and_moved_from_python(gen3: imp.Model) -> None:
    q = np.array([0.3, 0.4, 2.9, -2.0, 0.2, 0.9, 1.2])
    target = gen3.forward_kinematics(q)
    plain = imp.CartesianImpedance(gen3, k_t=300.0, k_o=20.0)
    with_posture = imp.CartesianImpedance(gen3, k_t=300.0, k_o=20.0, posture=np.zeros(7),
                                          posture_stiffness=10.0, posture_damping=1.0)
    a = plain.update(q, np.zeros(7), target, dt=1e-3).tau
    b = with_posture.update(q, np.zeros(7), target, dt=1e-3).tau
    assert np.max(np.abs(a - b)) > 1e-3
    with_posture.set_posture(q)  # at the posture: nothing left to add
    c = with_posture.update(q, np.zeros(7), target, dt=1e-3).tau
    np.testing.assert_allclose(c, a, atol=1e-9)
    with pytest.raises(imp.ParameterError):
        plain.set_posture(q)
    with pytest.raises(imp.ShapeError):
        with_posture.set_posture(np.zeros(6))
    with pytest.raises(imp.ParameterError):
        imp.CartesianImpedance(gen3, k_t=1.0, k_o=1.0, posture_stiffness=1.0)


def test_payloads_on_laws_and_hogan_stiffness(gen3: imp.Model) -> None:
    q = np.array([0.3, 0.4, 2.9, -2.0, 0.2, 0.9, 1.2])
    target = gen3.forward_kinematics(q)
    tool = imp.Payload(mass=2.0, com=[0.0, 0.0, 0.1])
    on_firmware = imp.Payload(mass=2.0, com=[0.0, 0.0, 0.1], firmware_compensates_gravity=True)
    assert on_firmware.firmware_compensates_gravity and tool.mass == 2.0
    law = imp.CartesianImpedance(gen3, k_t=300.0, k_o=20.0)
    bare = law.update(q, np.zeros(7), target, dt=1e-3).gravity
    law.set_payload(tool)
    loaded = law.update(q, np.zeros(7), target, dt=1e-3).gravity
    loaded_model = imp.Model.builtin("kinova_gen3")
    loaded_model.set_payload(tool)
    np.testing.assert_allclose(loaded, loaded_model.gravity(q), rtol=1e-12, atol=1e-12)
    assert np.max(np.abs(loaded - bare)) > 0.1
    law.set_payload(on_firmware)
    np.testing.assert_allclose(law.update(q, np.zeros(7), target, dt=1e-3).gravity, bare)
    law.set_payload(None)
    np.testing.assert_array_equal(law.update(q, np.zeros(7), target, dt=1e-3).gravity, bare)
    with pytest.raises(imp.ParameterError):
        law.set_payload(imp.Payload(mass=-1.0, com=[0, 0, 0]))
    with pytest.raises(imp.ParameterError):
        law.set_payload(imp.Payload(mass=1.0, com=[0, 0, 0], frame="nowhere"))
    for other in [
        imp.HoganImpedance(gen3, mass=np.full(6, 2.0), stiffness=np.full(6, 100.0), damping_ratio=0.7),
        imp.JointPid(gen3, kp=np.full(7, 10.0), ki=np.zeros(7), kd=np.ones(7)),
    ]:
        other.set_payload(tool)
        other.set_payload(None)
    hogan = imp.HoganImpedance(gen3, mass=np.full(6, 2.0), stiffness=np.full(6, 100.0), damping_ratio=0.7)
    hogan.set_stiffness(np.full(6, 400.0))
    with pytest.raises(imp.ParameterError):
        hogan.set_stiffness(np.full(6, -1.0))
    with pytest.raises(imp.ShapeError):
        hogan.set_stiffness(np.ones(5))
