//! Dense LU factorisation with partial pivoting in a caller buffer (row-major n × n), and the
//! matching forward/back substitution. Pivot indices are stored as `f64` in the caller's `f64`
//! workspace (exact for n < 2⁵³).

use crate::error::{Error, Result};
use crate::math::abs;

/// Factors `a` (row-major, `n × n`) in place as P A = L U; `piv[k]` records the row swapped into
/// position `k`. Returns [`Error::SingularMatrix`] when a pivot is zero or not finite.
pub fn lu_factor(a: &mut [f64], n: usize, piv: &mut [f64]) -> Result<()> {
    if a.len() < n * n || piv.len() < n {
        return Err(Error::WorkspaceTooSmall {
            needed: n * n + n,
            got: a.len() + piv.len(),
        });
    }
    let mut amax: f64 = 0.0;
    for v in a[..n * n].iter() {
        amax = amax.max(abs(*v));
    }
    if !amax.is_finite() {
        return Err(Error::NonFinite { what: "BEM matrix" });
    }
    let tiny = amax * 1e-300_f64.max(f64::EPSILON * 1e-6);
    for k in 0..n {
        let mut p = k;
        let mut best = abs(a[k * n + k]);
        for i in k + 1..n {
            let v = abs(a[i * n + k]);
            if v > best {
                best = v;
                p = i;
            }
        }
        if !(best > tiny) {
            return Err(Error::SingularMatrix { pivot: k });
        }
        piv[k] = p as f64;
        if p != k {
            for c in 0..n {
                a.swap(k * n + c, p * n + c);
            }
        }
        let inv = 1.0 / a[k * n + k];
        for i in k + 1..n {
            let f = a[i * n + k] * inv;
            a[i * n + k] = f;
            if f != 0.0 {
                let (top, bottom) = a.split_at_mut(i * n);
                let rk = &top[k * n + k + 1..k * n + n];
                let ri = &mut bottom[k + 1..n];
                for (x, y) in ri.iter_mut().zip(rk.iter()) {
                    *x -= f * y;
                }
            }
        }
    }
    Ok(())
}

/// Solves A x = b with the factors from [`lu_factor`]; `b` is overwritten by x.
pub fn lu_solve(a: &[f64], n: usize, piv: &[f64], b: &mut [f64]) {
    for k in 0..n {
        let p = piv[k] as usize;
        if p != k {
            b.swap(k, p);
        }
    }
    for i in 0..n {
        let mut s = b[i];
        for j in 0..i {
            s -= a[i * n + j] * b[j];
        }
        b[i] = s;
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for j in i + 1..n {
            s -= a[i * n + j] * b[j];
        }
        b[i] = s / a[i * n + i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_and_detects_singular() {
        // needs pivoting: a[0][0] = 0
        let mut a = [0.0, 2.0, 1.0, 1.0, 1.0, 1.0, 2.0, 1.0, 3.0];
        let x = [1.0, -2.0, 3.0];
        let mut b = [0.0; 3];
        for i in 0..3 {
            b[i] = (0..3).map(|j| a[i * 3 + j] * x[j]).sum();
        }
        let mut piv = [0.0; 3];
        lu_factor(&mut a, 3, &mut piv).unwrap();
        lu_solve(&a, 3, &piv, &mut b);
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-14);
        }
        let mut s = [1.0, 2.0, 2.0, 4.0];
        assert!(matches!(
            lu_factor(&mut s, 2, &mut piv),
            Err(Error::SingularMatrix { pivot: 1 })
        ));
    }
}
