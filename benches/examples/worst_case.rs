//! The worst case of S0's control step, not its median: 10⁶ steps of the Gen3's Cartesian
//! impedance (`update_into`, one reused output) on varied inputs — a new configuration, joint
//! velocity and target every step, drawn before the loop — timed one by one; prints p50, p99,
//! p99.9 and the maximum per step, a histogram, and the heap allocations made during the
//! steps (a counting allocator: it must be 0).
//!
//! ```text
//! cargo run --release -p impedance-benches --example worst_case [steps]
//! ```
//!
//! Each step's time includes one `Instant::now()` pair (≈ 20–40 ns here; the "empty" row
//! measures it). The maximum on a shared VM is the machine's (preemption, page faults), not
//! only the law's: run it several times, on an isolated core (`taskset`) for a robot.

use impedance_benches::{gen3_s0, GEN3_Q};
use impedance_core::control::{ControlLaw, PoseReference, RobotState};
use impedance_core::random::SplitMix64;
use std::alloc::{GlobalAlloc, Layout, System};
use std::hint::black_box;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn percentile(sorted: &[u32], p: f64) -> u32 {
    let i = ((p / 100.0) * (sorted.len() - 1) as f64).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let (model, mut data, mut law, target) = gen3_s0();
    let mut out = law.blank_output(&model);
    // Inputs, drawn before the loop: configurations within ±0.3 rad of home, velocities within
    // ±1 rad/s, targets moved within ±5 cm and ±0.2 rad.
    let mut r = SplitMix64::new(42);
    let mut u = move |a: f64| r.range(-a, a);
    const K: usize = 4096;
    let q: Vec<[f64; 7]> = (0..K)
        .map(|_| core::array::from_fn(|j| GEN3_Q[0][j] + u(0.3)))
        .collect();
    let qd: Vec<[f64; 7]> = (0..K).map(|_| core::array::from_fn(|_| u(1.0))).collect();
    let targets: Vec<PoseReference> = (0..K)
        .map(|_| {
            let d = nalgebra::Isometry3::new(
                nalgebra::Vector3::new(u(0.05), u(0.05), u(0.05)),
                nalgebra::Vector3::new(u(0.2), u(0.2), u(0.2)),
            );
            PoseReference::from(target.pose * d)
        })
        .collect();
    let mut times = vec![0u32; n];
    let mut empty = vec![0u32; n.min(100_000)];
    // Warm-up (caches, branch predictors), then the timed loop.
    for k in 0..10_000 {
        let st = RobotState::new(&q[k % K], &qd[k % K]);
        law.update_into(&model, &mut data, &st, &targets[k % K], 1e-3, &mut out)
            .expect("a valid step");
    }
    for e in empty.iter_mut() {
        let t0 = Instant::now();
        let t1 = black_box(Instant::now());
        *e = (t1 - t0).as_nanos() as u32;
    }
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    let started = Instant::now();
    let mut acc = 0.0;
    for (k, t) in times.iter_mut().enumerate() {
        let st = RobotState::new(black_box(&q[k % K]), &qd[k % K]);
        let t0 = Instant::now();
        law.update_into(&model, &mut data, &st, &targets[k % K], 1e-3, &mut out)
            .expect("a valid step");
        let t1 = Instant::now();
        acc += out.torque.total[0];
        *t = (t1 - t0).as_nanos() as u32;
    }
    let wall = started.elapsed();
    let allocations = ALLOCATIONS.load(Ordering::SeqCst) - before;
    black_box(acc);
    times.sort_unstable();
    empty.sort_unstable();
    println!(
        "S0 Cartesian impedance step, Kinova Gen3, {n} steps on varied inputs ({:.2} s of wall time)",
        wall.as_secs_f64()
    );
    println!("| | p50 | p99 | p99.9 | max |");
    println!("|---|---|---|---|---|");
    for (name, v) in [("step [ns]", &times), ("empty (timer only) [ns]", &empty)] {
        println!(
            "| {name} | {} | {} | {} | {} |",
            percentile(v, 50.0),
            percentile(v, 99.0),
            percentile(v, 99.9),
            v[v.len() - 1]
        );
    }
    println!("\nhistogram of the step time:");
    let edges = [
        0u32,
        250,
        300,
        350,
        400,
        450,
        500,
        600,
        700,
        800,
        1000,
        2000,
        5000,
        10_000,
        100_000,
        u32::MAX,
    ];
    for w in edges.windows(2) {
        let c = times.iter().filter(|t| **t >= w[0] && **t < w[1]).count();
        if c == 0 {
            continue;
        }
        let bar = "#".repeat(((c as f64 / n as f64) * 60.0).ceil() as usize);
        let hi = if w[1] == u32::MAX {
            "∞".to_string()
        } else {
            w[1].to_string()
        };
        println!("  [{:>6}, {:>6}) ns  {c:>8}  {bar}", w[0], hi);
    }
    println!("\nheap allocations during the {n} steps: {allocations}");
    if allocations != 0 {
        eprintln!("error: the control step allocated");
        std::process::exit(1);
    }
}
