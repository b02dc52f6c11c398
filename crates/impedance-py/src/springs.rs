//! The two spatial springs: S0's co-stiffness spring and S3's geometrically consistent one.

use crate::convert::{out6, out_mat, pose, square_or_diag};
use crate::errors::IntoPy;
use impedance_core::spring;
use nalgebra::Matrix3;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

/// Paper S0's spatial spring with co-stiffness (Stramigioli / Fasse–Broenink).
///
/// `k_t`, `k_o`, `k_c`: translational [N/m], rotational [N·m/rad] and coupling blocks, each a
/// scalar, a `(3,)` diagonal or a `(3, 3)` matrix; `K = [[K_o, K_c], [K_cᵀ, K_t]]` must be
/// symmetric positive semi-definite.
#[pyclass(
    name = "SpatialSpring",
    module = "impedance_control._impedance",
    frozen
)]
pub struct PySpatialSpring {
    pub(crate) inner: spring::SpatialSpring,
}

#[pymethods]
impl PySpatialSpring {
    #[new]
    #[pyo3(signature = (*, k_t, k_o, k_c=None))]
    fn new(
        k_t: &Bound<'_, PyAny>,
        k_o: &Bound<'_, PyAny>,
        k_c: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let kc = match k_c {
            Some(k) => square_or_diag::<3>(k, "k_c")?,
            None => Matrix3::zeros(),
        };
        let inner = spring::SpatialSpring::new(
            square_or_diag::<3>(k_t, "k_t")?,
            square_or_diag::<3>(k_o, "k_o")?,
            kc,
        )
        .py()?;
        Ok(PySpatialSpring { inner })
    }

    /// The wrench `[f; τ]` `(6,)` [N, N·m] on the tip T, in T coordinates (moment about T's
    /// origin), for the tip pose `x_dt` `(4, 4)` seen from the desired frame D.
    fn wrench<'py>(
        &self,
        py: Python<'py>,
        x_dt: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(out6(
            py,
            &self.inner.wrench(&pose(x_dt, "x_dt")?).to_vector6(),
        ))
    }

    /// Potential energy [J] for tip pose `x_dt` `(4, 4)`; zero when the frames coincide.
    fn energy(&self, x_dt: &Bound<'_, PyAny>) -> PyResult<f64> {
        Ok(self.inner.energy(&pose(x_dt, "x_dt")?))
    }

    /// The stiffness `(6, 6)`, linear first: `[[K_t, K_cᵀ], [K_c, K_o]]`.
    #[getter]
    fn stiffness<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let k = self.inner.stiffness();
        out_mat(py, 6, 6, |i, j| k[(i, j)])
    }
}

/// Paper S3's geometrically consistent spring (eqs. 14–19, with `K″_p` built on `R_r`; see
/// NOTATION.md): translational `k_p` [N/m] and rotational `k_o` [N·m/rad], each a scalar, a
/// `(3,)` diagonal or a `(3, 3)` matrix, symmetric positive semi-definite.
#[pyclass(
    name = "GeometricSpring",
    module = "impedance_control._impedance",
    frozen
)]
pub struct PyGeometricSpring {
    inner: spring::GeometricSpring,
}

#[pymethods]
impl PyGeometricSpring {
    #[new]
    #[pyo3(signature = (*, k_p, k_o))]
    fn new(k_p: &Bound<'_, PyAny>, k_o: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(PyGeometricSpring {
            inner: spring::GeometricSpring::new(
                square_or_diag::<3>(k_p, "k_p")?,
                square_or_diag::<3>(k_o, "k_o")?,
            )
            .py()?,
        })
    }

    /// Elastic wrench `[f; μ]` `(6,)` on Σ_r (pose `x_wr`) pulled towards Σ_d (`x_wd`), both
    /// `(4, 4)` in the base frame; base coordinates, moment about Σ_r's origin.
    fn wrench<'py>(
        &self,
        py: Python<'py>,
        x_wr: &Bound<'py, PyAny>,
        x_wd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(out6(
            py,
            &self
                .inner
                .wrench(&pose(x_wr, "x_wr")?, &pose(x_wd, "x_wd")?)
                .to_vector6(),
        ))
    }

    /// Potential energy `V_p + V_o` [J].
    fn energy(&self, x_wr: &Bound<'_, PyAny>, x_wd: &Bound<'_, PyAny>) -> PyResult<f64> {
        Ok(self
            .inner
            .energy(&pose(x_wr, "x_wr")?, &pose(x_wd, "x_wd")?))
    }
}
