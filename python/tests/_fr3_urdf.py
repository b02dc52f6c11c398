"""Print a URDF of franky-sim's FR3 MJCF — the plant franka-sim simulates — and, as a check,
MuJoCo's joint-space mass matrix of its arm at a given posture (JSON on the last line).

Run with the server's own Python (its virtual environment has MuJoCo; our environment's MuJoCo
may be another version): ``python _fr3_urdf.py FR3_MJCF Q1,…,Q7``. Written by impedance for its
tests (the URDF franka-sim serves over FCI, its `models/fr3.urdf`, has the FR3's links but
neither the MJCF's armature nor its hand): the arm's bodies 1–7 with their inertials and
hinge joints (axis, range, effort, armature), the hand and fingers fixed as compiled (their
slide joints locked at rest), and a massless ``fr3_link8`` flange 0.107 m along link 7's z.
Joint damping and friction are left out: the laws that take this model compensate friction
from their own description, not from the URDF.
"""

import json
import sys

import mujoco
import numpy as np

# FR3 joint velocity limits [rad/s] (Franka's datasheet): MuJoCo's model carries none.
VELOCITY = [2.62, 2.62, 2.62, 2.62, 5.26, 4.18, 5.26]


def rpy(quat):
    """URDF roll-pitch-yaw (R = Rz(y) Ry(p) Rx(r)) of a MuJoCo quaternion (w, x, y, z)."""
    r = np.zeros(9)
    mujoco.mju_quat2Mat(r, np.asarray(quat, dtype=float))
    r = r.reshape(3, 3)
    pitch = float(np.arcsin(np.clip(-r[2, 0], -1.0, 1.0)))
    if abs(r[2, 0]) < 1.0 - 1e-12:
        roll = float(np.arctan2(r[2, 1], r[2, 2]))
        yaw = float(np.arctan2(r[1, 0], r[0, 0]))
    else:  # gimbal lock: put it all in yaw
        roll = 0.0
        yaw = float(np.arctan2(-r[0, 1], r[1, 1]))
    return roll, pitch, yaw


def origin(pos, quat):
    r, p, y = rpy(quat)
    return f'<origin xyz="{pos[0]:.17g} {pos[1]:.17g} {pos[2]:.17g}" rpy="{r:.17g} {p:.17g} {y:.17g}"/>'


def main():
    model = mujoco.MjModel.from_xml_path(sys.argv[1])
    q = [float(x) for x in sys.argv[2].split(",")]
    name = lambda b: mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b)
    root = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "fr3_link0")
    if root < 0:
        raise SystemExit("no fr3_link0 in the MJCF")
    out = ['<?xml version="1.0"?>', '<robot name="fr3_from_mjcf">']
    arm = []
    for b in range(root, model.nbody):
        # The subtree of fr3_link0 (bodies are numbered depth first).
        a = b
        while a > root:
            a = model.body_parentid[a]
        if a != root:
            continue
        m = float(model.body_mass[b])
        link = [f'  <link name="{name(b)}">']
        if m > 0.0:
            i = model.body_inertia[b]
            link += [
                "    <inertial>",
                "      " + origin(model.body_ipos[b], model.body_iquat[b]),
                f'      <mass value="{m:.17g}"/>',
                f'      <inertia ixx="{i[0]:.17g}" iyy="{i[1]:.17g}" izz="{i[2]:.17g}" ixy="0" ixz="0" iyz="0"/>',
                "    </inertial>",
            ]
        out += link + ["  </link>"]
        if b == root:
            continue
        joints = [j for j in range(model.njnt) if model.jnt_bodyid[j] == b]
        hinge = [j for j in joints if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE]
        parent = name(model.body_parentid[b])
        if hinge:
            j = hinge[0]
            if np.any(model.jnt_pos[j] != 0.0):
                raise SystemExit(f"joint {j} is off its body's origin")
            k = len(arm)
            arm.append(int(model.jnt_dofadr[j]))
            lo, hi = model.jnt_range[j]
            effort = max(abs(model.jnt_actfrcrange[j][0]), abs(model.jnt_actfrcrange[j][1])) or 87.0
            ax = model.jnt_axis[j]
            out += [
                f'  <joint name="{mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j)}" type="revolute">',
                f'    <parent link="{parent}"/>', f'    <child link="{name(b)}"/>',
                "    " + origin(model.body_pos[b], model.body_quat[b]),
                f'    <axis xyz="{ax[0]:.17g} {ax[1]:.17g} {ax[2]:.17g}"/>',
                f'    <limit lower="{lo:.17g}" upper="{hi:.17g}" effort="{effort:.17g}" velocity="{VELOCITY[k]}"/>',
                f'    <dynamics armature="{model.dof_armature[model.jnt_dofadr[j]]:.17g}" damping="0" friction="0"/>',
                "  </joint>",
            ]
        else:
            # The hand and the fingers (slide joints locked where the model compiles them).
            out += [
                f'  <joint name="{name(b)}_fixed" type="fixed">',
                f'    <parent link="{parent}"/>', f'    <child link="{name(b)}"/>',
                "    " + origin(model.body_pos[b], model.body_quat[b]),
                "  </joint>",
            ]
    if len(arm) != 7:
        raise SystemExit(f"expected 7 arm joints, found {len(arm)}")
    out += [
        '  <link name="fr3_link8"/>',
        '  <joint name="fr3_joint8" type="fixed">',
        '    <parent link="fr3_link7"/>', '    <child link="fr3_link8"/>',
        '    <origin xyz="0 0 0.107" rpy="0 0 0"/>',
        "  </joint>",
        "</robot>",
    ]
    print("\n".join(out))
    data = mujoco.MjData(model)
    for k, d in enumerate(arm):
        data.qpos[model.jnt_qposadr[model.dof_jntid[d]]] = q[k]
    mujoco.mj_forward(model, data)
    full = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, full, data.qM)
    print(json.dumps({"mass_matrix": full[np.ix_(arm, arm)].tolist()}))


if __name__ == "__main__":
    main()
