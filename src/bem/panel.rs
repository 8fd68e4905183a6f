//! Panel integrals of the axisymmetric boundary integral equation (seed eq. 11).
//!
//! Integrated over the azimuth, the free-space Green's function 1/|x − x'| of a ring source at
//! (r, z) seen from (r0, z0) is (Pozrikidis, *A Practical Guide to Boundary Element Methods*, §6)
//!
//! ∮ dθ/|x − x'| = 4 K(m)/a,  a² = (r + r0)² + (z − z0)²,  b² = (r − r0)² + (z − z0)²,
//! m = 4 r r0/a², m1 = 1 − m = b²/a²,
//!
//! and its derivative along the source normal n' = (n_r, n_z) (pointing out of the fluid) is, with
//! Δz = z − z0 and ∮ dθ/R³ = 4E/(a b²),
//!
//! r ∮ ∂(1/R)/∂n' dθ = −(2/a) [ n_r (E (r² − r0² − Δz²)/b² + K) + 2 n_z r Δz E/b² ].
//!
//! Both kernels (times the source radius r, the azimuthal part of dS) are written as
//! `reg + log · ln(1/m1)` through the split of K and E in [`crate::math::elliptic`]. On a panel
//! that ends at the field node, ln(1/m1) = −ln(m1/σ²) − 2 ln σ (σ: parameter distance from the
//! node); the −ln σ part is integrated with the log-weighted Gauss rule [`GLOG8`], the rest with
//! Gauss–Legendre. At an on-axis field node (r0 = 0) both integrands are bounded (m = 0). Every
//! other panel is integrated by recursive bisection until each piece is shorter than twice its
//! distance to the field point (near-singular quadrature: the opposite side of a thin bubble, or the
//! image panels of a bubble close to the wall).
//!
//! φ and ∂φ/∂n vary linearly in the spline parameter on each panel (linear elements on the cubic
//! spline geometry of Taib 1985 / Blake, Taib & Doherty 1986); every panel contributes to its two
//! end nodes.

use super::quad::{GL2, GL3, GL4, GL8, GLOG8};
use super::surface::Surface;
use crate::math::elliptic::ellip_split;
use crate::math::{ln, sqrt};

/// Kernel terms at one source point: (g_reg, g_log, h_reg, h_log, m1, b²) with
/// g = r ∮ dθ/R = g_reg + g_log ln(1/m1) and h = r ∮ ∂(1/R)/∂n' dθ = h_reg + h_log ln(1/m1).
#[inline(always)]
pub fn ring_kernels(r0: f64, z0: f64, r: f64, z: f64, nr: f64, nz: f64) -> [f64; 6] {
    let dz = z - z0;
    let a2 = (r + r0) * (r + r0) + dz * dz;
    let b2 = (r - r0) * (r - r0) + dz * dz;
    let m1 = b2 / a2;
    let inv_a = 1.0 / sqrt(a2);
    let (pk, qk, pe, qe) = ellip_split(m1);
    let ce = (nr * (r * r - r0 * r0 - dz * dz) + 2.0 * nz * r * dz) / b2;
    let f = -2.0 * inv_a;
    [
        4.0 * r * pk * inv_a,
        4.0 * r * qk * inv_a,
        f * (pe * ce + nr * pk),
        f * (qe * ce + nr * qk),
        m1,
        b2,
    ]
}

/// Full kernels (g, h) at one source point (no singular split).
#[inline(always)]
pub fn ring_gh(r0: f64, z0: f64, r: f64, z: f64, nr: f64, nz: f64) -> (f64, f64) {
    let k = ring_kernels(r0, z0, r, z, nr, nz);
    let l = -ln(k[4]);
    (k[0] + k[1] * l, k[2] + k[3] * l)
}

/// Where the field point sits relative to a panel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PanelMode {
    /// Field point off the panel: adaptive (near-singular) Gauss quadrature.
    Regular,
    /// Field point at the panel's start node, off the axis: log-singular rule.
    SingularStart,
    /// Field point at the panel's end node, off the axis: log-singular rule.
    SingularEnd,
}

/// Maximum bisection depth of the adaptive rule.
const MAX_DEPTH: u32 = 16;

/// Source point on segment `j` at offset `u`, optionally mirrored in the wall plane z = `wall`:
/// (r, z, n_r, n_z, jacobian |dx/ds|).
#[inline(always)]
fn source(surf: &Surface<'_>, j: usize, u: f64, image: Option<f64>) -> (f64, f64, f64, f64, f64) {
    let (r, z, dr, dz) = surf.point(j, u);
    let jac = sqrt(dr * dr + dz * dz);
    let (tr, tz) = (dr / jac, dz / jac);
    match image {
        None => (r, z, tz, -tr, jac),
        Some(w) => (r, 2.0 * w - z, tz, tr, jac),
    }
}

