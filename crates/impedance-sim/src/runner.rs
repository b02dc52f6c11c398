//! The control loop: sense → control → actuate → step → log, at a fixed control period,
//! with divergence detection and a log that is finalised on every exit path.

pub use crate::controller::{Controller, FnController, Observation, RobotObservation};
use crate::error::{Result, SimError};
use crate::log::topics::*;
use crate::log::McapLog;
use crate::scene::Scene;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Most control periods one run may step (10⁹: 11.6 days at 1 kHz).
pub const MAX_STEPS: u64 = 1_000_000_000;

/// A check the runner calls about every 50 ms of wall time; `true` stops the run as Ctrl-C
/// does (Python passes one that runs the interpreter's signal handlers).
#[derive(Clone)]
pub struct Poll(pub Arc<dyn Fn() -> bool + Send + Sync>);

impl std::fmt::Debug for Poll {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Poll(..)")
    }
}

/// Options of [`run`].
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Simulated duration \[s\].
    pub duration: f64,
    /// Write an MCAP log here.
    pub log: Option<PathBuf>,
    /// Log every n-th control period (default 1).
    pub log_every: usize,
    /// Log `/tf` every n-th logged period (default 10: 100 Hz at 1 kHz).
    pub tf_every: usize,
    /// Log only these topics and those below them (default: every topic; see
    /// [`TopicFilter`](crate::log::TopicFilter)).
    pub topics: Option<crate::log::TopicFilter>,
    /// Joint speed beyond which the run is declared diverged [rad/s or m/s] (default 100).
    pub max_joint_velocity: f64,
    /// Set to stop the run early (Ctrl-C); the log is finalised.
    pub stop: Option<Arc<AtomicBool>>,
    /// Called about every 50 ms of wall time; `true` stops the run like `stop`.
    pub poll: Option<Poll>,
    /// Add this run's [`Health`](crate::health::Health) here (a scenario's runs share one).
    pub health: Option<crate::health::HealthTally>,
    /// Print progress to stderr for runs longer than a second of wall time.
    pub progress: bool,
    /// Append every period's commanded torques here (all robots, in robot order).
    pub record_torques: Option<TorqueRecord>,
    /// Serve every logged message to this live view too (with or without a log file) and
    /// pace the run to real time (see [`crate::live`]).
    pub live: Option<crate::live::LiveServer>,
    /// Integrate the arms with this backend (see [`crate::plant`]); `None`: the scene's.
    pub backend: Option<crate::plant::Backend>,
}

/// Where a run appends its commanded torques (see [`RunOptions::record_torques`]).
pub type TorqueRecord = Arc<std::sync::Mutex<Vec<f64>>>;

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            duration: 1.0,
            log: None,
            log_every: 1,
            tf_every: 10,
            topics: None,
            max_joint_velocity: 100.0,
            stop: None,
            poll: None,
            health: None,
            progress: false,
            record_torques: None,
            live: None,
            backend: None,
        }
    }
}

/// The result of a completed run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunReport {
    /// Control periods stepped.
    pub steps: u64,
    /// Simulated time reached \[s\].
    pub time: f64,
    /// Whether the run was interrupted (Ctrl-C).
    pub interrupted: bool,
    /// Messages written to the log.
    pub log_messages: u64,
    /// Saturation and peak effort use of the commanded torques.
    pub health: crate::health::Health,
}

/// A step hook: called after every period with the scene (scenarios record their own
/// signals here).
pub type StepHook<'a> = dyn FnMut(&Scene, &Observation, &[Vec<f64>]) + 'a;

