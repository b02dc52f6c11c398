"""Each law's keywords are its description in the core: one conversion for every class (an
unknown keyword names the valid ones, a wrong type names the field and its unit), `law.params`
gives back a dict that builds a law commanding the same torques, and the stub's signatures are
the descriptions' (scripts/stub_docs.py --check, in test_typing_and_cli.py)."""

from __future__ import annotations

from typing import Any, Callable, Dict

import numpy as np
import pytest

import impedance_control as imp

from conftest import Q_HOME_GEN3

LAWS: Dict[str, Callable[[imp.Model], Any]] = {
    "CartesianImpedance": lambda m: imp.CartesianImpedance(
        m, k_t=[300.0, 400.0, 500.0], k_o=np.full(3, 20.0), joint_damping=np.linspace(1, 2, 7),
        cartesian_damping=[5.0, 5.0, 5.0, 0.5, 0.5, 0.5], stiffness_frame="base", setpoint_time_constant=0.01,
        tank=imp.EnergyTank(initial=2.0, floor=0.1, max=5.0), posture=Q_HOME_GEN3, posture_stiffness=3.0,
        limits=imp.SafetyLimits(m, effort=40.0, max_rate=1e4, max_position_error=0.05),
    ),
    "HoganImpedance": lambda m: imp.HoganImpedance(m, mass=2.0, stiffness=[400.0] * 3 + [30.0] * 3, damping_ratio=0.7, nullspace_damping=2.0),
    "JointPid": lambda m: imp.JointPid(m, kp=np.float64(100.0), ki=np.ones(7), kd=5.0, integral_limit=3.0),
    "AdaptiveForceTracking": lambda m: imp.AdaptiveForceTracking(m, stiffness=500.0, mass=2.0, alpha=1e-4, h0=0.25, omega_f=6.28),
    "NullspacePosture": lambda m: imp.NullspacePosture(m, posture=Q_HOME_GEN3, stiffness=4.0, damping=0.5),
}


def torques(law: Any, gen3: imp.Model, kind: str) -> np.ndarray:
    rng = np.random.default_rng(3)
    x = gen3.forward_kinematics(Q_HOME_GEN3)
    out = []
    for _ in range(50):
        q = Q_HOME_GEN3 + rng.uniform(-0.2, 0.2, 7)
        qd = rng.uniform(-0.3, 0.3, 7)
        if kind == "CartesianImpedance" or kind == "HoganImpedance":
            out.append(law.update(q, qd, x, dt=1e-3).tau)
        elif kind == "JointPid":
            out.append(law.update(q, qd, Q_HOME_GEN3, dt=1e-3).tau)
        elif kind == "AdaptiveForceTracking":
            out.append(law.update(q, qd, [5.0, 0.0, 0.0], dt=1e-3, wrench=np.zeros(6)).tau)
        else:
            out.append(law.update(q, qd, dt=1e-3).tau)
    return np.array(out)


@pytest.mark.parametrize("kind", sorted(LAWS))
def test_params_round_trip_to_the_same_law(gen3: imp.Model, kind: str) -> None:
    law = LAWS[kind](gen3)
    p = law.params
    assert isinstance(p, dict)
    cls = getattr(imp, kind)
    extra = {"posture": Q_HOME_GEN3} if kind == "NullspacePosture" else {}
    again = cls(gen3, **extra, **p)
    assert again.params == p
    np.testing.assert_array_equal(torques(LAWS[kind](gen3), gen3, kind), torques(again, gen3, kind))


def test_run_time_changes_show_in_params(gen3: imp.Model) -> None:
    law = imp.CartesianImpedance(gen3, k_t=100.0, k_o=10.0, posture=Q_HOME_GEN3)
    law.set_stiffness(k_t=700.0, k_o=7.0)
    law.set_posture(Q_HOME_GEN3 + 0.1)
    p = law.params
    np.testing.assert_array_equal(p["k_t"], np.eye(3) * 700.0)
    np.testing.assert_allclose(p["posture"], Q_HOME_GEN3 + 0.1)


