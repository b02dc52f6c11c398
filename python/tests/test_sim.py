"""The simulator from Python: scenario metrics equal the CLI's, logs as arrays, `Sim` loops
stepped from Python and in Rust agree bitwise, divergence is an exception."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Optional

import numpy as np
import pytest

import impedance_control as imp

from conftest import Q_HOME_GEN3, REPO


def rust_cli() -> Optional[Path]:
    env = os.environ.get("IMPEDANCE_CLI")
    if env:
        return Path(env)
    for p in (REPO / "target" / "release" / "impedance", REPO / "target" / "debug" / "impedance"):
        if p.exists():
            return p
    return None


# The three front ends share one code path whatever the duration; 1.5 s of each scenario keeps
# the check to seconds (python/verify runs every scenario for its full duration through the
# CLI), 0.5 s of each of compliant-base's 21 runs. frf-mass identifies its model from the
# whole chirp, so it runs in full.
SHORT = {name: ["--duration", "0.5" if name == "compliant-base" else "1.5"] for name in imp.scenarios() if name != "frf-mass"}


@pytest.mark.parametrize("name", imp.scenarios())
def test_metrics_equal_the_clis(name: str) -> None:
    short = SHORT.get(name, [])
    ours = imp.run(name, log=False, duration=float(short[1]) if short else None).metrics
    py_cli = subprocess.run([sys.executable, "-m", "impedance_control", "run", name, "--json", *short], capture_output=True, text=True, check=True)
    assert json.loads(py_cli.stdout) == ours
    cli = rust_cli()
    if cli is None:
        pytest.skip("the Rust CLI is not built (cargo build --release -p impedance-cli); IMPEDANCE_CLI names it")
    assert cli.exists(), f"IMPEDANCE_CLI={cli} does not exist"
    out = subprocess.run([str(cli), "run", name, "--json", *short], capture_output=True, text=True, check=True)
    assert json.loads(out.stdout) == ours


def test_scenario_list_and_description() -> None:
    names = imp.scenarios()
    assert names == ["one-dof", "kinova-wall", "ur5-tracking", "beyhan-wall", "dual-arm", "compliant-base", "frf-mass", "figure-eight", "hybrid-press", "wrist-admittance"]
    d = imp.describe("kinova-wall")
    assert d["paper"].startswith("S0") and any(p["key"] == "wall_stiffness" and p["default"] == "500" for p in d["params"])


def test_log_arrays_match_the_metrics(tmp_path: Path) -> None:
    out = tmp_path / "k.mcap"
    r = imp.run("kinova-wall", out=out, duration=2.5, joint_damping=5)
    assert r.metrics["parameters"]["joint_damping"] == 5.0  # typed: the value the run used
    contact = r.log["/wrench/contact"]
    assert contact["normal_force"].shape == (2500,)
    assert contact["force"].shape == (2500, 3)
    assert np.max(contact["normal_force"]) == pytest.approx(r.metrics["max_contact_force_n"], rel=1e-5)
    np.testing.assert_allclose(contact["log_time"], contact["t"])
    js = r.log["/joint_states"]
    # The initial state at t = 0, then one per period.
    assert js["q"].shape == (2501, 7) and js["log_time"][0] == 0.0
    again = imp.Result.from_mcap(out)
    np.testing.assert_array_equal(again.log["/joint_states"]["q"], js["q"])
    assert isinstance(r.log["/tf"]["transforms"], list)
    # A temporary log lives as long as its result.
    tmp = imp.run("kinova-wall", duration=0.2)
    assert tmp.log_path is not None and tmp.log_path.exists()
    assert tmp.log["/joint_states"]["q"].shape == (201, 7)
    assert imp.run("kinova-wall", duration=0.2, log=False).log_path is None


def test_gravity_compensation_holds_the_arm() -> None:
    sim = imp.Sim("kinova_gen3", q0=Q_HOME_GEN3)
    m = sim.model
    for _ in range(500):
        s = sim.state()
        sim.step(m.gravity(s["q"]))
    s = sim.state()
    assert s["t"] == pytest.approx(0.5)
    assert np.max(np.abs(s["q"] - Q_HOME_GEN3)) < 1e-6
    np.testing.assert_allclose(s["ee_pose"], m.forward_kinematics(s["q"]), atol=1e-9)


def test_python_and_rust_stepped_loops_agree_bitwise() -> None:
    def setup() -> tuple[imp.Sim, imp.CartesianImpedance, np.ndarray]:
        sim = imp.Sim("kinova_gen3", q0=Q_HOME_GEN3)
        m = sim.model
        x = m.forward_kinematics(Q_HOME_GEN3)
        sim.add_surface(point=x[:3, 3] + [0.05, 0, 0], normal=[-1.0, 0, 0], stiffness=500.0, damping=0.1)
        target = x.copy()
        target[0, 3] += 0.1
        return sim, imp.CartesianImpedance(m, k_t=125.0, k_o=10.0, joint_damping=5.0), target

    sim_a, ctl_a, target = setup()
    rec = sim_a.run(ctl_a, 1500, target=target)
    sim_b, ctl_b, _ = setup()
    qs = []
    for _ in range(1500):
        s = sim_b.state()
        out = ctl_b.update(s["q"], s["qd"], target, dt=sim_b.dt, wrench=s["wrist"])
        sim_b.step(out.tau)
        qs.append(sim_b.state()["q"])
    np.testing.assert_array_equal(rec["q"], np.array(qs))
    assert rec["contact_force"].shape == (1500, 3) and np.max(np.abs(rec["contact_force"][:, 0])) > 1.0
    assert sim_b.state()["contacts"][0]["in_contact"]


def test_divergence_and_bad_sim_input() -> None:
    sim = imp.Sim("kinova_gen3", q0=Q_HOME_GEN3, actuator_saturation=False)
    m = sim.model
    # Explicit joint damping far above 2 M/dt, no effort limit in the law nor in the plant
    # (ideal actuators): the loop must blow up.
    wild = imp.CartesianImpedance(m, k_t=100.0, k_o=10.0, joint_damping=1e4, limits=imp.SafetyLimits(m, effort=np.inf))
    with pytest.raises(imp.DivergedError, match="diverged"):
        sim.run(wild, 2000, target=m.forward_kinematics(Q_HOME_GEN3))
    with pytest.raises(imp.UnstableGainsError):
        wild.check_joint_damping(Q_HOME_GEN3, dt=1e-3)
    with pytest.raises(imp.ShapeError):
        sim.step(np.zeros(6))
    with pytest.raises(imp.ParameterError):
        imp.Sim("kinova_gen3", urdf="<robot/>")
    with pytest.raises(imp.ParameterError):
        imp.Sim("nobody")
    with pytest.raises(imp.ParameterError, match="target"):
        imp.Sim("kinova_gen3").run(imp.CartesianImpedance(sim.model, k_t=1.0, k_o=1.0), 10)
