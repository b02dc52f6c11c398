"""S0's task dynamics on a Franka we did not write (`franka-sim`, issue 29 point 7): a
figure-eight streamed from Python at 20 Hz into the 1 kHz loop (pose, twist and acceleration,
carried along its motion between samples), with and without the feed-forward, on franka-sim's
MuJoCo FR3 and, by the same script, on our simulator's Panda. Errors are sampled from the
loop's telemetry (the tip against the target of the same period) on robot time.

Like the other franka-sim tests the server is paced by the wall clock: the test command runs it
in its quiet last step."""

from __future__ import annotations

import json
import math
import subprocess
import sys
import time
from pathlib import Path
from typing import Any, Callable, Dict, List, Tuple

import numpy as np
import pytest

import impedance_control as imp
from _franka_sim import WALL_TIMEOUT, franka_address, fr3_urdf, run_for  # noqa: F401 (a fixture)
PERIOD = 4.0  # [s] one figure-eight
SIZE = 0.12  # [m] its width along y (height along z: half)
Q0 = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
FRANKA_SIM_START = np.array([0.0, 0.0, 0.0, -1.57, 0.0, 1.57, 0.785])  # its ARM_INITIAL_Q


def phase(t: float) -> Tuple[float, float, float]:
    """θ, θ̇, θ̈: the speed ramped up by a minimum-jerk profile over the first period."""
    w, tr = 2.0 * math.pi / PERIOD, PERIOD
    if t >= tr:
        return w * (0.5 * tr + (t - tr)), w, 0.0
    u = max(t / tr, 0.0)
    s = u**3 * (10.0 - 15.0 * u + 6.0 * u * u)
    sd = 30.0 * u * u * (1.0 - u) ** 2
    return w * tr * u**4 * (2.5 - 3.0 * u + u * u), w * s, w * sd / tr


