//! Paper S1: Hogan impedance with a desired force, realised by inverse dynamics.
//!
//! `ẍ_r = ẍ_d + M_d⁻¹ (f_d − f_e + B_d (ẋ_d − ẋ) + K_d (x_d − x))` (eqs. 1–2), then
//! `τ = M(q) J#(ẍ_r − J̇ q̇) + C(q, q̇) q̇ + g(q) + Jᵀ f_e`. The orientation error is the
//! rotation vector `log(R_d Rᵀ)` (never Euler angles); `f_e` is the measured wrench the tip
//! exerts on the environment, `f_d` the one it should exert.
//!
//! With a perfect model the task closes to `M_d ë + B_d ė + K_d e = f_d − f_e`, `e = x − x_d`
//! (tested on a double integrator). S1 prints `+f_e` on the right of eq. (1) but `−f_e` in
//! eq. (2); the two agree only if (1)'s right-hand side is read as the force acting on the
//! robot, `−f_e` (plus `f_d`): the law above is eq. (2), and at steady state
//! `x = x_d + K_d⁻¹ (f_d − f_e)` — zero error when the measured force equals the desired one.

use super::dls::damped_pseudo_inverse;
use super::gains::{check_gains, GainReport};
use super::guard::{Fallback, Guard};
use super::law::{
    check_pose_and, guarded_law, pose_is_finite, twists_are_finite, Guarded, Screen, Step,
};
use super::safety::SafetyLimits;
use super::tank::{EnergyTank, TankReport};
use super::trajectory::TrajectoryPoint;
use super::TorqueParts;
use crate::algo::crba_into_data;
#[cfg(doc)]
use crate::error::Error;
use crate::error::Result;
use crate::model::{FrameId, Model};
use crate::spatial::{log_so3, rotation_matrix, Twist, Wrench};
use crate::{
    coriolis, frame_jacobian_dot_times_v, frame_placement, gravity, Jacobian, JointVector,
    ReferenceFrame, Vector6,
};
use nalgebra::Isometry3;

/// Diagonal desired impedance `M_d`, `B_d`, `K_d` (linear first) [kg, kg·m²; N·s/m,
/// N·m·s/rad; N/m, N·m/rad].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoganGains {
    /// Desired inertia `M_d` (> 0).
    pub mass: Vector6,
    /// Desired damping `B_d` (≥ 0).
    pub damping: Vector6,
    /// Desired stiffness `K_d` (≥ 0).
    pub stiffness: Vector6,
}

impl HoganGains {
    /// Diagonal gains.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless `M_d > 0`, `B_d ≥ 0`, `K_d ≥ 0`, all finite.
    pub fn new(mass: Vector6, damping: Vector6, stiffness: Vector6) -> Result<Self> {
        crate::valid::check_divisors("Hogan gains: M_d", mass.iter())?;
        crate::valid::check_gains(
            "Hogan gains: B_d, K_d",
            damping.iter().chain(stiffness.iter()),
        )?;
        Ok(HoganGains {
            mass,
            damping,
            stiffness,
        })
    }

    /// Damping ratio `ζ` on every axis: `B_d = 2 ζ √(M_d K_d)`.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn with_damping_ratio(mass: Vector6, stiffness: Vector6, zeta: f64) -> Result<Self> {
        let damping =
            Vector6::from_fn(|i, _| 2.0 * zeta * crate::math::sqrt(mass[i] * stiffness[i]));
        Self::new(mass, damping, stiffness)
    }

    /// Stability and passivity of the sampled impedance at `dt` (see [`check_gains`]).
    ///
    /// # Errors
    /// Bad `dt`.
    pub fn check(&self, dt: f64) -> Result<GainReport> {
        check_gains(
            self.mass.as_slice(),
            self.damping.as_slice(),
            self.stiffness.as_slice(),
            dt,
        )
    }
}

/// Reference of [`HoganImpedance`]: desired pose, twist, acceleration and force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoganReference {
    /// `x_d` as a pose `X_WD`.
    pub pose: Isometry3<f64>,
    /// `ẋ_d` (world axes) [m/s, rad/s].
    pub twist: Twist,
    /// `ẍ_d` (world axes) [m/s², rad/s²].
    pub acceleration: Twist,
    /// `f_d`: the wrench the tip should exert on the environment (world axes) [N, N·m].
    pub force: Wrench,
}

