//! A real-time loop: S0's law and the simulator stepped in their own thread at the scene's
//! period, paced by the clock or as fast as possible, while another thread (Python, a GUI,
//! a planner) sets the target and the stiffness at its own rate and reads telemetry.
//!
//! The loop thread never blocks on the other side: commands wait in a mailbox it checks with
//! `try_lock` once per period (latest value wins), telemetry is published the same way, and
//! the period statistics live in fixed histograms. Nothing in its period allocates. A law or
//! simulation error stops the loop and is returned by [`RealtimeLoop::stop`] (and reported
//! by [`RealtimeLoop::telemetry`]).

use crate::error::{config, Result, SimError};
use crate::runner::check_divergence;
use crate::scene::Scene;
use impedance_core::control::{
    CartesianImpedance, CartesianOutput, ControlLaw, PoseReference, RobotState,
};
use impedance_core::spring::SpatialSpring;
use impedance_core::{Data, Model, MAX_NV};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// Joint speed beyond which the loop stops as diverged [rad/s] (the runner's default).
const MAX_JOINT_VELOCITY: f64 = 100.0;

/// How long before a deadline a paced loop stops sleeping and spins.
const SPIN: Duration = Duration::from_micros(200);

/// Histogram bins of 1 µs up to 20 ms; beyond that, one overflow bin (the maximum is kept).
const BINS: usize = 20_000;

/// A distribution of durations in µs, without allocation per sample.
#[derive(Clone)]
pub struct Histogram {
    counts: Box<[u64]>,
    max_us: f64,
    n: u64,
}

impl Default for Histogram {
    fn default() -> Self {
        Histogram {
            counts: vec![0; BINS + 1].into_boxed_slice(),
            max_us: 0.0,
            n: 0,
        }
    }
}

impl Histogram {
    fn add(&mut self, us: f64) {
        let bin = if us.is_finite() && us >= 0.0 {
            (us as usize).min(BINS)
        } else {
            BINS
        };
        self.counts[bin] += 1;
        self.max_us = self.max_us.max(us);
        self.n += 1;
    }

    /// Samples recorded.
    #[must_use]
    pub fn count(&self) -> u64 {
        self.n
    }

    /// The `p`-quantile (0 … 1) \[µs\], to the 1 µs bin's upper edge; `NAN` when empty.
    #[must_use]
    pub fn quantile(&self, p: f64) -> f64 {
        if self.n == 0 {
            return f64::NAN;
        }
        let rank = ((p.clamp(0.0, 1.0) * self.n as f64).ceil() as u64).max(1);
        let mut seen = 0;
        for (bin, c) in self.counts.iter().enumerate() {
            seen += c;
            if seen >= rank {
                return if bin == BINS {
                    self.max_us
                } else {
                    (bin + 1) as f64
                };
            }
        }
        self.max_us
    }

    /// The largest sample \[µs\].
    #[must_use]
    pub fn max(&self) -> f64 {
        self.max_us
    }
}

/// What the loop measured.
#[derive(Clone, Default)]
pub struct LoopStats {
    /// Periods stepped.
    pub steps: u64,
    /// `|actual period − dt|` between consecutive period starts \[µs\].
    pub jitter: Histogram,
    /// How late each period started after its deadline \[µs\] (paced loops).
    pub lateness: Histogram,
    /// Duration of the law's update \[µs\].
    pub control: Histogram,
    /// Periods whose start came after the next period's deadline (paced loops).
    pub missed_deadlines: u64,
}

/// The loop's state as last published (fixed-size: no allocation to publish it).
#[derive(Debug, Clone, Copy)]
pub struct Telemetry {
    /// Simulated time \[s\].
    pub t: f64,
    /// Periods stepped.
    pub steps: u64,
    /// Joints.
    pub nv: usize,
    /// Joint positions \[rad\].
    pub q: [f64; MAX_NV],
    /// Joint velocities [rad/s].
    pub qd: [f64; MAX_NV],
    /// Commanded torques [N·m].
    pub tau: [f64; MAX_NV],
    /// Tip position `p_WE` \[m\].
    pub tip: [f64; 3],
    /// The target the law tracks, position \[m\].
    pub target: [f64; 3],
    /// The ideal contact wrench the law read ([`Scene::wrist_wrench`]), linear first (base
    /// axes) [N, N·m].
    pub wrench: [f64; 6],
    /// Periods whose start missed the next deadline so far.
    pub missed_deadlines: u64,
    /// Largest period jitter so far \[µs\].
    pub max_jitter_us: f64,
    /// Whether the loop still runs.
    pub running: bool,
}

