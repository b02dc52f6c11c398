//! The real-time loop: any single-arm law ([`LoopLaw`]: S0, S1, joint PID, S4, null-space
//! posture) driving any robot ([`RealtimeRobot`]: our simulator as [`SimArm`], a Franka through
//! `impedance-franka`) in a thread of its own, one law step per robot period, while another
//! thread (Python, a GUI, a planner) sets the reference and the stiffness at its own rate and
//! reads telemetry.
//!
//! The loop thread never blocks on the other side: commands wait in a mailbox it checks with
//! `try_lock` once per period (latest value wins), telemetry is published the same way, and
//! the period statistics live in fixed histograms. Nothing in its period allocates. Every
//! command is held to the robot's limits (effort, torque rate) before it is sent.
//!
//! **The calm stop.** When the control phase ends — [`RealtimeLoop::stop`], the period budget,
//! a law error, a joint outside its position or velocity limits on a robot that asks for it
//! ([`RealtimeRobot::stops_at_state_limits`]) — the loop does not cut the
//! torque: it blends the last command into `g(q) − D q̇` (damping only on a robot whose
//! firmware compensates gravity, whose model has none) over [`StopOptions::ramp`], keeps it
//! until every joint is slower than [`StopOptions::still_speed`], and only then finishes the
//! robot's session. A robot fault (reflex, connection lost) ends the loop at once: the robot
//! has already stopped. The error that ended the run is returned by [`RealtimeLoop::stop`]
//! (and reported by [`RealtimeLoop::telemetry`]).

mod laws;
mod record;
mod robot;
mod stats;
mod telemetry;

pub use laws::LoopLaw;
pub use record::{LogWriter, Sample};
pub use robot::{Reading, RealtimeRobot, RobotSession, SimArm, SimSession, Tick};
pub use stats::{Histogram, LoopStats, StopCause};
use telemetry::publish;
pub use telemetry::Telemetry;

use crate::error::{config, Result, RobotFault, SimError};
use impedance_core::control::{LawOutput, RobotState, SafetyFlags, SafetyState, Screen};
use impedance_core::{frame_placement, gravity, Data, JointVector, Model};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::SyncSender;
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Instant;

/// How the loop ends a run: the calm stop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StopOptions {
    /// Joint damping of the stop torque `g(q) − D q̇` [N·m·s/rad].
    pub damping: f64,
    /// Time over which the last command blends into the stop torque \[s\].
    pub ramp: f64,
    /// Joint speed below which a joint counts as still [rad/s].
    pub still_speed: f64,
    /// Robot time after which the stop finishes even if the arm still moves \[s\].
    pub timeout: f64,
}

impl Default for StopOptions {
    fn default() -> Self {
        StopOptions {
            damping: 10.0,
            ramp: 0.2,
            still_speed: 0.01,
            timeout: 3.0,
        }
    }
}

impl StopOptions {
    fn check(&self) -> Result<()> {
        let ok = |x: f64| x.is_finite() && x >= 0.0;
        if ok(self.damping) && ok(self.ramp) && self.still_speed > 0.0 && ok(self.timeout) {
            Ok(())
        } else {
            Err(config(format!(
                "stop options must be finite and non-negative (still_speed positive): {self:?}"
            )))
        }
    }
}

struct Mailbox<L: LoopLaw> {
    reference: Option<L::Target>,
    stiffness: Option<L::Stiffness>,
    on_reaction: Option<L::Target>,
}

struct Shared<L: LoopLaw> {
    mailbox: Mutex<Mailbox<L>>,
    telemetry: Mutex<Telemetry>,
    stop: AtomicBool,
    error: Mutex<Option<SimError>>,
}

/// Options of a [`RealtimeLoop`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LoopOptions {
    /// End the control phase after this many periods (`None`: until [`RealtimeLoop::stop`]).
    pub max_steps: Option<u64>,
    /// The calm stop.
    pub stop: StopOptions,
    /// How long \[s\] after it arrives a moving Cartesian reference (S0's, S1's) is carried
    /// along its twist and acceleration, each period (a stream slower than the loop then
    /// moves smoothly between its samples; [`LoopLaw::carried`]); after that it holds still
    /// where it got to. 0 (the default): each reference is held as it came.
    pub reference_horizon: f64,
}