impl From<TrajectoryPoint> for HoganReference {
    fn from(p: TrajectoryPoint) -> Self {
        HoganReference {
            pose: p.pose,
            twist: p.twist,
            acceleration: p.acceleration,
            force: Wrench::default(),
        }
    }
}

impl HoganReference {
    /// The same reference with a desired force.
    #[must_use]
    pub fn with_force(mut self, force: Wrench) -> Self {
        self.force = force;
        self
    }
}

/// Everything one step of [`HoganImpedance`] computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoganOutput {
    /// Torque and its parts (stiffness: `M J# M_d⁻¹ K_d e`; damping: `M J# M_d⁻¹ B_d ė`;
    /// feed-forward: the rest except gravity).
    pub torque: TorqueParts,
    /// `ẍ_r` [m/s², rad/s²].
    pub task_acceleration: Vector6,
    /// `x_d − x` (position; rotation vector), after clipping.
    pub pose_error: Vector6,
    /// `ẋ_d − ẋ`.
    pub velocity_error: Vector6,
    /// Damping λ of the pseudo-inverse (0 away from singularities).
    pub damping: f64,
    /// Smallest singular value of J.
    pub min_singular_value: f64,
    /// The tip pose.
    pub tip_pose: Isometry3<f64>,
    /// Energy-tank report, if a tank guards the desired-force term.
    pub tank: Option<TankReport>,
}

/// `ẍ_r = ẍ_d + M_d⁻¹ (f_d − f_e + B_d ė + K_d e)` (S1 eq. 2 with the desired force).
#[must_use]
pub fn reference_acceleration(
    gains: &HoganGains,
    e: &Vector6,
    e_dot: &Vector6,
    xdd_d: &Vector6,
    f_d: &Vector6,
    f_e: &Vector6,
) -> Vector6 {
    Vector6::from_fn(|i, _| {
        xdd_d[i]
            + (f_d[i] - f_e[i] + gains.damping[i] * e_dot[i] + gains.stiffness[i] * e[i])
                / gains.mass[i]
    })
}

/// Paper S1's impedance controller.
#[derive(Debug, Clone)]
pub struct HoganImpedance {
    gains: HoganGains,
    frame: FrameId,
    guard: Guard,
    jac: Jacobian,
    threshold: f64,
    max_damping: f64,
    nullspace_damping: f64,
    tank: Option<EnergyTank>,
    pending_stiffness: Option<Vector6>,
    /// Time constant \[s\] of the first-order approach to a new stiffness (0: at once).
    stiffness_time_constant: f64,
    /// Per axis, the damping ratio kept when the stiffness changes (`None`: damping fixed).
    damping_ratio: Option<Vector6>,
}

impl HoganImpedance {
    /// Controller of `frame`; damped pseudo-inverse with threshold 0.02 and maximal damping
    /// 0.05 (singular values of J, in m/rad); null-space joint damping 1 N·m·s/rad.
    ///
    /// # Errors
    /// [`Error::InvalidIndex`] for an unknown frame.
    pub fn new(model: &Model, frame: FrameId, gains: HoganGains) -> Result<Self> {
        model.frame(frame)?;
        Ok(HoganImpedance {
            gains,
            frame,
            guard: Guard::new(SafetyLimits::from_model(model)),
            jac: Jacobian::zeros(),
            threshold: 0.02,
            max_damping: 0.05,
            nullspace_damping: 1.0,
            tank: None,
            pending_stiffness: None,
            stiffness_time_constant: 0.0,
            damping_ratio: None,
        })
    }

