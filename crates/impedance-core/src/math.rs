//! Scalar functions that work with and without `std`.
//!
//! With feature `std` they call the standard library; otherwise the pure-Rust `libm` crate.

macro_rules! unary {
    ($($(#[$doc:meta])* $name:ident),* $(,)?) => {$(
        $(#[$doc])*
        #[inline(always)]
        #[must_use]
        pub fn $name(x: f64) -> f64 {
            #[cfg(feature = "std")]
            { x.$name() }
            #[cfg(not(feature = "std"))]
            { libm::$name(x) }
        }
    )*};
}

unary!(
    /// Sine of `x` \[rad\].
    sin,
    /// Cosine of `x` \[rad\].
    cos,
    /// Square root.
    sqrt,
    /// Arc cosine \[rad\].
    acos,
    /// Arc sine \[rad\].
    asin,
    /// Hyperbolic tangent.
    tanh,
    /// Exponential.
    exp,
);

/// Natural logarithm.
#[inline(always)]
#[must_use]
pub fn ln(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.ln()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::log(x)
    }
}

/// Four-quadrant arc tangent of `y / x` \[rad\].
#[inline(always)]
#[must_use]
pub fn atan2(y: f64, x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        y.atan2(x)
    }
    #[cfg(not(feature = "std"))]
    {
        libm::atan2(y, x)
    }
}

/// Sine and cosine of `x` \[rad\] together.
#[inline(always)]
#[must_use]
pub fn sin_cos(x: f64) -> (f64, f64) {
    #[cfg(feature = "std")]
    {
        x.sin_cos()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::sincos(x)
    }
}

/// Absolute value.
#[inline(always)]
#[must_use]
pub fn abs(x: f64) -> f64 {
    if x < 0.0 {
        -x
    } else {
        x
    }
}

/// Clamp `x` to `[lo, hi]` (NaN stays NaN).
#[inline(always)]
#[must_use]
pub fn clamp(x: f64, lo: f64, hi: f64) -> f64 {
    if x < lo {
        lo
    } else if x > hi {
        hi
    } else {
        x
    }
}
