//! The contact observer and the reactions on our simulator (a plant the core did not
//! integrate): S0's law pushes the Gen3's tip into kinova-wall's skin, and the momentum
//! observer, with no wrist sensor, is compared with the simulator's true contact force; then a
//! force reaction stops the push. Times are simulated periods, never wall time.

use crate::common::scenario;
use impedance_core::control::{
    Action, CartesianImpedance, CartesianImpedanceGains, Condition, ControlLaw, ForceSource,
    LawOutput, ObserverSetup, PoseReference, Reaction, RobotState, SafetyFlags, StopRamp,
    Supervision,
};
use impedance_core::spring::SpatialSpring;
use impedance_core::{Data, Model};
use impedance_sim::scenarios::kinova_wall::{wall_scene, Params, WallScene};
use nalgebra::Vector3;

/// The observer's gain K_O [1/s]: time constant 20 ms.
const GAIN: f64 = 50.0;

/// One period's record: simulated time, the true contact force along +x (the push into the
/// skin, robot on wall, from the simulator's contact forces), the observer's estimate of it,
/// the largest joint speed and the flags.
struct Record {
    t: f64,
    true_fx: f64,
    observed: Vector3<f64>,
    speed: f64,
    flags: SafetyFlags,
}

fn observer(model: &Model) -> ObserverSetup {
    ObserverSetup {
        gain: GAIN,
        frame: model.ee_frame(),
        damping: 0.01,
    }
}

/// S0's law of kinova-wall (its default gains) under `supervision`, on `p`'s scene, for
/// `duration` [s]: the tip follows the scenario's trajectory (home to 5 cm inside the skin)
/// unless `hold`, which keeps it at home; `push` [N] on the tip from 0.5 s.
fn run(
    p: &Params,
    supervision: Supervision,
    duration: f64,
    hold: bool,
    push: Vector3<f64>,
) -> Vec<Record> {
    let WallScene {
        mut scene,
        q_home,
        home,
        trajectory,
        ..
    } = wall_scene(p).unwrap();
    let model = scene.robots[0].model.clone();
    let dt = scene.config.dt;
    let mut data = Data::new(&model);
    let spring = SpatialSpring::diagonal(Vector3::repeat(p.k_t), Vector3::repeat(p.k_o)).unwrap();
    let gains = CartesianImpedanceGains::new(spring, &vec![p.joint_damping; model.nv()]).unwrap();
    let mut law =
        CartesianImpedance::new_checked(&model, &mut data, model.ee_frame(), gains, &q_home, dt)
            .unwrap()
            .with_supervision(supervision);
    let mut out = law.blank_output(&model);
    scene.schedule_external_force(0, push, 0.5);
    let (mut q, mut qd) = (vec![0.0; 7], vec![0.0; 7]);
    let mut records = Vec::new();
    while scene.time() < duration - 1e-9 {
        let t = scene.time();
        scene.sense(0, &mut q, &mut qd);
        let wrench = scene.wrist_wrench_true(0);
        let reference = if hold {
            PoseReference::from(home)
        } else {
            PoseReference::from(trajectory.sample(t).unwrap())
        };
        law.feed_reference();
        let state = RobotState::new(&q, &qd).with_wrench(wrench);
        law.update_into(&model, &mut data, &state, &reference, dt, &mut out)
            .unwrap();
        let parts = &out.torques()[0];
        let observed = law
            .supervision()
            .and_then(Supervision::external_wrench)
            .unwrap()
            .force;
        records.push(Record {
            t,
            true_fx: wrench.force.x,
            observed,
            speed: qd.iter().fold(0.0, |m, v| m.max(v.abs())),
            flags: parts.flags,
        });
        scene.set_torques(0, parts.tau()).unwrap();
        scene.step();
    }
    records
}

fn mean(xs: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = xs.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    s / n as f64
}

