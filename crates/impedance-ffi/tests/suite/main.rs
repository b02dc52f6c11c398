//! impedance-ffi's integration tests (the C ABI against Rust, the header, the C/C++ programs,
//! docs/deploy.md, libfranka), one binary for all the modules below (one link instead of one
//! per file). `abi_no_alloc` installs a counting global allocator, so it stays a binary of its
//! own.

#[path = "../common/mod.rs"]
mod common;

mod abi_equals_rust;
mod c_abi;
mod docs;
mod fuzz;
mod header;
mod libfranka;