/// A law and a robot in a thread of their own. References, targets and telemetry are in the
/// robot's base frame.
pub struct RealtimeLoop<L: LoopLaw> {
    shared: Arc<Shared<L>>,
    thread: Option<JoinHandle<Result<LoopStats>>>,
    outcome: Option<Result<LoopStats>>,
    dt: f64,
    model: Model,
}

impl<L: LoopLaw> RealtimeLoop<L> {
    /// Start `law` on `robot` towards `reference`.
    ///
    /// # Errors
    /// A law for another number of joints; bad options; the thread cannot start. Errors of
    /// the robot itself (refused start) come from [`stop`](Self::stop).
    pub fn start<R: RealtimeRobot>(
        robot: R,
        law: L,
        reference: L::Target,
        options: LoopOptions,
    ) -> Result<Self> {
        Self::start_recorded(robot, law, reference, options, None)
    }

    /// As [`start`](Self::start), also sending every period's [`Sample`] to `sink` (a
    /// [`LogWriter`]'s, or your own); a full channel drops the sample rather than wait, and
    /// the drops are counted ([`LoopStats::dropped_samples`]).
    ///
    /// # Errors
    /// As [`start`](Self::start).
    pub fn start_recorded<R: RealtimeRobot>(
        robot: R,
        law: L,
        reference: L::Target,
        options: LoopOptions,
        sink: Option<SyncSender<Sample>>,
    ) -> Result<Self> {
        options.stop.check()?;
        if options.max_steps == Some(0) {
            return Err(config("`max_steps` must be positive (or none: until stop)"));
        }
        let model = robot.model().clone();
        let nv = model.nv();
        let blank = law.blank_output(&model);
        let law_nv = blank.torques().first().map_or(0, |t| t.tau().len());
        if law_nv != nv {
            return Err(config(format!(
                "the law is for {law_nv} joints, the robot has {nv}"
            )));
        }
        let dt = robot.dt();
        let shared = Arc::new(Shared {
            mailbox: Mutex::new(Mailbox {
                reference: None,
                stiffness: None,
                on_reaction: None,
            }),
            telemetry: Mutex::new(Telemetry::new(nv)),
            stop: AtomicBool::new(false),
            error: Mutex::new(None),
        });
        let inner = shared.clone();
        let thread = std::thread::Builder::new()
            .name("impedance-rt".into())
            .spawn(move || {
                let r = run(robot, law, reference, options, &inner, sink);
                if let Err(e) = &r {
                    if let Ok(mut slot) = inner.error.lock() {
                        *slot = Some(e.clone());
                    }
                }
                if let Ok(mut t) = inner.telemetry.lock() {
                    t.running = false;
                }
                r
            })
            .map_err(|e| config(format!("could not start the loop thread: {e}")))?;
        Ok(RealtimeLoop {
            shared,
            thread: Some(thread),
            outcome: None,
            dt,
            model,
        })
    }

