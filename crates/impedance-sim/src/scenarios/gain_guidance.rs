//! Gain guidance for the scenarios with a Cartesian impedance (`impedance check-gains`): per
//! axis the law's mass, damping and stiffness at the start pose and the stiffness range the
//! loop rate allows at that damping ([`stiffness_range`]), with the sampled check's verdict
//! on the stiffness set ([`check_gains`]) — so a user sees before running why a stiffer spring
//! oscillates.
//!
//! The mass of an S0 axis is the arm's task inertia `Λ_ii(q₀)` at the start pose (the axes
//! couple through `Λ`'s off-diagonal terms, which this per-axis view leaves out; the
//! operational-space mode has its own decoupled `M_d`), its damping the Cartesian damping plus
//! the joint damping seen at the task, `diag(J̄ᵀ D_n J̄)`, `J̄ = M⁻¹ Jᵀ Λ`. S1 closes its task
//! to `M_d ë + B_d ė + K_d e` exactly, so its axes are its own gains.

use super::params::{parse, ScenarioParams};
use super::{figure_eight, kinova_wall, ur5_tracking};
use crate::error::{config, Result};
use impedance_core::control::params::{self as law_params, TaskMode};
use impedance_core::control::{check_gains, stiffness_range};
use impedance_core::ReferenceFrame;
use impedance_core::{crba, frame_jacobian, operational_space_inertia, Data, Jacobian, Model};
use nalgebra::DMatrix;
use serde_json::{json, Value};

/// The scenarios this guidance covers.
pub const SCENARIOS: &[&str] = &["kinova-wall", "figure-eight", "ur5-tracking"];

const AXES: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];

/// The guidance for scenario `name` with the `--set` pairs `sets`, as JSON: `scenario`,
/// `law`, `dt`, `mass_source`, and `axes` (per axis: `axis`, `mass`, `damping`,
/// `stiffness`, `stable_below`, `well_sampled_up_to`, `overshoot_free_up_to`,
/// `damping_too_large`, `stable`, `passive`, `findings`).
///
/// # Errors
/// A scenario without a Cartesian impedance (or a set-up of it without one, kinova-wall's
/// joint-pd), bad parameters, model errors.
pub fn guidance(name: &str, sets: &[(String, String)]) -> Result<Value> {
    let dt = crate::scene::SceneConfig::default().dt;
    let (law, source, m, d, k) = match name {
        "kinova-wall" => {
            let p: kinova_wall::Params = parse(sets)?;
            if p.controller != kinova_wall::WallLaw::Impedance {
                return Err(config(
                    "kinova-wall: its joint-pd law is not a Cartesian impedance",
                ));
            }
            let (m, d_joint) = gen3_task(&[p.joint_damping; 7])?;
            let c = p.cartesian_damping;
            let d = [c, c, c, 0.0, 0.0, 0.0];
            let k = [p.k_t, p.k_t, p.k_t, p.k_o, p.k_o, p.k_o];
            (
                "cartesian (S0)",
                "task inertia Λ_ii at home",
                m,
                add(d, d_joint),
                k,
            )
        }
        "figure-eight" => {
            let p: figure_eight::Params = parse(sets)?;
            p.validate()?;
            let c = figure_eight::law_description(&p);
            let d = c
                .cartesian_damping
                .as_ref()
                .map(|g| g.diagonal::<6>("cartesian_damping"))
                .transpose()?
                .map_or([0.0; 6], |v| v.into());
            let k = [p.k_t, p.k_t, p.k_t, p.k_o, p.k_o, p.k_o];
            if p.mode == TaskMode::Osc {
                let (mt, mo) = (p.osc_mass, p.osc_inertia);
                (
                    "cartesian (S0), osc mode",
                    "the apparent mass M_d",
                    [mt, mt, mt, mo, mo, mo],
                    d,
                    k,
                )
            } else {
                let (m, d_joint) = gen3_task(&[p.joint_damping; 7])?;
                (
                    "cartesian (S0)",
                    "task inertia Λ_ii at home",
                    m,
                    add(d, d_joint),
                    k,
                )
            }
        }
        "ur5-tracking" => {
            let p: ur5_tracking::Params = parse(sets)?;
            let (mt, kt) = (p.mass, p.stiffness);
            let m = [mt, mt, mt, mt / 10.0, mt / 10.0, mt / 10.0];
            let k = [kt, kt, kt, kt / 5.0, kt / 5.0, kt / 5.0];
            let d: [f64; 6] =
                core::array::from_fn(|i| 2.0 * p.damping_ratio * (m[i] * k[i]).sqrt());
            ("hogan (S1)", "the desired inertia M_d", m, d, k)
        }
        other => {
            super::find(other)?;
            return Err(config(format!(
                "{other} has no Cartesian impedance whose gains this checks (scenarios: {})",
                SCENARIOS.join(", ")
            )));
        }
    };
    let mut out = axes_report(law, source, &m, &d, &k, dt)?;
    out["scenario"] = json!(name);
    Ok(out)
}

