//! Paper S3: two arms holding one object, with an external (object) impedance, an internal
//! (per end effector) impedance, second-order CLIK and a joint PID per arm. Switching the two
//! impedances on and off gives the paper's four configurations (position only, external
//! only, internal only, both).
//!
//! Chain per step (S3 Fig. 1): measured wrenches → `h = h_E + h_I` (grasp matrix) → external
//! filter `T_ed → T_er` → grasp kinematics (eq. 7) `T_er → T_kd` → internal filter
//! `T_kd → T_kr` → CLIK `T_kr → q_kr, q̇_kr` → PID (+ gravity compensation) → `τ_k`.
//! A filter that is off passes its input through unchanged.

use super::clik::{Clik, ClikGains};
use super::grasp::{decompose, end_effector_motion, Decomposition};
use super::law::{
    pose_is_finite, twists_are_finite, ControlLaw, DualArm, Guarded, JointReference, LawOutput,
    Screen, Step,
};
use super::object_impedance::{ExternalImpedance, ImpedanceParams, InternalImpedance};
use super::pid::{JointPid, JointPidGains, PidOutput};
use super::trajectory::TrajectoryPoint;
use super::{FrictionCompensation, JointLimitAvoidance, SafetyLimits, Supervision};
use super::{RobotState, TorqueParts};
use crate::error::Result;
use crate::frame_placement;
use crate::model::{Data, FrameId, Model};
use crate::spatial::Twist;
use crate::valid::check_dt;
use nalgebra::{Isometry3, Matrix3, Vector3};

/// How one arm is set up in the cell, as the controller believes it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmSetup {
    /// Pose of the arm's base in the world, `X_WB`.
    pub base: Isometry3<f64>,
    /// The end-effector frame.
    pub frame: FrameId,
    /// Pose of the end effector in the object frame, `X_OE` (the grasp; its translation is
    /// the virtual stick `r_k^e`).
    pub grasp: Isometry3<f64>,
    /// Joint PID gains (with gravity compensation).
    pub pid: JointPidGains,
    /// CLIK gains.
    pub clik: ClikGains,
    /// Internal impedance `M_I`, `D_I`, `K_I`.
    pub internal: ImpedanceParams,
}

/// The cell: object, external impedance and which impedances are on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CooperativeConfig {
    /// Object mass \[kg\].
    pub object_mass: f64,
    /// Object inertia in its own frame [kg·m²].
    pub object_inertia: Matrix3<f64>,
    /// Inertia scaling factors `α_p, α_o ≥ 1`.
    pub alpha: [f64; 2],
    /// External impedance `D_e`, `K_e` (the `mass` field is unused).
    pub external: ImpedanceParams,
    /// Gravity in world axes [m/s²].
    pub gravity: Vector3<f64>,
    /// External (object) impedance on.
    pub external_on: bool,
    /// Internal impedance on.
    pub internal_on: bool,
}

/// The desired object trajectory `T_ed` (world axes, object frame origin).
pub type ObjectReference = TrajectoryPoint;

/// Everything [`CooperativeImpedance::update`] computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CooperativeOutput {
    /// Torques of arm 1 and arm 2.
    pub torques: [TorqueParts; 2],
    /// External/internal split of the measured wrenches.
    pub decomposition: Decomposition,
    /// The object reference `T_er` (equal to `T_ed` with the external impedance off).
    pub object_reference: TrajectoryPoint,
    /// The end-effector references `T_kr` in world axes.
    pub arm_references: [TrajectoryPoint; 2],
    /// The object pose estimated from arm 1's measured end effector and its grasp.
    pub object_pose: Isometry3<f64>,
}

#[derive(Debug, Clone)]
struct Arm {
    setup: ArmSetup,
    clik: Clik,
    pid: JointPid,
    /// The PID's output, reused every step.
    pid_out: PidOutput,
    internal: InternalImpedance,
}

/// Paper S3's cooperative impedance controller for two arms.
#[derive(Debug, Clone)]
pub struct CooperativeImpedance {
    config: CooperativeConfig,
    external: ExternalImpedance,
    arms: [Arm; 2],
    started: bool,
}

