#!/usr/bin/env bash
# Side by side in one run: one control period of our simulator (both backends) against
# MuJoCo's mj_step of the same Gen3 (from our URDF, armature included; MuJoCo from the `mujoco`
# wheel, its libmujoco and headers), in free space and with a penalty-like skin contact.
# Prints the table of BENCHMARKS.md ("Simulator"). Not part of the test command.
#
#   benches/compare/mujoco.sh [calls [repeats [rounds]]]      (defaults 20000 5 3)
set -euo pipefail
cd "$(dirname "$0")/../.."
CALLS="${1:-20000}" REPEATS="${2:-5}" ROUNDS="${3:-3}"
TARGET="${CARGO_TARGET_DIR:-$PWD/target}"
PY="${PYTHON:-python3}"
MUJOCO_VERSION=4.2.0
VENV="$TARGET/compare-mujoco-venv"
[ -x "$VENV/bin/python" ] || "$PY" -m venv "$VENV"
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check "mujoco==$MUJOCO_VERSION"
M="$("$VENV/bin/python" -c 'import pathlib, mujoco; print(pathlib.Path(mujoco.__file__).parent)')"
OUTDIR="$TARGET/compare"
mkdir -p "$OUTDIR"
"$VENV/bin/python" benches/compare/mujoco_model.py urdf/kinova_gen3.urdf "$OUTDIR"
BIN="$OUTDIR/mujoco_bench"
SRC=benches/compare/mujoco_bench.c
if [ ! -x "$BIN" ] || [ "$SRC" -nt "$BIN" ]; then
  cc -O2 -std=c11 -D_POSIX_C_SOURCE=200809L -I"$M/include" "$SRC" -o "$BIN" \
    "$M/libmujoco.so.$MUJOCO_VERSION" -Wl,-rpath,"$M" -lm
fi
cargo build --quiet --release -p impedance-benches --example sim_period
OURS="$TARGET/release/examples/sim_period"
OUT="$OUTDIR/mujoco_results.txt"
: > "$OUT"
# Interleaved rounds (ours, MuJoCo, ours, …) so both see the same machine load; the best round
# of each counts.
for r in $(seq "$ROUNDS"); do
  "$OURS" "$CALLS" "$REPEATS" >> "$OUT"
  "$BIN" "$OUTDIR/gen3_free.xml" free "$CALLS" "$REPEATS" >> "$OUT"
  "$BIN" "$OUTDIR/gen3_skin.xml" skin "$CALLS" "$REPEATS" >> "$OUT"
done
"$VENV/bin/python" - "$OUT" "$MUJOCO_VERSION" "$ROUNDS" <<'PY'
import sys
path, version, rounds = sys.argv[1], sys.argv[2], sys.argv[3]
best = {}
for line in open(path):
    name, us = line.split()
    best[name] = min(best.get(name, float("inf")), float(us))
print(f"Kinova Gen3 (7 DOF, armature), 1 ms; MuJoCo {version} from the mujoco wheel; best of {rounds} interleaved rounds [µs]\n")
print("| scene | MuJoCo mj_step | core: step | core: period (sense + S0 + step) | Rapier (1 iteration): step | Rapier: period | core period / mj_step | target ≤ 1 |")
print("|---|---|---|---|---|---|---|---|")
for place, label in (("free", "free space"), ("skin", "pressing the skin")):
    mj = best[f"mujoco_{place}_step"]
    cs, cp = best[f"core_{place}_step"], best[f"core_{place}_period"]
    rs, rp = best[f"rapier_{place}_step"], best[f"rapier_{place}_period"]
    met = "met" if cp <= mj else "**missed**"
    print(f"| {label} | {mj:.2f} | {cs:.2f} | {cp:.2f} | {rs:.2f} | {rp:.2f} | {cp / mj:.2f} | {met} |")
PY
