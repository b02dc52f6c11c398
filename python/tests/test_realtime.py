"""impedance_control.RealtimeLoop: law + simulator in a Rust thread while Python steers it."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import impedance_control

WALL_TIMEOUT = 60.0  # [s] only guards against a hang; nothing here asserts a speed


def wait_for_sim_time(loop: impedance_control.RealtimeLoop, t: float) -> dict:
    """Poll telemetry until the simulated time reaches `t` [s]."""
    deadline = time.monotonic() + WALL_TIMEOUT
    while time.monotonic() < deadline:
        tel = loop.telemetry()
        if tel["t"] >= t or not tel["running"]:
            return tel
        time.sleep(0.005)
    raise AssertionError(f"the loop did not reach t = {t} s")


def test_the_loop_follows_a_target_set_from_python() -> None:
    with impedance_control.RealtimeLoop(paced=False) as loop:
        start = wait_for_sim_time(loop, 0.2)
        target = loop.home.copy()
        target[2, 3] += 0.02
        loop.set_target(target)
        t_set = start["t"]
        end = wait_for_sim_time(loop, t_set + 2.0)
        np.testing.assert_allclose(end["target_position"], target[:3, 3])
        moved = end["tip_position"][2] - start["tip_position"][2]
        assert 0.01 < moved < 0.025, moved
        assert end["steps"] > start["steps"]
        assert end["q"].shape == (7,) and end["tau"].shape == (7,)


def test_a_stiffer_spring_set_from_python_tracks_closer() -> None:
    def error_after_step(k_t: float | None) -> float:
        # Paced: unpaced on a loaded machine the loop ran seconds of simulated time past 0.6 s
        # before Python read it, and both arms had settled.
        with impedance_control.RealtimeLoop(paced=True, max_steps=20_000) as loop:
            if k_t is not None:
                loop.set_stiffness(k_t=k_t, k_o=10.0)
            wait_for_sim_time(loop, 0.1)
            target = loop.home.copy()
            target[2, 3] += 0.02
            loop.set_target(target)
            tel = wait_for_sim_time(loop, 0.6)
            return float(np.linalg.norm(tel["tip_position"] - tel["target_position"]))

    soft, stiff = error_after_step(None), error_after_step(1000.0)
    assert stiff < 0.5 * soft, (soft, stiff)


def test_the_loop_runs_while_python_holds_the_gil() -> None:
    with impedance_control.RealtimeLoop(paced=True) as loop:
        wait_for_sim_time(loop, 0.05)
        before = loop.telemetry()["steps"]
        # A fixed amount of pure-Python work holds the GIL the whole time (no sleeps, no C
        # calls releasing it; tenths of a second in CPython, nothing is timed).
        x = 0
        for _ in range(3000):
            x += sum(i * i for i in range(1000))
        after = loop.telemetry()["steps"]
        assert after > before, "the loop stopped while Python held the GIL"
        stats = loop.stop()
    assert stats["steps"] >= after
    for key in ("period_jitter_us", "lateness_us", "control_us"):
        assert set(stats[key]) == {"p50", "p99", "p999", "max", "count"}
        assert stats[key]["p50"] <= stats[key]["p99"] <= stats[key]["max"] + 1.0
    assert loop.stop() == stats, "stop() twice returns the same statistics"
    assert loop.telemetry()["running"] is False


def test_bad_input_and_a_diverging_law_raise_typed_errors() -> None:
    with impedance_control.RealtimeLoop(paced=False, max_steps=1000) as loop:
        with pytest.raises(impedance_control.ShapeError):
            loop.set_target(np.zeros(3))
        bad = loop.home.copy()
        bad[0, 3] = np.nan
        with pytest.raises(impedance_control.NonFiniteError):
            loop.set_target(bad)
        with pytest.raises(impedance_control.ImpedanceError):
            loop.set_stiffness(k_t=-1.0, k_o=1.0)
    with pytest.raises(impedance_control.ParameterError):
        impedance_control.RealtimeLoop(max_steps=0)
    ur5 = impedance_control.Model.builtin("ur5")
    with pytest.raises(impedance_control.ParameterError):
        impedance_control.RealtimeLoop(controller=impedance_control.CartesianImpedance(ur5, k_t=1.0, k_o=1.0))
    gen3 = impedance_control.Model.builtin("kinova_gen3")
    unlimited = impedance_control.SafetyLimits(gen3, effort=np.full(7, np.inf))
    wild = impedance_control.CartesianImpedance(gen3, k_t=1e8, k_o=1e5, limits=unlimited)
    # Unpaced, the loop would run through a short budget before a loaded machine lets this
    # thread set the target (and the held home pose never diverges): a budget far beyond the
    # wait, and the wait counted from the simulated time at which the target went in.
    loop = impedance_control.RealtimeLoop(controller=wild, paced=False, max_steps=100_000_000)
    target = loop.home.copy()
    target[0, 3] += 0.05
    loop.set_target(target)
    t_set = loop.telemetry()["t"]
    with pytest.raises(impedance_control.DivergedError):
        wait_for_sim_time(loop, t_set + 10.0)
        loop.stop()
    with pytest.raises(impedance_control.DivergedError):
        loop.stop()


def test_the_policy_example_runs_and_prints_its_table() -> None:
    script = Path(__file__).resolve().parents[1] / "examples" / "realtime_policy.py"
    out = subprocess.run(
        [sys.executable, str(script), "--seconds", "0.6"],
        capture_output=True,
        text=True,
        timeout=WALL_TIMEOUT,
    )
    assert out.returncode == 0, out.stderr
    assert "idle Python" in out.stdout and "allocating Python" in out.stdout
    assert "jitter p50" in out.stdout
    print(out.stdout)


def test_a_loop_over_your_own_sim_takes_its_scene() -> None:
    panda = impedance_control.Model.builtin("franka_panda")
    q0 = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
    sim = impedance_control.Sim("franka_panda", q0=q0)
    law = impedance_control.CartesianImpedance(panda, k_t=400.0, k_o=30.0, joint_damping=2.0)
    with pytest.raises(impedance_control.ParameterError):
        impedance_control.RealtimeLoop(sim=sim)  # needs the controller for its robot
    ur5 = impedance_control.Model.builtin("ur5")
    with pytest.raises(impedance_control.ParameterError):
        impedance_control.RealtimeLoop(sim=sim, controller=impedance_control.CartesianImpedance(ur5, k_t=1.0, k_o=1.0))
    assert sim.time == 0.0, "a refused loop leaves the Sim as it was"
    with impedance_control.RealtimeLoop(sim=sim, controller=law, paced=False) as loop:
        assert loop.goal is None
        np.testing.assert_allclose(loop.home, panda.forward_kinematics(q0), atol=1e-9)
        target = loop.home.copy()
        target[0, 3] += 0.03
        loop.set_target(target)
        tel = wait_for_sim_time(loop, 2.0)
        assert abs(tel["tip_position"][0] - target[0, 3]) < 0.01, tel["tip_position"]
    with pytest.raises(impedance_control.ParameterError):
        sim.state()  # the loop owns the scene now


def test_a_reaction_switches_the_loop_to_its_reaction_target() -> None:
    gen3 = impedance_control.Model.builtin("kinova_gen3")
    law = impedance_control.CartesianImpedance(
        gen3, k_t=300.0, k_o=30.0, joint_damping=2.0,
        supervision={"observer": {"gain": 50.0},
                     "reactions": [{"when": {"force": {"axis": [1.0, 0.0, 0.0], "above": 2.0}}, "then": "report"}]},
    )
    with impedance_control.RealtimeLoop(controller=law, paced=False, max_steps=1_000_000) as loop:
        home = loop.home.copy()
        loop.set_reaction_target(home)
        wait_for_sim_time(loop, 0.05)
        into = home.copy()
        into[0, 3] += 0.15  # 5 cm into the skin
        loop.set_target(into)
        deadline = time.monotonic() + WALL_TIMEOUT
        while not loop.telemetry()["switched"]:
            assert loop.telemetry()["running"] and time.monotonic() < deadline
            time.sleep(0.002)
        with pytest.raises(impedance_control.ImpedanceError, match="reaction"):
            loop.set_target(into)
        switched = loop.telemetry()["t"]
        end = wait_for_sim_time(loop, switched + 3.0)
        assert np.linalg.norm(end["tip_position"] - home[:3, 3]) < 0.01
