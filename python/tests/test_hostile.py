"""Hostile input from Python (issue: robustness for a real robot loop): any numpy layout,
byte order or dtype gives the right numbers or a typed error; URDF content problems are
`UrdfError`; the DH builder and extreme models raise instead of panicking or returning NaN."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

import impedance_control as imp

from _child import spawn, wait_for_file

JOINT = (
    '<link name="l{i}"><inertial><origin xyz="0 0 0.1" rpy="0 0 0"/><mass value="{m}"/>'
    '<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>'
    '<joint name="j{i}" type="revolute"><parent link="l{p}"/><child link="l{i}"/>'
    '<origin xyz="0 0 {z}" rpy="0 0 0"/><axis xyz="0 1 0"/>'
    '<limit lower="-1" upper="1" effort="{effort}" velocity="1"/></joint>'
)


def chain(n: int, *, m: str = "1", z: str = "0.1", effort: str = "10") -> str:
    body = "".join(JOINT.format(i=i, p=i - 1, m=m, z=z, effort=effort) for i in range(1, n + 1))
    return f'<robot name="t"><link name="l0"/>{body}</robot>'


@pytest.mark.parametrize(
    "make",
    [
        lambda q: q.astype(">f8"),
        lambda q: q.astype("<f8").view(np.dtype("<f8")),
        lambda q: q.astype(">f4"),
        lambda q: q.astype(np.float16),
        lambda q: q.astype(">i8"),
        lambda q: np.repeat(q, 3)[::3],
        lambda q: q[::-1].copy()[::-1],
        lambda q: np.require(q, requirements="F"),
    ],
)
def test_any_byte_order_dtype_and_strides_give_the_same_numbers(make: object) -> None:
    ur5 = imp.Model.builtin("ur5")
    q = np.array([0.0, -1.0, 1.0, 0.0, 1.0, 0.0])
    arr = make(q)  # type: ignore[operator]
    ref = ur5.gravity(np.asarray(arr, dtype=np.float64))
    np.testing.assert_array_equal(ur5.gravity(arr), ref)
    ro = np.array(arr)
    ro.setflags(write=False)
    np.testing.assert_array_equal(ur5.gravity(ro), ref)


def test_big_endian_matrices_and_bad_arrays() -> None:
    gen3 = imp.Model.builtin("kinova_gen3")
    x = gen3.forward_kinematics(np.zeros(7))
    ctl = imp.CartesianImpedance(gen3, k_t=100.0, k_o=10.0)
    out_native = ctl.update(np.zeros(7), np.zeros(7), target=x, dt=1e-3)
    ctl.reset()
    out_be = ctl.update(np.zeros(7), np.zeros(7), target=x.astype(">f8"), dt=1e-3)
    np.testing.assert_array_equal(out_native.tau, out_be.tau)
    ur5 = imp.Model.builtin("ur5")
    with pytest.raises(imp.ShapeError):
        ur5.gravity(np.array(1.0))
    with pytest.raises(imp.DtypeError):
        ur5.gravity(np.zeros(6, dtype=bool))
    with pytest.raises(imp.DtypeError):
        ur5.gravity(np.zeros(6, dtype=">c16"))
    with pytest.raises(imp.ShapeError, match=r"\(6,\), got \(10000,\)"):
        ur5.gravity(np.zeros(10_000))


def test_from_dh_beyond_capacity_is_a_typed_error() -> None:
    n = imp.MAX_NV + 1
    with pytest.raises(imp.ParameterError, match="at most"):
        imp.Model.from_dh(np.zeros((n, 4)) + [0, 0.1, 0, 0], masses=np.ones(n))
    big = imp.Model.from_dh(np.zeros((20, 4)) + [0, 0.1, 0, 0], masses=np.ones(20))
    assert big.nv == 20
    with pytest.raises(imp.ParameterError, match="link_2"):
        imp.Model.from_dh(np.zeros((3, 4)) + [0, 0.1, 0, 0], masses=[1.0, -1.0, 1.0])


@pytest.mark.parametrize(
    "xml, words",
    [
        (chain(2, effort="-10"), "invalid limits"),
        (chain(2, effort="nan"), "invalid limits"),
        (chain(2, effort="-inf"), "invalid limits"),
        (chain(2, z="1e308"), "outside"),
        (chain(2, m="1e308"), "outside"),
        (chain(2, m="-1"), "negative mass"),
        (chain(2).replace('name="l2"', 'name="l1"'), "used twice"),
        (chain(2).replace('<link name="l2">', '<link name="zz">'), "no link named"),
        (chain(imp.MAX_NV + 1), "at most"),
        (chain(2).replace('name="j1"', 'name="' + "j" * 80 + '"'), "longer than"),
        ("<robot name='t'>" + "<x>" * 12_000 + "</x>" * 12_000 + "</robot>", "deeper"),
    ],
)
def test_every_problem_with_a_urdf_is_a_urdf_error(xml: str, words: str) -> None:
    with pytest.raises(imp.UrdfError, match=words):
        imp.Model.from_urdf_string(xml)


def test_urdf_files_are_bounded(tmp_path: Path) -> None:
    with pytest.raises(imp.UrdfError, match="directory"):
        imp.Model.from_urdf(tmp_path)
    with pytest.raises(imp.UrdfError, match="device"):
        imp.Model.from_urdf("/dev/zero")
    with pytest.raises(imp.MissingFileError):
        imp.Model.from_urdf(tmp_path / "missing.urdf")
    assert imp.Model.from_urdf_string(chain(20)).nv == 20


def test_overflowing_inputs_raise_instead_of_returning_nan() -> None:
    ur5 = imp.Model.builtin("ur5")
    q = np.zeros(6)
    with pytest.raises(imp.NonFiniteError, match="overflowed"):
        ur5.coriolis(q, np.full(6, 1e300))
    with pytest.raises(imp.NonFiniteError, match="overflowed"):
        ur5.forward_dynamics(q, q, np.full(6, 1e308))
    assert np.isfinite(ur5.gravity(q)).all()


CHILD_RUN = """
import sys, time, impedance_control as imp
print("start", flush=True)
t0 = time.monotonic()
try:
    {call}
