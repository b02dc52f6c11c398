"""Paper S4 §II-A: the frequency response X/X⁰ of the impedance-controlled iiwa 14 along x
for K_r = 500, 2500, 5000 N/m (H1 estimate from a 0–5.5 Hz chirp), with the identified
natural frequency and the model's second-order response."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from _common import main, run_all, save

STIFFNESSES = [500, 2500, 5000]


def make(out: Path) -> None:
    """Draw figures/s4_frf_mass.png."""
    fig, (ax_m, ax_p) = plt.subplots(2, 1, figsize=(7, 6.5), sharex=True)
    for k, r in zip(STIFFNESSES, run_all("frf-mass", [(f"k{k}", {"k_r": k}) for k in STIFFNESSES])):
        row = r.metrics["runs"][0]
        ctl = r.log["/controller/cartesian_impedance"]
        u, y = ctl["setpoint_x"], ctl["x"]
        f = np.fft.rfftfreq(len(u), 1e-3)
        h = np.fft.rfft(y) * np.conj(np.fft.rfft(u)) / np.abs(np.fft.rfft(u)) ** 2
        band = (f > 0.05) & (f <= 5.5)
        (line,) = ax_m.plot(f[band], np.abs(h[band]), label=f"K_r = {k} N/m: f_N = {row['f_n_hz']:.2f} Hz, M = {row['m_est_kg']:.2f} kg (model {row['m_model_kg']:.2f}; S4 {row['paper_m_kg']})")
        ax_p.plot(f[band], np.degrees(np.unwrap(np.angle(h[band]))), color=line.get_color())
        m = row["m_model_kg"]
        w = 2 * np.pi * f[band]
        model = k / (k - m * w**2 + 1j * 2 * 0.5 * np.sqrt(k * m) * w)
        ax_m.plot(f[band], np.abs(model), ":", color=line.get_color())
        ax_p.axvline(row["f_n_hz"], color=line.get_color(), lw=0.8, ls="--")
    ax_m.set_yscale("log")
    ax_m.set_ylabel("|X / X⁰|")
    ax_m.set_title("iiwa 14 impedance FRF along x (solid: H1 from the chirp, dotted: Λ_xx model)")
    ax_m.legend(fontsize=7)
    ax_p.axhline(-90, color="grey", lw=0.8)
    ax_p.set_ylabel("phase [deg] (−90° at f_N)")
    ax_p.set_xlabel("frequency [Hz]")
    save(fig, out, "s4_frf_mass")


if __name__ == "__main__":
    main(make)