    /// The robot's nominal period \[s\].
    #[must_use]
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The model the law runs on (the robot's).
    #[must_use]
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Track `reference` from the next period on.
    ///
    /// # Errors
    /// The loop's control phase is over (stopped, finished or failed); a reference whose
    /// finite numbers break the rules of [`impedance_core::valid`] (a quaternion not of unit
    /// norm, a number beyond `MAX_REFERENCE`): refused here rather than by the law in the
    /// loop, which would stop it. (A NaN or infinite number follows the law's NaN policy.)
    pub fn set_reference(&self, reference: L::Target) -> Result<()> {
        self.check_running()?;
        if self.telemetry().0.switched {
            return Err(config(
                "a reaction of the law's supervision switched the loop to its reaction \
                 reference: it tracks that one until the loop ends",
            ));
        }
        reference.check_shape()?;
        if let Ok(mut m) = self.shared.mailbox.lock() {
            m.reference = Some(reference);
        }
        Ok(())
    }

    /// The reference the loop switches to, from the next period, when a reaction of the law's
    /// supervision first fires (a `report` reaction: the law goes on, now tracking this; a
    /// `stop` reaction stops it anyway). From then on the loop keeps it and refuses
    /// [`set_reference`](Self::set_reference) (telemetry `switched`), so a slower policy
    /// cannot undo the switch; a new loop starts afresh. Latest value wins.
    ///
    /// # Errors
    /// As [`set_reference`](Self::set_reference).
    pub fn set_reaction_reference(&self, reference: L::Target) -> Result<()> {
        self.check_running()?;
        reference.check_shape()?;
        if let Ok(mut m) = self.shared.mailbox.lock() {
            m.on_reaction = Some(reference);
        }
        Ok(())
    }

    /// Change the law's stiffness at the next period (an error the law returns for it stops
    /// the run calmly and is returned by [`stop`](Self::stop)).
    ///
    /// # Errors
    /// The loop's control phase is over.
    pub fn set_stiffness(&self, stiffness: L::Stiffness) -> Result<()> {
        self.check_running()?;
        if let Ok(mut m) = self.shared.mailbox.lock() {
            m.stiffness = Some(stiffness);
        }
        Ok(())
    }

    /// An error once the control phase is over (a new reference would never be used).
    fn check_running(&self) -> Result<()> {
        let stopping = self.shared.stop.load(Ordering::SeqCst);
        let running = self
            .shared
            .telemetry
            .lock()
            .map_or(true, |t| t.running && !t.stopping);
        if stopping || !running || self.outcome.is_some() {
            return Err(config(
                "the loop's control phase is over (stopped, finished or failed): nothing more can be set",
            ));
        }
        Ok(())
    }

    /// The last published state, and the error that ended the run, if any.
    #[must_use]
    pub fn telemetry(&self) -> (Telemetry, Option<SimError>) {
        let t = *self
            .shared
            .telemetry
            .lock()
            .unwrap_or_else(|p| p.into_inner());
        let e = self
            .shared
            .error
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .clone();
        (t, e)
    }

    /// Whether the loop thread has ended (after its calm stop).
    #[must_use]
    pub fn is_finished(&self) -> bool {
        self.thread.as_ref().is_none_or(JoinHandle::is_finished)
    }

    /// End the control phase (the calm stop follows), without waiting.
    pub fn request_stop(&self) {
        self.shared.stop.store(true, Ordering::SeqCst);
    }

    /// End the control phase if it still runs, wait for the calm stop, and return the loop's
    /// statistics; again and again the same.
    ///
    /// # Errors
    /// The error that ended the run (robot fault, diverged simulation, law error, limit).
    pub fn stop(&mut self) -> Result<LoopStats> {
        self.request_stop();
        self.join()
    }

    /// Wait for the loop to end by itself (its period budget), then as [`stop`](Self::stop).
    ///
    /// # Errors
    /// As [`stop`](Self::stop).
    pub fn join(&mut self) -> Result<LoopStats> {
        if let Some(t) = self.thread.take() {
            let outcome = t
                .join()
                .unwrap_or_else(|_| Err(config("the real-time loop's thread panicked")));
            self.outcome = Some(outcome);
        }
        self.outcome
            .clone()
            .unwrap_or_else(|| Err(config("the real-time loop never ran")))
    }
}

impl<L: LoopLaw> Drop for RealtimeLoop<L> {
    fn drop(&mut self) {
        self.shared.stop.store(true, Ordering::SeqCst);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// The first joint outside its position or velocity limits, as an error (what a real robot's
/// loop stops on).
#[must_use]
pub fn limit_violation(model: &Model, q: &[f64], qd: &[f64]) -> Option<SimError> {
    let (lo, hi, vmax) = (
        model.lower_limits(),
        model.upper_limits(),
        model.velocity_limits(),
    );
    for i in 0..q.len() {
        let broke = |what: &str, value: f64, limit: String| SimError::Robot {
            fault: RobotFault::LimitExceeded,
            message: format!("joint {i} {what} {value:.4} is outside its limit {limit}"),
        };
        if q[i] < lo[i] || q[i] > hi[i] {
            return Some(broke("position", q[i], format!("[{}, {}]", lo[i], hi[i])));
        }
        if qd[i].abs() > vmax[i] {
            return Some(broke("velocity", qd[i], format!("±{}", vmax[i])));
        }
    }
    None
}

/// The calm stop's progress.
struct Stopping {
    since: f64,
    from: JointVector,
    still_since: Option<f64>,
}

/// The loop thread.
fn run<R: RealtimeRobot, L: LoopLaw>(
    mut robot: R,
    mut law: L,
    mut reference: L::Target,
    options: LoopOptions,
    shared: &Shared<L>,
    sink: Option<SyncSender<Sample>>,
) -> Result<LoopStats> {
    let model = robot.model().clone();
    let limits = robot.limits();
    let check_limits = robot.stops_at_state_limits();
    let nv = model.nv();
    let frame = law.controlled_frame(&model);
    let mut data = Data::new(&model);
    let mut target_data = Data::new(&model);
    let mut out = law.blank_output(&model);
    let mut reading = Reading::new(nv);
    let mut safety = SafetyState::default();
    let mut tau = JointVector::zeros();
    let mut previous_tau: Option<JointVector> = None;
    let mut target = law.target_pose(&model, &mut target_data, &reference)?;
    let mut stats = LoopStats::default();
    let mut stopping: Option<Stopping> = None;
    let mut failure: Option<SimError> = None;
    let mut previous: Option<Instant> = None;
    // The law's supervision as the last period left it, for the samples.
    let (mut observed, mut reacted): (Option<[f64; 6]>, bool) = (None, false);
    // The reference a reaction switches to, and whether it has.
    let (mut reaction_reference, mut switched): (Option<L::Target>, bool) = (None, false);
    // When the reference arrived (robot time), for carrying it along its motion.
    let mut reference_since: Option<f64> = None;
    let mut session = robot.start()?;
    loop {
        let tick = session.read(&mut reading)?;
        let woke = Instant::now();
        if let Some(late) = tick.late_us {
            stats.lateness.add(late);
        }
        stats.missed_deadlines += tick.missed;
        if let Some(prev) = previous {
            stats
                .jitter
                .add(((woke - prev).as_secs_f64() - tick.dt).abs() * 1e6);
        }
        previous = Some(woke);
        let (q, qd) = (&reading.q[..nv], &reading.qd[..nv]);
        let t = reading.time;
        if stopping.is_none() {
            let cause = if shared.stop.load(Ordering::Relaxed) {
                Some(StopCause::Requested)
            } else if options.max_steps.is_some_and(|m| stats.steps >= m) {
                Some(StopCause::Finished)
            } else if let Some(e) = check_limits
                .then(|| limit_violation(&model, q, qd))
                .flatten()
            {
                failure = Some(e);
                Some(StopCause::Error)
            } else {
                if let Ok(mut m) = shared.mailbox.try_lock() {
                    if let Some(r) = m.on_reaction.take() {
                        reaction_reference = Some(r);
                    }
                    // A reference from the other side feeds the law's watchdog; after a
                    // reaction's switch none is taken.
                    if let (Some(r), false) = (m.reference.take(), switched) {
                        reference = r;
                        reference_since = None;
                        target = law.target_pose(&model, &mut target_data, &reference)?;
                        law.feed_reference();
                    }
                    if let Some(s) = m.stiffness.take() {
                        if let Err(e) = law.set_stiffness(s) {
                            failure = Some(e.into());
                        }
                    }
                }
                let state = RobotState::new(q, qd).with_wrench(reading.wrench);
                let since = *reference_since.get_or_insert(t);
                let horizon = options.reference_horizon;
                let carried = (horizon > 0.0).then(|| L::carried(&reference, t - since, horizon));
                if let Some(c) = &carried {
                    // The telemetry's target is the one tracked now.
                    target = law.target_pose(&model, &mut target_data, c)?;
                }
                let now = carried.as_ref().unwrap_or(&reference);
                let t0 = Instant::now();
                let step = law.update_into(&model, &mut data, &state, now, tick.dt, &mut out);
                stats.control.add(t0.elapsed().as_secs_f64() * 1e6);
                match step {
                    Err(e) => failure = Some(e.into()),
                    Ok(()) => {
                        let flags = out.torques()[0].flags;
                        stats.safe_torque_steps += u64::from(flags.safe_torque);
                        if flags.reacted && stats.reaction_time.is_none() {
                            stats.reaction_time = Some(t);
                        }
                        stats.law_stopped = flags.stopped;
                        reacted = flags.reacted;
                        if let (true, false, Some(r)) = (reacted, switched, reaction_reference) {
                            reference = r;
                            reference_since = None;
                            target = law.target_pose(&model, &mut target_data, &reference)?;
                            law.feed_reference();
                            switched = true;
                        }
                        observed = law
                            .supervision_mut()
                            .and_then(|s| s.external_wrench())
                            .map(|w| w.to_vector6().into());
                        let commanded = out.torques()[0].tau();
                        match commanded.iter().position(|x| !x.is_finite()) {
                            Some(bad) => {
                                failure = Some(SimError::Diverged {
                                    time: t,
                                    what: format!(
                                        "the law commanded a non-finite torque on joint {bad}"
                                    ),
                                })
                            }
                            None => tau.as_mut_slice()[..nv].copy_from_slice(commanded),
                        }
                    }
                }
                failure.as_ref().map(|_| StopCause::Error)
            };
            if let Some(cause) = cause {
                stats.cause = cause;
                stopping = Some(Stopping {
                    since: t,
                    from: previous_tau.unwrap_or_else(JointVector::zeros),
                    still_since: None,
                });
            }
        }
        let mut finished = false;
        if let Some(s) = &mut stopping {
            // g(q) − D q̇, blended in from the last command over the ramp.
            let g = gravity(&model, &mut data, q)?;
            let ramp = options.stop.ramp;
            let blend = if ramp > 0.0 {
                ((t - s.since) / ramp).clamp(0.0, 1.0)
            } else {
                1.0
            };
            for i in 0..nv {
                let calm = g[i] - options.stop.damping * qd[i];
                tau[i] = (1.0 - blend) * s.from[i] + blend * calm;
            }
            let still = qd.iter().all(|v| v.abs() < options.stop.still_speed);
            s.still_since = match (still && blend >= 1.0, s.still_since) {
                (true, None) => Some(t),
                (true, since) => since,
                (false, _) => None,
            };
            stats.stopped_still = s.still_since.is_some_and(|since| t - since >= 0.05);
            finished = stats.stopped_still || t - s.since >= options.stop.timeout;
            stats.stop_steps += 1;
        }
        let mut flags = SafetyFlags::default();
        limits.apply(&mut safety, &mut tau, tick.dt, &mut flags);
        if flags.saturated || flags.rate_limited {
            stats.limited_steps += 1;
        }
        if let Some(p) = &previous_tau {
            for i in 0..nv {
                let rate = (tau[i] - p[i]).abs() / tick.dt;
                stats.peak_torque_rate = stats.peak_torque_rate.max(rate);
            }
        }
        previous_tau = Some(tau);
        stats.steps += 1;
        let tip = frame_placement(&model, &mut data, q, frame)?;
        if let Some(sink) = &sink {
            let mut sample = Sample::new(&reading, &tau, tip, target, stopping.is_some());
            sample.observed = observed;
            sample.reacted = reacted;
            if sink.try_send(sample).is_err() {
                stats.dropped_samples += 1;
            }
        }
        publish(
            shared,
            &reading,
            &tau,
            &tip,
            target,
            &stats,
            (stopping.is_some(), switched),
        );
        if finished {
            session.finish(&tau.as_slice()[..nv])?;
            break;
        }
        session.write(&tau.as_slice()[..nv])?;
    }
    match failure {
        Some(e) => Err(e),
        None => Ok(stats),
    }
}
