"""Your own simulation in five steps: a robot, a floor, a law, a run, a plot.

    python python/examples/custom_sim.py [--out custom_sim.png] [--seconds 3]

The Franka Panda (another robot: change ROBOT, and place the floor under its tool: the Gen3's
ready pose points the tool forward, the UR5's and the iiwa's probes reach 4 cm below their
`ee` frame, which `add_surface` reports as a collider starting inside the floor) starts at its
ready pose; a floor 2 cm under its end effector (pushing the
end-effector link's colliders only); S0's Cartesian impedance pulling the tool 3 cm down, i.e.
1 cm into the floor; 3 s at 1 kHz; then the contact report and a plot of the force and the
tool's height. At rest the law's spring and the floor are two springs in series, so the steady
force is k_t k_floor / (k_t + k_floor) × 1 cm (printed beside the measured one). Explained in
docs/custom-sim.md.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

import impedance_control as imp

ROBOT = "franka_panda"
K_T, K_O = 500.0, 40.0  # law stiffness [N/m], [N·m/rad]
K_FLOOR, C_FLOOR = 2000.0, 20.0  # floor [N/m], [N·s/m]
GAP, DEPTH = 0.02, 0.03  # floor under the tool [m]; how far down the target is [m]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=Path("custom_sim.png"))
    parser.add_argument("--seconds", type=float, default=3.0)
    args = parser.parse_args()

    # 1. A robot: a built-in one starts at its ready pose (Sim(..., q0=...) for your own).
    sim = imp.Sim(ROBOT, dt=1e-3)
    x_we = sim.state()["ee_pose"]
    print(f"{ROBOT}: end effector at {np.round(x_we[:3, 3], 3)} m; links with colliders: {sim.collider_links()}")

    # 2. A floor 2 cm under the end effector that pushes the end-effector link only (without
    #    `pushes` it pushes every link; a collider starting deep inside it is an error).
    tool_link = sim.collider_links()[-1]
    floor_point = x_we[:3, 3] - [0.0, 0.0, GAP]
    sim.add_surface(point=floor_point, normal=[0, 0, 1], stiffness=K_FLOOR, damping=C_FLOOR, half_size=0.3, pushes=[tool_link], name="floor")

    # 3. A law: S0's Cartesian impedance, its target 3 cm below the start (1 cm into the floor).
    law = imp.CartesianImpedance(sim.model, k_t=K_T, k_o=K_O, joint_damping=3.0)
    target = x_we.copy()
    target[2, 3] -= DEPTH

    # 4. A run: in Rust, every period recorded.
    steps = int(round(args.seconds / sim.dt))
    rec = sim.run(law, steps, target=target)
    contact = sim.state()["contacts"][0]
    expected = K_T * K_FLOOR / (K_T + K_FLOOR) * (DEPTH - GAP)
    print(f"floor: normal force {contact['normal_force']:.3f} N at {np.round(contact['point'], 4)} m, "
          f"penetration {contact['penetration'] * 1e3:.2f} mm; two springs in series: {expected:.3f} N")
    for c in contact["colliders"]:
        print(f"  through {c['link']}: {np.round(c['force'], 3)} N at {np.round(c['point'], 4)} m")

    # 5. A plot.
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (pip install 'impedance-control[figures]'): no plot", file=sys.stderr)
        return 0
    fig, (ax_f, ax_z) = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
    ax_f.plot(rec["t"], -rec["contact_force"][:, 2], label="floor normal force")
    ax_f.axhline(expected, ls=":", c="k", label="series springs")
    ax_f.set_ylabel("force [N]")
    ax_f.legend()
    ax_z.plot(rec["t"], rec["ee_position"][:, 2] * 1e3, label="tool height")
    ax_z.axhline(floor_point[2] * 1e3, ls="--", c="tab:orange", label="floor")
    ax_z.axhline(target[2, 3] * 1e3, ls=":", c="k", label="target")
    ax_z.set_xlabel("t [s]")
    ax_z.set_ylabel("z [mm]")
    ax_z.legend()
    fig.suptitle(f"{ROBOT}: Cartesian impedance pressing a floor")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"plot: {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
