//! The bubble meridian as cubic splines in arclength (Blake, Taib & Doherty 1986): nodes
//! (r_i, z_i), i = 0 … N, from the top pole (i = 0, on the axis) to the bottom pole (i = N, on the
//! axis), with r'' = 0 and z' = 0 at both poles. The normal used throughout is the one pointing
//! **out of the fluid, into the bubble** (seed eq. 11): n = (t_z, −t_r) for the unit tangent t.

use super::quad::GL8;
use super::spline::{spline_eval, spline_second_derivatives, End};
use crate::error::{Error, Result};
use crate::math::{sqrt, PI};

/// A borrowed spline representation of the meridian.
#[derive(Debug, Clone, Copy)]
pub struct Surface<'a> {
    /// Node radii r_i (≥ 0, r_0 = r_N = 0).
    pub r: &'a [f64],
    /// Node heights z_i (z up).
    pub z: &'a [f64],
    /// Spline parameter (arclength) at the nodes.
    pub s: &'a [f64],
    /// Second derivatives of r(s).
    pub mr: &'a [f64],
    /// Second derivatives of z(s).
    pub mz: &'a [f64],
}

/// Elements of scratch that [`build_surface`] needs for `n` nodes (besides `s`, `mr`, `mz`).
pub const fn surface_scratch_len(n: usize) -> usize {
    2 * n
}

/// Fills `s`, `mr`, `mz` for the nodes `r`, `z` (arclength parameter, two refinements from the
/// chord lengths). Needs ≥ 3 nodes, finite values and distinct consecutive nodes.
pub fn build_surface(
    r: &[f64],
    z: &[f64],
    s: &mut [f64],
    mr: &mut [f64],
    mz: &mut [f64],
    scratch: &mut [f64],
) -> Result<()> {
    let n = r.len();
    if n < 3 {
        return Err(Error::OutOfRange {
            what: "number of BEM nodes",
            value: n as f64,
            min: 3.0,
            max: f64::INFINITY,
        });
    }
    if z.len() != n || s.len() != n || mr.len() != n || mz.len() != n {
        return Err(Error::LengthMismatch {
            what: "BEM node arrays",
            expected: n,
            got: z.len().min(s.len()).min(mr.len()).min(mz.len()),
        });
    }
    for i in 0..n {
        if !(r[i].is_finite() && z[i].is_finite()) {
            return Err(Error::NonFinite {
                what: "BEM node position",
            });
        }
    }
    s[0] = 0.0;
    for i in 1..n {
        let d = sqrt((r[i] - r[i - 1]) * (r[i] - r[i - 1]) + (z[i] - z[i - 1]) * (z[i] - z[i - 1]));
        if !(d > 0.0) {
            return Err(Error::InvalidParameter {
                what: "two consecutive BEM nodes coincide",
            });
        }
        s[i] = s[i - 1] + d;
    }
    for _ in 0..2 {
        spline_second_derivatives(s, r, End::Natural, End::Natural, mr, scratch)?;
        spline_second_derivatives(s, z, End::Clamped(0.0), End::Clamped(0.0), mz, scratch)?;
        // new arclength of every segment along the current spline; stored shifted in scratch
        let (acc, _) = scratch.split_at_mut(n);
        acc[0] = 0.0;
        for j in 0..n - 1 {
            let h = s[j + 1] - s[j];
            let mut len = 0.0;
            for &(x, w) in GL8.iter() {
                let (_, dr) = spline_eval(s, r, mr, j, x * h);
                let (_, dz) = spline_eval(s, z, mz, j, x * h);
                len += w * sqrt(dr * dr + dz * dz);
            }
            acc[j + 1] = acc[j] + len * h;
        }
        s.copy_from_slice(&acc[..n]);
    }
    spline_second_derivatives(s, r, End::Natural, End::Natural, mr, scratch)?;
    spline_second_derivatives(s, z, End::Clamped(0.0), End::Clamped(0.0), mz, scratch)?;
    Ok(())
}

impl Surface<'_> {
    /// Number of nodes.
    #[inline]
    pub fn len(&self) -> usize {
        self.r.len()
    }

    /// Always false (a surface has ≥ 3 nodes).
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.r.is_empty()
    }

    /// Parameter length of segment `j`.
    #[inline]
    pub fn seg_len(&self, j: usize) -> f64 {
        self.s[j + 1] - self.s[j]
    }

    /// Position and parameter derivative (r, z, dr/ds, dz/ds) on segment `j` at offset `u`.
    #[inline]
    pub fn point(&self, j: usize, u: f64) -> (f64, f64, f64, f64) {
        let (r, dr) = spline_eval(self.s, self.r, self.mr, j, u);
        let (z, dz) = spline_eval(self.s, self.z, self.mz, j, u);
        (r, z, dr, dz)
    }

    /// Unit tangent (t_r, t_z) at node `i` (along increasing arclength, top → bottom).
    pub fn node_tangent(&self, i: usize) -> (f64, f64) {
        let (j, u) = if i + 1 < self.len() {
            (i, 0.0)
        } else {
            (i - 1, self.seg_len(i - 1))
        };
        let (_, _, dr, dz) = self.point(j, u);
        let l = sqrt(dr * dr + dz * dz);
        (dr / l, dz / l)
    }

    /// Volume enclosed by the surface of revolution and the z-moment ∫ z dV, by Gauss quadrature of
    /// V = ∫ π r² (−dz/ds) ds along the spline.
    pub fn volume_moment(&self) -> (f64, f64) {
        let mut v = 0.0;
        let mut mz = 0.0;
        for j in 0..self.len() - 1 {
            let h = self.seg_len(j);
            for &(x, w) in GL8.iter() {
                let (r, z, _, dz) = self.point(j, x * h);
                let dv = -PI * r * r * dz * w * h;
                v += dv;
                mz += z * dv;
            }
        }
        (v, mz)
    }
}
