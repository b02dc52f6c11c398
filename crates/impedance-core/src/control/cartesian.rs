//! Paper S0: Cartesian impedance with the co-stiffness spatial spring, gravity compensation
//! and joint damping, `τ = Jᵀ(q) W⁰ + g(q) − D_n q̇`.

mod admittance;
mod posture;
mod reference;
mod selection;
mod spring_change;
mod task_dynamics;

pub use admittance::{SpatialAdmittance, ToolWeight, WristAdmittance, WristSensor};
pub use reference::PoseReference;
pub use selection::{AxisMode, ForceGains, Selection};
pub use task_dynamics::{TaskDynamics, DEFAULT_TASK_REGULARIZATION};

use super::guard::{Fallback, Guard};
use super::law::{guarded_law, Guarded, Step};
use super::safety::SafetyLimits;
use super::stiffness::{FrameSchedule, StiffnessFrame};
use super::tank::{EnergyTank, TankReport};
use super::{PoseFilter, TorqueParts};
use crate::algo::{ensure_kinematics, frame_pose};
use crate::error::{Error, Result};
use crate::model::pose::{mul3, mul3v};
use crate::model::{Data, FrameId, Model};
use crate::spatial::{exp_so3, log_so3, rotation_matrix, Wrench};
use crate::spring::SpatialSpring;
use crate::{gravity, Jacobian, JointVector, Matrix6, Vector6};
use nalgebra::{Isometry3, Matrix3, Vector3};
use posture::Posture;
use spring_change::SpringSmoothing;

/// Gains of [`CartesianImpedance`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartesianImpedanceGains {
    /// The spatial spring (stiffness `K_t`, `K_o`, `K_c`).
    pub spring: SpatialSpring,
    /// Joint damping `D_n` per joint [N·m·s/rad].
    pub joint_damping: JointVector,
    /// Optional Cartesian damping on the tip's twist relative to the desired twist
    /// (6 × 6, linear first, world axes) [N·s/m, N·m·s/rad]; zero by default.
    pub cartesian_damping: Matrix6,
}

impl CartesianImpedanceGains {
    /// Spring plus joint damping `D_n` (`nv` entries, ≥ 0).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for negative or non-finite damping.
    pub fn new(spring: SpatialSpring, joint_damping: &[f64]) -> Result<Self> {
        if joint_damping.len() > crate::MAX_NV {
            return Err(Error::CapacityExceeded {
                what: "joint_damping",
                capacity: crate::MAX_NV,
            });
        }
        crate::valid::check_gains("joint_damping", joint_damping)?;
        let mut d = JointVector::zeros();
        d.as_mut_slice()[..joint_damping.len()].copy_from_slice(joint_damping);
        Ok(CartesianImpedanceGains {
            spring,
            joint_damping: d,
            cartesian_damping: Matrix6::zeros(),
        })
    }

    /// The same gains with a Cartesian damping matrix (symmetric, positive semi-definite).
    ///
    /// # Errors
    /// As [`SpatialSpring::new`] for the matrix checks.
    pub fn with_cartesian_damping(mut self, d: Matrix6) -> Result<Self> {
        crate::spring::check_psd6("cartesian_damping", &d)?;
        self.cartesian_damping = d;
        Ok(self)
    }
}

/// Everything one step of [`CartesianImpedance`] computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartesianOutput {
    /// Torque and its parts.
    pub torque: TorqueParts,
    /// The spring's wrench on the tip in tip coordinates (moment about the tip origin).
    pub wrench_tip: Wrench,
    /// The total Cartesian wrench (spring + Cartesian damping, with selected axes: the spring
    /// and damping of their compliant axes and the force axes' command) in world axes, at the
    /// tip.
    pub wrench_world: Wrench,
    /// `[p_D − p_T; log(R_WD R_WTᵀ)]`, world axes, after clipping.
    pub pose_error: Vector6,
    /// Potential energy stored in the spring \[J\].
    pub spring_energy: f64,
    /// The tip pose `X_WT`.
    pub tip_pose: Isometry3<f64>,
    /// Energy-tank report, if a tank guards stiffness changes.
    pub tank: Option<TankReport>,
}

