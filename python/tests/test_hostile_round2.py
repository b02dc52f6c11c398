"""The second robustness round from Python: plain arguments of the wrong type or range are
``ParameterError``; the real-time loop refuses setters once stopped and counts safe-torque
periods; damaged, foreign or odd logs and manifests give typed errors; sweeps refuse a key
both swept and fixed."""

from __future__ import annotations

import json
import os
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import impedance_control as imp

REPO = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize(
    "call",
    [
        lambda: imp.RealtimeLoop(max_steps=-1),
        lambda: imp.RealtimeLoop(max_steps=2**64),
        lambda: imp.RealtimeLoop(paced=None),  # type: ignore[arg-type]
        lambda: imp.RealtimeLoop(paced=1),  # type: ignore[arg-type]
        lambda: imp.sweep("kinova-wall", {"k_t": [100]}, jobs=-1),
        lambda: imp.sweep("kinova-wall", {"k_t": [100]}, seed=2**64),
        lambda: imp._impedance.sweep("kinova-wall", [("k_t", ["100"])], jobs=-1),
        lambda: imp._impedance.sweep("kinova-wall", [("k_t", ["100"])], seed=2**64),
        lambda: imp.run("kinova-wall", duration=0.01, seed=2**64),
        lambda: imp.run("kinova-wall", duration=0.01, seed=-1),
        lambda: imp.Payload(mass="1", com=[0, 0, 0]),  # type: ignore[arg-type]
        lambda: imp.Payload(mass=1.0, com=[0, 0, 0], firmware_compensates_gravity=None),  # type: ignore[arg-type]
    ],
)
def test_plain_arguments_of_the_wrong_type_or_range_are_parameter_errors(call) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(imp.ParameterError):
        call()


def test_numpy_scalars_are_taken_where_python_numbers_are() -> None:
    p = imp.Payload(mass=np.float32(0.5), com=[0, 0, 0])
    assert p.mass == 0.5
    assert imp.Payload(mass=np.int64(2), com=[0, 0, 0]).mass == 2.0
    table = imp.sweep("kinova-wall", {"k_t": [100]}, jobs=1, seed=0, duration=0.01)
    assert len(table) == 1
    imp._impedance.sweep("kinova-wall", [("k_t", ["100"])], jobs=np.int64(1), seed=np.uint64(3), duration=0.01)
    with pytest.raises(imp.ParameterError):
        imp.Payload(mass=np.bool_(True), com=[0, 0, 0])  # type: ignore[arg-type]
    with pytest.raises(imp.ParameterError):
        imp.Payload(mass=True, com=[0, 0, 0])


def test_set_payload_of_a_non_payload_is_a_parameter_error() -> None:
    gen3 = imp.Model.builtin("kinova_gen3")
    law = imp.CartesianImpedance(gen3, k_t=300.0, k_o=20.0)
    for thing in (object(), 1.0, "payload"):
        with pytest.raises(imp.ParameterError):
            law.set_payload(thing)  # type: ignore[arg-type]
        with pytest.raises(imp.ParameterError):
            gen3.set_payload(thing)  # type: ignore[arg-type]
    law.set_payload(imp.Payload(mass=0.5, com=[0, 0, 0.02]))
    law.set_payload(None)


def test_a_stopped_loop_refuses_its_setters_and_reports_safe_torque_periods() -> None:
    loop = imp.RealtimeLoop(paced=False, max_steps=200)
    target = loop.home.copy()
    stats = loop.stop()
    assert stats["safe_torque_steps"] == 0
    with pytest.raises(imp.ParameterError):
        loop.set_target(target)
    with pytest.raises(imp.ParameterError):
        loop.set_stiffness(k_t=100.0, k_o=10.0)
    assert loop.telemetry()["safe_torque_steps"] == 0


def test_huge_stiffness_is_refused_by_the_one_matrix_rule() -> None:
    gen3 = imp.Model.builtin("kinova_gen3")
    for k in (-1e308, 1e308, np.nan):
        with pytest.raises(imp.ImpedanceError):
            imp.SpatialSpring(k_t=np.full(3, k), k_o=np.ones(3))
        with pytest.raises(imp.ImpedanceError):
            imp.CartesianImpedance(gen3, k_t=k, k_o=20.0)
    with imp.RealtimeLoop(paced=False, max_steps=100_000) as loop:
        with pytest.raises(imp.ImpedanceError):
            loop.set_stiffness(k_t=-1e308, k_o=10.0)


