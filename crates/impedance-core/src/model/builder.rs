//! Programmatic model construction.

use super::frame::{Frame, FrameId, FrameKind};
use super::inertia::Inertia;
use super::joint::{AxisKind, Joint, JointKind, JointLimits};
use super::pose::Pose;
use super::Model;
use crate::error::{Error, Result};
use crate::name::Name;
use crate::store::Store;
use crate::{MAX_FRAMES, MAX_NV};
use nalgebra::{Isometry3, Vector3};

/// Builds a [`Model`] joint by joint.
///
/// Joints may be added in any order as long as a joint's parent was added before it; `build`
/// puts them in depth-first order (children in the order they were added). Body frames are
/// created for every joint (named after its link, by default the joint name).
#[derive(Clone)]
pub struct ModelBuilder {
    name: Name,
    root: Name,
    nv: usize,
    joints: Store<[Joint; MAX_NV]>,
    nextra: usize,
    extra: Store<[Frame; MAX_FRAMES]>,
    gravity: Vector3<f64>,
    ee: Option<Name>,
}

fn name(s: &str) -> Result<Name> {
    Name::new(s).ok_or(Error::NameTooLong {
        name: Name::truncated(s),
    })
}

impl ModelBuilder {
    /// A parent joint index that exists (`None`: the root).
    fn check_parent(&self, parent: Option<usize>) -> Result<()> {
        match parent {
            Some(p) if p >= self.nv => Err(Error::InvalidIndex {
                what: "parent joint",
                index: p,
                count: self.nv,
            }),
            _ => Ok(()),
        }
    }

    /// An empty model called `robot_name` whose root frame is called `"base"`.
    #[must_use]
    pub fn new(robot_name: &str) -> Self {
        ModelBuilder {
            name: Name::truncated(robot_name),
            root: Name::new("base").unwrap_or_default(),
            nv: 0,
            joints: Store::new(core::array::from_fn(|_| Joint::default())),
            nextra: 0,
            extra: Store::new(core::array::from_fn(|_| Frame::default())),
            gravity: Vector3::new(0.0, 0.0, -9.81),
            ee: None,
        }
    }

    /// Name of the fixed root frame (the URDF root link).
    ///
    /// # Errors
    /// [`Error::NameTooLong`].
    pub fn set_root_name(&mut self, root: &str) -> Result<()> {
        self.root = name(root)?;
        Ok(())
    }

    /// Add a one-DOF joint whose body frame sits at `placement` in the parent body's frame
    /// at `q = 0` and moves about/along `axis` (given in the joint frame; normalised here).
    /// `parent` is the index returned for the parent joint, `None` for the fixed root.
    /// Returns the joint's index *in insertion order* (used by the other setters).
    ///
    /// # Errors
    /// [`Error::CapacityExceeded`], [`Error::InvalidIndex`] for an unknown parent,
    /// [`Error::InvalidAxis`], [`Error::NonFinite`], [`Error::NameTooLong`].
    pub fn add_joint(
        &mut self,
        joint_name: &str,
        parent: Option<usize>,
        kind: JointKind,
        axis: Vector3<f64>,
        placement: Isometry3<f64>,
    ) -> Result<usize> {
        if self.nv == MAX_NV {
            return Err(Error::CapacityExceeded {
                what: "joints",
                capacity: MAX_NV,
            });
        }
        let n = name(joint_name)?;
        self.check_parent(parent)?;
        let norm = axis.norm();
        if !norm.is_finite() || norm < 1e-12 {
            return Err(Error::InvalidAxis { joint: n });
        }
        let pose = Pose::from_isometry(&placement);
        if !pose.r.iter().chain(pose.p.iter()).all(|x| x.is_finite()) {
            return Err(Error::NonFinite {
                what: "joint placement",
            });
        }
        let axis = axis / norm;
        let (axis_kind, axis_sign) = Joint::classify_axis(&axis);
        self.joints[self.nv] = Joint {
            name: n,
            link: n,
            parent,
            kind,
            axis,
            axis_kind,
            axis_sign,
            placement: pose,
            ..Joint::default()
        };
        self.nv += 1;
        Ok(self.nv - 1)
    }

    fn joint_mut(&mut self, j: usize) -> Result<&mut Joint> {
        let count = self.nv;
        self.joints[..count].get_mut(j).ok_or(Error::InvalidIndex {
            what: "joint",
            index: j,
            count,
        })
    }

    /// Name the link (body frame) moved by joint `j` (default: the joint's name).
    ///
    /// # Errors
    /// [`Error::InvalidIndex`], [`Error::NameTooLong`].
    pub fn set_link_name(&mut self, j: usize, link: &str) -> Result<()> {
        let n = name(link)?;
        self.joint_mut(j)?.link = n;
        Ok(())
    }

    /// Inertia of the body moved by joint `j`, in its body frame (replaces earlier values).
    ///
    /// # Errors
    /// [`Error::InvalidIndex`].
    pub fn set_inertia(&mut self, j: usize, inertia: Inertia) -> Result<()> {
        self.joint_mut(j)?.inertia = inertia;
        Ok(())
    }