#[derive(Default)]
struct Mailbox {
    target: Option<PoseReference>,
    spring: Option<SpatialSpring>,
}

struct Shared {
    mailbox: Mutex<Mailbox>,
    telemetry: Mutex<Telemetry>,
    stop: AtomicBool,
    error: Mutex<Option<String>>,
}

/// Everything the loop thread owns.
struct Plant {
    scene: Scene,
    model: Model,
    law: CartesianImpedance,
    reference: PoseReference,
    paced: bool,
    max_steps: Option<u64>,
}

/// S0's law and a simulated robot (robot 0 of the scene) in a thread of their own. Targets and
/// telemetry are in the robot's base frame (the world frame for a robot at the origin); the
/// wrist wrench is rotated into base axes for the law.
pub struct RealtimeLoop {
    shared: Arc<Shared>,
    thread: Option<JoinHandle<Result<LoopStats>>>,
    outcome: Option<Result<LoopStats>>,
}

impl RealtimeLoop {
    /// Start `law` on robot 0 of `scene` towards `target`, paced by the clock at the scene's
    /// period (`paced`) or as fast as possible, for `max_steps` periods or until
    /// [`stop`](Self::stop).
    ///
    /// # Errors
    /// A scene without robots; a law for another number of joints.
    pub fn start(
        scene: Scene,
        law: CartesianImpedance,
        target: PoseReference,
        paced: bool,
        max_steps: Option<u64>,
    ) -> Result<Self> {
        let robot = scene
            .robots
            .first()
            .ok_or_else(|| config("the real-time loop needs a robot"))?;
        let model = robot.model.clone();
        let nv = model.nv();
        let shared = Arc::new(Shared {
            mailbox: Mutex::new(Mailbox::default()),
            telemetry: Mutex::new(Telemetry {
                t: scene.time(),
                steps: 0,
                nv,
                q: [0.0; MAX_NV],
                qd: [0.0; MAX_NV],
                tau: [0.0; MAX_NV],
                tip: [0.0; 3],
                target: target.pose.translation.vector.into(),
                wrench: [0.0; 6],
                missed_deadlines: 0,
                max_jitter_us: 0.0,
                running: true,
            }),
            stop: AtomicBool::new(false),
            error: Mutex::new(None),
        });
        let plant = Plant {
            scene,
            model,
            law,
            reference: target,
            paced,
            max_steps,
        };
        let inner = shared.clone();
        let thread = std::thread::Builder::new()
            .name("impedance-rt".into())
            .spawn(move || {
                let r = run(plant, &inner);
                if let Err(e) = &r {
                    if let Ok(mut slot) = inner.error.lock() {
                        *slot = Some(e.to_string());
                    }
                }
                if let Ok(mut t) = inner.telemetry.lock() {
                    t.running = false;
                }
                r
            })
            .map_err(|e| config(format!("could not start the loop thread: {e}")))?;
        Ok(RealtimeLoop {
            shared,
            thread: Some(thread),
            outcome: None,
        })
    }

    /// Track `target` from the next period on.
    pub fn set_target(&self, target: PoseReference) {
        if let Ok(mut m) = self.shared.mailbox.lock() {
            m.target = Some(target);
        }
    }

    /// Request a new spring (through the law's energy tank if it has one).
    pub fn set_spring(&self, spring: SpatialSpring) {
        if let Ok(mut m) = self.shared.mailbox.lock() {
            m.spring = Some(spring);
        }
    }

    /// The last published state, and the error that stopped the loop, if any.
    #[must_use]
    pub fn telemetry(&self) -> (Telemetry, Option<String>) {
        let t = *self
            .shared
            .telemetry
            .lock()
            .unwrap_or_else(|p| p.into_inner());
        let e = self
            .shared
            .error
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .clone();
        (t, e)
    }

