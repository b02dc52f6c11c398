//! Compiling and running C/C++ programs against the library, for the tests of this crate.
#![allow(dead_code)] // each test binary uses its own part

use std::path::{Path, PathBuf};
use std::process::Command;

pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The static library cargo built with this test (same profile, `deps/`).
pub fn static_lib() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable");
    let deps = exe.parent().expect("deps directory");
    let lib = deps.join("libimpedance_ffi.a");
    assert!(
        lib.is_file(),
        "{} is missing: cargo builds it with the crate",
        lib.display()
    );
    lib
}

/// A scratch directory of this test run.
pub fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("impedance-ffi-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).expect("scratch directory");
    d
}

/// Compile `sources` with `compiler` and `flags` into `out`, linking the library.
pub fn compile(compiler: &str, flags: &[&str], sources: &[PathBuf], out: &Path) {
    let include = root().join("include");
    let status = Command::new(compiler)
        .args(flags)
        .arg("-I")
        .arg(&include)
        .arg("-I")
        .arg(root().join("crates/impedance-ffi/tests/c"))
        .args(sources)
        .arg(static_lib())
        .args(["-lpthread", "-ldl", "-lm", "-lrt", "-lgcc_s", "-lutil"])
        .arg("-o")
        .arg(out)
        .status()
        .unwrap_or_else(|e| panic!("{compiler} could not be run: {e}"));
    assert!(status.success(), "{compiler} failed on {sources:?}");
}

pub fn run(program: &Path, args: &[&str]) -> String {
    run_in(program, args, &root())
}

/// Run `program` with `args` in directory `cwd`; its stdout (panics on failure).
pub fn run_in(program: &Path, args: &[&str], cwd: &Path) -> String {
    let out = Command::new(program)
        .args(args)
        .current_dir(cwd)
        .output()
        .unwrap_or_else(|e| panic!("{} could not run: {e}", program.display()));
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "{} {args:?} failed ({}):\n{stdout}\n{}",
        program.display(),
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}
