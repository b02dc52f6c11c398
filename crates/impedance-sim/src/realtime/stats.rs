//! The loop's period statistics: fixed histograms (no allocation per sample).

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
    pub(crate) fn add(&mut self, us: f64) {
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

/// Why the loop ended its control phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum StopCause {
    /// Still running (or never started).
    #[default]
    Running,
    /// [`RealtimeLoop::stop`](super::RealtimeLoop::stop) (or the handle was dropped).
    Requested,
    /// The period budget (`max_steps`) was used up.
    Finished,
    /// The law returned an error, or the robot's state broke a limit; the loop stopped calmly
    /// and returns that error.
    Error,
}

/// What the loop measured.
#[derive(Clone, Default)]
pub struct LoopStats {
    /// Periods stepped (the control phase and the calm stop).
    pub steps: u64,
    /// Periods of the calm stop (damping only) after the control phase.
    pub stop_steps: u64,
    /// Whether the calm stop ended with the arm still (joint speeds below the stop's
    /// threshold), rather than at its timeout.
    pub stopped_still: bool,
    /// Why the control phase ended.
    pub cause: StopCause,
    /// `|actual period − dt|` between consecutive period starts (wall clock) \[µs\].
    pub jitter: Histogram,
    /// How late each period started after its deadline \[µs\] (paced simulated robots).
    pub lateness: Histogram,
    /// Duration of the law's update \[µs\].
    pub control: Histogram,
    /// Periods the robot's clock skipped (a period of `n·dt` counts `n − 1`; for a paced
    /// simulated robot, periods whose start came after the next period's deadline).
    pub missed_deadlines: u64,
    /// Periods whose command the robot's limits changed (saturated or rate-limited).
    pub limited_steps: u64,
    /// Periods in which the law commanded its safe fallback torque instead of its own (an
    /// input or a result that was not finite).
    pub safe_torque_steps: u64,
    /// The largest torque change between consecutive commands, over `dt` \[N·m/s\].
    pub peak_torque_rate: f64,
    /// Samples a full recording channel dropped.
    pub dropped_samples: u64,
    /// The robot time \[s\] of the first period in which the law's supervision reported a
    /// fired reaction (`None`: none fired).
    pub reaction_time: Option<f64>,
    /// Whether the law's own supervised stop had ended (arm at rest) in the last period of the
    /// control phase.
    pub law_stopped: bool,
}