/// Paper S0's Cartesian impedance controller.
///
/// `τ = J_WTᵀ W_W + g(q) − D_n q̇`, where `W_W` is the spatial spring's wrench on the tip
/// (`wrench(X_DT)`, tip coordinates) mapped to world axes at the tip (equivalent to S0's
/// `Ad_{H_0^t}ᵀ W^t` with the spatial Jacobian), plus an optional Cartesian damping
/// `−D_c (V_T − V_D)`. Stiffness may be changed at run time ([`set_spring`](Self::set_spring));
/// with an [`EnergyTank`] the energy a stiffness increase adds to the spring is paid from the
/// tank, and the change is spread over several steps when the tank runs low; with
/// [`with_stiffness_smoothing`](Self::with_stiffness_smoothing) it is approached through a
/// first-order filter (`cartesian/spring_change.rs`).
#[derive(Debug, Clone)]
pub struct CartesianImpedance {
    gains: CartesianImpedanceGains,
    pending_spring: Option<SpatialSpring>,
    frame: FrameId,
    gravity_compensation: bool,
    guard: Guard,
    jac: Jacobian,
    tank: Option<EnergyTank>,
    filter: Option<PoseFilter>,
    frames: FrameSchedule,
    posture: Option<Posture>,
    smoothing: SpringSmoothing,
    task: Option<TaskDynamics>,
    selection: Option<Selection>,
    admittance: Option<WristAdmittance>,
}

/// `R` and `p` of a relative pose, clipped to the error bounds.
struct Relative {
    r: Matrix3<f64>,
    p: Vector3<f64>,
}

impl CartesianImpedance {
    /// A controller of frame `frame` of `model`, with the model's effort limits.
    ///
    /// # Errors
    /// [`Error::InvalidIndex`] for an unknown frame.
    pub fn new(model: &Model, frame: FrameId, gains: CartesianImpedanceGains) -> Result<Self> {
        model.frame(frame)?;
        Ok(CartesianImpedance {
            gains,
            pending_spring: None,
            frame,
            gravity_compensation: true,
            guard: Guard::new(SafetyLimits::from_model(model)),
            jac: Jacobian::zeros(),
            tank: None,
            filter: None,
            frames: FrameSchedule::default(),
            posture: None,
            smoothing: SpringSmoothing::default(),
            task: None,
            selection: None,
            admittance: None,
        })
    }

    /// As [`new`](Self::new), but refuse a joint damping that is unstable at time step `dt`
    /// for the configuration `q` (see [`check_joint_damping`](Self::check_joint_damping)).
    ///
    /// # Errors
    /// [`Error::UnstableGains`], plus those of [`new`](Self::new).
    pub fn new_checked(
        model: &Model,
        data: &mut Data,
        frame: FrameId,
        gains: CartesianImpedanceGains,
        q: &[f64],
        dt: f64,
    ) -> Result<Self> {
        let c = Self::new(model, frame, gains)?;
        c.check_joint_damping(model, data, q, dt)?;
        Ok(c)
    }

    /// Guard stiffness changes with an energy tank.
    #[must_use]
    pub fn with_tank(mut self, tank: EnergyTank) -> Self {
        self.tank = Some(tank);
        self
    }

    /// Low-pass the pose set-point (rate-independent first-order filter).
    #[must_use]
    pub fn with_setpoint_filter(mut self, filter: PoseFilter) -> Self {
        self.filter = Some(filter);
        self
    }

    /// Turn gravity compensation on or off (on by default).
    #[must_use]
    pub fn with_gravity_compensation(mut self, on: bool) -> Self {
        self.gravity_compensation = on;
        self
    }

    /// Express the stiffness in `frame`'s axes from the start (default: the tip's).
    #[must_use]
    pub fn with_stiffness_frame(mut self, frame: StiffnessFrame) -> Self {
        self.frames = FrameSchedule {
            frame,
            change: None,
        };
        self
    }