    /// Weld a body with `inertia` (in its own frame, placed at `x_bl` in the frame of body
    /// `parent`) to that body; its mass is merged. Welding to the root (`None`) is a no-op
    /// for the dynamics.
    ///
    /// # Errors
    /// [`Error::InvalidIndex`].
    pub fn add_welded_inertia(
        &mut self,
        parent: Option<usize>,
        x_bl: &Isometry3<f64>,
        inertia: &Inertia,
    ) -> Result<()> {
        if let Some(p) = parent {
            let link = Inertia::new(inertia.mass, inertia.com, inertia.rotational)
                .map_err(|e| e.for_link(self.joints.get(p).map(|j| j.link).unwrap_or_default()))?;
            let moved = link.transformed(&Pose::from_isometry(x_bl));
            let j = self.joint_mut(p)?;
            j.inertia = j.inertia.merged(&moved);
        }
        Ok(())
    }

    /// Position, velocity and effort limits of joint `j`.
    ///
    /// # Errors
    /// [`Error::InvalidIndex`], [`Error::InvalidLimits`] (lower > upper, NaN, negative
    /// velocity or effort).
    pub fn set_limits(&mut self, j: usize, limits: JointLimits) -> Result<()> {
        let joint = self.joint_mut(j)?;
        let bad = |x: f64| x.is_nan();
        if bad(limits.lower)
            || bad(limits.upper)
            || bad(limits.velocity)
            || bad(limits.effort)
            || limits.lower > limits.upper
            || limits.velocity < 0.0
            || limits.effort < 0.0
        {
            return Err(Error::InvalidLimits { joint: joint.name });
        }
        joint.limits = limits;
        Ok(())
    }

    /// Viscous damping [N·m·s/rad] and Coulomb friction [N·m] of joint `j`.
    ///
    /// # Errors
    /// [`Error::InvalidIndex`], [`Error::InvalidParameter`] for negative or non-finite values.
    pub fn set_dynamics(&mut self, j: usize, damping: f64, friction: f64) -> Result<()> {
        if !(damping.is_finite() && friction.is_finite() && damping >= 0.0 && friction >= 0.0) {
            return Err(Error::InvalidParameter {
                what: "joint dynamics",
                reason: "damping and friction must be finite and non-negative",
            });
        }
        let joint = self.joint_mut(j)?;
        joint.damping = damping;
        joint.friction = friction;
        Ok(())
    }

    /// Armature (reflected rotor inertia) of joint `j` [kg·m² or kg].
    ///
    /// # Errors
    /// [`Error::InvalidIndex`], [`Error::InvalidParameter`] for negative or non-finite values.
    pub fn set_armature(&mut self, j: usize, armature: f64) -> Result<()> {
        if !(armature.is_finite() && armature >= 0.0) {
            return Err(Error::InvalidParameter {
                what: "armature",
                reason: "must be finite and non-negative",
            });
        }
        self.joint_mut(j)?.armature = armature;
        Ok(())
    }

    /// A named frame welded to body `parent` (`None`: the root) at `placement`.
    ///
    /// # Errors
    /// [`Error::CapacityExceeded`], [`Error::InvalidIndex`], [`Error::NameTooLong`],
    /// [`Error::NonFinite`].
    pub fn add_frame(
        &mut self,
        frame_name: &str,
        parent: Option<usize>,
        placement: &Isometry3<f64>,
    ) -> Result<()> {
        // One frame per body plus the root are created at build time.
        if self.nextra + self.nv + 1 >= MAX_FRAMES {
            return Err(Error::CapacityExceeded {
                what: "frames",
                capacity: MAX_FRAMES,
            });
        }
        self.check_parent(parent)?;
        let pose = Pose::from_isometry(placement);
        if !pose.r.iter().chain(pose.p.iter()).all(|x| x.is_finite()) {
            return Err(Error::NonFinite {
                what: "frame placement",
            });
        }
        self.extra[self.nextra] = Frame {
            name: name(frame_name)?,
            parent,
            placement: pose,
            kind: FrameKind::Fixed,
        };
        self.nextra += 1;
        Ok(())
    }

    /// Gravity in the root frame [m/s²].
    pub fn set_gravity(&mut self, g: Vector3<f64>) {
        self.gravity = g;
    }

    /// The default end-effector frame (checked by `build`). Without it, `build` picks the
    /// frame named `"ee"` if there is one, else the last frame.
    ///
    /// # Errors
    /// [`Error::NameTooLong`].
    pub fn set_ee_frame(&mut self, frame_name: &str) -> Result<()> {
        self.ee = Some(name(frame_name)?);
        Ok(())
    }

    /// Depth-first order of the joints: `order\[k\]` is the insertion index of the k-th body.
    fn depth_first(&self) -> ([usize; MAX_NV], usize) {
        let mut order = [0usize; MAX_NV];
        let mut len = 0;
        // Explicit stack; children are pushed in reverse so they pop in insertion order.
        let mut stack = [0usize; MAX_NV];
        let mut top = 0;
        for root in (0..self.nv)
            .rev()
            .filter(|&i| self.joints[i].parent.is_none())
        {
            stack[top] = root;
            top += 1;
        }
        while top > 0 {
            top -= 1;
            let i = stack[top];
            order[len] = i;
            len += 1;
            for c in (0..self.nv)
                .rev()
                .filter(|&c| self.joints[c].parent == Some(i))
            {
                stack[top] = c;
                top += 1;
            }
        }
        (order, len)
    }

