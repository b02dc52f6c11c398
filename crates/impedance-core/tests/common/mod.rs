//! Helpers shared by impedance-core's integration tests: random models, finite differences.
#![allow(dead_code)]

use impedance_core::model::{Inertia, JointKind, JointLimits, ModelBuilder};
use impedance_core::random::SplitMix64;
use impedance_core::Model;
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use std::alloc::{GlobalAlloc, Layout, System};

/// Central-difference step on the configuration (error O(h²) ≈ 1e-12 relative).
pub const H: f64 = 1e-6;
/// Tolerance for comparisons against central differences.
pub const FD_TOL: f64 = 1e-7;

pub fn random_unit(r: &mut SplitMix64) -> Vector3<f64> {
    loop {
        let v = Vector3::new(r.normal(), r.normal(), r.normal());
        if v.norm() > 1e-3 {
            return v.normalize();
        }
    }
}

pub fn random_pose(r: &mut SplitMix64, scale: f64) -> Isometry3<f64> {
    let axis = random_unit(r);
    Isometry3::from_parts(
        Translation3::new(
            r.range(-scale, scale),
            r.range(-scale, scale),
            r.range(-scale, scale),
        ),
        UnitQuaternion::from_scaled_axis(axis * r.range(-3.0, 3.0)),
    )
}

/// A physically valid random inertia: principal moments from a random box, random axes.
pub fn random_inertia(r: &mut SplitMix64) -> Inertia {
    let m = r.range(0.2, 3.0);
    let (a, b, c) = (r.range(0.02, 0.3), r.range(0.02, 0.3), r.range(0.02, 0.3));
    let d = Vector3::new(b * b + c * c, a * a + c * c, a * a + b * b) * (m / 12.0);
    let rot =
        UnitQuaternion::from_scaled_axis(random_unit(r) * r.range(0.0, 3.0)).to_rotation_matrix();
    let i = rot.matrix() * Matrix3::from_diagonal(&d) * rot.matrix().transpose();
    let com = Vector3::new(r.range(-0.1, 0.1), r.range(-0.1, 0.1), r.range(-0.1, 0.3));
    Inertia::new(m, com, 0.5 * (i + i.transpose())).expect("valid inertia")
}

/// A random tree of `nv` joints: revolute, continuous and prismatic, unit and general axes,
/// branches, welded frames and armature. Seeded, so failures are reproducible.
pub fn random_model(seed: u64, nv: usize) -> Model {
    build_random(seed, nv, true)
}

/// A random serial chain (every joint's parent is the previous one).
pub fn random_chain(seed: u64, nv: usize) -> Model {
    build_random(seed, nv, false)
}

fn build_random(seed: u64, nv: usize, branches: bool) -> Model {
    let mut r = SplitMix64::new(seed);
    let mut b = ModelBuilder::new("random");
    let mut names = Vec::new();
    for i in 0..nv {
        let parent = if i == 0 {
            None
        } else if !branches {
            Some(i - 1)
        } else if r.uniform() < 0.1 {
            None
        } else if r.uniform() < 0.75 {
            Some(i - 1)
        } else {
            Some((r.uniform() * i as f64) as usize)
        };
        let kind = match (r.uniform() * 6.0) as u32 {
            0 => JointKind::Prismatic,
            1 => JointKind::Continuous,
            _ => JointKind::Revolute,
        };
        let axis = match (r.uniform() * 4.0) as u32 {
            0 => Vector3::x(),
            1 => -Vector3::y(),
            2 => Vector3::z(),
            _ => random_unit(&mut r),
        };
        names.push(format!("j{i}"));
        let j = b
            .add_joint(&names[i], parent, kind, axis, random_pose(&mut r, 0.3))
            .unwrap();
        b.set_inertia(j, random_inertia(&mut r)).unwrap();
        b.set_armature(j, r.range(0.0, 0.05)).unwrap();
        if kind == JointKind::Revolute {
            b.set_limits(
                j,
                JointLimits {
                    lower: -3.0,
                    upper: 3.0,
                    velocity: 2.0,
                    effort: 50.0,
                },
            )
            .unwrap();
        }
        if r.uniform() < 0.3 {
            b.add_frame(&format!("tool{i}"), Some(j), &random_pose(&mut r, 0.2))
                .unwrap();
        }
    }
    b.add_frame("ee", Some(nv - 1), &random_pose(&mut r, 0.1))
        .unwrap();
    b.build().unwrap()
}

pub fn random_q(r: &mut SplitMix64, nv: usize, lim: f64) -> Vec<f64> {
    (0..nv).map(|_| r.range(-lim, lim)).collect()
}

pub fn axpy(a: &[f64], s: f64, b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + s * y).collect()
}

pub fn max_abs(a: impl IntoIterator<Item = f64>) -> f64 {
    a.into_iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// The end effector's world-aligned Jacobian at `q` (linear first), through `frame_jacobian`.
pub fn ee_jacobian(model: &impedance_core::Model, q: &[f64]) -> impedance_core::Jacobian {
    let mut j = impedance_core::Jacobian::zeros();
    impedance_core::frame_jacobian(
        model,
        &mut impedance_core::Data::new(model),
        q,
        model.ee_frame(),
        impedance_core::ReferenceFrame::WorldAligned,
        &mut j,
    )
    .expect("the end effector's Jacobian");
    j
}

/// Our URDF robots (only with feature `urdf`).
#[cfg(feature = "urdf")]
pub fn urdf_models() -> Vec<Model> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf");
    [
        "kinova_gen3.urdf",
        "ur5.urdf",
        "kuka_iiwa14.urdf",
        "franka_panda.urdf",
        "beyhan_3dof.urdf",
    ]
    .iter()
    .map(|f| Model::from_urdf_file(dir.join(f), None).expect("our URDF loads"))
    .collect()
}

/// A global allocator that counts allocations; a test binary installs it with
/// `#[global_allocator] static GLOBAL: common::Counting = common::Counting;`.
pub struct Counting;

thread_local! {
    /// Per thread: the test harness's own thread allocates now and then while a test runs.
    static ALLOCATIONS: core::cell::Cell<usize> = const { core::cell::Cell::new(0) };
    static BYTES: core::cell::Cell<usize> = const { core::cell::Cell::new(0) };
}

/// Bytes allocated so far on the calling thread (with [`Counting`] installed).
pub fn allocated_bytes() -> usize {
    BYTES.with(core::cell::Cell::get)
}

/// Allocations so far on the calling thread (with [`Counting`] installed).
pub fn allocations() -> usize {
    ALLOCATIONS.with(core::cell::Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        let _ = BYTES.try_with(|n| n.set(n.get() + layout.size()));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

/// S4 adaptive-law parameters used by several tests (α in SI, a 5 kg, 2000 N/m impedance).
// 6.28 is an ω_f [rad/s] of S4, not 2π.
#[allow(clippy::approx_constant)]
pub fn adaptive_params() -> impedance_core::control::AdaptiveForceParams {
    impedance_core::control::AdaptiveForceParams {
        alpha: 1e-4,
        h0: 0.25,
        omega_f: 6.28,
        stiffness: Vector3::repeat(2000.0),
        mass: Vector3::repeat(5.0),
        damping_ratio: 0.5,
        rotational_stiffness: Vector3::repeat(50.0),
        rotational_damping: Vector3::repeat(2.0),
        force_axes: [true, false, false],
        min_force: 0.1,
        joint_damping: 0.1,
    }
}
