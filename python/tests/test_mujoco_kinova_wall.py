"""kinova-wall against an independent model of the same task in MuJoCo.

MuJoCo builds the Gen3 from our URDF (its own URDF compiler, its own dynamics and
integrator); the armature is set from the URDF's ``armature`` attributes, as our simulator
uses them; the skin is a massless penalty wall F = max(0, k δ + c δ̇) along x acting on the
tip point (the end-effector origin: our tool sphere's far surface); MuJoCo's own contacts are
off. The law is written again here from S0's description with MuJoCo's kinematics:
τ = Jᵀ [K_t (p_d − p); K_o θ(R_d Rᵀ)] + g(q) − D q̇ (a decoupled spring: with the orientation
held, S0's co-stiffness spring differs from it only at second order in the rotation error),
the reference S0's transform trajectory with a min-jerk time scaling, 1 ms steps.

Peak force within 3 %, steady force and steady penetration within 2 % of ours.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Tuple

import numpy as np
import pytest

import impedance_control as imp

mujoco = pytest.importorskip("mujoco", reason="MuJoCo is not installed (pip install mujoco)")

REPO = Path(__file__).resolve().parents[2]
URDF = REPO / "urdf" / "kinova_gen3.urdf"


def load() -> Tuple["mujoco.MjModel", np.ndarray]:
    text = URDF.read_text(encoding="utf-8")
    armature = [float(a) for a in re.findall(r'armature="([0-9.eE+-]+)"', text)]
    # Keep the fixed `ee` link as a body (its origin is the tip), drop visuals.
    text = text.replace("<robot name=", '<robot name=', 1)
    text = re.sub(r"(<robot[^>]*>)", r'\1<mujoco><compiler discardvisual="true" fusestatic="false" balanceinertia="false"/></mujoco>', text, count=1)
    model = mujoco.MjModel.from_xml_string(text)
    assert model.nv == 7 and len(armature) == 7
    model.dof_armature[:] = armature
    model.opt.timestep = 1e-3
    model.opt.gravity[:] = (0.0, 0.0, -9.81)
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    return model, np.array(armature)


def min_jerk(s: float) -> float:
    s = min(max(s, 0.0), 1.0)
    return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)


def rotation_vector(r: np.ndarray) -> np.ndarray:
    """θ·axis of the rotation matrix r."""
    c = (np.trace(r) - 1.0) / 2.0
    angle = math.acos(max(-1.0, min(1.0, c)))
    if angle < 1e-12:
        return np.zeros(3)
    w = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    return angle / (2.0 * math.sin(angle)) * w


def simulate(k_t: float = 125.0, k_o: float = 10.0, damping: float = 5.0, k_wall: float = 500.0, c_wall: float = 0.1) -> dict:
    model, _ = load()
    data = mujoco.MjData(model)
    still = mujoco.MjData(model)
    ee = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "ee")
    q_home = np.radians([0.0, 15.0, 180.0, -130.0, 0.0, 55.0, 90.0])
    data.qpos[:] = q_home
    mujoco.mj_forward(model, data)
    p_home = data.xpos[ee].copy()
    r_home = data.xmat[ee].reshape(3, 3).copy()
    wall_x = p_home[0] + 0.10
    goal = p_home + np.array([0.15, 0.0, 0.0])
    jacp, jacr = np.zeros((3, 7)), np.zeros((3, 7))
    force, depth = [], []
    for step in range(6000):
        t = step * 1e-3
        p = data.xpos[ee].copy()
        r = data.xmat[ee].reshape(3, 3)
        p_d = p_home + (goal - p_home) * min_jerk((t - 0.5) / 1.5)
        mujoco.mj_jacBody(model, data, jacp, jacr, ee)
        wrench_f = k_t * (p_d - p)
        wrench_m = k_o * rotation_vector(r_home @ r.T)
        still.qpos[:] = data.qpos
        still.qvel[:] = 0.0
        mujoco.mj_forward(model, still)
        tau = jacp.T @ wrench_f + jacr.T @ wrench_m + still.qfrc_bias - damping * data.qvel
        # The skin: massless, pushes the tip point back along −x.
        delta = p[0] - wall_x
        v = jacp @ data.qvel
        f_n = max(0.0, k_wall * delta + c_wall * v[0]) if delta > 0.0 else 0.0
        data.qfrc_applied[:] = tau
        mujoco.mj_applyFT(model, data, np.array([-f_n, 0.0, 0.0]), np.zeros(3), p, ee, data.qfrc_applied)
        mujoco.mj_step(model, data)
        # What the step did, read after it (as our scenario's hook does).
        mujoco.mj_kinematics(model, data)
        p1 = data.xpos[ee]
        d1 = max(0.0, p1[0] - wall_x)
        force.append(f_n)
        depth.append(d1)
    tail = slice(5500, 6000)
    return {
        "peak": max(force),
        "steady_force": float(np.mean(force[tail])),
        "steady_penetration": float(np.mean(depth[tail])),
    }


def test_kinova_wall_agrees_with_an_independent_mujoco_model() -> None:
    ours = imp.run("kinova-wall", log=False).metrics
    mj = simulate()
    assert abs(mj["peak"] - ours["max_contact_force_n"]) <= 0.03 * ours["max_contact_force_n"], (mj, ours)
    assert abs(mj["steady_force"] - ours["steady_contact_force_n"]) <= 0.02 * ours["steady_contact_force_n"], (mj, ours)
    assert abs(mj["steady_penetration"] - ours["steady_penetration_m"]) <= 0.02 * ours["steady_penetration_m"], (mj, ours)


def test_the_mujoco_model_is_sensitive_to_the_wall() -> None:
    # The check can fail: a stiffer skin moves MuJoCo's steady penetration well outside 2 %.
    ours = imp.run("kinova-wall", log=False).metrics
    stiff = simulate(k_wall=1000.0)
    assert abs(stiff["steady_penetration"] - ours["steady_penetration_m"]) > 0.2 * ours["steady_penetration_m"]
