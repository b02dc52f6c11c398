//! Paper S3's impedance filters: the external (object-level) impedance, eq. (22), and the
//! internal (end-effector-level) impedance, eq. (24). Both turn a desired trajectory and a
//! measured wrench into a reference trajectory for the inner motion loop.
//!
//! Quantities inside are expressed in the reference frame Σ_r (body axes), as in the paper;
//! inputs and outputs are world-axis [`TrajectoryPoint`]s. The reference is integrated with
//! semi-implicit Euler, `v ← v + v̇ dt`, `p ← p + R v dt`, `R ← R exp(ω dt)`; the output
//! acceleration is `R v̇` (the `ω × v` transport terms of a moving frame are neglected, as
//! the paper's first-order-in-displacement derivation does).

use super::trajectory::TrajectoryPoint;
use crate::error::{Error, Result};
use crate::spatial::{exp_so3, pose_from_parts, rotation_matrix, Twist};
use crate::spring::GeometricSpring;
use crate::valid::check_dt;
use crate::Vector6;
use nalgebra::{Isometry3, Matrix3, UnitQuaternion, Vector3};

/// Diagonal impedance parameters, linear first (mass [kg, kg·m²], damping, stiffness).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpedanceParams {
    /// Inertia diagonal (internal impedance only; the external one derives it from α and the object).
    pub mass: Vector6,
    /// Damping diagonal [N·s/m, N·m·s/rad].
    pub damping: Vector6,
    /// Stiffness diagonal [N/m, N·m/rad] of the geometrically consistent spring.
    pub stiffness: Vector6,
}

impl ImpedanceParams {
    fn check(&self, need_mass: bool) -> Result<()> {
        let ok = (0..6).all(|i| {
            (!need_mass || self.mass[i] > 0.0) && self.damping[i] >= 0.0 && self.stiffness[i] >= 0.0
        }) && self
            .mass
            .iter()
            .chain(self.damping.iter())
            .chain(self.stiffness.iter())
            .all(|x| x.is_finite());
        if ok {
            Ok(())
        } else {
            Err(Error::InvalidParameter {
                what: "impedance parameters",
                reason: "need mass > 0, damping ≥ 0, stiffness ≥ 0",
            })
        }
    }

    fn spring(&self) -> Result<GeometricSpring> {
        GeometricSpring::diagonal(
            self.stiffness.fixed_rows::<3>(0).into(),
            self.stiffness.fixed_rows::<3>(3).into(),
        )
    }
}

/// The reference frame's pose and body twist, integrated by both filters.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Reference {
    pose: Isometry3<f64>,
    /// Body twist `[v^r; ω^r]`.
    v: Vector6,
}

impl Reference {
    fn from_point(p: &TrajectoryPoint) -> Self {
        let rt = p.pose.rotation.inverse();
        let (l, a) = (rt * p.twist.linear, rt * p.twist.angular);
        Reference {
            pose: p.pose,
            v: Vector6::new(l.x, l.y, l.z, a.x, a.y, a.z),
        }
    }

    /// Integrate over `dt` and return the new point; the acceleration is expressed with the
    /// rotation at which it was computed.
    fn advance(&mut self, vdot: &Vector6, dt: f64) -> TrajectoryPoint {
        let r_old = self.pose.rotation;
        self.integrate(vdot, dt);
        let r = self.pose.rotation;
        let w = |r: &nalgebra::UnitQuaternion<f64>, x: &Vector6, k: usize| {
            r * Vector3::new(x[k], x[k + 1], x[k + 2])
        };
        TrajectoryPoint {
            pose: self.pose,
            twist: Twist {
                linear: w(&r, &self.v, 0),
                angular: w(&r, &self.v, 3),
            },
            acceleration: Twist {
                linear: w(&r_old, vdot, 0),
                angular: w(&r_old, vdot, 3),
            },
        }
    }

    fn integrate(&mut self, vdot: &Vector6, dt: f64) {
        self.v += vdot * dt;
        let r = rotation_matrix(&self.pose);
        let p =
            self.pose.translation.vector + r * Vector3::new(self.v[0], self.v[1], self.v[2]) * dt;
        let r = r * exp_so3(&(Vector3::new(self.v[3], self.v[4], self.v[5]) * dt));
        self.pose = pose_from_parts(&r, &p);
    }
}

/// Express a world-axis twist (or acceleration) of the desired frame in Σ_r axes.
fn in_frame(x: &Isometry3<f64>, t: &Twist) -> Vector6 {
    let rt = x.rotation.inverse();
    let (l, a) = (rt * t.linear, rt * t.angular);
    Vector6::new(l.x, l.y, l.z, a.x, a.y, a.z)
}

/// Elastic wrench of `spring` on Σ_r pulled towards Σ_d, in Σ_r axes.
fn elastic(spring: &GeometricSpring, x_r: &Isometry3<f64>, x_d: &Isometry3<f64>) -> Vector6 {
    let w = spring.wrench(x_r, x_d);
    let rt = x_r.rotation.inverse();
    let (f, m) = (rt * w.force, rt * w.torque);
    Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
}

