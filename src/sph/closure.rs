//! Contact closure ([`super::SphParams::contact_closure`]): a zeroth-order correction of the
//! momentum's pair gradients next to a material contact, antisymmetric pair by pair, such that a
//! uniform pressure exerts no net force on a particle whatever the jump in particle volume across
//! the contact (docs/sph_contact.md).
//!
//! The defect. Every momentum-conserving SPH pressure force carries the term −2 p_i Σ_j V_j ∇̂_iW_ij/ρ_i
//! (∇̂ the momentum's pair gradient). On a lattice of uniform volumes Σ_j V_j ∇̂_iW_ij vanishes; at the
//! shocked explosive–water contact the volumes jump (water 0.59 dx, products 0.8–0.9 dx) and the sum
//! is 0.04–0.07/h on the two particles on either side: each contact particle's own pressure pushes it,
//! a spurious stress of 1–2 GPa at 12–20 GPa, whatever dx is.
//!
//! The closure. The pair gradient becomes
//!
//! g̃_ij = ∇̂_iW_ij − ½ ω_ij (φ_i − φ_j),  ω_ij = −h̄_ij² (∂W/∂r)/r ≥ 0 (W with h̄_ij),
//!
//! which changes sign under i ↔ j like ∇̂_iW_ij (ω is symmetric): the pair forces stay antisymmetric
//! (linear momentum conserved to round-off), and the energy equation takes the same pair gradient as
//! the force (the pair's power is shared out exactly: total energy conserved). The potentials φ_i
//! (one D-vector per particle) solve Σ_j V_j g̃_ij = 0 on the band of particles next to a contact:
//! with γ_i = Σ_j V_j ∇̂_iW_ij and S_i = Σ_j V_j ω_ij,
//!
//! φ_i = (2 γ_i + Σ_j V_j ω_ij φ_j)/S_i,
//!
//! a graph-Laplacian system, solved by `contact_closure` Jacobi sweeps from φ = 0 (the first sweep
//! is the antisymmetrised Shepard correction φ = 2γ/S). φ is zero off the band: particles with a
//! fluid neighbour of another material in their list (band 1) and the fluid neighbours of those
//! (band 2). Only fluid–fluid pairs are closed (wall dummies neither enter the sums nor get the
//! correction), and the continuity equation is untouched (its corrected gradient is exact for linear
//! velocity fields already). On a uniform single-material lattice γ = 0 and φ = 0: the seed's terms.
//! The sweeps are serial over the band (a few particles per contact particle), in index order, from
//! the previous sweep's values only (Jacobi): the result does not depend on the thread count.
//!
//! The idea is that of the zeroth-order consistency of conservative particle schemes (Σ_j V_j
//! ∇W_ij = 0, the "closure" of a particle's effective faces; Vila 1999, Math. Models Methods Appl.
//! Sci. 9:161; Hopkins 2015, MNRAS 450:53 §2.2 for meshless faces; Lind et al. 2012, JCP 231:1499 use
//! the same sum as the particle-shifting criterion); the potential form here is this crate's.

use super::correction::{pair_directions, Correction};
use super::neighbours::{Neighbours, GHOST};
use super::rates::Packed;
use super::SphParams;
use crate::kernel::{Kernel, SUPPORT};
use crate::math::sqrt;

/// Largest number of Jacobi sweeps accepted for [`SphParams::contact_closure`].
pub const MAX_SWEEPS: u32 = 32;

/// The pair (i, j) of fluid particles `pi`, `pj` inside the kernel support: (x_ij, f, h̄) with
/// ∇_iW_ij = f x_ij; None for walls, coincident points and pairs outside the support.
#[inline(always)]
fn fluid_pair<K: Kernel, const D: usize>(k: &K, pi: &Packed<D>, pj: &Packed<D>) -> Option<([f64; D], f64, f64)> {
    if pi.wall != 0.0 || pj.wall != 0.0 {
        return None;
    }
    let mut dx = [0.0; D];
    let mut r2 = 0.0;
    for a in 0..D {
        dx[a] = pi.x[a] - pj.x[a];
        r2 += dx[a] * dx[a];
    }
    let hbar = 0.5 * (pi.h + pj.h);
    let rmax = SUPPORT * hbar;
    if !(r2 < rmax * rmax && r2 != 0.0) {
        return None;
    }
    // The rate pass's expressions: 1/(r² h̄) gives 1/h̄ and 1/r.
    let r = sqrt(r2);
    let inv = 1.0 / (r2 * hbar);
    let h_inv = r2 * inv;
    let f = k.dw_q::<D>(r * h_inv, h_inv) * (r * hbar * inv);
    Some((dx, f, hbar))
}

