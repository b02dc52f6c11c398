//! Our side of `benches/compare`: the algorithms Pinocchio's side times
//! (`benches/compare/pinocchio_bench.cpp`), on the same URDF and inputs, timed the same way —
//! the median over `repeats` of the mean time per call of `calls` calls, alternating two
//! configurations so no kinematics cache hits. Prints "name microseconds" lines.
//!
//! ```text
//! cargo run --release -p impedance-benches --example compare_ours -- <urdf> <frame> <calls> <repeats>
//! ```

use impedance_core::{crba, forward_dynamics, gravity, rnea, Data, Jacobian, Model};
use std::hint::black_box;
use std::time::Instant;

fn time_us(calls: usize, repeats: usize, mut f: impl FnMut(usize)) -> f64 {
    let mut per_call: Vec<f64> = (0..repeats)
        .map(|_| {
            let t0 = Instant::now();
            for k in 0..calls {
                f(k);
            }
            t0.elapsed().as_secs_f64() * 1e6 / calls as f64
        })
        .collect();
    per_call.sort_by(f64::total_cmp);
    per_call[per_call.len() / 2]
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 5 {
        eprintln!("usage: compare_ours <urdf> <frame> <calls> <repeats>");
        std::process::exit(2);
    }
    let model = Model::from_urdf_file(&args[1], Some(&args[2])).expect("the URDF loads");
    let (calls, repeats): (usize, usize) = (
        args[3].parse().expect("calls"),
        args[4].parse().expect("repeats"),
    );
    let mut data = Data::new(&model);
    let ee = model.ee_frame();
    // The inputs of pinocchio_bench.cpp.
    let q = impedance_benches::GEN3_Q;
    let v = impedance_benches::GEN3_QD;
    let a = [0.1, 0.2, -0.3, 0.4, -0.5, 0.6, -0.7];
    let mut jac = Jacobian::zeros();
    let mut sink = 0.0;
    let report = |name: &str, us: f64| println!("{name} {us:.4}");
    report(
        "fk_jacobian",
        time_us(calls, repeats, |k| {
            impedance_benches::fk_plus_frame_jacobian(
                &model,
                &mut data,
                black_box(&q[k & 1]),
                ee,
                &mut jac,
            );
            sink += jac[(0, 0)];
        }),
    );
    report(
        "gravity",
        time_us(calls, repeats, |k| {
            sink += gravity(&model, &mut data, black_box(&q[k & 1])).unwrap()[0];
        }),
    );
    report(
        "rnea",
        time_us(calls, repeats, |k| {
            sink += rnea(&model, &mut data, black_box(&q[k & 1]), &v, &a).unwrap()[0];
        }),
    );
    report(
        "crba",
        time_us(calls, repeats, |k| {
            sink += crba(&model, &mut data, black_box(&q[k & 1])).unwrap()[(0, 0)];
        }),
    );
    report(
        "forward_dynamics",
        time_us(calls, repeats, |k| {
            sink += forward_dynamics(&model, &mut data, black_box(&q[k & 1]), &v, &a).unwrap()[0];
        }),
    );
    eprintln!("(checksum {sink})");
}