except KeyboardInterrupt:
    print("interrupted after", round(time.monotonic() - t0, 2), flush=True)
    sys.exit(0)
print("finished", flush=True)
sys.exit(3)
"""


@pytest.mark.parametrize(
    "call",
    [
        'imp.run("kinova-wall", duration=1e5, log=False)',
        'imp.Sim("kinova_gen3").run(imp.JointPid(imp.Model.builtin("kinova_gen3"), kp=10.0, ki=0.0, kd=1.0), 10_000_000, q_d=[0.0] * 7)',
        'imp.cli(["run", "kinova-wall", "--duration", "100000"])',
    ],
)
def test_ctrl_c_interrupts_long_calls_promptly(call: str) -> None:
    import signal
    import subprocess
    import sys
    import time

    code = CHILD_RUN.format(call=call.replace("imp.cli(", "imp._impedance.cli("))
    with spawn([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) as p:
        assert p.stdout is not None
        assert p.stdout.readline().strip() == "start"
        time.sleep(1.5)
        p.send_signal(signal.SIGINT)
        # Each call would run for hours if Ctrl-C were ignored; the timeout only guards a hang.
        out, err = p.communicate(timeout=60)
    assert p.returncode == 0, (out, err)
    assert "interrupted" in out, (out, err)


def test_a_killed_runs_log_is_recovered_by_read_log(tmp_path: Path) -> None:
    import os
    import signal
    import subprocess

    cli = os.environ.get("IMPEDANCE_CLI")
    if not cli or not Path(cli).exists():
        pytest.skip("IMPEDANCE_CLI (the release binary) is not set")
    out = tmp_path / "killed.mcap"
    with spawn([cli, "run", "kinova-wall", "--duration", "100000", "--out", str(out)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) as p:
        wait_for_file("killed.mcap.partial-*", tmp_path, 8 << 20)
        p.send_signal(signal.SIGKILL)
        p.wait()
    partial = list(tmp_path.glob("killed.mcap.partial-*"))
    assert not out.exists(), "a killed run never leaves a torn file at the path"
    assert len(partial) == 1
    with pytest.warns(imp.TruncatedLogWarning, match="recovered"):
        log = imp.read_log(partial[0])
    assert len(log["/joint_states"]["log_time"]) > 1000
    assert np.all(np.diff(log["/joint_states"]["log_time"]) > 0)


def test_a_saturated_run_warns_and_reports_its_health() -> None:
    with pytest.warns(imp.RunHealthWarning, match="effort limit"):
        r = imp.run("kinova-wall", duration=1.0, log=False, k_t=1e9)
    assert r.metrics["health"]["saturated_fraction"] > 0.9
    assert r.metrics["health"]["peak_effort_use"] == pytest.approx(1.0)
    healthy = imp.run("kinova-wall", duration=1.0, log=False)
    assert healthy.metrics["warnings"] == []
    assert healthy.metrics["health"]["saturated_fraction"] < 0.5


def test_zero_step_and_unbounded_runs_are_errors() -> None:
    with pytest.raises(imp.ParameterError, match="no control period"):
        imp.run("compliant-base", log=False, dt=100)
    with pytest.raises(imp.ParameterError):
        imp.run("compliant-base", log=False, dt=1e-300)
    with pytest.raises(imp.ParameterError):
        imp.run("kinova-wall", log=False, solver_iterations=10**8)
    sim = imp.Sim("ur5")
    with pytest.raises(imp.ParameterError, match="steps"):
        sim.run(imp.JointPid(imp.Model.builtin("ur5"), kp=10.0, ki=0.0, kd=1.0), 10**9, q_d=np.zeros(6))


def _cli() -> str:
    import os

    cli = os.environ.get("IMPEDANCE_CLI")
    if not cli or not Path(cli).exists():
        pytest.skip("IMPEDANCE_CLI (the release binary) is not set")
    return cli


def test_cli_write_errors_are_reported_not_panics(tmp_path: Path) -> None:
    import subprocess

    cli = _cli()
    with open("/dev/full", "w") as full:
        p = subprocess.run([cli, "describe", "kinova-wall"], stdout=full, stderr=subprocess.PIPE, text=True)
    assert p.returncode == 1 and "No space left on device" in p.stderr, p.stderr
    # A pipe whose reading end is closed before the program starts: its first write fails
    # (closing it after the start raced with a short output that fits the pipe's buffer).
    read_end, write_end = os.pipe()
    os.close(read_end)
    try:
        q = subprocess.run([cli, "list"], stdout=write_end, stderr=subprocess.PIPE)
    finally:
        os.close(write_end)
    assert q.returncode == 1 and b"Broken pipe" in q.stderr, q.stderr
    p = subprocess.run([cli, "run", "kinova-wall", "--duration", "0.1", "--out", "/dev/full"], capture_output=True, text=True)
    assert p.returncode == 1 and "not a regular file" in p.stderr, p.stderr
    p = subprocess.run([cli, "run", "kinova-wall", "--duration", "0.1", "--out", str(tmp_path)], capture_output=True, text=True)
    assert p.returncode == 1 and "not a regular file" in p.stderr, p.stderr
    p = subprocess.run([cli, b"run", b"\xff"], capture_output=True)
    assert p.returncode == 2 and b"not valid UTF-8" in p.stderr


def test_sigint_during_frf_mass_is_an_interruption_not_a_configuration_error(tmp_path: Path) -> None:
    import signal
    import subprocess

    cli = _cli()
    out = tmp_path / "frf.mcap"
    with spawn([cli, "run", "frf-mass", "--out", str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) as p:
        wait_for_file("frf.mcap.partial-*", tmp_path, 1)
        p.send_signal(signal.SIGINT)
        stdout, stderr = p.communicate(timeout=30)
    assert p.returncode == 130, (stdout, stderr)
    assert "interrupted" in stderr and "configuration" not in stderr, stderr
    log = imp.read_log(out)
    assert len(log["/joint_states"]["log_time"]) > 10


def test_a_diverged_run_keeps_its_log_and_says_where(tmp_path: Path) -> None:
    q0 = np.array([0.0, 0.26, 3.14, -2.27, 0.0, 0.96, 1.57])
    # Ideal actuators (no effort limit in the plant either): the damping term runs away.
    sim = imp.Sim("kinova_gen3", q0=q0, actuator_saturation=False)
    m = sim.model
    wild = imp.CartesianImpedance(m, k_t=100.0, k_o=10.0, joint_damping=1e4, limits=imp.SafetyLimits(m, effort=np.inf))
    out = tmp_path / "diverged.mcap"
    with pytest.raises(imp.DivergedError, match="diverged") as info:
        sim.run(wild, 2000, target=m.forward_kinematics(q0), out=out)
    assert info.value.log_path == out
    log = imp.read_log(out)
    assert "/diagnostics" in log and len(log["/joint_states"]["log_time"]) > 0


def test_a_sims_bad_urdf_is_a_urdf_error() -> None:
    for xml in [chain(2, effort="-10"), chain(2, m="-1"), chain(2).replace('name="l2"', 'name="l1"')]:
        with pytest.raises(imp.UrdfError):
            imp.Sim(urdf=xml)
    assert imp.Sim(urdf=chain(3)).model.nv == 3


def test_cli_warns_on_a_saturated_run_and_strict_fails() -> None:
    import subprocess

    cli = _cli()
    args = [cli, "run", "kinova-wall", "--duration", "1", "--set", "k_t=1e9"]
    p = subprocess.run(args, capture_output=True, text=True)
    assert p.returncode == 0 and "warning:" in p.stderr and "saturated" in p.stderr, p.stderr
    assert "health.saturated_fraction" in p.stdout
    p = subprocess.run(args + ["--strict"], capture_output=True, text=True)
    assert p.returncode == 1 and "--strict" in p.stderr, p.stderr
    p = subprocess.run([cli, "run", "kinova-wall", "--duration", "1", "--strict"], capture_output=True, text=True)
    assert p.returncode == 0 and "warning" not in p.stderr, p.stderr


def test_python_m_impedance_exits_130_on_ctrl_c(tmp_path: Path) -> None:
    import signal
    import subprocess
    import sys

    args = [sys.executable, "-m", "impedance_control", "run", "kinova-wall", "--duration", "100000", "--out", str(tmp_path / "k.mcap")]
    with spawn(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) as p:
        wait_for_file("k.mcap.partial-*", tmp_path, 1)  # past the interpreter's start and imports, into the run
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=30)
    assert p.returncode == 130, err
    assert "interrupted" in err and "Traceback" not in err, err


def test_python_m_impedance_sweep_stops_on_ctrl_c(tmp_path: Path) -> None:
    import signal
    import subprocess
    import sys

    args = ["sweep", "compliant-base", "--grid", "alpha=0.0001:0.01:0.0001", "--jobs", "2", "--log-dir", str(tmp_path)]
    with spawn([sys.executable, "-m", "impedance_control", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) as p:
        wait_for_file("*", tmp_path, 1)  # into the sweep's 100 runs
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=60)
    assert p.returncode == 130, err
    assert "interrupted" in err and "Traceback" not in err, err
    # Within the runs in flight: most of the grid's 100 runs never started (each writes
    # run-<index>.mcap, or its partial file while it runs). The timeout only guards a hang.
    assert len({f.name.split('.')[0] for f in tmp_path.glob('run-*')}) < 50


def test_a_diverged_scenario_keeps_its_temporary_log() -> None:
    with pytest.raises(imp.DivergedError, match="diverged") as info:
        imp.run("compliant-base", dt=0.02)
    path = info.value.log_path
    assert path is not None and path.exists()
    log = imp.read_log(path)
    assert "/diagnostics" in log and len(log["/joint_states"]["log_time"]) > 10


def test_sim_run_reports_its_health() -> None:
    q0 = np.array([0.0, 0.26, 3.14, -2.27, 0.0, 0.96, 1.57])
    sim = imp.Sim("kinova_gen3", q0=q0)
    m = sim.model
    soft = imp.JointPid(m, kp=10.0, ki=0.0, kd=1.0)
    r = sim.run(soft, 200, q_d=q0)
    assert r["saturated_fraction"].shape == () and float(r["saturated_fraction"]) == 0.0
    assert 0.0 < float(r["peak_effort_use"]) < 1.0
    hard = imp.JointPid(m, kp=1e7, ki=0.0, kd=0.0)
    r = sim.run(hard, 200, q_d=q0 + 0.5)
    assert float(r["saturated_fraction"]) > 0.5
    assert float(r["peak_effort_use"]) == pytest.approx(1.0)
