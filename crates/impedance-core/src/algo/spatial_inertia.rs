//! Spatial algebra in world coordinates at the world origin, linear first.
//!
//! A motion vector `V = [v; ω]` (v: velocity of the point at the world origin), a force
//! vector `F = [f; n]` (n: moment about the world origin).

use crate::eval::{Eval, Plain};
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
    dot6_with::<Plain>(a, b)
}

/// [`dot6`] with each product added by `M`.
#[inline(always)]
pub(crate) fn dot6_with<M: Eval>(a: &Vector6, b: &Vector6) -> f64 {
    let pair = |k: usize| M::mad(a[k + 1], b[k + 1], a[k] * b[k]);
    (pair(0) + pair(2)) + pair(4)
}

/// `a × b` with each component's difference taken by `M`.
#[inline(always)]
pub(crate) fn cross_with<M: Eval>(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(
        M::mad(a.y, b.z, -(a.z * b.y)),
        M::mad(a.z, b.x, -(a.x * b.z)),
        M::mad(a.x, b.y, -(a.y * b.x)),
    )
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
        self.spatial_with::<Plain>()
    }

    /// [`CentroidalInertia::spatial`] with its sums of products evaluated by `M`.
    #[inline(always)]
    pub fn spatial_with<M: Eval>(&self) -> SpatialInertia {
        SpatialInertia::from_com_with::<M>(self.m, &self.c, &self.i.sym_with::<M>())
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

/// A symmetric 3 × 3 matrix as its distinct entries `[xx, yy, zz, xy, xz, yz]`.
pub(crate) type Sym3 = [f64; 6];

/// Spatial inertia about the world origin: mass `m`, first moment `h = m c`, rotational
/// inertia about the origin `I_O = I_c + m (|c|² 1 − c cᵀ)` (symmetric, [`Sym3`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SpatialInertia {
    pub m: f64,
    pub h: Vector3<f64>,
    pub i: Sym3,
}

impl SpatialInertia {
    pub const ZERO: SpatialInertia = SpatialInertia {
        m: 0.0,
        h: Vector3::new(0.0, 0.0, 0.0),
        i: [0.0; 6],
    };

    /// From mass, world centre of mass and world-axes rotational inertia about the CoM,
    /// each sum of products evaluated by `M`.
    #[inline(always)]
    pub fn from_com_with<M: Eval>(m: f64, c: &Vector3<f64>, i_c: &Sym3) -> Self {
        let h = c * m;
        // I_O = I_c + m (|c|² 1 − c cᵀ), on the distinct entries.
        let (x, y, z) = (c.x, c.y, c.z);
        let i = [
            M::mad(m, M::mad(y, y, z * z), i_c[0]),
            M::mad(m, M::mad(x, x, z * z), i_c[1]),
            M::mad(m, M::mad(x, x, y * y), i_c[2]),
            M::mad(-h.x, y, i_c[3]),
            M::mad(-h.x, z, i_c[4]),
            M::mad(-h.y, z, i_c[5]),
        ];
        SpatialInertia { m, h, i }
    }

    /// Momentum `I V = [m v − h × ω; h × v + I_O ω]`.
    #[inline(always)]
    pub fn apply(&self, v: &Vector6) -> Vector6 {
        self.apply_with::<Plain>(v)
    }

    /// [`SpatialInertia::apply`] with its sums of products evaluated by `M`.
    #[inline(always)]
    pub fn apply_with<M: Eval>(&self, v: &Vector6) -> Vector6 {
        let (vv, vw) = (lin(v), ang(v));
        let f = cross_with::<M>(&vw, &self.h);
        let n = cross_with::<M>(&self.h, &vv);
        let [xx, yy, zz, xy, xz, yz] = self.i;
        let row = |a: f64, b: f64, c: f64| M::mad(c, vw.z, M::mad(b, vw.y, a * vw.x));
        Vector6::new(
            M::mad(vv.x, self.m, f.x),
            M::mad(vv.y, self.m, f.y),
            M::mad(vv.z, self.m, f.z),
            n.x + row(xx, xy, xz),
            n.y + row(xy, yy, yz),
            n.z + row(xz, yz, zz),
        )
    }

    #[inline(always)]
    pub fn add_assign(&mut self, o: &SpatialInertia) {
        self.m += o.m;
        self.h += o.h;
        for (a, b) in self.i.iter_mut().zip(&o.i) {
            *a += b;
        }
    }

    /// As a 6 × 6 matrix `[[m 1, −\[h\]×], [\[h\]×, I_O]]`.
    pub fn matrix(&self) -> Matrix6 {
        let sh = skew(&self.h);
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * self.m));
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-sh));
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&sh);
        let [xx, yy, zz, xy, xz, yz] = self.i;
        m.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz));
        m
    }
}
