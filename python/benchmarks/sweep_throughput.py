"""Runs per second of a 200-run kinova-wall sweep (K_t × joint damping), side by side in one
process: a Python loop calling ``impedance_control.run`` one run after another, the Rust pool
on 1 and 2 threads, and Ray on a local cluster of 2 CPUs (if Ray is installed).

    python python/benchmarks/sweep_throughput.py [--repeat 2]

Prints a Markdown table for BENCHMARKS.md. Each row is the best of ``--repeat`` passes (the
machine is shared: the best pass is the least disturbed one). Every pass's table is checked
equal to the first (the backends must agree, not only be fast).
"""

from __future__ import annotations

import argparse
import json
import os
import time
from typing import Callable, Dict, List, Tuple

import impedance_control as imp

GRID = {"k_t": "100:595:5", "joint_damping": [2, 5]}  # 100 × 2 = 200 runs


def python_loop() -> List[Dict[str, object]]:
    rows = []
    for k in range(100, 600, 5):
        for d in (2, 5):
            m = imp.run("kinova-wall", log=False, seed=0, k_t=k, joint_damping=d).metrics
            rows.append({"k_t": float(k), "joint_damping": float(d), "max_contact_force_n": m["max_contact_force_n"]})
    return rows


def rows_of(t: imp.SweepTable) -> List[Dict[str, object]]:
    return [{"k_t": r["k_t"], "joint_damping": r["joint_damping"], "max_contact_force_n": r["max_contact_force_n"]} for r in t.rows]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=2)
    args = parser.parse_args()
    cases: List[Tuple[str, Callable[[], List[Dict[str, object]]]]] = [
        ("Python loop of `imp.run` (one core)", python_loop),
        ("`imp.sweep`, threads, jobs=1", lambda: rows_of(imp.sweep("kinova-wall", GRID, jobs=1))),
        ("`imp.sweep`, threads, jobs=2", lambda: rows_of(imp.sweep("kinova-wall", GRID, jobs=2))),
    ]
    try:
        import ray

        ray.init(num_cpus=2, include_dashboard=False, logging_level="ERROR", log_to_driver=False)
        cases.append(("`imp.sweep`, Ray, local cluster of 2 CPUs", lambda: rows_of(imp.sweep("kinova-wall", GRID, backend="ray"))))
    except ImportError:
        print("(Ray is not installed: its row is left out)")
    best: Dict[str, float] = {}
    reference = None
    for _ in range(args.repeat):
        for name, f in cases:
            t0 = time.perf_counter()
            rows = f()
            dt = time.perf_counter() - t0
            best[name] = min(best.get(name, float("inf")), dt)
            text = json.dumps(rows, sort_keys=True)
            reference = reference or text
            assert text == reference, f"{name}: a different table"
    cores = os.cpu_count()
    print(f"200 kinova-wall runs (6 s simulated each), {cores} cores; best of {args.repeat} passes\n")
    print("| how | time [s] | runs/s | vs the Python loop | vs 1 thread |")
    print("|---|---|---|---|---|")
    loop = best[cases[0][0]]
    one = best[cases[1][0]]
    for name, _ in cases:
        s = best[name]
        print(f"| {name} | {s:.2f} | {200 / s:.1f} | {loop / s:.2f}× | {one / s:.2f}× |")


if __name__ == "__main__":
    main()
