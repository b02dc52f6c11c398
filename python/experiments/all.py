"""Draw every paper figure into figures/ (or --out DIR): S0 Kinova wall and 1-DOF sweeps, S1
UR5 tracking, S2 PID vs C-IC, S3 dual-arm configurations, S4 compliant base and FRF mass, and
the maps drawn from sweeps (kinova-wall's stiffness map, S4's α × ω_f overshoot map)."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import s0_kinova_wall  # noqa: E402
import s1_ur5_tracking  # noqa: E402
import s2_beyhan_wall  # noqa: E402
import s3_dual_arm  # noqa: E402
import s4_compliant_base  # noqa: E402
import s4_frf_mass  # noqa: E402
import sweep_maps  # noqa: E402
import _common  # noqa: E402
from _common import DEFAULT_OUT  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT, help="folder for the PNG files (default: figures/)")
    parser.add_argument(
        "--check",
        action="store_true",
        help="the test command's check that every script draws: compliant-base's and kinova-wall's runs (the "
        "stiffness map's too) last 1.5 s instead of 6 s (the committed figures come from full-length runs)",
    )
    args = parser.parse_args()
    out = args.out
    if args.check:
        _common.CHECK_DURATIONS["compliant-base"] = 1.5
        _common.CHECK_DURATIONS["kinova-wall"] = 1.5
    modules = (s0_kinova_wall, s1_ur5_tracking, s2_beyhan_wall, s3_dual_arm, s4_compliant_base, s4_frf_mass, sweep_maps)
    started = time.perf_counter()
    for k, mod in enumerate(modules, 1):
        print(f"[{k}/{len(modules)}] {mod.__name__}: {(mod.make.__doc__ or '').strip()}", flush=True)
        t0 = time.perf_counter()
        mod.make(out)
        print(f"  {mod.__name__}: {time.perf_counter() - t0:.1f} s", flush=True)
    print(f"all figures in {out} ({time.perf_counter() - started:.0f} s)")


if __name__ == "__main__":
    main()
