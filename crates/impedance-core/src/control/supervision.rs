//! What watches a law while it runs, in its guard's finish: a contact observer
//! ([`MomentumObserver`]), reactions (conditions on measured quantities, each period, that
//! stop the law or report), a watchdog on the reference's age and the stop itself (a ramp
//! from the law's torque into the damping-only torque `g(q) − D q̇`).
//!
//! The stop: from the step it is triggered, the commanded torque is
//! `(1 − s)·τ_law + s·(g − D q̇)` with `s = t/T` rising from 0 to 1 over the ramp time `T`
//! (`D` the law's own fallback damping unless the stop gives one), then `g − D q̇` alone. The
//! stop has *ended* (flag `stopped`) once the ramp is over and every `|q̇_i|` is below the rest
//! speed; the torque stays `g − D q̇` until the law is reset. Everything is counted in the
//! periods' `dt`, never in wall time, and nothing allocates.

use super::observer::{external_wrench, MomentumObserver};
use super::output::{RobotState, TorqueParts};
use crate::error::{Error, Result};
use crate::model::{Data, FrameId, Model};
use crate::spatial::Wrench;
use crate::JointVector;
use nalgebra::Vector3;

/// How many reactions one law can hold.
pub const MAX_REACTIONS: usize = 4;

/// Where a force condition reads the wrench.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ForceSource {
    /// The contact observer's estimate at its frame.
    Observer,
    /// The measured wrench of the state (a wrist sensor).
    Sensor,
}

/// Which joint torque a torque condition reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TorqueSource {
    /// The observer's external torque estimate.
    External,
    /// The torque the law commands (after the safety layer).
    Commanded,
}

/// A condition on a measured quantity, evaluated every period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Condition {
    /// The force the robot exerts on the environment along the unit `axis` (world axes)
    /// is above `above` \[N\].
    Force {
        /// Where the wrench comes from.
        source: ForceSource,
        /// Unit axis, world axes.
        axis: Vector3<f64>,
        /// Threshold \[N\].
        above: f64,
    },
    /// `|τ_joint|` is above `above` \[N·m or N\].
    JointTorque {
        /// Which torque.
        source: TorqueSource,
        /// Joint index.
        joint: usize,
        /// Threshold \[N·m or N\].
        above: f64,
    },
    /// The law's distance to its target (position error \[m\] of a Cartesian law, joint error
    /// norm \[rad\] of a joint law) is below `below`.
    TargetWithin {
        /// Threshold \[m or rad\].
        below: f64,
    },
    /// At least `after` \[s\] of control periods have passed since the law started (or was
    /// reset).
    Elapsed {
        /// Threshold \[s\].
        after: f64,
    },
}

/// What a reaction does when its condition holds (once: a reaction fires at most once until
/// the law is reset).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    /// Ramp into the damping-only stop.
    Stop,
    /// Only report it (flag `reacted`, [`Supervision::fired`]): the consumer switches to
    /// another law or reference.
    Report,
}

/// A condition and its action.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reaction {
    /// When.
    pub condition: Condition,
    /// Then.
    pub action: Action,
}

/// What the watchdog does with a stale reference.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WatchdogAction {
    /// Keep tracking the last reference (flag `reference_stale`).
    Hold,
    /// Ramp into the damping-only stop.
    Stop,
}

/// A reference older than `timeout` \[s\] (no [`Supervision::feed`] for that long) is stale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Watchdog {
    /// Timeout \[s\] (> 0).
    pub timeout: f64,
    /// What happens then.
    pub action: WatchdogAction,
}

/// The stop's ramp (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StopRamp {
    /// Ramp time `T` \[s\] (≥ 0; 0 switches at once); default 0.02: short, because the law
    /// still pushes by `(1 − t/T)` of its torque during the ramp (on kinova-wall's skin a
    /// 0.3 s ramp lets the push overshoot a 2 N stop to 4.4 N, 0.02 s to 3.1 N).
    pub ramp_time: f64,
    /// Rest speed \[rad/s or m/s\]: the stop ends when every `|q̇_i|` is below it.
    pub rest_speed: f64,
    /// Joint damping of the stop \[N·m·s/rad\], the same on every joint; `None`: the law's
    /// fallback damping.
    pub damping: Option<f64>,
}

