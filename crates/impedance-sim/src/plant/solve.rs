//! The velocity update of the core backend: `A q̇⁺ = M q̇ + h (τ − b)` with `A = M + h D`
//! solved by Cholesky, then the joints' dry friction and position limits as bounded impulses
//! on that velocity (projected Gauss–Seidel on the joint-space Delassus matrix `A⁻¹`).
//!
//! Each constraint row acts on one joint `i`: an impulse `λ_i` changes the velocity by
//! `A⁻¹ e_i λ_i`. Dry friction bounds `|λ_i| ≤ h F_i` and aims at `q̇⁺_i = 0` (a joint
//! at rest stays at rest until the torque on it exceeds its level, as Rapier's and MuJoCo's
//! friction loss); a lower limit pushes `λ_i ≥ 0` so that `q_i + h q̇⁺_i ≥ q_lower` (an upper
//! one likewise). All sizes are the model's `nv ≤ MAX_NV`; nothing allocates.

// The dense kernels index rows and columns as the algebra writes them.
#![allow(clippy::needless_range_loop)]

use impedance_core::MAX_NV;

/// One joint-space constraint row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Row {
    /// The joint.
    pub joint: usize,
    /// Target velocity of the joint [rad/s or m/s].
    pub target: f64,
    /// Impulse bounds [N·m·s or N·s].
    pub lo: f64,
    pub hi: f64,
    /// Impulse so far.
    pub lambda: f64,
}

/// Most constraint rows: a friction row and a limit row per joint.
pub(crate) const MAX_ROWS: usize = 2 * MAX_NV;

/// Scratch of the velocity update.
#[derive(Debug, Clone)]
pub(crate) struct Solver {
    /// `A`, then its lower Cholesky factor (row major, `n × n` used).
    a: [[f64; MAX_NV]; MAX_NV],
    /// `A⁻¹`, filled only when a row is active.
    w: [[f64; MAX_NV]; MAX_NV],
    pub rows: [Row; MAX_ROWS],
    pub nrows: usize,
}

impl Default for Solver {
    fn default() -> Self {
        let row = Row {
            joint: 0,
            target: 0.0,
            lo: 0.0,
            hi: 0.0,
            lambda: 0.0,
        };
        Solver {
            a: [[0.0; MAX_NV]; MAX_NV],
            w: [[0.0; MAX_NV]; MAX_NV],
            rows: [row; MAX_ROWS],
            nrows: 0,
        }
    }
}

/// Largest projected Gauss–Seidel sweeps; they stop earlier once no impulse changes.
const MAX_SWEEPS: usize = 200;

impl Solver {
    /// Set `A = M + h·diag(d)` from the `n × n` mass matrix `m(i, j)` (lower triangle read).
    pub fn set_matrix(&mut self, n: usize, m: impl Fn(usize, usize) -> f64, h: f64, d: &[f64]) {
        for i in 0..n {
            for j in 0..=i {
                self.a[i][j] = m(i, j);
            }
            self.a[i][i] += h * d[i];
        }
    }

    /// Factor `A = L Lᵀ` in place; `false` if it is not positive definite.
    pub fn factor(&mut self, n: usize) -> bool {
        let a = &mut self.a;
        for j in 0..n {
            let mut s = a[j][j];
            for k in 0..j {
                s -= a[j][k] * a[j][k];
            }
            if !(s > 0.0) || !s.is_finite() {
                return false;
            }
            let d = s.sqrt();
            a[j][j] = d;
            for i in j + 1..n {
                let mut s = a[i][j];
                for k in 0..j {
                    s -= a[i][k] * a[j][k];
                }
                a[i][j] = s / d;
            }
        }
        true
    }

    /// Solve `A x = b` in place with the factor.
    pub fn solve(&self, n: usize, b: &mut [f64]) {
        let l = &self.a;
        for i in 0..n {
            let mut s = b[i];
            for k in 0..i {
                s -= l[i][k] * b[k];
            }
            b[i] = s / l[i][i];
        }
        for i in (0..n).rev() {
            let mut s = b[i];
            for k in i + 1..n {
                s -= l[k][i] * b[k];
            }
            b[i] = s / l[i][i];
        }
    }

    /// Apply the rows to the velocity `v` (`n`-long, the unconstrained solution on entry).
    pub fn constrain(&mut self, n: usize, v: &mut [f64]) {
        if self.nrows == 0 {
            return;
        }
        // W = A⁻¹, column by column.
        let mut col = [0.0; MAX_NV];
        for j in 0..n {
            col[..n].fill(0.0);
            col[j] = 1.0;
            self.solve(n, &mut col[..n]);
            for i in 0..n {
                self.w[i][j] = col[i];
            }
        }
        for _ in 0..MAX_SWEEPS {
            let mut change = 0.0f64;
            for r in 0..self.nrows {
                let row = self.rows[r];
                let i = row.joint;
                let lambda =
                    (row.lambda - (v[i] - row.target) / self.w[i][i]).clamp(row.lo, row.hi);
                let d = lambda - row.lambda;
                if d != 0.0 {
                    for (k, vk) in v[..n].iter_mut().enumerate() {
                        *vk += self.w[k][i] * d;
                    }
                    self.rows[r].lambda = lambda;
                    change = change.max((d * self.w[i][i]).abs());
                }
            }
            if change <= 1e-14 {
                break;
            }
        }
    }
}
