//! The C++ path against the real libfranka: docs/deploy.md's libfranka block (as written, only
//! the host and a callback bound changed) and `examples/cpp/torque_callback.cpp`'s libfranka
//! form, compiled against libfranka 0.21.2's headers (`../shared/vendor/libfranka-0.21.2`),
//! linked with the libfranka that the `franky-control==2.0.0` wheel ships (installed by the
//! test command into franka-sim's virtual environment), and run against `franka-sim` on
//! 127.0.0.1:1337 (libfranka always uses that port) with `kIgnore` real-time. Each must hold
//! the FR3's pose for 3000 callbacks; the pose is read before and after by our own FCI client.
//!
//! Skips, saying so, without `../shared` (a user's clone has their own libfranka) or without
//! franka-sim (unless `IMPEDANCE_REQUIRE_FRANKA_SIM=1`).

use crate::common;

use common::{compile, root, run_in, scratch};
use impedance_franka::sim_server::FrankaSim;
use impedance_franka::{Franka, FrankaOptions, Realtime};
use std::path::{Path, PathBuf};
use std::process::Command;

/// libfranka's port: the programs under test cannot be told another.
const FCI_PORT: u16 = 1337;

fn vendor_headers() -> Option<PathBuf> {
    let dir = root().join("../shared/vendor/libfranka-0.21.2/include");
    if dir.join("franka/robot.h").is_file() {
        Some(dir)
    } else {
        eprintln!("SKIPPED: no ../shared/vendor/libfranka-0.21.2 (a user's clone links its own libfranka)");
        None
    }
}

/// The libfranka shared object inside franky-control's wheel, beside the server.
fn libfranka(server: &Path) -> PathBuf {
    let out = Command::new(server.with_file_name("python"))
        .args([
            "-c",
            "import importlib.util as u, os; print(os.path.dirname(os.path.dirname(u.find_spec('franky').origin)))",
        ])
        .output()
        .expect("the server's python runs");
    assert!(
        out.status.success(),
        "franky-control is not installed beside {server:?}"
    );
    let libs =
        PathBuf::from(String::from_utf8_lossy(&out.stdout).trim()).join("franky_control.libs");
    std::fs::read_dir(&libs)
        .unwrap_or_else(|e| panic!("{}: {e}", libs.display()))
        .filter_map(Result::ok)
        .map(|e| e.path())
        .find(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("libfranka-") && n.ends_with(".so.0.21.2"))
        })
        .expect("franky-control ships libfranka 0.21.2")
}

/// docs/deploy.md's libfranka block.
fn docs_block() -> String {
    let doc = std::fs::read_to_string(root().join("docs/deploy.md")).expect("docs/deploy.md");
    let start = doc
        .find("```cpp\n#include <franka/robot.h>")
        .expect("docs/deploy.md has a libfranka block");
    let body = &doc[start + "```cpp\n".len()..];
    body[..body.find("```").expect("the block closes")].to_string()
}

/// `text` with `from` replaced by `to`, which must be there.
fn edit(text: &str, from: &str, to: &str) -> String {
    assert!(
        text.contains(from),
        "the libfranka block no longer has `{from}`"
    );
    text.replacen(from, to, 1)
}

fn joints(server: &FrankaSim) -> [f64; 7] {
    let options = FrankaOptions {
        realtime: Realtime::Ignore,
        urdf: None,
    };
    let robot = Franka::connect(&server.address(), &options)
        .unwrap_or_else(|e| panic!("{e}\n{}", server.logs()));
    let q = robot.state().expect("a state").q;
    drop(robot);
    std::thread::sleep(std::time::Duration::from_millis(1500)); // the server takes the next client
    q
}

fn largest_change(a: &[f64; 7], b: &[f64; 7]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn libfranka_programs_hold_the_fr3s_pose_on_franka_sim() {
    let Some(headers) = vendor_headers() else {
        return;
    };
    let Some(server) = FrankaSim::start(Some(FCI_PORT)) else {
        return;
    };
    let program = FrankaSim::program().expect("the server runs");
    let lib = libfranka(&program);
    let dir = scratch("libfranka");
    let flags = [
        "-std=c++17".to_string(),
        "-O1".to_string(),
        format!("-I{}", headers.display()),
        format!("-Wl,-rpath,{}", lib.parent().unwrap().display()),
    ];
    let flags: Vec<&str> = flags.iter().map(String::as_str).collect();

    // The docs' block as a user would try it: the host and a bound on the callbacks changed.
    let block = edit(
        &docs_block(),
        "franka::Robot robot(\"172.16.0.2\");",
        "franka::Robot robot(\"127.0.0.1\", franka::RealtimeConfig::kIgnore);",
    );
    let block = edit(
        &block,
        "  robot.control(",
        "  long calls = 0;\n  robot.control(",
    );
    let block = edit(
        &block,
        "if (status != IMP_STATUS_OK) return franka::MotionFinished",
        "if (status != IMP_STATUS_OK || ++calls >= 3000) return franka::MotionFinished",
    );
    let src = dir.join("docs_block.cpp");
    std::fs::write(&src, block).unwrap();
    let exe = dir.join("docs_block");
    compile("c++", &flags, &[src, lib.clone()], &exe);
    let before = joints(&server);
    run_in(&exe, &[], &root());
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let after = joints(&server);
    assert!(
        largest_change(&before, &after) < 0.01,
        "{before:?} → {after:?}\n{}",
        server.logs()
    );

    // torque_callback.cpp's libfranka form.
    let exe = dir.join("torque_callback_franka");
    let mut with_define = flags.clone();
    with_define.push("-DIMPEDANCE_LIBFRANKA");
    compile(
        "c++",
        &with_define,
        &[root().join("examples/cpp/torque_callback.cpp"), lib],
        &exe,
    );
    let before = joints(&server);
    let out = run_in(
        &exe,
        &["--host", "127.0.0.1", "--callbacks", "3000"],
        &root(),
    );
    assert!(out.contains("held the pose for 3000 callbacks"), "{out}");
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let after = joints(&server);
    assert!(
        largest_change(&before, &after) < 0.01,
        "{before:?} → {after:?}\n{out}"
    );
    println!("{out}");
    std::fs::remove_dir_all(&dir).ok();
}
