"""Runs per second of a 200-run kinova-wall sweep (K_t × joint damping), side by side in one
process: a Python loop calling ``impedance_control.run`` one run after another, the Rust pool
on 1 and 2 threads, and Ray on a local cluster of 2 CPUs (if Ray is installed) — each on both
engines that integrate the arm (``physics="core"``, the scenario's default, and ``"rapier"``).

    python python/benchmarks/sweep_throughput.py [--repeat 2] [--physics core,rapier]

Prints a Markdown table for BENCHMARKS.md. Each row is the best of ``--repeat`` passes (the
machine is shared: the best pass is the least disturbed one). Every pass's table is checked
equal to the first of its engine (the ways of running must agree, not only be fast).
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import time
from typing import Callable, Dict, List, Optional, Tuple

import impedance_control as imp

GRID = {"k_t": "100:595:5", "joint_damping": [2, 5]}  # 100 × 2 = 200 runs


def python_loop(physics: str) -> List[Dict[str, object]]:
    rows = []
    for k in range(100, 600, 5):
        for d in (2, 5):
            m = imp.run("kinova-wall", log=False, seed=0, physics=physics, k_t=k, joint_damping=d).metrics
            rows.append({"k_t": float(k), "joint_damping": float(d), "max_contact_force_n": m["max_contact_force_n"]})
    return rows


def rows_of(t: imp.SweepTable) -> List[Dict[str, object]]:
    return [{"k_t": r["k_t"], "joint_damping": r["joint_damping"], "max_contact_force_n": r["max_contact_force_n"]} for r in t.rows]


def loop_of(physics: str) -> Callable[[], List[Dict[str, object]]]:
    return lambda: python_loop(physics)


def sweep_of(physics: str, backend: str, jobs: Optional[int]) -> Callable[[], List[Dict[str, object]]]:
    return lambda: rows_of(imp.sweep("kinova-wall", GRID, backend=backend, jobs=jobs, physics=physics))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--physics", default="core,rapier", help="the engines, comma-separated")
    args = parser.parse_args()
    engines = [p.strip() for p in args.physics.split(",")]
    cases: List[Tuple[str, str, Callable[[], List[Dict[str, object]]]]] = []
    try:
        import ray

        ray.init(num_cpus=2, include_dashboard=False, logging_level=logging.ERROR, log_to_driver=False)
        have_ray = True
    except ImportError:
        print("(Ray is not installed: its rows are left out)")
        have_ray = False
    for physics in engines:
        cases += [
            ("Python loop of `imp.run` (one core)", physics, loop_of(physics)),
            ("`imp.sweep`, threads, jobs=1", physics, sweep_of(physics, "threads", 1)),
            ("`imp.sweep`, threads, jobs=2", physics, sweep_of(physics, "threads", 2)),
        ]
        if have_ray:
            cases.append(("`imp.sweep`, Ray, local cluster of 2 CPUs", physics, sweep_of(physics, "ray", None)))
    best: Dict[Tuple[str, str], float] = {}
    reference: Dict[str, str] = {}
    for _ in range(args.repeat):
        for name, physics, f in cases:
            t0 = time.perf_counter()
            rows = f()
            dt = time.perf_counter() - t0
            best[(name, physics)] = min(best.get((name, physics), float("inf")), dt)
            text = json.dumps(rows, sort_keys=True)
            reference.setdefault(physics, text)
            assert text == reference[physics], f"{name} ({physics}): a different table"
    cores = os.cpu_count()
    print(f"200 kinova-wall runs (6 s simulated each), {cores} cores; best of {args.repeat} passes\n")
    print("| engine | how | time [s] | runs/s | vs the Python loop | vs 1 thread | vs Rapier |")
    print("|---|---|---|---|---|---|---|")
    for name, physics, _ in cases:
        s = best[(name, physics)]
        loop = best[(cases[0][0], physics)]
        one = best[(cases[1][0], physics)]
        rapier = best.get((name, "rapier"))
        vs = "—" if rapier is None or physics == "rapier" else f"{rapier / s:.2f}×"
        print(f"| {physics} | {name} | {s:.2f} | {200 / s:.1f} | {loop / s:.2f}× | {one / s:.2f}× | {vs} |")


if __name__ == "__main__":
    main()