/// Run `controller` on `scene` for `options.duration`.
///
/// # Errors
/// [`SimError::Diverged`] when the state becomes non-finite or too fast (the log is
/// finalised with a `/diagnostics` entry first), the controller's errors, log errors.
pub fn run(
    scene: &mut Scene,
    controller: &mut dyn Controller,
    options: &RunOptions,
    hook: Option<&mut StepHook<'_>>,
) -> Result<RunReport> {
    if let Some(b) = options.backend {
        scene.set_backend(b)?;
    }
    let mut log = match (&options.log, &options.live) {
        (Some(p), live) => Some(McapLog::create(p)?.with_live(live.clone())),
        (None, Some(live)) => Some(McapLog::live_only(live.clone())),
        (None, None) => None,
    }
    .map(|l| l.with_topics(options.topics.clone()));
    let result = run_inner(scene, controller, options, hook, log.as_mut());
    if let Some(l) = &mut log {
        let (level, message) = match &result {
            Ok(r) if r.interrupted => ("warning", "interrupted".to_string()),
            Ok(_) => ("info", "finished".to_string()),
            Err(e) => ("error", e.to_string()),
        };
        l.write(
            "/diagnostics",
            "impedance.Diagnostic",
            DIAGNOSTIC_SCHEMA,
            scene.time(),
            &Diagnostic {
                t: scene.time(),
                level: level.into(),
                message,
                backend: scene.backend().name().into(),
            },
        )?;
        l.finish()?;
    }
    let messages = log.as_ref().map_or(0, McapLog::messages);
    result.map(|mut r| {
        r.log_messages = messages;
        r
    })
}

