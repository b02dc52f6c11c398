"""The summary table of EXPERIMENTS.md, row by row: which recomputed quantities each row's
"ours" cell shows, and the check that the cell says what the logs say.

A row is ``(scenario cell, quantity cell, folder, values)``: ``folder`` names the output
folder (``<scenario>`` or ``<scenario>@<variant>``) and ``values(q)`` turns that folder's
recomputed quantities into the numbers the cell prints, in order (text rows give a string).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Dict, List, Sequence, Union

Quantities = Dict[str, float]
Cell = Union[str, List[float]]


@dataclass(frozen=True)
class Row:
    scenario: str
    quantity: str
    folder: str
    values: Callable[[Quantities], Cell]


def _deg(x: float) -> float:
    return math.degrees(x)


ROWS: List[Row] = [
    Row("`one-dof`", "error ↓ as K_c ↑; vibration ↑ as D_c ↓", "one-dof",
        lambda q: "both monotone" if q["rms_error_decreasing_in_kc"] and q["vibration_increasing_as_dc_decreases"] else "not monotone"),
    Row("`kinova-wall`", "peak contact force", "kinova-wall", lambda q: [q["max_contact_force_n"]]),
    Row("`kinova-wall`", "steady penetration", "kinova-wall", lambda q: [100 * q["steady_penetration_m"]]),
    Row("`kinova-wall`", "force law \\|F − k·δ\\|/F, δ from the tip's pose", "kinova-wall",
        lambda q: [q["force_model_residual_pct"]]),
    Row("`ur5-tracking`", "max tracking error (of the 10 cm range)", "ur5-tracking",
        lambda q: [q["max_tracking_error_pct"]]),
    Row("`ur5-tracking`", "steady contact force (ideal contact wrench)", "ur5-tracking",
        lambda q: [q["steady_contact_force_n"]]),
    Row("`beyhan-wall`", "force reduction C-IC vs PID", "beyhan-wall", lambda q: [q["force_reduction_pct"]]),
    Row("`beyhan-wall`", "overshoot ζ = 0.7 / 2.2 / 11.2", "beyhan-wall",
        lambda q: [q["overshoot_zeta=0.7_pct"], q["overshoot_zeta=2.2_pct"], q["overshoot_zeta=11.2_pct"]]),
    Row("`beyhan-wall` `s2-poles`", "peak force PID / C-IC; reduction", "beyhan-wall@s2-poles",
        lambda q: [q["peak_force_pid_n"], q["peak_force_cic_n"], q["force_reduction_pct"]]),
    Row("`beyhan-wall` `s2-poles-no-integral`", "peak force PID / C-IC; reduction", "beyhan-wall@s2-poles-no-integral",
        lambda q: [q["peak_force_pid_n"], q["peak_force_cic_n"], q["force_reduction_pct"]]),
    Row("`dual-arm`", "external impedance cuts steady contact force", "dual-arm",
        lambda q: [-q["external_force_cut_pct"]]),
    Row("`dual-arm`", "internal impedance cuts internal force", "dual-arm", lambda q: [-q["internal_force_cut_pct"]]),
    Row("`dual-arm`", "both cut both", "dual-arm",
        lambda q: [-q["both_external_force_cut_pct"], -q["both_internal_force_cut_pct"]]),
    Row("`dual-arm`", "object orientation error, position-only vs external impedance", "dual-arm",
        lambda q: [_deg(q["position/object_orientation_error_rad"]), _deg(q["external/object_orientation_error_rad"])]),
    Row("`dual-arm`", "S3's external force \\|f_e\\| (h_e = W h, weight included) vs surface force, external impedance", "dual-arm",
        lambda q: [q["external/h_e_force_steady_n"], q["external/external_force_steady_n"]]),
    Row("`compliant-base`", "linear base, adaptive, overshoot at ω_f = 3.14 / 6.28 / 12.56 rad/s", "compliant-base",
        lambda q: [q[f"linear-omega_f={w}-adaptive-alpha=0.1/overshoot_pct"] for w in ("3.14", "6.28", "12.56")]),
    Row("`compliant-base`", "−3 dB bandwidth at ω_f = 12.56 rad/s", "compliant-base",
        lambda q: [q["linear-omega_f=12.56-adaptive-alpha=0.1/bandwidth_hz"]]),
    Row("`compliant-base`", "baseline vs adaptive overshoot, linear base, ω_f = 12.56 rad/s", "compliant-base",
        lambda q: [q["linear-omega_f=12.56-baseline/overshoot_pct"], q["linear-omega_f=12.56-adaptive-alpha=0.1/overshoot_pct"]]),
    Row("`compliant-base`", "α = 0.01 vs 0.1 on the air-gap base, ω_f = 6.28 / 12.56 rad/s", "compliant-base",
        lambda q: [q["gap-omega_f=6.28-adaptive-alpha=0.01/overshoot_pct"], q["gap-omega_f=12.56-adaptive-alpha=0.01/overshoot_pct"],
                   q["gap-omega_f=6.28-adaptive-alpha=0.1/overshoot_pct"], q["gap-omega_f=12.56-adaptive-alpha=0.1/overshoot_pct"]]),
    Row("`compliant-base` `s4-1khz`", "linear base, adaptive (α = 0.001), overshoot at ω_f = 3.14 / 6.28 / 12.56 rad/s", "compliant-base@s4-1khz",
        lambda q: [q[f"linear-omega_f={w}-adaptive-alpha=0.001/overshoot_pct"] for w in ("3.14", "6.28", "12.56")]),
    Row("`compliant-base` `s4-1khz`", "−3 dB bandwidth at ω_f = 12.56 rad/s", "compliant-base@s4-1khz",
        lambda q: [q["linear-omega_f=12.56-adaptive-alpha=0.001/bandwidth_hz"]]),
    Row("`frf-mass`", "identified mass (K_r = 500 / 2500 / 5000)", "frf-mass",
        lambda q: [q["k_r=500/m_est_kg"], q["k_r=2500/m_est_kg"], q["k_r=5000/m_est_kg"]]),
    Row("`frf-mass` `kuka-hold`", "identified mass (K_r = 500 / 2500 / 5000)", "frf-mass@kuka-hold",
        lambda q: [q["k_r=500/m_est_kg"], q["k_r=2500/m_est_kg"], q["k_r=5000/m_est_kg"]]),
]

FOLDERS = sorted({r.folder for r in ROWS})

_NUMBER = re.compile(r"[−-]?\d+(?:\.\d+)?")


def numbers(cell: str) -> List[tuple[float, int]]:
    """The numbers a cell prints, each with its count of decimals (``−`` is a minus)."""
    out = []
    for m in _NUMBER.finditer(cell):
        text = m.group(0).replace("−", "-")
        decimals = len(text.split(".")[1]) if "." in text else 0
        out.append((float(text), decimals))
    return out


def agrees(printed: float, decimals: int, value: float) -> bool:
    """A printed number agrees with a recomputed one when it is the value rounded to the
    digits shown (half a unit of the last digit, with 1 % of slack for the rounding of the
    scenario's own metrics) or within 0.5 % of it."""
    unit = 10.0 ** -decimals
    return abs(printed - value) <= 0.51 * unit + 0.01 * unit or abs(printed - value) <= 0.005 * abs(value)


def table_rows(text: str) -> Dict[tuple[str, str], List[str]]:
    """``(scenario, quantity) → cells`` of the summary table; a blank scenario cell continues
    the row above's."""
    rows: Dict[tuple[str, str], List[str]] = {}
    in_summary, scenario = False, ""
    for line in text.splitlines():
        if line.startswith("## "):
            in_summary = line.strip() == "## Summary"
            continue
        if not in_summary or not line.startswith("|") or line.startswith("|---"):
            continue
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line.strip())[1:-1]]
        if cells[0] == "scenario":
            continue
        scenario = cells[0] or scenario
        rows[(scenario, cells[1])] = cells
    return rows


