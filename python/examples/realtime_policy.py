"""A Python "policy" at 20 Hz steering paper S0's target while a Rust thread runs the law and
the simulator at 1 kHz (impedance_control.RealtimeLoop), and what Python's own load does to the loop.

The loop is run twice for the same time: once with Python idle between policy ticks, once
with the policy allocating heavily (lists, dicts, numpy arrays, garbage collections). It
prints the period jitter |period − 1 ms| (p50, p99, max), how late periods started, the
missed deadlines, and how far the tip was from its target. The loop never takes the GIL, so
the two rows should look alike; this machine is shared, so the numbers vary run to run.

    python python/examples/realtime_policy.py [--seconds 5] [--rate 20]
"""

from __future__ import annotations

import argparse
import gc
import time

import numpy as np

import impedance_control


def busy_allocating(until: float) -> int:
    """Allocate garbage until `until` (perf_counter seconds); returns how many objects."""
    made = 0
    while time.perf_counter() < until:
        junk = [{"i": i, "v": [float(i)] * 8} for i in range(2000)]
        arrays = [np.random.standard_normal(256) for _ in range(50)]
        made += len(junk) + len(arrays)
        if made % 40_000 < 2050:
            gc.collect()
    return made


def run(seconds: float, rate: float, load: bool) -> dict:
    """One session of `seconds` with the policy at `rate` Hz; the loop's statistics."""
    errors = []
    made = 0
    with impedance_control.RealtimeLoop(paced=True) as loop:
        home = loop.home
        start = time.perf_counter()
        tick = 0
        while (now := time.perf_counter()) - start < seconds:
            phase = 2 * np.pi * 0.5 * (now - start)  # a 3 cm circle every 2 s
            target = home.copy()
            target[1, 3] += 0.03 * np.sin(phase)
            target[2, 3] += 0.03 * (np.cos(phase) - 1.0)
            loop.set_target(target)
            t = loop.telemetry()
            errors.append(np.linalg.norm(t["tip_position"] - t["target_position"]))
            tick += 1
            next_tick = start + tick / rate
            if load:
                made += busy_allocating(next_tick)
            else:
                time.sleep(max(0.0, next_tick - time.perf_counter()))
        stats = loop.stop()
    stats["tracking_error_mm"] = 1e3 * float(np.median(errors)) if errors else float("nan")
    stats["objects"] = made
    stats["policy_ticks"] = tick
    return stats


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=5.0, help="each session [s]")
    parser.add_argument("--rate", type=float, default=20.0, help="policy rate [Hz]")
    a = parser.parse_args(argv)
    if not (a.seconds > 0 and a.rate > 0):
        parser.error("--seconds and --rate must be positive")
    rows = [("idle Python", run(a.seconds, a.rate, load=False)),
            ("allocating Python", run(a.seconds, a.rate, load=True))]
    print(f"1 kHz loop in Rust, policy at {a.rate:g} Hz in Python, {a.seconds:g} s each")
    print(f"{'Python between ticks':<22} {'periods':>8} {'jitter p50':>11} {'p99':>8} {'max':>8}"
          f" {'late p99':>9} {'missed':>7} {'track mm':>9} {'objects':>10}")
    for name, s in rows:
        j, late = s["period_jitter_us"], s["lateness_us"]
        print(f"{name:<22} {s['steps']:>8} {j['p50']:>9.0f}us {j['p99']:>6.0f}us {j['max']:>6.0f}us"
              f" {late['p99']:>7.0f}us {s['missed_deadlines']:>7} {s['tracking_error_mm']:>9.2f}"
              f" {s['objects']:>10}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
