"""Per-call cost from Python: our bindings vs Pinocchio's on the same calls (forward
kinematics of the end effector, its Jacobian, gravity, RNEA, CRBA), and a simulation loop
stepped from Python vs stepped in Rust.

Both libraries get a fresh configuration on every call (cycling through 1000 random ones),
so neither profits from a cache. Each figure is the best of 7 repeats of N calls.

    python python/benchmarks/compare_pinocchio.py [--robot kinova_gen3] [--calls 20000]
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from pathlib import Path
from typing import Callable, Dict, List

import numpy as np

import impedance_control as imp

REPO = Path(__file__).resolve().parents[2]


def best_of(fn: Callable[[int], None], calls: int, repeats: int = 7) -> float:
    """Best time per call [µs] over `repeats` runs of `calls` calls."""
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn(calls)
        best = min(best, (time.perf_counter() - t0) / calls)
    return best * 1e6


def to_pin_q(pm: object, q: np.ndarray) -> np.ndarray:
    out: List[float] = []
    for j in pm.joints[1:]:  # type: ignore[attr-defined]
        out += [np.cos(q[j.idx_v]), np.sin(q[j.idx_v])] if j.nq == 2 else [q[j.idx_v]]
    return np.array(out)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--robot", default="kinova_gen3")
    parser.add_argument("--calls", type=int, default=20000)
    parser.add_argument("--steps", type=int, default=5000, help="simulation steps of the loop comparison")
    parser.add_argument("--json", type=Path, help="also write the numbers here")
    args = parser.parse_args()
    import pinocchio as pin

    urdf = REPO / "urdf" / f"{args.robot}.urdf"
    ours = imp.Model.from_urdf(urdf, ee_frame="ee")
    pm = pin.buildModelFromUrdf(str(urdf))
    pd = pm.createData()
    fid = pm.getFrameId("ee")
    rng = np.random.default_rng(0)
    n = 1000
    qs = [rng.uniform(-np.pi, np.pi, ours.nv) for _ in range(n)]
    vs = [rng.uniform(-1, 1, ours.nv) for _ in range(n)]
    qps = [to_pin_q(pm, q) for q in qs]
    lwa = pin.LOCAL_WORLD_ALIGNED

    def loop(f: Callable[[int], None]) -> Callable[[int], None]:
        return f

    cases: Dict[str, Dict[str, Callable[[int], None]]] = {
        "forward kinematics (ee pose)": {
            "impedance": lambda c: [ours.forward_kinematics(qs[i % n]) for i in range(c)] and None,
            "pinocchio": lambda c: [(pin.framesForwardKinematics(pm, pd, qps[i % n]), pd.oMf[fid].homogeneous) for i in range(c)] and None,
        },
        "frame Jacobian (6 × nv)": {
            "impedance": lambda c: [ours.jacobian(qs[i % n]) for i in range(c)] and None,
            "pinocchio": lambda c: [pin.computeFrameJacobian(pm, pd, qps[i % n], fid, lwa) for i in range(c)] and None,
        },
        "gravity g(q)": {
            "impedance": lambda c: [ours.gravity(qs[i % n]) for i in range(c)] and None,
            "pinocchio": lambda c: [pin.computeGeneralizedGravity(pm, pd, qps[i % n]) for i in range(c)] and None,
        },
        "RNEA τ(q, q̇, q̈)": {
            "impedance": lambda c: [ours.rnea(qs[i % n], vs[i % n], vs[(i + 1) % n]) for i in range(c)] and None,
            "pinocchio": lambda c: [pin.rnea(pm, pd, qps[i % n], vs[i % n], vs[(i + 1) % n]) for i in range(c)] and None,
        },
        "CRBA M(q)": {
            "impedance": lambda c: [ours.mass_matrix(qs[i % n]) for i in range(c)] and None,
            "pinocchio": lambda c: [pin.crba(pm, pd, qps[i % n]) for i in range(c)] and None,
        },
    }
    results: Dict[str, Dict[str, float]] = {}
    # An empty call through each binding layer: what Python costs before any work.
    results["empty call (nv property / model.nq)"] = {
        "impedance": best_of(lambda c: [ours.nv for _ in range(c)] and None, args.calls),
        "pinocchio": best_of(lambda c: [pm.nq for _ in range(c)] and None, args.calls),
    }
    for name, impls in cases.items():
        results[name] = {k: best_of(f, args.calls) for k, f in impls.items()}

    # A control loop: Gen3 Cartesian impedance against a skin, stepped from Python vs in Rust.
    q_home = np.deg2rad([0.0, 15.0, 180.0, -130.0, 0.0, 55.0, 90.0])

    def make() -> tuple:
        sim = imp.Sim("kinova_gen3", q0=q_home, solver_iterations=1)
        m = sim.model
        x = m.forward_kinematics(q_home)
        sim.add_surface(point=x[:3, 3] + [0.05, 0, 0], normal=[-1.0, 0, 0], stiffness=500.0, damping=0.1)
        target = x.copy()
        target[0, 3] += 0.1
        return sim, imp.CartesianImpedance(m, k_t=125.0, k_o=10.0, joint_damping=5.0), target

    sim, ctl, target = make()
    t0 = time.perf_counter()
    for _ in range(args.steps):
        s = sim.state()
        sim.step(ctl.update(s["q"], s["qd"], target, dt=sim.dt, wrench=s["wrist"]).tau)
    py_loop = (time.perf_counter() - t0) / args.steps * 1e6
    sim, ctl, target = make()
    t0 = time.perf_counter()
    sim.run(ctl, args.steps, target=target)
    rust_loop = (time.perf_counter() - t0) / args.steps * 1e6

    print(f"Robot {args.robot} (nv = {ours.nv}); Python {platform.python_version()}, pinocchio {pin.__version__}, impedance {imp.__version__}")
    print(f"best of 7 × {args.calls} calls, µs per call\n")
    print("| call | impedance [µs] | pinocchio [µs] | ratio |")
    print("|---|---|---|---|")
    for name, r in results.items():
        print(f"| {name} | {r['impedance']:.3f} | {r['pinocchio']:.3f} | {r['impedance'] / r['pinocchio']:.2f} |")
    print(f"\nSimulation loop (Gen3, S0 impedance, skin contact), µs per 1 ms step over {args.steps} steps:")
    print(f"| stepped from Python (state + update + step) | {py_loop:.1f} |")
    print(f"| stepped in Rust (`Sim.run`) | {rust_loop:.1f} |")
    if args.json:
        args.json.write_text(json.dumps({"calls": results, "loop_python_us": py_loop, "loop_rust_us": rust_loop}, indent=2))


if __name__ == "__main__":
    main()
