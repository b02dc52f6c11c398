//! Rigid-body algorithms of impedance-core on the Kinova Gen3 (7 DOF).
//!
//! Each iteration alternates between two configurations so the kinematics cache never hits.

use criterion::{criterion_group, criterion_main, Criterion};
use impedance_benches::{fk_plus_frame_jacobian, gen3, GEN3_Q, GEN3_QD};
use impedance_core::{crba, frame_jacobian, gravity, rnea, Data, Jacobian, ReferenceFrame};
use std::hint::black_box;

fn algorithms(c: &mut Criterion) {
    let model = gen3();
    let mut data = Data::new(&model);
    let mut jac = Jacobian::zeros();
    let ee = model.ee_frame();
    let mut g = c.benchmark_group("gen3");
    let mut k = 0usize;
    g.bench_function("fk_plus_frame_jacobian", |b| {
        b.iter(|| {
            k ^= 1;
            fk_plus_frame_jacobian(&model, &mut data, black_box(&GEN3_Q[k]), ee, &mut jac);
            black_box(&jac);
        })
    });
    g.bench_function("frame_jacobian_only_kinematics", |b| {
        b.iter(|| {
            k ^= 1;
            let q = black_box(&GEN3_Q[k]);
            frame_jacobian(
                &model,
                &mut data,
                q,
                ee,
                ReferenceFrame::WorldAligned,
                &mut jac,
            )
            .unwrap();
            black_box(&jac);
        })
    });
    g.bench_function("gravity", |b| {
        b.iter(|| {
            k ^= 1;
            black_box(gravity(&model, &mut data, black_box(&GEN3_Q[k])).unwrap()[0]);
        })
    });
    let qdd = [0.1; 7];
    g.bench_function("rnea", |b| {
        b.iter(|| {
            k ^= 1;
            black_box(rnea(&model, &mut data, black_box(&GEN3_Q[k]), &GEN3_QD, &qdd).unwrap()[0]);
        })
    });
    g.bench_function("crba", |b| {
        b.iter(|| {
            k ^= 1;
            black_box(crba(&model, &mut data, black_box(&GEN3_Q[k])).unwrap()[(0, 0)]);
        })
    });
    g.finish();
}

/// The same algorithms when a control step already computed the kinematics for this `q`
/// (the cache hits): the extra cost each adds inside a step.
fn cached(c: &mut Criterion) {
    let model = gen3();
    let mut data = Data::new(&model);
    let q = GEN3_Q[0];
    let mut g = c.benchmark_group("gen3_cached_kinematics");
    g.bench_function("crba", |b| {
        b.iter(|| black_box(crba(&model, &mut data, black_box(&q)).unwrap()[(0, 0)]))
    });
    g.bench_function("gravity", |b| {
        b.iter(|| black_box(gravity(&model, &mut data, black_box(&q)).unwrap()[0]))
    });
    g.finish();
    let mut k = 0usize;
    c.bench_function("gen3/fk_bodies_only", |b| {
        b.iter(|| {
            k ^= 1;
            impedance_core::frame_placement(
                &model,
                &mut data,
                black_box(&GEN3_Q[k]),
                impedance_core::FrameId(0),
            )
            .unwrap()
        })
    });
}

criterion_group!(benches, algorithms, cached);
criterion_main!(benches);
