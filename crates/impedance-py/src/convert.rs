//! numpy in, numpy out. Inputs: float64 arrays (any strides), other real dtypes and sequences
//! of numbers (converted); shapes are checked and named in the error. Outputs are always new
//! arrays (copies): nothing returned aliases the extension's internal buffers.

use crate::errors::{raise, shape};
use impedance_core::{JointVector, Vector6, MAX_NV};
use nalgebra::{Isometry3, Matrix3, Rotation3, SMatrix, Translation3, UnitQuaternion, Vector3};
use numpy::ndarray::Array2;
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArrayDescrMethods, PyArrayDyn, PyArrayMethods,
    PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::prelude::*;

/// Up to `MAX_NV` numbers read from Python without a heap allocation.
#[derive(Debug, Clone, Copy)]
pub struct Buf {
    data: [f64; MAX_NV],
    len: usize,
}

impl Buf {
    /// The numbers.
    #[must_use]
    pub fn as_slice(&self) -> &[f64] {
        &self.data[..self.len]
    }

    /// As a fixed-capacity joint vector.
    #[must_use]
    pub fn joint(&self) -> JointVector {
        let mut v = JointVector::zeros();
        v.as_mut_slice()[..self.len].copy_from_slice(self.as_slice());
        v
    }
}

fn dtype_error(name: &str, got: &str) -> PyErr {
    raise(
        "DtypeError",
        format!("`{name}` must be real numbers (a float64 numpy array or a sequence), got {got}"),
    )
}

fn shape_text(s: &[usize]) -> String {
    match s {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            s.iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// A numpy array of a real dtype as a native-endian float64 array (a converted copy for other
/// dtypes and byte orders), or an error naming `name`; `None` if `obj` is not a numpy array.
/// The result always casts to `PyArrayDyn<f64>`, so callers never convert twice.
fn as_f64_array<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
) -> PyResult<Option<Bound<'py, PyArrayDyn<f64>>>> {
    let Ok(arr) = obj.cast::<PyUntypedArray>() else {
        return Ok(None);
    };
    if let Ok(native) = arr.cast::<PyArrayDyn<f64>>() {
        return Ok(Some(native.clone()));
    }
    let kind = arr.dtype().kind();
    if !matches!(kind, b'f' | b'i' | b'u') {
        return Err(dtype_error(
            name,
            &format!("an array of dtype {}", arr.dtype().str()?),
        ));
    }
    // `float64` is native-endian: this also byte-swaps `>f8`/`<f8` arrays of the other order.
    let converted = arr.call_method1("astype", ("float64",))?;
    converted
        .cast_into::<PyArrayDyn<f64>>()
        .map(Some)
        .map_err(|_| dtype_error(name, "an array numpy cannot convert to native float64"))
}

/// A 1-D argument of `expected` entries (any length up to `MAX_NV` if `None`).
pub fn vector(obj: &Bound<'_, PyAny>, name: &str, expected: Option<usize>) -> PyResult<Buf> {
    let mut buf = Buf {
        data: [0.0; MAX_NV],
        len: 0,
    };
    let check = |n: usize| -> PyResult<()> {
        match expected {
            Some(e) if e != n => Err(shape(format!(
                "`{name}` must have shape ({e},), got ({n},)"
            ))),
            _ if n > MAX_NV => Err(shape(format!(
                "`{name}` has {n} entries, more than the {MAX_NV} supported"
            ))),
            _ => Ok(()),
        }
    };
    if let Some(arr) = as_f64_array(obj, name)? {
        if arr.ndim() != 1 {
            let want = expected.map_or("(n,)".to_string(), |e| format!("({e},)"));
            return Err(shape(format!(
                "`{name}` must have shape {want}, got {}",
                shape_text(arr.shape())
            )));
        }
        // SAFETY: the GIL is held and the numbers are copied out before any Python code can
        // run, so nothing can mutate or free the buffer meanwhile; no numpy borrow is needed.
        // `as_array` handles any strides (negative too) and read-only arrays.
        let view = unsafe { arr.as_array() };
        check(view.len())?;
        for (d, s) in buf.data.iter_mut().zip(view.iter()) {
            *d = *s;
        }
        buf.len = view.len();
        return Ok(buf);
    }
    if obj.is_instance_of::<pyo3::types::PyString>() || obj.is_instance_of::<pyo3::types::PyBytes>()
    {
        return Err(dtype_error(name, "a string"));
    }
    let v: Vec<f64> = obj.extract().map_err(|_| {
        dtype_error(
            name,
            &obj.get_type()
                .name()
                .map_or_else(|_| "?".into(), |n| n.to_string()),
        )
    })?;
    check(v.len())?;
    buf.data[..v.len()].copy_from_slice(&v);
    buf.len = v.len();
    Ok(buf)
}

