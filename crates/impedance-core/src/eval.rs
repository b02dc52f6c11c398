//! How the kernels that dominate a control step evaluate their arithmetic: forward
//! kinematics, the world inertias and the chain mass matrix are written once over [`Eval`]
//! and compiled twice — [`Plain`] (every target) and [`Fused`] (one rounding per
//! multiply-add, the joints' sines a block at a time, vectorised) — and [`eval_dispatch!`]
//! picks one per call from the CPU. The two differ only by rounding (a few units in the last
//! place).

/// How many joints' sines a kernel takes at once, before their chain of products: all of a
/// 7-joint arm's (the platform's `sin_cos` calls then do not wait on the chain; the lanes fill
/// two AVX registers).
pub(crate) const BLOCK: usize = 8;

/// The arithmetic of a kernel.
pub(crate) trait Eval: Copy {
    /// Whether forward kinematics carries a chain's parent pose in registers, and takes the
    /// z-chain path, or reads each parent back from `Data` on the general path. Measured on
    /// the Gen3: the first is faster fused (reading back waits on the store), the second
    /// plain (the z-chain path there stalls on its own stores).
    const CHAIN_IN_REGISTERS: bool;

    /// `a · b + c`.
    fn mad(a: f64, b: f64, c: f64) -> f64;

    /// `(sin, cos)` of the first `n ≤ BLOCK` angles of `x` (the other lanes unspecified).
    fn sin_cos_block(x: &[f64; BLOCK], n: usize) -> ([f64; BLOCK], [f64; BLOCK]);
}

/// Two roundings per multiply-add and the platform's `sin_cos` (every target).
#[derive(Clone, Copy)]
pub(crate) struct Plain;

impl Eval for Plain {
    const CHAIN_IN_REGISTERS: bool = false;

    #[inline(always)]
    fn mad(a: f64, b: f64, c: f64) -> f64 {
        a * b + c
    }

    #[inline(always)]
    fn sin_cos_block(x: &[f64; BLOCK], n: usize) -> ([f64; BLOCK], [f64; BLOCK]) {
        let (mut sin, mut cos) = ([0.0; BLOCK], [1.0; BLOCK]);
        for l in 0..n.min(BLOCK) {
            (sin[l], cos[l]) = crate::math::sin_cos(x[l]);
        }
        (sin, cos)
    }
}

/// One rounding per multiply-add (one instruction inside a function compiled for FMA), and
/// sines and cosines by [`lanes::sin_cos_block`], which vectorises (two AVX registers).
#[derive(Clone, Copy)]
#[cfg(feature = "std")]
pub(crate) struct Fused;

#[cfg(feature = "std")]
impl Eval for Fused {
    const CHAIN_IN_REGISTERS: bool = true;

    #[inline(always)]
    fn mad(a: f64, b: f64, c: f64) -> f64 {
        a.mul_add(b, c)
    }

    #[inline(always)]
    fn sin_cos_block(x: &[f64; BLOCK], _n: usize) -> ([f64; BLOCK], [f64; BLOCK]) {
        lanes::sin_cos_block(x)
    }
}

/// Whether this CPU has fused multiply-add (detected once by `std`, then a cached load).
#[cfg(all(feature = "std", target_arch = "x86_64"))]
#[inline(always)]
pub(crate) fn fused_available() -> bool {
    std::is_x86_feature_detected!("fma")
}

/// `eval_dispatch! { fn name(args…) -> R = f; }` defines `name`, which calls `f::<Fused>`
/// compiled for FMA where the CPU has it (x86-64 with `std`: detected at run time; AArch64
/// with `std`: always, FMA is part of the base architecture), else `f::<Plain>`.
macro_rules! eval_dispatch {
    ($(#[$m:meta])* $vis:vis fn $name:ident($($a:ident: $t:ty),* $(,)?) $(-> $r:ty)? = $f:ident;) => {
        $(#[$m])*
        #[inline]
        $vis fn $name($($a: $t),*) $(-> $r)? {
            #[cfg(all(feature = "std", target_arch = "x86_64"))]
            {
                #[target_feature(enable = "fma")]
                fn fused($($a: $t),*) $(-> $r)? {
                    $f::<$crate::eval::Fused>($($a),*)
                }
                if $crate::eval::fused_available() {
                    // SAFETY: the CPU has FMA (checked on the line above), the one feature
                    // `fused` is compiled for. The crate's only unsafe operation.
                    #[allow(unsafe_code)]
                    return unsafe { fused($($a),*) };
                }
            }
            #[cfg(all(feature = "std", target_arch = "aarch64"))]
            return $f::<$crate::eval::Fused>($($a),*);
            #[allow(unreachable_code)]
            $f::<$crate::eval::Plain>($($a),*)
        }
    };
}
pub(crate) use eval_dispatch;

#[cfg(feature = "std")]
pub(crate) mod lanes;
