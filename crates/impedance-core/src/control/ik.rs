//! Inverse kinematics: the closed form of paper S2's 3-DOF arm (eqs. 8–16) and a general
//! damped-least-squares solver.

use super::dls::{inverse_with, jjt};
use crate::error::{Error, Result};
use crate::model::{Data, FrameId, Model};
use crate::spatial::{log_so3, rotation_matrix};
use crate::{frame_placement, math, Jacobian, JointVector, Vector6};
use nalgebra::{Isometry3, Vector3};

/// Which of the two elbow solutions of a planar 2-link sub-chain.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Elbow {
    /// The elbow (joint 3) lies above the shoulder–tip line: `θ₂ = φ₂ + φ₁`, `θ₃ = φ₃ − π`.
    Up,
    /// The elbow lies below it: `θ₂ = φ₂ − φ₁`, `θ₃ = π − φ₃`.
    Down,
}

/// Closed-form IK of the RRR arm of paper S2 (modified DH of Table 1, lengths `l1, l2, l3`
/// \[m\]) for tip position `p` \[m\]: eqs. (8)–(15), `θ₁ = atan2(p_y, p_x)`, `r₁ = √(p_x² + p_y²)`,
/// `r₂ = p_z − l₁`, `r₃ = √(r₁² + r₂²)`, `φ₂ = atan2(r₂, r₁)`,
/// `φ₃ = acos((l₂² + l₃² − r₃²) / (2 l₂ l₃))`, `φ₁ = acos((l₂² + r₃² − l₃²) / (2 l₂ r₃))`.
///
/// S2 prints the pair `θ₂ = φ₂ − φ₁`, `θ₃ = φ₃ − 180°`, which does not satisfy its own forward
/// kinematics (eq. 7): with `θ₂ = φ₂ − φ₁` the elbow turns the other way, `θ₃ = π − φ₃`
/// (tested). We return the two consistent pairs, chosen by `elbow`.
///
/// # Errors
/// [`Error::Unreachable`] if `p` is farther than `l₂ + l₃` from the shoulder or closer than
/// `|l₂ − l₃|`, or on the `z` axis through the shoulder (θ₁ undefined); [`Error::NonFinite`].
pub fn ik_3dof(l1: f64, l2: f64, l3: f64, p: &Vector3<f64>, elbow: Elbow) -> Result<[f64; 3]> {
    if !(p.iter().all(|x| x.is_finite()) && l2 > 0.0 && l3 > 0.0) {
        return Err(Error::NonFinite {
            what: "IK target or link lengths",
        });
    }
    let r1 = math::sqrt(p.x * p.x + p.y * p.y);
    if r1 < 1e-12 {
        return Err(Error::Unreachable {
            what: "IK target on the joint-1 axis (θ₁ undefined)",
        });
    }
    let theta1 = math::atan2(p.y, p.x);
    let r2 = p.z - l1;
    let r3 = math::sqrt(r1 * r1 + r2 * r2);
    if r3 > l2 + l3 || r3 < math::abs(l2 - l3) {
        return Err(Error::Unreachable {
            what: "IK target (3-DOF arm)",
        });
    }
    let phi2 = math::atan2(r2, r1);
    let phi3 = math::acos(math::clamp(
        (l2 * l2 + l3 * l3 - r3 * r3) / (2.0 * l2 * l3),
        -1.0,
        1.0,
    ));
    let phi1 = math::acos(math::clamp(
        (l2 * l2 + r3 * r3 - l3 * l3) / (2.0 * l2 * r3),
        -1.0,
        1.0,
    ));
    let pi = core::f64::consts::PI;
    Ok(match elbow {
        Elbow::Up => [theta1, phi2 + phi1, phi3 - pi],
        Elbow::Down => [theta1, phi2 - phi1, pi - phi3],
    })
}

/// A damped-least-squares IK solver for any arm: `Δq = J_wᵀ (J_w J_wᵀ + λ² I)⁻¹ e_w` with
/// `e = [p_t − p; log(R_t Rᵀ)]` weighted per row, clamped to the joint limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DlsIk {
    /// Iteration budget.
    pub max_iterations: usize,
    /// Convergence threshold on `|e_w|` [m / rad].
    pub tolerance: f64,
    /// Damping λ.
    pub damping: f64,
    /// Row weights (e.g. `[1, 1, 1, 0, 0, 0]` for position only).
    pub weights: Vector6,
    /// Largest joint step per iteration [rad or m].
    pub max_step: f64,
}

impl Default for DlsIk {
    fn default() -> Self {
        DlsIk {
            max_iterations: 200,
            tolerance: 1e-10,
            damping: 1e-3,
            weights: Vector6::repeat(1.0),
            max_step: 0.2,
        }
    }
}

/// The result of [`DlsIk::solve`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolution {
    /// Joint positions (`nv` meaningful entries).
    pub q: JointVector,
    /// Iterations used.
    pub iterations: usize,
    /// Final weighted error norm.
    pub error: f64,
}

impl DlsIk {
    /// Position-only IK (rotation rows weighted zero).
    #[must_use]
    pub fn position_only() -> Self {
        DlsIk {
            weights: Vector6::new(1.0, 1.0, 1.0, 0.0, 0.0, 0.0),
            ..DlsIk::default()
        }
    }

    /// Solve for `X_WF = target` starting at `q0`.
    ///
    /// # Errors
    /// [`Error::Unreachable`] if the error does not fall below the tolerance within the budget;
    /// dimension and model errors.
    pub fn solve(
        &self,
        model: &Model,
        data: &mut Data,
        frame: FrameId,
        target: &Isometry3<f64>,
        q0: &[f64],
    ) -> Result<IkSolution> {
        let nv = model.nv();
        crate::error::check_len("q0", q0, nv)?;
        let mut q = JointVector::zeros();
        q.as_mut_slice()[..nv].copy_from_slice(q0);
        let (lo, hi) = (model.lower_limits(), model.upper_limits());
        let mut jac = Jacobian::zeros();
        let mut err = f64::INFINITY;
        for it in 0..=self.max_iterations {
            let x = frame_placement(model, data, &q.as_slice()[..nv], frame)?;
            let ep = target.translation.vector - x.translation.vector;
            let eo = log_so3(&(rotation_matrix(target) * rotation_matrix(&x).transpose()));
            let e = Vector6::new(ep.x, ep.y, ep.z, eo.x, eo.y, eo.z).component_mul(&self.weights);
            err = e.norm();
            if err < self.tolerance {
                return Ok(IkSolution {
                    q,
                    iterations: it,
                    error: err,
                });
            }
            if it == self.max_iterations {
                break;
            }
            crate::algo::world_jacobian(model, data, &q.as_slice()[..nv], frame, &mut jac)?;
            for r in 0..6 {
                for c in 0..nv {
                    jac[(r, c)] *= self.weights[r];
                }
            }
            let inv = inverse_with(&jac, &jjt(&jac, nv), nv, self.damping * self.damping)?;
            let mut dq = inv.apply_by_rows(&e);
            let n = dq.norm();
            if n > self.max_step {
                dq *= self.max_step / n;
            }
            for i in 0..nv {
                q[i] = math::clamp(q[i] + dq[i], lo[i], hi[i]);
            }
        }
        let _ = err;
        Err(Error::Unreachable {
            what: "IK target (DLS did not converge)",
        })
    }
}