/// External (object) impedance, S3 eq. (22), written so that with perfect tracking the
/// object obeys eq. (23): `A M_e Δv̇ + D_e Δv + h_Δ,e = h_env`.
///
/// Substituting the object dynamics (eq. 2, `M_e v̇ + C(v) v + g_e = h_e − h_env`) into
/// (23) gives `(A − I) M_e v̇_er = A M_e v̇_ed + D_e (v_ed − v_er) + h_Δ,e − h_e + C(v_er) v_er + g_e`.
/// S3 prints (22) with the signs of `h_Δ,e`, `C v` and `g_e` flipped; with those signs the
/// static equilibrium `h_e = g_e` would leave a spurious offset `h_Δ = −2 g_e`, so we use the
/// derived form (a test checks that it reproduces eq. 23). `α_p, α_o ≥ 1` (eq. 22's stability
/// condition); at `α = 1` the block has no inertia and becomes the first-order system
/// `D_e v_er = (right-hand side without D_e v_er)`.
///
/// The damping term is integrated implicitly, `((α − 1) M_e + D_e dt) v̇_er = … − D_e v_er`:
/// S3's gains give `(α − 1) m_e / D_e ≈ 0.5 ms`, below a 1 ms step, and the measured `h_e`
/// returns the object's inertial force one step late, which an explicit step cannot absorb
/// for `α < 2`; with the implicit term the discrete loop stays stable when
/// `D_e dt > (2 − α) m_e`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExternalImpedance {
    mass: f64,
    inertia: Matrix3<f64>,
    alpha_p: f64,
    alpha_o: f64,
    params: ImpedanceParams,
    spring: GeometricSpring,
    gravity: Vector3<f64>,
    state: Option<Reference>,
}

/// What both filters compute first, in the reference frame Σ_r's axes: the reference (the
/// desired point on the first step), `R_rᵀ`, the desired twist and acceleration, the elastic
/// wrench, and the measured wrench `h` (force `f`, moment `m`).
struct Begin {
    s: Reference,
    rt: UnitQuaternion<f64>,
    v_d: Vector6,
    a_d: Vector6,
    h_delta: Vector6,
    f: Vector3<f64>,
    m: Vector3<f64>,
}

/// The first part of a filter step (see [`Begin`]).
///
/// # Errors
/// Bad `dt`; a non-finite `h` (named `what`).
fn begin(
    state: Option<Reference>,
    spring: &GeometricSpring,
    desired: &TrajectoryPoint,
    h: &Vector6,
    what: &'static str,
    dt: f64,
) -> Result<Begin> {
    check_dt(dt)?;
    if !h.iter().all(|x| x.is_finite()) {
        return Err(Error::NonFinite { what });
    }
    let s = state.unwrap_or_else(|| Reference::from_point(desired));
    let rt = s.pose.rotation.inverse();
    let v_d = in_frame(&s.pose, &desired.twist);
    let a_d = in_frame(&s.pose, &desired.acceleration);
    let h_delta = elastic(spring, &s.pose, &desired.pose);
    let (f, m) = (
        rt * Vector3::new(h[0], h[1], h[2]),
        rt * Vector3::new(h[3], h[4], h[5]),
    );
    Ok(Begin {
        s,
        rt,
        v_d,
        a_d,
        h_delta,
        f,
        m,
    })
}

impl ExternalImpedance {
    /// Object mass `m_e` \[kg\] and inertia `J_e` (object frame) [kg·m²], scaling factors
    /// `α_p, α_o ≥ 1`, damping `D_e` and stiffness `K_e` (diagonal in `params`, its `mass`
    /// unused), gravity [m/s²] in world axes.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for `α < 1`, non-positive mass or inertia, bad gains.
    pub fn new(
        mass: f64,
        inertia: Matrix3<f64>,
        alpha_p: f64,
        alpha_o: f64,
        params: ImpedanceParams,
        gravity: Vector3<f64>,
    ) -> Result<Self> {
        if !(alpha_p >= 1.0 && alpha_o >= 1.0 && alpha_p.is_finite() && alpha_o.is_finite()) {
            return Err(Error::InvalidParameter {
                what: "alpha_p, alpha_o",
                reason: "must be ≥ 1 (S3 eq. 22 is unstable below)",
            });
        }
        if !(mass > 0.0) || nalgebra::Cholesky::new(inertia).is_none() {
            return Err(Error::InvalidParameter {
                what: "object",
                reason: "mass and inertia must be positive",
            });
        }
        params.check(false)?;
        let need_d = |a: f64, d: &[f64]| a > 1.0 || d.iter().all(|x| *x > 0.0);
        if !need_d(alpha_p, &params.damping.as_slice()[..3])
            || !need_d(alpha_o, &params.damping.as_slice()[3..])
        {
            return Err(Error::InvalidParameter {
                what: "damping",
                reason: "α = 1 needs positive damping (first-order filter)",
            });
        }
        Ok(ExternalImpedance {
            mass,
            inertia,
            alpha_p,
            alpha_o,
            params,
            spring: params.spring()?,
            gravity,
            state: None,
        })
    }

