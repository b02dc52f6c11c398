//! `impedance_control.Model`: an immutable robot model with its own reusable workspace.

use crate::convert::{out6, out_mat, out_pose, out_vec, vec_n, vector};
use crate::errors::{parameter, shape, IntoPy};
use impedance_core::model::{DhJoint, DhRow, Inertia};
use impedance_core::{Data, Jacobian, Model, ReferenceFrame};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use std::path::PathBuf;

/// A robot model (URDF, modified DH or one of our built-in robots) and its workspace.
///
/// Every method takes joint positions `q` of shape `(nv,)` [rad or m] and returns new numpy
/// arrays (copies). Spatial 6-vectors are linear first: `[v; ω]`, `[f; τ]`.
#[pyclass(name = "Model", module = "impedance_control._impedance")]
pub struct PyModel {
    pub(crate) model: Model,
    pub(crate) data: Data,
}

impl PyModel {
    pub(crate) fn wrap(model: Model) -> Self {
        let data = Data::new(&model);
        PyModel { model, data }
    }

    /// A frame given as a name or an index; the end-effector frame for `None`.
    fn q(&self, q: &Bound<'_, PyAny>, name: &str) -> PyResult<crate::convert::Buf> {
        vector(q, name, Some(self.model.nv()))
    }
}

pub(crate) fn reference_of(reference: &str) -> PyResult<ReferenceFrame> {
    match reference {
        "world_aligned" | "local_world_aligned" => Ok(ReferenceFrame::WorldAligned),
        "local" => Ok(ReferenceFrame::Local),
        other => Err(parameter(format!(
            "`reference` must be \"world_aligned\" or \"local\", got {other:?}"
        ))),
    }
}

#[pymethods]
impl PyModel {
    /// Attach a `Payload` (`None`: remove it); every algorithm sees it (its weight leaves
    /// `gravity` if the firmware compensates it).
    #[pyo3(signature = (payload))]
    fn set_payload(
        &mut self,
        py: Python<'_>,
        #[pyo3(from_py_with = crate::control::runtime::payload_arg)] payload: Option<
            PyRef<'_, crate::control::runtime::PyPayload>,
        >,
    ) -> PyResult<()> {
        crate::control::runtime::set_payload(py, &mut self.model, payload)
    }

    /// Load a URDF file. `ee_frame` names the end-effector frame (default: `ee` if present,
    /// else the last frame of the deepest chain).
    #[staticmethod]
    #[pyo3(signature = (path, *, ee_frame=None))]
    fn from_urdf(path: PathBuf, ee_frame: Option<&str>) -> PyResult<Self> {
        Ok(Self::wrap(
            Model::from_urdf_file(&path, ee_frame).map_err(crate::errors::urdf)?,
        ))
    }

    /// Parse URDF text.
    #[staticmethod]
    #[pyo3(signature = (xml, *, ee_frame=None))]
    fn from_urdf_string(xml: &str, ee_frame: Option<&str>) -> PyResult<Self> {
        Ok(Self::wrap(
            Model::from_urdf_str(xml, ee_frame).map_err(crate::errors::urdf)?,
        ))
    }

    /// One of our robots (`impedance_control.robots()` lists them), loaded from the URDF embedded in
    /// the extension.
    #[staticmethod]
    #[pyo3(signature = (name, *, ee_frame=None))]
    fn builtin(name: &str, ee_frame: Option<&str>) -> PyResult<Self> {
        let xml = impedance_sim::robots::urdf(name).py()?;
        Ok(Self::wrap(
            Model::from_urdf_str(xml, ee_frame.or(Some("ee"))).py()?,
        ))
    }

