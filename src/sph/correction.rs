//! Kernel-gradient correction (Randles & Libersky 1996, CMAME 139:375, eq. 27; Bonet & Lok 1999,
//! CMAME 180:97, eq. 42): per particle the matrix
//!
//! L_i = M_i⁻¹,  M_i = Σ_j V_j (x_j − x_i) ⊗ ∇_iW_ij
//!
//! (V_j the pair volume, [`super::rates::Packed::vol`]; every neighbour inside the support: fluid,
//! wall dummies and the axis mirror images), so that the corrected gradient ∇̃_iW_ij = L_i ∇_iW_ij
//! gives Σ_j V_j (x_j − x_i) ⊗ ∇̃_iW_ij = I: the discrete divergence Σ_j V_j (v_j − v_i)·∇̃_iW_ij of
//! a linear velocity field is then exact, whatever the lattice, its perturbation or h/dx. (M is
//! symmetric, since ∇_iW_ij ∥ x_i − x_j for a radial kernel, so L_i = M_i⁻ᵀ.) Uncorrected, the cubic
//! spline's first moment on a 1-D lattice with h = 1.3 dx is 1.0224: the continuity equation
//! compresses 2.2 % too fast for a given velocity divergence, and the density a particle carries
//! drifts away from its actual volume (docs/sph_gradient_correction.md).
//!
//! How the rates use L ([`GradientCorrection`], [`super::rates::particle_rate`]):
//!
//! * continuity: dρ_i/dt = ρ_i Σ_j V_j v_ij·(L_i ∇_iW_ij), the consistent divergence (mass is
//!   carried by the particles, so any form conserves it);
//! * momentum and energy ([`GradientCorrection::Full`]): the pair gradient is the symmetrised
//!   ½(L_i + L_j) ∇_iW_ij, which changes sign under i ↔ j like ∇_iW_ij itself, so the pair forces
//!   stay antisymmetric (linear momentum conserved to round-off in Cartesian runs) and the energy
//!   equation takes the same pair gradient as the force (total energy conserved pair by pair). On a
//!   regular lattice L_i = L_j and the pressure gradient is first-order consistent as well. Angular
//!   momentum is not conserved exactly (the corrected pair force is not along x_ij);
//! * [`GradientCorrection::FullLimited`]: the momentum and energy pair gradient ½(L̃_i + L̃_j)
//!   ∇_iW_ij with L̃ = I + ψ (L − I), ψ from the range of h over the support ([`limiter`]): the
//!   full correction where the support is uniform, the raw gradient across a shock front or a
//!   contact, where L varies from particle to particle and the symmetrised form would add a force
//!   ≈ −p ∇L/ρ (a steady water shock +6–8 % with `Full`, within 1 % with this;
//!   docs/sph_contact.md). Still symmetric in (i, j): momentum and energy conserved as with `Full`;
//! * the axisymmetric mode: the meridian-plane (r, z) pair gradients are corrected (V_j the
//!   meridian-plane volume); the continuity hoop term −ρ_i v_r,i/r_i takes the factor
//!   Σ_j V_j (r_j − r_i)(L_i∇W)_r = 1 (exactly, by construction) in place of the uncorrected D[r],
//!   while the hoop force keeps D[r] evaluated with the force's own pair gradient (the balance of a
//!   uniform pressure against the pair term, see [`super::rates::Rate::dr`]);
//! * unchanged: the Riemann pairs (contact and wall, [`super::rates::contact_pair`],
//!   [`super::rates::wall_pair`]) and the density diffusion keep the raw gradient; the velocity
//!   gradients of the reconstructed viscosity ([`super::rates::velocity_gradient`]) are
//!   first-order consistent already (G = B M⁻¹ over the fluid neighbours).
//!
//! Where M is singular or nearly so (an isolated particle, a particle whose neighbours do not span
//! the space, a sparse free surface) the correction is not applied: L = I, [`Correction::active`]
//! = 0, deterministically ([`L_MAX`]).

use super::neighbours::Neighbours;
use super::rates::{correction_one, Packed};
use super::viscosity::{mirrored_gradient, right_divide};
use crate::kernel::Kernel;

