"""Every controller from Python: shapes of what it returns, and its torque recomputed
independently from the Model bindings (which test_pinocchio checks against Pinocchio)."""

from __future__ import annotations

import numpy as np
import pytest

import impedance_control as imp

from conftest import Q_HOME_GEN3

PARTS = ("tau", "stiffness", "damping", "gravity", "feedforward")


def shapes(out: imp.ControlOutput, nv: int) -> None:
    for p in PARTS:
        a = getattr(out, p)
        assert isinstance(a, np.ndarray) and a.dtype == np.float64 and a.shape == (nv,), p
    assert set(out.flags) >= {"saturated", "safe_torque", "rate_limited"}


def offset(x: np.ndarray, dp: np.ndarray, rotvec: np.ndarray) -> np.ndarray:
    th = np.linalg.norm(rotvec)
    k = np.array([[0, -rotvec[2], rotvec[1]], [rotvec[2], 0, -rotvec[0]], [-rotvec[1], rotvec[0], 0]])
    r = np.eye(3) + (np.sin(th) / th) * k + ((1 - np.cos(th)) / th**2) * (k @ k) if th > 0 else np.eye(3)
    y = x.copy()
    y[:3, :3] = r @ x[:3, :3]
    y[:3, 3] += dp
    return y


def test_cartesian_impedance_is_jt_w_plus_g_minus_dq(gen3: imp.Model) -> None:
    q, qd = Q_HOME_GEN3, np.linspace(-0.2, 0.2, 7)
    d_n = 2.0
    c = imp.CartesianImpedance(gen3, k_t=[125.0, 150.0, 175.0], k_o=10.0, joint_damping=d_n)
    x_wt = gen3.forward_kinematics(q)
    # At the target and at rest the law only holds gravity.
    rest = c.update(q, np.zeros(7), x_wt, dt=1e-3)
    shapes(rest, 7)
    np.testing.assert_allclose(rest.tau, gen3.gravity(q), atol=1e-12)
    target = offset(x_wt, np.array([0.03, -0.02, 0.01]), np.array([0.05, 0.0, -0.04]))
    out = c.update(q, qd, target, dt=1e-3)
    j = gen3.jacobian(q)
    w = out.terms["wrench_world"]
    np.testing.assert_allclose(out.tau, j.T @ w + gen3.gravity(q) - d_n * qd, atol=1e-10)
    np.testing.assert_allclose(out.gravity, gen3.gravity(q), atol=1e-12)
    np.testing.assert_allclose(out.damping, -d_n * qd, atol=1e-12)
    # The tip wrench is the spatial spring's, for X_DT = X_WD⁻¹ X_WT.
    spring = imp.SpatialSpring(k_t=[125.0, 150.0, 175.0], k_o=10.0)
    x_dt = np.linalg.inv(target) @ x_wt
    np.testing.assert_allclose(out.terms["wrench_tip"], spring.wrench(x_dt), atol=1e-10)
    assert out.terms["spring_energy"] == pytest.approx(spring.energy(x_dt), rel=1e-12)
    np.testing.assert_allclose(out.terms["tip_pose"], x_wt, atol=1e-12)


def test_hogan_impedance_is_inverse_dynamics_of_the_impedance() -> None:
    ur5 = imp.Model.builtin("ur5")
    q = np.array([0.3, -1.2, 1.5, -1.9, -1.57, 0.4])
    qd = np.array([0.1, -0.2, 0.15, 0.05, -0.1, 0.2])
    md, kd = np.array([2, 2, 2, 0.2, 0.2, 0.2]), np.array([500, 500, 500, 100, 100, 100.0])
    h = imp.HoganImpedance(ur5, mass=md, stiffness=kd, damping_ratio=1.0)
    x = ur5.forward_kinematics(q)
    target = offset(x, np.array([0.01, 0.02, -0.01]), np.array([0.0, 0.03, 0.02]))
    f_d, f_e = np.array([1.0, 0, 0, 0, 0, 0]), np.array([0.5, 0.2, 0, 0, 0, 0.01])
    out = h.update(q, qd, target, dt=1e-3, desired_wrench=f_d, wrench=f_e)
    shapes(out, 6)
    bd = 2 * np.sqrt(md * kd)
    j = ur5.jacobian(q)
    e, edot = out.terms["pose_error"], out.terms["velocity_error"]
    np.testing.assert_allclose(edot, -j @ qd, atol=1e-12)
    a_r = (f_d - f_e + bd * edot + kd * e) / md
    np.testing.assert_allclose(out.terms["task_acceleration"], a_r, atol=1e-9)
    assert out.terms["inverse_damping"] == 0.0
    qdd = np.linalg.solve(j, a_r - ur5.jacobian_dot_times_v(q, qd))
    expected = ur5.mass_matrix(q) @ qdd + ur5.coriolis(q, qd) + ur5.gravity(q) + j.T @ f_e
    np.testing.assert_allclose(out.tau, expected, rtol=1e-9, atol=1e-8)


