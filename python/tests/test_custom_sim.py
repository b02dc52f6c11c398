"""What a user building their own simulation meets: a start pose inside the joint limits (or an
error), surfaces that say which links they push and refuse to start with a link deep inside,
contact reports with point, link and force, and the custom-simulation example's plot."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import impedance_control as imp

REPO = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("name", imp.robots())
def test_a_built_in_robot_starts_at_its_ready_pose_inside_its_limits(name: str) -> None:
    sim = imp.Sim(name)
    q = sim.state()["q"]
    np.testing.assert_allclose(q, imp.ready_pose(name), atol=1e-12)
    model = imp.Model.builtin(name)
    assert np.all(q >= model.lower) and np.all(q <= model.upper)


def test_a_start_outside_the_joint_limits_is_refused() -> None:
    xml = (REPO / "urdf" / "franka_panda.urdf").read_text()
    with pytest.raises(imp.ParameterError, match="joint_4.*outside its limits.*zeros"):
        imp.Sim(urdf=xml)  # no q0: zeros, outside joint 4's [-3.07, -0.07]
    with pytest.raises(imp.ParameterError, match="outside its limits"):
        imp.Sim("franka_panda", q0=np.zeros(7))
    imp.Sim(urdf=xml, q0=imp.ready_pose("franka_panda"))


def test_a_floor_that_would_swallow_links_is_refused_and_a_thin_one_is_not() -> None:
    sim = imp.Sim("franka_panda")
    tool = sim.state()["ee_pose"][:3, 3]
    floor = dict(point=tool - [0, 0, 0.02], normal=[0, 0, 1], stiffness=2000.0)
    # A 1 m × 1 m × 0.5 m slab reaches the shoulder and the base, which it would fling out
    # (the −858 N case); the error names them, and the scene is left without it.
    with pytest.raises(imp.ParameterError, match=r"deep inside it \(arm0/base .*arm0/link_2"):
        sim.add_surface(**floor, half_size=0.5, thickness=0.5)
    # The default size (0.4 m square, 5 cm deep) touches none of them: nothing pushes.
    i = sim.add_surface(**floor)
    assert i == 0
    sim.step(np.zeros(7) + sim.model.gravity(sim.state()["q"]))
    assert not sim.state()["contacts"][i]["in_contact"]


def test_a_surface_pushes_the_links_chosen_and_says_through_which() -> None:
    sim = imp.Sim("franka_panda")
    assert sim.collider_links()[-2:] == ["hand", "ee"]
    with pytest.raises(imp.ParameterError, match="no collider.*hand, ee"):
        sim.add_surface(point=[0, 0, 0], normal=[0, 0, 1], stiffness=1.0, pushes=["gripper"])
    x = sim.state()["ee_pose"]
    sim.add_surface(point=x[:3, 3] - [0, 0, 0.01], normal=[0, 0, 1], stiffness=3000.0, damping=30.0, half_size=0.2, pushes=["ee"], name="floor")
    law = imp.CartesianImpedance(sim.model, k_t=600.0, k_o=40.0, joint_damping=3.0)
    target = x.copy()
    target[2, 3] -= 0.02
    sim.run(law, 2000, target=target)
    c = sim.state()["contacts"][0]
    assert c["name"] == "floor" and c["in_contact"]
    assert [x["link"] for x in c["colliders"]] == ["ee"]
    # Series springs at rest: 600·3000/3600 × 1 cm = 5 N; the report's parts add up.
    assert c["normal_force"] == pytest.approx(5.0, rel=0.01)
    np.testing.assert_allclose(c["colliders"][0]["force"], c["force"], atol=1e-9)
    # The contact point is the middle of the overlap: half the depth below the floor's face.
    assert c["point"][2] == pytest.approx(x[2, 3] - 0.01 - c["penetration"] / 2, abs=2e-4)
    np.testing.assert_allclose(c["point"][:2], x[:2, 3], atol=2e-3)


def test_the_custom_simulation_example_produces_its_plot(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    out = tmp_path / "custom.png"
    r = subprocess.run([sys.executable, str(REPO / "python" / "examples" / "custom_sim.py"), "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert out.stat().st_size > 10_000
    m = re.search(r"normal force ([\d.]+) N.*series: ([\d.]+) N", r.stdout)
    assert m, r.stdout
    assert float(m.group(1)) == pytest.approx(float(m.group(2)), rel=0.01)
    assert "through ee" in r.stdout