    /// Change the axes the stiffness is expressed in, blending the old spring into the new
    /// one linearly over `duration` \[s\] (0: at the next step, which may step the torque)
    /// and, with a tank, paying for the energy the change adds (the blend waits while the tank
    /// is low). A request during a change starts when that change ends.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a negative or non-finite duration.
    pub fn set_stiffness_frame(&mut self, frame: StiffnessFrame, duration: f64) -> Result<()> {
        if !(duration.is_finite() && duration >= 0.0) {
            return Err(Error::InvalidParameter {
                what: "duration",
                reason: "must be finite and ≥ 0 [s]",
            });
        }
        self.frames.request(frame, duration);
        Ok(())
    }

    /// The axes the stiffness is expressed in (the target of a change in progress).
    #[must_use]
    pub fn stiffness_frame(&self) -> StiffnessFrame {
        self.frames.frame
    }

    /// The controlled frame.
    #[must_use]
    pub fn frame(&self) -> FrameId {
        self.frame
    }

    /// Current gains.
    #[must_use]
    pub fn gains(&self) -> &CartesianImpedanceGains {
        &self.gains
    }

    /// The spring it is moving to: a requested one not yet in, else the current one.
    #[must_use]
    pub fn target_spring(&self) -> &SpatialSpring {
        self.pending_spring.as_ref().unwrap_or(&self.gains.spring)
    }

    /// Whether it adds `g(q)`.
    #[must_use]
    pub fn gravity_compensation(&self) -> bool {
        self.gravity_compensation
    }

    /// Its energy tank, if any.
    #[must_use]
    pub fn tank(&self) -> Option<&EnergyTank> {
        self.tank.as_ref()
    }

    /// Its set-point filter, if any.
    #[must_use]
    pub fn setpoint_filter(&self) -> Option<&PoseFilter> {
        self.filter.as_ref()
    }

    /// Request a new spring; it takes effect at the next update (paid by the tank if any).
    pub fn set_spring(&mut self, spring: SpatialSpring) {
        self.pending_spring = Some(spring);
    }

    /// Replace the joint and Cartesian damping immediately (damping is passive); with a kept
    /// damping ratio ([`with_stiffness_smoothing`](Self::with_stiffness_smoothing)) the ratio
    /// is this damping's at the present spring.
    ///
    /// # Errors
    /// The rules of [`CartesianImpedanceGains::new`] and
    /// [`with_cartesian_damping`](CartesianImpedanceGains::with_cartesian_damping) (the law is
    /// unchanged on error).
    pub fn set_damping(
        &mut self,
        joint_damping: JointVector,
        cartesian_damping: Matrix6,
    ) -> Result<()> {
        crate::valid::check_gains("joint_damping", joint_damping.iter())?;
        crate::valid::check_psd6("cartesian_damping", &cartesian_damping)?;
        self.gains.joint_damping = joint_damping;
        self.gains.cartesian_damping = cartesian_damping;
        if let Some(reference) = &mut self.smoothing.damping_reference {
            // A kept damping ratio is kept from this damping at the present spring on.
            *reference = (cartesian_damping, self.gains.spring.stiffness().diagonal());
        }
        Ok(())
    }

    /// Clip `X_DT` to the error bounds (position by norm, rotation by angle).
    fn clip(&self, x: Relative, clipped: &mut bool) -> Relative {
        if !(self.guard.limits().max_position_error().is_finite()
            || self.guard.limits().max_orientation_error().is_finite())
        {
            return x;
        }
        let mut p = x.p;
        let mut w = log_so3(&x.r);
        let (pn, wn) = (p.norm(), w.norm());
        let mut changed = false;
        if pn > self.guard.limits().max_position_error() {
            p *= self.guard.limits().max_position_error() / pn;
            changed = true;
        }
        if wn > self.guard.limits().max_orientation_error() {
            w *= self.guard.limits().max_orientation_error() / wn;
            changed = true;
        }
        if !changed {
            return x;
        }
        *clipped = true;
        Relative { r: exp_so3(&w), p }
    }