    /// Finish the model.
    ///
    /// # Errors
    /// [`Error::DuplicateName`], [`Error::UnknownFrame`] for an unknown end-effector name,
    /// [`Error::CapacityExceeded`] for too many frames, inertia errors,
    /// [`Error::OutOfRange`] for a number beyond [`bounds`](super::bounds).
    pub fn build(&self) -> Result<Model> {
        let nv = self.nv;
        let (order, len) = self.depth_first();
        debug_assert_eq!(len, nv, "every joint descends from the root");
        let mut new_index = [0usize; MAX_NV];
        for (k, &old) in order[..nv].iter().enumerate() {
            new_index[old] = k;
        }
        let mut joints: Store<[Joint; MAX_NV]> =
            Store::new(core::array::from_fn(|_| Joint::default()));
        for (k, &old) in order[..nv].iter().enumerate() {
            let mut j = self.joints[old];
            j.parent = j.parent.map(|p| new_index[p]);
            let ine = j.inertia;
            j.set_inertia(
                Inertia::new(ine.mass, ine.com, ine.rotational).map_err(|e| e.for_link(j.link))?,
            );
            super::bounds::check_joint(&j)?;
            joints[k] = j;
        }
        // Subtree ranges: in depth-first order a subtree is contiguous.
        for k in (0..nv).rev() {
            let mut end = k + 1;
            while end < nv && joints[end].parent.is_some_and(|p| p >= k && p < end) {
                end = joints[end].subtree_end.max(end + 1);
            }
            joints[k].subtree_end = end;
        }
        for a in 0..nv {
            for b in a + 1..nv {
                if joints[a].name == joints[b].name {
                    return Err(Error::DuplicateName {
                        name: joints[a].name,
                    });
                }
            }
        }
        for f in &self.extra[..self.nextra] {
            super::bounds::check_frame(f)?;
        }
        // Frames: root, root-welded frames, then each body and the frames welded to it.
        let total = 1 + nv + self.nextra;
        if total > MAX_FRAMES {
            return Err(Error::CapacityExceeded {
                what: "frames",
                capacity: MAX_FRAMES,
            });
        }
        let mut frames: Store<[Frame; MAX_FRAMES]> =
            Store::new(core::array::from_fn(|_| Frame::default()));
        frames[0] = Frame {
            name: self.root,
            parent: None,
            placement: Pose::IDENTITY,
            kind: FrameKind::Root,
        };
        let mut nf = 1;
        let push_welded =
            |frames: &mut [Frame; MAX_FRAMES], nf: &mut usize, parent: Option<usize>| {
                for f in self.extra[..self.nextra]
                    .iter()
                    .filter(|f| f.parent == parent)
                {
                    frames[*nf] = Frame {
                        parent: parent.map(|p| new_index[p]),
                        ..*f
                    };
                    *nf += 1;
                }
            };
        push_welded(&mut frames, &mut nf, None);
        for (k, &old) in order[..nv].iter().enumerate() {
            frames[nf] = Frame {
                name: joints[k].link,
                parent: Some(k),
                placement: Pose::IDENTITY,
                kind: FrameKind::Body,
            };
            nf += 1;
            push_welded(&mut frames, &mut nf, Some(old));
        }
        for a in 0..nf {
            for b in a + 1..nf {
                if frames[a].name == frames[b].name {
                    return Err(Error::DuplicateName {
                        name: frames[a].name,
                    });
                }
            }
        }
        let find = |n: &str| frames[..nf].iter().position(|f| f.name == n);
        let ee = match &self.ee {
            Some(n) => find(n.as_str()).ok_or(Error::UnknownFrame { name: *n })?,
            None => find("ee").unwrap_or(nf - 1),
        };
        if !self.gravity.iter().all(|x| x.is_finite()) {
            return Err(Error::NonFinite { what: "gravity" });
        }
        super::bounds::check_gravity(&self.gravity)?;
        let prismatic = joints[..nv].iter().any(|j| j.kind == JointKind::Prismatic);
        let chain = (0..nv).all(|i| joints[i].parent == i.checked_sub(1));
        let z_chain = chain
            && joints[..nv].iter().all(|j| {
                j.kind != JointKind::Prismatic && j.axis_kind == AxisKind::Z && j.axis_sign == 1.0
            });
        let mut model = Model {
            name: self.name,
            nv,
            joints,
            nframes: nf,
            frames,
            gravity: self.gravity,
            ee_frame: FrameId(ee),
            fingerprint: 0,
            payload: None,
            inertia_key: 0,
            prismatic,
            chain,
            z_chain,
        };
        model.fingerprint = model.compute_fingerprint();
        Ok(model)
    }
}
