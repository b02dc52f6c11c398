"""Every code block of the README runs as written: the Python blocks, the Rust block as
``src/main.rs`` of a new crate with the README's dependency lines, and each shell line (a few
are not run here, each for the reason given in ``NOT_RUN``; a new line must be added to one
of the two lists)."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Dict, List, Tuple

import pytest

from _franka_sim import franka_sim, required, server_program

REPO = Path(__file__).resolve().parents[2]
README = (REPO / "README.md").read_text(encoding="utf-8")


def blocks(lang: str) -> List[str]:
    return [m.group(1) for m in re.finditer(rf"^```{lang}\n(.*?)^```", README, re.S | re.M)]


def shell_lines() -> List[str]:
    out = []
    for b in blocks("sh"):
        for line in b.splitlines():
            command = line.split(" #")[0].strip() if not line.startswith("#") else ""
            if command:
                out.append(command)
    return out


NOT_RUN: Dict[str, str] = {
    "./scripts/test": "this test runs inside it",
    "./scripts/test --quick": "the inner-loop subset of the command this test runs inside",
    "impedance run kinova-wall --live": "waits for a Foxglove client: crates/impedance-cli/tests/suite/live.rs runs it with one",
    "pip install .": "the test command installed the package under test (the wheel it built) just before pytest",
    'pip install ".[figures]"': "the test command installs matplotlib itself (reinstalling here would replace the package under test)",
    "python python/experiments/all.py": "the test command runs it right after pytest (into target/figures-ci, not over figures/)",
}


# Lines that drive a robot: run against a franka-sim started here (its address replacing the
# README's), or counted as not run, saying so, where franka-sim is not installed.
ROBOT_ADDRESS = "127.0.0.1:11337"


def cli_dir() -> Path:
    env = os.environ.get("IMPEDANCE_CLI")
    path = Path(env) if env else REPO / "target" / "release" / "impedance"
    if not path.exists():
        pytest.skip("the release `impedance` binary is not built (scripts/test builds it)")
    return path.parent


def run(command: str, env: Dict[str, str], cwd: Path = REPO, timeout: float = 900) -> str:
    r = subprocess.run(command, shell=True, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    assert r.returncode == 0, f"`{command}` exited {r.returncode}:\n{r.stdout[-2000:]}\n{r.stderr[-3000:]}"
    return r.stdout


def test_every_shell_line_runs(tmp_path: Path) -> None:
    env = dict(os.environ)
    env["PATH"] = f"{cli_dir()}{os.pathsep}{Path(sys.executable).parent}{os.pathsep}{env['PATH']}"
    env.setdefault("CARGO_TARGET_DIR", str(REPO / "target"))
    made = [REPO / "k.mcap", REPO / "torque_callback", REPO / "sweep.csv"]
    ran: List[Tuple[str, str]] = []
    skipped_robot: List[str] = []
    try:
        for line in shell_lines():
            if line in NOT_RUN:
                continue
            command = line
            if line.startswith("cargo install "):
                # Into a temporary root, not the user's ~/.cargo/bin.
                command = f"{line} --root {tmp_path / 'root'}"
            elif line.startswith("python "):
                command = f"{sys.executable} {line[len('python '):]}"
            if ROBOT_ADDRESS in line:
                program = server_program()
                if program is None:
                    assert not required(), "franka-sim is required (IMPEDANCE_REQUIRE_FRANKA_SIM) but not installed"
                    print(f"not run (franka-sim is not installed): {line}")
                    skipped_robot.append(line)
                    continue
                with franka_sim(program) as address:
                    ran.append((line, run(command.replace(ROBOT_ADDRESS, address), env)))
                continue
            ran.append((line, run(command, env)))
        out = dict(ran)
        assert (REPO / "k.mcap").stat().st_size > 100_000
        assert (tmp_path / "root" / "bin" / "impedance").exists()
        assert "kinova-wall" in out["impedance list"]
        assert len((REPO / "sweep.csv").read_text().splitlines()) == 1 + 10 * 3
        assert "max_contact_force_n" in out["python -m impedance_control run kinova-wall"]
        assert "p99" in out["./torque_callback"]
        assert "0.45667" in out["cargo run --release -p impedance-core --features builtin --example kinova_gen3"]
        robot_lines = [line for line in out if ROBOT_ADDRESS in line]
        for line in robot_lines:
            assert '"final_position_error_m"' in out[line] and '"missed_periods"' in out[line], out[line]
        assert robot_lines or skipped_robot, "the README's robot line went missing"
        assert len(ran) + len(skipped_robot) + len(NOT_RUN) == len(shell_lines()), "a README line is neither run nor listed in NOT_RUN"
    finally:
        for p in made:
            p.unlink(missing_ok=True)


def test_python_blocks_run() -> None:
    code = blocks("python")
    assert code
    for c in code:
        r = subprocess.run([sys.executable, "-c", c], cwd=REPO, capture_output=True, text=True, timeout=600)
        assert r.returncode == 0, r.stderr[-3000:]
        assert r.stdout.strip()


def test_rust_block_is_a_crate_that_builds_and_runs_with_the_readme_dependency(tmp_path: Path) -> None:
    if shutil.which("cargo") is None:
        pytest.skip("cargo is not installed")
    toml = [b for b in blocks("toml") if "[dependencies]" in b]
    rust = blocks("rust")
    assert len(toml) == 1 and len(rust) == 1
    app = tmp_path / "app"
    (app / "src").mkdir(parents=True)
    # The dependency line is relative to the new crate: it sits beside the clone `impedance/`.
    (app / "impedance").symlink_to(REPO)
    (app / "Cargo.toml").write_text('[package]\nname = "readme-app"\nversion = "0.1.0"\nedition = "2021"\n\n' + toml[0])
    (app / "src" / "main.rs").write_text(rust[0])
    env = dict(os.environ)
    env.setdefault("CARGO_TARGET_DIR", str(REPO / "target"))
    out = run("cargo run --quiet", env, cwd=app)
    # The Jacobian printed is the Gen3's 6 × 7, not the 6 × MAX_NV capacity.
    rows = [line for line in out.splitlines() if line.strip().startswith("│") and re.search(r"\d", line)]
    assert len(rows) == 6, out
    assert all(len(re.findall(r"-?\d+\.\d+", r)) == 7 for r in rows), out
    assert "gravity torques" in out


def test_bare_metal_dependency_line_builds_a_no_std_library(tmp_path: Path) -> None:
    if shutil.which("cargo") is None:
        pytest.skip("cargo is not installed")
    line = next(b for b in blocks("toml") if "default-features = false" in b).strip()
    lib = tmp_path / "bare"
    (lib / "src").mkdir(parents=True)
    (lib / "impedance").symlink_to(REPO)
    (lib / "Cargo.toml").write_text('[package]\nname = "bare"\nversion = "0.1.0"\nedition = "2021"\n\n[dependencies]\n' + line + "\n")
    (lib / "src" / "lib.rs").write_text("#![no_std]\npub fn dofs(m: &impedance_core::Model) -> usize { m.nv() }\n")
    env = dict(os.environ)
    env.setdefault("CARGO_TARGET_DIR", str(REPO / "target"))
    run("cargo build --quiet", env, cwd=lib)