def test_limits_and_tank_as_objects_or_dicts(gen3: imp.Model) -> None:
    limits = imp.SafetyLimits(gen3, effort=np.inf, non_finite="error")
    tank = imp.EnergyTank(initial=1.0, floor=0.0, max=2.0, fade=0.5)
    a = imp.CartesianImpedance(gen3, k_t=100.0, k_o=10.0, limits=limits, tank=tank)
    b = imp.CartesianImpedance(gen3, k_t=100.0, k_o=10.0, limits=limits.params, tank=tank.params)
    assert a.params == b.params
    assert a.params["limits"]["non_finite"] == "error" and a.params["limits"]["effort"] == [np.inf] * 7
    assert tank.params == {"initial": 1.0, "floor": 0.0, "max": 2.0, "fade": 0.5}


def test_a_bad_keyword_names_the_valid_ones_and_a_bad_value_its_field_and_unit(gen3: imp.Model) -> None:
    with pytest.raises(TypeError, match="unexpected keyword argument 'k_q'; its keywords are: k_o, k_t, .*k_c"):
        imp.CartesianImpedance(gen3, k_t=1.0, k_o=1.0, k_q=1.0)
    with pytest.raises(TypeError, match="missing required keyword argument.*'kd'"):
        imp.JointPid(gen3, kp=1.0, ki=1.0)
    with pytest.raises(imp.ParameterError, match=r"`k_t`.*\[N/m\].*got str"):
        imp.CartesianImpedance(gen3, k_t="stiff", k_o=1.0)
    with pytest.raises(imp.ParameterError, match=r"`alpha`.*\[m/\(N²·s\)\].*got str"):
        imp.AdaptiveForceTracking(gen3, stiffness=1.0, mass=1.0, alpha="x", h0=0.2, omega_f=1.0)
    with pytest.raises(imp.ParameterError, match=r"`gravity_compensation`.*got int"):
        imp.CartesianImpedance(gen3, k_t=1.0, k_o=1.0, gravity_compensation=1)
    with pytest.raises(imp.ParameterError, match=r"`alpha`.*expected a number, got bool"):
        imp.AdaptiveForceTracking(gen3, stiffness=1.0, mass=1.0, alpha=True, h0=0.2, omega_f=1.0)
    with pytest.raises(imp.ParameterError, match=r"`force_axes`.*expected a bool, got int"):
        imp.AdaptiveForceTracking(gen3, stiffness=1.0, mass=1.0, alpha=1e-4, h0=0.2, omega_f=1.0, force_axes=(1, 0, 0))
    with pytest.raises(imp.ParameterError, match=r"`k_t`.*got bool"):
        imp.CartesianImpedance(gen3, k_t=True, k_o=1.0)
    with pytest.raises(imp.ParameterError, match=r"`frame`"):
        imp.CartesianImpedance(gen3, k_t=1.0, k_o=1.0, frame=-1)
    with pytest.raises(imp.ParameterError, match=r"`non_finite`"):
        imp.SafetyLimits(gen3, non_finite="ignore")
    # Ranges are the core's rules, with the core's exceptions, naming the field and its unit.
    with pytest.raises(imp.ParameterError, match=r"`mass`.*\(mass: Desired inertia `M_d` \[kg, kg·m²\]"):
        imp.HoganImpedance(gen3, mass=0.0, stiffness=100.0)
    with pytest.raises(imp.ParameterError, match=r"`k_t`.*\[N/m\]"):
        imp.CartesianImpedance(gen3, k_t=-1.0, k_o=1.0)
    with pytest.raises(imp.ParameterError, match=r"`omega_f`.*\[rad/s\]"):
        imp.AdaptiveForceTracking(gen3, stiffness=1.0, mass=1.0, alpha=1e-4, h0=0.2, omega_f=0.0)
    with pytest.raises(imp.ShapeError, match="joint_damping"):
        imp.CartesianImpedance(gen3, k_t=1.0, k_o=1.0, joint_damping=np.ones(5))
    with pytest.raises(imp.ParameterError, match="posture"):
        imp.CartesianImpedance(gen3, k_t=1.0, k_o=1.0, posture_damping=1.0)
    with pytest.raises(imp.NonFiniteError):
        imp.CartesianImpedance(gen3, k_t=np.nan, k_o=1.0)
    with pytest.raises(imp.ParameterError, match="finite"):
        imp.HoganImpedance(gen3, mass=1.0, stiffness=np.nan)
    with pytest.raises(imp.ParameterError, match="setpoint"):
        imp.CartesianImpedance(gen3, k_t=1.0, k_o=1.0, setpoint_time_constant=-1.0)