def test_joint_pid_parts(gen3: imp.Model) -> None:
    pid = imp.JointPid(gen3, kp=100.0, ki=10.0, kd=5.0, integral_limit=2.0)
    q, qd, q_d = Q_HOME_GEN3, np.full(7, 0.1), Q_HOME_GEN3 + 0.05
    out = pid.update(q, qd, q_d, dt=1e-3)
    shapes(out, 7)
    np.testing.assert_allclose(out.stiffness, 100.0 * 0.05, rtol=1e-12)
    np.testing.assert_allclose(out.gravity, gen3.gravity(q), atol=1e-12)
    np.testing.assert_allclose(out.terms["error"], 0.05, rtol=1e-12)
    kp, ki, kd = pid.gains
    assert kp.shape == (7,) and np.all(kd == 5.0)
    placed = imp.JointPid.pole_placement(gen3, q=q, poles=(-8.0, -16.0, -24.0))
    kp2, ki2, kd2 = placed.gains
    m = np.diag(gen3.mass_matrix(q))
    np.testing.assert_allclose(kd2, 48.0 * m)
    np.testing.assert_allclose(kp2, (8 * 16 + 8 * 24 + 16 * 24) * m)
    np.testing.assert_allclose(ki2, 8 * 16 * 24 * m)


def test_admittance_settles_at_f_over_k() -> None:
    # ζ = 2.2: the slow pole is ω_n (ζ − √(ζ² − 1)) ≈ 1.08 /s, settled after 60 s.
    a = imp.AdmittanceFilter.from_natural_frequency(omega_n=4.5, zeta=2.2, m=1.0, axes=3)
    f = np.array([1.0, -2.0, 0.5])
    for _ in range(60_000):
        x = a.update(f, dt=1e-3)
    np.testing.assert_allclose(x, f / 20.25, rtol=1e-9)
    assert a.axes == 3 and a.velocity.shape == (3,)
    b = imp.AdmittanceFilter(m=[1.0, 2.0], b=[10.0, 20.0], k=[5.0, 5.0])
    assert b.axes == 2
    with pytest.raises(imp.ShapeError):
        b.update([1.0, 2.0, 3.0], dt=1e-3)


def test_nullspace_torque_causes_no_task_acceleration(gen3: imp.Model) -> None:
    n = imp.NullspacePosture(gen3, posture=np.zeros(7), stiffness=10.0, damping=1.0)
    q, qd = Q_HOME_GEN3, np.linspace(-0.1, 0.1, 7)
    tau = n.update(q, qd, dt=1e-3).tau
    j, m = gen3.jacobian(q), gen3.mass_matrix(q)
    # J M⁻¹ τ = 0 up to the projector's 1e-8 regularisation of J M⁻¹ Jᵀ.
    acc = np.linalg.solve(m, tau)
    assert np.max(np.abs(j @ acc)) < 1e-7 * np.max(np.abs(acc))
    raw = 10.0 * (0 - q) - 1.0 * qd
    assert np.linalg.norm(tau - raw) > 1e-3  # it did project something away
    np.testing.assert_allclose(n.project(q, raw), tau, atol=1e-12)


