//! A relative move of the end-effector on any robot of the real-time loop, with its metrics:
//! what `impedance robot franka … --move DX,DY,DZ` runs, and what the tests and the side-by-side
//! script measure. The same function drives our simulator ([`SimArm`]) and a Franka.
//!
//! [`SimArm`]: impedance_sim::realtime::SimArm

use impedance_core::control::params::{self as law_params, Described, Gain};
use impedance_core::control::{
    AxisMode, CartesianImpedance, HoganGains, HoganImpedance, HoganReference, JointPid,
    JointPidGains, JointReference, PoseReference, Selection, StiffnessFrame,
};
use impedance_core::spatial::{Twist, Wrench};
use impedance_core::{frame_placement, Data, Model, Vector6};
use impedance_sim::error::config;
use impedance_sim::realtime::{
    LogWriter, LoopLaw, LoopOptions, LoopStats, Reading, RealtimeLoop, RealtimeRobot, Sample,
};
use impedance_sim::{Result, SimError};
use nalgebra::{Isometry3, Vector3};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// Which law moves the arm.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MoveLaw {
    /// S0: the co-stiffness spatial spring with Cartesian and joint damping.
    Cartesian,
    /// S1: Hogan's impedance over inverse dynamics (critically damped, 2 kg / 0.2 kg·m² apparent).
    Hogan,
    /// Joint PID holding the start posture (no Cartesian move).
    Joint,
}

impl MoveLaw {
    /// From its CLI name.
    ///
    /// # Errors
    /// An unknown name.
    pub fn parse(name: &str) -> Result<Self> {
        match name {
            "cartesian" => Ok(MoveLaw::Cartesian),
            "hogan" => Ok(MoveLaw::Hogan),
            "joint" => Ok(MoveLaw::Joint),
            other => Err(SimError::InvalidValue {
                key: "--law".into(),
                value: other.into(),
                reason: "one of cartesian, hogan, joint".into(),
            }),
        }
    }
}

/// A relative move.
#[derive(Debug, Clone)]
pub struct MoveOptions {
    /// The law.
    pub law: MoveLaw,
    /// The move of the end-effector in the base frame \[m\].
    pub offset: Vector3<f64>,
    /// Control-phase duration, robot time \[s\].
    pub duration: f64,
    /// Time over which the target moves (minimum jerk) \[s\].
    pub ramp: f64,
    /// Translational stiffness [N/m].
    pub k_t: f64,
    /// Rotational stiffness [N·m/rad].
    pub k_o: f64,
    /// Joint friction compensation for the law (the `friction` object of a law's
    /// description, e.g. what `impedance identify friction franka HOST --out F.json` wrote);
    /// `None`: none.
    pub friction: Option<impedance_core::control::params::Friction>,
    /// The law's supervision (contact observer, reactions, watchdog, stop: the `supervision`
    /// object of a law's description); `None`: none.
    pub supervision: Option<impedance_core::control::params::Supervision>,
    /// S0's selected axes (hybrid force/motion: the `selection` object of a Cartesian law's
    /// description, e.g. base z force-controlled from the observer); `None`: every axis
    /// compliant. Only for [`MoveLaw::Cartesian`].
    pub selection: Option<impedance_core::control::params::SelectedAxes>,
    /// S0's admittance (the `admittance` object of a Cartesian law's description: the target
    /// displaced by a mass–damper–spring driven by the measured wrench or, on a robot without
    /// a wrist sensor, the observer's estimate); `None`: none. Only for [`MoveLaw::Cartesian`].
    pub admittance: Option<impedance_core::control::params::SensorAdmittance>,
    /// Write the run's MCAP log here.
    pub out: Option<PathBuf>,
    /// Set to stop the run early (Ctrl-C): the calm stop follows.
    pub stop: Arc<AtomicBool>,
    /// Called every few ms while the run goes on; `true` stops it like `stop` (Python's
    /// signal check).
    pub poll: Option<impedance_sim::runner::Poll>,
}

