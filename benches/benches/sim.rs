//! One control period of the simulator (sense + set torques + step) on the Kinova Gen3, in
//! free space and pressing into S0's skin: on the core backend, and on Rapier at 1 and 4
//! solver iterations.

use criterion::{criterion_group, criterion_main, Criterion};
use impedance_benches::gen3_sim;
use impedance_core::{gravity, Data};
use impedance_sim::Backend;
use std::hint::black_box;

fn steps(c: &mut Criterion) {
    let mut g = c.benchmark_group("sim_gen3_period");
    for (name, iterations, wall, backend) in [
        ("free_core", 1, false, Backend::Core),
        ("skin_contact_core", 1, true, Backend::Core),
        ("free_1_iteration", 1, false, Backend::Rapier),
        ("free_4_iterations", 4, false, Backend::Rapier),
        ("skin_contact_1_iteration", 1, true, Backend::Rapier),
        ("skin_contact_4_iterations", 4, true, Backend::Rapier),
    ] {
        let (mut s, model) = gen3_sim(iterations, wall, backend);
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
