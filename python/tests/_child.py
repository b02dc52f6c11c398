"""Children that a test signals or kills.

`spawn` starts the child with SIGINT back at its default disposition (a test command started
with SIGINT ignored, from `nohup` or a background job, would otherwise hand the ignore on
through exec, and a Python child would never raise KeyboardInterrupt), in a process group of
its own, and kills that whole group when the `with` block ends, whatever its outcome: a failed
assertion never leaves a run meant to last for hours behind.
"""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import time
from pathlib import Path
from typing import Any, Iterator, Sequence, Union

Arg = Union[str, bytes, "os.PathLike[str]"]


def _default_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_DFL)


@contextlib.contextmanager
def spawn(args: Sequence[Arg], **kwargs: Any) -> Iterator["subprocess.Popen[Any]"]:
    """`subprocess.Popen(args, **kwargs)` with SIGINT at its default, in its own session;
    the session's processes are killed (SIGKILL) and the child reaped on leaving."""
    p = subprocess.Popen(args, preexec_fn=_default_sigint, start_new_session=True, **kwargs)
    try:
        yield p
    finally:
        kill_group(p)


def kill_group(p: "subprocess.Popen[Any]") -> None:
    """SIGKILL to the child's process group (a no-op once it is empty), then reap the child
    and close its pipes."""
    try:
        os.killpg(p.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    p.wait()
    for stream in (p.stdin, p.stdout, p.stderr):
        if stream is not None:
            stream.close()


def wait_for_file(pattern: str, folder: Path, min_bytes: int, timeout_s: float = 120.0) -> Path:
    """The first file matching `pattern` in `folder` once it holds `min_bytes`: proof that
    the child is inside its run (and not still importing) before the test signals it. The
    timeout only guards a hang."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        for f in folder.glob(pattern):
            if f.stat().st_size >= min_bytes:
                return f
        time.sleep(0.05)
    raise AssertionError(f"no {pattern} of {min_bytes} bytes in {folder} within {timeout_s} s")
