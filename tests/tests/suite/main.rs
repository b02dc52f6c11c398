//! Cross-crate integration tests (Pinocchio references, EXPERIMENTS.md's targets, URDF
//! fuzzing, the S4 two-mass check), one binary for all the modules below (one link instead of
//! one per file).

mod experiments;
mod fuzz_urdf;
mod reference;
mod s4_two_mass;
