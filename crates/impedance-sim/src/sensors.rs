//! The simulated sensors: encoders, wrist force/torque sensors and the environment's force
//! transducers, with seeded Gaussian noise and the core's [`FirstOrderFilter`] as the
//! low-pass (cut-off `force_filter_hz`; the first sample initialises it, for every sensor).

use crate::env::ContactReading;
use impedance_core::control::FirstOrderFilter;
use impedance_core::random::SplitMix64;
use impedance_core::spatial::Wrench;
use nalgebra::Vector3;

/// Measurement noise and filtering of the simulated sensors (all off by default).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorConfig {
    /// Standard deviation of encoder noise on q \[rad\].
    pub encoder_noise: f64,
    /// Standard deviation of force noise \[N\].
    pub force_noise: f64,
    /// Standard deviation of torque noise [N·m].
    pub torque_noise: f64,
    /// Cut-off of a first-order low-pass on the force/torque readings \[Hz\] (0: none).
    pub force_filter_hz: f64,
    /// Seed of the noise.
    pub seed: u64,
}

impl Default for SensorConfig {
    fn default() -> Self {
        SensorConfig {
            encoder_noise: 0.0,
            force_noise: 0.0,
            torque_noise: 0.0,
            force_filter_hz: 0.0,
            seed: 0,
        }
    }
}

/// The sensors' configuration, noise source and filter states.
#[derive(Debug, Clone)]
pub(crate) struct Sensors {
    pub config: SensorConfig,
    rng: SplitMix64,
    wrist: Vec<FirstOrderFilter>,
    transducers: Vec<FirstOrderFilter>,
}

impl Sensors {
    pub fn new(config: SensorConfig) -> Self {
        Sensors {
            config,
            rng: SplitMix64::new(config.seed),
            wrist: Vec::new(),
            transducers: Vec::new(),
        }
    }

    /// A filter of `n` channels at the configured cut-off (`None`: no filtering).
    fn filter(&self, n: usize) -> Option<FirstOrderFilter> {
        let hz = self.config.force_filter_hz;
        if hz > 0.0 {
            FirstOrderFilter::new(n, 1.0 / (core::f64::consts::TAU * hz)).ok()
        } else {
            None
        }
    }

    /// Encoder noise on `q`.
    pub fn encoders(&mut self, q: &mut [f64]) {
        if self.config.encoder_noise > 0.0 {
            for x in q.iter_mut() {
                *x += self.config.encoder_noise * self.rng.normal();
            }
        }
    }

    /// The wrist sensor of robot `i` reading the true wrench `w` over one period `dt` \[s\].
    pub fn wrist(&mut self, i: usize, w: Wrench, dt: f64) -> Wrench {
        let mut noisy = w;
        if self.config.force_noise > 0.0 || self.config.torque_noise > 0.0 {
            for k in 0..3 {
                noisy.force[k] += self.config.force_noise * self.rng.normal();
                noisy.torque[k] += self.config.torque_noise * self.rng.normal();
            }
        }
        while self.wrist.len() <= i {
            match self.filter(6) {
                Some(f) => self.wrist.push(f),
                None => return noisy,
            }
        }
        let v = noisy.to_vector6();
        match self.wrist[i].update(v.as_slice(), dt) {
            Ok(y) => Wrench::from_vector6(&impedance_core::Vector6::from_column_slice(y)),
            // A non-finite reading passes through (the runner reports the divergence).
            Err(_) => noisy,
        }
    }

    /// The transducers' readings from the true ones, in place.
    pub fn transducers(&mut self, readings: &mut [ContactReading], dt: f64) {
        for (i, r) in readings.iter_mut().enumerate() {
            if self.config.force_noise > 0.0 {
                let n = self.config.force_noise;
                r.force += Vector3::new(
                    n * self.rng.normal(),
                    n * self.rng.normal(),
                    n * self.rng.normal(),
                );
                r.normal_force += n * self.rng.normal();
            }
            while self.transducers.len() <= i {
                match self.filter(4) {
                    Some(f) => self.transducers.push(f),
                    None => break,
                }
            }
            if let Some(f) = self.transducers.get_mut(i) {
                if let Ok(y) = f.update(&[r.force.x, r.force.y, r.force.z, r.normal_force], dt) {
                    (r.force, r.normal_force) = (Vector3::new(y[0], y[1], y[2]), y[3]);
                }
            }
        }
    }
}