    /// Start the reference at `start`.
    pub fn reset_to(&mut self, start: &TrajectoryPoint) {
        self.state = Some(Reference::from_point(start));
    }

    /// Forget the state (the next update starts at the desired trajectory).
    pub fn reset(&mut self) {
        self.state = None;
    }

    /// Advance the object reference `T_er` by `dt` given the desired `T_ed` and the wrench
    /// `h_e` the arms exert on the object (world axes, at the object point).
    ///
    /// # Errors
    /// Bad `dt`, non-finite inputs.
    pub fn update(
        &mut self,
        desired: &TrajectoryPoint,
        h_e: &Vector6,
        dt: f64,
    ) -> Result<TrajectoryPoint> {
        let Begin {
            mut s,
            rt,
            v_d,
            a_d,
            h_delta,
            f: fe,
            m: me,
        } = begin(self.state, &self.spring, desired, h_e, "h_e", dt)?;
        let g = rt * (-self.gravity * self.mass);
        let (vl, w) = (
            Vector3::new(s.v[0], s.v[1], s.v[2]),
            Vector3::new(s.v[3], s.v[4], s.v[5]),
        );
        let c_lin = w.cross(&vl) * self.mass;
        let c_ang = w.cross(&(self.inertia * w));
        let d = &self.params.damping;
        // Right-hand side without the D_e v_er term, per block; v_ed taken at the end of the
        // step so that the damping term is implicit (see the type's docs).
        let lin = |i: usize| {
            self.alpha_p * self.mass * a_d[i] + d[i] * (v_d[i] + a_d[i] * dt) + h_delta[i] - fe[i]
                + c_lin[i]
                + g[i]
        };
        let ang_m = self.inertia * Vector3::new(a_d[3], a_d[4], a_d[5]) * self.alpha_o;
        let ang = |i: usize| {
            ang_m[i] + d[i + 3] * (v_d[i + 3] + a_d[i + 3] * dt) + h_delta[i + 3] - me[i] + c_ang[i]
        };
        let mut vdot = Vector6::zeros();
        for i in 0..3 {
            vdot[i] = (lin(i) - d[i] * s.v[i]) / ((self.alpha_p - 1.0) * self.mass + d[i] * dt);
        }
        let rhs = Vector3::new(
            ang(0) - d[3] * s.v[3],
            ang(1) - d[4] * s.v[4],
            ang(2) - d[5] * s.v[5],
        );
        let j = self.inertia * (self.alpha_o - 1.0)
            + Matrix3::from_diagonal(&Vector3::new(d[3], d[4], d[5])) * dt;
        let wdot = nalgebra::Cholesky::new(j)
            .map(|c| c.solve(&rhs))
            .unwrap_or_else(Vector3::zeros);
        vdot.fixed_rows_mut::<3>(3).copy_from(&wdot);
        let out = s.advance(&vdot, dt);
        self.state = Some(s);
        Ok(out)
    }
}

/// Internal (end-effector) impedance, S3 eq. (24):
/// `M_I Δv̇ + D_I Δv + h_Δ,I = h_I` in Σ_kr axes (`Δ = desired − reference`, damping term
/// integrated implicitly so `D_I dt / M_I` may exceed 2), with `h_I` the
/// internal part of the wrench end effector `k` exerts on the object. At steady state
/// `h_Δ,I = h_I` (eq. 25): the reference backs off until the spring carries the squeeze.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InternalImpedance {
    params: ImpedanceParams,
    spring: GeometricSpring,
    state: Option<Reference>,
}

impl InternalImpedance {
    /// Diagonal `M_I`, `D_I`, `K_I`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for non-positive masses or negative gains.
    pub fn new(params: ImpedanceParams) -> Result<Self> {
        params.check(true)?;
        Ok(InternalImpedance {
            params,
            spring: params.spring()?,
            state: None,
        })
    }

    /// Start the reference at `start`.
    pub fn reset_to(&mut self, start: &TrajectoryPoint) {
        self.state = Some(Reference::from_point(start));
    }

    /// Forget the state.
    pub fn reset(&mut self) {
        self.state = None;
    }

    /// Advance `T_kr` by `dt` given `T_kd` and the internal wrench `h_I` (world axes, moment
    /// about the end effector).
    ///
    /// # Errors
    /// Bad `dt`, non-finite inputs.
    pub fn update(
        &mut self,
        desired: &TrajectoryPoint,
        h_i: &Vector6,
        dt: f64,
    ) -> Result<TrajectoryPoint> {
        let Begin {
            mut s,
            v_d,
            a_d,
            h_delta,
            f,
            m,
            ..
        } = begin(self.state, &self.spring, desired, h_i, "h_I", dt)?;
        let h = Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z);
        let p = &self.params;
        // Implicit in the damping: M_I Δv̇ = h_I − D_I (Δv + Δv̇ dt) − h_Δ.
        let vdot = Vector6::from_fn(|i, _| {
            a_d[i]
                - (h[i] - p.damping[i] * (v_d[i] - s.v[i]) - h_delta[i])
                    / (p.mass[i] + p.damping[i] * dt)
        });
        let out = s.advance(&vdot, dt);
        self.state = Some(s);
        Ok(out)
    }
}
