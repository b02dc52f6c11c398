//! What the loop publishes for the other side every period ([`Telemetry`]), without blocking.

use super::{LoopLaw, LoopStats, Reading, Shared};
use impedance_core::{JointVector, MAX_NV};
use nalgebra::Isometry3;

/// The loop's state as last published (fixed-size: no allocation to publish it).
#[derive(Debug, Clone, Copy)]
pub struct Telemetry {
    /// The robot's time \[s\].
    pub t: f64,
    /// Periods stepped.
    pub steps: u64,
    /// Joints.
    pub nv: usize,
    /// Joint positions \[rad\].
    pub q: [f64; MAX_NV],
    /// Joint velocities [rad/s].
    pub qd: [f64; MAX_NV],
    /// Commanded torques [N·m] (after the robot's limits).
    pub tau: [f64; MAX_NV],
    /// The controlled frame's position in the robot's base frame \[m\].
    pub tip: [f64; 3],
    /// The position the reference asks of it \[m\] (NaN for a law without a Cartesian target).
    pub target: [f64; 3],
    /// The external wrench the law read ([`Reading::wrench`]), linear first, base axes [N, N·m].
    pub wrench: [f64; 6],
    /// Periods missed so far ([`LoopStats::missed_deadlines`]).
    pub missed_deadlines: u64,
    /// Periods so far in which the law commanded its safe fallback torque instead of its own
    /// ([`LoopStats::safe_torque_steps`]).
    pub safe_torque_steps: u64,
    /// Largest period jitter so far \[µs\].
    pub max_jitter_us: f64,
    /// Whether the control phase is over and the calm stop runs.
    pub stopping: bool,
    /// Whether the loop still runs.
    pub running: bool,
    /// Whether a reaction of the law's supervision switched the loop to its reaction
    /// reference ([`RealtimeLoop::set_reaction_reference`](super::RealtimeLoop::set_reaction_reference)).
    pub switched: bool,
}

impl Telemetry {
    pub(super) fn new(nv: usize) -> Self {
        Telemetry {
            t: 0.0,
            steps: 0,
            nv,
            q: [0.0; MAX_NV],
            qd: [0.0; MAX_NV],
            tau: [0.0; MAX_NV],
            tip: [f64::NAN; 3],
            target: [f64::NAN; 3],
            wrench: [0.0; 6],
            missed_deadlines: 0,
            safe_torque_steps: 0,
            max_jitter_us: 0.0,
            stopping: false,
            running: true,
            switched: false,
        }
    }
}

/// Publish the telemetry if the other side is not reading it right now.
pub(super) fn publish<L: LoopLaw>(
    shared: &Shared<L>,
    reading: &Reading,
    tau: &JointVector,
    tip: &Isometry3<f64>,
    target: Option<Isometry3<f64>>,
    stats: &LoopStats,
    (stopping, switched): (bool, bool),
) {
    let nv = reading.nv;
    if let Ok(mut t) = shared.telemetry.try_lock() {
        t.t = reading.time;
        t.steps = stats.steps;
        t.q[..nv].copy_from_slice(&reading.q[..nv]);
        t.qd[..nv].copy_from_slice(&reading.qd[..nv]);
        t.tau[..nv].copy_from_slice(&tau.as_slice()[..nv]);
        t.tip = tip.translation.vector.into();
        t.target = target.map_or([f64::NAN; 3], |p| p.translation.vector.into());
        t.wrench
            .copy_from_slice(reading.wrench.to_vector6().as_slice());
        t.missed_deadlines = stats.missed_deadlines;
        t.safe_torque_steps = stats.safe_torque_steps;
        t.max_jitter_us = stats.jitter.max();
        t.stopping = stopping;
        t.switched = switched;
    }
}