/// Which equations use the corrected kernel gradient ([`super::SphParams::gradient_correction`]).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GradientCorrection {
    /// The seed's raw kernel gradient everywhere.
    #[default]
    Off = 0,
    /// The continuity equation only (L_i ∇_iW_ij); momentum and energy keep the raw gradient.
    Continuity = 1,
    /// Continuity with L_i ∇_iW_ij, momentum and energy with ½(L_i + L_j) ∇_iW_ij.
    Full = 2,
    /// As [`GradientCorrection::Full`], but momentum and energy with ½(L̃_i + L̃_j) ∇_iW_ij,
    /// L̃ = I + ψ (L − I), where the weight ψ ([`Correction::psi`], [`limiter`]) switches the
    /// correction of the pair force off where the particle volumes (hence h) vary across the
    /// support, as in a shock front: there the pair-to-pair variation of ½(L_i + L_j) is a
    /// spurious force (about −p ∇L/ρ) that over-drives a water shock by 6–8 %
    /// (docs/sph_contact.md). The continuity keeps the full L_i.
    FullLimited = 3,
}

impl GradientCorrection {
    /// Whether any equation is corrected (the pass of [`correction`] is needed).
    #[inline(always)]
    pub fn on(self) -> bool {
        self != GradientCorrection::Off
    }
}

/// The correction of one particle: L_i = M_i⁻¹ [-] (identity where not applied) and whether it is
/// applied (1) or not (0, M singular or ill-conditioned).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Correction<const D: usize> {
    /// L_i [-] (row-major: L[a][b]).
    pub l: [[f64; D]; D],
    /// 1 where L_i = M_i⁻¹ is applied, 0 where L_i = I (fallback).
    pub active: f64,
    /// Weight ψ ∈ [0, 1] of the correction in the momentum and energy pair terms with
    /// [`GradientCorrection::FullLimited`] ([`limiter`]; 1 in a uniform support, 0 in a shock
    /// front); unused by the other modes.
    pub psi: f64,
}

impl<const D: usize> Default for Correction<D> {
    fn default() -> Self {
        Correction {
            l: identity(),
            active: 0.0,
            psi: 1.0,
        }
    }
}

impl<const D: usize> Correction<D> {
    /// The mirror image across the axis r = 0 (r → −r): the mixed (r, z) entries change sign.
    #[inline(always)]
    pub fn mirrored(&self) -> Self {
        Correction {
            l: mirrored_gradient(&self.l),
            active: self.active,
            psi: self.psi,
        }
    }
}

/// Largest magnitude of an entry of L = M⁻¹ that is accepted [-]: a particle whose moment matrix
/// would amplify a gradient more than threefold in some direction (fewer than about a third of a
/// full support's neighbours on one side) keeps the raw gradient. A half-space (flat free surface or
/// wall without dummies) gives L ≈ 2 in the normal direction and is corrected.
pub const L_MAX: f64 = 3.0;

/// Range of h_max/h_min over a particle's fluid neighbours inside the support (the particle
/// itself included) over which the limiter weight ψ of [`GradientCorrection::FullLimited`] falls
/// linearly from 1 to 0 ([`limiter`]). A uniform lattice has 1, since h = κ V^(1/D) follows the
/// volume; across a water shock front ≈ 1.7 (h from 1.3 to 0.75 dx at the piston's 14.5 GPa), at
/// the products–water contact after the shock ≈ 1.45, at a 2:1 grading step 2. Chosen from the
/// piston test (docs/sph_contact.md, "Third round"): a step to ψ = 0 at 1.05 and ramps over
/// 1.025–1.05 and 1.05–1.10 all put the shock within 1 % of its Hugoniot; the ramp 1.025–1.05 was
/// unstable in the detonation slab at n = 800, this one is not.
pub const PSI_H_RATIO: (f64, f64) = (1.05, 1.10);

/// The limiter weight ψ of [`GradientCorrection::FullLimited`] from the smoothing-length range
/// [`h_min`, `h_max`] of the support: 1 for h_max/h_min ≤ [`PSI_H_RATIO`].0, 0 from
/// [`PSI_H_RATIO`].1 on, linear between. Where the volumes vary across the support, L_i varies
/// from particle to particle (the moment of a non-uniform neighbourhood: 0.99 at the foot of a
/// water shock, 1.077 at its back, 1.022 on either plateau), and any antisymmetric pair force
/// built from it carries the spurious Σ_j V_j L_j ∇W ≈ ∇L (times 2 p_i): the correction of the
/// force is then dropped (the raw pair force, whose telescoping sum is what gives a shock its
/// Rankine–Hugoniot jump). In uniform or smoothly varying regions, where ∇L is negligible, the
/// full correction applies.
#[inline(always)]
pub fn limiter(h_min: f64, h_max: f64) -> f64 {
    let (lo, hi) = PSI_H_RATIO;
    let ratio = h_max / h_min;
    let t = (hi - ratio) / (hi - lo);
    if t >= 1.0 {
        1.0
    } else if t > 0.0 {
        t
    } else {
        0.0 // also a NaN ratio (h_min = 0 cannot occur for a fluid particle)
    }
}

