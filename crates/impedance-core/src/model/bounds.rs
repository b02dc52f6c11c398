//! The magnitudes a model may hold: large enough for any robot, small enough that every
//! algorithm's arithmetic stays finite for joint states in range.
//!
//! Checked once, when a model is built ([`ModelBuilder::build`](super::ModelBuilder::build)),
//! so a loaded model cannot turn finite inputs into NaN; results of algorithms are checked as
//! well (a state that overflows gives [`Error::Overflow`]).
//!
//! With revolute joints only, every body stays within `MAX_NV · √3 · MAX_LENGTH` (≈ 1.1e6 m)
//! of the root whatever `q` is, so positions, Jacobians (≤ 2.2e6), `M` (≤ 64 · (MAX_INERTIA +
//! MAX_MASS · (1.1e6)²) ≈ 1e21) and `g` cannot overflow and are not checked per call; with a
//! prismatic joint a finite `q` can move a body arbitrarily far, and they are. Results that
//! grow with `q̇`, `q̈` or `τ` (RNEA, C q̇, J̇ q̇, forward dynamics) are always checked.

use super::frame::Frame;
use super::inertia::Inertia;
use super::joint::Joint;
use super::pose::Pose;
use crate::error::{Error, Result};
use crate::name::Name;
use nalgebra::Vector3;

/// Largest distance in a model (joint and frame placements, centres of mass) \[m\].
pub const MAX_LENGTH: f64 = 1e4;
/// Largest link mass \[kg\].
pub const MAX_MASS: f64 = 1e7;
/// Largest entry of a rotational inertia [kg·m²].
pub const MAX_INERTIA: f64 = 1e9;
/// Largest joint damping [N·m·s/rad], friction [N·m] and armature [kg·m²].
pub const MAX_COEFFICIENT: f64 = 1e9;
/// Largest gravity magnitude \[m/s²\].
pub const MAX_GRAVITY: f64 = 1e3;
/// Largest finite effort limit [N·m or N] and velocity limit [rad/s or m/s] (`+∞` means none).
pub const MAX_LIMIT: f64 = 1e12;
/// Largest finite position limit [rad or m] (`±∞` means none).
pub const MAX_POSITION_LIMIT: f64 = 1e6;

fn within(what: &'static str, name: Name, value: f64, bound: f64) -> Result<()> {
    if value.abs() <= bound {
        Ok(())
    } else {
        Err(Error::OutOfRange {
            what,
            name,
            value,
            bound,
        })
    }
}

fn largest(v: &Vector3<f64>) -> f64 {
    v.iter().fold(0.0, |m: f64, x| m.max(x.abs()))
}

fn placement(what: &'static str, name: Name, p: &Pose) -> Result<()> {
    within(what, name, largest(&p.p), MAX_LENGTH)
}

/// Every number of a joint and the body it moves.
pub(crate) fn check_joint(j: &Joint) -> Result<()> {
    placement("joint placement [m]", j.name, &j.placement)?;
    check_inertia(j.link, &j.inertia)?;
    within("joint damping", j.name, j.damping, MAX_COEFFICIENT)?;
    within("joint friction", j.name, j.friction, MAX_COEFFICIENT)?;
    within("joint armature", j.name, j.armature, MAX_COEFFICIENT)?;
    let l = &j.limits;
    let finite_or = |x: f64, bound: f64, what| {
        if x.is_infinite() {
            Ok(())
        } else {
            within(what, j.name, x, bound)
        }
    };
    finite_or(l.effort, MAX_LIMIT, "effort limit")?;
    finite_or(l.velocity, MAX_LIMIT, "velocity limit")?;
    finite_or(l.lower, MAX_POSITION_LIMIT, "lower position limit")?;
    finite_or(l.upper, MAX_POSITION_LIMIT, "upper position limit")
}

/// A body's inertia (a link, a payload, a link with its payload).
pub(crate) fn check_inertia(link: Name, i: &Inertia) -> Result<()> {
    within("link mass [kg]", link, i.mass, MAX_MASS)?;
    within("centre of mass [m]", link, largest(&i.com), MAX_LENGTH)?;
    within(
        "rotational inertia [kg·m²]",
        link,
        i.rotational.amax(),
        MAX_INERTIA,
    )
}

/// A frame's placement.
pub(crate) fn check_frame(f: &Frame) -> Result<()> {
    placement("frame placement [m]", f.name, &f.placement)
}

/// The gravity vector.
pub(crate) fn check_gravity(g: &Vector3<f64>) -> Result<()> {
    within("gravity [m/s²]", Name::EMPTY, g.norm(), MAX_GRAVITY)
}