/// A fixed-size vector.
pub fn vec_n<const N: usize>(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<SMatrix<f64, N, 1>> {
    let b = vector(obj, name, Some(N))?;
    Ok(SMatrix::<f64, N, 1>::from_column_slice(b.as_slice()))
}

/// A `rows × cols` matrix argument.
pub fn matrix<const R: usize, const C: usize>(
    obj: &Bound<'_, PyAny>,
    name: &str,
) -> PyResult<SMatrix<f64, R, C>> {
    let bad = |got: String| shape(format!("`{name}` must have shape ({R}, {C}), got {got}"));
    if let Some(arr) = as_f64_array(obj, name)? {
        if arr.ndim() != 2 || arr.shape() != [R, C] {
            return Err(bad(shape_text(arr.shape())));
        }
        // SAFETY: as in `vector`: copied out under the GIL.
        let view = unsafe { arr.as_array() };
        return Ok(SMatrix::<f64, R, C>::from_fn(|i, j| view[[i, j]]));
    }
    let rows: Vec<Vec<f64>> = obj
        .extract()
        .map_err(|_| dtype_error(name, "something that is not a 2-D array of numbers"))?;
    if rows.len() != R || rows.iter().any(|r| r.len() != C) {
        return Err(bad(format!(
            "{} rows of lengths {:?}",
            rows.len(),
            rows.iter().map(Vec::len).collect::<Vec<_>>()
        )));
    }
    Ok(SMatrix::<f64, R, C>::from_fn(|i, j| rows[i][j]))
}

/// A homogeneous transform `(4, 4)` as an isometry; the rotation block must be orthonormal to
/// 1e-6 and the last row `[0, 0, 0, 1]`.
pub fn pose(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Isometry3<f64>> {
    let m = matrix::<4, 4>(obj, name)?;
    if !m.iter().all(|x| x.is_finite()) {
        return Err(raise(
            "NonFiniteError",
            format!("`{name}` contains NaN or infinity"),
        ));
    }
    let r: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into_owned();
    let ortho = (r.transpose() * r - Matrix3::identity()).amax();
    let last =
        (m[(3, 0)].abs() + m[(3, 1)].abs() + m[(3, 2)].abs() + (m[(3, 3)] - 1.0).abs()) > 1e-9;
    if ortho.is_nan() || ortho > 1e-6 || r.determinant() < 0.0 || last {
        return Err(raise(
            "ParameterError",
            format!("`{name}` must be a homogeneous transform: orthonormal rotation block with det +1 and last row [0, 0, 0, 1] (|RᵀR − I| = {ortho:.2e})"),
        ));
    }
    let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix(&r));
    Ok(Isometry3::from_parts(
        Translation3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]),
        rot,
    ))
}