#[test]
fn the_observer_reads_the_wall_force_without_a_sensor_within_2_percent_and_a_delay_of_its_time_constant(
) {
    let p = Params::default();
    let model = wall_scene(&p).unwrap().scene.robots[0].model.clone();
    let records = run(
        &p,
        Supervision::new()
            .with_observer(&model, observer(&model))
            .unwrap(),
        4.0,
        false,
        Vector3::zeros(),
    );
    // Steady state: the last second, the arm at rest in the skin.
    let late = || records.iter().filter(|r| r.t >= 3.0);
    let f_true = mean(late().map(|r| r.true_fx));
    let f_obs = mean(late().map(|r| r.observed.x));
    let steady_error = (f_obs - f_true).abs() / f_true;
    // While the force rises (the trajectory enters the skin), a first-order observer of a
    // slowly changing force lags it by its time constant: the delay that best aligns the
    // two, in periods.
    let rising: Vec<usize> = (0..records.len())
        .filter(|&k| records[k].t > 0.5 && records[k].t < 2.5)
        .collect();
    let misfit = |d: usize| -> f64 {
        rising
            .iter()
            .map(|&k| (records[k].observed.x - records[k - d].true_fx).powi(2))
            .sum()
    };
    let delay = (0..80)
        .min_by(|a, b| misfit(*a).total_cmp(&misfit(*b)))
        .unwrap();
    let dt = records[1].t - records[0].t;
    let off_axis = late().map(|r| r.observed.yz().norm()).fold(0.0, f64::max);
    println!(
        "kinova-wall observer (K_O = {GAIN}/s): steady {f_obs:.4} N vs true {f_true:.4} N \
         ({:.3} % error), off-axis ≤ {off_axis:.3} N, delay {delay} periods ({:.1} ms; 1/K_O = {:.1} ms)",
        100.0 * steady_error,
        delay as f64 * dt * 1e3,
        1e3 / GAIN
    );
    assert!(f_true > 3.0, "the tip pushes the skin: {f_true} N");
    assert!(steady_error < 0.02, "steady error {steady_error}");
    assert!(off_axis < 0.05 * f_true, "off-axis {off_axis} N");
    let tau = 1.0 / GAIN / dt;
    assert!(
        (delay as f64) > 0.5 * tau && (delay as f64) < 1.5 * tau + 1.0,
        "delay {delay} periods vs 1/K_O = {tau} periods"
    );
}

#[test]
fn the_observer_follows_a_step_push_on_a_moving_arm_with_its_time_constant() {
    // The skin out of reach; a 10 N push down on the tip from 0.5 s moves the compliant arm,
    // and the observer (on the moving arm, from the model's M, C and g) sees the push.
    let p = Params {
        wall_offset: 0.5,
        ..Params::default()
    };
    let model = wall_scene(&p).unwrap().scene.robots[0].model.clone();
    let push = Vector3::new(0.0, 0.0, -10.0);
    let records = run(
        &p,
        Supervision::new()
            .with_observer(&model, observer(&model))
            .unwrap(),
        1.5,
        true,
        push,
    );
    // The robot exerts −push on its environment.
    let along = |r: &Record| r.observed.dot(&(-push.normalize()));
    let onset = records.iter().position(|r| r.t >= 0.5).unwrap();
    let before = records[..onset]
        .iter()
        .map(along)
        .fold(0.0, |m: f64, x| m.max(x.abs()));
    let t63 = records[onset..]
        .iter()
        .position(|r| along(r) >= 0.632 * push.norm())
        .expect("the observer reaches 63 %");
    let moved = records[onset..].iter().map(|r| r.speed).fold(0.0, f64::max);
    let settled = mean(records.iter().filter(|r| r.t >= 1.2).map(along));
    println!(
        "step push 10 N: before {before:.4} N, t63 {t63} periods (1/K_O = {} periods), \
         settled {settled:.4} N, peak joint speed {moved:.3} rad/s",
        1.0 / GAIN / 1e-3
    );
    assert!(moved > 0.02, "the arm moves under the push: {moved} rad/s");
    assert!(before < 0.1, "no push, no force: {before} N");
    // t63 of a first-order filter is its time constant; the observer starts one period late
    // (it reads the period's torque after it was applied).
    assert!((18..=22).contains(&t63), "t63 = {t63} periods");
    assert!(
        (settled - push.norm()).abs() < 0.02 * push.norm(),
        "settled {settled} N"
    );
}

/// What one reaction run shows: the period the true force crossed the threshold, the period
/// the reaction fired, the peak true force [N], the period the stop ended at rest, the final
/// force [N].
struct Stopped {
    crossed: usize,
    fired: usize,
    peak: f64,
    at_rest: Option<usize>,
    last: f64,
}

