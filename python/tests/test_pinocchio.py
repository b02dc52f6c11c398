"""Every Model binding against Pinocchio on random configurations of every URDF in urdf/
(armature set to zero: Pinocchio does not read our `<dynamics armature>` extension)."""

from __future__ import annotations

import numpy as np
import pytest

import impedance_control as imp

from conftest import random_q, urdf_path

pin = pytest.importorskip("pinocchio")

TOL = 1e-9
N_CONFIGS = 10


def to_pin_q(pm: "pin.Model", q: np.ndarray) -> np.ndarray:
    """Our one-angle-per-joint q to Pinocchio's (cos, sin) for continuous joints."""
    out = []
    for j in pm.joints[1:]:
        theta = q[j.idx_v]
        if j.nq == 2:
            out += [np.cos(theta), np.sin(theta)]
        else:
            out.append(theta)
    return np.array(out)


def close(a: np.ndarray, b: np.ndarray, scale: float = 1.0) -> None:
    err = np.max(np.abs(np.asarray(a) - np.asarray(b)))
    assert err <= TOL * max(1.0, scale), f"max error {err:.3e}"


@pytest.fixture
def pair(urdf_name: str) -> tuple:
    ours = imp.Model.from_urdf(urdf_path(urdf_name), ee_frame="ee")
    ours = ours.with_armature(np.zeros(ours.nv))
    pm = pin.buildModelFromUrdf(str(urdf_path(urdf_name)))
    assert pm.nv == ours.nv
    return ours, pm, pm.createData()


def test_kinematics(pair: tuple, rng: np.random.Generator) -> None:
    ours, pm, pd = pair
    fid = pm.getFrameId("ee")
    for _ in range(N_CONFIGS):
        q = random_q(ours, rng)
        qp = to_pin_q(pm, q)
        pin.framesForwardKinematics(pm, pd, qp)
        close(ours.forward_kinematics(q), pd.oMf[fid].homogeneous)
        # Every named frame, not only the end effector.
        for name in ours.frame_names:
            if pm.existFrame(name):
                close(ours.forward_kinematics(q, name), pd.oMf[pm.getFrameId(name)].homogeneous)
        pin.computeJointJacobians(pm, pd, qp)
        for ref, pref in [("world_aligned", pin.LOCAL_WORLD_ALIGNED), ("local", pin.LOCAL)]:
            close(ours.jacobian(q, reference=ref), pin.getFrameJacobian(pm, pd, fid, pref))


def test_jacobian_dot_times_v(pair: tuple, rng: np.random.Generator) -> None:
    """`J̇ q̇` for both references equals Pinocchio's `getFrameJacobianTimeVariation · q̇`; the
    world-aligned one is also the classical acceleration at `q̈ = 0`."""
    ours, pm, pd = pair
    fid = pm.getFrameId("ee")
    for _ in range(N_CONFIGS):
        q, v = random_q(ours, rng), rng.uniform(-1.0, 1.0, ours.nv)
        qp = to_pin_q(pm, q)
        pin.computeJointJacobiansTimeVariation(pm, pd, qp, v)
        pin.updateFramePlacements(pm, pd)
        for ref, pref in [("world_aligned", pin.LOCAL_WORLD_ALIGNED), ("local", pin.LOCAL)]:
            expected = pin.getFrameJacobianTimeVariation(pm, pd, fid, pref) @ v
            close(ours.jacobian_dot_times_v(q, v, reference=ref), expected, np.max(np.abs(expected)))
        pin.forwardKinematics(pm, pd, qp, v, np.zeros(ours.nv))
        pin.updateFramePlacements(pm, pd)
        classical = pin.getFrameClassicalAcceleration(pm, pd, fid, pin.LOCAL_WORLD_ALIGNED).vector
        close(ours.jacobian_dot_times_v(q, v), classical, np.max(np.abs(classical)))


def test_dynamics(pair: tuple, rng: np.random.Generator) -> None:
    ours, pm, pd = pair
    for _ in range(N_CONFIGS):
        q, v, a = random_q(ours, rng), rng.uniform(-1, 1, ours.nv), rng.uniform(-2, 2, ours.nv)
        qp = to_pin_q(pm, q)
        g = pin.computeGeneralizedGravity(pm, pd, qp)
        close(ours.gravity(q), g, np.max(np.abs(g)))
        tau = pin.rnea(pm, pd, qp, v, a)
        close(ours.rnea(q, v, a), tau, np.max(np.abs(tau)))
        m = pin.crba(pm, pd, qp)
        m = np.triu(m) + np.triu(m, 1).T
        close(ours.mass_matrix(q), m, np.max(np.abs(m)))
        c = pin.computeCoriolisMatrix(pm, pd, qp, v)
        close(ours.coriolis_matrix(q, v), c, np.max(np.abs(c)))
        close(ours.coriolis(q, v), c @ v, np.max(np.abs(c @ v)))
        t = rng.uniform(-5, 5, ours.nv)
        qdd = pin.aba(pm, pd, qp, v, t)
        close(ours.forward_dynamics(q, v, t), qdd, np.max(np.abs(qdd)))


