//! Selected axes: each of the six axes of a chosen frame is compliant (S0's impedance),
//! force-controlled (closed-loop force tracking with an integral term and anti-windup) or
//! free — hybrid force/motion control over S0's spring and dampers.
//!
//! In the selection frame F (as the stiffness frames: the desired frame D, the base, or a user
//! frame fixed in the base), with the tip's wrench `W` on the environment, the measured wrench
//! `W_m` (the law's `wrench` input) and per axis `i`:
//!
//! * impedance: the spring and the Cartesian damping act as without a selection;
//! * force: the spring's component is replaced by `F_i = F_d,i + k_p,i e_i + I_i`,
//!   `e_i = F_d,i − W_m,i`, `İ_i = k_i,i e_i` with `|I_i| ≤ I_max,i`; the Cartesian damping acts
//!   on the tip's own velocity along the axis (the reference's twist there is ignored);
//! * free: neither spring, damping nor force: the axis moves as pushed (the joint damping and
//!   any null-space posture still act in joint space).
//!
//! Anti-windup: the integral is clamped to `±I_max`, is not advanced in a step after one
//! whose torque the safety layer saturated (conditional integration), and, with a contact
//! threshold `F_c`, only while the measured force `W_m,i` reaches `F_c` on the setpoint's side
//! — so a force axis that cannot reach its setpoint (approaching through free space, or held
//! at the effort limits) does not wind up and slam or overshoot once it can. The force loop adds energy (it is not passive): an
//! energy tank books only the spring's and dampers' dissipation.
//!
//! With task dynamics ([`TaskDynamics`](super::TaskDynamics)) the selection applies to the
//! spring and dampers the mode maps through the task inertia; the force command always acts
//! through `Jᵀ` alone (a force is what the tip exerts, whatever the apparent mass).

use crate::error::{Error, Result};
use crate::model::pose::rotate6;
use crate::spatial::Wrench;
use crate::Vector6;
use nalgebra::{Matrix3, Vector3};

use super::{CartesianImpedance, CartesianImpedanceGains};
use crate::control::{ForceSource, RobotState, StiffnessFrame, TorqueParts};
use crate::spatial::Twist;
use crate::Jacobian;

/// What one axis of a [`Selection`] does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AxisMode {
    /// S0's spring and Cartesian damping (the default).
    #[default]
    Impedance,
    /// Closed-loop force (or moment) tracking of the setpoint.
    Force,
    /// No spring, no Cartesian damping, no force.
    Free,
}

/// The gains of the force axes, linear first (only the force axes read them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceGains {
    /// Proportional gain `k_p` on the force error (dimensionless).
    pub proportional: Vector6,
    /// Integral gain `k_i` \[1/s\].
    pub integral: Vector6,
    /// The bound `I_max` of the integral term \[N, N·m\].
    pub integral_limit: Vector6,
    /// The contact threshold `F_c` \[N, N·m\]: the integral advances only while the measured
    /// force along the axis is at least this large (towards the setpoint's side); 0: always.
    pub contact_threshold: Vector6,
}

/// Six axes of a frame, each compliant, force-controlled or free, with the force setpoints,
/// gains and the integral's state (see the module's documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Selection {
    frame: StiffnessFrame,
    modes: [AxisMode; 6],
    setpoint: Vector6,
    gains: ForceGains,
    integral: Vector6,
    hold: bool,
    source: ForceSource,
}

/// What [`Selection::apply`] reads of S0's step.
pub(super) struct At<'a, 's> {
    /// `R_WD`.
    pub r_wd: &'a Matrix3<f64>,
    /// The tip's world-aligned Jacobian.
    pub jac: &'a Jacobian,
    /// The screened state (its `wrench` the measured one).
    pub state: &'a RobotState<'s>,
    /// The reference's twist `V_WD` (at D's origin).
    pub twist: &'a Twist,
    /// `p_T − p_D` (world).
    pub r_dt: &'a Vector3<f64>,
    /// S0's gains (Cartesian and joint damping).
    pub gains: &'a CartesianImpedanceGains,
    /// The step \[s\].
    pub dt: f64,
    /// The supervision's observer estimate (what the tip exerts), if it has an observer.
    pub observer: Option<Wrench>,
}