impl CooperativeImpedance {
    /// The controller for two arms (`models\[k\]` in its own base frame).
    ///
    /// # Errors
    /// Parameter errors of the filters, CLIK and PID.
    pub fn new(
        models: [&Model; 2],
        setups: [ArmSetup; 2],
        config: CooperativeConfig,
    ) -> Result<Self> {
        let external = ExternalImpedance::new(
            config.object_mass,
            config.object_inertia,
            config.alpha[0],
            config.alpha[1],
            config.external,
            config.gravity,
        )?;
        let arm = |k: usize| -> Result<Arm> {
            let pid = JointPid::new(models[k], setups[k].pid)?;
            Ok(Arm {
                setup: setups[k],
                clik: Clik::new(models[k], setups[k].frame, setups[k].clik)?,
                pid_out: pid.blank_output(models[k]),
                pid,
                internal: InternalImpedance::new(setups[k].internal)?,
            })
        };
        Ok(CooperativeImpedance {
            config,
            external,
            arms: [arm(0)?, arm(1)?],
            started: false,
        })
    }

    /// Switch the external and internal impedances on or off (takes effect at once; a filter
    /// switched on restarts from its input).
    pub fn set_impedances(&mut self, external_on: bool, internal_on: bool) {
        if external_on && !self.config.external_on {
            self.external.reset();
        }
        if internal_on && !self.config.internal_on {
            for a in &mut self.arms {
                a.internal.reset();
            }
        }
        self.config.external_on = external_on;
        self.config.internal_on = internal_on;
    }

    /// Replace the safety limits of arm 1 and arm 2 (default: each model's effort limits).
    /// Their non-finite policies decide what a NaN/∞ input does to the whole cell.
    #[must_use]
    pub fn with_limits(mut self, limits: [SafetyLimits; 2]) -> Self {
        self.set_limits(limits);
        self
    }

    /// Replace the safety limits of arm 1 and arm 2 while the cell runs (from the next step;
    /// each arm's rate-limit history is kept).
    pub fn set_limits(&mut self, limits: [SafetyLimits; 2]) {
        for (arm, l) in self.arms.iter_mut().zip(limits) {
            arm.pid.set_limits(l);
        }
    }

    /// Add, replace or (`None`) remove the friction compensation of arm 1 and arm 2 (each
    /// arm's joint PID adds it before its safety layer).
    pub fn set_friction(&mut self, friction: [Option<FrictionCompensation>; 2]) {
        for (arm, f) in self.arms.iter_mut().zip(friction) {
            arm.pid.set_friction(f);
        }
    }

    /// Add, replace or (`None`) remove the joint-limit avoidance of arm 1 and arm 2.
    pub fn set_limit_avoidance(&mut self, avoidance: [Option<JointLimitAvoidance>; 2]) {
        for (arm, a) in self.arms.iter_mut().zip(avoidance) {
            arm.pid.set_limit_avoidance(a);
        }
    }

    /// Add, replace or (`None`) remove the supervision of arm 1 and arm 2 (contact observer,
    /// reactions, watchdog, stop; each arm's joint PID runs its own). The cell stops as one:
    /// when either arm's supervision starts its stop, the other's starts too — in the same
    /// period when arm 1 stopped first, one period later when arm 2 did (the arms are stepped
    /// in order).
    pub fn set_supervision(&mut self, supervision: [Option<Supervision>; 2]) {
        for (arm, s) in self.arms.iter_mut().zip(supervision) {
            arm.pid.set_supervision(s);
        }
    }

    /// The supervision of arm `k` (0 or 1), if any.
    #[must_use]
    pub fn supervision(&self, k: usize) -> Option<&Supervision> {
        self.arms.get(k).and_then(|a| a.pid.supervision())
    }

    /// Once either arm's supervision is stopping, the other's stops too.
    fn stop_together(&mut self) {
        let stopping = self
            .arms
            .iter()
            .any(|a| a.pid.supervision().is_some_and(Supervision::stopping));
        if stopping {
            self.stop_all();
        }
    }

    /// Start every arm's supervised stop; `false` when neither arm has a supervision.
    fn stop_all(&mut self) -> bool {
        let mut any = false;
        for a in &mut self.arms {
            if let Some(s) = a.pid.supervision_mut() {
                s.stop();
                any = true;
            }
        }
        any
    }

    /// The joint-limit avoidance of arm `k` (0 or 1), if any.
    #[must_use]
    pub fn limit_avoidance(&self, k: usize) -> Option<&JointLimitAvoidance> {
        self.arms.get(k).and_then(|a| a.pid.limit_avoidance())
    }

    /// The friction compensation of arm `k` (0 or 1), if any.
    #[must_use]
    pub fn friction(&self, k: usize) -> Option<&FrictionCompensation> {
        self.arms.get(k).and_then(|a| a.pid.friction())
    }