#[inline(always)]
fn dist(r0: f64, z0: f64, p: (f64, f64)) -> f64 {
    sqrt((p.0 - r0) * (p.0 - r0) + (p.1 - z0) * (p.1 - z0))
}

/// Integrals of (g N0, g N1, h N0, h N1) over segment `j` (N0 = 1 − u/h, N1 = u/h) for the field
/// point (r0, z0); `image` = Some(z_wall) integrates over the mirror image of the segment.
pub fn panel_integrals(
    surf: &Surface<'_>,
    j: usize,
    r0: f64,
    z0: f64,
    mode: PanelMode,
    image: Option<f64>,
) -> [f64; 4] {
    let mut out = [0.0; 4];
    let h = surf.seg_len(j);
    match mode {
        PanelMode::Regular => {
            let pa = position(surf, j, 0.0, image);
            let pb = position(surf, j, h, image);
            // an on-axis field node at the end of this panel: bounded integrand, shallow refinement
            let depth = if dist(r0, z0, pa) == 0.0 || dist(r0, z0, pb) == 0.0 {
                MAX_DEPTH - 3
            } else {
                0
            };
            adaptive(surf, j, h, r0, z0, image, 0.0, h, pa, pb, depth, &mut out);
        }
        PanelMode::SingularStart | PanelMode::SingularEnd => {
            let at_start = mode == PanelMode::SingularStart;
            let ln_h = ln(h);
            // log-weighted part: ∫ F2(σ) (−2 ln σ/h) dσ
            for &(x, w) in GLOG8.iter() {
                let sigma = x * h;
                let u = if at_start { sigma } else { h - sigma };
                let (r, z, nr, nz, jac) = source(surf, j, u, None);
                let k = ring_kernels(r0, z0, r, z, nr, nz);
                let wt = 2.0 * w * h * jac;
                let n1 = u / h;
                out[0] += wt * k[1] * (1.0 - n1);
                out[1] += wt * k[1] * n1;
                out[2] += wt * k[3] * (1.0 - n1);
                out[3] += wt * k[3] * n1;
            }
            // smooth part: F1 + F2 (−ln(m1/σ²) − 2 ln h)
            for half in 0..2 {
                let (s0, s1) = if half == 0 { (0.0, 0.5 * h) } else { (0.5 * h, h) };
                for &(x, w) in GL8.iter() {
                    let sigma = s0 + x * (s1 - s0);
                    let u = if at_start { sigma } else { h - sigma };
                    let (r, z, nr, nz, jac) = source(surf, j, u, None);
                    let k = ring_kernels(r0, z0, r, z, nr, nz);
                    let lsm = ln(sigma * sigma / k[4]) - 2.0 * ln_h;
                    let wt = w * (s1 - s0) * jac;
                    let g = k[0] + k[1] * lsm;
                    let hh = k[2] + k[3] * lsm;
                    let n1 = u / h;
                    out[0] += wt * g * (1.0 - n1);
                    out[1] += wt * g * n1;
                    out[2] += wt * hh * (1.0 - n1);
                    out[3] += wt * hh * n1;
                }
            }
        }
    }
    out
}

#[inline(always)]
fn position(surf: &Surface<'_>, j: usize, u: f64, image: Option<f64>) -> (f64, f64) {
    let (r, z, _, _) = surf.point(j, u);
    match image {
        None => (r, z),
        Some(w) => (r, 2.0 * w - z),
    }
}

#[allow(clippy::too_many_arguments)]
fn adaptive(
    surf: &Surface<'_>,
    j: usize,
    h: f64,
    r0: f64,
    z0: f64,
    image: Option<f64>,
    u0: f64,
    u1: f64,
    pa: (f64, f64),
    pb: (f64, f64),
    depth: u32,
    out: &mut [f64; 4],
) {
    let um = 0.5 * (u0 + u1);
    let pm = position(surf, j, um, image);
    let len = dist(pa.0, pa.1, pm) + dist(pm.0, pm.1, pb);
    let d = dist(r0, z0, pa).min(dist(r0, z0, pb)).min(dist(r0, z0, pm));
    if len > 2.0 * d && depth < MAX_DEPTH {
        adaptive(surf, j, h, r0, z0, image, u0, um, pa, pm, depth + 1, out);
        adaptive(surf, j, h, r0, z0, image, um, u1, pm, pb, depth + 1, out);
        return;
    }
    let rule: &[(f64, f64)] = if d > 3.0 * len { &GL4 } else { &GL8 };
    let du = u1 - u0;
    for &(x, w) in rule.iter() {
        let u = u0 + x * du;
        let (r, z, nr, nz, jac) = source(surf, j, u, image);
        if r <= 0.0 {
            continue;
        }
        let (g, hh) = ring_gh(r0, z0, r, z, nr, nz);
        let wt = w * du * jac;
        let n1 = u / h;
        out[0] += wt * g * (1.0 - n1);
        out[1] += wt * g * n1;
        out[2] += wt * hh * (1.0 - n1);
        out[3] += wt * hh * n1;
    }
}

