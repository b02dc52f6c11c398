//! No code: this crate only switches on features of shared dependencies (see its Cargo.toml).
#![no_std]
