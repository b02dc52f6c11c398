//! The ABI's cost per call measured in pairs: rounds of N direct Rust S0 steps and N steps
//! through `imp_cartesian_update` (via a function pointer), alternating which goes first, so
//! slow drifts of a shared machine hit both sides alike; prints the median and quartiles of
//! the per-round difference per call [ns]. With `set-reference` the ABI's reference is set once
//! and every update passes NULL (no pose conversion per call).
//!
//! ```text
//! cargo run --release -p impedance-benches --example abi_paired [rounds] [steps per round] [set-reference]
//! ```
use impedance_benches::{gen3_s0, AbiS0, GEN3_Q, GEN3_QD};
use impedance_core::control::{ControlLaw, RobotState};
use impedance_ffi::{ImpState, ImpStatus, ImpWrench};
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let rounds: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(200);
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(20_000);
    let (model, mut data, mut s0, target) = gen3_s0();
    let mut out = s0.blank_output(&model);
    let abi = AbiS0::new();
    let update = black_box(impedance_ffi::imp_cartesian_update);
    let mut tau = [0.0; 7];
    let mut direct = |n: usize| {
        let t0 = Instant::now();
        for k in 0..n {
            let st = RobotState::new(black_box(&GEN3_Q[k & 1][..]), black_box(&GEN3_QD[..]));
            s0.update_into(&model, &mut data, &st, &target, 1e-3, &mut out)
                .unwrap();
            tau.copy_from_slice(out.torque.tau());
            black_box(tau[0]);
        }
        t0.elapsed().as_secs_f64() / n as f64
    };
    let mut tau_abi = [0.0; 7];
    // `set-reference`: the reference is set once and updates pass NULL (no conversion per call).
    let null_reference = args.get(3).is_some_and(|a| a == "set-reference");
    if null_reference {
        // SAFETY: valid handle and reference.
        unsafe { impedance_ffi::imp_cartesian_set_reference(abi.law, &abi.reference) };
    }
    let reference: *const impedance_ffi::ImpPoseReference = if null_reference {
        std::ptr::null()
    } else {
        &abi.reference
    };
    let mut through = |n: usize| {
        let t0 = Instant::now();
        for k in 0..n {
            let q = black_box(&GEN3_Q[k & 1]);
            let state = ImpState {
                q: q.as_ptr(),
                qd: GEN3_QD.as_ptr(),
                nv: 7,
                wrench: ImpWrench::default(),
            };
            // SAFETY: valid handle and arrays of 7.
            let s = unsafe {
                update(
                    abi.law,
                    &state,
                    reference,
                    1e-3,
                    tau_abi.as_mut_ptr(),
                    7,
                    std::ptr::null_mut(),
                )
            };
            assert_eq!(s, ImpStatus::Ok);
            black_box(tau_abi[0]);
        }
        t0.elapsed().as_secs_f64() / n as f64
    };
    direct(n);
    through(n);
    let mut diff = Vec::with_capacity(rounds);
    let (mut d_sum, mut a_sum) = (0.0, 0.0);
    for r in 0..rounds {
        let (d, a) = if r % 2 == 0 {
            let d = direct(n);
            (d, through(n))
        } else {
            let a = through(n);
            (direct(n), a)
        };
        d_sum += d;
        a_sum += a;
        diff.push((a - d) * 1e9);
    }
    diff.sort_by(f64::total_cmp);
    let q = |p: f64| diff[((diff.len() - 1) as f64 * p).round() as usize];
    println!(
        "{rounds} rounds of {n} steps: direct {:.1} ns, ABI {:.1} ns per call (means); ABI − direct per call: median {:.1} ns, quartiles {:.1} … {:.1} ns",
        1e9 * d_sum / rounds as f64,
        1e9 * a_sum / rounds as f64,
        q(0.5),
        q(0.25),
        q(0.75)
    );
}