    /// Approach a stiffness set at run time through a first-order filter of time constant
    /// `time_constant` \[s\] (`K ← K + (K_d − K)·(1 − e^(−dt/τ))` each step, the tank paying
    /// each increment), so the torque has no step: per step it changes by at most
    /// `|ΔK|·|e|·dt/τ` from the stiffness. With `keep_damping_ratio`, the damping follows the
    /// stiffness, `B = 2 ζ √(M K)` with each axis' ratio `ζ` at this call.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a negative or non-finite time constant.
    pub fn with_stiffness_smoothing(
        mut self,
        time_constant: f64,
        keep_damping_ratio: bool,
    ) -> Result<Self> {
        crate::valid::check_gains("stiffness_time_constant", [time_constant].iter())?;
        self.stiffness_time_constant = time_constant;
        let g = &self.gains;
        self.damping_ratio = keep_damping_ratio.then(|| {
            Vector6::from_fn(|i, _| {
                let critical = 2.0 * crate::math::sqrt(g.mass[i] * g.stiffness[i]);
                if critical > 0.0 {
                    g.damping[i] / critical
                } else {
                    0.0
                }
            })
        });
        Ok(self)
    }

    /// The stiffness smoothing: its time constant \[s\] and whether the damping ratio is kept.
    #[must_use]
    pub fn stiffness_smoothing(&self) -> (f64, bool) {
        (self.stiffness_time_constant, self.damping_ratio.is_some())
    }

    /// As [`new`](Self::new), but refuse gains whose sampled impedance is unstable at `dt`
    /// (see [`HoganGains::check`]).
    ///
    /// # Errors
    /// [`Error::UnstableGains`], plus those of [`new`](Self::new).
    pub fn new_checked(model: &Model, frame: FrameId, gains: HoganGains, dt: f64) -> Result<Self> {
        gains.check(dt)?.require_stable("Hogan impedance")?;
        Self::new(model, frame, gains)
    }

    /// Pseudo-inverse damping: threshold on σ_min and maximal λ; null-space damping of
    /// redundant joints [N·m·s/rad].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for negative values.
    pub fn with_inverse_damping(
        mut self,
        threshold: f64,
        max_damping: f64,
        nullspace_damping: f64,
    ) -> Result<Self> {
        crate::valid::check_gains(
            "inverse damping (threshold, max_damping, nullspace_damping)",
            [threshold, max_damping, nullspace_damping].iter(),
        )?;
        self.threshold = threshold;
        self.max_damping = max_damping;
        self.nullspace_damping = nullspace_damping;
        Ok(self)
    }

    /// Guard the desired-force feed-forward with an energy tank.
    #[must_use]
    pub fn with_tank(mut self, tank: EnergyTank) -> Self {
        self.tank = Some(tank);
        self
    }

    /// The controlled frame.
    #[must_use]
    pub fn frame(&self) -> FrameId {
        self.frame
    }

    /// Gains.
    #[must_use]
    pub fn gains(&self) -> &HoganGains {
        &self.gains
    }

    /// The stiffness it is moving to: a requested one not yet in, else the current one.
    #[must_use]
    pub fn target_stiffness(&self) -> Vector6 {
        self.pending_stiffness.unwrap_or(self.gains.stiffness)
    }

    /// The pseudo-inverse damping `(threshold, max_damping, nullspace_damping)` (see
    /// [`with_inverse_damping`](Self::with_inverse_damping)).
    #[must_use]
    pub fn inverse_damping(&self) -> (f64, f64, f64) {
        (self.threshold, self.max_damping, self.nullspace_damping)
    }

    /// Its energy tank, if any.
    #[must_use]
    pub fn tank(&self) -> Option<&EnergyTank> {
        self.tank.as_ref()
    }

    /// Request a new stiffness `K_d` (≥ 0, finite); it takes effect at the next update. With
    /// a tank, the energy an increase adds to the spring (`½ Σ ΔK_i e_i²` at that step's
    /// error) is paid from the tank, and the change is spread over several steps when the
    /// tank runs low (as [`CartesianImpedance::set_spring`](super::CartesianImpedance)).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] as [`HoganGains::new`].
    pub fn set_stiffness(&mut self, stiffness: Vector6) -> Result<()> {
        HoganGains::new(self.gains.mass, self.gains.damping, stiffness)?;
        self.pending_stiffness = Some(stiffness);
        Ok(())
    }

