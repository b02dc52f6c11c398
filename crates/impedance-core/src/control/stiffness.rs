//! Where a Cartesian stiffness is expressed ([`StiffnessFrame`]), and the change of frame at
//! run time, spread over a ramp (and paid by the energy tank) so that the torque does not
//! jump.
//!
//! A stiffness given in frame F's axes acts on the relative pose `X_DT` in D's axes as the
//! same spring with every block conjugated, `K_D = R_DF K_F R_DFᵀ` (and likewise the
//! co-stiffnesses, which are linear in `K`). F = the tip's own (desired) frame is paper S0's
//! spring; F = the base makes e.g. "soft along world z" stay vertical however the tool turns.

use super::tank::EnergyTank;
use crate::model::pose::mul3;
use crate::spring::SpatialSpring;
use nalgebra::{Matrix3, UnitQuaternion};

/// The axes a Cartesian stiffness is expressed in.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum StiffnessFrame {
    /// The desired frame D, which the tip reaches at rest (paper S0's spring; the default).
    #[default]
    Tip,
    /// The base (world) axes of the model.
    Base,
    /// A user frame U fixed in the base, given by its orientation `R_BU`.
    User(UnitQuaternion<f64>),
}

impl StiffnessFrame {
    /// `R_WF`, this frame's axes in the world, for the desired orientation `r_wd`.
    #[inline]
    #[must_use]
    pub fn axes(&self, r_wd: &Matrix3<f64>) -> Matrix3<f64> {
        match self {
            StiffnessFrame::Tip => *r_wd,
            StiffnessFrame::Base => Matrix3::identity(),
            StiffnessFrame::User(r_wu) => *r_wu.to_rotation_matrix().matrix(),
        }
    }

    /// `R_DF` for the desired orientation `r_wd` (`None`: the identity).
    fn rotation_from_desired(&self, r_wd: &Matrix3<f64>) -> Option<Matrix3<f64>> {
        match self {
            StiffnessFrame::Tip => None,
            StiffnessFrame::Base => Some(r_wd.transpose()),
            StiffnessFrame::User(r_wu) => {
                Some(mul3(&r_wd.transpose(), r_wu.to_rotation_matrix().matrix()))
            }
        }
    }

    /// `spring` (in this frame's axes) in D's axes (`None`: unchanged, the tip frame).
    pub(crate) fn in_desired(
        &self,
        spring: &SpatialSpring,
        r_wd: &Matrix3<f64>,
    ) -> Option<SpatialSpring> {
        self.rotation_from_desired(r_wd).map(|r| spring.rotated(&r))
    }
}

/// A change of stiffness frame in progress, and the one requested after it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct FrameChange {
    /// The frame being left.
    pub from: StiffnessFrame,
    /// How far the change has gone, in [0, 1).
    pub progress: f64,
    /// Its duration \[s\].
    pub duration: f64,
    /// Requested while this one runs: `(frame, duration)`, started when this one ends.
    pub queued: Option<(StiffnessFrame, f64)>,
}

/// What one step of a frame change gives: the spring in D's axes (`None`: `spring` as it
/// is), and whether the tank held the change back.
pub(crate) struct FrameStep {
    pub spring: Option<SpatialSpring>,
    pub tank_limited: bool,
}

/// The schedule of the stiffness frame: the current frame and any change in progress.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct FrameSchedule {
    pub frame: StiffnessFrame,
    pub change: Option<FrameChange>,
}

impl FrameSchedule {
    /// Request `frame`, reached linearly over `duration` \[s\] (0: at the next step).
    pub(crate) fn request(&mut self, frame: StiffnessFrame, duration: f64) {
        match &mut self.change {
            Some(c) => c.queued = Some((frame, duration)),
            None if frame == self.frame => {}
            None => {
                self.change = Some(FrameChange {
                    from: self.frame,
                    progress: 0.0,
                    duration,
                    queued: None,
                });
                self.frame = frame;
            }
        }
    }

    /// The energy \[J\] of `spring` (in the frame's axes) at `X_DT = (r, p)`, as the schedule
    /// applies it now (a blend during a change).
    pub(crate) fn energy(
        &self,
        spring: &SpatialSpring,
        r_wd: &Matrix3<f64>,
        r: &Matrix3<f64>,
        p: &nalgebra::Vector3<f64>,
    ) -> f64 {
        let e = |f: &StiffnessFrame| {
            f.in_desired(spring, r_wd)
                .as_ref()
                .unwrap_or(spring)
                .energy_rp(r, p)
        };
        match &self.change {
            None => e(&self.frame),
            Some(c) => (1.0 - c.progress) * e(&c.from) + c.progress * e(&self.frame),
        }
    }

    /// Advance a change by `dt` \[s\], the tank paying for the energy it adds to the spring at
    /// `X_DT = (r, p)`; the spring to apply this step.
    pub(crate) fn step(
        &mut self,
        spring: &SpatialSpring,
        r_wd: &Matrix3<f64>,
        r: &Matrix3<f64>,
        p: &nalgebra::Vector3<f64>,
        tank: Option<&mut EnergyTank>,
        dt: f64,
    ) -> FrameStep {
        let Some(mut c) = self.change else {
            return FrameStep {
                spring: self.frame.in_desired(spring, r_wd),
                tank_limited: false,
            };
        };
        let from = c.from.in_desired(spring, r_wd).unwrap_or(*spring);
        let to = self.frame.in_desired(spring, r_wd).unwrap_or(*spring);
        let target = if c.duration > 0.0 {
            (c.progress + dt / c.duration).min(1.0)
        } else {
            1.0
        };
        // The spring energy is linear in the blend: pay for what this step's progress adds.
        let dv = (target - c.progress) * (to.energy_rp(r, p) - from.energy_rp(r, p));
        let mut reached = target;
        let mut tank_limited = false;
        if let Some(tank) = tank {
            if dv > 0.0 {
                let paid = tank.withdraw(dv);
                if paid < dv {
                    reached = c.progress + (target - c.progress) * (paid / dv);
                    tank_limited = true;
                }
            } else if dv < 0.0 {
                tank.deposit(-dv);
            }
        }
        if reached >= 1.0 {
            self.change = c.queued.map(|(_, duration)| FrameChange {
                from: self.frame,
                progress: 0.0,
                duration,
                queued: None,
            });
            if let Some((frame, _)) = c.queued {
                self.frame = frame;
            }
            return FrameStep {
                spring: Some(to),
                tank_limited,
            };
        }
        c.progress = reached;
        self.change = Some(c);
        FrameStep {
            spring: Some(SpatialSpring::lerp(&from, &to, reached)),
            tank_limited,
        }
    }
}
