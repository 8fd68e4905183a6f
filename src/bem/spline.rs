//! Cubic splines y(s) through nodes (s_i, y_i) with the end conditions of an axisymmetric meridian.
//!
//! The bubble literature (Taib 1985; Blake, Taib & Doherty 1986, J Fluid Mech 170:479; Wang, Yeo,
//! Khoo & Lam 1996) represents r, z and φ along the meridian by cubic splines in arclength s. At the
//! axis r(s) is odd and z(s), φ(s) are even about the pole, so r uses the natural condition
//! r'' = 0 and z, φ the clamped condition y' = 0 there ([`End`]).

use crate::error::{Error, Result};

/// End condition of a spline at one end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum End {
    /// Zero second derivative (odd function about the end, e.g. r at the axis).
    Natural,
    /// Prescribed first derivative (0 for an even function about the end, e.g. z or φ at the axis).
    Clamped(f64),
}

/// Computes the second derivatives `m` of the cubic spline through `(s[i], y[i])`.
/// `scratch` needs `2 n` elements. Knots must be strictly increasing.
pub fn spline_second_derivatives(
    s: &[f64],
    y: &[f64],
    start: End,
    end: End,
    m: &mut [f64],
    scratch: &mut [f64],
) -> Result<()> {
    let n = s.len();
    if n < 2 || y.len() != n || m.len() != n || scratch.len() < 2 * n {
        return Err(Error::LengthMismatch {
            what: "spline arrays",
            expected: n,
            got: y.len().min(m.len()),
        });
    }
    let (cp, dp) = scratch.split_at_mut(n);
    // Tridiagonal system a_i m_{i-1} + b_i m_i + c_i m_{i+1} = d_i, solved by the Thomas algorithm.
    let h = |i: usize| s[i + 1] - s[i];
    for i in 0..n - 1 {
        if !(h(i) > 0.0) {
            return Err(Error::InvalidParameter {
                what: "spline knots must be strictly increasing",
            });
        }
    }
    // row 0
    let (b0, c0, d0) = match start {
        End::Natural => (1.0, 0.0, 0.0),
        End::Clamped(d) => (h(0) / 3.0, h(0) / 6.0, (y[1] - y[0]) / h(0) - d),
    };
    cp[0] = c0 / b0;
    dp[0] = d0 / b0;
    for i in 1..n - 1 {
        let a = h(i - 1) / 6.0;
        let b = (h(i - 1) + h(i)) / 3.0;
        let c = h(i) / 6.0;
        let d = (y[i + 1] - y[i]) / h(i) - (y[i] - y[i - 1]) / h(i - 1);
        let den = b - a * cp[i - 1];
        cp[i] = c / den;
        dp[i] = (d - a * dp[i - 1]) / den;
    }
    let l = n - 1;
    let (a, b, d) = match end {
        End::Natural => (0.0, 1.0, 0.0),
        End::Clamped(dd) => (h(l - 1) / 6.0, h(l - 1) / 3.0, dd - (y[l] - y[l - 1]) / h(l - 1)),
    };
    let den = b - a * cp[l - 1];
    m[l] = (d - a * dp[l - 1]) / den;
    for i in (0..l).rev() {
        m[i] = dp[i] - cp[i] * m[i + 1];
    }
    Ok(())
}

/// Value and first derivative of the spline on segment `j` at local offset `u` ∈ [0, h_j].
#[inline]
pub fn spline_eval(s: &[f64], y: &[f64], m: &[f64], j: usize, u: f64) -> (f64, f64) {
    let h = s[j + 1] - s[j];
    let v = h - u;
    let a = y[j] / h - m[j] * h / 6.0;
    let b = y[j + 1] / h - m[j + 1] * h / 6.0;
    let val = (m[j] * v * v * v + m[j + 1] * u * u * u) / (6.0 * h) + a * v + b * u;
    let der = (-m[j] * v * v + m[j + 1] * u * u) / (2.0 * h) - a + b;
    (val, der)
}

/// Derivative of the spline at node `i`.
#[inline]
pub fn spline_node_derivative(s: &[f64], y: &[f64], m: &[f64], i: usize) -> f64 {
    if i + 1 < s.len() {
        spline_eval(s, y, m, i, 0.0).1
    } else {
        spline_eval(s, y, m, i - 1, s[i] - s[i - 1]).1
    }
}

/// Segment containing parameter `x` (clamped to the range), found by bisection.
pub fn spline_segment(s: &[f64], x: f64) -> usize {
    let n = s.len();
    if x <= s[0] {
        return 0;
    }
    if x >= s[n - 1] {
        return n - 2;
    }
    let (mut lo, mut hi) = (0usize, n - 1);
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if s[mid] <= x {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_sine_with_axis_conditions() {
        // r = sin s (odd about 0 and π), z = cos s (even): the meridian of the unit sphere.
        let n = 21;
        let s: [f64; 21] = core::array::from_fn(|i| core::f64::consts::PI * i as f64 / (n - 1) as f64);
        let r: [f64; 21] = core::array::from_fn(|i| s[i].sin());
        let z: [f64; 21] = core::array::from_fn(|i| s[i].cos());
        let mut mr = [0.0; 21];
        let mut mz = [0.0; 21];
        let mut scr = [0.0; 42];
        spline_second_derivatives(&s, &r, End::Natural, End::Natural, &mut mr, &mut scr).unwrap();
        spline_second_derivatives(&s, &z, End::Clamped(0.0), End::Clamped(0.0), &mut mz, &mut scr).unwrap();
        let mut err: f64 = 0.0;
        for j in 0..n - 1 {
            let h = s[j + 1] - s[j];
            let x = s[j] + 0.37 * h;
            let (rv, rd) = spline_eval(&s, &r, &mr, j, 0.37 * h);
            let (zv, zd) = spline_eval(&s, &z, &mz, j, 0.37 * h);
            err = err.max((rv - x.sin()).abs()).max((zv - x.cos()).abs());
            err = err.max((rd - x.cos()).abs() / 10.0).max((zd + x.sin()).abs() / 10.0);
        }
        assert!(err < 2e-5, "spline error {err}");
        assert_eq!(spline_segment(&s, 1.0), (1.0 / (s[1] - s[0])) as usize);
    }
}