/// The neighbour `e` of a list (an axis ghost mirrored) with its correction.
#[inline(always)]
fn entry<const D: usize>(packed: &[Packed<D>], corr: &[Correction<D>], e: u32) -> (Packed<D>, Correction<D>) {
    let j = (e & !GHOST) as usize;
    if e & GHOST != 0 {
        (packed[j].mirrored(), corr[j].mirrored())
    } else {
        (packed[j], corr[j])
    }
}

/// Fills φ (and the band) of every particle in `corr`, whose L_i are set ([`super::correction`]):
/// `params.contact_closure` Jacobi sweeps over the band (module docs); φ = 0 elsewhere. Nothing
/// when the closure is off.
pub fn sweeps<K: Kernel, N: Neighbours + ?Sized, const D: usize>(
    k: &K,
    params: &SphParams,
    packed: &[Packed<D>],
    lists: &N,
    corr: &mut [Correction<D>],
) {
    let n = corr.len();
    for c in corr.iter_mut() {
        c.phi = [0.0; D];
        c.band = 0.0;
    }
    if params.contact_closure == 0 {
        return;
    }
    for i in 0..n {
        let pi = &packed[i];
        let next_to_other = pi.wall == 0.0
            && lists.of(i).iter().any(|&e| {
                let pj = &packed[(e & !GHOST) as usize];
                pj.wall == 0.0 && pj.mat != pi.mat
            });
        if next_to_other {
            corr[i].band = 1.0;
        }
    }
    for i in 0..n {
        if corr[i].band != 1.0 {
            continue;
        }
        for &e in lists.of(i) {
            let j = (e & !GHOST) as usize;
            if packed[j].wall == 0.0 && corr[j].band == 0.0 {
                corr[j].band = 2.0;
            }
        }
    }
    for i in 0..n {
        if corr[i].band == 0.0 {
            continue;
        }
        let (pi, ci) = (&packed[i], corr[i]);
        let (mut g, mut s) = ([0.0; D], 0.0);
        for &e in lists.of(i) {
            let (pj, cj) = entry(packed, corr, e);
            if let Some((dx, f, hbar)) = fluid_pair(k, pi, &pj) {
                let (_, dg) = pair_directions(params.gradient_correction, &ci, &cj, &dx);
                for a in 0..D {
                    g[a] += pj.vol * f * dg[a];
                }
                s -= pj.vol * f * hbar * hbar;
            }
        }
        corr[i].gamma = g;
        corr[i].s = s;
    }
    for _ in 0..params.contact_closure {
        for i in 0..n {
            if corr[i].band == 0.0 || corr[i].s <= 0.0 {
                continue;
            }
            let pi = &packed[i];
            let mut sum = [0.0; D];
            for &e in lists.of(i) {
                let (pj, cj) = entry(packed, corr, e);
                if let Some((_, f, hbar)) = fluid_pair(k, pi, &pj) {
                    let w = -pj.vol * f * hbar * hbar;
                    for a in 0..D {
                        sum[a] += w * cj.phi[a];
                    }
                }
            }
            let c = &mut corr[i];
            for a in 0..D {
                c.phi_next[a] = (2.0 * c.gamma[a] + sum[a]) / c.s;
            }
        }
        for c in corr.iter_mut() {
            if c.band != 0.0 && c.s > 0.0 {
                c.phi = c.phi_next;
            }
        }
    }
}

/// The closed pair direction of particle i with neighbour j: `dg` (the momentum's pair direction,
/// ∇̂_iW_ij = f `dg`) plus ½ h̄² (φ_i − φ_j), so that f times it is g̃_ij of the module docs. `dg`
/// unchanged for pairs with a wall dummy (and wherever φ = 0).
#[inline(always)]
pub fn direction<const D: usize>(
    pi: &Packed<D>,
    pj: &Packed<D>,
    ci: &Correction<D>,
    cj: &Correction<D>,
    dg: &[f64; D],
) -> [f64; D] {
    if pi.wall != 0.0 || pj.wall != 0.0 || (ci.band == 0.0 && cj.band == 0.0) {
        return *dg;
    }
    let hbar = 0.5 * (pi.h + pj.h);
    let c = 0.5 * hbar * hbar;
    let mut d = *dg;
    for a in 0..D {
        d[a] += c * (ci.phi[a] - cj.phi[a]);
    }
    d
}