fn react(
    p: &Params,
    model: &Model,
    source: ForceSource,
    threshold: f64,
    ramp: StopRamp,
) -> Stopped {
    let reaction = Reaction {
        condition: Condition::Force {
            source,
            axis: Vector3::x(),
            above: threshold,
        },
        action: Action::Stop,
    };
    let supervision = Supervision::new()
        .with_observer(model, observer(model))
        .unwrap()
        .with_stop(ramp)
        .unwrap()
        .with_reaction(model.nv(), reaction)
        .unwrap();
    let records = run(p, supervision, 4.0, false, Vector3::zeros());
    let fired = records.iter().position(|r| r.flags.reacted).expect("fired");
    assert!(records[fired..].iter().all(|r| r.flags.stopping));
    assert!(records[..fired].iter().all(|r| !r.flags.stopping));
    Stopped {
        crossed: records.iter().position(|r| r.true_fx > threshold).unwrap(),
        fired,
        peak: records.iter().map(|r| r.true_fx).fold(0.0, f64::max),
        at_rest: records.iter().position(|r| r.flags.stopped),
        last: records.last().unwrap().true_fx,
    }
}

#[test]
fn a_force_reaction_stops_the_push_soon_after_the_true_force_crosses_its_threshold() {
    let p = Params::default();
    let model = wall_scene(&p).unwrap().scene.robots[0].model.clone();
    let threshold = 2.0;
    let free = run(
        &p,
        Supervision::new()
            .with_observer(&model, observer(&model))
            .unwrap(),
        4.0,
        false,
        Vector3::zeros(),
    );
    let unstopped = free.iter().map(|r| r.true_fx).fold(0.0, f64::max);
    println!("kinova-wall without a reaction: peak {unstopped:.3} N");
    for source in [ForceSource::Sensor, ForceSource::Observer] {
        let mut peaks = Vec::new();
        for ramp_time in [0.3, StopRamp::default().ramp_time, 0.0] {
            let ramp = StopRamp {
                ramp_time,
                ..StopRamp::default()
            };
            let s = react(&p, &model, source, threshold, ramp);
            println!(
                "{source:?} > {threshold} N, ramp {ramp_time} s: true force crossed in period {}, \
                 fired in {}, peak {:.3} N, at rest in {:?}, final {:.3} N",
                s.crossed, s.fired, s.peak, s.at_rest, s.last
            );
            // The sensor reads the force in the period it is there; the observer, a force
            // still rising, within two of its time constants (20 ms each).
            let allowed = match source {
                ForceSource::Sensor => 0,
                ForceSource::Observer => (2.0 / GAIN / 1e-3) as usize,
            };
            assert!(
                s.fired >= s.crossed && s.fired - s.crossed <= allowed,
                "{source:?}: crossed {} fired {}",
                s.crossed,
                s.fired
            );
            let at_rest = s.at_rest.expect("the stop ends at rest");
            assert!(
                at_rest > s.fired && at_rest - s.fired < 1000,
                "at rest in {at_rest}"
            );
            // g − D q̇ does not push: the skin pushes the arm back out of contact.
            assert!(s.last < 0.05, "{source:?}: still {} N on the wall", s.last);
            peaks.push(s.peak);
        }
        // The arm coasts into the skin after the stop begins (its momentum, the fraction of
        // the law's push still in the ramp): the shorter the ramp, the lower the peak, and the
        // default stays well below the push without a reaction.
        assert!(
            peaks[0] > peaks[1] && peaks[1] > peaks[2],
            "{source:?}: {peaks:?}"
        );
        assert!(
            peaks[1] < unstopped - 1.0,
            "{source:?}: {peaks:?} vs {unstopped}"
        );
    }
}

#[test]
fn kinova_walls_stop_above_switch_stops_the_push_and_is_off_by_default() {
    let plain = scenario("kinova-wall", &[]).unwrap();
    let stopped = scenario("kinova-wall", &[("stop_above", "2")]).unwrap();
    let f = |m: &serde_json::Value, k: &str| m[k].as_f64().unwrap();
    println!(
        "kinova-wall: max force {} N, steady {} N; with stop_above = 2 N: max {} N, steady {} N",
        f(&plain, "max_contact_force_n"),
        f(&plain, "steady_contact_force_n"),
        f(&stopped, "max_contact_force_n"),
        f(&stopped, "steady_contact_force_n")
    );
    assert_eq!(plain["parameters"]["stop_above"], 0.0);
    assert!(f(&plain, "steady_contact_force_n") > 4.0);
    // Stopped, the arm lets go of the skin; the push overshoots the threshold by its momentum.
    assert!(f(&stopped, "steady_contact_force_n") < 0.05);
    assert!(f(&stopped, "max_contact_force_n") < f(&plain, "max_contact_force_n") - 1.0);
    let e = scenario("kinova-wall", &[("stop_above", "-1")]);
    assert!(e.unwrap_err().to_string().contains("stop_above"));
}

