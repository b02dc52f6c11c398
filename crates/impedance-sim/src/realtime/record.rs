//! Recording a real-time run: the loop sends one fixed-size [`Sample`] per period over a
//! bounded channel (never waiting), and a [`LogWriter`] thread writes them as the same MCAP
//! topics a simulated run has — `/joint_states`, `/ee/pose`, `/ee/target` and the robot's
//! external wrench as `/wrench/ideal_contact` — so Foxglove and `python/verify` read robot runs
//! as they read simulated ones (`docs/logs.md`).

use super::robot::Reading;
use crate::error::{config, Result};
use crate::log::record::write_pose;
use crate::log::topics::{JointStates, WrenchMsg, JOINT_STATES_SCHEMA, WRENCH_SCHEMA};
use crate::log::McapLog;
use impedance_core::{JointVector, MAX_NV};
use nalgebra::Isometry3;
use std::path::Path;
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use std::thread::JoinHandle;

/// Periods the channel holds before the loop drops samples (10 s at 1 kHz).
const CAPACITY: usize = 10_000;

/// One period of a real-time run.
#[derive(Debug, Clone, Copy)]
pub struct Sample {
    /// The robot's time \[s\].
    pub t: f64,
    /// Joints.
    pub nv: usize,
    /// Joint positions \[rad\].
    pub q: [f64; MAX_NV],
    /// Joint velocities [rad/s].
    pub qd: [f64; MAX_NV],
    /// The torque sent [N·m].
    pub tau: [f64; MAX_NV],
    /// The controlled frame's pose, base frame.
    pub tip: Isometry3<f64>,
    /// The pose the reference asks of it, if it names one.
    pub target: Option<Isometry3<f64>>,
    /// The external wrench the robot reported, linear first, base axes [N, N·m].
    pub wrench: [f64; 6],
    /// Whether this period belongs to the calm stop.
    pub stopping: bool,
    /// The law's contact observer's estimate of the wrench the tip exerts, linear first,
    /// base axes [N, N·m] (`None` without an observer).
    pub observed: Option<[f64; 6]>,
    /// Whether a reaction of the law's supervision has fired (this period or before).
    pub reacted: bool,
}

impl Sample {
    pub(crate) fn new(
        r: &Reading,
        tau: &JointVector,
        tip: Isometry3<f64>,
        target: Option<Isometry3<f64>>,
        stopping: bool,
    ) -> Self {
        let mut t = [0.0; MAX_NV];
        t[..r.nv].copy_from_slice(&tau.as_slice()[..r.nv]);
        let mut wrench = [0.0; 6];
        wrench.copy_from_slice(r.wrench.to_vector6().as_slice());
        Sample {
            t: r.time,
            nv: r.nv,
            q: r.q,
            qd: r.qd,
            tau: t,
            tip,
            target,
            wrench,
            stopping,
            observed: None,
            reacted: false,
        }
    }
}

/// A thread writing a run's samples to an MCAP log.
pub struct LogWriter {
    thread: Option<JoinHandle<Result<u64>>>,
}

impl LogWriter {
    /// Create the log at `path` (written beside it and renamed when finished) for a robot with
    /// joints `names`; returns the writer and the sender to give the loop
    /// ([`RealtimeLoop::start_recorded`](super::RealtimeLoop::start_recorded)).
    ///
    /// # Errors
    /// The log cannot be created; the thread cannot start.
    pub fn create(path: &Path, names: Vec<String>) -> Result<(Self, SyncSender<Sample>)> {
        Self::tapped(Some(path), names, |_| {})
    }

    /// As [`create`](Self::create), also calling `tap` on every sample in the writer's thread
    /// (to compute a run's metrics); without `path`, only the tap runs.
    ///
    /// # Errors
    /// As [`create`](Self::create).
    pub fn tapped(
        path: Option<&Path>,
        names: Vec<String>,
        mut tap: impl FnMut(&Sample) + Send + 'static,
    ) -> Result<(Self, SyncSender<Sample>)> {
        let log = path.map(McapLog::create).transpose()?;
        let (tx, rx) = sync_channel(CAPACITY);
        let thread = std::thread::Builder::new()
            .name("impedance-log".into())
            .spawn(move || write_all(log, &rx, &names, &mut tap))
            .map_err(|e| config(format!("could not start the log thread: {e}")))?;
        Ok((
            LogWriter {
                thread: Some(thread),
            },
            tx,
        ))
    }

    /// Wait until the loop has ended (its sender dropped) and the log is finished; the number
    /// of samples written.
    ///
    /// # Errors
    /// Writing the log failed.
    pub fn finish(mut self) -> Result<u64> {
        match self.thread.take() {
            Some(t) => t
                .join()
                .unwrap_or_else(|_| Err(config("the log thread panicked"))),
            None => Ok(0),
        }
    }
}

fn write_all(
    mut log: Option<McapLog>,
    rx: &Receiver<Sample>,
    names: &[String],
    tap: &mut dyn FnMut(&Sample),
) -> Result<u64> {
    let mut n = 0;
    let mut outcome = Ok(());
    for s in rx.iter() {
        tap(&s);
        if let (Some(log), true) = (log.as_mut(), outcome.is_ok()) {
            outcome = write_sample(log, &s, names);
        }
        n += 1;
    }
    // Finish whatever happened, so the file is never left torn.
    let finished = log.as_mut().map_or(Ok(()), McapLog::finish);
    outcome.and(finished).map(|()| n)
}

fn write_sample(log: &mut McapLog, s: &Sample, names: &[String]) -> Result<()> {
    let nv = s.nv;
    let states = JointStates {
        t: s.t,
        name: names,
        q: &s.q[..nv],
        qd: &s.qd[..nv],
        tau_cmd: &s.tau[..nv],
        tau_applied: &s.tau[..nv],
    };
    log.write(
        "/joint_states",
        "impedance.JointStates",
        JOINT_STATES_SCHEMA,
        s.t,
        &states,
    )?;
    write_pose(log, "/ee/pose", s.t, &s.tip)?;
    if let Some(target) = &s.target {
        write_pose(log, "/ee/target", s.t, target)?;
    }
    let p = s.tip.translation.vector;
    let wrench = WrenchMsg {
        t: s.t,
        source: "robot_estimate".into(),
        force: [s.wrench[0], s.wrench[1], s.wrench[2]],
        torque: [s.wrench[3], s.wrench[4], s.wrench[5]],
        normal_force: 0.0,
        penetration: 0.0,
        point: [p.x, p.y, p.z],
    };
    log.write(
        "/wrench/ideal_contact",
        "impedance.Wrench",
        WRENCH_SCHEMA,
        s.t,
        &wrench,
    )?;
    if let Some(w) = &s.observed {
        let observed = WrenchMsg {
            t: s.t,
            source: "momentum_observer".into(),
            force: [w[0], w[1], w[2]],
            torque: [w[3], w[4], w[5]],
            normal_force: 0.0,
            penetration: 0.0,
            point: [p.x, p.y, p.z],
        };
        log.write(
            "/wrench/observer",
            "impedance.Wrench",
            WRENCH_SCHEMA,
            s.t,
            &observed,
        )?;
    }
    Ok(())
}
