//! Models from a modified (Craig) Denavit–Hartenberg table.

use super::inertia::Inertia;
use super::pose::Pose;
use super::{JointKind, Model, ModelBuilder};
use crate::error::{check_finite, Error, Result};
use crate::math;
use nalgebra::{Matrix3, Vector3};

/// What a modified-DH row's variable is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DhJoint {
    /// `θ_i = q + theta` about `z_i`.
    Revolute,
    /// `d_i = q + d` along `z_i`.
    Prismatic,
    /// No joint: the row places a fixed frame (e.g. the tool).
    Fixed,
}

/// One row of a modified-DH table (Craig): frame `i` is reached from frame `i − 1` by
/// `Rot_x(α_{i−1}) · Trans_x(a_{i−1}) · Rot_z(θ_i) · Trans_z(d_i)` (paper S2 eq. 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DhRow {
    /// `α_{i−1}` \[rad\].
    pub alpha: f64,
    /// `a_{i−1}` \[m\].
    pub a: f64,
    /// `d_i` \[m\] (offset for a prismatic row).
    pub d: f64,
    /// `θ_i` \[rad\] (offset for a revolute row).
    pub theta: f64,
    /// The joint of this row.
    pub joint: DhJoint,
}

fn rot_x(a: f64) -> Matrix3<f64> {
    let (s, c) = math::sin_cos(a);
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

fn rot_z(a: f64) -> Matrix3<f64> {
    let (s, c) = math::sin_cos(a);
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

impl DhRow {
    /// `X_{i−1,i}` with the row's variable at its offset (q = 0).
    fn placement(&self) -> Pose {
        let x = Pose {
            r: rot_x(self.alpha),
            p: Vector3::new(self.a, 0.0, 0.0),
        };
        let z = Pose {
            r: rot_z(self.theta),
            p: Vector3::new(0.0, 0.0, self.d),
        };
        x.compose(&z)
    }
}

impl Model {
    /// A serial chain from a modified-DH table.
    ///
    /// Moving rows become joints `joint_1 … joint_n` moving links `link_1 … link_n` (frame `i`
    /// of the table); fixed rows become frames `frame_i`, the last row's frame being the
    /// end-effector frame. `inertias\[k\]` is the inertia of the k-th *moving* link in its DH
    /// frame. The root frame is `base` (DH frame 0).
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] if `inertias` does not have one entry per moving row,
    /// [`Error::NonFinite`], and the errors of [`ModelBuilder`].
    pub fn from_modified_dh(name: &str, rows: &[DhRow], inertias: &[Inertia]) -> Result<Model> {
        let moving = rows.iter().filter(|r| r.joint != DhJoint::Fixed).count();
        if inertias.len() != moving {
            return Err(Error::DimensionMismatch {
                what: "inertias",
                expected: moving,
                found: inertias.len(),
            });
        }
        let mut b = ModelBuilder::new(name);
        let mut parent: Option<usize> = None;
        // Pose of the current DH frame in the last moving body's frame.
        let mut offset = Pose::IDENTITY;
        let mut buf = [0u8; 32];
        for (k, row) in rows.iter().enumerate() {
            check_finite("DH row", &[row.alpha, row.a, row.d, row.theta])?;
            let x = offset.compose(&row.placement());
            let idx = k + 1;
            match row.joint {
                DhJoint::Fixed => {
                    let n = fmt_name(&mut buf, "frame_", idx);
                    b.add_frame(n, parent, &x.to_isometry())?;
                    offset = x;
                }
                DhJoint::Revolute | DhJoint::Prismatic => {
                    let kind = if row.joint == DhJoint::Revolute {
                        JointKind::Revolute
                    } else {
                        JointKind::Prismatic
                    };
                    let j = b.add_joint(
                        fmt_name(&mut buf, "joint_", idx),
                        parent,
                        kind,
                        Vector3::z(),
                        x.to_isometry(),
                    )?;
                    let mut lbuf = [0u8; 32];
                    b.set_link_name(j, fmt_name(&mut lbuf, "link_", idx))?;
                    b.set_inertia(j, inertias[j])?;
                    parent = Some(j);
                    offset = Pose::IDENTITY;
                }
            }
        }
        b.build()
    }
}

/// `prefix` followed by the decimal `n`, in a stack buffer.
fn fmt_name<'a>(buf: &'a mut [u8; 32], prefix: &str, n: usize) -> &'a str {
    let p = prefix.as_bytes();
    buf[..p.len()].copy_from_slice(p);
    let mut digits = [0u8; 20];
    let (mut m, mut len) = (n, 0);
    loop {
        digits[len] = b'0' + (m % 10) as u8;
        len += 1;
        m /= 10;
        if m == 0 {
            break;
        }
    }
    for i in 0..len {
        buf[p.len() + i] = digits[len - 1 - i];
    }
    core::str::from_utf8(&buf[..p.len() + len]).unwrap_or("")
}