/// The guidance for S0 described by `c` on `model` at the posture `q` and the period `dt` \[s\]
/// (a robot's own: `impedance robot franka HOST --check-gains`): per axis the task inertia
/// `Λ_ii(q)` of the law's frame (the osc mode: its `M_d`), the Cartesian damping plus the
/// joint damping seen at the task, and the spring; as [`guidance`] without `scenario`.
///
/// # Errors
/// Bad gains in `c`, model errors, a singular mass matrix at `q`.
pub fn law_guidance(model: &Model, q: &[f64], c: &law_params::Cartesian, dt: f64) -> Result<Value> {
    let k_t = c.k_t.diagonal::<3>("k_t")?;
    let k_o = c.k_o.diagonal::<3>("k_o")?;
    let k = [k_t[0], k_t[1], k_t[2], k_o[0], k_o[1], k_o[2]];
    let d_c: [f64; 6] = match &c.cartesian_damping {
        Some(g) => {
            let d = g.square::<6>("cartesian_damping")?;
            core::array::from_fn(|i| d[(i, i)])
        }
        None => [0.0; 6],
    };
    let frame = law_params::FrameRef::resolve(c.frame.as_ref(), model)?;
    if c.mode == TaskMode::Osc {
        let m = c
            .osc_mass
            .as_ref()
            .ok_or_else(|| config("the osc mode needs osc_mass"))?
            .diagonal::<6>("osc_mass")?;
        let m: [f64; 6] = m.into();
        return axes_report(
            "cartesian (S0), osc mode",
            "the apparent mass M_d",
            &m,
            &d_c,
            &k,
            dt,
        );
    }
    let d_n = c.joint_damping.per_joint("joint_damping", model.nv())?;
    let (m, d_joint) = task_axes(model, q, frame, &d_n.as_slice()[..model.nv()])?;
    axes_report(
        "cartesian (S0)",
        "task inertia Λ_ii at the posture",
        &m,
        &add(d_c, d_joint),
        &k,
        dt,
    )
}

/// Per axis the range the loop rate allows and the sampled check's verdict, with the law,
/// `dt` and where the mass came from.
fn axes_report(
    law: &str,
    source: &str,
    m: &[f64; 6],
    d: &[f64; 6],
    k: &[f64; 6],
    dt: f64,
) -> Result<Value> {
    let report = check_gains(m, d, k, dt)?;
    let mut axes = Vec::new();
    for i in 0..6 {
        let r = stiffness_range(m[i], d[i], dt)?;
        let a = report.axes()[i];
        let findings: Vec<String> = report
            .findings()
            .iter()
            .filter(|f| axis_of(f) == i)
            .map(|f| f.to_string())
            .collect();
        axes.push(json!({
            "axis": AXES[i],
            "mass": m[i],
            "damping": d[i],
            "stiffness": k[i],
            "stable_below": r.stable_below,
            "well_sampled_up_to": r.well_sampled_up_to,
            "overshoot_free_up_to": r.overshoot_free_up_to,
            "damping_too_large": r.damping_too_large,
            "stable": a.spectral_radius < 1.0,
            "passive": a.passive,
            "findings": findings,
        }));
    }
    Ok(json!({
        "law": law,
        "dt": dt,
        "mass_source": source,
        "axes": axes,
    }))
}

