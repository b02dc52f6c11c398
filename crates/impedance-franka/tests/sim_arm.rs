//! The same move and loop on our simulator (the robot handle is the only change): the Gen3 of
//! paper S0's scene (before its skin) moved 3 cm back from it by S0, S1 and a held joint PID.

use impedance_franka::{run_move, MoveLaw, MoveOptions};
use impedance_sim::realtime::SimArm;
use impedance_sim::scenarios::kinova_wall::{wall_scene, Params};
use nalgebra::Vector3;

fn arm() -> SimArm {
    let w = wall_scene(&Params::default()).unwrap();
    SimArm::new(w.scene, false).unwrap()
}

#[test]
fn every_law_runs_the_move_on_the_simulator() {
    for (law, offset) in [
        (MoveLaw::Cartesian, Vector3::new(0.0, 0.0, 0.03)),
        (MoveLaw::Hogan, Vector3::new(0.0, 0.0, 0.03)),
        (MoveLaw::Joint, Vector3::zeros()),
    ] {
        let options = MoveOptions {
            law,
            offset,
            duration: 3.0,
            k_t: 300.0,
            k_o: 30.0,
            ..MoveOptions::default()
        };
        let r = run_move(arm(), &options).unwrap_or_else(|e| panic!("{law:?}: {e}"));
        assert_eq!(r.periods - r.stop_periods, 3000, "{law:?}: {r:?}");
        assert!(r.final_position_error_m < 0.01, "{law:?}: {r:?}");
        assert!(r.stopped_still, "{law:?}: {r:?}");
        assert_eq!(r.missed_periods, 0, "{law:?}: {r:?}");
    }
}

#[test]
fn a_joint_law_refuses_a_cartesian_move() {
    let options = MoveOptions {
        law: MoveLaw::Joint,
        offset: Vector3::new(0.01, 0.0, 0.0),
        ..MoveOptions::default()
    };
    assert!(run_move(arm(), &options).is_err());
}
