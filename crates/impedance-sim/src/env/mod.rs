//! Environments the robots touch or stand on, each an [`Element`] of the scene's one list.
//!
//! * [`PenaltySurface`]: a massless penalty contact computed by us each step,
//!   `F = k δ + c δ̇` along the surface normal (never pulling), with `δ` from a parry contact
//!   query between each robot collider and the surface shape; Rapier's rigid response is not
//!   involved. Paper S0's skin (500 N/m, 0.1 N·s/m) is `PenaltySurface::skin`; stiff walls and
//!   compliant surfaces are the same element with other gains.
//! * [`RigidSurface`]: a fixed Rapier collider with Rapier's own (soft-constraint) contact;
//!   the force is read from the contact impulses.
//! * [`SprungPlate`]: a light plate on a prismatic joint whose spring-damper is the material
//!   (kept as an option: its mass makes an impact spike a massless skin does not have).
//! * [`BaseSpring`]: the spring law of a compliant robot base (paper S4 Fig. 5).
//! * [`Grasp`]: an object tied to end effectors by fixed impulse joints (paper S3).

mod base;
mod element;
mod grasp;
mod penalty;
mod rigid;

pub use base::{BaseLaw, BaseSpring};
pub use element::{AsAny, ColliderContact, ContactReading, Element};
pub use grasp::{Grasp, GraspReading};
pub use penalty::PenaltySurface;
pub use rigid::{RigidSurface, SprungPlate};
