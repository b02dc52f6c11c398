//! The description of a law's supervision ([`control::Supervision`]): the contact observer,
//! the reactions, the watchdog and the stop — a field of every single-arm law's description.

use super::parts::FrameRef;
use crate::control::{self, ObserverSetup, StopRamp};
use crate::error::Result;
use crate::model::Model;
use alloc::vec::Vec;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

fn observer_gain() -> f64 {
    50.0
}

fn observer_damping() -> f64 {
    0.01
}

fn ramp_time() -> f64 {
    StopRamp::default().ramp_time
}

fn rest_speed() -> f64 {
    StopRamp::default().rest_speed
}

/// The generalized-momentum contact observer ([`control::MomentumObserver`]): external
/// joint torques from the commanded torque, `q`, `q̇` and the model, and the wrench at a
/// frame that explains them (an object; `{}`: every default).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Observer {
    /// Gain `K_O` \[1/s\] (time constant `1/K_O`); default 50.
    #[serde(default = "observer_gain")]
    pub gain: f64,
    /// The frame whose wrench is estimated (index or name); default the end effector.
    #[serde(default)]
    pub frame: Option<FrameRef>,
    /// Damping `λ` of the wrench's least squares (J's units, ≥ 0); default 0.01.
    #[serde(default = "observer_damping")]
    pub damping: f64,
}

/// Where a force condition reads the wrench.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ForceSource {
    /// The observer's estimate (needs `observer`).
    #[default]
    Observer,
    /// The measured wrench (a wrist sensor).
    Sensor,
}

/// Which joint torque a torque condition reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum TorqueSource {
    /// The observer's external torque (needs `observer`).
    #[default]
    External,
    /// The commanded torque.
    Commanded,
}

/// A condition, evaluated every period (one key: `force`, `joint_torque`, `target_within`
/// or `elapsed`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum When {
    /// The force the robot exerts on the environment along `axis` (world axes) is above
    /// `above` \[N\].
    Force {
        /// `"observer"` (default) or `"sensor"`.
        #[serde(default)]
        source: ForceSource,
        /// Axis, world axes (normalised; not zero).
        axis: [f64; 3],
        /// Threshold \[N\].
        above: f64,
    },
    /// `|τ_joint|` is above `above` \[N·m or N\].
    JointTorque {
        /// `"external"` (default, the observer's) or `"commanded"`.
        #[serde(default)]
        source: TorqueSource,
        /// Joint index.
        joint: usize,
        /// Threshold \[N·m or N\].
        above: f64,
    },
    /// The law's distance to its target is below this \[m for a Cartesian law, rad for a
    /// joint law\].
    TargetWithin(f64),
    /// At least this much simulated time has passed since the law started \[s\].
    Elapsed(f64),
}

/// What a reaction or the watchdog does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Then {
    /// Ramp into the damping-only stop.
    #[default]
    Stop,
    /// Reactions only: flag it (`reacted`); the consumer switches law or reference.
    Report,
    /// Watchdog only: keep tracking the last reference (flag `reference_stale`).
    Hold,
}

/// A reaction: a condition and what to do when it first holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Reaction {
    /// The condition.
    pub when: When,
    /// `"stop"` (default) or `"report"`.
    #[serde(default)]
    pub then: Then,
}

/// The watchdog: a reference not fed for `timeout` \[s\] is stale.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Watchdog {
    /// Timeout \[s\] (> 0).
    pub timeout: f64,
    /// `"stop"` (default) or `"hold"`.
    #[serde(default)]
    pub then: Then,
}

/// The stop: a ramp of `ramp_time` from the law's torque into `g − D q̇`, ended when every
/// `|q̇|` is below `rest_speed`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Stop {
    /// Ramp time \[s\]; default 0.02 (short: a contact stop that ramps slowly keeps pushing).
    #[serde(default = "ramp_time")]
    pub ramp_time: f64,
    /// Rest speed \[rad/s\]; default 0.02.
    #[serde(default = "rest_speed")]
    pub rest_speed: f64,
    /// Joint damping of the stop \[N·m·s/rad\]; default the law's own fallback damping.
    #[serde(default)]
    pub damping: Option<f64>,
}

/// A law's supervision: contact observer, reactions (at most 4), watchdog and stop (an
/// object; `{}`: the stop's defaults and nothing else).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Supervision {
    /// The contact observer; default none.
    #[serde(default)]
    pub observer: Option<Observer>,
    /// Reactions, in order; default none.
    #[serde(default)]
    pub reactions: Vec<Reaction>,
    /// The watchdog; default none.
    #[serde(default)]
    pub watchdog: Option<Watchdog>,
    /// The stop's ramp; default `{}`.
    #[serde(default)]
    pub stop: Option<Stop>,
}

