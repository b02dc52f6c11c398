//! One control period of the simulator (sense + set torques + step) on the Kinova Gen3, in
//! free space and pressing into S0's skin, at 1 and 4 solver iterations.

use criterion::{criterion_group, criterion_main, Criterion};
use impedance_core::{frame_placement, gravity, Data};
use impedance_sim::env::PenaltySurface;
use impedance_sim::{robots, RobotOptions, Scene, SceneConfig};
use nalgebra::Vector3;
use std::hint::black_box;

fn scene(iterations: usize, wall: bool) -> (Scene, impedance_core::Model) {
    let q_home: Vec<f64> = [0.0, 15.0, 180.0, -130.0, 0.0, 55.0, 90.0]
        .iter()
        .map(|d: &f64| d.to_radians())
        .collect();
    let mut s = Scene::new(SceneConfig {
        solver_iterations: iterations,
        ..SceneConfig::default()
    })
    .unwrap();
    let r = s
        .add_robot(
            robots::urdf("kinova_gen3").unwrap(),
            &RobotOptions {
                q0: q_home.clone(),
                ..RobotOptions::default()
            },
        )
        .unwrap();
    let model = s.robots[r].model.clone();
    if wall {
        // The skin face 5 mm behind the tip: the tip sphere is in contact from the start.
        let mut d = Data::new(&model);
        let x = frame_placement(&model, &mut d, &q_home, model.ee_frame()).unwrap();
        s.add_surface(
            PenaltySurface::skin(
                x.translation.vector - Vector3::new(0.005, 0.0, 0.0),
                -Vector3::x(),
            )
            .unwrap(),
        );
    }
    (s, model)
}

fn steps(c: &mut Criterion) {
    let mut g = c.benchmark_group("sim_gen3_period");
    for (name, iterations, wall) in [
        ("free_1_iteration", 1, false),
        ("free_4_iterations", 4, false),
        ("skin_contact_1_iteration", 1, true),
        ("skin_contact_4_iterations", 4, true),
    ] {
        let (mut s, model) = scene(iterations, wall);
        let mut data = Data::new(&model);
        let (mut q, mut qd) = (vec![0.0; 7], vec![0.0; 7]);
        // Gravity compensation computed once: the benchmark measures the simulator.
        s.sense(0, &mut q, &mut qd);
        let tau = gravity(&model, &mut data, &q).unwrap().to_vec();
        g.bench_function(name, |b| {
            b.iter(|| {
                s.sense(0, &mut q, &mut qd);
                s.set_torques(0, &tau).unwrap();
                s.step();
                black_box(q[0])
            })
        });
    }
    g.finish();
}

criterion_group!(benches, steps);
criterion_main!(benches);
