"""impedance_control.sweep: a grid of one scenario on the Rust pool — the same table for any
number of threads and equal to the runs one by one, a failing run as a row, Ctrl-C stops it."""

from __future__ import annotations

import math
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import impedance_control as imp

from _child import spawn, wait_for_file

GRID = {"k_t": "100:300:100", "joint_damping": [2, 5], "wall_stiffness": [500, -1]}


def test_the_table_is_the_same_on_one_and_two_threads_and_equals_single_runs() -> None:
    one = imp.sweep("kinova-wall", GRID, jobs=1, seed=3, duration=1.0)
    two = imp.sweep("kinova-wall", GRID, jobs=2, seed=3, duration=1.0)
    assert len(one) == 12 and one.columns == two.columns
    for a, b in zip(one.rows, two.rows):
        assert a == b or all(a[k] == b[k] or (isinstance(a[k], float) and math.isnan(a[k]) and math.isnan(b[k])) for k in a)
    # The grid's order: the first parameter slowest.
    np.testing.assert_array_equal(one["k_t"], np.repeat([100.0, 200.0, 300.0], 4))
    np.testing.assert_array_equal(one["wall_stiffness"], np.tile([500.0, -1.0], 6))
    # Each ok row equals imp.run with the same parameters and seed.
    for row in one.rows[:4]:
        if row["status"] != "ok":
            continue
        r = imp.run("kinova-wall", duration=1.0, seed=3, log=False, k_t=row["k_t"], joint_damping=row["joint_damping"], wall_stiffness=row["wall_stiffness"])
        assert row["max_contact_force_n"] == r.metrics["max_contact_force_n"]
        assert row["health.steps"] == r.metrics["health"]["steps"]


def test_an_invalid_point_is_a_row_with_its_error() -> None:
    t = imp.sweep("kinova-wall", {"wall_stiffness": [500, -1]}, duration=0.5)
    assert [r["status"] for r in t] == ["ok", "invalid"]
    bad = t.rows[1]
    assert "wall_stiffness" in bad["error"] and bad["max_contact_force_n"] is None
    assert np.isnan(t["max_contact_force_n"][1]) and t["health.steps"][0] == 500
    assert t.rows[0]["error"] is None


def test_csv(tmp_path: Path) -> None:
    t = imp.sweep("kinova-wall", {"joint_damping": [1, 2]}, duration=0.5)
    t.to_csv(tmp_path / "s.csv")
    lines = (tmp_path / "s.csv").read_text().splitlines()
    assert lines[0].split(",")[0] == "joint_damping" and len(lines) == 3


def test_pandas() -> None:
    pd = pytest.importorskip("pandas", reason="to_pandas() needs pandas, which the package does not require")
    t = imp.sweep("kinova-wall", {"joint_damping": [1, 2]}, duration=0.5)
    df = t.to_pandas()
    assert isinstance(df, pd.DataFrame) and list(df["joint_damping"]) == [1.0, 2.0]


def test_a_malformed_grid_or_scenario_raises() -> None:
    with pytest.raises(imp.ParameterError):
        imp.sweep("kinova-roof", {"k_t": [1]})
    with pytest.raises(imp.ParameterError):
        imp.sweep("kinova-wall", {"k_t": "5:1:1"})
    with pytest.raises(imp.ParameterError):
        imp.sweep("kinova-wall", {})
    with pytest.raises(imp.ParameterError):
        imp.sweep("kinova-wall", {"k_t": []})


def test_ctrl_c_stops_a_sweep_quickly(tmp_path: Path) -> None:
    code = f"import impedance_control as imp\nimp.sweep('compliant-base', {{'alpha': '0.0001:0.01:0.0001'}}, jobs=2, log_dir={str(tmp_path)!r})\n"
    with spawn([sys.executable, "-c", code], stderr=subprocess.PIPE, text=True) as p:
        wait_for_file("*", tmp_path, 1)  # into the sweep's 100 runs
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=60)
    assert p.returncode != 0 and "KeyboardInterrupt" in err, err[-2000:]
    # Stopped with the runs in flight: most of the grid's 100 runs never started (each writes
    # run-<index>.mcap, or its partial file while it runs). The timeout only guards a hang.
    assert len({f.name.split('.')[0] for f in tmp_path.glob('run-*')}) < 50


def test_the_ray_backend_gives_the_threads_table_on_a_local_cluster() -> None:
    ray = pytest.importorskip("ray", reason="pip install 'ray>=2.9'")
    ray.init(num_cpus=2, include_dashboard=False, logging_level="ERROR", log_to_driver=False)
    try:
        grid = {"k_t": [100, 200, 300], "joint_damping": [2, 5], "wall_stiffness": [500, -1]}
        threads = imp.sweep("kinova-wall", grid, seed=3, duration=1.0)
        on_ray = imp.sweep("kinova-wall", grid, backend="ray", seed=3, duration=1.0)
        assert on_ray.columns == threads.columns
        assert json_rows(on_ray) == json_rows(threads)
        assert [r["status"] for r in on_ray].count("invalid") == 6
    finally:
        ray.shutdown()
    with pytest.raises(imp.ParameterError):
        imp.sweep("kinova-wall", {"k_t": [1]}, backend="dask")


def json_rows(t: imp.SweepTable) -> str:
    import json

    return json.dumps(t.rows, sort_keys=True, default=str)
