//! Message types and JSON Schemas of the logged topics.

use serde::Serialize;

/// `/joint_states`: joint positions, velocities, commanded and applied torques.
#[derive(Debug, Clone, Serialize)]
pub struct JointStates<'a> {
    /// Time \[s\].
    pub t: f64,
    /// Joint names.
    pub name: &'a [String],
    /// q [rad or m].
    pub q: &'a [f64],
    /// q̇ [rad/s or m/s].
    pub qd: &'a [f64],
    /// Torque the controller commanded [N·m or N].
    pub tau_cmd: &'a [f64],
    /// Torque applied to the simulated joints (after the simulator's own checks) [N·m or N].
    pub tau_applied: &'a [f64],
}

/// Schema of [`JointStates`].
pub const JOINT_STATES_SCHEMA: &str = r#"{"type":"object","title":"impedance.JointStates","properties":{"t":{"type":"number"},"name":{"type":"array","items":{"type":"string"}},"q":{"type":"array","items":{"type":"number"}},"qd":{"type":"array","items":{"type":"number"}},"tau_cmd":{"type":"array","items":{"type":"number"}},"tau_applied":{"type":"array","items":{"type":"number"}}},"required":["t","q","qd","tau_cmd","tau_applied"]}"#;

/// A wrench: `/wrench/contact` (force on the environment, per surface), `/wrench/ideal_contact`
/// (the ideal contact wrench the laws read: exerted by the tool on what it touches, summed from
/// the applied contact forces) and `/wrench/flange` (the measuring wrist sensor: the wrench
/// across the last joint from the end-effector body's Newton–Euler balance).
#[derive(Debug, Clone, Serialize)]
pub struct WrenchMsg {
    /// Time \[s\].
    pub t: f64,
    /// Which sensor.
    pub source: String,
    /// Force, world axes \[N\].
    pub force: [f64; 3],
    /// Moment, world axes [N·m].
    pub torque: [f64; 3],
    /// Normal force (contact sensors) \[N\].
    pub normal_force: f64,
    /// Penetration depth (contact sensors) \[m\].
    pub penetration: f64,
    /// Point of application, world \[m\]: the force-weighted contact point (contact sensors),
    /// the end-effector origin the moment is taken about (wrist wrenches).
    pub point: [f64; 3],
}

/// Schema of [`WrenchMsg`].
pub const WRENCH_SCHEMA: &str = r#"{"type":"object","title":"impedance.Wrench","properties":{"t":{"type":"number"},"source":{"type":"string"},"force":{"type":"array","items":{"type":"number"}},"torque":{"type":"array","items":{"type":"number"}},"normal_force":{"type":"number"},"penetration":{"type":"number"},"point":{"type":"array","items":{"type":"number"},"minItems":3,"maxItems":3}},"required":["t","force","torque"]}"#;

/// One collider's share of a surface's contact (in [`ColliderContacts`]).
#[derive(Debug, Clone, Serialize)]
pub struct ColliderContactMsg {
    /// `arm<k>/<URDF link>` or `object`.
    pub collider: String,
    /// Force on the environment through this collider, world \[N\].
    pub force: [f64; 3],
    /// Force-weighted contact point, world \[m\].
    pub point: [f64; 3],
    /// Largest penetration depth in the period \[m\].
    pub penetration: f64,
}

/// `/contact/colliders`: per surface, every collider that touched it in the period.
#[derive(Debug, Clone, Serialize)]
pub struct ColliderContacts<'a> {
    /// Time \[s\].
    pub t: f64,
    /// The surface.
    pub surface: &'a str,
    /// What touched it.
    pub contacts: Vec<ColliderContactMsg>,
}

/// Schema of [`ColliderContacts`].
pub const COLLIDER_CONTACTS_SCHEMA: &str = r#"{"type":"object","title":"impedance.ColliderContacts","properties":{"t":{"type":"number"},"surface":{"type":"string"},"contacts":{"type":"array","items":{"type":"object","properties":{"collider":{"type":"string"},"force":{"type":"array","items":{"type":"number"}},"point":{"type":"array","items":{"type":"number"}},"penetration":{"type":"number"}},"required":["collider","force","point","penetration"]}}},"required":["t","surface","contacts"]}"#;

/// `/base/state`: the compliant base.
#[derive(Debug, Clone, Serialize)]
pub struct BaseMsg {
    /// Time \[s\].
    pub t: f64,
    /// Deflection \[m\].
    pub x: f64,
    /// Rate [m/s].
    pub xd: f64,
    /// Spring force \[N\].
    pub force: f64,
}

/// Schema of [`BaseMsg`].
pub const BASE_SCHEMA: &str = r#"{"type":"object","title":"impedance.BaseState","properties":{"t":{"type":"number"},"x":{"type":"number"},"xd":{"type":"number"},"force":{"type":"number"}},"required":["t","x","xd","force"]}"#;

/// Schema of `/scene/elements` (one message per element at the start of a run: `name`,
/// `kind`, and its geometry and material, e.g. a surface's `point`, outward `normal` \[m\],
/// `half_size` \[m\], `stiffness` \[N/m\], `damping` \[N·s/m\]).
pub const SCENE_ELEMENT_SCHEMA: &str = r#"{"type":"object","title":"impedance.SceneElement","additionalProperties":true,"properties":{"t":{"type":"number"},"name":{"type":"string"},"kind":{"type":"string"}},"required":["t","name","kind"]}"#;

/// Schema of `/controller/<name>` (free-form numbers and arrays).
pub const CONTROLLER_SCHEMA: &str = r#"{"type":"object","title":"impedance.Controller","additionalProperties":true,"properties":{"t":{"type":"number"}}}"#;

/// `/diagnostics`: run events (start, divergence, interruption, end).
#[derive(Debug, Clone, Serialize)]
pub struct Diagnostic {
    /// Time \[s\].
    pub t: f64,
    /// `"info"`, `"error"`.
    pub level: String,
    /// What happened.
    pub message: String,
    /// Which engine integrated the arms: `core` or `rapier` (see [`crate::plant`]).
    pub backend: String,
}

/// Schema of [`Diagnostic`].
pub const DIAGNOSTIC_SCHEMA: &str = r#"{"type":"object","title":"impedance.Diagnostic","properties":{"t":{"type":"number"},"level":{"type":"string"},"message":{"type":"string"},"backend":{"type":"string"}},"required":["t","level","message"]}"#;
