#!/usr/bin/env bash
# Side by side in one run: our core against Pinocchio's C++ (the headers and libraries inside
# the `pin` wheel from PyPI) on the same URDF, inputs and timing loop; prints ours/Pinocchio
# per algorithm. Not part of the test command (it installs pin into its own virtual
# environment and compiles Pinocchio's headers: a few minutes the first time).
#
#   benches/compare/run.sh [calls [repeats [rounds]]]      (defaults 100000 7 3)
set -euo pipefail
cd "$(dirname "$0")/../.."
CALLS="${1:-100000}" REPEATS="${2:-7}" ROUNDS="${3:-3}"
TARGET="${CARGO_TARGET_DIR:-$PWD/target}"
PY="${PYTHON:-python3}"
VENV="$TARGET/compare-venv"
[ -x "$VENV/bin/python" ] || "$PY" -m venv "$VENV"
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check "pin>=3" cmeel-eigen cmeel-urdfdom-headers
# .../cmeel.prefix/lib/pythonX.Y/site-packages/pinocchio/__init__.py -> .../cmeel.prefix
P="$("$VENV/bin/python" -c 'import pathlib, pinocchio; print(pathlib.Path(pinocchio.__file__).parents[4])')"
PIN_VERSION="$("$VENV/bin/python" -c 'import pinocchio; print(pinocchio.__version__)')"
BIN="$TARGET/compare/pinocchio_bench"
SRC=benches/compare/pinocchio_bench.cpp
mkdir -p "$TARGET/compare"
if [ ! -x "$BIN" ] || [ "$SRC" -nt "$BIN" ]; then
  echo "compiling $SRC against Pinocchio $PIN_VERSION from $P (a few minutes)" >&2
  # The wheel's libraries are built for baseline x86-64 (no -march=native: Eigen's alignment
  # must match theirs) with Pinocchio's explicit template instantiations.
  c++ -O3 -DNDEBUG -std=c++17 -I"$P/include" -I"$P/include/eigen3" -I"$P/include/urdfdom_headers" -I"$P/include/urdfdom" \
    -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION -DPINOCCHIO_WITH_URDFDOM \
    -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS \
    "$SRC" -o "$BIN" -L"$P/lib" -lpinocchio_parsers -lpinocchio_default -lurdfdom_model -lconsole_bridge -ltinyxml2 \
    -Wl,-rpath,"$P/lib"
fi
cargo build --quiet --release -p impedance-benches --example compare_ours
OURS="$TARGET/release/examples/compare_ours"
URDF=urdf/kinova_gen3.urdf
OUT="$TARGET/compare/results.txt"
: > "$OUT"
# Interleaved rounds (ours, theirs, ours, …) so both see the same machine load; the best round
# of each counts.
for r in $(seq "$ROUNDS"); do
  "$OURS" "$URDF" ee "$CALLS" "$REPEATS" 2>/dev/null | sed 's/^/ours /' >> "$OUT"
  "$BIN" "$URDF" ee "$CALLS" "$REPEATS" 2>/dev/null | sed 's/^/pin /' >> "$OUT"
done
"$VENV/bin/python" - "$OUT" "$PIN_VERSION" "$ROUNDS" <<'PY'
import sys
path, version, rounds = sys.argv[1], sys.argv[2], sys.argv[3]
best = {}
for line in open(path):
    who, name, us = line.split()
    key = (who, name)
    best[key] = min(best.get(key, float("inf")), float(us))
targets = {"fk_jacobian": None, "gravity": None, "rnea": 0.4, "crba": 0.6, "forward_dynamics": 0.5}
labels = {"fk_jacobian": "FK + frame Jacobian", "gravity": "gravity", "rnea": "RNEA", "crba": "CRBA", "forward_dynamics": "forward dynamics (ours: CRBA + Cholesky; Pinocchio: ABA)"}
print(f"Kinova Gen3 (7 DOF), Pinocchio {version} C++ from the pin wheel; best of {rounds} interleaved rounds\n")
print("| call | ours [µs] | Pinocchio [µs] | ours / Pinocchio | target | met |")
print("|---|---|---|---|---|---|")
for name, label in labels.items():
    o, p = best[("ours", name)], best[("pin", name)]
    t = targets[name]
    met = "—" if t is None else ("yes" if o / p <= t else "**no**")
    print(f"| {label} | {o:.3f} | {p:.3f} | {o / p:.2f} | {'—' if t is None else f'≤ {t}'} | {met} |")
PY
