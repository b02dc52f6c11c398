"""The supervision from Python: a law's `supervision` keyword (contact observer, reactions,
watchdog, stop), its flags, `feed_reference` and `stop` (the Rust tests check the numbers in
depth; here the keywords, errors and a push into a surface of our simulator)."""

from __future__ import annotations

import numpy as np
import pytest

import impedance_control as imp

Q0 = np.array([0.0, 0.26, 3.14, -2.27, 0.0, 0.96, 1.57])


@pytest.fixture
def gen3() -> imp.Model:
    return imp.Model.builtin("kinova_gen3")


def test_the_watchdog_counts_periods_since_the_last_feed(gen3: imp.Model) -> None:
    law = imp.JointPid(gen3, kp=10.0, ki=0.0, kd=1.0,
                       supervision={"watchdog": {"timeout": 0.002, "then": "stop"}})
    qd = np.zeros(7)
    law.feed_reference()
    flags = [law.update(Q0, qd, Q0, dt=1e-3).flags for _ in range(4)]
    assert [f["reference_stale"] for f in flags] == [False, False, False, True]
    assert [f["stopping"] for f in flags] == [False, False, False, True]
    law.reset()
    assert not law.update(Q0, qd, Q0, dt=1e-3).flags["stopping"]
    assert law.params["supervision"]["watchdog"] == {"timeout": 0.002, "then": "stop"}


def test_stop_without_a_supervision_and_bad_supervisions_raise_by_name(gen3: imp.Model) -> None:
    law = imp.JointPid(gen3, kp=10.0, ki=0.0, kd=1.0)
    law.feed_reference()  # nothing to feed: not an error
    with pytest.raises(imp.ParameterError, match="supervision"):
        law.stop()
    with pytest.raises(imp.ParameterError, match="watchdog.timeout"):
        imp.JointPid(gen3, kp=10.0, ki=0.0, kd=1.0, supervision={"watchdog": {"timeout": 0.0}})
    with pytest.raises(imp.ParameterError, match="axis"):
        imp.CartesianImpedance(gen3, k_t=300.0, k_o=20.0, supervision={
            "observer": {}, "reactions": [{"when": {"force": {"axis": [0, 0, 0], "above": 5}}}]})
    with pytest.raises(imp.ParameterError, match="at most 4"):
        imp.JointPid(gen3, kp=10.0, ki=0.0, kd=1.0, supervision={
            "reactions": [{"when": {"elapsed": 1.0}}] * 5})


def test_a_force_reaction_on_the_observer_stops_a_push_into_a_surface(gen3: imp.Model) -> None:
    sim = imp.Sim("kinova_gen3", q0=Q0)
    tip = sim.state()["ee_pose"]
    # A stiff surface 3 cm beyond the tip along x; the target 5 cm inside it.
    sim.add_surface(point=tip[:3, 3] + [0.03, 0.0, 0.0], normal=[-1.0, 0.0, 0.0],
                    stiffness=5000.0, damping=20.0, half_size=0.1, pushes=["ee"])
    target = tip.copy()
    target[0, 3] += 0.08
    law = imp.CartesianImpedance(sim.model, k_t=300.0, k_o=20.0, joint_damping=2.0, supervision={
        "observer": {"gain": 50.0},
        "reactions": [{"when": {"force": {"axis": [1, 0, 0], "above": 5.0}}, "then": "stop"}]})
    fired = None
    force = []
    for k in range(3000):
        s = sim.state()
        out = law.update(s["q"], s["qd"], target, dt=sim.dt)
        force.append(s["contacts"][0]["normal_force"])
        if out.flags["reacted"] and fired is None:
            fired = k
            assert out.flags["stopping"]
        sim.step(out.tau)
    assert fired is not None, f"no reaction; peak force {max(force):.2f} N"
    crossed = next(k for k, f in enumerate(force) if f > 5.0)
    # The observer lags a rising force by about its time constant (20 periods).
    assert crossed <= fired <= crossed + 40, (crossed, fired)
    assert out.flags["stopped"], "the stop ends at rest"
    assert force[-1] < 0.5, f"the stopped arm still pushes {force[-1]:.2f} N"