/// The guidance as a table.
#[must_use]
pub fn render(v: &Value) -> String {
    let mut out = format!(
        "{}: {} at dt = {} s; mass: {}\n\
         axis  mass        damping     stiffness   stable+passive below  ≥10 samples/period up to  no overshoot up to  now\n",
        v["scenario"].as_str().or(v["robot"].as_str()).unwrap_or(""),
        v["law"].as_str().unwrap_or(""),
        v["dt"],
        v["mass_source"].as_str().unwrap_or(""),
    );
    for a in v["axes"].as_array().into_iter().flatten() {
        let n = |k: &str| a[k].as_f64().unwrap_or(f64::NAN);
        let now = match (a["stable"].as_bool(), a["findings"].as_array()) {
            (Some(false), _) => "UNSTABLE".to_string(),
            (_, Some(f)) if !f.is_empty() => f
                .iter()
                .filter_map(Value::as_str)
                .collect::<Vec<_>>()
                .join("; "),
            _ => "ok".to_string(),
        };
        out.push_str(&format!(
            "{:<5} {:<11.4} {:<11.4} {:<11.4} {:<21.4} {:<25.4} {:<19.4} {now}\n",
            a["axis"].as_str().unwrap_or(""),
            n("mass"),
            n("damping"),
            n("stiffness"),
            n("stable_below"),
            n("well_sampled_up_to"),
            n("overshoot_free_up_to"),
        ));
    }
    out
}

fn add(a: [f64; 6], b: [f64; 6]) -> [f64; 6] {
    core::array::from_fn(|i| a[i] + b[i])
}

/// The axis a finding is about.
fn axis_of(f: &impedance_core::control::Finding) -> usize {
    use impedance_core::control::Finding as F;
    match *f {
        F::NotPositive { axis }
        | F::Unstable { axis, .. }
        | F::NotPassive { axis, .. }
        | F::CoarseSampling { axis, .. }
        | F::Overshoots { axis, .. } => axis,
    }
}

/// The Gen3 at its home: as [`task_axes`].
fn gen3_task(joint_damping: &[f64]) -> Result<([f64; 6], [f64; 6])> {
    let model = Model::from_urdf_str(crate::robots::urdf("kinova_gen3")?, None)?;
    task_axes(
        &model,
        &super::setup::gen3_home(),
        model.ee_frame(),
        joint_damping,
    )
}

/// `diag Λ` of `frame` at `q` and the joint damping `D_n` seen at the task,
/// `diag(J̄ᵀ D_n J̄)` with `J̄ = M⁻¹ Jᵀ Λ`.
fn task_axes(
    model: &Model,
    q: &[f64],
    frame: impedance_core::FrameId,
    joint_damping: &[f64],
) -> Result<([f64; 6], [f64; 6])> {
    let nv = model.nv();
    let mut data = Data::new(model);
    let lambda =
        operational_space_inertia(model, &mut data, q, frame, ReferenceFrame::WorldAligned)?;
    let mut jac = Jacobian::zeros();
    frame_jacobian(
        model,
        &mut data,
        q,
        frame,
        ReferenceFrame::WorldAligned,
        &mut jac,
    )?;
    let m = crba(model, &mut data, q)?;
    let m = DMatrix::from_fn(nv, nv, |r, c| m[(r, c)]);
    let m_inv = m
        .try_inverse()
        .ok_or_else(|| config("the mass matrix is singular at this posture"))?;
    let j = DMatrix::from_fn(6, nv, |r, c| jac[(r, c)]);
    let l = DMatrix::from_fn(6, 6, |r, c| lambda[(r, c)]);
    let j_bar = &m_inv * j.transpose() * &l;
    let d_n = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(joint_damping));
    let d_task = j_bar.transpose() * d_n * &j_bar;
    Ok((
        core::array::from_fn(|i| l[(i, i)]),
        core::array::from_fn(|i| d_task[(i, i)]),
    ))
}
