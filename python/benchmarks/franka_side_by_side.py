"""The 5 cm Cartesian move on one Franka server we did not write, by franky-control's
CartesianImpedanceMotion and by our S0 (`impedance robot franka`), in one run of this script.

Not a test: a measurement for EXPERIMENTS.md ("on a plant we did not write"). Both runs use
500 N/m / 50 N·m/rad, a step target 5 cm along +x of the base, and 6 s of robot time; each
starts a fresh `franka-sim` on port 1337 (libfranka, under franky, always uses it) and kills
it by PID afterwards. Metrics from each controller's own samples of its own frame, on robot
time: final error, overshoot past the goal along the move, settling time into a 5 % band
(2.5 mm).

    python python/benchmarks/franka_side_by_side.py --venv target/franka-sim-venv \
        --cli target/release/impedance

`--venv` is franka-sim's virtual environment with `franky-control==2.0.0` and
`franky-sim==1.0.4` (for the FR3 MJCF) installed in it.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from _franka_sim import franka_sim  # noqa: E402  (the tests' server helper)

PORT = 1337
MOVE = 0.05
DURATION = 6.0

FRANKY = r"""
import json, sys, threading, time
import numpy as np
from franky import Affine, CartesianImpedanceMotion, RealtimeConfig, Robot
robot = Robot("127.0.0.1", realtime_config=RealtimeConfig.Ignore)
robot.recover_from_errors()
x0 = robot.state.O_T_EE
p0 = np.array(x0.translation)
goal = p0 + np.array([%(move)r, 0.0, 0.0])
samples = []
motion = CartesianImpedanceMotion(Affine(goal, np.array(x0.quaternion)),
                                  translational_stiffness=500.0, rotational_stiffness=50.0)
motion.register_callback(lambda s, dt, rel, abs_, cmd: samples.append((rel.to_sec(), list(s.O_T_EE.translation))))
robot.move(motion, asynchronous=True)
while not samples or samples[-1][0] < %(duration)r:
    time.sleep(0.01)
robot.stop()
try:
    robot.join_motion(5.0)
except Exception as e:  # the stop ends the motion with an exception in some versions
    print("franky: " + str(e), file=sys.stderr)
print(json.dumps({"p0": p0.tolist(), "goal": goal.tolist(), "samples": samples}))
"""


def metrics(p0, goal, samples):
    import numpy as np

    p0, goal = np.asarray(p0), np.asarray(goal)
    d = (goal - p0) / np.linalg.norm(goal - p0)
    t = np.array([s[0] for s in samples])
    p = np.array([s[1] for s in samples])
    keep = t <= DURATION
    t, p = t[keep], p[keep]
    err = np.linalg.norm(p - goal, axis=1)
    outside = np.nonzero(err > 0.05 * MOVE)[0]
    settle = float("nan") if len(outside) and outside[-1] == len(t) - 1 else (t[outside[-1]] if len(outside) else 0.0)
    return {
        "final_position_error_m": float(err[-1]),
        "overshoot_m": float(max(0.0, ((p - goal) @ d).max())),
        "settling_time_s": float(settle),
        "periods": int(len(t)),
    }


def with_server(venv: Path, run):
    with franka_sim(venv / "bin" / "run-franka-sim-server", port=PORT):
        return run()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--venv", type=Path, required=True)
    ap.add_argument("--cli", type=Path, required=True)
    a = ap.parse_args()
    py = a.venv / "bin" / "python"

    def franky():
        out = subprocess.run([str(py), "-c", FRANKY % {"move": MOVE, "duration": DURATION}],
                             capture_output=True, text=True, timeout=600)
        if out.returncode != 0:
            raise RuntimeError("franky failed:\n" + out.stderr[-2000:])
        r = json.loads(out.stdout.strip().splitlines()[-1])
        return metrics(r["p0"], r["goal"], r["samples"])

    def ours():
        out = subprocess.run([str(a.cli), "robot", "franka", f"127.0.0.1:{PORT}", "--law", "cartesian",
                              "--move", f"{MOVE},0,0", "--ramp", "0", "--duration", str(DURATION),
                              "--k-t", "500", "--k-o", "50", "--json"],
                             capture_output=True, text=True, timeout=600)
        if out.returncode != 0:
            raise RuntimeError("impedance robot franka failed:\n" + out.stderr[-2000:])
        r = json.loads(out.stdout)
        return {k: r[k] if r[k] is not None else float("nan")
                for k in ("final_position_error_m", "overshoot_m", "settling_time_s", "periods")}

    rows = {"franky-control 2.0 CartesianImpedanceMotion": with_server(a.venv, franky),
            "impedance S0 (robot franka --law cartesian)": with_server(a.venv, ours)}
    print("| controller | final error [mm] | overshoot [mm] | settling (5 %) [s] | periods |")
    print("|---|---|---|---|---|")
    for name, m in rows.items():
        print(f"| {name} | {1e3 * m['final_position_error_m']:.1f} | {1e3 * m['overshoot_m']:.1f} | "
              f"{m['settling_time_s']:.2f} | {m['periods']} |")
    json.dump(rows, sys.stderr, indent=1)


if __name__ == "__main__":
    main()