def test_safety_limits_and_tank(gen3: imp.Model) -> None:
    s = imp.SafetyLimits(gen3, effort=5.0, max_rate=1000.0)
    t, flags = s.apply(np.full(7, 50.0), dt=1e-3)
    assert flags["rate_limited"] is False and flags["saturated"] and np.all(t == 5.0)
    t, flags = s.apply(np.full(7, -5.0), dt=1e-3)
    assert flags["rate_limited"] and np.allclose(t, 4.0)
    tank = imp.EnergyTank(initial=1.0, floor=0.0, max=2.0)
    scaled, report = tank.regulate(np.ones(3), np.full(3, 1000.0), dissipated=0.0, dt=1e-3)
    assert report["scale"] < 1.0 and tank.energy == pytest.approx(0.0, abs=1e-12)
    assert np.all(scaled < 1000.0)


def test_check_gains() -> None:
    ok = imp.check_gains([1.0, 1.0], [40.0, 20.0], [400.0, 100.0], dt=1e-3)
    assert ok["stable"] and ok["passive"] and len(ok["axes"]) == 2
    assert ok["axes"][0]["natural_frequency"] == pytest.approx(20.0)
    assert ok["axes"][0]["damping_ratio"] == pytest.approx(1.0)
    bad = imp.check_gains(0.01, 0.0, 1e6, dt=1e-2)
    assert not bad["stable"] and bad["findings"]


def test_adaptive_force_tracking_setpoint_is_eq6() -> None:
    iiwa = imp.Model.builtin("kuka_iiwa14")
    q = np.array([0.0, 0.6, 0.0, -1.3, 0.0, -0.9, 0.0])
    qd = np.array([0.0, 0.05, 0.0, -0.02, 0.0, 0.01, 0.0])
    k, m = 2500.0, 10.0
    a = imp.AdaptiveForceTracking(iiwa, stiffness=k, mass=m, alpha=1e-4, h0=0.25, omega_f=12.56)
    w = np.array([3.0, 0, 0, 0, 0, 0])
    for _ in range(5):
        out = a.update(q, qd, [15.0, 0.0, 0.0], dt=1e-3, wrench=w)
    shapes(out, 7)
    t = out.terms
    x = iiwa.forward_kinematics(q)[:3, 3]
    xd = iiwa.jacobian(q)[:3] @ qd
    g_d = 2 * np.sqrt(k * m) * t["g_h"]
    np.testing.assert_allclose(t["g_d"], g_d, rtol=1e-12)
    expected = x + t["g_pf"] * t["e_f"] - g_d * xd / k + t["f_filtered"] / k
    np.testing.assert_allclose(t["setpoint"], expected, atol=1e-12)
    assert t["g_h"][0] == pytest.approx(0.25 * 3.0 / 15.0)


def test_adaptive_force_tracking_held_steps_do_not_adapt() -> None:
    iiwa = imp.Model.builtin("kuka_iiwa14")
    q = np.array([0.0, 0.6, 0.0, -1.3, 0.0, -0.9, 0.0])
    qd = np.array([0.0, 0.05, 0.0, -0.02, 0.0, 0.01, 0.0])
    kw = dict(stiffness=2500.0, mass=10.0, alpha=0.1, h0=0.25, omega_f=12.56)
    a, b = imp.AdaptiveForceTracking(iiwa, **kw), imp.AdaptiveForceTracking(iiwa, **kw)
    w = np.array([3.0, 0, 0, 0, 0, 0])
    first = a.update(q, qd, [15.0, 0.0, 0.0], dt=1e-3, wrench=w)
    b.update(q, qd, [15.0, 0.0, 0.0], dt=1e-3, wrench=w)
    # Same state, same set-point: the held step is the update's inner impedance step.
    held = a.update_held(q, qd, dt=1e-3)
    np.testing.assert_allclose(held.tau, first.tau, rtol=1e-12, atol=1e-12)
    for k, v in first.terms.items():
        np.testing.assert_array_equal(held.terms[k], v)
    moved = a.update_held(q + 0.01, qd, dt=1e-3)
    assert not np.allclose(moved.tau, first.tau)
    # The next update is the one a controller without held steps computes.
    na = a.update(q, qd, [15.0, 0.0, 0.0], dt=1e-3, wrench=w)
    nb = b.update(q, qd, [15.0, 0.0, 0.0], dt=1e-3, wrench=w)
    np.testing.assert_array_equal(na.terms["g_pf"], nb.terms["g_pf"])
    with pytest.raises(imp.ShapeError):
        a.update_held(q[:3], qd, dt=1e-3)


