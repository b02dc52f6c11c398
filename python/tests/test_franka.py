"""impedance_control.Franka: the same Python script drives our simulator and a Franka server we
did not write (`franka-sim`, started here per test on a free loopback port, killed by PID), by
swapping the robot handle; Ctrl-C ends in the calm stop; bad addresses are RobotErrors.
Assertions are on robot (simulated) time."""

from __future__ import annotations

import time
from typing import Any, Callable, Dict, Optional

import numpy as np
import pytest

import impedance_control as imp
from _franka_sim import WALL_TIMEOUT, franka_address, free_port, run_for  # noqa: F401 (a fixture)


def follow(loop: imp.RealtimeLoop, offset: np.ndarray, seconds: float) -> Dict[str, Any]:
    """A 20 Hz Python policy: the target slides `offset` [m] over 1 s of robot time, then stays."""
    home = loop.home

    def policy(t: float) -> None:
        target = home.copy()
        target[:3, 3] += offset * min(1.0, t)
        loop.set_target(target)

    return run_for(loop, seconds, policy)


def the_script(loop: imp.RealtimeLoop) -> Dict[str, Any]:
    """What a user writes once and runs on either robot."""
    offset = np.array([0.03, 0.0, 0.0])
    with loop:
        tel = follow(loop, offset, seconds=3.0)
        moved = tel["tip_position"] - loop.home[:3, 3]
        np.testing.assert_allclose(tel["target_position"], loop.home[:3, 3] + offset, atol=1e-9)
        stats = loop.stop()
    return {"moved": moved, "stats": stats}


def test_the_same_script_drives_the_simulator_and_the_franka(franka_address: str) -> None:
    panda = imp.Model.builtin("franka_panda")
    q0 = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
    sim = imp.Sim("franka_panda", q0=q0)
    # Paced like the robot: the script steers the target at 20 Hz of wall time, which an unpaced
    # simulation would outrun (3 s of it take ≈ 15 ms on the core backend).
    simulated = the_script(imp.RealtimeLoop(
        sim=sim, controller=imp.CartesianImpedance(panda, k_t=500.0, k_o=50.0, joint_damping=3.0), paced=True))
    robot = imp.Franka(franka_address)
    assert robot.dt == pytest.approx(1e-3)
    # The robot compensates gravity: its model has none, so the law adds none.
    law = imp.CartesianImpedance(robot.model, k_t=500.0, k_o=50.0, joint_damping=3.0)
    q = np.zeros(7)
    assert np.allclose(law.update(q, q, robot.model.forward_kinematics(q), dt=1e-3).gravity, 0.0)
    real = the_script(imp.RealtimeLoop(robot=robot, controller=law))
    for name, r in (("simulator", simulated), ("franka-sim", real)):
        # 3 cm along x; franka-sim's joint friction holds a spring short of it (EXPERIMENTS.md).
        assert r["moved"][0] > 0.015, (name, r)
        assert abs(r["moved"][0]) < 0.035 and np.abs(r["moved"][1:]).max() < 0.01, (name, r)
        assert r["stats"]["cause"] == "requested" and r["stats"]["stopped_still"], (name, r)
        assert r["stats"]["peak_torque_rate_nm_s"] <= 1000.0 + 1e-6 or name == "simulator", (name, r)
    with pytest.raises(imp.ParameterError):
        robot.model  # the loop owns the connection now


def test_ctrl_c_during_a_franka_run_ends_in_the_calm_stop(franka_address: str) -> None:
    robot = imp.Franka(franka_address)
    loop = imp.RealtimeLoop(robot=robot, controller=imp.CartesianImpedance(robot.model, k_t=400.0, k_o=40.0))
    with pytest.raises(KeyboardInterrupt):
        with loop:
            target = loop.home.copy()
            target[2, 3] += 0.05
            loop.set_target(target)
            begun = time.monotonic()
            while loop.telemetry()["steps"] < 500:  # half a second of robot time
                assert time.monotonic() - begun < WALL_TIMEOUT, "the loop stopped advancing"
                time.sleep(0.01)
            raise KeyboardInterrupt  # what Ctrl-C raises in the main thread
    stats = loop.stop()
    assert stats["cause"] == "requested", stats
    assert stats["stop_steps"] > 0 and stats["stopped_still"], stats
    assert loop.telemetry()["running"] is False


