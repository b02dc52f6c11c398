//! A counting global allocator proves that no algorithm allocates.

mod common;

use impedance_core::{
    coriolis, coriolis_matrix, crba, forward_dynamics, forward_kinematics, frame_jacobian,
    frame_jacobian_dot_times_v, frame_placement, gravity, operational_space_inertia, rnea, Data,
    Jacobian, ReferenceFrame,
};

#[global_allocator]
static GLOBAL: common::Counting = common::Counting;

#[test]
fn algorithms_do_not_allocate() {
    let model = common::random_model(21, 7);
    let mut data = Box::new(Data::new(&model));
    let mut jac = Box::new(Jacobian::zeros());
    let q = [0.1, -0.4, 0.7, 1.2, -0.3, 0.5, 0.2];
    let qd = [0.3, 0.1, -0.2, 0.4, 0.5, -0.6, 0.1];
    let ee = model.ee_frame();
    let before = common::allocations();
    for k in 0..3 {
        let mut qk = q;
        qk[0] += k as f64 * 0.1;
        forward_kinematics(&model, &mut data, &qk).unwrap();
        frame_placement(&model, &mut data, &qk, ee).unwrap();
        frame_jacobian(
            &model,
            &mut data,
            &qk,
            ee,
            ReferenceFrame::WorldAligned,
            &mut jac,
        )
        .unwrap();
        frame_jacobian_dot_times_v(&model, &mut data, &qk, &qd, ee, ReferenceFrame::Local).unwrap();
        gravity(&model, &mut data, &qk).unwrap();
        rnea(&model, &mut data, &qk, &qd, &qd).unwrap();
        coriolis(&model, &mut data, &qk, &qd).unwrap();
        crba(&model, &mut data, &qk).unwrap();
        coriolis_matrix(&model, &mut data, &qk, &qd).unwrap();
        forward_dynamics(&model, &mut data, &qk, &qd, &qd).unwrap();
        let _ = operational_space_inertia(&model, &mut data, &qk, ee, ReferenceFrame::WorldAligned);
        // Errors allocate nothing either.
        assert!(gravity(&model, &mut data, &qk[..3]).is_err());
    }
    let after = common::allocations();
    assert_eq!(after - before, 0, "{} allocations", after - before);
}
