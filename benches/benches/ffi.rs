//! The cost of the C ABI: S0's step on the Gen3 through `imp_cartesian_update` (called through
//! a function pointer, as a C caller would, so nothing is inlined across the boundary)
//! against the direct Rust call plus the copy of the torque a caller needs, side by side in
//! one run. Same law, gains, configurations and target as `control.rs`'s S0 row.

use criterion::{criterion_group, criterion_main, Criterion};
use impedance_benches::{gen3_s0, AbiS0, GEN3_Q, GEN3_QD};
use impedance_core::control::{ControlLaw, RobotState};
use impedance_ffi::{ImpPoseReference, ImpState, ImpStatus, ImpTorqueParts, ImpWrench};
use std::hint::black_box;

type Update = unsafe extern "C" fn(
    *mut impedance_ffi::ImpCartesian,
    *const ImpState,
    *const ImpPoseReference,
    f64,
    *mut f64,
    usize,
    *mut ImpTorqueParts,
) -> ImpStatus;

fn s0_through_the_abi(c: &mut Criterion) {
    let mut g = c.benchmark_group("gen3_s0_abi");
    let (model, mut data, mut s0, target) = gen3_s0();
    let mut out = s0.blank_output(&model);
    let mut tau = [0.0; 7];
    let mut k = 0usize;
    // The Rust call with the state in slices of run-time length, as the ABI receives it
    // from C (with `[f64; 7]` arrays the compiler may specialise the screen's loops).
    g.bench_function("rust_update_into", |b| {
        b.iter(|| {
            k ^= 1;
            let st = RobotState::new(black_box(&GEN3_Q[k][..]), black_box(&GEN3_QD[..]));
            s0.update_into(&model, &mut data, &st, &target, 1e-3, &mut out)
                .unwrap();
            tau.copy_from_slice(out.torque.tau());
            black_box(tau[0])
        })
    });
    let abi = AbiS0::new();
    let update: Update = black_box(impedance_ffi::imp_cartesian_update);
    let mut parts = Box::new(unsafe { std::mem::zeroed::<ImpTorqueParts>() });
    for (name, with_parts) in [("abi_update", false), ("abi_update_with_parts", true)] {
        g.bench_function(name, |b| {
            b.iter(|| {
                k ^= 1;
                let q = black_box(&GEN3_Q[k]);
                let state = ImpState {
                    q: q.as_ptr(),
                    qd: GEN3_QD.as_ptr(),
                    nv: 7,
                    wrench: ImpWrench::default(),
                };
                let p: *mut ImpTorqueParts = if with_parts {
                    &mut *parts
                } else {
                    std::ptr::null_mut()
                };
                // SAFETY: valid handle and arrays of 7.
                let s = unsafe {
                    update(
                        abi.law,
                        &state,
                        &abi.reference,
                        1e-3,
                        tau.as_mut_ptr(),
                        7,
                        p,
                    )
                };
                assert_eq!(s, ImpStatus::Ok);
                black_box(tau[0])
            })
        });
    }
    g.finish();
}

criterion_group!(benches, s0_through_the_abi);
criterion_main!(benches);
