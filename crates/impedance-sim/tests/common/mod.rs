//! Helpers for the simulator tests.
#![allow(dead_code)]

use std::path::PathBuf;

pub const ROBOTS: [&str; 5] = [
    "kinova_gen3.urdf",
    "ur5.urdf",
    "kuka_iiwa14.urdf",
    "franka_panda.urdf",
    "beyhan_3dof.urdf",
];

pub fn urdf(name: &str) -> String {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../urdf")
        .join(name);
    std::fs::read_to_string(p).expect("URDF readable")
}

/// A test's own path under the temporary directory (`impedance-<what>-<pid>-<name>`), removed
/// with what it holds when the test ends — logs run to hundreds of megabytes — and kept when
/// the test fails, to look at.
pub struct Tmp(PathBuf);

impl Tmp {
    pub fn new(what: &str, name: &str) -> Tmp {
        let pid = std::process::id();
        Tmp(std::env::temp_dir().join(format!("impedance-{what}-{pid}-{name}")))
    }
}

impl AsRef<std::path::Path> for Tmp {
    fn as_ref(&self) -> &std::path::Path {
        &self.0
    }
}

impl std::ops::Deref for Tmp {
    type Target = PathBuf;
    fn deref(&self) -> &PathBuf {
        &self.0
    }
}

impl Drop for Tmp {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.0).or_else(|_| std::fs::remove_file(&self.0));
        }
    }
}

/// Scenario `name` at its defaults but for `set` (`--set KEY=VALUE` pairs): its metrics.
///
/// # Errors
/// What the scenario refuses (a bad value names its key).
pub fn scenario(name: &str, set: &[(&str, &str)]) -> impedance_sim::Result<serde_json::Value> {
    let set: Vec<(String, String)> = set
        .iter()
        .map(|(k, v)| ((*k).into(), (*v).into()))
        .collect();
    impedance_sim::scenarios::run(
        name,
        &set,
        &impedance_sim::scenarios::ScenarioOptions::default(),
    )
}