def test_law_parameters_lists_every_keyword_with_its_doc() -> None:
    rows = imp._impedance.law_parameters("CartesianImpedance")
    names = [r[0] for r in rows]
    assert names[:2] == ["k_o", "k_t"] and all(r[1] for r in rows[:2]) and not any(r[1] for r in rows[2:])
    docs = {r[0]: r[2] for r in rows}
    assert "[N/m]" in docs["k_t"] and "[N·m·s/rad]" in docs["joint_damping"]
    with pytest.raises(imp.ParameterError):
        imp._impedance.law_parameters("NoSuchLaw")


def test_the_dual_arm_law_round_trips_too() -> None:
    ur5 = imp.Model.builtin("ur5")
    bases = []
    for y in (0.45, -0.45):
        b = np.eye(4)
        b[1, 3] = y
        bases.append(b)
    turned = np.eye(4)
    turned[:3, :3] = [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    grasps = (np.eye(4), turned)
    law = imp.CooperativeImpedance(
        (ur5, ur5), bases=bases, grasps=grasps, kp=2000.0, ki=500.0, kd=100.0,
        object_mass=1.3792, object_inertia=[0.03, 0.03, 0.0123],
        external_damping=[1300, 1300, 1500, 10, 10, 10], external_stiffness=[650, 650, 800, 1.5, 1.5, 10],
        internal_mass=[2, 1, 2, 2, 2, 2], internal_damping=[1e3, 1e3, 1e3, 80, 80, 80], internal_stiffness=[370, 500, 370, 2, 2, 2],
        limits=(imp.SafetyLimits(ur5), imp.SafetyLimits(ur5, effort=100.0)),
    )
    p = law.params
    again = imp.CooperativeImpedance((ur5, ur5), **p)
    assert again.params == p
    assert p["limits"][1]["effort"] == [100.0] * 6 and p["external"] is True
    q = np.array([0.0, -1.2, 1.5, -1.9, -1.57, 0.0])
    obj = np.eye(4)
    obj[:3, 3] = [0.4, 0.0, 0.3]
    zero = (np.zeros(6), np.zeros(6))
    for a, b in zip(law.update((q, q), zero, zero, obj, dt=1e-3), again.update((q, q), zero, zero, obj, dt=1e-3)):
        np.testing.assert_array_equal(a.tau, b.tau)
    with pytest.raises(imp.ParameterError, match=r"bases\[1\]"):
        skewed = bases[1].copy()
        skewed[0, 0] = 2.0
        imp.CooperativeImpedance((ur5, ur5), **{**p, "bases": [bases[0], skewed]})
    # A run-time change by name, and a construction-only one refused by name.
    law.set_params(external=False)
    assert law.params == {**p, "external": False}
    with pytest.raises(imp.ParameterError, match="object_mass.*only a new law can change it"):
        law.set_params(object_mass=2.0, internal=False)
    assert law.params["internal"] is True


@pytest.mark.parametrize("kind", sorted(LAWS))
def test_set_params_of_its_own_params_changes_nothing(gen3: imp.Model, kind: str) -> None:
    law, twin = LAWS[kind](gen3), LAWS[kind](gen3)
    torques(law, gen3, kind)
    torques(twin, gen3, kind)
    before = law.params
    law.set_params(**before)
    assert law.params == before
    np.testing.assert_array_equal(torques(law, gen3, kind), torques(twin, gen3, kind))


def test_set_params_is_the_typed_setters_and_refuses_what_only_construction_sets(gen3: imp.Model) -> None:
    make = LAWS["CartesianImpedance"]
    by_name, typed = make(gen3), make(gen3)
    torques(by_name, gen3, "CartesianImpedance")
    torques(typed, gen3, "CartesianImpedance")
    by_name.set_params(k_t=np.array([700.0, 700.0, 700.0]), k_o=7.0, posture=Q_HOME_GEN3 + 0.1)
    typed.set_stiffness(k_t=700.0, k_o=7.0)
    typed.set_posture(Q_HOME_GEN3 + 0.1)
    assert by_name.params == typed.params
    np.testing.assert_array_equal(torques(by_name, gen3, "CartesianImpedance"), torques(typed, gen3, "CartesianImpedance"))
    np.testing.assert_array_equal(by_name.params["k_t"], np.eye(3) * 700.0)

    before = by_name.params
    with pytest.raises(imp.ParameterError, match=r"`tank`: only a new law can change it.*\(tank: An energy tank"):
        by_name.set_params(k_t=900.0, tank=None)
    with pytest.raises(imp.ParameterError, match="frame"):
        by_name.set_params(frame=0)
    with pytest.raises(TypeError, match=r"CartesianImpedance.set_params\(\) got an unexpected keyword argument 'k_q'"):
        by_name.set_params(k_q=1.0)
    with pytest.raises(imp.ParameterError, match=r"`k_t`.*\[N/m\].*got str"):
        by_name.set_params(k_t="stiff")
    with pytest.raises(imp.ParameterError, match=r"`k_t`.*\[N/m\]"):
        by_name.set_params(k_t=-1.0)
    with pytest.raises(imp.ShapeError, match="posture"):
        by_name.set_params(posture=np.zeros(5))
    assert by_name.params == before, "a refused change changes nothing"

    # `None` is the default (no Cartesian damping); the new limits hold from the next step.
    by_name.set_params(cartesian_damping=None, limits=imp.SafetyLimits(gen3, effort=2.0))
    assert by_name.params["cartesian_damping"] is None
    assert np.abs(torques(by_name, gen3, "CartesianImpedance")).max() <= 2.0 + 1e-12


def test_friction_compensation_is_a_keyword_of_every_law(gen3: imp.Model) -> None:
    plain = imp.JointPid(gen3, kp=100.0, ki=0.0, kd=5.0)
    law = imp.JointPid(gen3, kp=100.0, ki=0.0, kd=5.0, friction={"coulomb": 1.5, "viscous": 0.2})
    f = law.params["friction"]
    assert f["coulomb"] == [1.5] * 7 and f["viscous"] == [0.2] * 7 and f["direction"] == "velocity"
    q, qd = Q_HOME_GEN3, np.full(7, 0.5)
    extra = law.update(q, qd, Q_HOME_GEN3, dt=1e-3).tau - plain.update(q, qd, Q_HOME_GEN3, dt=1e-3).tau
    np.testing.assert_allclose(extra, 1.5 * np.tanh(0.5 / 0.01) + 0.2 * 0.5, rtol=1e-12)
    law.set_params(friction=None)
    assert law.params["friction"] is None
    with pytest.raises(imp.ParameterError, match=r"friction\.coulomb.*\(friction: Joint friction compensation"):
        imp.JointPid(gen3, kp=100.0, ki=0.0, kd=5.0, friction={"coulomb": -1.0})
    with pytest.raises(imp.ParameterError, match=r"`friction`.*unknown field `colomb`"):
        imp.JointPid(gen3, kp=100.0, ki=0.0, kd=5.0, friction={"colomb": 1.0})


def test_limit_avoidance_is_a_keyword_of_every_law(gen3: imp.Model) -> None:
    law = imp.JointPid(gen3, kp=100.0, ki=0.0, kd=5.0, limit_avoidance={"margin": 0.2})
    a = law.params["limit_avoidance"]
    assert a["margin"] == [0.2] * 7 and a["stiffness"] == [100.0] * 7 and a["profile"] == "exponential"
    law.set_params(limit_avoidance=None)
    assert law.params["limit_avoidance"] is None
    with pytest.raises(imp.ParameterError, match=r"limit_avoidance\.margin"):
        imp.JointPid(gen3, kp=100.0, ki=0.0, kd=5.0, limit_avoidance={"margin": 0.0})


def test_s1_smooth_stiffness_keywords(gen3: imp.Model) -> None:
    law = imp.HoganImpedance(gen3, mass=2.0, stiffness=200.0, damping_ratio=0.8,
                             stiffness_time_constant=0.1, keep_damping_ratio=True)
    p = law.params
    assert p["stiffness_time_constant"] == 0.1 and p["keep_damping_ratio"] is True
    with pytest.raises(imp.ParameterError, match="stiffness_time_constant.*only a new law"):
        law.set_params(stiffness_time_constant=0.2)
    with pytest.raises(imp.ParameterError, match="stiffness_time_constant"):
        imp.HoganImpedance(gen3, mass=2.0, stiffness=200.0, stiffness_time_constant=-1.0)
