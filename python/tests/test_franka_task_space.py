"""S0's task dynamics on a Franka we did not write (`franka-sim`, issue 29 point 7): a
figure-eight streamed from Python at 20 Hz into the 1 kHz loop (pose, twist and acceleration,
carried along its motion between samples), with and without the feed-forward, on franka-sim's
MuJoCo FR3 and, by the same script, on our simulator's Panda. Errors are sampled from the
loop's telemetry (the tip against the target of the same period) on robot time.

Like the other franka-sim tests the server is paced by the wall clock: the test command runs it
in its quiet last step."""

from __future__ import annotations

import math
from typing import Any, Dict, List, Tuple

import numpy as np
import pytest

import impedance_control as imp
from _franka_sim import franka_address, run_for  # noqa: F401 (a fixture)
PERIOD = 4.0  # [s] one figure-eight
SIZE = 0.12  # [m] its width along y (height along z: half)
Q0 = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])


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


def test_the_feedforward_tracks_a_streamed_figure_eight_on_franka_sim_and_on_our_simulator(franka_address: str) -> None:
    panda = imp.Model.builtin("franka_panda")
    results: Dict[str, Dict[str, Any]] = {}
    for on in (False, True):
        name = "feed-forward" if on else "plain"
        loop = imp.RealtimeLoop(sim=imp.Sim("franka_panda", q0=Q0), controller=law(panda, on),
                                paced=True, reference_horizon=0.1)
        results[f"simulator {name}"] = track(loop)
        for friction in (False, True):
            robot = imp.Franka(franka_address)
            loop = imp.RealtimeLoop(robot=robot, controller=law(robot.model, on, friction),
                                    reference_horizon=0.1)
            results[f"franka-sim {name}{' + friction' if friction else ''}"] = track(loop)
    for name, r in results.items():
        print(f"figure-eight {name}: worst {r['worst'] * 1e3:.2f} mm, rms {r['rms'] * 1e3:.2f} mm "
              f"({r['stats']['steps']} periods)")
        assert r["stats"]["cause"] == "requested" and r["stats"]["stopped_still"], (name, r["stats"])
    # Our simulator (no joint friction): the feed-forward takes the arm's inertia off the spring.
    assert results["simulator feed-forward"]["rms"] < 0.5 * results["simulator plain"]["rms"], results
    # franka-sim's joints carry 0.25–1.14 N·m of Coulomb friction: uncompensated, its lag
    # dominates and the feed-forward changes little (EXPERIMENTS.md reports the numbers).
    # Compensated, the feed-forward lowers the error — by less than on our simulator: its Λ(q)
    # is our Panda URDF's (franka-sim serves none), not the FR3 MJCF's masses and armature,
    # and the wall-clock-paced server varies from run to run (ratios 0.57–0.81 seen).
    with_friction = results["franka-sim plain + friction"]["rms"]
    assert results["franka-sim feed-forward + friction"]["rms"] < 0.9 * with_friction, results