def test_operational_space_inertia(pair: tuple, rng: np.random.Generator) -> None:
    ours, pm, pd = pair
    if ours.nv < 6:
        pytest.skip("Λ needs a 6-DOF task")
    fid = pm.getFrameId("ee")
    for _ in range(N_CONFIGS):
        q = random_q(ours, rng)
        qp = to_pin_q(pm, q)
        pin.computeJointJacobians(pm, pd, qp)
        pin.framesForwardKinematics(pm, pd, qp)
        j = pin.getFrameJacobian(pm, pd, fid, pin.LOCAL_WORLD_ALIGNED)
        m = pin.crba(pm, pd, qp)
        m = np.triu(m) + np.triu(m, 1).T
        jm = j @ np.linalg.solve(m, j.T)
        if np.linalg.cond(jm) > 1e6:
            continue
        lam = np.linalg.inv(jm)
        ours_lam = ours.operational_space_inertia(q)
        err = np.max(np.abs(ours_lam - lam)) / np.max(np.abs(lam))
        assert err < 1e-9 * np.linalg.cond(jm), err


def test_builtin_models_equal_the_files(urdf_name: str) -> None:
    a = imp.Model.builtin(urdf_name)
    b = imp.Model.from_urdf(urdf_path(urdf_name), ee_frame="ee")
    q = np.linspace(-0.5, 0.5, a.nv)
    assert a.joint_names == b.joint_names
    np.testing.assert_array_equal(a.mass_matrix(q), b.mass_matrix(q))


def test_payload_against_pinocchio(pair: tuple, urdf_name: str, rng: np.random.Generator) -> None:
    """A payload set at run time is Pinocchio's model with the same inertia added to the
    joint that carries the frame; with the firmware switch, our gravity is the bare arm's."""
    ours, pm, pd = pair
    com = np.array([0.01, -0.02, 0.07])
    inertia = np.array([[0.004, 0.0002, 0.0], [0.0002, 0.005, 0.0003], [0.0, 0.0003, 0.003]])
    bare_pm, bare_pd = pm.copy(), pm.createData()
    frame = pm.frames[pm.getFrameId("ee")]
    pm.inertias[frame.parentJoint] += frame.placement.act(pin.Inertia(1.3, com, inertia))
    pd = pm.createData()
    ours.set_payload(imp.Payload(mass=1.3, com=com, inertia=inertia, frame="ee"))
    firmware = imp.Model.from_urdf(urdf_path(urdf_name), ee_frame="ee").with_armature(np.zeros(ours.nv))
    firmware.set_payload(
        imp.Payload(mass=1.3, com=com, inertia=inertia, frame="ee", firmware_compensates_gravity=True)
    )
    for _ in range(N_CONFIGS):
        q, v, a = random_q(ours, rng), rng.uniform(-1, 1, ours.nv), rng.uniform(-2, 2, ours.nv)
        qp = to_pin_q(pm, q)
        g = pin.computeGeneralizedGravity(pm, pd, qp)
        close(ours.gravity(q), g, np.max(np.abs(g)))
        tau = pin.rnea(pm, pd, qp, v, a)
        close(ours.rnea(q, v, a), tau, np.max(np.abs(tau)))
        m = pin.crba(pm, pd, qp)
        m = np.triu(m) + np.triu(m, 1).T
        close(ours.mass_matrix(q), m, np.max(np.abs(m)))
        close(firmware.mass_matrix(q), m, np.max(np.abs(m)))
        g0 = pin.computeGeneralizedGravity(bare_pm, bare_pd, qp)
        close(firmware.gravity(q), g0, np.max(np.abs(g0)))
    ours.set_payload(None)
    q = random_q(ours, rng)
    qp = to_pin_q(pm, q)
    g0 = pin.computeGeneralizedGravity(bare_pm, bare_pd, qp)
    close(ours.gravity(q), g0, np.max(np.abs(g0)))