    /// The law itself, on screened inputs, with the frame's world-aligned Jacobian at `state.q`
    /// given if the caller (an outer law that needed it first) has already computed it.
    #[inline]
    pub(crate) fn law_with(
        &mut self,
        step: Step<'_, '_, PoseReference>,
        given: Option<&Jacobian>,
        out: &mut CartesianOutput,
    ) -> Result<()> {
        let (model, data, state, reference, dt) = step.parts();
        let nv = model.nv();
        let x_wd = match &mut self.filter {
            Some(f) => f.update(&reference.pose, dt)?,
            None => reference.pose,
        };
        out.torque.clear(nv);
        let torque = &mut out.torque;
        let frame = model.frame(self.frame)?;
        ensure_kinematics(model, data, state.q)?;
        let tip = frame_pose(data, frame);
        // A wrist admittance displaces the (filtered) reference and gives the contact wrench
        // every later reader of the state sees (the force axes, the supervision).
        let compliant;
        let (state, reference, x_wd) = match &mut self.admittance {
            Some(a) => {
                let filtered = PoseReference::new(x_wd, reference.twist, reference.acceleration);
                let observer = self
                    .guard
                    .supervision()
                    .and_then(super::Supervision::external_wrench);
                compliant = a.step(model, data, (self.frame, observer), state, &filtered, dt)?;
                (&compliant.0, &compliant.1, compliant.1.pose)
            }
            None => (state, reference, x_wd),
        };
        let r_wd = rotation_matrix(&x_wd);
        let p_wd = x_wd.translation.vector;
        let r_dw = r_wd.transpose();
        let mut clipped = false;
        let x_dt = self.clip(
            Relative {
                r: mul3(&r_dw, &tip.r),
                p: mul3v(&r_dw, &(tip.p - p_wd)),
            },
            &mut clipped,
        );
        torque.flags.error_clipped = clipped;
        let spring_limited = self.blend_spring(&x_dt, &r_wd, dt)?;
        let frame_step = self.frames.step(
            &self.gains.spring,
            &r_wd,
            &x_dt.r,
            &x_dt.p,
            self.tank.as_mut(),
            dt,
        );
        torque.flags.tank_limited = spring_limited || frame_step.tank_limited;
        let spring = frame_step.spring.as_ref().unwrap_or(&self.gains.spring);
        if given.is_none() {
            crate::algo::world_jacobian(model, data, state.q, self.frame, &mut self.jac)?;
        }
        let jac = given.unwrap_or(&self.jac);
        let d_n = &self.gains.joint_damping;
        let (w_tip, spring_energy) = spring.wrench_energy_rp(&x_dt.r, &x_dt.p);
        let mut w_world = Wrench {
            force: mul3v(&tip.r, &w_tip.force),
            torque: mul3v(&tip.r, &w_tip.torque),
        };
        let mut w6 = w_world.to_vector6();
        let mut dissipated = 0.0;
        for c in 0..nv {
            let col = jac.fixed_view::<6, 1>(0, c);
            torque.stiffness[c] = col.dot(&w6);
            torque.damping[c] = -d_n[c] * state.qd[c];
            dissipated += d_n[c] * state.qd[c] * state.qd[c];
        }
        let mut f_damp = Vector6::zeros();
        if self.gains.cartesian_damping.iter().any(|x| *x != 0.0) {
            // Cartesian damping on the relative twist at the tip point.
            let mut v_tip = Vector6::zeros();
            for c in 0..nv {
                v_tip += jac.column(c) * state.qd[c];
            }
            let v_d = reference.twist.linear + reference.twist.angular.cross(&(tip.p - p_wd));
            let w_d = reference.twist.angular;
            let dv = v_tip - Vector6::new(v_d.x, v_d.y, v_d.z, w_d.x, w_d.y, w_d.z);
            f_damp = -(self.gains.cartesian_damping * dv);
            dissipated += dv.dot(&(self.gains.cartesian_damping * dv));
            for c in 0..nv {
                torque.damping[c] += jac.column(c).dot(&f_damp);
            }
            w_world.force += Vector3::new(f_damp[0], f_damp[1], f_damp[2]);
            w_world.torque += Vector3::new(f_damp[3], f_damp[4], f_damp[5]);
        }
        if let Some(s) = &mut self.selection {
            let observer = self
                .guard
                .supervision()
                .and_then(super::Supervision::external_wrench);
            let at = selection::At {
                r_wd: &r_wd,
                jac,
                state,
                twist: &reference.twist,
                r_dt: &(tip.p - p_wd),
                gains: &self.gains,
                dt,
                observer,
            };
            let wrenches = (&mut w6, &mut f_damp);
            w_world = s.apply(&at, wrenches, &mut dissipated, torque)?;
        }
        if let Some(task) = &self.task {
            let r = tip.p - p_wd;
            let (v, a) = task_dynamics::tip_motion(&reference.twist, &reference.acceleration, &r);
            let wrenches = (&w6, &f_damp);
            task.add(
                model,
                data,
                state,
                self.frame,
                jac,
                (&v, &a),
                wrenches,
                d_n,
                torque,
            )?;
        }
        if let Some(p) = &self.posture {
            p.law
                .add_projected(model, data, state, &p.reference, torque)?;
        }
        if self.gravity_compensation {
            let g = gravity(model, data, state.q)?;
            torque.gravity.as_mut_slice()[..nv].copy_from_slice(g);
        }
        let tank = match &mut self.tank {
            Some(t) => {
                // The spring and dampers are passive: only book the dissipation.
                let mut none = [0.0];
                Some(t.regulate(&[0.0], &mut none, dissipated, dt)?)
            }
            None => None,
        };
        let fallback = Fallback::per_joint(d_n, self.gravity_compensation);
        let e_p = p_wd - tip.p;
        self.guard.note_distance(|| e_p.norm());
        self.guard.finish(model, data, state, fallback, torque, dt);
        if let Some(s) = &mut self.selection {
            s.note_saturated(torque.flags.saturated);
        }
        let e_o = log_so3(&mul3(&r_wd, &tip.r.transpose()));
        out.wrench_tip = w_tip;
        out.wrench_world = w_world;
        out.pose_error = Vector6::new(e_p.x, e_p.y, e_p.z, e_o.x, e_o.y, e_o.z);
        out.spring_energy = spring_energy;
        out.tip_pose = tip.to_isometry();
        out.tank = tank;
        Ok(())
    }

