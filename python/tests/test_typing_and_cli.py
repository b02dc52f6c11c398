"""The stubs match the extension (mypy.stubtest), the package type-checks strictly, and
`python -m impedance_control` behaves like the Rust CLI."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from conftest import REPO


def test_stubtest() -> None:
    pytest.importorskip("mypy")
    r = subprocess.run([sys.executable, "-m", "mypy.stubtest", "impedance_control._impedance"], capture_output=True, text=True, cwd="/")
    assert r.returncode == 0, r.stdout + r.stderr


def test_every_public_item_of_the_stub_has_the_extensions_docstring() -> None:
    # Editors show the stub's docstrings on hover: scripts/stub_docs.py copies the Rust doc
    # comments into it; --check fails on an item without one or out of date.
    r = subprocess.run([sys.executable, str(REPO / "scripts" / "stub_docs.py"), "--check"], capture_output=True, text=True, cwd="/")
    assert r.returncode == 0, r.stdout + r.stderr


def test_mypy_strict() -> None:
    pytest.importorskip("mypy")
    r = subprocess.run([sys.executable, "-m", "mypy", "--strict", str(REPO / "python" / "impedance_control")], capture_output=True, text=True, cwd=REPO)
    assert r.returncode == 0, r.stdout + r.stderr
    # The verifier, a package of its own beside it.
    r = subprocess.run([sys.executable, "-m", "mypy", "--strict", "verify"], capture_output=True, text=True, cwd=REPO / "python")
    assert r.returncode == 0, r.stdout + r.stderr


def test_py_typed_is_installed() -> None:
    import impedance_control

    from pathlib import Path

    root = Path(impedance_control.__file__).parent
    assert (root / "py.typed").exists() and (root / "_impedance.pyi").exists()


def cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "impedance_control", *args], capture_output=True, text=True)


def test_cli_list_describe_run() -> None:
    r = cli("list")
    assert r.returncode == 0 and "kinova-wall" in r.stdout and "frf-mass" in r.stdout
    r = cli("describe", "kinova-wall")
    assert r.returncode == 0 and "wall_stiffness" in r.stdout
    r = cli("run", "kinova-wall", "--duration", "1", "--set", "joint_damping=4")
    assert r.returncode == 0 and "max_contact_force_n" in r.stdout
    r = cli("run", "kinova-wall", "--duration", "1", "--json", "--seed", "3")
    assert json.loads(r.stdout)["scenario"] == "kinova-wall"


def test_cli_tables_are_readable() -> None:
    # `list` wraps under its names; `run` prints one row per parameter and per record of a
    # table (no raw JSON objects).
    r = cli("list")
    assert max(len(line) for line in r.stdout.splitlines()) <= 90
    r = cli("run", "one-dof", "--duration", "0.3")
    assert r.returncode == 0, r.stderr
    rows = dict(line.split(None, 1) for line in r.stdout.splitlines() if line.strip())
    assert rows["parameters.k_c"].strip() == "100.0"
    assert rows["rms_error_by_kc[0]"].startswith("k_c=25.0, rms_error_m=")
    assert not any(v.lstrip().startswith(("{", "[{")) for v in rows.values())


def test_cli_errors_exit_nonzero() -> None:
    r = cli("run", "kinova-roof")
    assert r.returncode == 2 and "kinova-wall" in r.stderr
    r = cli("run", "kinova-wall", "--set", "nokey=1")
    assert r.returncode == 2 and "nokey" in r.stderr and "wall_stiffness" in r.stderr  # lists the valid keys
    r = cli("run", "kinova-wall", "--set", "novalue")
    assert r.returncode == 2
    r = cli("run", "kinova-wall", "--set", "k_t=-1")
    assert r.returncode == 2 and "k_t" in r.stderr
    # A misspelt topic would log nothing of it: refused, with the topics there are.
    r = cli("run", "kinova-wall", "--topics", "/ee/pose,/wrench/contacts")
    assert r.returncode == 2 and "/wrench/contacts" in r.stderr and "/joint_states" in r.stderr
    r = cli("run", "kinova-wall", "--topics", "/ee/pose,")
    assert r.returncode == 2 and "empty topic" in r.stderr
    # A run that fails (here: a non-converging start IK is not needed; an unstable gain) exits 1.
    r = cli("run", "kinova-wall", "--duration", "0.5", "--set", "joint_damping=1e6")
    assert r.returncode == 1 and "error" in r.stderr


# The same inputs through both front ends: output and exit codes must be identical.
SAME = [
    ["list"],
    ["--help"],
    [],
    ["list", "--help"],
    ["describe", "kinova-wall"],
    ["describe", "--help"],
    ["describe"],
    ["describe", "nowhere"],
    ["run", "--help"],
    ["run", "kinova-wall", "--help"],
    ["run", "kinova-wall", "--set", "nokey=1"],
    ["run", "kinova-wall", "--set", "k_t=abc"],
    ["run", "kinova-wall", "--set", "controller=bogus"],
    ["run", "kinova-wall", "--bogus"],
    ["run", "kinova-wall", "--topics", "/tf/"],
    ["run", "kinova-wall", "--duration", "0"],
    ["run"],
    ["frobnicate"],
    ["run", "one-dof", "--duration", "0.3", "--set", "k_c_sweep=50,100", "--set", "d_c_sweep=5"],
    ["run", "kinova-wall", "--duration", "0.3", "--json", "--set", "k_t=200"],
]


@pytest.mark.parametrize("args", SAME, ids=lambda a: " ".join(a) or "(none)")
def test_both_front_ends_agree(args: list[str]) -> None:
    from test_sim import rust_cli

    exe = rust_cli()
    if exe is None:
        pytest.skip("the Rust CLI is not built (cargo build --release -p impedance-cli); IMPEDANCE_CLI names it")
    rust = subprocess.run([str(exe), *args], capture_output=True, text=True)
    py = cli(*args)
    assert (py.returncode, py.stdout, py.stderr) == (rust.returncode, rust.stdout, rust.stderr)
    assert rust.returncode in (0, 1, 2)
    if "--help" in args:
        assert rust.returncode == 0 and "usage" in rust.stdout