impl Selection {
    /// Axes `modes` (linear first) of `frame`, force setpoints `setpoint` \[N, N·m\] (what the
    /// tip exerts on the environment, in `frame`'s axes; only force axes read them).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for negative or non-finite gains or limits, or a setpoint
    /// beyond [`MAX_REFERENCE`](crate::valid::MAX_REFERENCE) or not finite.
    pub fn new(
        frame: StiffnessFrame,
        modes: [AxisMode; 6],
        setpoint: Vector6,
        gains: ForceGains,
    ) -> Result<Self> {
        crate::valid::check_gains("force_proportional", gains.proportional.iter())?;
        crate::valid::check_gains("force_integral", gains.integral.iter())?;
        crate::valid::check_gains("force_integral_limit", gains.integral_limit.iter())?;
        crate::valid::check_gains("force_contact_threshold", gains.contact_threshold.iter())?;
        let mut s = Selection {
            frame,
            modes,
            setpoint: Vector6::zeros(),
            gains,
            integral: Vector6::zeros(),
            hold: false,
            source: ForceSource::Sensor,
        };
        s.set_setpoint(setpoint)?;
        Ok(s)
    }

    /// The same selection reading its measured force from `source`: the law's `wrench` input
    /// (`Sensor`, the default) or the supervision's contact observer (`Observer`: its estimate
    /// of the step before, at its frame — for a robot without a wrist sensor; the law then
    /// needs a supervision with an observer of its own frame).
    #[must_use]
    pub fn with_source(mut self, source: ForceSource) -> Self {
        self.source = source;
        self
    }

    /// Where the force axes read the measured force.
    #[must_use]
    pub fn source(&self) -> ForceSource {
        self.source
    }