impl Default for StopRamp {
    fn default() -> Self {
        StopRamp {
            ramp_time: 0.02,
            rest_speed: 0.02,
            damping: None,
        }
    }
}

/// The observer a supervision runs: its gain and the frame its wrench is estimated at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObserverSetup {
    /// `K_O` \[1/s\].
    pub gain: f64,
    /// The frame whose wrench is estimated.
    pub frame: FrameId,
    /// Damping `λ` of the wrench's least squares (J's units).
    pub damping: f64,
}

/// Where the stop is.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    Running,
    /// Ramping, `t` \[s\] since the stop was triggered.
    Ramping(f64),
    /// The ramp is over; `true` once the arm is at rest.
    Holding(bool),
}

/// The setup (observer, reactions, watchdog, stop) and its state, in a law's guard.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Supervision {
    observer_setup: Option<ObserverSetup>,
    reactions: [Option<Reaction>; MAX_REACTIONS],
    watchdog: Option<Watchdog>,
    stop: StopRamp,
    // State.
    observer: Option<MomentumObserver>,
    wrench: Wrench,
    fired: [bool; MAX_REACTIONS],
    elapsed: f64,
    reference_age: f64,
    distance: Option<f64>,
    phase: Phase,
    last_tau: JointVector,
    has_last: bool,
}

fn invalid(what: &'static str, reason: &'static str) -> Error {
    Error::InvalidParameter { what, reason }
}

impl Supervision {
    /// A supervision of `model`'s joints with nothing configured (the stop's defaults).
    #[must_use]
    pub fn new() -> Self {
        Supervision {
            observer_setup: None,
            reactions: [None; MAX_REACTIONS],
            watchdog: None,
            stop: StopRamp::default(),
            observer: None,
            wrench: Wrench::default(),
            fired: [false; MAX_REACTIONS],
            elapsed: 0.0,
            reference_age: 0.0,
            distance: None,
            phase: Phase::Running,
            last_tau: JointVector::zeros(),
            has_last: false,
        }
    }

    /// Add the contact observer on `model`'s joints.
    ///
    /// # Errors
    /// As [`MomentumObserver::new`]; a bad frame; a negative or non-finite `damping`.
    pub fn with_observer(mut self, model: &Model, setup: ObserverSetup) -> Result<Self> {
        model.frame(setup.frame)?;
        if !(setup.damping >= 0.0 && setup.damping.is_finite()) {
            return Err(invalid("observer.damping", "must be finite and ≥ 0"));
        }
        self.observer = Some(MomentumObserver::new(model.nv(), setup.gain)?);
        self.observer_setup = Some(setup);
        Ok(self)
    }

    /// Add a reaction for a law on `nv` joints (after the observer, which an observer
    /// condition needs).
    ///
    /// # Errors
    /// [`Error::CapacityExceeded`] past [`MAX_REACTIONS`]; [`Error::InvalidParameter`] for a
    /// zero axis, a negative or non-finite threshold, a joint out of range, or a condition on
    /// the observer without one.
    pub fn with_reaction(mut self, nv: usize, mut reaction: Reaction) -> Result<Self> {
        let threshold = match reaction.condition {
            Condition::Force {
                source,
                ref mut axis,
                above,
            } => {
                let n = axis.norm();
                if !(n > 1e-9 && n.is_finite()) {
                    return Err(invalid(
                        "reaction axis",
                        "must be a finite, non-zero vector",
                    ));
                }
                if source == ForceSource::Observer && self.observer.is_none() {
                    return Err(invalid(
                        "reaction",
                        "an observer condition needs the observer",
                    ));
                }
                *axis /= n;
                above
            }
            Condition::JointTorque {
                source,
                joint,
                above,
            } => {
                if joint >= nv {
                    return Err(invalid("reaction joint", "is not a joint of the model"));
                }
                if source == TorqueSource::External && self.observer.is_none() {
                    return Err(invalid(
                        "reaction",
                        "an observer condition needs the observer",
                    ));
                }
                above
            }
            Condition::TargetWithin { below } => below,
            Condition::Elapsed { after } => after,
        };
        crate::valid::check_gains("reaction threshold", &[threshold])?;
        let slot =
            self.reactions
                .iter_mut()
                .find(|r| r.is_none())
                .ok_or(Error::CapacityExceeded {
                    what: "reactions",
                    capacity: MAX_REACTIONS,
                })?;
        *slot = Some(reaction);
        Ok(self)
    }