    /// The cell's configuration (with the impedances' current on/off).
    #[must_use]
    pub fn config(&self) -> &CooperativeConfig {
        &self.config
    }

    /// How arm 1 and arm 2 are set up.
    #[must_use]
    pub fn setups(&self) -> [&ArmSetup; 2] {
        [&self.arms[0].setup, &self.arms[1].setup]
    }

    /// The safety limits of arm `k` (0 or 1).
    #[must_use]
    pub fn limits(&self, k: usize) -> Option<&SafetyLimits> {
        self.arms.get(k).map(|a| a.pid.limits())
    }

    /// The guard's screen for both arms: `Some` safe torques for both when any input of
    /// either is not finite (both wrenches and the reference feed both arms).
    fn screen(
        &mut self,
        model: &DualArm,
        data: &mut [Data; 2],
        states: &[RobotState<'_>; 2],
        reference: &ObjectReference,
        dt: f64,
    ) -> Result<Option<[TorqueParts; 2]>> {
        check_dt(dt)?;
        let mut rejected = [None, None];
        for k in 0..2 {
            let (guard, fallback) = self.arms[k].pid.guard();
            rejected[k] = guard.screen(
                &model.arms[k],
                &mut data[k],
                &states[k],
                reference,
                fallback,
                dt,
            )?;
        }
        if rejected.iter().all(Option::is_none) {
            return Ok(None);
        }
        let mut torques = [
            TorqueParts::zeros(model.arms[0].nv()),
            TorqueParts::zeros(model.arms[1].nv()),
        ];
        for k in 0..2 {
            torques[k] = match rejected[k] {
                Some(t) => t,
                None => {
                    let (guard, fallback) = self.arms[k].pid.guard();
                    let what = "the other arm's input";
                    guard.reject(what, &model.arms[k], &mut data[k], &states[k], fallback, dt)?
                }
            };
        }
        Ok(Some(torques))
    }

    /// One control step on screened inputs.
    /// One control step. `states\[k\].wrench` is the wrench end effector `k` exerts on the
    /// object, **world axes**, moment about the end effector.
    ///
    /// # Errors
    /// Dimension errors, bad `dt`, non-finite wrenches, model errors.
    #[inline]
    fn law(
        &mut self,
        model: &DualArm,
        datas: &mut [Data; 2],
        states: &[RobotState<'_>; 2],
        reference: &ObjectReference,
        dt: f64,
        out: &mut CooperativeOutput,
    ) -> Result<()> {
        let models = [&model.arms[0], &model.arms[1]];
        // Measured end-effector poses in the world.
        let mut x_we = [Isometry3::identity(); 2];
        for k in 0..2 {
            let x_be = frame_placement(
                models[k],
                &mut datas[k],
                states[k].q,
                self.arms[k].setup.frame,
            )?;
            x_we[k] = self.arms[k].setup.base * x_be;
        }
        let object_pose = x_we[0] * self.arms[0].setup.grasp.inverse();
        // Virtual sticks in world axes, from the object estimate and the believed grasp.
        let r = [0, 1].map(|k| object_pose.rotation * self.arms[k].setup.grasp.translation.vector);
        let h1 = states[0].wrench.to_vector6();
        let h2 = states[1].wrench.to_vector6();
        let decomposition = decompose(&r[0], &r[1], &h1, &h2);
        if !self.started {
            for k in 0..2 {
                self.arms[k].clik.reset_to(states[k].q, states[k].qd)?;
            }
            self.started = true;
        }
        let object_reference = if self.config.external_on {
            self.external
                .update(reference, &decomposition.external, dt)?
        } else {
            *reference
        };
        let mut arm_references = [object_reference; 2];
        for (k, data) in datas.iter_mut().enumerate() {
            self.stop_together();
            let arm = &mut self.arms[k];
            let (pose, twist, acc) = end_effector_motion(
                &object_reference.pose,
                &object_reference.twist,
                &object_reference.acceleration,
                &arm.setup.grasp,
            );
            let desired = TrajectoryPoint {
                pose,
                twist,
                acceleration: acc,
            };
            let world_ref = if self.config.internal_on {
                arm.internal
                    .update(&desired, &decomposition.internal_parts[k], dt)?
            } else {
                desired
            };
            arm_references[k] = world_ref;
            // World → arm base frame.
            let b_inv = arm.setup.base.inverse();
            let rot = |t: &Twist| Twist {
                linear: b_inv.rotation * t.linear,
                angular: b_inv.rotation * t.angular,
            };
            let base_ref = TrajectoryPoint {
                pose: b_inv * world_ref.pose,
                twist: rot(&world_ref.twist),
                acceleration: rot(&world_ref.acceleration),
            };
            let (mut qr, mut qdr) = ([0.0; crate::MAX_NV], [0.0; crate::MAX_NV]);
            let nv = models[k].nv();
            let diverged = match arm.clik.update(models[k], data, &base_ref, dt) {
                Ok((q_r, qd_r)) => {
                    qr[..nv].copy_from_slice(q_r);
                    qdr[..nv].copy_from_slice(qd_r);
                    false
                }
                Err(crate::Error::NonFinite { .. }) => {
                    // The CLIK lost the reference (e.g. out of reach): hold the measured
                    // configuration and restart the CLIK there.
                    qr[..nv].copy_from_slice(states[k].q);
                    arm.clik
                        .reset_to(states[k].q, &[0.0; crate::MAX_NV][..nv])?;
                    true
                }
                Err(e) => return Err(e),
            };
            let joint_ref = JointReference::new(&qr[..nv], &qdr[..nv])?;
            // Both arms were screened with their PIDs' guards: run the PID's own law.
            let step = Step {
                model: models[k],
                data,
                state: &states[k],
                reference: &joint_ref,
                dt,
            };
            arm.pid.law(step, &mut arm.pid_out)?;
            out.torques[k] = arm.pid_out.torque;
            out.torques[k].flags.non_finite_output |= diverged;
        }
        out.decomposition = decomposition;
        out.object_reference = object_reference;
        out.arm_references = arm_references;
        out.object_pose = object_pose;
        Ok(())
    }
}

impl Screen for TrajectoryPoint {
    fn is_finite(&self) -> bool {
        pose_is_finite(&self.pose) && twists_are_finite(&[&self.twist, &self.acceleration])
    }

    fn check_shape(&self) -> Result<()> {
        super::law::check_pose_and(
            &self.pose,
            &[self.twist.to_vector6(), self.acceleration.to_vector6()],
        )
    }
}

impl LawOutput for CooperativeOutput {
    fn torques(&self) -> &[TorqueParts] {
        &self.torques
    }
}

impl ControlLaw for CooperativeImpedance {
    type Plant = DualArm;
    type Reference = ObjectReference;
    type Output = CooperativeOutput;
    const NAME: &'static str = "cooperative_impedance";

    /// One control step. `state[k].wrench` is the wrench end effector `k` exerts on the
    /// object, **world axes**, moment about the end effector.
    fn update_into(
        &mut self,
        model: &DualArm,
        data: &mut [Data; 2],
        state: &[RobotState<'_>; 2],
        reference: &ObjectReference,
        dt: f64,
        out: &mut CooperativeOutput,
    ) -> Result<()> {
        if let Some(torques) = self.screen(model, data, state, reference, dt)? {
            *out = CooperativeOutput {
                torques,
                decomposition: super::grasp::Decomposition::zero(),
                object_reference: *reference,
                arm_references: [*reference; 2],
                object_pose: Isometry3::identity(),
            };
            return Ok(());
        }
        self.law(model, data, state, reference, dt, out)
    }

    fn blank_output(&self, model: &DualArm) -> CooperativeOutput {
        let point = TrajectoryPoint {
            pose: Isometry3::identity(),
            twist: Twist::default(),
            acceleration: Twist::default(),
        };
        CooperativeOutput {
            torques: [
                TorqueParts::zeros(model.arms[0].nv()),
                TorqueParts::zeros(model.arms[1].nv()),
            ],
            decomposition: super::grasp::Decomposition::zero(),
            object_reference: point,
            arm_references: [point; 2],
            object_pose: Isometry3::identity(),
        }
    }

    /// A new reference has arrived: both arms' watchdogs start their clocks again.
    fn feed_reference(&mut self) {
        for a in &mut self.arms {
            if let Some(s) = a.pid.supervision_mut() {
                s.feed();
            }
        }
    }

    /// Ramp both arms into their supervised damping-only stops now; `false`, and nothing
    /// happens, when neither arm has a supervision.
    fn stop(&mut self) -> bool {
        self.stop_all()
    }

    /// Restart everything at the next update.
    fn reset(&mut self) {
        self.started = false;
        self.external.reset();
        for a in &mut self.arms {
            a.internal.reset();
            a.pid.reset();
        }
    }
}