def test_cooperative_impedance_runs_two_arms() -> None:
    ur5 = imp.Model.builtin("ur5")
    q = [np.array([0.0, -1.2, 1.5, -1.9, -1.57, 0.0])] * 2
    bases = (np.eye(4), np.eye(4))
    bases[0][1, 3], bases[1][1, 3] = 0.45, -0.45
    x1 = bases[0] @ ur5.forward_kinematics(q[0])
    x2 = bases[1] @ ur5.forward_kinematics(q[1])
    obj = np.eye(4)
    obj[:3, 3] = 0.5 * (x1[:3, 3] + x2[:3, 3])
    grasps = (np.linalg.inv(obj) @ x1, np.linalg.inv(obj) @ x2)
    c = imp.CooperativeImpedance(
        (ur5, ur5), bases=bases, grasps=grasps, kp=2000.0, ki=500.0, kd=100.0,
        object_mass=1.3792, object_inertia=[0.03, 0.03, 0.0123],
        external_damping=[1300, 1300, 1500, 10, 10, 10], external_stiffness=[650, 650, 800, 1.5, 1.5, 10],
        internal_mass=[2, 1, 2, 2, 2, 2], internal_damping=[1e3, 1e3, 1e3, 80, 80, 80], internal_stiffness=[370, 500, 370, 2, 2, 2],
    )
    zero = (np.zeros(6), np.zeros(6))
    o1, o2 = c.update((q[0], q[1]), zero, zero, obj, dt=1e-3)
    shapes(o1, 6)
    shapes(o2, 6)
    for key in ("h_external", "h_internal"):
        assert o1.terms[key].shape == (6,)
    # With the external impedance off the object reference is the desired trajectory.
    c.set_impedances(external=False, internal=False)
    o1, _ = c.update((q[0], q[1]), zero, zero, obj, dt=1e-3)
    np.testing.assert_allclose(o1.terms["object_reference"], obj, atol=1e-12)
    with pytest.raises(imp.ShapeError):
        c.update((q[0][:5], q[1]), zero, zero, obj, dt=1e-3)
    # A supervision per arm; the cell stops as one: arm 1's reaction (after 4.5 ms) stops arm 2
    # in the same period, though arm 2 has no reaction of its own.
    with pytest.raises(imp.ParameterError, match="supervision"):
        c.stop()
    s = imp.CooperativeImpedance(
        (ur5, ur5), **{**c.params, "supervision": [{"reactions": [{"when": {"elapsed": 0.0045}}]}, {}]},
    )
    flags = [s.update((q[0], q[1]), zero, zero, obj, dt=1e-3) for _ in range(7)]
    assert [(a.flags["stopping"], b.flags["stopping"]) for a, b in flags] == [(False, False)] * 5 + [(True, True)] * 2
    s.reset()
    s.feed_reference()
    s.stop()
    a, b = s.update((q[0], q[1]), zero, zero, obj, dt=1e-3)
    assert a.flags["stopping"] and b.flags["stopping"]


def test_model_from_dh_is_the_planar_two_link_arm() -> None:
    l1, l2, m1, m2, g = 0.4, 0.3, 2.0, 1.5, 9.81
    rows = [[0.0, 0.0, 0.0, 0.0], [0.0, l1, 0.0, 0.0], [0.0, l2, 0.0, 0.0]]
    arm = imp.Model.from_dh(rows, joints="RRF", masses=[m1, m2], coms=[[l1, 0, 0], [l2, 0, 0]]).with_gravity([0.0, -g, 0.0])
    assert arm.nv == 2
    q = np.array([0.3, -0.7])
    c1, c12, s1, s12 = np.cos(q[0]), np.cos(q.sum()), np.sin(q[0]), np.sin(q.sum())
    np.testing.assert_allclose(arm.forward_kinematics(q)[:3, 3], [l1 * c1 + l2 * c12, l1 * s1 + l2 * s12, 0.0], atol=1e-12)
    # g(q) = ∂V/∂q with V = g (m1 y1 + m2 y2), point masses at the link ends.
    np.testing.assert_allclose(arm.gravity(q), [g * (m1 * l1 * c1 + m2 * (l1 * c1 + l2 * c12)), g * m2 * l2 * c12], rtol=1e-12)
    with pytest.raises(imp.ShapeError):
        imp.Model.from_dh(rows, joints="RR", masses=[m1, m2])
    with pytest.raises(imp.ParameterError):
        imp.Model.from_dh(rows, joints="RRX", masses=[m1, m2])