def check(doc: Path, results: Dict[str, Quantities], ours_column: int = 3) -> List[str]:
    """Every row of ROWS against the "ours" cells of ``doc``; returns the disagreements."""
    table = table_rows(doc.read_text(encoding="utf-8"))
    problems = []
    for row in ROWS:
        cells = table.get((row.scenario, row.quantity))
        if cells is None:
            problems.append(f"{row.scenario} / {row.quantity}: no such row in {doc.name}'s summary")
            continue
        want = row.values(results[row.folder])
        cell = cells[ours_column]
        if isinstance(want, str):
            if want not in cell:
                problems.append(f"{row.scenario} / {row.quantity}: the table says `{cell}`, the logs `{want}`")
            continue
        got = numbers(cell)
        if len(got) != len(want):
            problems.append(f"{row.scenario} / {row.quantity}: `{cell}` prints {len(got)} numbers, the row has {len(want)}")
            continue
        for (printed, dec), value in zip(got, want):
            if not agrees(printed, dec, value):
                problems.append(f"{row.scenario} / {row.quantity}: the table says {printed}, the logs give {value:.6g}")
    return problems


def render(results: Dict[str, Quantities]) -> List[str]:
    """The recomputed value(s) of every row, for a reader (and for editing the table)."""
    out = []
    for row in ROWS:
        v = row.values(results[row.folder])
        shown = v if isinstance(v, str) else " / ".join(f"{x:.4g}" for x in v)
        out.append(f"{row.scenario} | {row.quantity} | {shown}")
    return out


def folder_args(folder: str) -> Sequence[str]:
    """``impedance run`` arguments of an output folder name."""
    scenario, _, variant = folder.partition("@")
    return [scenario] + (["--variant", variant] if variant else [])