fn bad(what: &'static str, reason: &'static str) -> crate::Error {
    crate::Error::InvalidParameter { what, reason }
}

impl Supervision {
    /// A contact observer of gain `gain` \[1/s\] on the end effector alone (no reaction, no
    /// watchdog): the estimate the force axes or a log read.
    #[must_use]
    pub fn observing(gain: f64) -> Self {
        Supervision {
            observer: Some(Observer {
                gain,
                frame: None,
                damping: observer_damping(),
            }),
            reactions: Vec::new(),
            watchdog: None,
            stop: None,
        }
    }

    /// The supervision for `model`.
    ///
    /// # Errors
    /// As [`control::Supervision`]'s builders; a `then` that does not fit (`hold` on a
    /// reaction, `report` on the watchdog).
    pub fn build(&self, model: &Model) -> Result<control::Supervision> {
        let mut s = control::Supervision::new();
        if let Some(o) = &self.observer {
            let setup = ObserverSetup {
                gain: o.gain,
                frame: FrameRef::resolve(o.frame.as_ref(), model)?,
                damping: o.damping,
            };
            s = s.with_observer(model, setup)?;
        }
        for r in &self.reactions {
            let condition = match &r.when {
                When::Force {
                    source,
                    axis,
                    above,
                } => control::Condition::Force {
                    source: match source {
                        ForceSource::Observer => control::ForceSource::Observer,
                        ForceSource::Sensor => control::ForceSource::Sensor,
                    },
                    axis: (*axis).into(),
                    above: *above,
                },
                When::JointTorque {
                    source,
                    joint,
                    above,
                } => control::Condition::JointTorque {
                    source: match source {
                        TorqueSource::External => control::TorqueSource::External,
                        TorqueSource::Commanded => control::TorqueSource::Commanded,
                    },
                    joint: *joint,
                    above: *above,
                },
                When::TargetWithin(below) => control::Condition::TargetWithin { below: *below },
                When::Elapsed(after) => control::Condition::Elapsed { after: *after },
            };
            let action = match r.then {
                Then::Stop => control::Action::Stop,
                Then::Report => control::Action::Report,
                Then::Hold => return Err(bad("reactions.then", "is `stop` or `report`")),
            };
            s = s.with_reaction(model.nv(), control::Reaction { condition, action })?;
        }
        if let Some(w) = &self.watchdog {
            let action = match w.then {
                Then::Stop => control::WatchdogAction::Stop,
                Then::Hold => control::WatchdogAction::Hold,
                Then::Report => return Err(bad("watchdog.then", "is `stop` or `hold`")),
            };
            s = s.with_watchdog(control::Watchdog {
                timeout: w.timeout,
                action,
            })?;
        }
        if let Some(st) = &self.stop {
            s = s.with_stop(StopRamp {
                ramp_time: st.ramp_time,
                rest_speed: st.rest_speed,
                damping: st.damping,
            })?;
        }
        Ok(s)
    }

    /// The description of `s` (frames by index; the stop always given).
    #[must_use]
    pub fn of(s: &control::Supervision) -> Self {
        let reactions = s
            .reactions()
            .map(|r| Reaction {
                when: match r.condition {
                    control::Condition::Force {
                        source,
                        axis,
                        above,
                    } => When::Force {
                        source: match source {
                            control::ForceSource::Observer => ForceSource::Observer,
                            control::ForceSource::Sensor => ForceSource::Sensor,
                        },
                        axis: axis.into(),
                        above,
                    },
                    control::Condition::JointTorque {
                        source,
                        joint,
                        above,
                    } => When::JointTorque {
                        source: match source {
                            control::TorqueSource::External => TorqueSource::External,
                            control::TorqueSource::Commanded => TorqueSource::Commanded,
                        },
                        joint,
                        above,
                    },
                    control::Condition::TargetWithin { below } => When::TargetWithin(below),
                    control::Condition::Elapsed { after } => When::Elapsed(after),
                },
                then: match r.action {
                    control::Action::Stop => Then::Stop,
                    control::Action::Report => Then::Report,
                },
            })
            .collect();
        let stop = s.stop_ramp();
        Supervision {
            observer: s.observer_setup().map(|o| Observer {
                gain: o.gain,
                frame: Some(FrameRef::Index(o.frame.0)),
                damping: o.damping,
            }),
            reactions,
            watchdog: s.watchdog().map(|w| Watchdog {
                timeout: w.timeout,
                then: match w.action {
                    control::WatchdogAction::Stop => Then::Stop,
                    control::WatchdogAction::Hold => Then::Hold,
                },
            }),
            stop: Some(Stop {
                ramp_time: stop.ramp_time,
                rest_speed: stop.rest_speed,
                damping: stop.damping,
            }),
        }
    }
}
