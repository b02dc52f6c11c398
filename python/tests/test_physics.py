"""The two engines that integrate the arms, from Python: ``physics="core"`` (the core's own
dynamics) and ``physics="rapier"`` give the same scenario metrics and the same custom-loop
motion; the metrics name the engine that ran; what needs Rapier or is no engine is refused."""

from __future__ import annotations

import numpy as np
import pytest

import impedance_control as imp


def test_a_scenario_runs_on_either_engine_with_the_same_metrics() -> None:
    default = imp.run("kinova-wall", log=False).metrics
    core = imp.run("kinova-wall", log=False, physics="core").metrics
    rapier = imp.run("kinova-wall", log=False, physics="rapier").metrics
    assert default["backend"] == core["backend"] == "core"  # the scenario's default: its fastest
    assert rapier["backend"] == "rapier"
    for key in ("steady_contact_force_n", "steady_penetration_m"):
        assert core[key] == pytest.approx(rapier[key], rel=0.005), key
    assert core["max_contact_force_n"] == pytest.approx(rapier["max_contact_force_n"], rel=0.01)


def test_what_needs_rapier_or_is_no_engine_is_refused() -> None:
    with pytest.raises(imp.ParameterError, match="rapier"):
        imp.run("dual-arm", log=False, physics="core", duration=0.01)
    with pytest.raises(imp.ParameterError, match="physics"):
        imp.run("kinova-wall", log=False, physics="bullet")
    with pytest.raises(imp.ParameterError, match="physics"):
        imp.Sim("kinova_gen3", physics="mujoco")


def test_a_sweep_runs_on_the_engine_it_is_given() -> None:
    grid = {"k_t": [100, 200]}
    core = imp.sweep("kinova-wall", grid, jobs=1, duration=2.0, physics="core")
    rapier = imp.sweep("kinova-wall", grid, jobs=1, duration=2.0, physics="rapier")
    for a, b in zip(core.rows, rapier.rows):
        assert a["status"] == b["status"] == "ok"
        assert a["max_contact_force_n"] == pytest.approx(b["max_contact_force_n"], rel=0.01)


def test_a_custom_loop_moves_alike_on_both_engines() -> None:
    # The Gen3 held at its ready pose by a joint PD over gravity and pushed 20 N sideways at the
    # end effector: the same motion on both engines (penalty contact: the scenario test above).
    states = {}
    for physics in ("rapier", "core"):
        sim = imp.Sim("kinova_gen3", physics=physics)
        assert sim.physics == physics
        model = sim.model
        q0 = sim.state()["q"]
        sim.set_external_force([0.0, 20.0, 0.0])
        for _ in range(1000):
            s = sim.state()
            sim.step(model.gravity(s["q"]) + 100.0 * (q0 - s["q"]) - 5.0 * s["qd"])
        states[physics] = sim.state()
    a, b = states["rapier"], states["core"]
    moved = np.linalg.norm(a["q"] - imp.ready_pose("kinova_gen3"))
    assert moved > 0.05, moved  # the push moved it
    # The same motion to 0.1 % of it (the engines differ in how they integrate the Coriolis
    # forces: Rapier implicitly, the core explicitly, ARCHITECTURE.md).
    assert np.linalg.norm(b["q"] - a["q"]) < 1e-3 * moved
    np.testing.assert_allclose(b["wrist"], a["wrist"], atol=1e-5)  # the push, about the moving tip
