"""Every number of EXPERIMENTS.md's summary table, recomputed from a scenario's output folder
(``impedance run <scenario> --out-dir DIR``): the MCAP logs of its runs, read with our own
reader, and the manifest's parameters — never the metrics the scenario computed.

Each ``<scenario>(folder)`` function returns ``{quantity: value}``; ``per_run(folder)`` gives,
per run id, the quantities the manifest also lists for that run, so each run can be checked.
The definitions follow EXPERIMENTS.md (written out again here from the text, in numpy).
"""

from __future__ import annotations

import functools
import json
from pathlib import Path
from typing import Any, Callable, Dict, List, Tuple, Union

import numpy as np

from .mcap_reader import Message, by_topic, read_messages

Folder = Path
Quantities = Dict[str, float]


class VerifyError(Exception):
    """An output folder that cannot be checked: a missing, unreadable or malformed manifest."""


def manifest(folder: Folder) -> Dict[str, Any]:
    """The folder's manifest.json (an object with ``runs`` and ``parameters``).

    Raises :class:`VerifyError` when it is missing, not JSON, or not of that shape."""
    path = folder / "manifest.json"
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except (OSError, UnicodeDecodeError, ValueError) as e:
        raise VerifyError(f"{path}: cannot be read as JSON ({e})") from None
    runs = data.get("runs") if isinstance(data, dict) else None
    if not (isinstance(runs, list) and all(isinstance(r, dict) and "id" in r for r in runs) and isinstance(data.get("parameters"), dict)):
        raise VerifyError(f"{path}: not a manifest (expected an object with `runs`, each with an `id`, and `parameters`)")
    checked: Dict[str, Any] = data
    return checked


def run_params(folder: Folder, run_id: str) -> Dict[str, Any]:
    """The parameters the manifest gives for run ``run_id``."""
    for r in manifest(folder)["runs"]:
        if r["id"] == run_id:
            return dict(r["parameters"])
    raise KeyError(f"{folder}: no run `{run_id}` in the manifest")


def _once(run: Callable[..., Quantities]) -> Callable[..., Quantities]:
    """One recomputation per run and process: a scenario's numbers and the check of its runs
    against the manifest read the same log once (each caller gets its own copy)."""
    cached = functools.lru_cache(maxsize=None)(run)

    @functools.wraps(run)
    def once(*args: Any) -> Quantities:
        return dict(cached(*args))

    return once


def _within(topic: str, name: str) -> bool:
    """``topic`` is ``name`` or below it (as ``impedance run --topics`` reads its list)."""
    return topic == name or topic.startswith(name + "/")


def topics(folder: Folder, run_id: str, names: List[str]) -> Dict[str, List[Message]]:
    """The messages of ``names`` in run ``run_id``'s log (each list in file order).

    Raises ``ValueError`` for a name the folder's logs do not record (its manifest's
    ``topics``): an empty list would look like a run without such messages."""
    recorded = manifest(folder).get("topics")
    if recorded is not None:
        missing = [n for n in names if not any(_within(n, r) for r in recorded)]
        if missing:
            raise ValueError(f"{folder.name}: its logs record only {recorded}, not {missing} (see TOPICS)")
    got = by_topic(read_messages(folder / f"{run_id}.mcap", names))
    return {n: got.get(n, []) for n in names}


def series(msgs: List[Message], get: Callable[[Dict[str, Any]], float]) -> Tuple[np.ndarray, np.ndarray]:
    """``(t [s], value)`` arrays of one field over a topic."""
    t = np.array([m.ns for m in msgs], dtype=np.int64)
    v = np.array([get(m.data) for m in msgs], dtype=float)
    return t * 1e-9, v