impl Default for MoveOptions {
    fn default() -> Self {
        MoveOptions {
            law: MoveLaw::Cartesian,
            offset: Vector3::zeros(),
            duration: 4.0,
            ramp: 1.0,
            k_t: 500.0,
            k_o: 50.0,
            friction: None,
            supervision: None,
            selection: None,
            admittance: None,
            out: None,
            stop: Arc::new(AtomicBool::new(false)),
            poll: None,
        }
    }
}

/// What a move measured, from the loop's own samples (robot time).
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct MoveReport {
    /// `|p_E − p_goal|` at the end of the control phase \[m\].
    pub final_position_error_m: f64,
    /// The largest `|p_E − p_D|` from the moving target during the control phase \[m\].
    pub max_position_error_m: f64,
    /// The largest `|p_E − p_D|` along the axes the target moves: with a
    /// [`selection`](MoveOptions::selection), its compliant linear axes only (a force or free
    /// axis does not follow the target); without one, [`max_position_error_m`](Self::max_position_error_m) \[m\].
    pub max_path_error_m: f64,
    /// The largest travel past the goal along the move (0 when it never passes it) \[m\].
    pub overshoot_m: f64,
    /// Robot time from the start after which `|p_E − p_goal|` stays within 5 % of the move
    /// (NaN if it never settles; 0 for a zero move that never leaves the band) \[s\].
    pub settling_time_s: f64,
    /// Periods stepped (control and calm stop).
    pub periods: u64,
    /// Periods the robot's clock skipped.
    pub missed_periods: u64,
    /// The largest torque change between consecutive commands [N·m/s].
    pub peak_torque_rate_nm_s: f64,
    /// Periods whose command the robot's limits changed.
    pub limited_periods: u64,
    /// Periods of the calm stop.
    pub stop_periods: u64,
    /// Whether the calm stop ended with the arm still.
    pub stopped_still: bool,
    /// Robot time of the control phase \[s\].
    pub control_time_s: f64,
    /// The robot's clock at the control phase's first period \[s\] (to place the run in a
    /// record kept on the robot's time, as a simulated server's).
    pub start_robot_time_s: f64,
    /// Whether the run was stopped early (Ctrl-C).
    pub interrupted: bool,
    /// Robot time from the start at which a reaction of the supervision first fired \[s\]
    /// (`None`: none fired or no supervision).
    pub reaction_time_s: Option<f64>,
    /// The observer's force (what the tip exerts, its norm) in the period the reaction fired
    /// \[N\] (`None`: no reaction or no observer).
    pub observed_force_at_reaction_n: Option<f64>,
    /// The largest force the observer estimated during the control phase \[N\] (0 without an
    /// observer).
    pub peak_observed_force_n: f64,
    /// The observer's force (what the tip exerts, base axes) averaged over the last second of
    /// the control phase (its last half when shorter) \[N\] (`None`: no observer).
    pub mean_observed_force_n: Option<[f64; 3]>,
    /// The external force the robot reports (a Franka's `O_F_ext_hat_K`, our simulator's
    /// contact wrench), base axes, averaged over the same window \[N\].
    pub mean_reported_force_n: [f64; 3],
    /// Whether the supervision's own stop had ended, the arm at rest, when the control phase
    /// ended.
    pub law_stopped: bool,
    /// Where the log was written.
    pub log: Option<String>,
}

