//! Sines and cosines of several angles at once, branch-free per lane so that the compiler
//! vectorises them four at a time (inside a function compiled for FMA: AVX registers).
//!
//! Each angle is reduced against π/2 by Cody and Waite's method, the multiple of π/2 taken in
//! three parts each exact for `|n| < 2²⁰` (fdlibm's second-iteration split), and the
//! remainder `r ∈ [−π/4, π/4]` with its tail goes through fdlibm's minimax polynomials for
//! sine and cosine (coefficients of Sun's `k_sin.c` and `k_cos.c`). The result is within one
//! unit in the last place of the correctly rounded value (tested against `std`). Angles
//! beyond [`LIMIT`] — never a joint angle in practice — take the platform's `sin_cos`.

use super::BLOCK;

/// Largest `|x|` [rad] the lane reduction takes (well inside `|n| < 2²⁰`).
pub(crate) const LIMIT: f64 = 1.0e5;

const FRAC_2_PI: f64 = core::f64::consts::FRAC_2_PI;
// The constants by their bits, as fdlibm lists them (decimal values in the comments).
/// π/2 = `PIO2_1 + PIO2_2 + PIO2_2T`, the first two with 33 significant bits.
const PIO2_1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000); // 1.57079632673412561417
const PIO2_2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000); // 6.07710050630396597660e-11
const PIO2_2T: f64 = f64::from_bits(0x3BA3_198A_2E03_7073); // 2.02226624879595063154e-21

const S1: f64 = f64::from_bits(0xBFC5_5555_5555_5549); // -1.66666666666666324348e-01
const S2: f64 = f64::from_bits(0x3F81_1111_1110_F8A6); // 8.33333333332248946124e-03
const S3: f64 = f64::from_bits(0xBF2A_01A0_19C1_61D5); // -1.98412698298579493134e-04
const S4: f64 = f64::from_bits(0x3EC7_1DE3_57B1_FE7D); // 2.75573137070700676789e-06
const S5: f64 = f64::from_bits(0xBE5A_E5E6_8A2B_9CEB); // -2.50507602534068634195e-08
const S6: f64 = f64::from_bits(0x3DE5_D93A_5ACF_D57C); // 1.58969099521155010221e-10

const C1: f64 = f64::from_bits(0x3FA5_5555_5555_554C); // 4.16666666666666019037e-02
const C2: f64 = f64::from_bits(0xBF56_C16C_16C1_5177); // -1.38888888888741095749e-03
const C3: f64 = f64::from_bits(0x3EFA_01A0_19CB_1590); // 2.48015872894767294178e-05
const C4: f64 = f64::from_bits(0xBE92_7E4F_809C_52AD); // -2.75573143513906633035e-07
const C5: f64 = f64::from_bits(0x3E21_EE9E_BDB4_B1C4); // 2.08757232129817482790e-09
const C6: f64 = f64::from_bits(0xBDA8_FAE9_BE88_38D4); // -1.13596475577881948265e-11

/// `(sin x, cos x)` for `|x| ≤ LIMIT`.
#[inline(always)]
fn lane(x: f64) -> (f64, f64) {
    let n = (x * FRAC_2_PI).round_ties_even();
    // r + y = x − n π/2: the first two products are exact, so are both differences.
    let t = x - n * PIO2_1;
    let w = n * PIO2_2;
    let r0 = t - w;
    let w = n * PIO2_2T - ((t - r0) - w);
    let r = r0 - w;
    let y = (r0 - r) - w;
    // Kernels on [−π/4, π/4] with the tail y (Horner steps fused).
    let z = r * r;
    let v = z * r;
    let p = z.mul_add(z.mul_add(z.mul_add(z.mul_add(S6, S5), S4), S3), S2);
    let sin = r - (-v).mul_add(S1, z.mul_add((-v).mul_add(p, 0.5 * y), -y));
    let zz = z * z;
    let q0 = z.mul_add(z.mul_add(C3, C2), C1);
    let q1 = z.mul_add(z.mul_add(C6, C5), C4);
    let q = (zz * zz).mul_add(q1, z * q0);
    let hz = 0.5 * z;
    let one_hz = 1.0 - hz;
    let cos = one_hz + (((1.0 - one_hz) - hz) + z.mul_add(q, -(r * y)));
    // Quadrant n mod 4 (exact in floating point).
    let k = n - 4.0 * (n * 0.25).floor();
    let odd = k == 1.0 || k == 3.0;
    let (a, b) = if odd { (cos, sin) } else { (sin, cos) };
    let sin = if k >= 2.0 { -a } else { a };
    let cos = if k == 1.0 || k == 2.0 { -b } else { b };
    (sin, cos)
}

/// `(sin, cos)` of a block of angles: the lanes vectorise, an angle beyond [`LIMIT`] takes
/// the platform's `sin_cos`.
#[inline(always)]
pub(crate) fn sin_cos_block(x: &[f64; BLOCK]) -> ([f64; BLOCK], [f64; BLOCK]) {
    let (mut sin, mut cos) = ([0.0; BLOCK], [0.0; BLOCK]);
    for l in 0..BLOCK {
        (sin[l], cos[l]) = lane(x[l]);
    }
    // One comparison for the block (NaN never reaches here: q is screened).
    if x.iter().fold(0.0_f64, |m, a| m.max(a.abs())) > LIMIT {
        for l in 0..BLOCK {
            if x[l].abs() > LIMIT {
                (sin[l], cos[l]) = crate::math::sin_cos(x[l]);
            }
        }
    }
    (sin, cos)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::SplitMix64;
    use std::vec;

    /// Distance of `a` from `b` in units of the spacing of doubles at `b`.
    fn ulps(a: f64, b: f64) -> f64 {
        let spacing = f64::from_bits(b.abs().to_bits() + 1) - b.abs();
        (a - b).abs() / spacing.max(f64::MIN_POSITIVE)
    }

    /// Every lane against `std`'s sine and cosine: joint-sized
    /// angles, angles a hair from multiples of π/2 (where the reduction cancels), tiny,
    /// zero and negative zero, large ones up to the limit and beyond it (the fallback).
    #[test]
    fn lanes_match_std_within_one_ulp() {
        let mut rng = SplitMix64::new(3);
        let mut worst = 0.0_f64;
        let mut cases = vec![
            0.0,
            -0.0,
            1e-300,
            -1e-12,
            LIMIT,
            -LIMIT,
            2.0 * LIMIT,
            -1e9,
            1e300,
        ];
        for k in -40..=40 {
            let base = f64::from(k) * core::f64::consts::FRAC_PI_2;
            for d in [0.0, 1e-15, -1e-9, 3e-7, -0.1] {
                cases.push(base + d);
            }
        }
        for _ in 0..20_000 {
            cases.push(rng.range(-10.0, 10.0));
            cases.push(rng.range(-LIMIT, LIMIT));
        }
        for chunk in cases.chunks(BLOCK - 1) {
            let mut x = [0.0; BLOCK];
            x[..chunk.len()].copy_from_slice(chunk);
            let (s, c) = sin_cos_block(&x);
            for (i, &a) in chunk.iter().enumerate() {
                let (ws, wc) = a.sin_cos();
                for (got, want) in [(s[i], ws), (c[i], wc)] {
                    let e = ulps(got, want);
                    assert!(e <= 1.0, "x = {a:e}: {got:e} vs {want:e} ({e} ulp)");
                    worst = worst.max(e);
                }
            }
        }
        assert!(worst > 0.0, "the lanes are not the library's function");
    }
}
