//! One control period of the simulator on the Kinova Gen3, timed for the side-by-side table
//! against MuJoCo (`benches/compare/mujoco.sh`): on each backend, in free space and pressing
//! S0's skin, the plant step alone (sense, a joint hold `τ = g(q_home) + K_p (q_home − q) −
//! K_d q̇` as MuJoCo's harness applies, step) and the whole period (sense, S0's step, set
//! torques, step). Prints `name µs-per-period`, the best of `repeats` runs of
//! `calls` periods, each run from the same start.
//!
//! ```text
//! cargo run --release -p impedance-benches --example sim_period -- [calls [repeats [only]]]
//! ```
//!
//! `only` keeps the cases whose name contains it (`core_skin_period` under
//! `valgrind --tool=callgrind`, whose counts are repeatable on a loaded machine).
use impedance_benches::gen3_sim;
use impedance_core::control::{
    CartesianImpedance, CartesianImpedanceGains, ControlLaw, PoseReference, RobotState,
};
use impedance_core::{gravity, Data};
use impedance_sim::Backend;
use std::hint::black_box;
use std::time::Instant;

/// The joint hold's gains [N·m/rad, N·m·s/rad] (as `mujoco_bench.c`'s).
const KP: f64 = 100.0;
const KD: f64 = 5.0;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let calls: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(20000);
    let repeats: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(5);
    let only = args.get(3).cloned().unwrap_or_default();
    for (backend, iterations) in [(Backend::Core, 1), (Backend::Rapier, 1)] {
        for wall in [false, true] {
            let place = if wall { "skin" } else { "free" };
            for law in [false, true] {
                let what = if law { "period" } else { "step" };
                let name = format!("{}_{place}_{what}", backend.name());
                if !name.contains(&only) {
                    continue;
                }
                let mut best = f64::INFINITY;
                for _ in 0..repeats {
                    let (mut s, model) = gen3_sim(iterations, wall, backend);
                    let mut data = Data::new(&model);
                    let (mut q, mut qd) = (vec![0.0; 7], vec![0.0; 7]);
                    s.sense(0, &mut q, &mut qd);
                    let q_home = q.clone();
                    let g_home = gravity(&model, &mut data, &q).expect("gravity").to_vec();
                    let mut tau = vec![0.0; 7];
                    // S0 holding the tip where it starts (in the skin: pressing it 5 mm).
                    let ee = model.ee_frame();
                    let x0 =
                        impedance_core::frame_placement(&model, &mut data, &q, ee).expect("tip");
                    let target = PoseReference::from(x0);
                    let spring = impedance_core::spring::SpatialSpring::diagonal(
                        nalgebra::Vector3::repeat(500.0),
                        nalgebra::Vector3::repeat(50.0),
                    )
                    .expect("spring");
                    let gains = CartesianImpedanceGains::new(spring, &[0.3; 7]).expect("gains");
                    let mut s0 = CartesianImpedance::new(&model, ee, gains).expect("law");
                    let mut out = s0.blank_output(&model);
                    let t = Instant::now();
                    for _ in 0..calls {
                        s.sense(0, &mut q, &mut qd);
                        if law {
                            let st = RobotState::new(&q, &qd);
                            s0.update_into(&model, &mut data, &st, &target, 1e-3, &mut out)
                                .expect("law step");
                            s.set_torques(0, &out.torque.total.as_slice()[..7])
                                .expect("torques");
                        } else {
                            for i in 0..7 {
                                tau[i] = g_home[i] + KP * (q_home[i] - q[i]) - KD * qd[i];
                            }
                            s.set_torques(0, &tau).expect("torques");
                        }
                        s.step();
                    }
                    best = best.min(t.elapsed().as_secs_f64() * 1e6 / calls as f64);
                    black_box(q[0]);
                }
                println!("{name} {best:.3}");
            }
        }
    }
}