    /// A serial chain from a modified-DH table (Craig; paper S2 eq. 1).
    ///
    /// `rows`: `(n, 4)` of `[α_{i−1}, a_{i−1}, d_i, θ_i]` [rad, m]; `joints`: one letter per row,
    /// `R` revolute, `P` prismatic, `F` fixed (default all `R`); `masses`: `(m,)` [kg] for the
    /// m moving rows; `coms`: `(m, 3)` [m] in each DH frame (default zeros); `inertias`:
    /// `(m, 3, 3)` [kg·m²] about the centre of mass (default zeros).
    #[staticmethod]
    #[pyo3(signature = (rows, *, masses, joints=None, coms=None, inertias=None, name="dh_arm"))]
    fn from_dh(
        rows: &Bound<'_, PyAny>,
        masses: &Bound<'_, PyAny>,
        joints: Option<&str>,
        coms: Option<&Bound<'_, PyAny>>,
        inertias: Option<&Bound<'_, PyAny>>,
        name: &str,
    ) -> PyResult<Self> {
        let table: Vec<Vec<f64>> = rows
            .extract()
            .map_err(|_| shape("`rows` must have shape (n, 4)"))?;
        if table.is_empty() || table.iter().any(|r| r.len() != 4) {
            return Err(shape(
                "`rows` must have shape (n, 4): [alpha, a, d, theta] per row",
            ));
        }
        let kinds: Vec<char> =
            joints.map_or_else(|| vec!['R'; table.len()], |s| s.chars().collect());
        if kinds.len() != table.len() {
            return Err(shape(format!(
                "`joints` has {} letters for {} rows",
                kinds.len(),
                table.len()
            )));
        }
        let mut dh = Vec::with_capacity(table.len());
        for (r, k) in table.iter().zip(&kinds) {
            let joint = match k.to_ascii_uppercase() {
                'R' => DhJoint::Revolute,
                'P' => DhJoint::Prismatic,
                'F' => DhJoint::Fixed,
                other => return Err(parameter(format!("joint letter {other:?}: use R, P or F"))),
            };
            dh.push(DhRow {
                alpha: r[0],
                a: r[1],
                d: r[2],
                theta: r[3],
                joint,
            });
        }
        let moving = dh.iter().filter(|r| r.joint != DhJoint::Fixed).count();
        if moving > impedance_core::MAX_NV {
            return Err(crate::errors::core(
                impedance_core::Error::CapacityExceeded {
                    what: "joints",
                    capacity: impedance_core::MAX_NV,
                },
            ));
        }
        let m = vector(masses, "masses", Some(moving))?;
        let coms: Vec<Vec<f64>> = match coms {
            Some(c) => c
                .extract()
                .map_err(|_| shape(format!("`coms` must have shape ({moving}, 3)")))?,
            None => vec![vec![0.0; 3]; moving],
        };
        let rot: Vec<Vec<Vec<f64>>> = match inertias {
            Some(i) => i
                .extract()
                .map_err(|_| shape(format!("`inertias` must have shape ({moving}, 3, 3)")))?,
            None => vec![vec![vec![0.0; 3]; 3]; moving],
        };
        if coms.len() != moving || coms.iter().any(|c| c.len() != 3) {
            return Err(shape(format!("`coms` must have shape ({moving}, 3)")));
        }
        if rot.len() != moving
            || rot
                .iter()
                .any(|r| r.len() != 3 || r.iter().any(|x| x.len() != 3))
        {
            return Err(shape(format!(
                "`inertias` must have shape ({moving}, 3, 3)"
            )));
        }
        // Rows (1-based, as the links are named) of the moving links.
        let rows_of_links = dh
            .iter()
            .enumerate()
            .filter(|(_, r)| r.joint != DhJoint::Fixed)
            .map(|(i, _)| i + 1);
        let mut ines = Vec::with_capacity(moving);
        for (k, row) in rows_of_links.enumerate() {
            let c = nalgebra::Vector3::new(coms[k][0], coms[k][1], coms[k][2]);
            let i = nalgebra::Matrix3::from_fn(|a, b| rot[k][a][b]);
            let link = impedance_core::Name::truncated(&format!("link_{row}"));
            ines.push(
                Inertia::new(m.as_slice()[k], c, i)
                    .map_err(|e| crate::errors::core(e.for_link(link)))?,
            );
        }
        Ok(Self::wrap(Model::from_modified_dh(name, &dh, &ines).py()?))
    }

    /// The same robot with another end-effector frame.
    fn with_ee_frame(&self, name: &str) -> PyResult<Self> {
        Ok(Self::wrap(self.model.with_ee_frame(name).py()?))
    }

    /// The same robot with armature (reflected rotor inertia) `(nv,)` [kg·m²].
    fn with_armature(&self, armature: &Bound<'_, PyAny>) -> PyResult<Self> {
        let a = self.q(armature, "armature")?;
        Ok(Self::wrap(self.model.with_armature(a.as_slice()).py()?))
    }

    /// The same robot under another gravity `(3,)` [m/s²] (root axes).
    fn with_gravity(&self, g: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(Self::wrap(
            self.model.with_gravity(vec_n::<3>(g, "g")?).py()?,
        ))
    }

