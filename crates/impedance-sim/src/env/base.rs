//! The spring of a compliant robot base (paper S4, Fig. 5): linear, continuous non-linear
//! (hardening) and discontinuous (an air gap, then a stiff stop).

use super::element::Element;
use crate::convert::vec_glam;
use crate::error::{config, Result};
use crate::robot::SimRobot;
use rapier3d_f64::prelude::*;

/// The force law of the base spring, `F(x, ẋ)` along the mount axis (restoring).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BaseLaw {
    /// `F = −K_b x − D_b ẋ` (S4's set-up (a): `K_b = 4000 N/m`).
    Linear {
        /// `K_b` [N/m].
        stiffness: f64,
        /// `D_b` [N·s/m].
        damping: f64,
    },
    /// A spring in parallel with a foam-like element that hardens with compression:
    /// `F = −K_b x − K_3 x³ − D_b ẋ` (set-up (b)).
    Hardening {
        /// `K_b` [N/m].
        stiffness: f64,
        /// Cubic coefficient `K_3` [N/m³].
        cubic: f64,
        /// `D_b` [N·s/m].
        damping: f64,
    },
    /// A spring, and a steel stop after an air gap: `F = −K_b x − K_s (|x| − g)⁺ sgn x − D_b ẋ`
    /// (set-up (c)).
    Gap {
        /// `K_b` [N/m].
        stiffness: f64,
        /// Gap `g` \[m\].
        gap: f64,
        /// Stop stiffness `K_s` [N/m].
        stop_stiffness: f64,
        /// `D_b` [N·s/m].
        damping: f64,
    },
}

impl BaseLaw {
    /// The restoring force \[N\] at deflection `x` \[m\] and rate `v` [m/s].
    #[must_use]
    pub fn force(&self, x: f64, v: f64) -> f64 {
        match *self {
            BaseLaw::Linear { stiffness, damping } => -stiffness * x - damping * v,
            BaseLaw::Hardening {
                stiffness,
                cubic,
                damping,
            } => -stiffness * x - cubic * x * x * x - damping * v,
            BaseLaw::Gap {
                stiffness,
                gap,
                stop_stiffness,
                damping,
            } => {
                let over = (x.abs() - gap).max(0.0);
                -stiffness * x - stop_stiffness * over * x.signum() - damping * v
            }
        }
    }

    fn check(&self) -> Result<()> {
        let ok = match *self {
            BaseLaw::Linear { stiffness, damping } => stiffness > 0.0 && damping >= 0.0,
            BaseLaw::Hardening {
                stiffness,
                cubic,
                damping,
            } => stiffness > 0.0 && cubic >= 0.0 && damping >= 0.0,
            BaseLaw::Gap {
                stiffness,
                gap,
                stop_stiffness,
                damping,
            } => stiffness > 0.0 && gap >= 0.0 && stop_stiffness > 0.0 && damping >= 0.0,
        };
        if ok {
            Ok(())
        } else {
            Err(config(
                "base spring: stiffness must be positive, damping and gap non-negative",
            ))
        }
    }
}

/// The spring of robot `robot`'s prismatic mount.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseSpring {
    /// Index of the robot in the scene.
    pub robot: usize,
    /// The law.
    pub law: BaseLaw,
    /// Deflection \[m\] and rate [m/s] seen at the last substep.
    pub state: (f64, f64),
    /// Spring force at the last substep \[N\].
    pub force: f64,
}

impl BaseSpring {
    /// A spring for robot `robot`.
    ///
    /// # Errors
    /// Invalid law parameters.
    pub fn new(robot: usize, law: BaseLaw) -> Result<Self> {
        law.check()?;
        Ok(BaseSpring {
            robot,
            law,
            state: (0.0, 0.0),
            force: 0.0,
        })
    }

    fn apply(&mut self, robot: &SimRobot, world: &mut PhysicsWorld) {
        let (Some((x, v)), Some((body, axis))) = (robot.mount_state(world), robot.mount()) else {
            return;
        };
        self.state = (x, v);
        self.force = self.law.force(x, v);
        let p = world.bodies[body].translation();
        world.bodies[body].add_force_at_point(vec_glam(&(axis * self.force)), p, true);
    }
}

impl Element for BaseSpring {
    fn name(&self) -> &str {
        "base"
    }

    fn runs_on_core(&self) -> bool {
        true
    }

    fn before_substep(&mut self, robots: &[SimRobot], world: &mut PhysicsWorld) {
        if let Some(robot) = robots.get(self.robot) {
            self.apply(robot, world);
        }
    }
}