/// Minimum jerk from 0 to 1 over `[0, 1]`.
fn min_jerk(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

#[derive(Default)]
struct Track {
    start: Option<f64>,
    end_error: f64,
    max_error: f64,
    max_path_error: f64,
    overshoot: f64,
    last_outside: f64,
    end_t: f64,
    reaction: Option<(f64, Option<f64>)>,
    peak_observed: f64,
    observed_sum: Vector3<f64>,
    observed_n: u32,
    reported_sum: Vector3<f64>,
    reported_n: u32,
}

/// The linear axes a selection leaves following the target: its frame and, per axis, whether
/// it is compliant.
struct Followed {
    frame: StiffnessFrame,
    linear: [bool; 3],
}

impl Followed {
    fn of(selection: &Selection) -> Self {
        let m = selection.modes();
        Followed {
            frame: selection.frame(),
            linear: [0, 1, 2].map(|i| m[i] == AxisMode::Impedance),
        }
    }

    /// `e` (world axes) without its components along the axes that do not follow the target.
    fn project(&self, e: Vector3<f64>, r_wd: &nalgebra::Matrix3<f64>) -> Vector3<f64> {
        let r = self.frame.axes(r_wd);
        let mut local = r.transpose() * e;
        for (x, on) in local.iter_mut().zip(self.linear) {
            if !on {
                *x = 0.0;
            }
        }
        r * local
    }
}

/// Run `options`' move on `robot`; the metrics, after the calm stop.
///
/// # Errors
/// Robot faults, law errors, a limit broken (after the calm stop), log errors.
pub fn run_move<R: RealtimeRobot>(mut robot: R, options: &MoveOptions) -> Result<MoveReport> {
    if !(options.duration > 0.0 && options.duration.is_finite() && options.ramp >= 0.0) {
        return Err(config(
            "the duration must be positive and the ramp non-negative",
        ));
    }
    if options.law == MoveLaw::Joint && options.offset.norm() > 0.0 {
        return Err(config(
            "the joint law holds the start posture: give no --move",
        ));
    }
    if options.law != MoveLaw::Cartesian
        && (options.selection.is_some() || options.admittance.is_some())
    {
        return Err(config(
            "selected axes and the admittance are S0's: give --law cartesian with them",
        ));
    }
    let followed = match &options.selection {
        Some(s) => Some(Followed::of(&s.build()?)),
        None => None,
    };
    // The window of the observer's mean: the control phase's last second (or half).
    let mean_from = options.duration - (options.duration / 2.0).min(1.0);
    let model = robot.model().clone();
    let nv = model.nv();
    let mut now = Reading::new(nv);
    robot.read_now(&mut now)?;
    let q0 = &now.q[..nv];
    let start = frame_placement(&model, &mut Data::new(&model), q0, model.ee_frame())?;
    let goal = Isometry3::from_parts(
        (start.translation.vector + options.offset).into(),
        start.rotation,
    );
    let steps = (options.duration / robot.dt()).round() as u64;
    let loop_options = LoopOptions {
        max_steps: Some(steps.max(1)),
        ..LoopOptions::default()
    };
    let track = Arc::new(Mutex::new(Track::default()));
    let names: Vec<String> = model
        .joint_names()
        .iter()
        .map(|n| (*n).to_string())
        .collect();
    let (writer, sink) = {
        let track = track.clone();
        let (p0, g) = (start.translation.vector, goal.translation.vector);
        let band = 0.05 * options.offset.norm();
        LogWriter::tapped(options.out.as_deref(), names, move |s: &Sample| {
            if s.stopping {
                return;
            }
            if let Ok(mut k) = track.lock() {
                let t0 = *k.start.get_or_insert(s.t);
                let p = s.tip.translation.vector;
                let target = s.target.map_or(g, |x| x.translation.vector);
                k.max_error = k.max_error.max((p - target).norm());
                let path = match (&followed, s.target) {
                    (Some(f), Some(x)) => {
                        f.project(p - target, x.rotation.to_rotation_matrix().matrix())
                    }
                    (Some(f), None) => {
                        f.project(p - target, start.rotation.to_rotation_matrix().matrix())
                    }
                    (None, _) => p - target,
                };
                k.max_path_error = k.max_path_error.max(path.norm());
                k.end_error = (p - g).norm();
                let dir = g - p0;
                if dir.norm() > 0.0 {
                    let past = (p - g).dot(&dir.normalize());
                    k.overshoot = k.overshoot.max(past);
                }
                if (p - g).norm() > band {
                    k.last_outside = s.t - t0;
                }
                k.end_t = s.t - t0;
                let force = s.observed.map(|w| Vector3::new(w[0], w[1], w[2]));
                if s.t - t0 >= mean_from {
                    if let Some(f) = force {
                        k.observed_sum += f;
                        k.observed_n += 1;
                    }
                    k.reported_sum += Vector3::new(s.wrench[0], s.wrench[1], s.wrench[2]);
                    k.reported_n += 1;
                }
                let observed = force.map(|f| f.norm());
                k.peak_observed = k.peak_observed.max(observed.unwrap_or(0.0));
                if s.reacted && k.reaction.is_none() {
                    k.reaction = Some((s.t - t0, observed));
                }
            }
        })?
    };
    let plan = Plan {
        sink,
        loop_options,
        options,
        start,
        goal,
    };
    // S1 and the joint PID take their guard's parts built here; S0's description builds its own.
    let guards = || -> Result<_> {
        Ok((
            options
                .friction
                .as_ref()
                .map(|f| f.build(&model))
                .transpose()?,
            options
                .supervision
                .as_ref()
                .map(|s| s.build(&model))
                .transpose()?,
        ))
    };
    let stats = match options.law {
        MoveLaw::Cartesian => {
            let law = CartesianImpedance::from_params(&model, &cartesian(options))?;
            plan.drive(robot, law, PoseReference::from)
        }
        MoveLaw::Hogan => {
            let mut law = hogan(&model, options)?;
            let (friction, supervision) = guards()?;
            law.set_friction(friction);
            law.set_supervision(supervision);
            plan.drive(robot, law, hogan_reference)
        }
        MoveLaw::Joint => {
            let mut law = JointPid::new(&model, joint_gains(nv)?)?;
            let (friction, supervision) = guards()?;
            law.set_friction(friction);
            law.set_supervision(supervision);
            let reference = JointReference::position(q0)?;
            plan.drive(robot, law, move |_| reference)
        }
    };
    let written = writer.finish();
    let stats = stats?;
    written?;
    let k = track
        .lock()
        .map_err(|_| config("the metrics thread panicked"))?;
    let settled = k.last_outside < k.end_t;
    Ok(MoveReport {
        final_position_error_m: k.end_error,
        max_position_error_m: k.max_error,
        max_path_error_m: k.max_path_error,
        overshoot_m: k.overshoot,
        settling_time_s: if settled { k.last_outside } else { f64::NAN },
        periods: stats.steps,
        missed_periods: stats.missed_deadlines,
        peak_torque_rate_nm_s: stats.peak_torque_rate,
        limited_periods: stats.limited_steps,
        stop_periods: stats.stop_steps,
        stopped_still: stats.stopped_still,
        control_time_s: k.end_t,
        start_robot_time_s: k.start.unwrap_or(0.0),
        interrupted: options.stop.load(Ordering::SeqCst),
        reaction_time_s: k.reaction.map(|r| r.0),
        observed_force_at_reaction_n: k.reaction.and_then(|r| r.1),
        peak_observed_force_n: k.peak_observed,
        mean_observed_force_n: (k.observed_n > 0)
            .then(|| (k.observed_sum / f64::from(k.observed_n)).into()),
        mean_reported_force_n: (k.reported_sum / f64::from(k.reported_n.max(1))).into(),
        law_stopped: stats.law_stopped,
        log: options.out.as_ref().map(|p| p.display().to_string()),
    })
}

/// What every law's run shares: where its samples go, the loop's options, the move.
struct Plan<'a> {
    sink: std::sync::mpsc::SyncSender<Sample>,
    loop_options: LoopOptions,
    options: &'a MoveOptions,
    start: Isometry3<f64>,
    goal: Isometry3<f64>,
}

