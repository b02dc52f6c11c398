"""python/verify: every summary number of EXPERIMENTS.md recomputed from the logs alone, and
the checks it makes can fail."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.append(str(REPO / "python"))

from verify import mcap_reader, recompute, summary  # noqa: E402


def cli() -> str:
    env = os.environ.get("IMPEDANCE_CLI")
    path = Path(env) if env else REPO / "target" / "release" / "impedance"
    if not path.exists():
        pytest.skip("the Rust CLI is not built (cargo build --release -p impedance-cli); IMPEDANCE_CLI names it")
    return str(path)


def test_every_summary_number_recomputes_from_the_logs() -> None:
    done = subprocess.run(
        [sys.executable, "-m", "verify", "--cli", cli()],
        cwd=REPO / "python",
        capture_output=True,
        text=True,
        timeout=1800,
    )
    assert done.returncode == 0, done.stdout[-4000:] + done.stderr[-2000:]
    assert "every summary row of EXPERIMENTS.md agrees with the logs" in done.stdout


def _doc(tmp_path: Path, ours: str) -> Path:
    doc = tmp_path / "E.md"
    doc.write_text(
        "# x\n\n## Summary\n\n| scenario | quantity | paper | ours | t |\n|---|---|---|---|---|\n"
        f"| `kinova-wall` | peak contact force | < 6 N | {ours} | < 6 N |\n\n## next\n",
        encoding="utf-8",
    )
    return doc


def test_the_table_check_fails_on_a_wrong_number_and_passes_on_the_rounded_one(tmp_path: Path) -> None:
    row = next(r for r in summary.ROWS if r.quantity == "peak contact force")
    results = {"kinova-wall": {"max_contact_force_n": 5.1194}}
    original = summary.ROWS
    try:
        summary.ROWS = [row]
        assert summary.check(_doc(tmp_path, "5.12 N"), results) == []
        wrong = summary.check(_doc(tmp_path, "5.15 N"), results)
        assert len(wrong) == 1 and "5.15" in wrong[0]
    finally:
        summary.ROWS = original


def test_the_table_check_reports_a_missing_row(tmp_path: Path) -> None:
    doc = tmp_path / "E.md"
    doc.write_text("## Summary\n\n| scenario | quantity | paper | ours |\n|---|---|---|---|\n", encoding="utf-8")
    problems = summary.check(doc, {f: {} for f in summary.FOLDERS})
    assert len(problems) == len(summary.ROWS) and all("no such row" in p for p in problems)


def test_the_reader_refuses_a_torn_file_and_reads_a_whole_one(tmp_path: Path) -> None:
    out = tmp_path / "k"
    subprocess.run(
        [cli(), "run", "kinova-wall", "--duration", "0.05", "--out-dir", str(out)],
        check=True,
        capture_output=True,
    )
    log = out / "main.mcap"
    msgs = mcap_reader.read_messages(log, ["/ee/pose", "/ee/target"])
    poses = [m for m in msgs if m.topic == "/ee/pose"]
    targets = [m for m in msgs if m.topic == "/ee/target"]
    # The initial state and one per period; targets at the observation instants.
    assert len(poses) == 51 and len(targets) == 50
    assert [m.ns for m in targets] == [m.ns for m in poses[:-1]]
    torn = tmp_path / "torn.mcap"
    torn.write_bytes(log.read_bytes()[: log.stat().st_size // 2])
    with pytest.raises(mcap_reader.McapFormatError):
        mcap_reader.read_messages(torn)


def test_the_recomputation_refuses_a_topic_its_logs_left_out(tmp_path: Path) -> None:
    # An empty list would read as a run without contact; the manifest says what was logged.
    out = tmp_path / "k"
    subprocess.run(
        [cli(), "run", "kinova-wall", "--duration", "0.05", "--out-dir", str(out), "--topics", "/ee/pose,/scene"],
        check=True,
        capture_output=True,
    )
    assert len(recompute.topics(out, "main", ["/ee/pose", "/scene/elements"])["/ee/pose"]) == 51
    with pytest.raises(ValueError, match="/wrench/contact"):
        recompute.topics(out, "main", ["/ee/pose", "/wrench/contact"])


def test_run_keeps_every_runs_log_and_the_manifest_from_python(tmp_path: Path) -> None:
    import impedance_control as imp

    r = imp.run("beyhan-wall", out_dir=tmp_path / "b", variant="s2-poles-no-integral", zeta_sweep=[0.7], duration=0.2)
    assert r.out_dir == tmp_path / "b" and r.log_path is None
    ids = [x["id"] for x in r.manifest["runs"]]
    assert ids == ["pid_gc", "c_ic", "wall-zeta=0.7", "push-zeta=0.7"]
    assert r.metrics["variant"] == "s2-poles-no-integral" and r.metrics["parameters"]["integral_limit"] == 0.0
    assert len(r.run_log("c_ic")["/joint_states"]["log_time"]) == 201
    with pytest.raises(KeyError):
        r.run_log("nope")
    variants = {v["name"]: v for v in imp.describe("beyhan-wall")["variants"]}
    assert variants["s2-poles"]["params"] == {"poles": "-0.23,-5.4,-16.5"}
    with pytest.raises(imp.ImpedanceError, match="kuka-hold"):
        imp.run("frf-mass", variant="nope", log=False)
    with pytest.raises(ValueError, match="not both"):
        imp.run("kinova-wall", out=tmp_path / "a.mcap", out_dir=tmp_path / "c")


def test_run_logs_only_the_topics_asked_for_and_refuses_one_that_is_not_logged(tmp_path: Path) -> None:
    import impedance_control as imp

    full = imp.run("beyhan-wall", out_dir=tmp_path / "all", zeta_sweep=[0.7], duration=0.2)
    some = imp.run("beyhan-wall", out_dir=tmp_path / "some", zeta_sweep=[0.7], duration=0.2, topics=["/ee/pose", "/wrench"])
    assert some.metrics == full.metrics
    assert some.manifest["topics"] == ["/ee/pose", "/wrench"] and full.manifest["topics"] is None
    kept = set(some.run_log("c_ic"))
    assert kept == {"/ee/pose", "/wrench/contact", "/wrench/ideal_contact", "/wrench/flange", "/diagnostics"}, kept
    assert {"/joint_states", "/tf"} <= set(full.run_log("c_ic"))
    for topic in kept:
        assert some.run_log("c_ic")[topic]["log_time"].tolist() == full.run_log("c_ic")[topic]["log_time"].tolist()
    with pytest.raises(imp.ParameterError, match="/ee/poses"):
        imp.run("kinova-wall", duration=0.01, topics=["/ee/poses"])
    with pytest.raises(TypeError, match="list of topic names"):
        imp.run("kinova-wall", duration=0.01, topics="/ee/pose")


def test_sim_state_has_the_measuring_flange_sensor_beside_the_ideal_contact_wrench() -> None:
    import numpy as np

    import impedance_control as imp

    model = imp.Model.builtin("kinova_gen3")
    q0 = np.radians([0.0, 15.0, 180.0, -130.0, 0.0, 55.0, 90.0])
    sim = imp.Sim("kinova_gen3", q0=q0)
    for _ in range(50):
        s = sim.state()
        sim.step(model.gravity(s["q"]))
    s = sim.state()
    assert s["flange"].shape == (6,) and s["wrist"].shape == (6,)
    # Nothing touches the tool: no ideal contact wrench, but the sensor carries the last
    # link's weight (upwards through the joint).
    assert np.all(s["wrist"] == 0.0)
    assert s["flange"][2] > 0.1 and abs(s["flange"][0]) < 1e-3 and abs(s["flange"][1]) < 1e-3