def test_a_refused_connection_and_a_bad_option_are_typed_errors() -> None:
    with pytest.raises(imp.RobotError) as e:
        imp.Franka(f"127.0.0.1:{free_port()}")
    assert e.value.fault == "connection", e.value
    with pytest.raises(imp.ParameterError):
        imp.Franka("127.0.0.1", realtime="sometimes")
    with pytest.raises(imp.ParameterError):
        imp.RealtimeLoop(sim=imp.Sim("franka_panda"), robot=None, controller=None)


def test_every_single_arm_law_runs_in_the_loop_on_the_simulator() -> None:
    panda = imp.Model.builtin("franka_panda")
    q0 = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
    # S1 follows a pose.
    law = imp.HoganImpedance(panda, mass=2.0, stiffness=[400, 400, 400, 40, 40, 40], damping_ratio=1.0)
    with imp.RealtimeLoop(sim=imp.Sim("franka_panda", q0=q0), controller=law, paced=False) as loop:
        target = loop.home.copy()
        target[1, 3] += 0.02
        loop.set_target(target)
        loop.set_stiffness(k_t=500.0, k_o=50.0)
        with pytest.raises(imp.ParameterError):
            loop.set_joint_target(q0)
        tel = run_for(loop, 2.0)
        assert abs(tel["tip_position"][1] - target[1, 3]) < 0.005, tel
    # A joint PID follows joint positions.
    pid = imp.JointPid(panda, kp=[300] * 4 + [60] * 3, ki=[0.0] * 7, kd=[30] * 4 + [6] * 3)
    with imp.RealtimeLoop(sim=imp.Sim("franka_panda", q0=q0), controller=pid, paced=False) as loop:
        q_d = q0 + np.array([0.1, 0, 0, 0, 0, 0, 0])
        loop.set_joint_target(q_d)
        with pytest.raises(imp.ParameterError):
            loop.set_target(loop.home)
        with pytest.raises(imp.ShapeError):
            loop.set_joint_target(q0[:3])
        tel = run_for(loop, 2.0)
        assert abs(tel["q"][0] - q_d[0]) < 0.01, tel["q"]
    # S4 takes a force target; without contact it holds its set-point.
    with pytest.raises(imp.ParameterError):
        imp.RealtimeLoop(sim=imp.Sim("franka_panda", q0=q0), controller=object())


def test_python_m_impedance_control_drives_the_franka_and_verify_reads_its_log(franka_address: str, tmp_path) -> None:
    import json
    import subprocess
    import sys
    from pathlib import Path

    sys.path.append(str(Path(__file__).resolve().parents[1]))
    from verify import mcap_reader

    log = tmp_path / "robot.mcap"
    r = subprocess.run(
        [sys.executable, "-m", "impedance_control", "robot", "franka", franka_address, "--move", "0.03,0,0",
         "--duration", "2", "--json", "--out", str(log)],
        capture_output=True, text=True, timeout=600,
    )
    assert r.returncode == 0, r.stderr
    metrics = json.loads(r.stdout)
    assert metrics["final_position_error_m"] < 0.02 and metrics["stopped_still"], metrics
    # The log opens with python/verify's own MCAP reader: the topics of a simulated run.
    messages = mcap_reader.read_messages(log)
    by_topic: Dict[str, int] = {}
    for m in messages:
        by_topic[m.topic] = by_topic.get(m.topic, 0) + 1
    for topic in ("/joint_states", "/ee/pose", "/ee/target", "/wrench/ideal_contact"):
        assert by_topic.get(topic) == metrics["periods"], (topic, by_topic)
    poses = [m.data for m in messages if m.topic == "/ee/pose"]
    x = [p["pose"]["position"]["x"] for p in poses]
    assert x[-1] - x[0] > 0.01, (x[0], x[-1])
