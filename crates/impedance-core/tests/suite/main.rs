//! impedance-core's integration tests, one binary for all the modules below (one link instead
//! of one per file). `no_alloc`, `control_no_alloc` and `footprint` install a counting global
//! allocator, so each stays a binary of its own.

#[path = "../common/mod.rs"]
mod common;

mod builtin;
mod control_closed_forms;
mod control_cooperative;
mod control_friction;
mod control_joint_limits;
mod control_laws;
mod control_runtime_changes;
mod control_safety;
mod control_selection;
mod control_smoothing;
mod control_supervision;
mod control_task_dynamics;
mod control_wrist_admittance;
mod dh;
mod dynamics_identities;
mod hostile_values;
mod identify;
mod law_params;
mod law_properties;
mod law_set_params;
mod manipulability;
mod payload;
mod spatial;
mod springs;
mod urdf_errors;
mod urdf_hostile;
