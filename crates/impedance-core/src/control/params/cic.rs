//! The description of paper S2's C-IC ([`AdmittanceControl`]: admittance over IK over a
//! joint PID).

use super::parts::Gain;
use super::Described;
use crate::control::{self, AdmittanceControl, AdmittanceFilter, Elbow, ThreeDofIk};
use crate::error::Result;
use crate::model::Model;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The admittance filter `M ẍ + B ẋ + K x = f` of each tip axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Admittance {
    /// Mass `M` \[kg\] (> 0): one number or (3,).
    pub mass: Gain,
    /// Damping `B` \[N·s/m\]: one number or (3,).
    pub damping: Gain,
    /// Stiffness `K` \[N/m\]: one number or (3,).
    pub stiffness: Gain,
}

/// Which of the two IK solutions: `"up"` or `"down"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ElbowName {
    /// The elbow above the shoulder–tip line.
    Up,
    /// The elbow below it.
    Down,
}

/// Paper S2's C-IC on its 3-DOF arm: an admittance filter on the tip's position (none: S2's
/// PID + GC), S2's closed-form IK and a joint PID with gravity compensation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Cic {
    /// Link lengths `l₁, l₂, l₃` \[m\] of the IK.
    pub links: [f64; 3],
    /// The IK's solution: `"up"` or `"down"`.
    pub elbow: ElbowName,
    /// The inner joint PID (its keywords: `JointPid`'s).
    pub pid: super::JointPid,
    /// The admittance outer loop; none: PID + GC.
    #[serde(default)]
    pub admittance: Option<Admittance>,
}

impl Described for AdmittanceControl {
    super::law_header!(Cic, "cic");

    fn from_params(model: &Model, p: &Cic) -> Result<Self> {
        let admittance = match &p.admittance {
            Some(a) => {
                let (m, b, k) = (
                    a.mass.diagonal::<3>("admittance.mass")?,
                    a.damping.diagonal::<3>("admittance.damping")?,
                    a.stiffness.diagonal::<3>("admittance.stiffness")?,
                );
                crate::valid::check_divisors("admittance.mass", m.iter())?;
                crate::valid::check_gains("admittance.damping", b.iter())?;
                crate::valid::check_gains("admittance.stiffness", k.iter())?;
                Some(AdmittanceFilter::new(
                    m.as_slice(),
                    b.as_slice(),
                    k.as_slice(),
                )?)
            }
            None => None,
        };
        let ik = ThreeDofIk {
            links: p.links,
            elbow: match p.elbow {
                ElbowName::Up => Elbow::Up,
                ElbowName::Down => Elbow::Down,
            },
        };
        let pid = control::JointPid::from_params(model, &p.pid)?;
        AdmittanceControl::new(admittance, ik, pid)
    }

    fn params(&self) -> Cic {
        let ik = self.ik();
        let admittance = self.admittance().map(|a| {
            let axis = |f: fn((f64, f64, f64)) -> f64| {
                Gain::Vector((0..3).map(|i| f(a.parameters(i))).collect())
            };
            Admittance {
                mass: axis(|(m, _, _)| m),
                damping: axis(|(_, b, _)| b),
                stiffness: axis(|(_, _, k)| k),
            }
        });
        Cic {
            links: ik.links,
            elbow: match ik.elbow {
                Elbow::Up => ElbowName::Up,
                Elbow::Down => ElbowName::Down,
            },
            pid: self.pid().params(),
            admittance,
        }
    }

    super::run_time_fields! {
        Cic;
        fixed: links, elbow, admittance;
        run_time: pid;
        // The inner PID's own rule (it has no construction-only field today).
        also: |now, new| control::JointPid::fixed_change(&now.pid, &new.pid);
    }

    fn take_changes(&mut self, next: Self, now: &Cic, new: &Cic) -> Result<()> {
        self.pid_mut()
            .take_changes(next.pid().clone(), &now.pid, &new.pid)
    }
}