impl Plan<'_> {
    /// Start `law`, move its target along the ramp from this thread, wait for the loop.
    fn drive<R: RealtimeRobot, L: LoopLaw>(
        self,
        robot: R,
        law: L,
        reference: impl Fn(Isometry3<f64>) -> L::Target,
    ) -> Result<LoopStats> {
        let (start, goal, options) = (self.start, self.goal, self.options);
        let mut rt = RealtimeLoop::start_recorded(
            robot,
            law,
            reference(start),
            self.loop_options,
            Some(self.sink),
        )?;
        let mut t0: Option<f64> = None;
        while !rt.is_finished() {
            if options.poll.as_ref().is_some_and(|p| (p.0)()) {
                options.stop.store(true, Ordering::SeqCst);
            }
            if options.stop.load(Ordering::SeqCst) {
                rt.request_stop();
            }
            let (tel, _) = rt.telemetry();
            if tel.steps > 0 {
                let t = tel.t - *t0.get_or_insert(tel.t);
                let s = if options.ramp > 0.0 {
                    min_jerk(t / options.ramp)
                } else {
                    1.0
                };
                let p = start.translation.vector.lerp(&goal.translation.vector, s);
                let target = reference(Isometry3::from_parts(p.into(), start.rotation));
                if let Err(e) = rt.set_reference(target) {
                    // Refused once the control phase is over (the loop ended or a stop was
                    // requested): `join` reports how it ended. Refused while it runs: a bad
                    // reference, returned after a calm stop.
                    let (tel, _) = rt.telemetry();
                    if tel.running && !tel.stopping && !options.stop.load(Ordering::SeqCst) {
                        rt.request_stop();
                        rt.join()?;
                        return Err(e);
                    }
                }
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        rt.join()
    }
}

/// S0's description: the spring, critically damped for ≈ 2 kg and 0.2 kg·m² at the tip, a
/// little joint damping, and the move's friction, supervision, selection and admittance
/// (validated together by the description: an observer-fed selection needs the observer).
pub(crate) fn cartesian(o: &MoveOptions) -> law_params::Cartesian {
    let (dt, dr) = (2.0 * (o.k_t * 2.0).sqrt(), 2.0 * (o.k_o * 0.2).sqrt());
    let mut c = law_params::Cartesian::new(o.k_t, o.k_o);
    c.joint_damping = Gain::Scalar(0.5);
    c.cartesian_damping = Some(Gain::Vector(vec![dt, dt, dt, dr, dr, dr]));
    c.friction.clone_from(&o.friction);
    c.supervision.clone_from(&o.supervision);
    c.selection.clone_from(&o.selection);
    c.admittance.clone_from(&o.admittance);
    c
}

fn hogan(model: &Model, o: &MoveOptions) -> Result<HoganImpedance> {
    let mass = Vector6::new(2.0, 2.0, 2.0, 0.2, 0.2, 0.2);
    let k = Vector6::new(o.k_t, o.k_t, o.k_t, o.k_o, o.k_o, o.k_o);
    let gains = HoganGains::with_damping_ratio(mass, k, 1.0)?;
    Ok(HoganImpedance::new(model, model.ee_frame(), gains)?)
}

fn hogan_reference(x: Isometry3<f64>) -> HoganReference {
    HoganReference {
        pose: x,
        twist: Twist::default(),
        acceleration: Twist::default(),
        force: Wrench::default(),
    }
}

fn joint_gains(nv: usize) -> Result<JointPidGains> {
    let kp: Vec<f64> = (0..nv).map(|i| if i < 4 { 300.0 } else { 60.0 }).collect();
    let kd: Vec<f64> = (0..nv).map(|i| if i < 4 { 30.0 } else { 6.0 }).collect();
    Ok(JointPidGains::new(&kp, &vec![0.0; nv], &kd)?)
}
