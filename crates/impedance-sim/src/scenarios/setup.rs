//! Pieces several scenarios share: statistics over recorded signals, JSON helpers, the
//! force-stop switch.

use crate::error::Result;
use impedance_core::control::{
    Action, Condition, ForceSource, ObserverSetup, Reaction, Supervision,
};
use impedance_core::Model;
use nalgebra::Vector3;

/// A scenario's `stop_above` switch: with `above` > 0 \[N\], a supervision whose reaction
/// stops the law (the damping-only ramp) when the force the tip exerts along `axis` (base
/// axes) read from `source` exceeds `above`; with the observer, its gain is `observer_gain`
/// \[1/s\]. `None` for `above` = 0 (off).
///
/// # Errors
/// A zero axis; an observer gain the supervision refuses.
pub fn force_stop(
    model: &Model,
    source: ForceSource,
    axis: Vector3<f64>,
    above: f64,
    observer_gain: f64,
) -> Result<Option<Supervision>> {
    if above <= 0.0 {
        return Ok(None);
    }
    let mut s = Supervision::new();
    if source == ForceSource::Observer {
        let observer = ObserverSetup {
            gain: observer_gain,
            frame: model.ee_frame(),
            damping: 0.01,
        };
        s = s.with_observer(model, observer)?;
    }
    let reaction = Reaction {
        condition: Condition::Force {
            source,
            axis,
            above,
        },
        action: Action::Stop,
    };
    Ok(Some(s.with_reaction(model.nv(), reaction)?))
}

/// The Gen3's home of kinova-wall and figure-eight (S0's start) \[rad\].
pub fn gen3_home() -> Vec<f64> {
    [0.0, 15.0, 180.0, -130.0, 0.0, 55.0, 90.0]
        .iter()
        .map(|d: &f64| d.to_radians())
        .collect()
}

/// A scene of one Kinova Gen3 at [`gen3_home`] (one solver iteration, no rigid contact), with
/// `friction` \[N·m\] of Coulomb friction on every joint (0: none), its model and the home tip
/// pose `X_WE`.
///
/// # Errors
/// Model and scene errors.
pub(crate) fn gen3_scene(
    friction: f64,
) -> Result<(
    crate::scene::Scene,
    impedance_core::Model,
    nalgebra::Isometry3<f64>,
)> {
    use crate::robot::{JointFriction, RobotOptions};
    use crate::scene::{Scene, SceneConfig};
    let q_home = gen3_home();
    let mut scene = Scene::new(SceneConfig {
        solver_iterations: 1,
        ..SceneConfig::default()
    })?;
    let friction = if friction > 0.0 {
        vec![JointFriction::coulomb_viscous(friction, 0.0); q_home.len()]
    } else {
        Vec::new()
    };
    scene.add_robot(
        crate::robots::urdf("kinova_gen3")?,
        &RobotOptions {
            q0: q_home.clone(),
            friction,
            ..RobotOptions::default()
        },
    )?;
    let model = scene.robots[0].model.clone();
    let home = impedance_core::frame_placement(
        &model,
        &mut impedance_core::Data::new(&model),
        &q_home,
        model.ee_frame(),
    )?;
    Ok((scene, model, home))
}

/// Mean of `v` over the samples whose time is ≥ `from` (`t` and `v` aligned).
#[must_use]
pub fn mean_after(t: &[f64], v: &[f64], from: f64) -> f64 {
    let (s, n) = t
        .iter()
        .zip(v)
        .filter(|(ti, _)| **ti >= from)
        .fold((0.0, 0usize), |(s, n), (_, x)| (s + x, n + 1));
    if n == 0 {
        f64::NAN
    } else {
        s / n as f64
    }
}

/// Largest value of `v`.
#[must_use]
pub fn max(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

/// Round to 6 significant digits for the metrics (keeps the JSON readable, loses nothing a
/// target cares about).
#[must_use]
pub fn r6(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let d = 6 - 1 - x.abs().log10().floor() as i32;
    let s = 10f64.powi(d);
    (x * s).round() / s
}

/// Solve the IK of `model`'s end-effector frame for `target`, trying `seeds` in turn.
///
/// # Errors
/// [`crate::SimError::InvalidConfig`] if no seed converges.
pub fn ik(
    model: &impedance_core::Model,
    target: &nalgebra::Isometry3<f64>,
    seeds: &[&[f64]],
) -> crate::Result<Vec<f64>> {
    let mut data = impedance_core::Data::new(model);
    let solver = impedance_core::control::DlsIk {
        max_iterations: 2000,
        ..impedance_core::control::DlsIk::default()
    };
    seeds
        .iter()
        .find_map(|s| {
            solver
                .solve(model, &mut data, model.ee_frame(), target, s)
                .ok()
        })
        .map(|s| s.q.as_slice()[..model.nv()].to_vec())
        .ok_or_else(|| crate::error::config(format!("no IK solution for {target}")))
}

/// The UR5 seeds that reach the scenarios' poses.
pub const UR5_SEEDS: [&[f64]; 3] = [
    &[0.0, -1.2, 1.5, -1.9, -1.57, 0.0],
    &[0.5, -1.0, 1.2, -1.7, -1.57, 0.3],
    &[-0.5, -1.4, 1.8, -2.0, 1.57, 0.0],
];

/// The iiwa 14 start of the S4 scenarios: the robot faces world −x (base yawed by π), its tip
/// 0.6 m ahead of the base at 0.45 m height with the tool (the `ee` frame's x axis) pointing
/// ahead.
#[derive(Debug, Clone, Copy)]
pub struct IiwaAhead {
    /// Joint positions \[rad\].
    pub q0: [f64; 7],
    /// `X_WB`.
    pub base: nalgebra::Isometry3<f64>,
    /// Tip position in the world \[m\].
    pub tip: nalgebra::Vector3<f64>,
}

/// Solve [`IiwaAhead`] for the iiwa 14 `model`.
///
/// # Errors
/// No IK solution (a changed model).
pub fn iiwa_ahead(model: &impedance_core::Model) -> crate::Result<IiwaAhead> {
    use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
    let base = Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), core::f64::consts::PI),
    );
    let target = Isometry3::from_parts(
        Translation3::new(0.6, 0.0, 0.45),
        UnitQuaternion::identity(),
    );
    let seeds: [&[f64]; 3] = [
        &[0.0, 0.6, 0.0, -1.3, 0.0, -0.9, 0.0],
        &[0.0, 0.3, 0.0, -1.6, 0.0, 1.2, 0.0],
        &[0.2, 0.8, -0.2, -1.0, 0.1, 0.5, 0.0],
    ];
    let q = ik(model, &target, &seeds)?;
    let mut q0 = [0.0; 7];
    q0.copy_from_slice(&q);
    Ok(IiwaAhead {
        q0,
        base,
        tip: base * target.translation.vector,
    })
}
