//! Paper S2's position-based compliance/impedance control (C-IC) as one law: the admittance
//! filter turns the force acting on the robot into a displacement of the Cartesian reference,
//! inverse kinematics turns the displaced reference into `q_d` (with `q̇_d` by backward
//! difference), and the joint PID with gravity compensation tracks it. Without an admittance
//! filter it is S2's baseline, "PID + GC" on the IK of the reference.

use super::admittance::AdmittanceFilter;
use super::guard::{Fallback, Guard};
use super::ik::{ik_3dof, Elbow};
use super::law::{guarded_law, ControlLaw, Guarded, JointReference, Step};
use super::pid::{JointPid, PidOutput};
use super::TorqueParts;
use crate::error::{Error, Result};
use nalgebra::Vector3;

/// The inverse kinematics of [`AdmittanceControl`]: S2's closed form for its 3-DOF arm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThreeDofIk {
    /// Link lengths `l₁, l₂, l₃` \[m\].
    pub links: [f64; 3],
    /// Which of the two solutions.
    pub elbow: Elbow,
}

/// Output of [`AdmittanceControl`]: the PID's output and the outer loop's terms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdmittanceOutput {
    /// The inner PID's torque, error and integral.
    pub pid: PidOutput,
    /// The admittance displacement `x` added to the reference \[m\] (zero without the filter).
    pub displacement: Vector3<f64>,
    /// The commanded tip position `p_ref + x` \[m\].
    pub commanded: Vector3<f64>,
}

/// S2's C-IC (with an admittance filter) or PID + GC (without), tracking a tip position.
#[derive(Debug, Clone)]
pub struct AdmittanceControl {
    admittance: Option<AdmittanceFilter>,
    ik: ThreeDofIk,
    pid: JointPid,
    q_prev: Option<[f64; 3]>,
}

impl AdmittanceControl {
    /// The law for a 3-joint arm: `admittance` (on 3 axes) over `ik` and `pid`.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] unless the PID and the filter have 3 joints / axes.
    pub fn new(
        admittance: Option<AdmittanceFilter>,
        ik: ThreeDofIk,
        pid: JointPid,
    ) -> Result<Self> {
        if pid.gains().nv() != 3 {
            return Err(Error::DimensionMismatch {
                what: "C-IC joints",
                expected: 3,
                found: pid.gains().nv(),
            });
        }
        if let Some(a) = &admittance {
            if a.axes() != 3 {
                return Err(Error::DimensionMismatch {
                    what: "admittance axes",
                    expected: 3,
                    found: a.axes(),
                });
            }
        }
        Ok(AdmittanceControl {
            admittance,
            ik,
            pid,
            q_prev: None,
        })
    }

    /// The admittance filter, if any.
    #[must_use]
    pub fn admittance(&self) -> Option<&AdmittanceFilter> {
        self.admittance.as_ref()
    }

    /// The inverse kinematics.
    #[must_use]
    pub fn ik(&self) -> &ThreeDofIk {
        &self.ik
    }

    /// The inner joint PID.
    #[must_use]
    pub fn pid(&self) -> &JointPid {
        &self.pid
    }

    /// The inner joint PID, to retune while the loop runs (its gains, its limits).
    pub fn pid_mut(&mut self) -> &mut JointPid {
        &mut self.pid
    }

    /// `true` with the admittance outer loop (C-IC), `false` for PID + GC.
    #[must_use]
    pub fn has_admittance(&self) -> bool {
        self.admittance.is_some()
    }
}

impl Guarded for AdmittanceControl {
    /// The reference tip position \[m\] (world axes).
    type Reference = Vector3<f64>;
    type Output = AdmittanceOutput;

    /// The inner PID's guard and fallback.
    fn guard(&mut self) -> (&mut Guard, Fallback<'_>) {
        self.pid.guard()
    }

    fn guard_ref(&self) -> &Guard {
        self.pid.guard_ref()
    }

    fn rejected(&self, torque: TorqueParts) -> AdmittanceOutput {
        let pid = self.pid.rejected(torque);
        AdmittanceOutput {
            pid,
            displacement: Vector3::zeros(),
            commanded: Vector3::zeros(),
        }
    }

    /// `state.wrench.force` is the force the tip exerts on the environment; the admittance is
    /// driven by its negative, the force acting on the robot.
    fn law(&mut self, step: Step<'_, '_, Vector3<f64>>, out: &mut AdmittanceOutput) -> Result<()> {
        let (model, data, state, reference, dt) = step.parts();
        let mut commanded = *reference;
        let mut displacement = Vector3::zeros();
        if let Some(a) = &mut self.admittance {
            let f_on_robot = -state.wrench.force;
            let x = a.update(f_on_robot.as_slice(), dt)?;
            displacement = Vector3::new(x[0], x[1], x[2]);
            commanded += displacement;
        }
        let [l1, l2, l3] = self.ik.links;
        let q_d = ik_3dof(l1, l2, l3, &commanded, self.ik.elbow)?;
        let qd_d = match self.q_prev {
            Some(prev) => [0, 1, 2].map(|i| (q_d[i] - prev[i]) / dt),
            None => [0.0; 3],
        };
        self.q_prev = Some(q_d);
        // Screened already (the PID's guard is this law's): run the PID's own law.
        let reference = JointReference::new(&q_d, &qd_d)?;
        self.pid.law(
            Step {
                model,
                data,
                state,
                reference: &reference,
                dt,
            },
            &mut out.pid,
        )?;
        out.displacement = displacement;
        out.commanded = commanded;
        Ok(())
    }

    /// Filter at rest, PID integral cleared, no previous `q_d`.
    fn reset_law(&mut self) {
        if let Some(a) = &mut self.admittance {
            a.reset();
        }
        self.pid.reset();
        self.q_prev = None;
    }
}

guarded_law!(
    AdmittanceControl,
    Vector3<f64>,
    AdmittanceOutput,
    "admittance_control"
);