/// Doubles per panel in the quadrature-point cache: midpoint (r, z), chord length of the two
/// halves, one spare, then 2 GL2, 3 GL3, 4 GL4 and 8 GL8 points of (r, z, n_r, n_z,
/// weight·jacobian, u/h).
pub const CACHE_STRIDE: usize = 4 + 17 * 6;

/// Length of the quadrature-point cache for `n` nodes.
pub const fn panel_cache_len(n: usize) -> usize {
    (n - 1) * CACHE_STRIDE
}

/// Precomputes the Gauss points of every panel (positions, normals, weights) so that the
/// assembly evaluates the splines once per panel instead of once per (field point, panel) pair.
pub fn fill_panel_cache(surf: &Surface<'_>, cache: &mut [f64]) {
    for j in 0..surf.len() - 1 {
        let c = &mut cache[j * CACHE_STRIDE..(j + 1) * CACHE_STRIDE];
        let h = surf.seg_len(j);
        let pm = position(surf, j, 0.5 * h, None);
        let pa = (surf.r[j], surf.z[j]);
        let pb = (surf.r[j + 1], surf.z[j + 1]);
        c[0] = pm.0;
        c[1] = pm.1;
        c[2] = dist(pa.0, pa.1, pm) + dist(pm.0, pm.1, pb);
        c[3] = 0.0;
        for (k, &(x, w)) in GL2
            .iter()
            .chain(GL3.iter())
            .chain(GL4.iter())
            .chain(GL8.iter())
            .enumerate()
        {
            let u = x * h;
            let (r, z, nr, nz, jac) = source(surf, j, u, None);
            let o = 4 + 6 * k;
            c[o] = r;
            c[o + 1] = z;
            c[o + 2] = nr;
            c[o + 3] = nz;
            c[o + 4] = w * h * jac;
            c[o + 5] = x;
        }
    }
}

/// [`panel_integrals`] in [`PanelMode::Regular`] using the cache of [`fill_panel_cache`] when one
/// GL4/GL8 rule over the whole panel suffices (the same decision as the first level of the
/// adaptive rule, so the results are identical), and the adaptive rule otherwise.
#[inline]
pub fn panel_integrals_cached(
    surf: &Surface<'_>,
    cache: &[f64],
    j: usize,
    r0: f64,
    z0: f64,
    image: Option<f64>,
) -> [f64; 4] {
    let c = &cache[j * CACHE_STRIDE..(j + 1) * CACHE_STRIDE];
    let (za, zm, zb) = match image {
        None => (surf.z[j], c[1], surf.z[j + 1]),
        Some(w) => (2.0 * w - surf.z[j], 2.0 * w - c[1], 2.0 * w - surf.z[j + 1]),
    };
    let d2 = |r: f64, z: f64| (r - r0) * (r - r0) + (z - z0) * (z - z0);
    let dmin2 = d2(surf.r[j], za).min(d2(c[0], zm)).min(d2(surf.r[j + 1], zb));
    let len = c[2];
    if len * len > 4.0 * dmin2 || dmin2 == 0.0 {
        return panel_integrals(surf, j, r0, z0, PanelMode::Regular, image);
    }
    // a log singularity at distance d from a panel of length ℓ limits Gauss–Legendre with k points
    // to ≈ ρ^(−2k), ρ the Bernstein-ellipse parameter: ≈ 2e-7 for GL2 at d > 12ℓ, ≈ 1e-9 for GL3
    // at d > 6ℓ, GL4 at d > 3ℓ and GL8 at d > ℓ/2
    let (start, count) = if dmin2 > 144.0 * len * len {
        (0, 2)
    } else if dmin2 > 36.0 * len * len {
        (2, 3)
    } else if dmin2 > 9.0 * len * len {
        (5, 4)
    } else {
        (9, 8)
    };
    let mut out = [0.0; 4];
    for k in start..start + count {
        let o = 4 + 6 * k;
        let (r, mut z, nr, mut nz, wt, n1) = (c[o], c[o + 1], c[o + 2], c[o + 3], c[o + 4], c[o + 5]);
        if let Some(w) = image {
            z = 2.0 * w - z;
            nz = -nz;
        }
        if r <= 0.0 {
            continue;
        }
        let (g, hh) = ring_gh(r0, z0, r, z, nr, nz);
        out[0] += wt * g * (1.0 - n1);
        out[1] += wt * g * n1;
        out[2] += wt * hh * (1.0 - n1);
        out[3] += wt * hh * n1;
    }
    out
}