def after_steps(t: np.ndarray, v: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """Drop the initial sample (t = 0): the scenarios sample the state after each step."""
    keep = t > 0.0
    return t[keep], v[keep]


def mean_from(t: np.ndarray, v: np.ndarray, t0: float) -> float:
    sel = t >= t0 - 1e-9
    return float(np.mean(v[sel]))


# ----------------------------------------------------------------------------- one-dof


@_once
def one_dof_run(folder: Folder, run_id: str) -> Quantities:
    """RMS of the error x_d − x over the run; its standard deviation after t = 2 s."""
    p = manifest(folder)["parameters"]
    js = topics(folder, run_id, ["/joint_states"])["/joint_states"]
    t, x = after_steps(*series(js, lambda d: d["q"][0]))
    x_d = np.where(t >= 0.5 - 1e-12, p["step"], 0.0)
    e = x_d - x
    late = e[t >= 2.0 - 1e-9]
    return {
        "rms_error_m": float(np.sqrt(np.mean(e * e))),
        "oscillation_amplitude_m": float(np.sqrt(np.mean((late - late.mean()) ** 2))),
    }


def one_dof(folder: Folder) -> Quantities:
    p = manifest(folder)["parameters"]
    rms = [one_dof_run(folder, f"k_c_sweep-{_num(k)}")["rms_error_m"] for k in p["k_c_sweep"]]
    vib = [
        one_dof_run(folder, f"d_c_sweep-{_num(d)}")["oscillation_amplitude_m"] for d in p["d_c_sweep"]
    ]
    return {
        "rms_error_decreasing_in_kc": float(all(b < a for a, b in zip(rms, rms[1:]))),
        "vibration_increasing_as_dc_decreases": float(all(b > a for a, b in zip(vib, vib[1:]))),
        **{f"rms_error_kc={_num(k)}_m": r for k, r in zip(p["k_c_sweep"], rms)},
        **{f"vibration_dc={_num(d)}_m": v for d, v in zip(p["d_c_sweep"], vib)},
    }


def _num(x: float) -> str:
    """A number as Rust's `{}` prints an f64 (25.0 → 25, 1.25 → 1.25)."""
    return str(int(x)) if float(x).is_integer() else repr(float(x))


# ------------------------------------------------------------------------- kinova-wall


@_once
def kinova_wall_run(folder: Folder, run_id: str = "main") -> Quantities:
    """Peak and steady (last 0.5 s) contact force and penetration; F = k·δ checked with δ from
    the tip's logged pose and the wall's logged plane."""
    got = topics(folder, run_id, ["/wrench/contact", "/ee/pose", "/scene/elements"])
    wall = got["/scene/elements"][0].data
    t, f = series(got["/wrench/contact"], lambda d: d["normal_force"])
    _, depth = series(got["/wrench/contact"], lambda d: d["penetration"])
    tp, px = after_steps(*series(got["/ee/pose"], lambda d: d["position"][0]))
    _, py = after_steps(*series(got["/ee/pose"], lambda d: d["position"][1]))
    _, pz = after_steps(*series(got["/ee/pose"], lambda d: d["position"][2]))
    n, w = np.array(wall["normal"]), np.array(wall["point"])
    tip = np.stack([px, py, pz], axis=1)
    depth_pose = np.maximum(-((tip - w) @ n), 0.0)
    t_end = t[-1]
    f_ss = mean_from(t, f, t_end - 0.5)
    d_pose = mean_from(tp, depth_pose, t_end - 0.5)
    return {
        "max_contact_force_n": float(f.max()),
        "steady_contact_force_n": f_ss,
        "steady_penetration_m": mean_from(t, depth, t_end - 0.5),
        "steady_penetration_from_pose_m": d_pose,
        "force_model_residual_pct": 100.0 * abs(f_ss - wall["stiffness"] * d_pose) / f_ss,
    }


def kinova_wall(folder: Folder) -> Quantities:
    return kinova_wall_run(folder, "main")  # the run id as the run check passes it: one recomputation


# ------------------------------------------------------------------------ ur5-tracking


@_once
def ur5_tracking_run(folder: Folder, run_id: str = "main") -> Quantities:
    """Largest |p_d − p| over the free-space phase (t ≤ 6 s), pairing /ee/target and /ee/pose
    by their stamps; the wrist's ideal contact force and the plate's over the last 2 s."""
    p = manifest(folder)["parameters"]
    got = topics(folder, run_id, ["/ee/pose", "/ee/target", "/wrench/ideal_contact", "/wrench/contact", "/wrench/flange"])
    pose = {m.ns: np.array(m.data["position"]) for m in got["/ee/pose"] if m.ns > 0}
    errors = [
        float(np.linalg.norm(np.array(m.data["position"]) - pose[m.ns]))
        for m in got["/ee/target"]
        if m.ns in pose and m.ns <= 6_000_000_000
    ]
    t, fx = series(got["/wrench/ideal_contact"], lambda d: d["force"][0])
    _, fn = series(got["/wrench/contact"], lambda d: d["normal_force"])
    _, ff = series(got["/wrench/flange"], lambda d: d["force"][0])
    t0 = max(t[-1] - 2.0, 8.0)
    e = max(errors)
    return {
        "max_tracking_error_m": e,
        "max_tracking_error_pct": 100.0 * e / (2.0 * p["amplitude"]),
        "steady_contact_force_n": mean_from(t, fx, t0),
        "steady_contact_force_transducer_n": mean_from(t, fn, t0),
        "steady_flange_force_n": mean_from(t, ff, t0),
        "paired_samples": float(len(errors)),
    }


def ur5_tracking(folder: Folder) -> Quantities:
    return ur5_tracking_run(folder, "main")  # the run id as the run check passes it: one recomputation


# ------------------------------------------------------------------------- beyhan-wall


@_once
def beyhan_wall_run(folder: Folder, run_id: str) -> Quantities:
    if run_id.startswith("push-"):
        p = manifest(folder)["parameters"]
        rp = run_params(folder, run_id)
        poses = topics(folder, run_id, ["/ee/pose"])["/ee/pose"]
        t, x = series(poses, lambda d: d["position"][0])
        x_start = x[0]  # the initial state, t = 0
        peak = float(np.max(x_start - x[t > rp["push_at_s"] + 1e-9]))
        expected = rp["push_n"] / (p["omega_n"] ** 2 * p["mass"])
        return {
            "peak_displacement_m": peak,
            "expected_displacement_m": expected,
            "overshoot_pct": 100.0 * max(0.0, (peak - expected) / expected),
        }
    contact = topics(folder, run_id, ["/wrench/contact"])["/wrench/contact"]
    _, f = series(contact, lambda d: d["normal_force"])
    return {"peak_force_n": float(f.max())}


def beyhan_wall(folder: Folder) -> Quantities:
    p = manifest(folder)["parameters"]
    pid = beyhan_wall_run(folder, "pid_gc")["peak_force_n"]
    cic = beyhan_wall_run(folder, "c_ic")["peak_force_n"]
    out = {
        "peak_force_pid_n": pid,
        "peak_force_cic_n": cic,
        "force_reduction_pct": 100.0 * (pid - cic) / pid,
    }
    for z in p["zeta_sweep"]:
        out[f"overshoot_zeta={_num(z)}_pct"] = beyhan_wall_run(folder, f"push-zeta={_num(z)}")["overshoot_pct"]
    return out


# ---------------------------------------------------------------------------- dual-arm


def _skew(r: np.ndarray) -> np.ndarray:
    """The cross-product matrices ``[r]×`` of ``r`` (..., 3): shape (..., 3, 3)."""
    x, y, z = r[..., 0], r[..., 1], r[..., 2]
    o = np.zeros_like(x)
    return np.stack([np.stack([o, -z, y], -1), np.stack([z, o, -x], -1), np.stack([-y, x, o], -1)], -2)


def _blocks(rows: List[List[Union[int, np.ndarray]]], lead: Tuple[int, ...]) -> np.ndarray:
    """A block matrix of 3 × 3 blocks for every sample: each block is 0, ±1 (times the
    identity) or an array (..., 3, 3)."""
    out = np.zeros(lead + (3 * len(rows), 3 * len(rows[0])))
    for i, row in enumerate(rows):
        for j, b in enumerate(row):
            out[..., 3 * i : 3 * i + 3, 3 * j : 3 * j + 3] = float(b) * np.eye(3) if isinstance(b, int) else b
    return out


def grasp_matrix(r1: np.ndarray, r2: np.ndarray) -> np.ndarray:
    """S3's W (eq. 3): h_e = W [h₁; h₂], the arms' resultant wrench on the object; ``r1``,
    ``r2`` (..., 3) from the object point to each end effector, W (..., 6, 12)."""
    return _blocks([[1, 0, 1, 0], [_skew(r1), 1, _skew(r2), 1]], r1.shape[:-1])


def internal_force(r1: np.ndarray, r2: np.ndarray, h: np.ndarray) -> np.ndarray:
    """S3's internal wrench coordinates ``V†(I − W†W) h`` (eqs. 3–6) for the two end-effector
    wrenches ``h`` (..., 12; world, moments about each end effector), with the load-sharing
    right inverse W† and the "equal and opposite about the object point" null-space basis V;
    shape (..., 6)."""
    lead = r1.shape[:-1]
    s1, s2 = _skew(r1), _skew(r2)
    w = grasp_matrix(r1, r2)
    w_inv = 0.5 * _blocks([[1, 0], [-s1, 1], [1, 0], [-s2, 1]], lead)
    v = _blocks([[1, 0], [0, 1], [-1, 0], [s2 - s1, -1]], lead)
    proj = np.eye(12) - w_inv @ w
    v_t = np.swapaxes(v, -1, -2)
    v_pinv = np.linalg.solve(v_t @ v, v_t)
    out: np.ndarray = (v_pinv @ proj @ h[..., None])[..., 0]
    return out


@_once
def dual_arm_run(folder: Folder, run_id: str) -> Quantities:
    """Contact force with the surface (largest, mean over the last second); the internal force
    of the two wrist wrenches after the grasp settles (t ≥ 0.5 s); S3's h_e = W h."""
    # The noise-free wrist wrenches (the scenario's own definition): `_true` when the run had
    # sensor noise or a filter, else the laws' input is already noise-free.
    names = ["/wrench/contact", "/object/pose"] + [f"/wrench/ideal_contact/arm{k}" for k in (0, 1)]
    names += [f"/wrench/ideal_contact_true/arm{k}" for k in (0, 1)]
    names += [f"/ee/pose/arm{k}" for k in (0, 1)] + ["/controller/cooperative_impedance"]
    got = topics(folder, run_id, names)
    quat = {m.ns: np.array(m.data["orientation"]) for m in got["/object/pose"]}
    rot_err = []
    for m in got["/controller/cooperative_impedance"]:
        if m.ns in quat and m.ns > 0:
            qd = np.array(m.data["object_desired_orientation"])
            # The angle of the rotation between two unit quaternions.
            c = min(1.0, abs(float(np.dot(qd, quat[m.ns]))))
            rot_err.append((m.ns * 1e-9, 2.0 * np.arccos(c)))
    t_rot = np.array([x[0] for x in rot_err])
    e_rot = np.array([x[1] for x in rot_err])
    t, fc = series(got["/wrench/contact"], lambda d: float(np.linalg.norm(d["force"])))
    obj = {m.ns: np.array(m.data["position"]) for m in got["/object/pose"]}
    ee = [{m.ns: np.array(m.data["position"]) for m in got[f"/ee/pose/arm{k}"]} for k in (0, 1)]
    def wrist(k: int) -> List[Message]:
        true = got[f"/wrench/ideal_contact_true/arm{k}"]
        return true if true else got[f"/wrench/ideal_contact/arm{k}"]

    wr = [{m.ns: np.array(m.data["force"] + m.data["torque"]) for m in wrist(k)} for k in (0, 1)]
    stamps = sorted(wr[0])
    g = np.array([obj[ns] for ns in stamps])
    r1 = np.array([ee[0][ns] for ns in stamps]) - g
    r2 = np.array([ee[1][ns] for ns in stamps]) - g
    h = np.array([np.concatenate([wr[0][ns], wr[1][ns]]) for ns in stamps])
    fi = np.linalg.norm(internal_force(r1, r2, h)[:, :3], axis=1)
    he = np.linalg.norm((grasp_matrix(r1, r2) @ h[..., None])[:, :3, 0], axis=1)
    tt = np.array(stamps, dtype=np.int64) * 1e-9
    t_end = t[-1]
    return {
        "external_force_peak_n": float(fc.max()),
        "external_force_steady_n": mean_from(t, fc, t_end - 1.0),
        "internal_force_peak_n": float(fi[tt >= 0.5 - 1e-9].max()),
        "h_e_force_steady_n": mean_from(tt, he, t_end - 1.0),
        "object_orientation_error_rad": mean_from(t_rot, e_rot, t_end - 1.0),
    }


def dual_arm(folder: Folder) -> Quantities:
    runs = {c: dual_arm_run(folder, c) for c in ("position", "external", "internal", "both")}

    def cut(a: float, b: float) -> float:
        return 100.0 * (a - b) / a

    pos = runs["position"]
    per_config = {
        f"{c}/{k}": v for c, q in runs.items() for k, v in q.items()
    }
    return {
        **per_config,
        "external_force_cut_pct": cut(pos["external_force_steady_n"], runs["external"]["external_force_steady_n"]),
        "internal_force_cut_pct": cut(pos["internal_force_peak_n"], runs["internal"]["internal_force_peak_n"]),
        "both_external_force_cut_pct": cut(pos["external_force_steady_n"], runs["both"]["external_force_steady_n"]),
        "both_internal_force_cut_pct": cut(pos["internal_force_peak_n"], runs["both"]["internal_force_peak_n"]),
    }


# ---------------------------------------------------------------------- compliant-base


def _dtft_magnitude(ts: np.ndarray, x: np.ndarray, freqs: np.ndarray) -> np.ndarray:
    """|Σ_k x_k e^{−j2πf t_k}| at each of ``freqs`` (a grid from 0 with step df).

    Samples on a uniform grid t_k = n_k·dt (our logs) with 1/(df·dt) a whole number N ≥ the
    span: the sum is bin f/df of the N-point DFT of x placed at the n_k, computed by one FFT
    (the phases differ from the direct sum by 2πf·|t_k − n_k·dt| < 1e−9 rad). Otherwise the
    direct sum, in blocks."""
    df = freqs[1] - freqs[0] if freqs.size > 1 else 0.0
    if ts.size > 1 and df > 0.0:
        step = float(np.median(np.diff(ts)))
        n = np.rint(ts / step) if step > 0.0 else ts
        # The period as a least-squares fit of t_k = n_k·dt (no drift from one rounded step).
        dt = float(np.dot(n, ts) / np.dot(n, n)) if step > 0.0 and np.any(n) else 0.0
        size = round(1.0 / (df * dt)) if dt > 0.0 else 0
        if (
            dt > 0.0
            and np.max(np.abs(ts - n * dt)) < 1e-9 / (2.0 * np.pi * max(freqs[-1], 1.0))
            and abs(size * df * dt - 1.0) < 1e-9
            and n[0] >= 0
            and n[-1] < size
            and freqs.size <= size // 2 + 1
            and np.allclose(freqs, np.arange(freqs.size) * df, rtol=0.0, atol=1e-12)
        ):
            placed = np.zeros(size)
            np.add.at(placed, n.astype(np.int64), x)
            return np.abs(np.fft.rfft(placed)[: freqs.size])
    out = np.empty_like(freqs)
    for i in range(0, freqs.size, 256):
        f = freqs[i : i + 256, None]
        out[i : i + 256] = np.abs(np.exp(-2j * np.pi * f * ts[None, :]) @ x)
    return out


def step_bandwidth_hz(t: np.ndarray, y: np.ndarray, t0: float, target: float, f_max: float = 20.0) -> float:
    """−3 dB frequency of the system whose step response (step ``target`` at ``t0``) is y:
    |H(f)| = |Σ Δy_k e^{−j2πf(t_k − t0)}| / |target| from the response's increments, first
    crossing of |H(0)|/√2 on a 0.005 Hz grid, linearly interpolated."""
    before = y[t < t0]
    prev = before[-1] if before.size else 0.0
    sel = t >= t0
    ys, ts = y[sel], t[sel] - t0
    dy = np.diff(np.concatenate([[prev], ys]))
    freqs = np.arange(0.0, f_max + 1e-12, 0.005)
    gains = _dtft_magnitude(ts, dy, freqs) / abs(target)
    limit = gains[0] / np.sqrt(2.0)
    below = np.nonzero(gains[1:] < limit)[0]
    if below.size == 0:
        return f_max
    k = below[0] + 1
    return float(freqs[k - 1] + (gains[k - 1] - limit) / (gains[k - 1] - gains[k]) * (freqs[k] - freqs[k - 1]))


@_once
def compliant_base_run(folder: Folder, run_id: str) -> Quantities:
    """Overshoot of the contact force's step response (along the step's sign) and its −3 dB
    bandwidth."""
    p = manifest(folder)["parameters"]
    contact = topics(folder, run_id, ["/wrench/contact"])["/wrench/contact"]
    t, fx = series(contact, lambda d: d["force"][0])
    target = p["force"]
    s = np.sign(target)
    peak = float(np.max(fx[t >= p["t_step"] - 1e-12] * s))
    return {
        "overshoot_pct": 100.0 * max(0.0, (peak - abs(target)) / abs(target)),
        "bandwidth_hz": step_bandwidth_hz(t, fx, p["t_step"], target),
    }


def compliant_base(folder: Folder) -> Quantities:
    out: Quantities = {}
    for r in manifest(folder)["runs"]:
        q = compliant_base_run(folder, r["id"])
        out[f"{r['id']}/overshoot_pct"] = q["overshoot_pct"]
        out[f"{r['id']}/bandwidth_hz"] = q["bandwidth_hz"]
    return out


# ---------------------------------------------------------------------------- frf-mass


@_once
def frf_mass_run(folder: Folder, run_id: str) -> Quantities:
    """The H1 estimate S_uy/S_uu (one average, rectangular window) from the logged set-point
    to the logged tip position along x, its −90° crossing f_n, and m = K_r/(2π f_n)²."""
    p = manifest(folder)["parameters"]
    k_r = run_params(folder, run_id)["k_r"]
    ctl = topics(folder, run_id, ["/controller/cartesian_impedance"])["/controller/cartesian_impedance"]
    u = np.array([m.data["setpoint_x"] for m in ctl])
    y = np.array([m.data["x"] for m in ctl])
    dt = (ctl[1].ns - ctl[0].ns) * 1e-9
    n = u.size
    bins = min(int(np.floor(p["f_max"] * n * dt)), n // 2)
    uf, yf = np.fft.fft(u)[1 : bins + 1], np.fft.fft(y)[1 : bins + 1]
    h = np.conj(uf) * yf / np.maximum(np.abs(uf) ** 2, 1e-300)
    f = np.arange(1, bins + 1) / (n * dt)
    phase = np.angle(h)
    target = -np.pi / 2
    for i in range(bins - 1):
        a, b = phase[i], phase[i + 1]
        if a > target and b <= target and a - b < np.pi:
            f_n = f[i] + (a - target) / (a - b) * (f[i + 1] - f[i])
            return {"f_n_hz": float(f_n), "m_est_kg": float(k_r / (2 * np.pi * f_n) ** 2)}
    raise ValueError(f"{run_id}: the phase never crosses −90°")


def frf_mass(folder: Folder) -> Quantities:
    out: Quantities = {}
    for r in manifest(folder)["runs"]:
        out[f"{r['id']}/m_est_kg"] = frf_mass_run(folder, r["id"])["m_est_kg"]
    return out


# The topics each scenario's recomputation reads (each with those below it, `/ee/pose` also
# `/ee/pose/arm1`): `python -m verify` logs only these (`impedance run --topics`), about a
# seventh of a full log's bytes.
TOPICS: Dict[str, List[str]] = {
    "one-dof": ["/joint_states"],
    "kinova-wall": ["/wrench/contact", "/ee/pose", "/scene/elements"],
    "ur5-tracking": ["/ee/pose", "/ee/target", "/wrench/ideal_contact", "/wrench/contact", "/wrench/flange"],
    "beyhan-wall": ["/ee/pose", "/wrench/contact"],
    "dual-arm": [
        "/wrench/contact",
        "/object/pose",
        "/wrench/ideal_contact",
        "/wrench/ideal_contact_true",
        "/ee/pose",
        "/controller/cooperative_impedance",
    ],
    "compliant-base": ["/wrench/contact"],
    "frf-mass": ["/controller/cartesian_impedance"],
}

SCENARIOS: Dict[str, Callable[[Folder], Quantities]] = {
    "one-dof": one_dof,
    "kinova-wall": kinova_wall,
    "ur5-tracking": ur5_tracking,
    "beyhan-wall": beyhan_wall,
    "dual-arm": dual_arm,
    "compliant-base": compliant_base,
    "frf-mass": frf_mass,
}

PER_RUN: Dict[str, Callable[[Folder, str], Quantities]] = {
    "one-dof": one_dof_run,
    "kinova-wall": kinova_wall_run,
    "ur5-tracking": ur5_tracking_run,
    "beyhan-wall": beyhan_wall_run,
    "dual-arm": dual_arm_run,
    "compliant-base": compliant_base_run,
    "frf-mass": frf_mass_run,
}