#[test]
fn compliant_bases_stop_above_switch_stops_the_push_past_it_and_is_off_by_default() {
    let set = |extra: &[(&str, &str)]| {
        let mut s = vec![("bases", "gap"), ("omega_f", "12.56")];
        s.extend_from_slice(extra);
        scenario("compliant-base", &s).unwrap()
    };
    let plain = set(&[]);
    let stopped = set(&[("stop_above", "16")]);
    assert_eq!(plain["parameters"]["stop_above"], 0.0);
    let runs = |m: &serde_json::Value| m["runs"].as_array().unwrap().clone();
    let (p, s) = (runs(&plain), runs(&stopped));
    let f = |r: &serde_json::Value, k: &str| r[k].as_f64().unwrap();
    for (a, b) in p.iter().zip(&s) {
        println!(
            "compliant-base gap, {} α {:?}: peak {} N, steady error {} N; with stop_above = 16 N: \
             peak {} N, steady error {} N",
            a["controller"],
            a["alpha"],
            f(a, "peak_force_n"),
            f(a, "steady_error_n"),
            f(b, "peak_force_n"),
            f(b, "steady_error_n")
        );
        if f(a, "peak_force_n") < 16.0 {
            // Never past the threshold: the run is the same, bit for bit.
            assert_eq!(a, b);
        } else {
            // The fixed-offset baseline overshoots 15 N on the gap base's steel stop: the
            // sensor's reaction stops it just past 16 N and the law lets go.
            assert!(f(b, "peak_force_n") < f(a, "peak_force_n"), "{a} vs {b}");
            assert!(f(b, "peak_force_n") < 16.5, "{b}");
            assert!(f(b, "steady_error_n") > 10.0, "{b}");
        }
    }
    assert!(
        p.iter().any(|r| f(r, "peak_force_n") > 16.0),
        "a run passes 16 N"
    );
    let e = scenario("compliant-base", &[("stop_above", "-1")]);
    assert!(e.unwrap_err().to_string().contains("stop_above"));
}

#[test]
fn ur5_tracking_and_beyhan_walls_stop_above_switches_stop_the_push() {
    let run = |name: &str, set: &[(&str, &str)]| scenario(name, set).unwrap();
    let f = |m: &serde_json::Value, k: &str| m[k].as_f64().unwrap();
    // S1 presses 10 N on the plate; stopped on the observer's 8 N it lets go of it.
    let (plain, stopped) = (
        run("ur5-tracking", &[]),
        run("ur5-tracking", &[("stop_above", "8")]),
    );
    println!(
        "ur5-tracking: max {} N, steady {} N; stop_above = 8 N: max {} N, steady {} N",
        f(&plain, "max_contact_force_n"),
        f(&plain, "steady_contact_force_n"),
        f(&stopped, "max_contact_force_n"),
        f(&stopped, "steady_contact_force_n")
    );
    assert_eq!(plain["parameters"]["stop_above"], 0.0);
    assert!(f(&plain, "steady_contact_force_n") > 9.5);
    assert!(f(&stopped, "max_contact_force_n") < 9.0);
    assert!(f(&stopped, "max_contact_force_n") > 8.0);
    assert!(f(&stopped, "steady_contact_force_n") < 0.05);
    // The free-space phase is before any contact: the same tracking.
    assert_eq!(
        plain["max_tracking_error_m"],
        stopped["max_tracking_error_m"]
    );
    // S2's joint PID hits the wall at 24 N; stopped on the observer's 10 N, it peaks far
    // lower (the impact's momentum still carries it past); the C-IC runs never reach 10 N.
    let (plain, stopped) = (
        run("beyhan-wall", &[]),
        run("beyhan-wall", &[("stop_above", "10")]),
    );
    println!(
        "beyhan-wall: PID peak {} N, C-IC {} N; stop_above = 10 N: PID {} N, C-IC {} N",
        f(&plain, "peak_force_pid_n"),
        f(&plain, "peak_force_cic_n"),
        f(&stopped, "peak_force_pid_n"),
        f(&stopped, "peak_force_cic_n")
    );
    assert!(f(&plain, "peak_force_pid_n") > 20.0);
    assert!(f(&stopped, "peak_force_pid_n") < f(&plain, "peak_force_pid_n") - 5.0);
    assert_eq!(plain["peak_force_cic_n"], stopped["peak_force_cic_n"]);
    assert_eq!(plain["overshoot_by_zeta"], stopped["overshoot_by_zeta"]);
    for name in ["ur5-tracking", "beyhan-wall"] {
        let e = scenario(name, &[("stop_above", "-1")]);
        assert!(e.unwrap_err().to_string().contains("stop_above"), "{name}");
    }
}
