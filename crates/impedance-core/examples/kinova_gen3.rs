//! Load our Kinova Gen3 URDF and print the end-effector pose, Jacobian, gravity torques and
//! mass-matrix diagonal at the home configuration q_home = [0, 15, 180, −130, 0, 55, 90]°.
//!
//! `cargo run --release -p impedance-core --features builtin --example kinova_gen3` (`urdf` is
//! all it needs; `builtin`, which implies it, is what the rest of the workspace gives the core,
//! so in a clone this reuses the workspace's release build).

use impedance_core::{
    crba, forward_kinematics, frame_jacobian, gravity, Data, Jacobian, Model, ReferenceFrame,
};
use std::path::Path;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/kinova_gen3.urdf");
    let model = Model::from_urdf_file(&path, Some("ee"))?;
    let mut data = Data::new(&model);
    let q_home: Vec<f64> = [0.0, 15.0, 180.0, -130.0, 0.0, 55.0, 90.0]
        .iter()
        .map(|d: &f64| d.to_radians())
        .collect();
    let ee = model.ee_frame();
    forward_kinematics(&model, &mut data, &q_home)?;
    let x_we = data.frame_pose(ee)?;
    println!(
        "model `{}`: nv = {}, {} frames, moving mass {:.3} kg",
        model.name(),
        model.nv(),
        model.frames().len(),
        model.total_mass()
    );
    let p = x_we.translation.vector;
    println!(
        "X_WE at q_home: p = [{:.5}, {:.5}, {:.5}] m (Kinova documents 0.457, 0.001, 0.434)",
        p.x, p.y, p.z
    );
    println!("R_WE =\n{:.4}", x_we.rotation.to_rotation_matrix().matrix());
    let mut jac = Jacobian::zeros();
    frame_jacobian(
        &model,
        &mut data,
        &q_home,
        ee,
        ReferenceFrame::WorldAligned,
        &mut jac,
    )?;
    println!(
        "J (world-aligned, rows [v; ω]) =\n{:.4}",
        jac.columns(0, model.nv())
    );
    let g = gravity(&model, &mut data, &q_home)?;
    println!("g(q_home) = {:.4?} N·m", g);
    let m = crba(&model, &mut data, &q_home)?;
    println!(
        "diag M(q_home) = {:.5?} kg·m²",
        (0..model.nv()).map(|i| m[(i, i)]).collect::<Vec<_>>()
    );
    Ok(())
}