    /// Add the watchdog.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless the timeout is finite and positive.
    pub fn with_watchdog(mut self, watchdog: Watchdog) -> Result<Self> {
        crate::valid::check_divisors("watchdog.timeout", &[watchdog.timeout])?;
        self.watchdog = Some(watchdog);
        Ok(self)
    }

    /// Set the stop's ramp.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a negative or non-finite number.
    pub fn with_stop(mut self, stop: StopRamp) -> Result<Self> {
        crate::valid::check_gains("stop.ramp_time", &[stop.ramp_time])?;
        crate::valid::check_gains("stop.rest_speed", &[stop.rest_speed])?;
        if let Some(d) = stop.damping {
            crate::valid::check_gains("stop.damping", &[d])?;
        }
        self.stop = stop;
        Ok(self)
    }

    /// The observer's setup, if any.
    #[must_use]
    pub fn observer_setup(&self) -> Option<&ObserverSetup> {
        self.observer_setup.as_ref()
    }

    /// The reactions.
    pub fn reactions(&self) -> impl Iterator<Item = &Reaction> {
        self.reactions.iter().flatten()
    }

    /// The watchdog, if any.
    #[must_use]
    pub fn watchdog(&self) -> Option<&Watchdog> {
        self.watchdog.as_ref()
    }

    /// The stop's ramp.
    #[must_use]
    pub fn stop_ramp(&self) -> &StopRamp {
        &self.stop
    }

    /// `true` if `other` has the same setup (whatever either's state).
    #[must_use]
    pub fn same_setup(&self, other: &Supervision) -> bool {
        self.observer_setup == other.observer_setup
            && self.reactions == other.reactions
            && self.watchdog == other.watchdog
            && self.stop == other.stop
    }

    /// The observer's external joint torques, if there is an observer (zero until its second
    /// period).
    #[must_use]
    pub fn external_torque(&self) -> Option<&[f64]> {
        self.observer
            .as_ref()
            .map(MomentumObserver::external_torque)
    }

    /// The observer's wrench at its frame (what the robot exerts on the environment, world
    /// axes, moment about the frame's origin), if there is an observer.
    #[must_use]
    pub fn external_wrench(&self) -> Option<Wrench> {
        self.observer.map(|_| self.wrench)
    }

    /// Whether reaction `i` (in the order added) has fired.
    #[must_use]
    pub fn fired(&self, i: usize) -> bool {
        self.fired.get(i).copied().unwrap_or(false)
    }

    /// Simulated time since the law started or was reset \[s\].
    #[must_use]
    pub fn elapsed(&self) -> f64 {
        self.elapsed
    }

    /// `true` from the step a stop was triggered.
    #[must_use]
    pub fn stopping(&self) -> bool {
        self.phase != Phase::Running
    }

    /// `true` once the stop has ended (ramp over, arm at rest).
    #[must_use]
    pub fn stopped(&self) -> bool {
        self.phase == Phase::Holding(true)
    }

    /// A new reference has arrived: the watchdog's clock starts again.
    pub fn feed(&mut self) {
        self.reference_age = 0.0;
    }

    /// Trigger the stop now (no effect once stopping).
    pub fn stop(&mut self) {
        if self.phase == Phase::Running {
            self.phase = Phase::Ramping(0.0);
        }
    }

    /// The law's distance to its target this period \[m or rad\].
    pub(crate) fn note_distance(&mut self, distance: f64) {
        self.distance = Some(distance);
    }

    /// Forget the state: the observer, the fired reactions, the clocks and the stop.
    pub fn reset(&mut self) {
        if let Some(o) = &mut self.observer {
            o.reset();
        }
        self.wrench = Wrench::default();
        self.fired = [false; MAX_REACTIONS];
        self.elapsed = 0.0;
        self.reference_age = 0.0;
        self.distance = None;
        self.phase = Phase::Running;
        self.has_last = false;
    }

