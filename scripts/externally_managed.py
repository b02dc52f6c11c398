"""Exit 0 when this Python is externally managed (PEP 668: pip refuses to install into it) and
is not already a virtual environment; 1 otherwise. Used by scripts/test."""

import os
import sys
import sysconfig

marker = os.path.join(sysconfig.get_path("stdlib"), "EXTERNALLY-MANAGED")
sys.exit(0 if os.path.exists(marker) and sys.prefix == sys.base_prefix else 1)
