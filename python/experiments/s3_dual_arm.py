"""Paper S3: two UR5 hold the box against a compliant surface — external (contact) force and
internal force in the four configurations, and the object position error."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.ticker import FixedLocator, NullLocator, ScalarFormatter

from _common import main, run_all, save

CONFIGS = ["position", "external", "internal", "both"]


def make(out: Path) -> None:
    """Draw figures/s3_dual_arm.png."""
    fig, axes = plt.subplots(3, 1, figsize=(8, 8.5), sharex=True)
    for c, r in zip(CONFIGS, run_all("dual-arm", [(c, {"configs": c}) for c in CONFIGS])):
        contact = r.log["/wrench/contact"]
        ctl = r.log["/controller/cooperative_impedance"]
        obj = r.log["/object/pose"]
        axes[0].plot(contact["t"], np.linalg.norm(contact["force"], axis=1), label=c)
        axes[1].plot(ctl["t"], np.linalg.norm(ctl["h_internal"][:, :3], axis=1), label=c)
        # The desired pose is stamped with the observation it was computed for: pair by time.
        _, i_ctl, i_obj = np.intersect1d(np.round(ctl["log_time"], 9), np.round(obj["log_time"], 9), return_indices=True)
        error = ctl["object_desired"][i_ctl] - obj["position"][i_obj]
        axes[2].plot(obj["t"][i_obj], 1000 * np.linalg.norm(error, axis=1), label=c)
    axes[0].set_ylabel("|external (contact) force| [N]")
    axes[1].set_ylabel("|internal force| [N]\n(controller's decomposition)")
    for ax in axes[:2]:
        # Linear to 5 N, logarithmic above: a few labelled ticks, no crowded minor labels.
        ax.set_yscale("symlog", linthresh=5.0, linscale=0.5)
        ax.yaxis.set_major_locator(FixedLocator([0, 5, 10, 100]))
        ax.yaxis.set_minor_locator(NullLocator())
        ax.yaxis.set_major_formatter(ScalarFormatter())
        ax.set_ylim(bottom=0)
    axes[2].set_ylabel("|p_desired − p_object| [mm]")
    axes[2].set_xlabel("time [s]")
    axes[0].set_title("Dual-arm impedance (S3): lift, rotate 0.23 rad, lower onto the surface, push 11 mm")
    # One legend for the three panels, above them, clear of the data.
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", ncol=4, fontsize=9, bbox_to_anchor=(0.5, 0.955), title="configuration")
    fig.subplots_adjust(top=0.86)
    save(fig, out, "s3_dual_arm", tight=False)


if __name__ == "__main__":
    main(make)
