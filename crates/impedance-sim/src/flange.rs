//! The measuring wrist force/torque sensor: the wrench that crosses the last joint into the
//! end-effector body, from that body's Newton–Euler balance over one control period.
//!
//! The end-effector body (last link, its flange and the tool welded to it) moves as Rapier
//! integrates it. Over a period its momentum changes by what acts on it: gravity, the external
//! wrenches (contacts, pushes, a held object) and the wrench transmitted across the last joint
//! from the rest of the arm (the joint's constraint and its actuator). This module returns the
//! last one, `W_cut = (m a_C − m g − F_ext, I ω̇ + ω × I ω − N_ext,C)` with `a_C` and `ω̇` the
//! finite differences of Rapier's velocities over the period. Unlike the ideal contact wrench
//! it carries the weight and the inertial forces of the link beyond the sensor, as a sensor
//! between the last joint and the last link would; with a massless link it equals the contact
//! wrench exerted by the tool.

use crate::convert::pose_na;
use crate::robot::SimRobot;
use impedance_core::spatial::Wrench;
use nalgebra::{Isometry3, Vector3};
use rapier3d_f64::prelude::PhysicsWorld;

/// The end-effector body's centre-of-mass velocity and angular velocity, world \[m/s, rad/s\].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct BodyMotion {
    v_c: Vector3<f64>,
    omega: Vector3<f64>,
}

/// World pose of the end-effector body and its centre of mass.
fn ee_body(robot: &SimRobot, world: &PhysicsWorld) -> (Isometry3<f64>, Vector3<f64>) {
    let x = pose_na(world.bodies[robot.ee_body()].position());
    let c = x * nalgebra::Point3::from(last_inertia(robot).com);
    (x, c.coords)
}

fn last_inertia(robot: &SimRobot) -> impedance_core::model::Inertia {
    robot
        .model
        .joints()
        .last()
        .map(|j| *j.inertia())
        .unwrap_or_default()
}

/// The motion of robot `robot`'s end-effector body now.
pub(crate) fn motion(robot: &SimRobot, world: &PhysicsWorld) -> BodyMotion {
    let (_, c) = ee_body(robot, world);
    motion_of(robot, world, &c)
}

/// The motion of the end-effector body whose centre of mass is at `c` (world).
fn motion_of(robot: &SimRobot, world: &PhysicsWorld, c: &Vector3<f64>) -> BodyMotion {
    BodyMotion {
        v_c: SimRobot::point_velocity(world, robot.ee_body(), c),
        omega: crate::convert::vec_na(world.bodies[robot.ee_body()].angvel()),
    }
}

/// The wrench the last joint transmits into the end-effector body over the period that took
/// its motion from `before` to now, in world axes with the moment about the end-effector frame
/// origin `p_e` — the sign convention of the laws' `wrench` input: with a massless link it is
/// the wrench the tool exerts on what it touches.
///
/// `external` is the average external wrench on the body over the period (force, moment about
/// the world origin), `gravity` [m/s²], `dt` \[s\] the period.
pub(crate) fn cut_wrench(
    robot: &SimRobot,
    world: &PhysicsWorld,
    before: &BodyMotion,
    external: &Wrench,
    gravity: &Vector3<f64>,
    p_e: &Vector3<f64>,
    dt: f64,
) -> Wrench {
    let inertia = last_inertia(robot);
    let (x, c) = ee_body(robot, world);
    let now = motion_of(robot, world, &c);
    let r = x.rotation.to_rotation_matrix();
    let i_world = r * inertia.rotational * r.transpose();
    let a_c = (now.v_c - before.v_c) / dt;
    let omega_dot = (now.omega - before.omega) / dt;
    let omega = 0.5 * (now.omega + before.omega);
    let f_ext = external.force;
    let n_ext_c = external.torque - c.cross(&f_ext);
    // On the body from the joint: what the balance lacks.
    let f_cut = inertia.mass * (a_c - gravity) - f_ext;
    let n_cut_c = i_world * omega_dot + omega.cross(&(i_world * omega)) - n_ext_c;
    // Reported as the wrench the body passes on outwards, about the end-effector origin.
    Wrench {
        force: f_cut,
        torque: n_cut_c + (c - p_e).cross(&f_cut),
    }
}