fn run_inner(
    scene: &mut Scene,
    controller: &mut dyn Controller,
    options: &RunOptions,
    mut hook: Option<&mut StepHook<'_>>,
    mut log: Option<&mut McapLog>,
) -> Result<RunReport> {
    let steps = options.duration / scene.config.dt;
    if !(steps.round() >= 1.0) {
        return Err(crate::error::config(format!(
            "the run would step no control period: duration {} s is shorter than half the period dt = {} s",
            options.duration, scene.config.dt
        )));
    }
    if steps.round() > MAX_STEPS as f64 {
        return Err(crate::error::config(format!(
            "the run would step {steps:.3e} control periods, more than the {MAX_STEPS} allowed (duration {} s, dt = {} s)",
            options.duration, scene.config.dt
        )));
    }
    let n = steps.round() as u64;
    let mut last_poll = std::time::Instant::now();
    let mut tau: Vec<Vec<f64>> = scene.robots.iter().map(|r| vec![0.0; r.nv()]).collect();
    let names: Vec<Vec<String>> = scene
        .robots
        .iter()
        .map(|r| {
            r.model
                .joints()
                .iter()
                .map(|j| j.name().to_string())
                .collect()
        })
        .collect();
    let started = std::time::Instant::now();
    let t_start = scene.time();
    let mut last_report = started;
    let mut interrupted = false;
    let mut health = crate::health::Health::default();
    // Allocated once: the per-period path below allocates nothing of its own.
    let mut obs = Observation::for_scene(scene);
    let mut scratch: Vec<(Vec<f64>, Vec<f64>)> = scene
        .robots
        .iter()
        .map(|r| (vec![0.0; r.nv()], vec![0.0; r.nv()]))
        .collect();
    if let Some(l) = log.as_deref_mut() {
        crate::log::record::write_initial(l, scene, &names)?;
    }
    for step in 0..n {
        if options
            .stop
            .as_ref()
            .is_some_and(|s| s.load(Ordering::SeqCst))
        {
            interrupted = true;
            break;
        }
        if let Some(p) = options.poll.as_ref().filter(|_| step % 64 == 0) {
            if last_poll.elapsed().as_millis() >= 50 {
                last_poll = std::time::Instant::now();
                if (p.0)() {
                    if let Some(s) = &options.stop {
                        s.store(true, Ordering::SeqCst);
                    }
                    interrupted = true;
                    break;
                }
            }
        }
        obs.sense(scene);
        for t in &mut tau {
            t.iter_mut().for_each(|x| *x = 0.0);
        }
        controller.control(&obs, &mut tau).map_err(|e| match e {
            // A law whose arithmetic overflowed is looking at a state that has blown up.
            SimError::Core(impedance_core::Error::Overflow { what }) => SimError::Diverged {
                time: scene.time(),
                what: format!("the controller's `{what}` overflowed (the state ran away)"),
            },
            other => other,
        })?;
        for (k, t) in tau.iter().enumerate() {
            if let Some(bad) = t.iter().position(|x| !x.is_finite()) {
                return Err(SimError::Diverged {
                    time: scene.time(),
                    what: format!(
                        "robot {k}: the controller commanded a non-finite torque on joint {bad}"
                    ),
                });
            }
            scene.set_torques(k, t)?;
        }
        health.observe(scene, &tau, controller.safe_torque());
        if let Some(record) = &options.record_torques {
            let mut v = record
                .lock()
                .map_err(|_| crate::error::config("torque record poisoned"))?;
            tau.iter().for_each(|t| v.extend_from_slice(t));
        }
        scene.step();
        check_divergence(scene, options.max_joint_velocity, &mut scratch)?;
        if let Some(h) = hook.as_deref_mut() {
            h(scene, &obs, &tau);
        }
        if let Some(l) = log.as_deref_mut() {
            if step % options.log_every.max(1) as u64 == 0 {
                let logged = step / options.log_every.max(1) as u64;
                crate::log::record::write_step(
                    l,
                    scene,
                    controller,
                    obs.t,
                    &names,
                    &tau,
                    logged % options.tf_every.max(1) as u64 == 0,
                )?;
            }
        }
        if let Some(live) = &options.live {
            // Real time: no faster than the wall clock.
            live.set_time(scene.time());
            let ahead = (scene.time() - t_start) - started.elapsed().as_secs_f64();
            if ahead > 0.0 {
                std::thread::sleep(std::time::Duration::from_secs_f64(ahead));
            }
        }
        if options.progress
            && last_report.elapsed().as_secs_f64() > 0.5
            && started.elapsed().as_secs_f64() > 1.0
        {
            eprint!(
                "\r  {:5.1} % ({:.2} / {:.2} s simulated)",
                100.0 * (step + 1) as f64 / n as f64,
                scene.time(),
                options.duration
            );
            last_report = std::time::Instant::now();
        }
    }
    if options.progress && started.elapsed().as_secs_f64() > 1.0 {
        eprintln!(
            "\r  100.0 % ({:.2} s simulated in {:.1} s)            ",
            scene.time(),
            started.elapsed().as_secs_f64()
        );
    }
    if let Some(tally) = &options.health {
        if let Ok(mut t) = tally.lock() {
            t.merge(&health);
        }
    }
    Ok(RunReport {
        steps: scene.steps(),
        time: scene.time(),
        interrupted,
        log_messages: 0,
        health,
    })
}

/// [`SimError::Diverged`] if a robot's joint state is non-finite or a joint runs faster than
/// `max_v` [rad/s or m/s]; `scratch` holds one `(q, q̇)` pair of buffers per robot.
///
/// # Errors
/// [`SimError::Diverged`].
pub fn check_divergence(
    scene: &Scene,
    max_v: f64,
    scratch: &mut [(Vec<f64>, Vec<f64>)],
) -> Result<()> {
    for (k, (r, (q, qd))) in scene.robots.iter().zip(scratch.iter_mut()).enumerate() {
        r.read_state(&scene.world, q, qd);
        if let Some(i) = q.iter().chain(qd.iter()).position(|x| !x.is_finite()) {
            return Err(SimError::Diverged {
                time: scene.time(),
                what: format!("robot {k}: non-finite joint state (entry {i})"),
            });
        }
        if let Some(i) = qd.iter().position(|v| v.abs() > max_v) {
            return Err(SimError::Diverged {
                time: scene.time(),
                what: format!(
                    "robot {k}: joint {i} runs away at {:.1} (limit {max_v})",
                    qd[i]
                ),
            });
        }
    }
    Ok(())
}
