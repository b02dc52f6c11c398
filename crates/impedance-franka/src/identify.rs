//! Friction identification on a robot under torque control (a Franka, or any
//! [`RealtimeRobot`]): the simulator's experiment ([`identify_friction_on`]) driven through one
//! torque session, every command held to the robot's effort and rate limits, the run ended
//! at a joint limit, and a damping-only stop to rest before the session ends.

use impedance_core::control::{SafetyFlags, SafetyLimits, SafetyState};
use impedance_core::{JointVector, Model};
use impedance_sim::identify::{
    identify_friction_on, FrictionExperiment, IdentifiedFriction, JointFit, JointPlant,
};
use impedance_sim::realtime::{limit_violation, Reading, RealtimeRobot, RobotSession};
use impedance_sim::Result;

/// The calm stop's joint damping \[N·m·s/rad\] and rest speed \[rad/s\], and its longest run \[s\].
const STOP_DAMPING: f64 = 5.0;
const REST_SPEED: f64 = 0.01;
const STOP_TIME: f64 = 3.0;

/// The experiment for a Franka (every joint): four speeds from 0.05 to 0.4 rad/s, segments of
/// at most 1 s, and a looser loop than the simulator's default (bandwidth 25 rad/s, damping
/// from 5 N·m·s/rad, gains made for at least 0.1 kg·m² per joint: the URDF a Franka serves
/// has no rotor inertia, and the link inertia alone of its wrist joints gives a loop too
/// loose to hold a speed). On `franka-sim` it finds the MJCF's friction (see the tests).
#[must_use]
pub fn franka_experiment() -> FrictionExperiment {
    FrictionExperiment {
        joints: (0..7).collect(),
        speeds: vec![0.05, 0.1, 0.2, 0.4],
        max_segment: 1.0,
        bandwidth: 25.0,
        min_damping: 5.0,
        min_inertia: 0.1,
        ..FrictionExperiment::default()
    }
}

/// A torque session as the experiment's plant.
struct SessionPlant<'m, S: RobotSession> {
    session: S,
    model: &'m Model,
    limits: SafetyLimits,
    memory: SafetyState,
    reading: Reading,
    dt: f64,
    check_limits: bool,
}

impl<S: RobotSession> SessionPlant<'_, S> {
    /// Command `tau` within the robot's limits (into `applied`), then read the next period.
    fn command(&mut self, tau: &[f64], applied: &mut [f64]) -> Result<()> {
        let nv = self.reading.nv;
        let mut t = JointVector::zeros();
        t.as_mut_slice()[..nv].copy_from_slice(tau);
        self.limits.apply(
            &mut self.memory,
            &mut t,
            self.dt,
            &mut SafetyFlags::default(),
        );
        applied.copy_from_slice(&t.as_slice()[..nv]);
        self.session.write(applied)?;
        self.session.read(&mut self.reading)?;
        let (q, qd) = (&self.reading.q[..nv], &self.reading.qd[..nv]);
        match limit_violation(self.model, q, qd) {
            Some(e) if self.check_limits => Err(e),
            _ => Ok(()),
        }
    }

    /// Damp the arm to rest (or for at most [`STOP_TIME`]), then end the session.
    fn stop(mut self) -> Result<()> {
        let nv = self.reading.nv;
        let mut tau = vec![0.0; nv];
        let mut applied = vec![0.0; nv];
        for _ in 0..(STOP_TIME / self.dt).round() as usize {
            let qd = &self.reading.qd[..nv];
            if qd.iter().all(|v| v.abs() < REST_SPEED) {
                break;
            }
            for (t, v) in tau.iter_mut().zip(qd) {
                *t = -STOP_DAMPING * v;
            }
            // A limit already crossed is no reason to stop damping.
            let check = std::mem::replace(&mut self.check_limits, false);
            self.command(&tau, &mut applied)?;
            self.check_limits = check;
        }
        self.session.finish(&vec![0.0; nv])
    }
}

impl<S: RobotSession> JointPlant for SessionPlant<'_, S> {
    fn period(
        &mut self,
        tau: &[f64],
        q: &mut [f64],
        qd: &mut [f64],
        applied: &mut [f64],
    ) -> Result<()> {
        self.command(tau, applied)?;
        let nv = self.reading.nv;
        q.copy_from_slice(&self.reading.q[..nv]);
        qd.copy_from_slice(&self.reading.qd[..nv]);
        Ok(())
    }

    fn time(&self) -> f64 {
        self.reading.time
    }
}

/// Identify `robot`'s joint friction from where it stands (module docs); `poll` stops the
/// run (`SimError::Interrupted`) when it says so. Whatever happens, the session ends with the
/// arm damped to rest.
///
/// # Errors
/// The experiment's ([`identify_friction_on`]), the robot's (a reflex, a lost connection), a
/// joint leaving its limits (on a real robot).
pub fn identify_friction_realtime<R: RealtimeRobot>(
    robot: &mut R,
    experiment: &FrictionExperiment,
    poll: &mut dyn FnMut() -> bool,
) -> Result<(IdentifiedFriction, Vec<JointFit>)> {
    let model = robot.model().clone();
    let (nv, dt, limits) = (model.nv(), robot.dt(), robot.limits());
    let check_limits = robot.stops_at_state_limits();
    experiment.check(nv)?;
    let mut session = robot.start()?;
    let mut reading = Reading::new(nv);
    session.read(&mut reading)?;
    let (q, qd) = (reading.q[..nv].to_vec(), reading.qd[..nv].to_vec());
    // The rate limit counts from the zero torque the session starts at.
    let mut memory = SafetyState::default();
    limits.apply(
        &mut memory,
        &mut JointVector::zeros(),
        dt,
        &mut SafetyFlags::default(),
    );
    let mut plant = SessionPlant {
        session,
        model: &model,
        limits,
        memory,
        reading,
        dt,
        check_limits,
    };
    let found = identify_friction_on(&mut plant, &model, (&q, &qd), dt, experiment, poll);
    let stopped = plant.stop();
    let found = found?;
    stopped?;
    Ok(found)
}
