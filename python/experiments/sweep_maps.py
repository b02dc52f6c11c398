"""Maps drawn from sweeps (``impedance_control.sweep``, every core):

* kinova-wall's "safe stiffness map": peak contact force and deepest penetration over the
  translational stiffness K_t × the joint damping D_n, with the sampled-gain check's
  (``check_gains``) passivity boundary d > k·dt/2 and its stability boundary drawn over it,
  for the tip's x axis (effective mass and damping from the Gen3's Λ and J at home; stiffness
  K_t plus the skin's, in contact);
* paper S4's α × ω_f map: the adaptive law's overshoot on the three compliant bases.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path
from typing import Any, Dict, List

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import LogNorm

from _common import check_duration, main, save

import impedance_control as imp

K_T = 50.0 * 2.0 ** (np.arange(17) / 2.0)  # 50 … 12 800 N/m, √2 apart
D_N = np.array([0.1, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0])
ALPHA = [1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2, 1e-1]
OMEGA = [3.14, 6.28, 12.56]
BASES = ["linear", "hardening", "gap"]
Q_HOME = np.deg2rad([0, 15, 180, -130, 0, 55, 90])


def _sweep(scenario: str, grid: Dict[str, Any], **kw: Any) -> imp.SweepTable:
    n = int(np.prod([len(v) for v in grid.values()]))
    print(f"    sweep {scenario}: {n} runs …", end="", flush=True, file=sys.stderr)
    t0 = time.perf_counter()
    t = imp.sweep(scenario, grid, **check_duration(scenario, kw))
    print(f" {time.perf_counter() - t0:.1f} s", flush=True, file=sys.stderr)
    return t


def _tip_axis() -> Dict[str, float]:
    """Effective mass and damping per joint damping along the tip's world x at home."""
    gen3 = imp.Model.builtin("kinova_gen3")
    lam = gen3.operational_space_inertia(Q_HOME)[:3, :3]
    j = gen3.jacobian(Q_HOME)[:3]
    # Joint damping seen at the tip: the x entry of (J D⁻¹ Jᵀ)⁻¹ per unit D_n.
    d_unit = np.linalg.inv(j @ j.T)[0, 0]
    return {"mass": float(np.linalg.inv(np.linalg.inv(lam))[0, 0]), "damping_per_dn": float(d_unit)}


def kinova_map(out: Path) -> None:
    t = _sweep("kinova-wall", {"k_t": [repr(float(k)) for k in K_T], "joint_damping": [repr(float(d)) for d in D_N]})
    shape = (len(K_T), len(D_N))
    force = t["max_contact_force_n"].reshape(shape)
    depth = 1000 * t["max_penetration_m"].reshape(shape)
    failed = np.array([s != "ok" for s in t["status"]]).reshape(shape)
    axis = _tip_axis()
    wall = float(imp.describe("kinova-wall")["params"][[p["key"] for p in imp.describe("kinova-wall")["params"]].index("wall_stiffness")]["default"])
    dt = 1e-3
    passive = np.zeros(shape, dtype=bool)
    stable = np.zeros(shape, dtype=bool)
    for i, k in enumerate(K_T):
        for j, d in enumerate(D_N):
            c = imp.check_gains(axis["mass"], axis["damping_per_dn"] * d, k + wall, dt=dt)
            passive[i, j], stable[i, j] = c["passive"], c["stable"]
    fig, axes = plt.subplots(1, 2, figsize=(12, 5), sharey=True)
    for ax, z, label in [(axes[0], force, "peak contact force [N]"), (axes[1], depth, "deepest penetration [mm]")]:
        z = np.where(failed, np.nan, z)
        m = ax.pcolormesh(np.arange(len(D_N)), K_T, z, shading="nearest", cmap="viridis")
        fig.colorbar(m, ax=ax, label=label)
        ax.set_xticks(range(len(D_N)), [f"{d:g}" for d in D_N])
        ax.set_xlabel("joint damping D_n [N·m·s/rad]")
        ax.set_yscale("log")
        # Where check_gains says the sampled x axis is not passive (d ≤ k·dt/2) or unstable.
        ax.contourf(range(len(D_N)), K_T, ~passive, levels=[0.5, 1.5], hatches=["//"], colors="none")
        ax.contour(range(len(D_N)), K_T, passive.astype(float), levels=[0.5], colors="w", linewidths=2)
        if (~stable).any():
            ax.contour(range(len(D_N)), K_T, stable.astype(float), levels=[0.5], colors="r", linewidths=2)
        for i, j in zip(*np.nonzero(failed)):
            ax.plot(j, K_T[i], "rx")
    axes[0].set_ylabel("translational stiffness K_t [N/m]")
    fails = int(failed.sum())
    if (~stable).any():
        verdict = "red line: its stability boundary (here the same)"
    else:
        verdict = "every cell stable at dt = 1 ms"
    verdict += f"; {fails} simulated run(s) failed" if fails else "; every simulated run settled, also beyond the boundary (the check's one sampled mass is conservative for the arm)"
    fig.suptitle(
        f"kinova-wall over K_t × D_n ({len(t)} runs, skin {wall:g} N/m; red ×: a run that failed or diverged)\n"
        f"white line, hatched beyond: check_gains' passivity boundary d > (K_t + k_skin)·dt/2 on the tip's x "
        f"(m = {axis['mass']:.2f} kg, d = {axis['damping_per_dn']:.2f}·D_n N·s/m);\n{verdict}",
        fontsize=9,
    )
    save(fig, out, "kinova_wall_stiffness_map")