    /// Check that the joint damping `D_n` is stable at time step `dt` for configuration `q`:
    /// explicit damping is unstable once `λ_max(M⁻¹ D_n) dt > 2` (on the Gen3 wrist, with
    /// `λ_min(M) ≈ 2.3e-4 kg·m²`, that is `D > 0.47 N·m·s/rad` at 1 kHz). Returns the margin
    /// `2 − λ_max dt`.
    ///
    /// # Errors
    /// [`Error::UnstableGains`] if the margin is negative; model errors.
    pub fn check_joint_damping(
        &self,
        model: &Model,
        data: &mut Data,
        q: &[f64],
        dt: f64,
    ) -> Result<f64> {
        super::gains::check_joint_damping(model, data, q, &self.gains.joint_damping, dt)
    }
}

impl Guarded for CartesianImpedance {
    type Reference = PoseReference;
    type Output = CartesianOutput;

    fn guard(&mut self) -> (&mut Guard, Fallback<'_>) {
        (
            &mut self.guard,
            Fallback::per_joint(&self.gains.joint_damping, self.gravity_compensation),
        )
    }

    fn guard_ref(&self) -> &Guard {
        &self.guard
    }

    fn rejected(&self, torque: TorqueParts) -> CartesianOutput {
        CartesianOutput {
            torque,
            wrench_tip: Wrench::default(),
            wrench_world: Wrench::default(),
            pose_error: Vector6::zeros(),
            spring_energy: 0.0,
            tip_pose: Isometry3::identity(),
            tank: self.tank.map(|t| TankReport {
                energy: t.energy(),
                scale: 1.0,
                ..Default::default()
            }),
        }
    }

    fn law(&mut self, step: Step<'_, '_, PoseReference>, out: &mut CartesianOutput) -> Result<()> {
        self.law_with(step, None, out)
    }

    /// Forget filter, tank and rate-limit history; a stiffness-frame change in progress is
    /// completed.
    fn reset_law(&mut self) {
        self.guard.reset();
        self.frames.change = None;
        if let Some(f) = &mut self.filter {
            f.reset();
        }
        if let Some(t) = &mut self.tank {
            t.reset();
        }
        if let Some(s) = &mut self.selection {
            s.reset();
        }
        if let Some(a) = &mut self.admittance {
            a.reset();
        }
    }
}

guarded_law!(
    CartesianImpedance,
    PoseReference,
    CartesianOutput,
    "cartesian_impedance"
);
