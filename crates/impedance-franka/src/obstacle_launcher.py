"""Start franka-sim with a record of the contact force on one obstacle geom.

Run with the server's own Python (its virtual environment); the arguments are the server's
(`run-franka-sim-server`'s). Two environment variables name what to record:

* ``IMPEDANCE_OBSTACLE_GEOM``: the obstacle geom's name in the MJCF (given by ``$FR3_MJCF``);
* ``IMPEDANCE_OBSTACLE_LOG``: a file receiving, for every physics step, one line
  ``t normal fx fy fz id``: the simulation time [s], the sum of the normal forces of every
  contact touching the geom [N], the total contact force on the obstacle in world axes [N]
  (MuJoCo's own ``mj_contactForce``, the ground truth the FCI protocol does not carry), and the
  ``message_id`` of the robot state the server last stamped for its client (0 before one
  connects): FCI's robot time in ms, the clock a client's samples carry.

Written by impedance (sim_server.rs); it changes nothing in the simulation, it only reads
``mjData`` after each step, on the physics thread, before the state is published.
"""

import os
import sys

import mujoco
import numpy as np
from franka_sim import mujoco_franka_sim, robot_state
from franka_sim.run_server import main

GEOM = os.environ["IMPEDANCE_OBSTACLE_GEOM"]
LOG = open(os.environ["IMPEDANCE_OBSTACLE_LOG"], "w", encoding="utf-8")
FLUSH_EVERY = 20  # lines (20 ms of simulated time)

_publish = mujoco_franka_sim.MujocoFrankaSim._read_and_publish_state
_state = {"geom": None, "lines": 0, "force": np.zeros(6), "message_id": 0}
_stamp = robot_state.RobotState.update


def _stamped(self):
    """The server's own stamping of the next state, remembered for the log."""
    _stamp(self)
    _state["message_id"] = self.state["message_id"]


def _obstacle_force(sim):
    """(normal, world force on the obstacle) over the contacts of the last step."""
    if _state["geom"] is None:
        geom = mujoco.mj_name2id(sim.model, mujoco.mjtObj.mjOBJ_GEOM, GEOM)
        if geom < 0:
            raise RuntimeError(f"no geom {GEOM!r} in the model")
        _state["geom"] = geom
    geom = _state["geom"]
    normal = 0.0
    total = np.zeros(3)
    data = sim.data
    n = data.ncon
    if n == 0:
        return normal, total
    geoms = data.contact.geom[:n]
    for i in np.flatnonzero((geoms[:, 0] == geom) | (geoms[:, 1] == geom)):
        f = _state["force"]
        mujoco.mj_contactForce(sim.model, data, int(i), f)
        # Contact frame: rows of `frame` are the normal (from geom1 to geom2) and two tangents;
        # `f` is what geom1 exerts on geom2 in that frame.
        world = data.contact.frame[i].reshape(3, 3).T @ f[:3]
        if geoms[i, 0] == geom:
            world = -world
        normal += f[0]
        total += world
    return normal, total


def _read_and_publish_state(self):
    _publish(self)
    normal, total = _obstacle_force(self)
    LOG.write(
        f"{self.data.time:.6f} {normal:.6f} {total[0]:.6f} {total[1]:.6f} {total[2]:.6f} "
        f"{_state['message_id']}\n"
    )
    _state["lines"] += 1
    if _state["lines"] % FLUSH_EVERY == 0:
        LOG.flush()


mujoco_franka_sim.MujocoFrankaSim._read_and_publish_state = _read_and_publish_state
robot_state.RobotState.update = _stamped

if __name__ == "__main__":
    sys.argv[0] = "run-franka-sim-server"
    sys.exit(main())