    /// Robot name.
    #[getter]
    fn name(&self) -> &str {
        self.model.name()
    }

    /// Number of joints (velocity dimension).
    #[getter]
    fn nv(&self) -> usize {
        self.model.nv()
    }

    /// Joint names, in tree order.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        owned(&self.model.joint_names())
    }

    /// Frame names (links, fixed children, the end effector).
    #[getter]
    fn frame_names(&self) -> Vec<String> {
        owned(&self.model.frame_names())
    }

    /// Name of the end-effector frame.
    #[getter]
    fn ee_frame(&self) -> PyResult<String> {
        Ok(self
            .model
            .frame(self.model.ee_frame())
            .py()?
            .name()
            .to_string())
    }

    /// Lower joint limits `(nv,)` (−inf where none).
    #[getter]
    fn lower<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.per_joint(py, &self.model.lower_limits())
    }

    /// Upper joint limits `(nv,)` (+inf where none).
    #[getter]
    fn upper<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.per_joint(py, &self.model.upper_limits())
    }

    /// Effort limits `(nv,)` [N·m or N] (+inf where none).
    #[getter]
    fn effort_limit<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.per_joint(py, &self.model.effort_limits())
    }

    /// Velocity limits `(nv,)` [rad/s or m/s] (+inf where none).
    #[getter]
    fn velocity_limit<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.per_joint(py, &self.model.velocity_limits())
    }

    /// Armature per joint `(nv,)` [kg·m²].
    #[getter]
    fn armature<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.per_joint(py, &self.model.armature())
    }

    /// Total mass of the moving links [kg].
    #[getter]
    fn total_mass(&self) -> f64 {
        self.model.total_mass()
    }

    /// Gravity acceleration `(3,)` [m/s²] in root axes.
    #[getter]
    fn gravity_vector<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        crate::convert::out3(py, &self.model.gravity())
    }

    /// Pose `X_WF` `(4, 4)` of `frame` (name or index; default the end effector).
    #[pyo3(signature = (q, frame=None))]
    fn forward_kinematics<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.q(q, "q")?;
        let f = crate::args::frame(&self.model, frame)?;
        let x =
            impedance_core::frame_placement(&self.model, &mut self.data, q.as_slice(), f).py()?;
        Ok(out_pose(py, &x))
    }

    /// Frame Jacobian `(6, nv)`, linear rows first; `reference` is `"world_aligned"` (origin of
    /// the frame, world axes: Pinocchio's LOCAL_WORLD_ALIGNED) or `"local"` (frame axes).
    #[pyo3(signature = (q, frame=None, reference="world_aligned"))]
    fn jacobian<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: Option<&Bound<'py, PyAny>>,
        reference: &str,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.q(q, "q")?;
        let f = crate::args::frame(&self.model, frame)?;
        let mut jac = Jacobian::zeros();
        impedance_core::frame_jacobian(
            &self.model,
            &mut self.data,
            q.as_slice(),
            f,
            reference_of(reference)?,
            &mut jac,
        )
        .py()?;
        Ok(out_mat(py, 6, self.model.nv(), |i, j| jac[(i, j)]))
    }

    /// `J̇ q̇` `(6,)`, linear first: for `"world_aligned"` the classical acceleration of the
    /// frame origin and the angular acceleration at `q̈ = 0` (world axes); for `"local"`
    /// `d/dt(J_local) q̇`, i.e. `R_WFᵀ (a − ω × v; α)`.
    #[pyo3(signature = (q, qd, frame=None, reference="world_aligned"))]
    fn jacobian_dot_times_v<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        frame: Option<&Bound<'py, PyAny>>,
        reference: &str,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, qd) = (self.q(q, "q")?, self.q(qd, "qd")?);
        let f = crate::args::frame(&self.model, frame)?;
        let a = impedance_core::frame_jacobian_dot_times_v(
            &self.model,
            &mut self.data,
            q.as_slice(),
            qd.as_slice(),
            f,
            reference_of(reference)?,
        )
        .py()?;
        Ok(out6(py, &a))
    }

    /// Gravity torques `g(q)` `(nv,)` [N·m or N].
    fn gravity<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = self.q(q, "q")?;
        Ok(out_vec(
            py,
            impedance_core::gravity(&self.model, &mut self.data, q.as_slice()).py()?,
        ))
    }

    /// Inverse dynamics `τ = M q̈ + C q̇ + g` `(nv,)` (RNEA).
    fn rnea<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, qd, qdd) = (self.q(q, "q")?, self.q(qd, "qd")?, self.q(qdd, "qdd")?);
        Ok(out_vec(
            py,
            impedance_core::rnea(
                &self.model,
                &mut self.data,
                q.as_slice(),
                qd.as_slice(),
                qdd.as_slice(),
            )
            .py()?,
        ))
    }

    /// Coriolis and centrifugal torques `C(q, q̇) q̇` `(nv,)`.
    fn coriolis<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, qd) = (self.q(q, "q")?, self.q(qd, "qd")?);
        Ok(out_vec(
            py,
            impedance_core::coriolis(&self.model, &mut self.data, q.as_slice(), qd.as_slice())
                .py()?,
        ))
    }

    /// Coriolis matrix `C(q, q̇)` `(nv, nv)` with `Ṁ − 2C` skew-symmetric (Pinocchio's).
    fn coriolis_matrix<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (q, qd) = (self.q(q, "q")?, self.q(qd, "qd")?);
        let nv = self.model.nv();
        let c = impedance_core::coriolis_matrix(
            &self.model,
            &mut self.data,
            q.as_slice(),
            qd.as_slice(),
        )
        .py()?;
        Ok(out_mat(py, nv, nv, |i, j| c[(i, j)]))
    }

    /// Joint-space mass matrix `M(q)` `(nv, nv)`, symmetric (CRBA; armature included).
    fn mass_matrix<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.q(q, "q")?;
        let nv = self.model.nv();
        let m = impedance_core::crba(&self.model, &mut self.data, q.as_slice()).py()?;
        Ok(out_mat(py, nv, nv, |i, j| m[(i, j)]))
    }

    /// Forward dynamics `q̈ = M⁻¹ (τ − C q̇ − g)` `(nv,)`.
    fn forward_dynamics<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, qd, tau) = (self.q(q, "q")?, self.q(qd, "qd")?, self.q(tau, "tau")?);
        Ok(out_vec(
            py,
            impedance_core::forward_dynamics(
                &self.model,
                &mut self.data,
                q.as_slice(),
                qd.as_slice(),
                tau.as_slice(),
            )
            .py()?,
        ))
    }

    /// Operational-space inertia `Λ = (J M⁻¹ Jᵀ)⁻¹` `(6, 6)` of `frame`.
    #[pyo3(signature = (q, frame=None, reference="world_aligned"))]
    fn operational_space_inertia<'py>(
        &mut self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: Option<&Bound<'py, PyAny>>,
        reference: &str,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.q(q, "q")?;
        let f = crate::args::frame(&self.model, frame)?;
        let l = impedance_core::operational_space_inertia(
            &self.model,
            &mut self.data,
            q.as_slice(),
            f,
            reference_of(reference)?,
        )
        .py()?;
        Ok(out_mat(py, 6, 6, |i, j| l[(i, j)]))
    }

    fn __repr__(&self) -> String {
        format!(
            "Model(name={:?}, nv={}, ee_frame={:?})",
            self.model.name(),
            self.model.nv(),
            self.ee_frame().unwrap_or_default()
        )
    }
}

/// The names of our built-in robots (`Model.builtin(name)`, `Sim(robot=name)`).
#[pyfunction]
pub fn robots() -> Vec<String> {
    impedance_sim::robots::ROBOTS
        .iter()
        .map(|(n, _)| (*n).to_string())
        .collect()
}

/// The ready pose `(nv,)` [rad] of built-in robot `name`: inside its joint limits, where
/// `Sim(robot=name)` starts by default.
#[pyfunction]
pub fn ready_pose<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
    let q = impedance_sim::robots::ready_pose(name).py()?;
    Ok(crate::convert::out_vec(py, q))
}

/// Names as Python strings.
fn owned(names: &[&str]) -> Vec<String> {
    names.iter().map(ToString::to_string).collect()
}

impl PyModel {
    /// The first `nv` entries of a joint-space vector, as an array.
    fn per_joint<'py>(
        &self,
        py: Python<'py>,
        v: &impedance_core::JointVector,
    ) -> Bound<'py, PyArray1<f64>> {
        out_vec(py, &v.as_slice()[..self.model.nv()])
    }
}
