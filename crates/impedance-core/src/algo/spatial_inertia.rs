//! Spatial algebra in world coordinates at the world origin, linear first.
//!
//! A motion vector `V = [v; ω]` (v: velocity of the point at the world origin), a force
//! vector `F = [f; n]` (n: moment about the world origin).

use crate::model::inertia::InertiaFactor;
use crate::{Matrix6, Vector6};
use nalgebra::{Matrix3, Vector3};

#[inline(always)]
pub(crate) fn lin(v: &Vector6) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2])
}

#[inline(always)]
pub(crate) fn ang(v: &Vector6) -> Vector3<f64> {
    Vector3::new(v[3], v[4], v[5])
}

/// `a · b` for 6-vectors, summed pairwise (three dependent additions instead of five).
#[inline(always)]
pub(crate) fn dot6(a: &Vector6, b: &Vector6) -> f64 {
    ((a[0] * b[0] + a[1] * b[1]) + (a[2] * b[2] + a[3] * b[3])) + (a[4] * b[4] + a[5] * b[5])
}

#[inline(always)]
pub(crate) fn join(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector6 {
    Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
}

/// Motion cross product `V × W = [ω×w_v + v×w_ω; ω×w_ω]`.
#[inline(always)]
pub(crate) fn cross_motion(v: &Vector6, w: &Vector6) -> Vector6 {
    let (vv, vw) = (lin(v), ang(v));
    let (wv, ww) = (lin(w), ang(w));
    join(&(vw.cross(&wv) + vv.cross(&ww)), &vw.cross(&ww))
}

fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    crate::spatial::skew(v)
}

/// 6 × 6 matrix of `V ×` (motion cross).
pub(crate) fn cross_motion_matrix(v: &Vector6) -> Matrix6 {
    let (wv, ww) = (skew(&lin(v)), skew(&ang(v)));
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&ww);
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&wv);
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&ww);
    m
}

/// 6 × 6 matrix of `V ×*` (force cross), `= −(V×)ᵀ`.
pub(crate) fn cross_force_matrix(v: &Vector6) -> Matrix6 {
    -cross_motion_matrix(v).transpose()
}

/// 6 × 6 matrix `F ×̄*` with `(F ×̄*) V = V ×* F`.
pub(crate) fn cross_force_bar_matrix(f: &Vector6) -> Matrix6 {
    let (sf, sn) = (skew(&lin(f)), skew(&ang(f)));
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-sf));
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-sf));
    m.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-sn));
    m
}

/// A body's inertia in world axes: mass `m`, world centre of mass `c`, rotational inertia
/// about the centre of mass `i` (factored, [`InertiaFactor`]) — what the per-configuration
/// cache holds (rotated once per `q`); [`CentroidalInertia::spatial`] gives the spatial
/// inertia about the world origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CentroidalInertia {
    pub m: f64,
    pub c: Vector3<f64>,
    pub i: InertiaFactor,
}

impl CentroidalInertia {
    pub const ZERO: CentroidalInertia = CentroidalInertia {
        m: 0.0,
        c: Vector3::new(0.0, 0.0, 0.0),
        i: InertiaFactor::ZERO,
    };

    /// The spatial inertia about the world origin.
    #[inline(always)]
    pub fn spatial(&self) -> SpatialInertia {
        SpatialInertia::from_com(self.m, &self.c, &self.i.matrix())
    }

    /// The spatial force `I a + v ×* I v` (world origin) that gives the body spatial
    /// acceleration `a` at spatial velocity `v`, by Newton and Euler at the centre of mass:
    /// `f = m (a_O + α × c + ω × v_c)` with `v_c = v_O + ω × c`, and
    /// `n = c × f + I α + ω × I ω` — fewer operations than the spatial product about the
    /// origin.
    #[inline(always)]
    pub fn force(&self, v: &Vector6, a: &Vector6) -> Vector6 {
        let (v_o, w) = (lin(v), ang(v));
        let (a_o, alpha) = (lin(a), ang(a));
        let v_c = v_o + w.cross(&self.c);
        let f = (a_o + alpha.cross(&self.c) + w.cross(&v_c)) * self.m;
        let n = self.c.cross(&f) + self.i.apply(&alpha) + w.cross(&self.i.apply(&w));
        join(&f, &n)
    }
}

/// Spatial inertia about the world origin: mass `m`, first moment `h = m c`, rotational
/// inertia about the origin `I_O = I_c + m (|c|² 1 − c cᵀ)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SpatialInertia {
    pub m: f64,
    pub h: Vector3<f64>,
    pub i: Matrix3<f64>,
}

impl SpatialInertia {
    pub const ZERO: SpatialInertia = SpatialInertia {
        m: 0.0,
        h: Vector3::new(0.0, 0.0, 0.0),
        i: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// From mass, world centre of mass and world-axes rotational inertia about the CoM.
    #[inline]
    pub fn from_com(m: f64, c: &Vector3<f64>, i_c: &Matrix3<f64>) -> Self {
        let h = c * m;
        // I_O = I_c + m (|c|² 1 − c cᵀ), written out on the symmetric entries.
        let (x, y, z) = (c.x, c.y, c.z);
        let xx = i_c[(0, 0)] + m * (y * y + z * z);
        let yy = i_c[(1, 1)] + m * (x * x + z * z);
        let zz = i_c[(2, 2)] + m * (x * x + y * y);
        let xy = i_c[(0, 1)] - h.x * y;
        let xz = i_c[(0, 2)] - h.x * z;
        let yz = i_c[(1, 2)] - h.y * z;
        let i = Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz);
        SpatialInertia { m, h, i }
    }

    /// Momentum `I V = [m v − h × ω; h × v + I_O ω]`.
    #[inline(always)]
    pub fn apply(&self, v: &Vector6) -> Vector6 {
        let (vv, vw) = (lin(v), ang(v));
        join(
            &(vv * self.m - self.h.cross(&vw)),
            &(self.h.cross(&vv) + self.i * vw),
        )
    }

    #[inline(always)]
    pub fn add_assign(&mut self, o: &SpatialInertia) {
        self.m += o.m;
        self.h += o.h;
        self.i += o.i;
    }

    /// As a 6 × 6 matrix `[[m 1, −\[h\]×], [\[h\]×, I_O]]`.
    pub fn matrix(&self) -> Matrix6 {
        let sh = skew(&self.h);
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * self.m));
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-sh));
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&sh);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.i);
        m
    }
}
