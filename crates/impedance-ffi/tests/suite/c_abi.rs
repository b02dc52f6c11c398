//! C and C++ programs compiled with the system `cc`/`c++` against `include/impedance.h`
//! (and `impedance.hpp`) and this crate's static library, run here:
//! * S0's kinova-wall task for 5 s through the ABI, whose torques must equal the Rust
//!   scenario's bit for bit;
//! * bad inputs through the ABI: status codes and messages, never an abort;
//! * the C++ wrapper under AddressSanitizer and UndefinedBehaviorSanitizer.

use crate::common;

use common::{compile, root, run, scratch};
use impedance_sim::scenarios::{self, ScenarioOptions};
use std::path::Path;
use std::sync::{Arc, Mutex};

const SECONDS: f64 = 5.0;

fn read_doubles(path: &Path) -> Vec<f64> {
    std::fs::read(path)
        .expect("torque file")
        .chunks_exact(8)
        .map(|b| f64::from_ne_bytes(b.try_into().expect("8 bytes")))
        .collect()
}

/// The Rust scenario's commanded torques over the same seconds.
fn rust_torques() -> Vec<f64> {
    let record = Arc::new(Mutex::new(Vec::new()));
    let options = ScenarioOptions {
        duration: Some(SECONDS),
        record_torques: Some(record.clone()),
        ..ScenarioOptions::default()
    };
    let metrics = scenarios::run("kinova-wall", &[], &options).expect("the scenario runs");
    assert!(
        metrics["max_contact_force_n"].as_f64().unwrap() > 1.0,
        "contact happened"
    );
    let torques = record.lock().unwrap().clone();
    torques
}

fn assert_bitwise(what: &str, ours: &[f64], rust: &[f64]) {
    assert_eq!(ours.len(), rust.len(), "{what}: number of torques");
    assert_eq!(rust.len(), 7 * (SECONDS * 1000.0) as usize);
    if let Some(i) = ours
        .iter()
        .zip(rust)
        .position(|(a, b)| a.to_bits() != b.to_bits())
    {
        panic!(
            "{what}: torque {} of step {} differs: {:e} vs the Rust scenario's {:e}",
            i % 7,
            i / 7,
            ours[i],
            rust[i]
        );
    }
}

#[test]
fn c_and_cpp_run_kinova_wall_through_the_abi_bit_for_bit() {
    let dir = scratch("wall");
    let urdf = root().join("urdf/kinova_gen3.urdf");
    let c = dir.join("kinova_wall_c");
    compile(
        "cc",
        &["-std=c11", "-Wall", "-Wextra", "-Werror", "-pedantic"],
        &[root().join("crates/impedance-ffi/tests/c/kinova_wall.c")],
        &c,
    );
    let cpp = dir.join("kinova_wall_cpp");
    compile(
        "c++",
        &["-std=c++17", "-Wall", "-Wextra", "-Werror", "-pedantic"],
        &[root().join("crates/impedance-ffi/tests/c/kinova_wall.cpp")],
        &cpp,
    );
    let rust = rust_torques();
    for (name, program) in [("C", &c), ("C++", &cpp)] {
        let out = dir.join(format!("{name}.bin"));
        let seconds = SECONDS.to_string();
        let stdout = run(
            program,
            &[urdf.to_str().unwrap(), out.to_str().unwrap(), &seconds],
        );
        assert!(stdout.contains("steps 5000"), "{name}: {stdout}");
        assert_bitwise(name, &read_doubles(&out), &rust);
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_inputs_through_the_abi_are_status_codes_with_messages() {
    let dir = scratch("bad");
    let program = dir.join("bad_inputs");
    compile(
        "cc",
        &["-std=c11", "-Wall", "-Wextra", "-Werror", "-pedantic"],
        &[root().join("crates/impedance-ffi/tests/c/bad_inputs.c")],
        &program,
    );
    let urdf = root().join("urdf/kinova_gen3.urdf");
    let stdout = run(&program, &[urdf.to_str().unwrap()]);
    assert!(stdout.contains("all bad inputs refused"), "{stdout}");
    // The wrapper's own Span (C++17) and std::span (C++20).
    for std in ["-std=c++17", "-std=c++20"] {
        let cpp = dir.join(format!("bad_inputs_cpp{}", &std[8..]));
        compile(
            "c++",
            &[std, "-Wall", "-Wextra", "-Werror", "-pedantic"],
            &[root().join("crates/impedance-ffi/tests/c/bad_inputs.cpp")],
            &cpp,
        );
        let stdout = run(&cpp, &[urdf.to_str().unwrap()]);
        assert!(stdout.contains("all C++ errors raised"), "{std}: {stdout}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_cpp_header_is_clean_under_address_and_undefined_behaviour_sanitizers() {
    // The wrapper and its callers compiled with ASan + UBSan (any report aborts the program):
    // the error paths (among them a `qd` shorter than `q`, refused before the C call could
    // read past it) and half a second of the kinova-wall loop.
    let dir = scratch("sanitized");
    let flags = [
        "-std=c++17",
        "-g",
        "-fsanitize=address,undefined",
        "-fno-sanitize-recover=all",
        "-fno-omit-frame-pointer",
        "-Wall",
        "-Wextra",
        "-Werror",
    ];
    let urdf = root().join("urdf/kinova_gen3.urdf");
    let urdf = urdf.to_str().unwrap();
    let bad = dir.join("bad_inputs_asan");
    compile(
        "c++",
        &flags,
        &[root().join("crates/impedance-ffi/tests/c/bad_inputs.cpp")],
        &bad,
    );
    let stdout = run(&bad, &[urdf]);
    assert!(stdout.contains("all C++ errors raised"), "{stdout}");
    let wall = dir.join("kinova_wall_asan");
    compile(
        "c++",
        &flags,
        &[root().join("crates/impedance-ffi/tests/c/kinova_wall.cpp")],
        &wall,
    );
    let out = dir.join("asan.bin");
    let stdout = run(&wall, &[urdf, out.to_str().unwrap(), "0.5"]);
    assert!(stdout.contains("steps 500"), "{stdout}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_torque_callback_example_builds_and_prints_its_latency_table() {
    let dir = scratch("callback");
    let program = dir.join("torque_callback");
    compile(
        "c++",
        &[
            "-std=c++17",
            "-O2",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
        ],
        &[root().join("examples/cpp/torque_callback.cpp")],
        &program,
    );
    let urdf = root().join("urdf/kinova_gen3.urdf");
    let urdf = urdf.to_str().unwrap();
    // Unpaced, the whole scenario; paced at 1 kHz, a short while (timings are printed, never
    // asserted: this machine is shared).
    let fast = run(&program, &["--fast", "--urdf", urdf]);
    assert!(fast.contains("unpaced loop, 6000 ticks"), "{fast}");
    let paced = run(&program, &["--seconds", "0.3", "--urdf", urdf]);
    assert!(paced.contains("paced 1 kHz loop, 300 ticks"), "{paced}");
    for out in [&fast, &paced] {
        assert!(out.contains("p50") && out.contains("p99.9") && out.contains("max"));
        assert!(out.contains("imp_cartesian_update (ABI call)"));
        assert!(out.contains("missed deadlines:"));
    }
    println!("{fast}{paced}");
    std::fs::remove_dir_all(&dir).ok();
}
