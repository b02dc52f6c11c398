//! Helpers shared by the integration tests: paths, reference data, tolerances.

use std::path::PathBuf;

/// The repository root.
#[must_use]
pub fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ has a parent")
        .to_path_buf()
}

/// Path of one of our URDF files.
#[must_use]
pub fn urdf(name: &str) -> PathBuf {
    repo_root().join("urdf").join(name)
}

/// The Pinocchio reference data folder, if this checkout has one: `$IMPEDANCE_REFERENCE_DIR`,
/// else `../shared/reference` next to the repository. Users' clones have none; tests that
/// need it print why they skip.
#[must_use]
pub fn reference_dir() -> Option<PathBuf> {
    let dir = std::env::var_os("IMPEDANCE_REFERENCE_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo_root().join("..").join("shared").join("reference"));
    dir.join("index.json").is_file().then_some(dir)
}

/// Load `<reference_dir>/<robot>.json`, or `None` (with a message) if there is no reference data.
#[must_use]
pub fn load_reference(robot: &str) -> Option<serde_json::Value> {
    let Some(dir) = reference_dir() else {
        eprintln!("skipping: no reference data (set IMPEDANCE_REFERENCE_DIR or provide ../shared/reference)");
        return None;
    };
    let text = std::fs::read_to_string(dir.join(format!("{robot}.json")))
        .expect("reference file readable");
    Some(serde_json::from_str(&text).expect("reference JSON parses"))
}

/// A JSON array of numbers as a vector.
#[must_use]
pub fn vec_of(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

/// A JSON array of arrays (row-major) as rows.
#[must_use]
pub fn mat_of(v: &serde_json::Value) -> Vec<Vec<f64>> {
    v.as_array().expect("array").iter().map(vec_of).collect()
}

/// Largest absolute difference between `a` and `b`.
#[must_use]
pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "length mismatch");
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Assert `|a − b|∞ ≤ tol`, naming the quantity.
#[track_caller]
pub fn assert_close(what: &str, a: &[f64], b: &[f64], tol: f64) {
    let d = max_abs_diff(a, b);
    assert!(
        d <= tol,
        "{what}: max |diff| = {d:e} > {tol:e}\n ours: {a:?}\n ref:  {b:?}"
    );
}

pub use impedance_core::random::SplitMix64 as Rng;
