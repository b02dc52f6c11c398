"""The sensitivity tables of EXPERIMENTS.md, regenerated with the CLI:

    cd python && python -m verify.sweeps            # prints the tables as Markdown (≈ 2 min)

- S2 (``beyhan-wall``): the force reduction C-IC vs PID over the inner loop (closed-loop poles
  of each joint's PID, with and without its integral) and the wall stiffness.
- S4 (``compliant-base`` at 1 kHz with the noisy, filtered force sensor of the ``s4-1khz``
  variant): overshoot and bandwidth over α, on the linear base.
"""

from __future__ import annotations

import json
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from typing import Any, Dict, List, Optional, Sequence, Tuple

from .__main__ import find_cli

POLES: List[Tuple[str, str, Optional[str]]] = [
    ("ours (default)", "-8,-16,-24", None),
    ("S2's", "-0.23,-5.4,-16.5", None),
    ("S2's, no integral", "-0.23,-5.4,-16.5", "0"),
    ("soft", "-4,-8,-12", None),
    ("stiff", "-16,-32,-48", None),
]
WALLS = ["5000", "20000", "80000"]
ALPHAS = ["0.1", "0.03", "0.01", "0.003", "0.002", "0.001", "0.0005", "0.0002", "0.0001"]
S4_1KHZ = ["--set", "dt=0.001", "--set", "force_noise=0.1", "--set", "force_filter_hz=50", "--set", "bases=linear"]


def metrics(cli: str, args: Sequence[str]) -> Dict[str, Any]:
    done = subprocess.run([cli, "run", *args, "--json"], capture_output=True, text=True, check=True)
    data: Dict[str, Any] = json.loads(done.stdout)
    return data


def s2_table(cli: str) -> List[str]:
    cells = [(name, poles, integral, wall) for name, poles, integral in POLES for wall in WALLS]

    def one(c: Tuple[str, str, Optional[str], str]) -> Dict[str, Any]:
        name, poles, integral, wall = c
        args = ["beyhan-wall", "--set", f"poles={poles}", "--set", f"wall_stiffness={wall}", "--set", "zeta_sweep=11.2"]
        if integral is not None:
            args += ["--set", f"integral_limit={integral}"]
        return metrics(cli, args)

    with ThreadPoolExecutor(max_workers=2) as pool:
        got = list(pool.map(one, cells))
    lines = [
        "| inner loop (poles [1/s]) | " + " | ".join(f"wall {int(w) // 1000} kN/m: PID / C-IC [N], reduction" for w in WALLS) + " |",
        "|---|" + "---|" * len(WALLS),
    ]
    for i, (name, poles, _integral) in enumerate(POLES):
        row = got[i * len(WALLS) : (i + 1) * len(WALLS)]
        cells_txt = [f"{m['peak_force_pid_n']:.2f} / {m['peak_force_cic_n']:.2f}, {m['force_reduction_pct']:.1f} %" for m in row]
        lines.append(f"| {name} ({poles}) | " + " | ".join(cells_txt) + " |")
    return lines


def s4_table(cli: str) -> List[str]:
    def one(alpha: str) -> Dict[str, Any]:
        try:
            return metrics(cli, ["compliant-base", *S4_1KHZ, "--set", f"alpha={alpha}"])
        except subprocess.CalledProcessError as e:
            return {"error": e.stderr.strip().splitlines()[-1] if e.stderr else "failed"}

    with ThreadPoolExecutor(max_workers=2) as pool:
        got = list(pool.map(one, ALPHAS))
    lines = [
        "| α [m/(N²·s)] | overshoot ω_f = 3.14 / 6.28 / 12.56 [%] | bandwidth at 12.56 [Hz] | holds (≤ 1 % at 3.14 and 6.28) |",
        "|---|---|---|---|",
    ]
    for alpha, m in zip(ALPHAS, got):
        if "error" in m:
            lines.append(f"| {alpha} | {m['error']} | — | no |")
            continue
        runs = {r["omega_f"]: r for r in m["runs"] if r["controller"] == "adaptive"}
        ov = [runs[w]["overshoot_pct"] for w in (3.14, 6.28, 12.56)]
        holds = ov[0] <= 1.0 and ov[1] <= 1.0
        lines.append(
            f"| {alpha} | {ov[0]:.3g} / {ov[1]:.3g} / {ov[2]:.3g} | {runs[12.56]['bandwidth_hz']:.2f} | {'yes' if holds else 'no'} |"
        )
    base = {r["omega_f"]: r for r in got[-1].get("runs", []) if r["controller"] == "baseline"}
    if base:
        lines.append(
            f"| baseline (no adaptation) | {base[3.14]['overshoot_pct']:.3g} / {base[6.28]['overshoot_pct']:.3g} / "
            f"{base[12.56]['overshoot_pct']:.3g} | {base[12.56]['bandwidth_hz']:.2f} | — |"
        )
    return lines


def main() -> int:
    cli = find_cli(None)
    print("S2 sensitivity (beyhan-wall):\n")
    print("\n".join(s2_table(cli)))
    print("\nS4 at 1 kHz with the s4-1khz sensor, linear base:\n")
    print("\n".join(s4_table(cli)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
