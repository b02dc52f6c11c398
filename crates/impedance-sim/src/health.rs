//! Run health: how often the commanded torques sat at the robots' effort limits, and how close
//! to them they came. A run whose numbers come from a saturated loop is not the law's response
//! (`kinova-wall --set k_t=1e9` saturates almost every step), nor is one in which the law
//! fell back to its safe torque (a reference or a measurement that was not finite), so every
//! run reports both and the CLI warns (`--strict` turns a warning into exit status 1).

use crate::scene::Scene;
use std::sync::{Arc, Mutex};

/// Fraction of saturated steps above which a run's metrics come with a warning.
pub const SATURATION_WARNING: f64 = 0.5;

/// Relative margin under an effort limit that counts as "at the limit".
const AT_LIMIT: f64 = 1.0 - 1e-9;

/// Counts over the control periods of one or more runs.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Health {
    /// Control periods observed.
    pub steps: u64,
    /// Periods in which some joint of some robot was commanded its effort limit or more.
    pub saturated_steps: u64,
    /// Largest `|τ_i| / τ_max,i` over the periods and joints with a finite limit (0 without).
    pub peak_effort_use: f64,
    /// Periods in which a law commanded its safe fallback torque instead of its own (an input
    /// or a result that was not finite): the law did not run in these periods.
    pub safe_torque_steps: u64,
}

impl Health {
    /// Count one period's commanded torques `tau` (one slice per robot of `scene`), and
    /// whether they were a law's safe fallback (`safe_torque`).
    pub fn observe(&mut self, scene: &Scene, tau: &[Vec<f64>], safe_torque: bool) {
        let mut saturated = false;
        for (robot, t) in scene.robots.iter().zip(tau) {
            for (joint, x) in robot.model.joints().iter().zip(t) {
                let limit = joint.limits().effort;
                if limit.is_finite() && limit > 0.0 {
                    let used = x.abs() / limit;
                    saturated |= used >= AT_LIMIT;
                    self.peak_effort_use = self.peak_effort_use.max(used);
                }
            }
        }
        self.steps += 1;
        self.saturated_steps += u64::from(saturated);
        self.safe_torque_steps += u64::from(safe_torque);
    }

    /// Add another run's counts.
    pub fn merge(&mut self, other: &Health) {
        self.steps += other.steps;
        self.saturated_steps += other.saturated_steps;
        self.safe_torque_steps += other.safe_torque_steps;
        self.peak_effort_use = self.peak_effort_use.max(other.peak_effort_use);
    }

    /// Saturated periods / periods (0 before any).
    #[must_use]
    pub fn saturated_fraction(&self) -> f64 {
        if self.steps == 0 {
            0.0
        } else {
            self.saturated_steps as f64 / self.steps as f64
        }
    }

    /// Warnings on these counts (empty for a healthy run).
    #[must_use]
    pub fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        if self.saturated_fraction() > SATURATION_WARNING {
            w.push(format!(
                "{:.1} % of the {} control periods commanded an effort limit: the metrics describe a saturated loop, not the law's response",
                100.0 * self.saturated_fraction(),
                self.steps
            ));
        }
        if self.safe_torque_steps > 0 {
            w.push(format!(
                "{} of the {} control periods commanded the law's safe fallback torque instead of the law's own (an input or a result was not finite): the metrics do not describe the law",
                self.safe_torque_steps, self.steps
            ));
        }
        w
    }

    /// As JSON for a scenario's metrics.
    #[must_use]
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "steps": self.steps,
            "saturated_fraction": self.saturated_fraction(),
            "peak_effort_use": self.peak_effort_use,
            "safe_torque_steps": self.safe_torque_steps,
        })
    }
}

/// A [`Health`] shared by every run of a scenario (`RunOptions::health`).
pub type HealthTally = Arc<Mutex<Health>>;