def figure_eight(t: float, home: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Gerono's lemniscate through `home`'s tip in the y-z plane: pose, twist, acceleration."""
    a = 0.5 * SIZE
    th, thd, thdd = phase(t)
    s1, c1, s2, c2 = math.sin(th), math.cos(th), math.sin(2 * th), math.cos(2 * th)
    pose = home.copy()
    pose[1, 3] += a * s1
    pose[2, 3] += 0.5 * a * s2
    v = np.array([0.0, a * c1 * thd, a * c2 * thd, 0.0, 0.0, 0.0])
    acc = np.array([0.0, a * (c1 * thdd - s1 * thd**2), a * (c2 * thdd - 2 * s2 * thd**2), 0.0, 0.0, 0.0])
    return pose, v, acc


# franky-sim's fr3.xml: `frictionloss` [N·m] per joint and `damping` [N·m·s/rad] (all joints):
# known friction the law may compensate (issue 28's `friction`), as an identified one would be.
MJCF_FRICTION = {"coulomb": [1.137] * 4 + [0.763, 0.44, 0.248], "viscous": [0.21] * 7}


def law(model: imp.Model, feedforward: bool, friction: bool = False) -> imp.CartesianImpedance:
    extra: Dict[str, Any] = {"friction": MJCF_FRICTION} if friction else {}
    return imp.CartesianImpedance(
        model, k_t=800.0, k_o=50.0, joint_damping=1.0,
        cartesian_damping=[90.0, 90.0, 90.0, 3.0, 3.0, 3.0], feedforward=feedforward, **extra,
    )


def track(loop: imp.RealtimeLoop) -> Dict[str, Any]:
    """Stream the figure-eight at 20 Hz for two periods of robot time; the worst and rms
    tip-to-target distance over the second period (full speed), and the loop's statistics."""
    errors: List[float] = []
    with loop:
        home = loop.home

        def policy(t: float) -> None:
            if t >= PERIOD:
                tel = loop.telemetry()
                errors.append(float(np.linalg.norm(tel["tip_position"] - tel["target_position"])))
            pose, v, acc = figure_eight(t, home)
            loop.set_target(pose, velocity=v, acceleration=acc)

        run_for(loop, 2 * PERIOD, policy)
        stats = loop.stop()
    assert len(errors) > 20, len(errors)
    e = np.array(errors)
    return {"worst": float(e.max()), "rms": float(np.sqrt((e**2).mean())), "stats": stats}


def test_the_feedforward_tracks_a_streamed_figure_eight_on_franka_sim_and_on_our_simulator(franka_address: str, tmp_path: Path) -> None:
    panda = imp.Model.builtin("franka_panda")
    fr3, _ = fr3_urdf(tmp_path, Q0.tolist())  # the plant's own model (checked in the step test)
    results: Dict[str, Dict[str, Any]] = {}
    for on in (False, True):
        name = "feed-forward" if on else "plain"
        loop = imp.RealtimeLoop(sim=imp.Sim("franka_panda", q0=Q0), controller=law(panda, on),
                                paced=True, reference_horizon=0.1)
        results[f"simulator {name}"] = track(loop)
        for friction, urdf in ((False, None), (True, None), (True, fr3)):
            loop, _ = on_franka(franka_address, urdf, lambda m: law(m, on, friction), reference_horizon=0.1)
            key = f"franka-sim {name}{' + friction' if friction else ''}{', FR3 model' if urdf else ''}"
            results[key] = track(loop)
    for name, r in results.items():
        print(f"figure-eight {name}: worst {r['worst'] * 1e3:.2f} mm, rms {r['rms'] * 1e3:.2f} mm "
              f"({r['stats']['steps']} periods)")
        assert r["stats"]["cause"] == "requested" and r["stats"]["stopped_still"], (name, r["stats"])
    # Our simulator (no joint friction): the feed-forward takes the arm's inertia off the spring.
    assert results["simulator feed-forward"]["rms"] < 0.5 * results["simulator plain"]["rms"], results
    # franka-sim's joints carry 0.25–1.14 N·m of Coulomb friction: uncompensated, its lag
    # dominates and the feed-forward changes little (EXPERIMENTS.md reports the numbers).
    # Compensated, the feed-forward lowers the error — by less than on our simulator: its Λ(q)
    # is that of the URDF franka-sim serves (the FR3's links without the MJCF's armature and
    # hand), and the wall-clock-paced server varies from run to run (ratios 0.57–0.81 seen).
    with_friction = results["franka-sim plain + friction"]["rms"]
    assert results["franka-sim feed-forward + friction"]["rms"] < 0.9 * with_friction, results
    # With the plant's own model (the MJCF's FR3: its armature and hand in Λ(q)) the
    # feed-forward lowers the error further.
    with_fr3 = results["franka-sim plain + friction, FR3 model"]["rms"]
    assert results["franka-sim feed-forward + friction, FR3 model"]["rms"] < 0.9 * with_fr3, results


STEP = 0.03  # [m] the target's step along the base x


def on_franka(address: str, urdf: Any, law_of: Callable[[imp.Model], Any], **options: Any) -> Tuple[imp.RealtimeLoop, imp.Model]:
    """A `RealtimeLoop` on the Franka at `address` (its model from `urdf`, or the one it
    serves) running `law_of(model)`, and that model (the loop takes the connection)."""
    robot = imp.Franka(address, urdf=urdf)
    model = robot.model
    return imp.RealtimeLoop(robot=robot, controller=law_of(model), **options), model


def step_law(model: imp.Model, osc: bool, friction: bool) -> imp.CartesianImpedance:
    """S0 (K_t = 800 N/m, K_o = 50 N·m/rad, critically damped for 2 kg / 0.2 kg·m², the
    feed-forward on, as the osc mode needs) or its osc mode on the same apparent masses."""
    extra: Dict[str, Any] = {"friction": {**MJCF_FRICTION, "direction": "velocity"}} if friction else {}
    if osc:
        extra.update(mode="osc", osc_mass=[2.0, 2.0, 2.0, 0.2, 0.2, 0.2])
    return imp.CartesianImpedance(
        model, k_t=800.0, k_o=50.0, joint_damping=1.0, feedforward=True,
        cartesian_damping=[80.0, 80.0, 80.0, 6.3, 6.3, 6.3], **extra,
    )


def step_response(loop: imp.RealtimeLoop, model: imp.Model) -> Dict[str, Any]:
    """Hold 0.5 s, step the target STEP along x, follow 1.5 s of robot time: the largest
    motion off the x axis and rotation from the start, and the x reached (the tip read from
    the loop's telemetry every few ms, its orientation from the joints)."""
    off: List[float] = []
    turn: List[float] = []
    x_end = float("nan")
    with loop:
        home = loop.home
        target = home.copy()
        target[0, 3] += STEP
        r0 = home[:3, :3]
        begun = time.monotonic()
        start = run_for(loop, 0.0)  # its first period
        stepped = False
        while True:
            tel = loop.telemetry()
            t = tel["t"] - start["t"]
            if t >= 2.0:
                break
            if t >= 0.5:
                if not stepped:
                    loop.set_target(target)
                    stepped = True
                d = np.asarray(tel["tip_position"]) - home[:3, 3]
                off.append(float(np.hypot(d[1], d[2])))
                r = model.forward_kinematics(np.asarray(tel["q"]))[:3, :3]
                c = (np.trace(r0.T @ r) - 1.0) / 2.0
                turn.append(float(np.arccos(np.clip(c, -1.0, 1.0))))
                x_end = float(d[0])
            assert time.monotonic() - begun < WALL_TIMEOUT, "the loop stopped advancing"
            time.sleep(0.002)
        stats = loop.stop()
    assert len(off) > 50, len(off)
    return {"off": max(off), "turn": max(turn), "x": x_end, "stats": stats}


def test_the_osc_mode_decouples_a_step_on_franka_sim_and_on_our_simulator(franka_address: str, tmp_path: Path) -> None:
    # The FR3 franka-sim simulates, as a URDF (its MJCF converted in the server's Python),
    # checked against MuJoCo's own mass matrix, armature included.
    q_check = [0.1, -0.5, 0.2, -2.0, 0.3, 1.6, 0.5]
    fr3, m_mujoco = fr3_urdf(tmp_path, q_check)
    m_ours = imp.Model.from_urdf(fr3, ee_frame="fr3_link8").mass_matrix(np.array(q_check))
    np.testing.assert_allclose(m_ours, m_mujoco, rtol=0, atol=1e-9)
    panda = imp.Model.builtin("franka_panda")
    results: Dict[str, Dict[str, Any]] = {}
    for osc in (False, True):
        name = "osc" if osc else "S0"
        loop = imp.RealtimeLoop(sim=imp.Sim("franka_panda", q0=Q0), controller=step_law(panda, osc, False),
                                paced=True)
        results[f"simulator {name}"] = step_response(loop, panda)
        for model_name, urdf in (("the URDF it serves", None), ("the MJCF's FR3", fr3)):
            loop, model = on_franka(franka_address, urdf, lambda m: step_law(m, osc, True))
            results[f"franka-sim {name}, {model_name}"] = step_response(loop, model)
    for name, r in results.items():
        print(f"step {STEP * 1e3:.0f} mm along x, {name}: off the axis {r['off'] * 1e3:.3f} mm, "
              f"rotation {r['turn'] * 1e3:.3f} mrad, x reached {r['x'] * 1e3:.2f} mm "
              f"({r['stats']['steps']} periods)")
        assert r["stats"]["cause"] == "requested" and r["stats"]["stopped_still"], (name, r["stats"])
    sim_s0, sim_osc = results["simulator S0"], results["simulator osc"]
    fr3_s0, fr3_osc = results["franka-sim S0, the MJCF's FR3"], results["franka-sim osc, the MJCF's FR3"]
    # Our simulator (the law's model is the plant's): the osc mode moves the tip off the step's
    # axis and turns it by under 0.3 of S0's (0.18 and 0.12 seen) …
    assert sim_osc["off"] < 0.3 * sim_s0["off"] and sim_osc["turn"] < 0.3 * sim_s0["turn"], results
    # … on franka-sim only with the plant's own model (the MJCF's FR3): off the axis under half
    # of S0's (0.25 seen), turned less; with the URDF franka-sim serves (no armature: joint 7's
    # inertia 10⁻⁴ kg·m² against the MJCF's 0.076) its Λ maps the step into the wrist (53 mrad
    # against S0's 20 seen) — reported, not asserted.
    assert fr3_osc["off"] < 0.5 * fr3_s0["off"] and fr3_osc["turn"] < fr3_s0["turn"], results
    for r in (sim_osc, fr3_osc):
        assert abs(r["x"] - STEP) < 0.001, results


QG = np.array([0.4, -0.3, 0.5, -2.1, 0.4, 1.9, 0.3])  # a general posture, off the symmetric start


def manipulability(model: imp.Model, q: Any) -> float:
    """Yoshikawa's √det(J Jᵀ) of the controlled frame at `q`."""
    j = model.jacobian(np.asarray(q))
    return float(np.sqrt(np.linalg.det(j @ j.T)))


def self_motion(loop: imp.RealtimeLoop, model: imp.Model) -> Dict[str, float]:
    """Hold the tip for 5 s of robot time: the manipulability at the start and the end, and
    the largest tip motion (20 Hz samples)."""
    moved: List[float] = []
    with loop:
        home = loop.home
        q0 = np.asarray(run_for(loop, 0.0)["q"])

        def watch(_: float) -> None:
            moved.append(float(np.linalg.norm(loop.telemetry()["tip_position"] - home[:3, 3])))

        q1 = np.asarray(run_for(loop, 5.0, watch)["q"])
        stats = loop.stop()
    assert stats["cause"] == "requested" and stats["stopped_still"], stats
    return {"w0": manipulability(model, q0), "w1": manipulability(model, q1), "tip": max(moved)}


def hold_with_manipulability(model: imp.Model, gain: float, friction: bool) -> imp.CartesianImpedance:
    """S0 holding the tip (K_t = 800 N/m, K_o = 50 N·m/rad) with a null-space posture of no
    stiffness (damping 5 N·m·s/rad) and the manipulability task of gain `gain`."""
    extra: Dict[str, Any] = {"friction": {**MJCF_FRICTION, "direction": "velocity"}} if friction else {}
    return imp.CartesianImpedance(
        model, k_t=800.0, k_o=50.0, cartesian_damping=[80.0, 80.0, 80.0, 6.3, 6.3, 6.3],
        posture=QG.tolist(), posture_stiffness=0.0, posture_damping=5.0, manipulability_gain=gain,
        **extra,
    )


def test_the_manipulability_task_climbs_on_franka_sim_and_on_our_simulator(franka_address: str, tmp_path: Path) -> None:
    fr3, _ = fr3_urdf(tmp_path, QG.tolist())
    panda = imp.Model.builtin("franka_panda")
    results: Dict[str, Dict[str, float]] = {}
    for gain in (0.0, 50.0):
        loop = imp.RealtimeLoop(sim=imp.Sim("franka_panda", q0=QG), paced=True,
                                controller=hold_with_manipulability(panda, gain, False))
        results[f"simulator, gain {gain:g}"] = self_motion(loop, panda)
        # franka-sim starts at its own posture: a joint PID takes the arm to QG first.
        move, _ = on_franka(franka_address, fr3, lambda m: imp.JointPid(
            m, kp=[300.0] * 4 + [60.0] * 3, ki=[0.0] * 7, kd=[30.0] * 4 + [6.0] * 3))
        with move:
            start = np.asarray(run_for(move, 0.0)["q"])

            def towards(t: float) -> None:
                s = min(t / 2.0, 1.0)
                move.set_joint_target(start + (3.0 - 2.0 * s) * s * s * (QG - start))

            run_for(move, 3.0, towards)
            move.stop()
        loop, model = on_franka(franka_address, fr3, lambda m: hold_with_manipulability(m, gain, True))
        results[f"franka-sim (FR3 model, friction compensated), gain {gain:g}"] = self_motion(loop, model)
    for name, r in results.items():
        print(f"manipulability, {name}: w {r['w0']:.5f} -> {r['w1']:.5f} ({100 * (r['w1'] / r['w0'] - 1):+.2f} %), "
              f"tip within {r['tip'] * 1e3:.2f} mm")
    for plant in ("simulator", "franka-sim (FR3 model, friction compensated)"):
        still, climbing = results[f"{plant}, gain 0"], results[f"{plant}, gain 50"]
        # Without the task the posture only damps: w stays; with it w climbs along the
        # self-motion while S0 holds the tip.
        assert abs(still["w1"] / still["w0"] - 1.0) < 0.005, results
        assert climbing["w1"] > 1.05 * climbing["w0"], results
        assert climbing["tip"] < 0.005, results


def check_gains(address: str, *extra: str) -> Dict[str, Any]:
    """`impedance robot franka ADDRESS --check-gains --json …` through `python -m impedance_control`."""
    out = subprocess.run(
        [sys.executable, "-m", "impedance_control", "robot", "franka", address, "--check-gains", "--json", *extra],
        capture_output=True, text=True, timeout=WALL_TIMEOUT,
    )
    assert out.returncode == 0, out.stderr
    return dict(json.loads(out.stdout))


def test_check_gains_reads_the_robots_model_and_posture(franka_address: str, tmp_path: Path) -> None:
    """The gain guidance of the law a move would run, without moving: per axis the task inertia
    of the robot's model where the arm stands (franka-sim's start posture), the damping and the
    stiffness ranges at FCI's 1 ms — on the URDF the server serves and on the plant's FR3."""
    fr3, _ = fr3_urdf(tmp_path, list(FRANKA_SIM_START))
    served = imp.Franka(franka_address).model
    for name, model, extra in (("served URDF", served, ()),
                               ("the MJCF's FR3", imp.Model.from_urdf(fr3, ee_frame="fr3_link8"), ("--urdf", str(fr3)))):
        # Our own Λ at the start posture, beside the command's at the posture it read (the
        # server's settling leaves the arm within a hair of it).
        j = model.jacobian(FRANKA_SIM_START)
        lam = np.linalg.inv(j @ np.linalg.inv(model.mass_matrix(FRANKA_SIM_START)) @ j.T)
        time.sleep(1.5)  # the server takes the next client
        v = check_gains(franka_address, "--k-t", "500", "--k-o", "50", *extra)
        assert v["dt"] == 0.001 and v["law"] == "cartesian (S0)", v
        masses = np.array([a["mass"] for a in v["axes"]])
        print(f"check-gains, {name}: masses {np.round(masses, 5).tolist()}, "
              + ", ".join(f"{a['axis']} {'ok' if a['stable'] else 'UNSTABLE'}" for a in v["axes"]))
        np.testing.assert_allclose(masses, np.diag(lam), rtol=1e-3)
        for a in v["axes"]:
            assert a["stiffness"] == (500.0 if a["axis"] in "xyz" else 50.0), a
            # Its verdict follows its own range.
            assert a["stable"] == (a["stiffness"] < a["stable_below"]), a
        if name == "the MJCF's FR3":
            # On the plant's model the move's gains are stable on every axis (as every run on
            # franka-sim shows); the served URDF, whose joint 7 has no armature, puts rz's mass
            # at 10⁻⁴ kg·m² and calls K_o = 50 unstable at 1 ms — the guidance is the model's.
            assert all(a["stable"] for a in v["axes"]), v
            # The move's damping grows with √K_t (critical for 2 kg) and the stable range with
            # the damping (≈ 2 d / dt): past K_t ≈ 3·10⁷ N/m the spring outruns it, flagged.
            time.sleep(1.5)
            past = check_gains(franka_address, "--k-t", "1e8", *extra)
            assert not any(a["stable"] for a in past["axes"][:3]), past["axes"][:3]