/// A reference pose `(4, 4)`: as [`pose`], but NaN/∞ entries pass through (as a pose with a
/// non-finite translation), so that the law's non-finite policy — the same for every input —
/// decides what happens, not the conversion.
pub fn reference_pose(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Isometry3<f64>> {
    let m = matrix::<4, 4>(obj, name)?;
    if m.iter().all(|x| x.is_finite()) {
        return pose(obj, name);
    }
    Ok(Isometry3::translation(f64::NAN, f64::NAN, f64::NAN))
}

/// An `N`-vector argument given as a scalar (repeated) or `(N,)`.
pub fn scalar_or_vec<const N: usize>(
    obj: &Bound<'_, PyAny>,
    name: &str,
) -> PyResult<SMatrix<f64, N, 1>> {
    if let Ok(k) = obj.extract::<f64>() {
        return Ok(SMatrix::<f64, N, 1>::repeat(k));
    }
    vec_n::<N>(obj, name)
}

/// An `N × N` stiffness- or damping-like argument: a scalar (isotropic), an `(N,)` diagonal
/// or an `(N, N)` matrix.
pub fn square_or_diag<const N: usize>(
    obj: &Bound<'_, PyAny>,
    name: &str,
) -> PyResult<SMatrix<f64, N, N>> {
    if let Ok(k) = obj.extract::<f64>() {
        return Ok(SMatrix::<f64, N, N>::identity() * k);
    }
    let ndim = obj.cast::<PyUntypedArray>().map(|a| a.ndim()).ok();
    let nested = obj.extract::<Vec<Vec<f64>>>().is_ok();
    if ndim == Some(2) || (ndim.is_none() && nested) {
        return matrix::<N, N>(obj, name);
    }
    Ok(SMatrix::<f64, N, N>::from_diagonal(&vec_n::<N>(obj, name)?))
}

/// A per-joint argument: a scalar for every joint or `(nv,)`.
pub fn per_joint(obj: &Bound<'_, PyAny>, name: &str, nv: usize) -> PyResult<Buf> {
    match obj.extract::<f64>() {
        Ok(k) => Ok(filled(nv, k)),
        Err(_) => vector(obj, name, Some(nv)),
    }
}

/// `nv` copies of `value` (`nv ≤ MAX_NV`).
fn filled(nv: usize, value: f64) -> Buf {
    let mut b = Buf {
        data: [0.0; MAX_NV],
        len: nv.min(MAX_NV),
    };
    b.data[..b.len].fill(value);
    b
}

/// [`per_joint`], or `default` on every joint when `None`.
pub fn per_joint_or(
    obj: Option<&Bound<'_, PyAny>>,
    name: &str,
    nv: usize,
    default: f64,
) -> PyResult<Buf> {
    obj.map_or_else(|| Ok(filled(nv, default)), |o| per_joint(o, name, nv))
}

/// A new 1-D array.
pub fn out_vec<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

/// A new `(6,)` array.
pub fn out6<'py>(py: Python<'py>, v: &Vector6) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v.as_slice())
}

/// A new `(3,)` array.
pub fn out3<'py>(py: Python<'py>, v: &Vector3<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v.as_slice())
}

/// A new `rows × cols` C-ordered array from `f(i, j)`, allocated by numpy and filled in place.
pub fn out_mat<'py>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    f: impl Fn(usize, usize) -> f64,
) -> Bound<'py, PyArray2<f64>> {
    // SAFETY: a fresh C-contiguous array that no one else has seen; every element is written
    // before it is returned.
    unsafe {
        let a = PyArray2::<f64>::new(py, [rows, cols], false);
        if let Ok(s) = a.as_slice_mut() {
            for i in 0..rows {
                for j in 0..cols {
                    s[i * cols + j] = f(i, j);
                }
            }
            return a;
        }
    }
    Array2::from_shape_fn((rows, cols), |(i, j)| f(i, j)).into_pyarray(py)
}

/// A new `(4, 4)` homogeneous transform.
pub fn out_pose<'py>(py: Python<'py>, x: &Isometry3<f64>) -> Bound<'py, PyArray2<f64>> {
    let m = x.to_homogeneous();
    out_mat(py, 4, 4, |i, j| m[(i, j)])
}
