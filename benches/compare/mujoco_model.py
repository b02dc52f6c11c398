"""Write the MJCF models of `mujoco.sh`: the Kinova Gen3 from our URDF as MuJoCo compiles it
(links kept as bodies, visuals dropped), its joints' armature from the URDF's `armature`
attributes as our simulator uses them, no damping, 1 ms Euler steps (MuJoCo's default: implicit
in joint damping, as ours), MuJoCo's own contacts between robot links off.

    python mujoco_model.py URDF OUT_DIR      -> OUT_DIR/gen3_free.xml, OUT_DIR/gen3_skin.xml

`gen3_skin.xml` adds S0's skin as a MuJoCo plane 5 mm behind the tip at the benchmarks' home
pose (outward normal −x, as `impedance_benches::gen3_sim`): a soft contact with MuJoCo's
direct stiffness and damping `solref = (−500 N/m, −0.1 N·s/m)` against every robot geom, the
penalty-like contact closest to our skin (MuJoCo still solves it as a constraint).
"""

from __future__ import annotations

import math
import re
import sys
from pathlib import Path

import mujoco

HOME_DEG = [0.0, 15.0, 180.0, -130.0, 0.0, 55.0, 90.0]


def spec_from_urdf(path: Path) -> "mujoco.MjSpec":
    text = path.read_text(encoding="utf-8")
    armature = [float(a) for a in re.findall(r'armature="([0-9.eE+-]+)"', text)]
    text = re.sub(
        r"(<robot[^>]*>)",
        r'\1<mujoco><compiler discardvisual="true" fusestatic="false" balanceinertia="false"/></mujoco>',
        text,
        count=1,
    )
    spec = mujoco.MjSpec.from_string(text)
    joints = [j for j in spec.joints if j.type == mujoco.mjtJoint.mjJNT_HINGE]
    assert len(joints) == 7 == len(armature), (len(joints), len(armature))
    for j, a in zip(joints, armature):
        j.armature = a
        j.damping = [0.0, 0.0, 0.0]
    spec.option.timestep = 1e-3
    spec.option.gravity = [0.0, 0.0, -9.81]
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_EULER
    for g in spec.geoms:
        # Robot geoms touch the environment only, never each other.
        g.contype = 1
        g.conaffinity = 0
    return spec


def tip(spec: "mujoco.MjSpec") -> list:
    model = spec.compile()
    data = mujoco.MjData(model)
    data.qpos[:] = [math.radians(d) for d in HOME_DEG]
    mujoco.mj_forward(model, data)
    return list(data.body("ee").xpos)


def main() -> None:
    urdf, out = Path(sys.argv[1]), Path(sys.argv[2])
    out.mkdir(parents=True, exist_ok=True)
    free = spec_from_urdf(urdf)
    (out / "gen3_free.xml").write_text(free.to_xml(), encoding="utf-8")
    skin = spec_from_urdf(urdf)
    p = tip(skin)
    half = math.sqrt(0.5)
    skin.worldbody.add_geom(
        name="skin",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[0.5, 0.5, 0.01],
        pos=[p[0] - 0.005, p[1], p[2]],
        quat=[half, 0.0, -half, 0.0],  # local +z (the plane's normal) onto world −x
        contype=0,
        conaffinity=1,
        solref=[-500.0, -0.1],
    )
    (out / "gen3_skin.xml").write_text(skin.to_xml(), encoding="utf-8")


if __name__ == "__main__":
    main()
