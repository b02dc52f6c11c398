"""Paper S4: adaptive force tracking on a compliant base — measured force against the
reference and its filtered version for the three bases (linear, hardening, air gap + steel
stop) at ω_f = 3.14, 6.28, 12.56 rad/s, plus α = 0.01 on the air-gap base."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt

from _common import main, run_all, save

OMEGAS = [3.14, 6.28, 12.56]
ROWS = [("linear", 0.1), ("hardening", 0.1), ("gap", 0.1), ("gap", 0.01)]


def make(out: Path) -> None:
    """Draw figures/s4_compliant_base.png."""
    fig, axes = plt.subplots(len(ROWS), len(OMEGAS), figsize=(12, 10), sharex=True, sharey=True)
    cells = [(base, alpha, w) for base, alpha in ROWS for w in OMEGAS]
    results = run_all("compliant-base", [(f"{b}-{w}-{a}", {"bases": b, "omega_f": w, "alpha": a}) for b, a, w in cells])
    for i, (base, alpha) in enumerate(ROWS):
        for j, w in enumerate(OMEGAS):
            # The log records the first run: the adaptive law on this base at this ω_f and α.
            r = results[i * len(OMEGAS) + j]
            ctl = r.log["/controller/adaptive_force_tracking"]
            first = r.metrics["runs"][0]
            base_run = next(x for x in r.metrics["runs"] if x["controller"] == "baseline")
            ax = axes[i, j]
            ax.plot(ctl["t"], ctl["f_desired"][:, 0], color="grey", lw=1, label="f_d")
            ax.plot(ctl["t"], ctl["f_filtered"][:, 0], "--", color="k", lw=1, label="f_f")
            ax.plot(ctl["t"], ctl["f_measured"][:, 0], color="C0", label="f (adaptive)")
            ax.set_title(
                f"{base}, ω_f = {w} rad/s, α = {alpha}\novershoot {first['overshoot_pct']:.1f} % (fixed offset {base_run['overshoot_pct']:.1f} %), "
                f"BW {first['bandwidth_hz']:.2f} Hz",
                fontsize=8,
            )
            ax.set_xlim(0.3, 3.0)
            if j == 0:
                ax.set_ylabel("force on environment, x [N]")
            if i == len(ROWS) - 1:
                ax.set_xlabel("time [s]")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("S4 adaptive force tracking on a compliant base (iiwa 14, K_b = 4000 N/m, f_d = −15 N)")
    save(fig, out, "s4_compliant_base")


if __name__ == "__main__":
    main(make)
