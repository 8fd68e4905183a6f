//! Pressure gauges and conservation totals.
//!
//! A gauge at x_g reads the Shepard-normalised kernel interpolant (Shepard 1968; Liu & Liu 2003
//! eq. 4.19) p(x_g) = Σ_j V_j p_j W(x_g − x_j, h_j) / Σ_j V_j W(x_g − x_j, h_j), over fluid particles
//! (and, on request, wall dummies with their extrapolated pressure), with axis images in the
//! axisymmetric mode. V_j is the pair volume (the meridian area in the axisymmetric mode).

use super::neighbours::CellsRef;
use super::rates::Packed;
use super::{Geometry, WALL};
use crate::kernel::{Kernel, SUPPORT};

/// Shepard-normalised pressure [Pa] at `xg` [m]; `None` when no particle is within reach.
pub fn gauge_pressure<K: Kernel, const D: usize>(
    k: &K,
    geometry: Geometry,
    packed: &[Packed<D>],
    kind: &[u32],
    cells: &CellsRef<'_, D>,
    xg: &[f64; D],
    include_walls: bool,
) -> Option<f64> {
    let mut num = 0.0;
    let mut den = 0.0;
    let passes = if geometry.axi() { 2 } else { 1 };
    for pass in 0..passes {
        let mut xq = *xg;
        if pass == 1 {
            xq[0] = -xq[0];
        }
        cells.for_candidates(&xq, 0.0, 0.5 * SUPPORT * 2.0, |j| {
            if !include_walls && kind[j] == WALL {
                return;
            }
            let pj = &packed[j];
            let mut r2 = 0.0;
            for a in 0..D {
                let d = xq[a] - pj.x[a];
                r2 += d * d;
            }
            let (w, _) = k.w_dw::<D>(crate::math::sqrt(r2), pj.h);
            if w > 0.0 {
                num += pj.vol * pj.p * w;
                den += pj.vol * w;
            }
        });
    }
    if den > 0.0 {
        Some(num / den)
    } else {
        None
    }
}

/// Mass, momentum and energy of the fluid particles (walls excluded).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Totals<const D: usize> {
    /// Σ m [kg].
    pub mass: f64,
    /// Σ m v [kg m/s] (axisymmetric: only the axial component is a conserved quantity).
    pub momentum: [f64; D],
    /// Σ m (e + ½|v|² − g·x) [J].
    pub energy: f64,
    /// Σ m ½|v|² [J].
    pub kinetic: f64,
    /// Σ m e [J].
    pub internal: f64,
}

/// Totals over the fluid particles; `gravity` [m/s²] gives the potential energy −m g·x.
pub fn totals<const D: usize>(
    x: &[[f64; D]],
    v: &[[f64; D]],
    e: &[f64],
    m: &[f64],
    kind: &[u32],
    gravity: &[f64; D],
) -> Totals<D> {
    let mut t = Totals {
        mass: 0.0,
        momentum: [0.0; D],
        energy: 0.0,
        kinetic: 0.0,
        internal: 0.0,
    };
    let mut pot = 0.0;
    for i in 0..m.len() {
        if kind[i] == WALL {
            continue;
        }
        t.mass += m[i];
        let mut v2 = 0.0;
        for a in 0..D {
            t.momentum[a] += m[i] * v[i][a];
            v2 += v[i][a] * v[i][a];
            pot -= m[i] * gravity[a] * x[i][a];
        }
        t.kinetic += 0.5 * m[i] * v2;
        t.internal += m[i] * e[i];
    }
    t.energy = t.kinetic + t.internal + pot;
    t
}
