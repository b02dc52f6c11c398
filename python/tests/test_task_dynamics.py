"""S0's task dynamics from Python: the feed-forward keywords, a reference's acceleration in
`update`, and a target streamed at 20 Hz into the 1 kHz loop, carried along its motion
between samples (`reference_horizon`) or held as it came."""

from __future__ import annotations

import time

import numpy as np
import pytest

import impedance_control as imp

WALL_TIMEOUT = 60.0  # [s] guards against a hang only; the assertions are on simulated time

GEN3 = imp.Model.builtin("kinova_gen3")
Q = np.array([0.1, 0.4, 0.3, -1.2, 0.3, 0.9, 1.2])


def s0(**task: object) -> imp.CartesianImpedance:
    return imp.CartesianImpedance(
        GEN3, k_t=400.0, k_o=20.0, joint_damping=0.5,
        cartesian_damping=[56.6, 56.6, 56.6, 2.0, 2.0, 2.0], **task,
    )


def test_the_task_keywords_are_checked_and_the_acceleration_is_read_only_with_them() -> None:
    with pytest.raises(imp.ParameterError, match="osc_mass"):
        s0(mode="osc", feedforward=True)
    with pytest.raises(imp.ParameterError, match="feedforward"):
        s0(mode="osc", osc_mass=2.0)
    with pytest.raises(imp.ParameterError, match="task_regularization"):
        s0(task_regularization=0.1)
    x = GEN3.forward_kinematics(Q)
    qd = np.zeros(7)
    a = np.array([0.5, -0.3, 0.2, 0.0, 0.0, 0.0])
    plain, ff = s0(), s0(feedforward=True)
    # Plain S0 ignores the acceleration; the feed-forward adds Jᵀ Λ a (plus c, zero at rest).
    t0 = plain.update(Q, qd, x, dt=1e-3).tau
    np.testing.assert_array_equal(plain.update(Q, qd, x, dt=1e-3, target_acceleration=a).tau, t0)
    t_ff = ff.update(Q, qd, x, dt=1e-3, target_acceleration=a).tau
    assert np.linalg.norm(t_ff - t0) > 0.1
    assert ff.params["feedforward"] is True
    with pytest.raises(imp.ImpedanceError):
        ff.update(Q, qd, x, dt=1e-3, target_acceleration=np.full(6, 1e9))


def circle(t: float, home: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A 4 cm circle at 0.5 Hz in the y-z plane through `home`'s tip, entered at rest over the
    first second (speed ramp), and its velocity and acceleration."""
    r, w = 0.04, np.pi
    ramp = min(t, 1.0)
    th = w * (t - 0.5 if t >= 1.0 else ramp**3 / 3.0 * (3.0 - 1.5 * ramp))  # ∫ of a smooth ramp
    thd = w * (1.0 if t >= 1.0 else ramp**2 * (3.0 - 2.0 * ramp))
    thdd = w * (0.0 if t >= 1.0 else 6.0 * ramp * (1.0 - ramp))
    pose = home.copy()
    pose[1, 3] += r * np.sin(th)
    pose[2, 3] += r * (np.cos(th) - 1.0)
    v = np.array([0.0, r * np.cos(th) * thd, -r * np.sin(th) * thd, 0.0, 0.0, 0.0])
    acc = np.array([0.0, r * (np.cos(th) * thdd - np.sin(th) * thd**2),
                    -r * (np.sin(th) * thdd + np.cos(th) * thd**2), 0.0, 0.0, 0.0])
    return pose, v, acc


def streamed_error(horizon: float) -> float:
    """Worst |tip − circle(t)| over simulated 1.5–3 s, the circle sent every 50 ms of simulated
    time (whenever Python sees a new 50 ms slot in the telemetry)."""
    law = s0(feedforward=True)
    worst = 0.0
    with imp.RealtimeLoop(controller=law, paced=True, reference_horizon=horizon) as loop:
        home = loop.home
        sent = -1
        deadline = time.monotonic() + WALL_TIMEOUT
        while time.monotonic() < deadline:
            tel = loop.telemetry()
            t = tel["t"]
            if t >= 3.0 or not tel["running"]:
                break
            slot = int(t / 0.05)
            if slot > sent:
                pose, v, a = circle(t, home)
                loop.set_target(pose, velocity=v, acceleration=a)
                sent = slot
            if t >= 1.5:
                worst = max(worst, float(np.linalg.norm(tel["tip_position"] - circle(t, home)[0][:3, 3])))
            time.sleep(0.002)
        else:
            raise AssertionError("the loop did not reach t = 3 s")
    return worst


def test_a_20_hz_stream_is_carried_between_its_samples() -> None:
    held, carried = streamed_error(0.0), streamed_error(0.1)
    print(f"20 Hz circle: worst error held {held * 1e3:.2f} mm, carried {carried * 1e3:.2f} mm")
    assert carried < 0.5 * held, (held, carried)
    with pytest.raises(imp.ParameterError, match="reference_horizon"):
        imp.RealtimeLoop(reference_horizon=-1.0)
    with imp.RealtimeLoop(paced=False) as loop:
        with pytest.raises(imp.NonFiniteError):
            loop.set_target(loop.home, velocity=np.full(6, np.nan))


def test_gain_guidance_shows_where_a_stiffer_spring_stops_being_stable() -> None:
    g = imp.gain_guidance("ur5-tracking", damping_ratio=0.01, stiffness=2000.0)
    assert [a["axis"] for a in g["axes"]] == ["x", "y", "z", "rx", "ry", "rz"]
    x, rx = g["axes"][0], g["axes"][3]
    # 2d/dt with d = 2ζ√(m k): the rotational axes (k/5, m/10) are past it, x is not.
    assert x["stable_below"] == pytest.approx(2 * 2 * 0.01 * np.sqrt(2.0 * 2000.0) / g["dt"])
    assert x["stable"] and not rx["stable"]
    with pytest.raises(imp.UnstableGainsError):
        imp.run("ur5-tracking", log=False, damping_ratio=0.01, stiffness=2000.0)
    with pytest.raises(imp.ParameterError, match="no Cartesian impedance"):
        imp.gain_guidance("dual-arm")
    osc = imp.gain_guidance("figure-eight", feedforward=True, mode="osc")
    assert osc["axes"][0]["mass"] == 2.0 and all(a["stable"] for a in osc["axes"])