def test_a_damaged_record_length_is_a_truncation_not_a_panic(tmp_path: Path) -> None:
    path = tmp_path / "k.mcap"
    imp.run("kinova-wall", duration=0.01, out=path)
    data = bytearray(path.read_bytes())
    # The first record after the 8-byte magic: opcode, then its u64 length. 2⁶⁴ − 1 made the
    # mcap crate's reader panic.
    data[9:17] = struct.pack("<Q", 2**64 - 1)
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(bytes(data))
    try:
        with pytest.warns(imp.TruncatedLogWarning):
            log = imp.read_log(bad)
        assert len(log) == 0
    except imp.LogError:
        pass  # a header that unreadable is a LogError: typed either way


def test_a_fifo_is_refused_not_waited_on(tmp_path: Path) -> None:
    fifo = tmp_path / "pipe.mcap"
    os.mkfifo(fifo)
    with pytest.raises(imp.LogError, match="regular file"):
        imp.read_log(fifo)


def test_a_message_field_named_log_time_keeps_the_column(tmp_path: Path) -> None:
    mcap = pytest.importorskip("mcap.writer")
    path = tmp_path / "foreign.mcap"
    with open(path, "wb") as f:
        w = mcap.Writer(f, compression=mcap.CompressionType.NONE)
        w.start()
        schema = w.register_schema(name="T", encoding="jsonschema", data=b"{}")
        ch = w.register_channel(topic="/t", message_encoding="json", schema_id=schema)
        ch2 = w.register_channel(topic="/list", message_encoding="json", schema_id=schema)
        for i in range(3):
            body = json.dumps({"log_time": 99.0, "v": i}).encode()
            w.add_message(channel_id=ch, log_time=i * 1_000_000, data=body, publish_time=i * 1_000_000)
        w.add_message(channel_id=ch2, log_time=5_000_000, data=b"[1, 2]", publish_time=5_000_000)
        w.finish()
    with pytest.warns(imp.TruncatedLogWarning, match="not a JSON object"):
        log = imp.read_log(path)
    t = log["/t"]
    np.testing.assert_allclose(t["log_time"], [0.0, 1e-3, 2e-3])
    np.testing.assert_allclose(t["message.log_time"], [99.0] * 3)
    assert "/list" not in log


def test_python_m_verify_on_a_corrupt_manifest_is_a_clean_error(tmp_path: Path) -> None:
    sys.path.append(str(REPO / "python"))
    from verify import summary

    folder = tmp_path / summary.FOLDERS[0]
    folder.mkdir(parents=True)
    (folder / "manifest.json").write_text("{not json", encoding="utf-8")
    r = subprocess.run(
        [sys.executable, "-m", "verify", "--reuse", "--logs", str(tmp_path), "--jobs", "1"],
        cwd=REPO / "python",
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2, r.stderr
    assert "verify:" in r.stderr and "manifest.json" in r.stderr and "Traceback" not in r.stderr, r.stderr


def test_a_key_both_swept_and_fixed_is_refused() -> None:
    with pytest.raises(imp.ParameterError, match="not both"):
        imp.sweep("kinova-wall", {"k_t": [100, 200]}, params={"k_t": 300})


def test_a_sweep_logs_only_the_topics_asked_for(tmp_path: Path) -> None:
    imp.sweep("kinova-wall", {"k_t": [100, 200]}, jobs=1, duration=0.02, log_dir=tmp_path, topics=["/ee/pose"])
    for i in range(2):
        log = imp.read_log(tmp_path / f"run-{i}.mcap")
        assert len(log) > 0 and all(t.startswith("/ee/pose") or t == "/diagnostics" for t in log), list(log)
    with pytest.raises(imp.ParameterError, match="log_dir"):
        imp.sweep("kinova-wall", {"k_t": [100]}, topics=["/ee/pose"])
