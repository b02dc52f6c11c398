//! impedance-sim's integration tests, one binary for all the modules below (one link instead of
//! one per file). `law_adapter` installs a counting global allocator, so it stays a binary of
//! its own.

#[path = "../common/mod.rs"]
mod common;

mod backends;
mod contact;
mod dynamics;
mod foxglove_view;
mod grasp;
mod hybrid_press;
mod limit_avoidance;
mod live_abuse;
mod measurement;
mod plant_friction;
mod realtime_stream;
mod robustness;
mod runner;
mod runs;
mod supervision;
mod sweep;
mod task_dynamics;
mod wrist_admittance;