    /// Bring a pending stiffness in (through the smoothing filter, if any), as far as the
    /// tank allows; `true` if held back.
    fn blend_stiffness(&mut self, e: &Vector6, dt: f64) -> bool {
        let Some(target) = self.pending_stiffness else {
            return false;
        };
        let old = self.gains.stiffness;
        let tau = self.stiffness_time_constant;
        let new = if tau > 0.0 {
            let step = old + (target - old) * (1.0 - crate::math::exp(-dt / tau));
            // Within a part in 10⁹ of the target, take it (so the change ends).
            let close = (target - step).amax() <= 1e-9 * (1.0 + target.amax());
            if close {
                target
            } else {
                step
            }
        } else {
            target
        };
        let dv: f64 = (0..6).map(|i| 0.5 * (new[i] - old[i]) * e[i] * e[i]).sum();
        let beta = match &mut self.tank {
            Some(tank) if dv > 0.0 => tank.withdraw(dv) / dv,
            _ => 1.0,
        };
        if let (Some(tank), true) = (&mut self.tank, dv < 0.0) {
            tank.deposit(-dv);
        }
        let held = if beta >= 1.0 {
            self.gains.stiffness = new;
            if new == target {
                self.pending_stiffness = None;
            }
            false
        } else {
            self.gains.stiffness = old + (new - old) * beta;
            true
        };
        if let Some(z) = self.damping_ratio {
            let g = &mut self.gains;
            g.damping =
                Vector6::from_fn(|i, _| 2.0 * z[i] * crate::math::sqrt(g.mass[i] * g.stiffness[i]));
        }
        held
    }
}

impl Screen for HoganReference {
    fn is_finite(&self) -> bool {
        pose_is_finite(&self.pose)
            && twists_are_finite(&[&self.twist, &self.acceleration])
            && self.force.to_vector6().iter().all(|x| x.is_finite())
    }

    fn check_shape(&self) -> Result<()> {
        check_pose_and(
            &self.pose,
            &[
                self.twist.to_vector6(),
                self.acceleration.to_vector6(),
                self.force.to_vector6(),
            ],
        )
    }
}

impl Guarded for HoganImpedance {
    type Reference = HoganReference;
    type Output = HoganOutput;

    fn guard(&mut self) -> (&mut Guard, Fallback<'_>) {
        (
            &mut self.guard,
            Fallback::uniform(self.nullspace_damping, true),
        )
    }

    fn guard_ref(&self) -> &Guard {
        &self.guard
    }

    fn rejected(&self, torque: TorqueParts) -> HoganOutput {
        HoganOutput {
            torque,
            task_acceleration: Vector6::zeros(),
            pose_error: Vector6::zeros(),
            velocity_error: Vector6::zeros(),
            damping: 0.0,
            min_singular_value: 0.0,
            tip_pose: Isometry3::identity(),
            tank: None,
        }
    }