    /// Move the force setpoints \[N, N·m\] (no allocation; the integral is kept).
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::InvalidParameter`] (beyond `MAX_REFERENCE`).
    pub fn set_setpoint(&mut self, setpoint: Vector6) -> Result<()> {
        crate::error::check_finite("force_setpoint", setpoint.as_slice())?;
        crate::valid::check_magnitude("force_setpoint", setpoint.as_slice())?;
        self.setpoint = setpoint;
        Ok(())
    }

    /// The selection frame.
    #[must_use]
    pub fn frame(&self) -> StiffnessFrame {
        self.frame
    }

    /// The six axes' modes, linear first.
    #[must_use]
    pub fn modes(&self) -> &[AxisMode; 6] {
        &self.modes
    }

    /// The force setpoints \[N, N·m\].
    #[must_use]
    pub fn setpoint(&self) -> &Vector6 {
        &self.setpoint
    }

    /// The force gains.
    #[must_use]
    pub fn gains(&self) -> &ForceGains {
        &self.gains
    }

    /// The integral terms `I` now \[N, N·m\] (zero on the other axes).
    #[must_use]
    pub fn integral(&self) -> &Vector6 {
        &self.integral
    }

    /// Forget the integral and the anti-windup hold.
    pub fn reset(&mut self) {
        self.integral = Vector6::zeros();
        self.hold = false;
    }

    /// Take `next`'s frame, modes, setpoints and gains, keeping the integral of the axes that
    /// stay force axes (an axis that becomes one starts from zero).
    pub(super) fn take(&mut self, next: &Selection) {
        for i in 0..6 {
            let kept = self.modes[i] == AxisMode::Force && next.modes[i] == AxisMode::Force;
            if !kept || self.frame != next.frame {
                self.integral[i] = 0.0;
            }
            self.integral[i] =
                self.integral[i].clamp(-next.gains.integral_limit[i], next.gains.integral_limit[i]);
        }
        self.frame = next.frame;
        self.source = next.source;
        self.modes = next.modes;
        self.setpoint = next.setpoint;
        self.gains = next.gains;
    }

    /// `R_WF` for the desired orientation `r_wd`.
    fn rotation(&self, r_wd: &Matrix3<f64>) -> Matrix3<f64> {
        self.frame.axes(r_wd)
    }

    /// `w` (world axes) with its components on the axes whose mode fails `keep` zeroed in F.
    fn masked(&self, r_wf: &Matrix3<f64>, w: &Vector6, keep: impl Fn(AxisMode) -> bool) -> Vector6 {
        if self.modes.iter().all(|m| keep(*m)) {
            return *w;
        }
        let mut w_f = rotate6(&r_wf.transpose(), w);
        for (i, m) in self.modes.iter().enumerate() {
            if !keep(*m) {
                w_f[i] = 0.0;
            }
        }
        rotate6(r_wf, &w_f)
    }

    /// The spring's wrench `w` (world axes) on the impedance axes only.
    fn spring(&self, r_wf: &Matrix3<f64>, w: &Vector6) -> Vector6 {
        self.masked(r_wf, w, |m| m == AxisMode::Impedance)
    }

    /// The twist error the Cartesian damping acts on: `dv = V_T − V_D` (world axes) with the
    /// reference's part dropped on the force axes (`v_tip` there) and nothing on the free ones.
    fn damped_twist(&self, r_wf: &Matrix3<f64>, dv: &Vector6, v_tip: &Vector6) -> Vector6 {
        if self.modes.iter().all(|m| *m == AxisMode::Impedance) {
            return *dv;
        }
        let r_fw = r_wf.transpose();
        let mut dv_f = rotate6(&r_fw, dv);
        let v_f = rotate6(&r_fw, v_tip);
        for (i, m) in self.modes.iter().enumerate() {
            match m {
                AxisMode::Impedance => {}
                AxisMode::Force => dv_f[i] = v_f[i],
                AxisMode::Free => dv_f[i] = 0.0,
            }
        }
        rotate6(r_wf, &dv_f)
    }

    /// The damping wrench `f` (world axes) with nothing on the free axes.
    fn damping(&self, r_wf: &Matrix3<f64>, f: &Vector6) -> Vector6 {
        self.masked(r_wf, f, |m| m != AxisMode::Free)
    }

    /// One step of the force loop on the measured wrench `measured` (world axes): the force
    /// axes' command `F_d + k_p e + I` in world axes (zero elsewhere), advancing the integral
    /// by `dt` \[s\] unless the last torque was saturated.
    fn command(&mut self, r_wf: &Matrix3<f64>, measured: &Wrench, dt: f64) -> Result<Vector6> {
        let w_m = rotate6(&r_wf.transpose(), &measured.to_vector6());
        let mut f = Vector6::zeros();
        for i in 0..6 {
            if self.modes[i] != AxisMode::Force {
                continue;
            }
            let e = self.setpoint[i] - w_m[i];
            // In contact: the measured force reaches the threshold on the setpoint's side.
            let side = if self.setpoint[i] < 0.0 {
                -w_m[i]
            } else {
                w_m[i]
            };
            let threshold = self.gains.contact_threshold[i];
            if !self.hold && (threshold == 0.0 || side >= threshold) {
                let limit = self.gains.integral_limit[i];
                self.integral[i] =
                    (self.integral[i] + self.gains.integral[i] * e * dt).clamp(-limit, limit);
            }
            f[i] = self.setpoint[i] + self.gains.proportional[i] * e + self.integral[i];
        }
        if !crate::error::all_finite(f.as_slice()) {
            return Err(Error::NonFinite {
                what: "force command",
            });
        }
        Ok(rotate6(r_wf, &f))
    }

    /// Apply the selection to one step of S0 whose torque holds `Jᵀ W_K` and `Jᵀ W_D − D_n q̇`
    /// for the spring's and damping's wrenches `w6` and `f_damp` (world axes, at the tip):
    /// both become the selected ones, the torque's stiffness and damping parts too, the force
    /// axes' command joins the feed-forward part, `dissipated` books the selected damping.
    /// Returns the total Cartesian wrench.
    // Out of line: inlined, its code made S0's step too large for the inliner to keep
    // `log_so3` and `to_isometry` in it (+50 instructions per step with the feature off).
    #[inline(never)]
    pub(super) fn apply(
        &mut self,
        at: &At<'_, '_>,
        (w6, f_damp): (&mut Vector6, &mut Vector6),
        dissipated: &mut f64,
        torque: &mut TorqueParts,
    ) -> Result<Wrench> {
        let r_wf = self.rotation(at.r_wd);
        let nv = torque.nv;
        let (jac, qd) = (at.jac, at.state.qd);
        *w6 = self.spring(&r_wf, w6);
        let d_c = &at.gains.cartesian_damping;
        if d_c.iter().any(|x| *x != 0.0) {
            // The twist error as S0 has it (its dissipation booked already), then as selected.
            let mut v_tip = Vector6::zeros();
            for c in 0..nv {
                v_tip += jac.column(c) * qd[c];
            }
            let v_d = at.twist.linear + at.twist.angular.cross(at.r_dt);
            let w_d = at.twist.angular;
            let dv = v_tip - Vector6::new(v_d.x, v_d.y, v_d.z, w_d.x, w_d.y, w_d.z);
            *dissipated -= dv.dot(&(d_c * dv));
            let dv = self.damped_twist(&r_wf, &dv, &v_tip);
            *f_damp = self.damping(&r_wf, &-(d_c * dv));
            *dissipated += (-f_damp.dot(&dv)).max(0.0);
        }
        let measured = match self.source {
            ForceSource::Sensor => at.state.wrench,
            ForceSource::Observer => at.observer.ok_or(Error::InvalidParameter {
                what: "force_source",
                reason: "\"observer\" needs the supervision's contact observer",
            })?,
        };
        let f = self.command(&r_wf, &measured, at.dt)?;
        let d_n = &at.gains.joint_damping;
        for c in 0..nv {
            let col = jac.column(c);
            torque.stiffness[c] = col.dot(w6);
            torque.damping[c] = col.dot(f_damp) - d_n[c] * qd[c];
            torque.feedforward[c] += col.dot(&f);
        }
        Ok(Wrench::from_vector6(&(*w6 + *f_damp + f)))
    }

    /// Record whether the safety layer saturated this step's torque (the anti-windup hold).
    pub(super) fn note_saturated(&mut self, saturated: bool) {
        self.hold = saturated;
    }
}

impl CartesianImpedance {
    /// Select the axes (see [`Selection`]); `None` (the default): every axis compliant, paper
    /// S0 as printed.
    #[must_use]
    pub fn with_selection(mut self, selection: Option<Selection>) -> Self {
        self.selection = selection;
        self
    }

    /// Change the selection at run time, from the next step: an axis that stays a force axis
    /// of the same frame keeps its integral, one that becomes a force axis starts from zero
    /// (its torque steps from the spring's component to the setpoint's).
    pub fn set_selection(&mut self, selection: Option<Selection>) {
        match (&mut self.selection, selection) {
            (Some(now), Some(next)) => now.take(&next),
            (now, next) => *now = next,
        }
    }

    /// The selected axes, if any.
    #[must_use]
    pub fn selection(&self) -> Option<&Selection> {
        self.selection.as_ref()
    }

    /// Move the force setpoints \[N, N·m\] of the selection's force axes (in its frame's axes).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] without a selection, and as [`Selection::set_setpoint`].
    pub fn set_force_setpoint(&mut self, setpoint: Vector6) -> Result<()> {
        self.selection
            .as_mut()
            .ok_or(Error::InvalidParameter {
                what: "force_setpoint",
                reason: "this law has no selected axes (build it with with_selection)",
            })?
            .set_setpoint(setpoint)
    }
}
