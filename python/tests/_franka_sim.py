"""Start `franka-sim` (PyPI: a MuJoCo FR3 behind the real FCI protocol) for a test or a
measurement: from its own virtual environment (`IMPEDANCE_FRANKA_SIM` names its
`run-franka-sim-server`; the test command installs it), on 127.0.0.1 with the given or a free
port, killed by PID (its whole process group) whatever happens. Offline it cannot fetch its FR3
model: `FR3_MJCF` is franky-sim's MJCF with its `meshdir` made absolute."""

from __future__ import annotations

import contextlib
import os
import signal
import socket
import subprocess
import tempfile
import time
from pathlib import Path
from typing import Any, Callable, Dict, Iterator, Optional, Sequence, Tuple

import pytest

ENV = "IMPEDANCE_FRANKA_SIM"
WALL_TIMEOUT = 120.0  # [s] only guards against a hang


def server_program() -> Optional[Path]:
    """The server's executable, or None where it is not installed."""
    p = os.environ.get(ENV)
    return Path(p) if p and Path(p).is_file() else None


def required() -> bool:
    """Whether a missing server is a failure (the test command sets it)."""
    return os.environ.get("IMPEDANCE_REQUIRE_FRANKA_SIM") == "1"


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def fr3_mjcf(program: Path, folder: Path) -> Path:
    """franky-sim's FR3 MJCF, its meshdir absolute, written into `folder`."""
    where = subprocess.check_output(
        [str(program.with_name("python")), "-c",
         "import importlib.util as u, os; print(os.path.dirname(u.find_spec('franky_sim').origin))"],
        text=True,
    ).strip()
    assets = Path(where) / "assets"
    text = (assets / "fr3.xml").read_text()
    fixed = text.replace('meshdir="assets"', f'meshdir="{assets / "meshes"}"', 1)
    if fixed == text:
        raise RuntimeError("franky-sim's fr3.xml no longer has meshdir=\"assets\"")
    out = folder / "fr3.xml"
    out.write_text(fixed)
    return out


def fr3_urdf(folder: Path, q: Sequence[float]) -> Tuple[Path, Any]:
    """A URDF of the FR3 franka-sim simulates (franky-sim's MJCF, converted by `_fr3_urdf.py`
    in the server's own Python), written into `folder`, and MuJoCo's mass matrix of its arm at
    `q` `(7, 7)`, to check the model against. Needs the server (`server_program()`)."""
    import json

    import numpy as np

    program = server_program()
    assert program is not None, "the server's environment is needed"
    mjcf = fr3_mjcf(program, folder)
    out = subprocess.check_output(
        [str(program.with_name("python")), str(Path(__file__).with_name("_fr3_urdf.py")), str(mjcf),
         ",".join(repr(float(x)) for x in q)],
        text=True,
    ).strip().split("\n")
    path = folder / "fr3_from_mjcf.urdf"
    path.write_text("\n".join(out[:-1]) + "\n")
    return path, np.array(json.loads(out[-1])["mass_matrix"])


@contextlib.contextmanager
def franka_sim(program: Path, port: Optional[int] = None) -> Iterator[str]:
    """A running server; yields its address `127.0.0.1:PORT`."""
    port = port or free_port()
    with tempfile.TemporaryDirectory(prefix="impedance-franka-sim-") as d:
        folder = Path(d)
        log = open(folder / "server.log", "wb")
        proc = subprocess.Popen(
            [str(program), "--no-gripper", "--port", str(port)],
            env={**os.environ, "FR3_MJCF": str(fr3_mjcf(program, folder))},
            stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT,
            start_new_session=True,
        )
        try:
            begun = time.monotonic()  # a bounded start-up wait, not an assertion on time
            while True:
                if proc.poll() is not None:
                    raise RuntimeError("franka-sim exited before listening:\n" + (folder / "server.log").read_text())
                try:
                    socket.create_connection(("127.0.0.1", port), timeout=0.5).close()
                    break
                except OSError:
                    if time.monotonic() - begun > 120:
                        raise RuntimeError("franka-sim never listened")
                    time.sleep(0.1)
            time.sleep(1.5)  # our probe counted as a client: let it wait for the next
            yield f"127.0.0.1:{port}"
        finally:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
            log.close()


@pytest.fixture
def franka_address() -> Iterator[str]:
    """A running server's address for one test; it skips (saying why) where the server is not
    installed, and fails there when the test command requires it."""
    program = server_program()
    if program is None:
        why = "franka-sim is not installed (IMPEDANCE_FRANKA_SIM); ./scripts/test installs it in its own venv"
        if required():
            pytest.fail(why)
        pytest.skip(why)
    with franka_sim(program) as address:
        yield address


def run_for(loop: Any, seconds: float, policy: Optional[Callable[[float], None]] = None) -> Dict[str, Any]:
    """Call `policy(t)` at 20 Hz (t: robot time since the loop's first period) until `seconds`
    of robot time have passed; the telemetry then."""
    start = loop.telemetry()
    begun = time.monotonic()
    while start["steps"] == 0:
        assert time.monotonic() - begun < WALL_TIMEOUT, "the loop never started"
        time.sleep(0.005)
        start = loop.telemetry()
    while True:
        tel = loop.telemetry()
        t = tel["t"] - start["t"]
        if t >= seconds:
            return dict(tel)
        if policy is not None:
            policy(t)
        assert time.monotonic() - begun < WALL_TIMEOUT, "the loop stopped advancing"
        time.sleep(0.05)
