//! impedance-franka's integration tests (franka-sim and `SimArm`), one binary for the modules
//! below (one link instead of one per file).

mod franka_press;
mod franka_sim;
mod sim_arm;
