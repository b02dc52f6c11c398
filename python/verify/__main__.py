"""``python -m verify`` (from ``python/``): run every scenario of the summary table with
``--out-dir``, recompute each number from the logs alone, check every run against its
manifest entry and the summary table of EXPERIMENTS.md against the logs.

    cd python && python -m verify                      # run, recompute, check (≈ 40 s on 2 cores)
    python -m verify --logs /tmp/logs --keep           # keep the logs for a look
    python -m verify --logs /tmp/logs --reuse          # recompute from logs already there

The runs log only the topics the recomputation reads (``recompute.TOPICS``; 0.55 GB instead
of 4.1 GB; ``--all-topics`` logs every topic, for a look in Foxglove). Each folder is removed
once it is recomputed, unless ``--logs`` or ``--keep`` asks to keep it.

Exit status 0 when everything agrees, 1 with a list of what does not.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Dict, List, Optional, Tuple

from . import recompute, summary

REPO = Path(__file__).resolve().parents[2]


def find_cli(given: str | None) -> str:
    for c in (given, os.environ.get("IMPEDANCE_CLI"), str(REPO / "target" / "release" / "impedance"), shutil.which("impedance")):
        if c and Path(c).exists():
            return c
    sys.exit("verify: no `impedance` CLI found (build it: cargo build --release -p impedance-cli; or --cli PATH)")


def run_folder(cli: str, logs: Path, folder: str, all_topics: bool = False) -> None:
    out = logs / folder
    if out.exists():
        shutil.rmtree(out)
    cmd = [cli, "run", *summary.folder_args(folder), "--out-dir", str(out)]
    if not all_topics:
        cmd += ["--topics", ",".join(recompute.TOPICS[folder.partition("@")[0]])]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({done.returncode}): {done.stderr.strip()}")


# Relative tolerance of the run check: the manifest rounds to 6 significant digits. The
# object's orientation error averages one sample fewer here: the desired pose of the last
# instant is never logged (the run ends before the controller sees it).
RUN_TOLERANCE = {"object_orientation_error_rad": 1e-3}


def check_runs(folder: Path, scenario: str) -> List[str]:
    """Each run's recomputed quantities against the metrics its manifest entry lists."""
    problems = []
    for r in recompute.manifest(folder)["runs"]:
        got = recompute.PER_RUN[scenario](folder, r["id"])
        for k, v in got.items():
            if k not in r["metrics"]:
                continue
            m = float(r["metrics"][k])
            if abs(v - m) > RUN_TOLERANCE.get(k, 6e-6) * max(abs(m), 1e-9) + 1e-12:
                problems.append(f"{folder.name}/{r['id']}: {k} = {v:.9g} from the log, {m:.9g} in the manifest")
    return problems


def recompute_folder(folder: Path, remove: bool = False) -> Tuple[Dict[str, float], List[str]]:
    """One output folder's summary quantities and its run check; the folder is removed after
    (``remove``), so the logs on disk are those of the folders still being recomputed."""
    scenario = folder.name.partition("@")[0]
    print(f"verify: recomputing {folder.name} from its logs", flush=True)
    try:
        return recompute.SCENARIOS[scenario](folder), check_runs(folder, scenario)
    finally:
        if remove:
            shutil.rmtree(folder, ignore_errors=True)


def verify_folder(cli: Optional[str], logs: Path, folder: str, all_topics: bool, remove: bool) -> Tuple[Dict[str, float], List[str]]:
    """Run one output folder's scenario (unless ``cli`` is ``None``: reuse its logs), then
    recompute it (and remove it, ``remove``): each worker runs a folder and recomputes it while
    the other runs the next."""
    if cli is not None:
        run_folder(cli, logs, folder, all_topics)
    return recompute_folder(logs / folder, remove)


def main(argv: List[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m verify", description=__doc__.split("\n\n")[0])
    ap.add_argument("--cli", help="the impedance binary (default: $IMPEDANCE_CLI, target/release, PATH)")
    ap.add_argument("--logs", type=Path, help="folder for the scenarios' output folders (default: a temporary one)")
    ap.add_argument("--reuse", action="store_true", help="recompute from the output folders already in --logs")
    ap.add_argument("--keep", action="store_true", help="keep the logs")
    ap.add_argument("--all-topics", action="store_true", help="log every topic, not only those the recomputation reads")
    ap.add_argument("--doc", type=Path, default=REPO / "EXPERIMENTS.md", help="the document whose summary table is checked")
    ap.add_argument("--jobs", type=int, default=2, help="scenarios run at once (default 2)")
    args = ap.parse_args(argv)
    logs = args.logs or Path(tempfile.mkdtemp(prefix="impedance-verify-"))
    logs.mkdir(parents=True, exist_ok=True)
    try:
        cli = None if args.reuse else find_cli(args.cli)
        if cli is not None:
            print(f"verify: running {len(summary.FOLDERS)} scenario set-ups into {logs}", flush=True)
        results: Dict[str, Dict[str, float]] = {}
        problems: List[str] = []
        remove = not args.keep and not args.reuse and args.logs is None
        n = len(summary.FOLDERS)
        with ProcessPoolExecutor(max_workers=max(1, args.jobs)) as pool:
            done = pool.map(verify_folder, [cli] * n, [logs] * n, summary.FOLDERS, [args.all_topics] * n, [remove] * n)
            for folder, (quantities, found) in zip(summary.FOLDERS, done):
                results[folder] = quantities
                problems += found
        print("\nrecomputed from the logs:")
        for line in summary.render(results):
            print("  " + line)
        problems += summary.check(args.doc, results)
        if problems:
            print(f"\n{len(problems)} disagreement(s):")
            for p in problems:
                print("  " + p)
            return 1
        print(f"\nevery run agrees with its manifest; every summary row of {args.doc.name} agrees with the logs")
        return 0
    except recompute.VerifyError as e:
        print(f"verify: {e}", file=sys.stderr)
        return 2
    finally:
        if not args.keep and not args.reuse and args.logs is None:
            shutil.rmtree(logs, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
