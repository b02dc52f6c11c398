"""``python -m impedance_control``: the ``impedance`` command line.

The commands are implemented once, in Rust (``impedance_sim::cli``); this calls them, so the
output and the exit codes (0 success, 1 run failure or a warning under ``--strict``, 2 usage
error, 130 interrupted by Ctrl-C) are those of the Rust ``impedance`` binary::

    python -m impedance_control list
    python -m impedance_control describe kinova-wall
    python -m impedance_control run kinova-wall [--out k.mcap] [--json] [--strict]
                                         [--set key=value ...] [--duration S] [--seed N]
"""

from __future__ import annotations

import sys
from typing import List, Optional

from . import _impedance


def main(argv: Optional[List[str]] = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    # Rust writes to the same file descriptors: flush what Python buffered first.
    sys.stdout.flush()
    sys.stderr.flush()
    try:
        return int(_impedance.cli(args))
    except KeyboardInterrupt:
        # The CLI stopped the run, finalised its log and said so on stderr.
        return 130


if __name__ == "__main__":
    sys.exit(main())