    /// The law on screened inputs.
    #[inline]
    fn law(&mut self, step: Step<'_, '_, HoganReference>, out: &mut HoganOutput) -> Result<()> {
        let (model, data, state, reference, dt) = step.parts();
        let nv = model.nv();
        out.torque.clear(nv);
        let torque = &mut out.torque;
        let x = frame_placement(model, data, state.q, self.frame)?;
        crate::algo::world_jacobian(model, data, state.q, self.frame, &mut self.jac)?;
        let jdqd = frame_jacobian_dot_times_v(
            model,
            data,
            state.q,
            state.qd,
            self.frame,
            ReferenceFrame::WorldAligned,
        )?;
        let e_p = reference.pose.translation.vector - x.translation.vector;
        let e_o = log_so3(&(rotation_matrix(&reference.pose) * rotation_matrix(&x).transpose()));
        let mut e = Vector6::new(e_p.x, e_p.y, e_p.z, e_o.x, e_o.y, e_o.z);
        torque.flags.error_clipped = self.guard.clip_error(&mut e);
        self.guard.note_distance(|| e_p.norm());
        let stiffness_limited = self.blend_stiffness(&e, dt);
        let mut v = Vector6::zeros();
        for c in 0..nv {
            v += self.jac.column(c) * state.qd[c];
        }
        let e_dot = reference.twist.to_vector6() - v;
        let f_e = state.wrench.to_vector6();
        let mut f_d = reference.force.to_vector6();
        // Split ẍ_r into its stiffness, damping and feed-forward parts (all pass through M J#).
        let inv = damped_pseudo_inverse(&self.jac, nv, self.threshold, self.max_damping)?;
        let m_inv = |x: &Vector6| Vector6::from_fn(|i, _| x[i] / self.gains.mass[i]);
        let a_k = m_inv(&self.gains.stiffness.component_mul(&e));
        let a_b = m_inv(&self.gains.damping.component_mul(&e_dot));
        let ff_task = reference.acceleration.to_vector6() - jdqd - m_inv(&f_e);
        crba_into_data(model, data, state.q)?;
        let mass = &data.mass;
        // `out ← M x` and `out ← M J# a` on the first `nv` entries, through one scratch vector
        // (no capacity-sized temporaries per call).
        let times_mass = |x: &JointVector, y: &mut JointVector| {
            for r in 0..nv {
                y[r] = (0..nv).map(|c| mass[(r, c)] * x[c]).sum();
            }
        };
        let mut scratch = JointVector::zeros();
        let mut joint = |a: &Vector6, y: &mut JointVector| {
            inv.apply_into(a, scratch.as_mut_slice());
            times_mass(&scratch, y);
        };
        let mut tau_fd = JointVector::zeros();
        joint(&m_inv(&f_d), &mut tau_fd);
        let tank = match &mut self.tank {
            Some(t) => {
                let dissipated: f64 = (0..6)
                    .map(|i| self.gains.damping[i] * e_dot[i] * e_dot[i])
                    .sum();
                let r = t.regulate(state.qd, &mut tau_fd.as_mut_slice()[..nv], dissipated, dt)?;
                torque.flags.tank_limited = stiffness_limited || r.scale < 1.0;
                f_d *= r.scale;
                Some(r)
            }
            None => {
                torque.flags.tank_limited = stiffness_limited;
                None
            }
        };
        joint(&a_k, &mut torque.stiffness);
        joint(&a_b, &mut torque.damping);
        joint(&ff_task, &mut torque.feedforward);
        // Null-space damping of redundant joints: (I − J#J)(−k q̇), through M.
        if nv > 6 || inv.damping > 0.0 {
            let mut back = JointVector::zeros();
            inv.apply_into(&v, back.as_mut_slice());
            for i in 0..nv {
                back[i] = -self.nullspace_damping * (state.qd[i] - back[i]);
            }
            let mut m_qdd_null = JointVector::zeros();
            times_mass(&back, &mut m_qdd_null);
            for i in 0..nv {
                torque.feedforward[i] += m_qdd_null[i];
            }
        }
        let c_qd = coriolis(model, data, state.q, state.qd)?;
        for i in 0..nv {
            let jt_fe: f64 = self.jac.column(i).dot(&f_e);
            torque.feedforward[i] = torque.feedforward[i] + tau_fd[i] + c_qd[i] + jt_fe;
        }
        let g = gravity(model, data, state.q)?;
        torque.gravity.as_mut_slice()[..nv].copy_from_slice(g);
        let xdd_r = reference_acceleration(
            &self.gains,
            &e,
            &e_dot,
            &reference.acceleration.to_vector6(),
            &f_d,
            &f_e,
        );
        let fallback = Fallback::uniform(self.nullspace_damping, true);
        self.guard.finish(model, data, state, fallback, torque, dt);
        out.task_acceleration = xdd_r;
        out.pose_error = e;
        out.velocity_error = e_dot;
        out.damping = inv.damping;
        out.min_singular_value = inv.min_singular_value;
        out.tip_pose = x;
        out.tank = tank;
        Ok(())
    }

    /// Forget rate-limit history and refill the tank.
    fn reset_law(&mut self) {
        self.guard.reset();
        if let Some(t) = &mut self.tank {
            t.reset();
        }
    }
}

guarded_law!(
    HoganImpedance,
    HoganReference,
    HoganOutput,
    "hogan_impedance"
);