def s4_map(out: Path) -> None:
    t = _sweep("compliant-base", {"bases": BASES, "omega_f": [str(w) for w in OMEGA], "alpha": [str(a) for a in ALPHA]})
    overshoot: Dict[str, np.ndarray] = {b: np.full((len(OMEGA), len(ALPHA)), np.nan) for b in BASES}
    for row in t.rows:
        if row["status"] != "ok":
            continue
        runs: List[Dict[str, Any]] = json.loads(row["runs"])
        first = next(r for r in runs if r["controller"] == "adaptive" and r["alpha"] == float(row["alpha"]))
        i, j = OMEGA.index(float(row["omega_f"])), ALPHA.index(float(row["alpha"]))
        overshoot[str(row["bases"])][i, j] = first["overshoot_pct"]
    fig, axes = plt.subplots(1, 3, figsize=(13, 4), sharey=True)
    top = max(np.nanmax(v) for v in overshoot.values())
    for ax, b in zip(axes, BASES):
        m = ax.imshow(np.maximum(overshoot[b], 0.01), origin="lower", aspect="auto", cmap="magma", norm=LogNorm(0.01, max(top, 1.0)))
        for i in range(len(OMEGA)):
            for j in range(len(ALPHA)):
                ax.text(j, i, f"{overshoot[b][i, j]:.1f}", ha="center", va="center", fontsize=7, color="w" if overshoot[b][i, j] < top / 3 else "k")
        ax.set_xticks(range(len(ALPHA)), [f"{a:g}" for a in ALPHA], rotation=45)
        ax.set_yticks(range(len(OMEGA)), [f"{w:g}" for w in OMEGA])
        ax.set_xlabel("α (S4 eq. 6)")
        ax.set_title(f"{b} base")
    axes[0].set_ylabel("ω_f [rad/s]")
    fig.colorbar(m, ax=list(axes), label="overshoot of the adaptive law [%]")
    fig.suptitle(f"S4 adaptive force tracking: overshoot over α × ω_f on the three bases ({len(t)} scenario runs, 4 kHz)", fontsize=10)
    fig.subplots_adjust(bottom=0.25, top=0.85, left=0.06, right=0.78)
    save(fig, out, "s4_alpha_omega_map", tight=False)


def make(out: Path) -> None:
    """Draw figures/kinova_wall_stiffness_map.png and figures/s4_alpha_omega_map.png from sweeps."""
    kinova_map(out)
    s4_map(out)


if __name__ == "__main__":
    main(make)