    /// Stop the loop (if it still runs) and return its statistics; again and again the same.
    ///
    /// # Errors
    /// The error that stopped the loop (diverged simulation, law error).
    pub fn stop(&mut self) -> Result<LoopStats> {
        self.shared.stop.store(true, Ordering::SeqCst);
        if let Some(t) = self.thread.take() {
            let outcome = t
                .join()
                .unwrap_or_else(|_| Err(config("the real-time loop's thread panicked")));
            self.outcome = Some(outcome);
        }
        self.outcome
            .clone()
            .unwrap_or_else(|| Err(config("the real-time loop never ran")))
    }
}

impl Drop for RealtimeLoop {
    fn drop(&mut self) {
        self.shared.stop.store(true, Ordering::SeqCst);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

fn us(d: Duration) -> f64 {
    d.as_secs_f64() * 1e6
}

/// The loop thread.
fn run(mut p: Plant, shared: &Shared) -> Result<LoopStats> {
    let nv = p.model.nv();
    let dt = p.scene.config.dt;
    let period = Duration::from_secs_f64(dt);
    let mut data = Data::new(&p.model);
    let mut out: CartesianOutput = p.law.blank_output(&p.model);
    let (mut q, mut qd) = (vec![0.0; nv], vec![0.0; nv]);
    let mut scratch: Vec<(Vec<f64>, Vec<f64>)> = p
        .scene
        .robots
        .iter()
        .map(|r| (vec![0.0; r.nv()], vec![0.0; r.nv()]))
        .collect();
    // The law works in the robot's base frame (targets, telemetry); the wrist sensor reads in
    // world axes.
    let r_bw = p.scene.robots[0].base_pose().rotation.inverse();
    let mut stats = LoopStats::default();
    let start = Instant::now();
    let mut previous: Option<Instant> = None;
    let mut k: u64 = 0;
    while !shared.stop.load(Ordering::Relaxed) && p.max_steps.is_none_or(|m| k < m) {
        let deadline = start + period.mul_f64(k as f64);
        if p.paced {
            // Sleep to just before the deadline (the OS wakes us late by tens of µs), then
            // spin the rest.
            let now = Instant::now();
            if now + SPIN < deadline {
                std::thread::sleep(deadline - now - SPIN);
            }
            while Instant::now() < deadline {
                std::hint::spin_loop();
            }
        }
        let woke = Instant::now();
        if p.paced {
            let late = woke.saturating_duration_since(deadline);
            stats.lateness.add(us(late));
            if late > period {
                stats.missed_deadlines += 1;
            }
        }
        if let Some(prev) = previous {
            let actual = woke - prev;
            stats.jitter.add((us(actual) - us(period)).abs());
        }
        previous = Some(woke);
        if let Ok(mut m) = shared.mailbox.try_lock() {
            if let Some(t) = m.target.take() {
                p.reference = t;
            }
            if let Some(s) = m.spring.take() {
                p.law.set_spring(s);
            }
        }
        p.scene.sense(0, &mut q, &mut qd);
        let w = p.scene.wrist_wrench(0);
        let wrench = impedance_core::spatial::Wrench {
            force: r_bw * w.force,
            torque: r_bw * w.torque,
        };
        let state = RobotState::new(&q, &qd).with_wrench(wrench);
        let t0 = Instant::now();
        p.law
            .update_into(&p.model, &mut data, &state, &p.reference, dt, &mut out)?;
        stats.control.add(us(t0.elapsed()));
        let tau = out.torque.tau();
        if let Some(bad) = tau.iter().position(|x| !x.is_finite()) {
            return Err(SimError::Diverged {
                time: p.scene.time(),
                what: format!("the law commanded a non-finite torque on joint {bad}"),
            });
        }
        p.scene.set_torques(0, tau)?;
        p.scene.step();
        check_divergence(&p.scene, MAX_JOINT_VELOCITY, &mut scratch)?;
        k += 1;
        stats.steps = k;
        if let Ok(mut t) = shared.telemetry.try_lock() {
            t.t = p.scene.time();
            t.steps = k;
            t.q[..nv].copy_from_slice(&q);
            t.qd[..nv].copy_from_slice(&qd);
            t.tau[..nv].copy_from_slice(tau);
            t.tip = out.tip_pose.translation.vector.into();
            t.target = p.reference.pose.translation.vector.into();
            t.wrench.copy_from_slice(wrench.to_vector6().as_slice());
            t.missed_deadlines = stats.missed_deadlines;
            t.max_jitter_us = stats.jitter.max();
        }
    }
    Ok(stats)
}