fn identity<const D: usize>() -> [[f64; D]; D] {
    let mut m = [[0.0; D]; D];
    for (a, row) in m.iter_mut().enumerate() {
        row[a] = 1.0;
    }
    m
}

/// The correction of particle `i` from its list: M_i summed over every neighbour inside the
/// kernel support (W with h̄_ij, the same pairs as the rates; axis ghosts mirrored), in lane
/// groups in list order, the upper triangle: the fluid neighbours' part is the moment matrix of
/// [`super::rates::velocity_gradient`] (with the reconstructed viscosity both are summed in one
/// sweep, [`super::rates::gradient_and_correction_with`]), the wall dummies' a sum of its own,
/// added at the end; then L from M ([`finish`]).
/// Wall particles get the identity (they have no rates).
#[inline]
pub fn correction<K: Kernel, N: Neighbours + ?Sized, const D: usize>(
    k: &K,
    packed: &[Packed<D>],
    lists: &N,
    i: usize,
) -> Correction<D> {
    correction_one(k, packed, lists, i)
}

/// The correction from the moment matrix `m` = M_i: L = M⁻¹ (Cramer's rule, [`right_divide`]),
/// applied; the identity with `active` = 0 where M is singular or L has an entry beyond
/// [`L_MAX`]. `hr` = (h_min, h_max) of the fluid neighbours inside the support (the particle
/// itself included) gives the limiter weight ψ ([`limiter`]). The one place where L is formed
/// from the moments.
#[inline]
pub fn finish<const D: usize>(m: &[[f64; D]; D], hr: (f64, f64)) -> Correction<D> {
    let Some(l) = right_divide(&identity(), m) else {
        return Correction::default();
    };
    let ok = l
        .iter()
        .flatten()
        .all(|x| x.is_finite() && crate::math::abs(*x) <= L_MAX);
    if !ok {
        return Correction::default();
    }
    Correction {
        l,
        active: 1.0,
        psi: limiter(hr.0, hr.1),
    }
}

/// L x [m] for a pair separation `x` [m].
#[inline(always)]
pub fn apply<const D: usize>(l: &[[f64; D]; D], x: &[f64; D]) -> [f64; D] {
    let mut y = [0.0; D];
    for a in 0..D {
        for b in 0..D {
            y[a] += l[a][b] * x[b];
        }
    }
    y
}

/// The corrected pair directions of particle i with neighbour j for the separation `dx` = x_i −
/// x_j (∇_iW_ij = f dx): (L_i dx, the continuity's) and (the momentum and energy's: ½(L_i + L_j) dx
/// with [`GradientCorrection::Full`], ½(L̃_i + L̃_j) dx with [`GradientCorrection::FullLimited`]
/// (L̃ = I + ψ (L − I), so L̃ x = x + ψ (L x − x)), dx otherwise). Both symmetrised forms are
/// symmetric in (i, j) and multiply dx, so they change sign with it: the pair force stays
/// antisymmetric.
#[inline(always)]
pub fn pair_directions<const D: usize>(
    mode: GradientCorrection,
    ci: &Correction<D>,
    cj: &Correction<D>,
    dx: &[f64; D],
) -> ([f64; D], [f64; D]) {
    let a = apply(&ci.l, dx);
    let b = match mode {
        GradientCorrection::Full | GradientCorrection::FullLimited => apply(&cj.l, dx),
        _ => return (a, *dx),
    };
    let mut g = [0.0; D];
    if mode == GradientCorrection::Full {
        for k in 0..D {
            g[k] = 0.5 * (a[k] + b[k]);
        }
    } else {
        for k in 0..D {
            g[k] = 0.5 * ((dx[k] + ci.psi * (a[k] - dx[k])) + (dx[k] + cj.psi * (b[k] - dx[k])));
        }
    }
    (a, g)
}
