//! Scalar mathematics for the `no_std` core, backed by [`libm`], and special functions.
//!
//! Everything here is a thin, inlined wrapper so that the rest of the core never calls `std` float
//! methods (unavailable without `std`) and never uses `powf` for an integer power.

pub mod elliptic;

/// The correctly rounded square root. On x86-64 through the SSE2 intrinsic, which the compiler
/// sees as a square root and can vectorise (`sqrtpd`, VEX-encoded when AVX is enabled); libm's
/// `sqrt` is inline assembly (legacy-SSE `sqrtsd`), opaque to the vectoriser, and in code built with
/// AVX its SSE/AVX transitions made the SPH pair loop ten times slower (measured). Both are IEEE
/// square roots: the results are the same bit for bit.
#[inline(always)]
pub fn sqrt(x: f64) -> f64 {
    #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
    {
        use core::arch::x86_64::{_mm_cvtsd_f64, _mm_set_sd, _mm_sqrt_pd};
        // SAFETY: the intrinsics need SSE2, which this branch is compiled for (part of the x86-64
        // baseline); they touch no memory.
        unsafe { _mm_cvtsd_f64(_mm_sqrt_pd(_mm_set_sd(x))) }
    }
    #[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
    {
        libm::sqrt(x)
    }
}

/// Natural exponential.
#[inline(always)]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// Natural logarithm.
#[inline(always)]
pub fn ln(x: f64) -> f64 {
    libm::log(x)
}

/// Real power `x^y` (use [`powi`] for integer exponents).
#[inline(always)]
pub fn powf(x: f64, y: f64) -> f64 {
    libm::pow(x, y)
}

/// Integer power by repeated squaring (no `powf` on hot paths).
#[inline(always)]
pub fn powi(x: f64, n: i32) -> f64 {
    let mut base = if n < 0 { 1.0 / x } else { x };
    let mut e = n.unsigned_abs();
    let mut acc = 1.0;
    while e > 0 {
        if e & 1 == 1 {
            acc *= base;
        }
        base *= base;
        e >>= 1;
    }
    acc
}

/// Absolute value.
#[inline(always)]
pub fn abs(x: f64) -> f64 {
    libm::fabs(x)
}

/// Sine.
#[inline(always)]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}

/// Cosine.
#[inline(always)]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// Two-argument arctangent.
#[inline(always)]
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

/// Cube root.
#[inline(always)]
pub fn cbrt(x: f64) -> f64 {
    libm::cbrt(x)
}

/// Floor.
#[inline(always)]
pub fn floor(x: f64) -> f64 {
    libm::floor(x)
}

/// Hypotenuse √(x² + y²) without undue overflow.
#[inline(always)]
pub fn hypot(x: f64, y: f64) -> f64 {
    libm::hypot(x, y)
}

/// Dot product of two `D`-vectors.
#[inline(always)]
pub fn dot<const D: usize>(a: &[f64; D], b: &[f64; D]) -> f64 {
    let mut s = 0.0;
    for k in 0..D {
        s += a[k] * b[k];
    }
    s
}

/// Euclidean norm of a `D`-vector.
#[inline(always)]
pub fn norm<const D: usize>(a: &[f64; D]) -> f64 {
    sqrt(dot(a, a))
}

/// π.
pub const PI: f64 = core::f64::consts::PI;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn powi_matches_repeated_multiplication() {
        for &x in &[0.3, 1.7, -2.5] {
            let mut m = 1.0;
            for n in 0..10 {
                assert!((powi(x, n) - m).abs() <= 1e-14 * m.abs().max(1.0));
                assert!((powi(x, -n) - 1.0 / m).abs() <= 1e-12 * (1.0 / m).abs().max(1.0));
                m *= x;
            }
        }
    }
}