    /// One period, in the guard's finish before the safety layer: update the observer with the
    /// torque of the last period, evaluate the watchdog and the reactions, then blend the
    /// stop into `total` with `stop_torque` (`g − D q̇` of the law's fallback; `damping` is
    /// the law's `D` of joint `i`, replaced by the stop's own when it has one).
    pub(crate) fn supervise(
        &mut self,
        model: &Model,
        data: &mut Data,
        state: &RobotState<'_>,
        parts: &mut TorqueParts,
        stop_torque: impl Fn(&mut Data, Option<f64>) -> JointVector,
        dt: f64,
    ) {
        let (q, qd, sensor) = (state.q, state.qd, &state.wrench);
        let (total, flags) = (&mut parts.total, &mut parts.flags);
        let nv = model.nv();
        self.observe(model, data, q, qd, dt);
        if let Some(w) = self.watchdog {
            // The age is the time since the period of the last feed; the relative slack keeps
            // the sum of `dt`s from crossing the timeout one period early by rounding.
            if self.reference_age > w.timeout * (1.0 + 1e-9) {
                flags.reference_stale = true;
                if w.action == WatchdogAction::Stop {
                    self.stop();
                }
            }
            self.reference_age += dt;
        }
        for i in 0..MAX_REACTIONS {
            let Some(r) = self.reactions[i] else { continue };
            if !self.fired[i] && self.holds(&r.condition, sensor, total) {
                self.fired[i] = true;
                if r.action == Action::Stop {
                    self.stop();
                }
            }
        }
        flags.reacted = self.fired.iter().any(|f| *f);
        self.distance = None;
        self.elapsed += dt;
        let s = match self.phase {
            Phase::Running => return,
            Phase::Ramping(t) if t < self.stop.ramp_time => t / self.stop.ramp_time,
            _ => 1.0,
        };
        let hold = stop_torque(data, self.stop.damping);
        for i in 0..nv {
            total[i] = (1.0 - s) * total[i] + s * hold[i];
        }
        let at_rest = qd.iter().all(|v| v.abs() < self.stop.rest_speed);
        self.phase = match self.phase {
            Phase::Ramping(t) if t + dt < self.stop.ramp_time => Phase::Ramping(t + dt),
            _ => Phase::Holding(at_rest),
        };
        flags.stopping = true;
        flags.stopped = self.phase == Phase::Holding(true);
    }

    /// After the safety layer: the torque the plant is sent, for the observer's next period.
    pub(crate) fn record(&mut self, tau: &JointVector) {
        self.last_tau = *tau;
        self.has_last = true;
    }

    fn observe(&mut self, model: &Model, data: &mut Data, q: &[f64], qd: &[f64], dt: f64) {
        let (Some(o), Some(setup)) = (&mut self.observer, &self.observer_setup) else {
            return;
        };
        if !self.has_last {
            o.reset();
        }
        let nv = model.nv();
        let tau = &self.last_tau.as_slice()[..nv];
        let ok = o.update(model, data, q, qd, tau, dt).is_ok();
        let wrench = if ok {
            external_wrench(
                model,
                data,
                q,
                setup.frame,
                o.external_torque(),
                setup.damping,
            )
        } else {
            Err(Error::Singular { what: "observer" })
        };
        match wrench {
            Ok(w) => self.wrench = w,
            Err(_) => {
                o.reset();
                self.wrench = Wrench::default();
            }
        }
    }

    fn holds(&self, c: &Condition, sensor: &Wrench, total: &JointVector) -> bool {
        match *c {
            Condition::Force {
                source,
                axis,
                above,
            } => {
                let w = match source {
                    ForceSource::Observer => &self.wrench,
                    ForceSource::Sensor => sensor,
                };
                w.force.dot(&axis) > above
            }
            Condition::JointTorque {
                source,
                joint,
                above,
            } => {
                let t = match source {
                    TorqueSource::Commanded => total[joint],
                    TorqueSource::External => self
                        .external_torque()
                        .and_then(|t| t.get(joint).copied())
                        .unwrap_or(0.0),
                };
                t.abs() > above
            }
            Condition::TargetWithin { below } => self.distance.is_some_and(|d| d < below),
            Condition::Elapsed { after } => self.elapsed >= after,
        }
    }
}

impl Default for Supervision {
    fn default() -> Self {
        Self::new()
    }
}