def test_one_non_finite_policy_for_every_input(gen3: imp.Model) -> None:
    """A NaN in the target, the target velocity or the measured wrench: the same flagged safe
    torque under the default policy, a NonFiniteError under "error"."""
    q, qd = Q_HOME_GEN3, np.full(7, 0.1)
    target = gen3.forward_kinematics(q)
    bad_target = target.copy()
    bad_target[0, 3] = np.nan
    cases = [
        dict(target=bad_target),
        dict(target=target, target_velocity=np.array([0.0, np.nan, 0, 0, 0, 0])),
        dict(target=target, wrench=np.array([np.nan, 0, 0, 0, 0, 0])),
    ]
    ctl = imp.CartesianImpedance(gen3, k_t=100.0, k_o=10.0, joint_damping=1.0)
    outs = [ctl.update(q, qd, c.pop("target"), dt=1e-3, **c) for c in [dict(x) for x in cases]]
    for o in outs:
        assert o.flags["non_finite_input"] and o.flags["safe_torque"]
        np.testing.assert_array_equal(o.tau, outs[0].tau)
    np.testing.assert_allclose(outs[0].tau, gen3.gravity(q) - 1.0 * qd, atol=1e-12)
    strict = imp.CartesianImpedance(gen3, k_t=100.0, k_o=10.0, joint_damping=1.0, limits=imp.SafetyLimits(gen3, non_finite="error"))
    for c in [dict(x) for x in cases]:
        with pytest.raises(imp.NonFiniteError):
            strict.update(q, qd, c.pop("target"), dt=1e-3, **c)


def test_limits_are_validated(gen3: imp.Model) -> None:
    for bad in (np.nan, -5.0, -np.inf):
        with pytest.raises(imp.ParameterError):
            imp.SafetyLimits(gen3, effort=bad)
        with pytest.raises(imp.ParameterError):
            imp.SafetyLimits(gen3, max_rate=bad)
    assert np.all(np.isinf(imp.SafetyLimits(gen3, effort=np.inf).effort))


def test_sim_run_accepts_every_single_arm_law(gen3: imp.Model) -> None:
    q0 = Q_HOME_GEN3
    laws = [
        (imp.CartesianImpedance(gen3, k_t=100.0, k_o=10.0, joint_damping=1.0), dict(target=gen3.forward_kinematics(q0))),
        (imp.HoganImpedance(gen3, mass=2.0, stiffness=300.0), dict(target=gen3.forward_kinematics(q0))),
        (imp.JointPid(gen3, kp=50.0, ki=0.0, kd=3.0), dict(q_d=q0)),
        (imp.NullspacePosture(gen3, posture=q0, stiffness=5.0, damping=1.0), dict()),
        (imp.AdaptiveForceTracking(gen3, stiffness=1000.0, mass=5.0, alpha=1e-4, h0=0.25, omega_f=6.28), dict(f_d=np.zeros(3))),
    ]
    for law, refs in laws:
        sim = imp.Sim("kinova_gen3", q0=q0)
        r = sim.run(law, 50, **refs)
        assert r["tau"].shape == (50, 7) and np.all(np.isfinite(r["tau"]))
    with pytest.raises(imp.ParameterError):
        imp.Sim("kinova_gen3", q0=q0).run(imp.JointPid(gen3, kp=1.0, ki=0.0, kd=0.0), 5)  # no q_d
