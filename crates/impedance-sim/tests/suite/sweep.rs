//! Batched runs on a thread pool equal the same runs one after another; a sweep's grid and
//! table; a failing run is a row, not a lost sweep.

use impedance_sim::scenarios::batch::{run_batch, Axis, BatchOptions, BatchRun, Grid};
use impedance_sim::scenarios::sweep::SweepTable;
use impedance_sim::scenarios::{self, ScenarioOptions};
use serde_json::Value;

fn runs() -> Vec<BatchRun> {
    let grid = Grid::parse(&["k_t=100:300:100", "joint_damping=2,5"]).unwrap();
    let mut r = grid.runs(Some(7));
    // One invalid point in the middle.
    r.insert(
        3,
        BatchRun {
            parameters: vec![("wall_stiffness".into(), "-1".into())],
            seed: Some(7),
        },
    );
    r
}

#[test]
fn a_batch_on_two_threads_equals_the_runs_one_by_one() {
    let runs = runs();
    let opts = |jobs| BatchOptions {
        jobs,
        duration: Some(1.0),
        ..BatchOptions::default()
    };
    let two = run_batch("kinova-wall", &runs, &opts(2)).unwrap();
    let one = run_batch("kinova-wall", &runs, &opts(1)).unwrap();
    assert_eq!(two.len(), runs.len());
    for (i, (a, b)) in two.iter().zip(&one).enumerate() {
        match (a, b) {
            (Ok(x), Ok(y)) => assert_eq!(x, y, "run {i}"),
            (Err(x), Err(y)) => assert_eq!(x.to_string(), y.to_string()),
            _ => panic!("run {i}: {a:?} vs {b:?}"),
        }
        // And each equals the scenario run by itself.
        let alone = scenarios::run(
            "kinova-wall",
            &runs[i].parameters,
            &ScenarioOptions {
                duration: Some(1.0),
                seed: runs[i].seed,
                ..ScenarioOptions::default()
            },
        );
        match (a, alone) {
            (Ok(x), Ok(y)) => assert_eq!(*x, y, "run {i}"),
            (Err(x), Err(y)) => assert_eq!(x.to_string(), y.to_string()),
            (a, b) => panic!("run {i}: {a:?} vs {b:?}"),
        }
    }
    assert!(two[3].is_err());
    assert_eq!(two.iter().filter(|r| r.is_ok()).count(), 6);
}

#[test]
fn logs_are_written_on_request_only() {
    let dir = std::env::temp_dir().join(format!("impedance-batch-{}", std::process::id()));
    let runs = &runs()[..2];
    run_batch(
        "kinova-wall",
        runs,
        &BatchOptions {
            duration: Some(0.2),
            out_dir: Some(dir.clone()),
            ..BatchOptions::default()
        },
    )
    .unwrap();
    assert!(dir.join("run-0.mcap").exists() && dir.join("run-1.mcap").exists());
}

#[test]
fn a_stopped_batch_leaves_the_rest_interrupted() {
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(true));
    let r = run_batch(
        "kinova-wall",
        &runs(),
        &BatchOptions {
            stop: Some(stop),
            ..BatchOptions::default()
        },
    )
    .unwrap();
    assert!(r
        .iter()
        .all(|x| matches!(x, Err(impedance_sim::SimError::Interrupted { .. }))));
    assert!(run_batch("kinova-roof", &[], &BatchOptions::default()).is_err());
}

#[test]
fn grid_axes_parse_ranges_and_lists() {
    let a = Axis::parse("k_t=50:500:10").unwrap();
    assert_eq!(a.values.len(), 46);
    assert_eq!((a.values[0].as_str(), a.values[45].as_str()), ("50", "500"));
    assert_eq!(Axis::parse("x=0:1:0.1").unwrap().values[3], "0.3");
    assert_eq!(
        Axis::parse("x=0:1:0.3").unwrap().values,
        ["0", "0.3", "0.6", "0.9"]
    );
    assert_eq!(
        Axis::parse("controller= impedance , pd").unwrap().values,
        ["impedance", "pd"]
    );
    for bad in [
        "k_t", "=1,2", "k=1:0:1", "k=0:1:0", "k=0:1", "k=a:2:1", "k=,",
    ] {
        assert!(Axis::parse(bad).is_err(), "{bad}");
    }
    assert!(Grid::parse(&["a=1,2", "a=3"]).is_err());
    let g = Grid::parse(&["a=1,2", "b=x,y,z"]).unwrap();
    assert_eq!(g.len(), 6);
    let p = g.points();
    assert_eq!(p[1], [("a".into(), "1".into()), ("b".into(), "y".into())]);
    assert_eq!(p[3][0].1, "2");
}

#[test]
fn the_table_has_a_row_per_run_with_its_status() {
    let grid = Grid::parse(&["wall_stiffness=500,-1"]).unwrap();
    let results = run_batch(
        "kinova-wall",
        &grid.runs(None),
        &BatchOptions {
            duration: Some(0.5),
            ..BatchOptions::default()
        },
    )
    .unwrap();
    let t = SweepTable::new(&grid, &results);
    let col = |name: &str| t.columns.iter().position(|c| c == name).unwrap();
    assert_eq!(t.columns[0], "wall_stiffness");
    assert_eq!(t.rows[0][col("status")], "ok");
    assert_eq!(t.rows[1][col("status")], "invalid");
    assert!(t.rows[1][col("error")]
        .as_str()
        .unwrap()
        .contains("wall_stiffness"));
    assert_eq!(t.rows[1][col("max_contact_force_n")], Value::Null);
    let csv = t.to_csv();
    assert_eq!(csv.lines().count(), 3);
    assert!(csv.lines().next().unwrap().starts_with("wall_stiffness,"));
}

#[test]
fn metrics_survive_a_json_round_trip_to_the_last_bit() {
    // A Ray worker sends its chunk's metrics as JSON text; the table must equal the threads'.
    for x in [
        0.20855962249000898_f64,
        1.0 / 3.0,
        6.02214076e23,
        5e-324,
        -2.2250738585072014e-308,
    ] {
        let v: Value = serde_json::from_str(&serde_json::json!({ "x": x }).to_string()).unwrap();
        assert_eq!(v["x"].as_f64().unwrap().to_bits(), x.to_bits(), "{x:e}");
    }
}
