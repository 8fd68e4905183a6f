//! Programmed burn (the seed's "charge detonation"; Wilkins-type lighting-time burn as in hydrocodes,
//! e.g. LS-DYNA `*MAT_HIGH_EXPLOSIVE_BURN`, and Liu, Liu, Zong & Lam 2003, Comput Mech 30:106).
//!
//! Each explosive particle i is lit at t_l,i = min_k (t_k + |x_i − x_k| / D) over the initiation
//! points x_k (lit at t_k), with D the JWL material's detonation velocity. Its pressure is the JWL
//! pressure times the burn fraction F_i = max(F1, F2) (the LS-DYNA programmed-burn rule, Hallquist,
//! LS-DYNA Theory Manual, `*MAT_HIGH_EXPLOSIVE_BURN`), clamped to [0, 1]:
//!
//! * F1 = (t − t_l,i) D / w for t ≥ t_l,i: a ramp over a distance w behind the lighting front (a few
//!   smoothing lengths, [`super::SphParams::burn_width`]; w = 0 switches on at once);
//! * F2 = (1 − ρ0/ρ)/(1 − ρ0/ρ_CJ): compression lights the explosive (β-burn), so that the pressure
//!   rising ahead of the lighting front cannot compress pressureless unburnt explosive without bound.
//!
//! Unburnt, uncompressed explosive carries no pressure until lit. The internal energy e0 is present
//! from the start, so the total energy is conserved exactly.
//!
//! In the axisymmetric mode the distance is measured in the meridian plane, i.e. a point on the axis
//! is a point initiation and an off-axis point lights a ring.

use crate::eos::{Jwl, Material};
use crate::error::{Error, Result};

/// Time part F1 ∈ [0, 1] of the burn fraction at time `t` [s] for a particle lit at `t_light` [s],
/// detonation velocity `d` [m/s] and ramp length `width` [m].
#[inline(always)]
pub fn burn_fraction(t: f64, t_light: f64, d: f64, width: f64) -> f64 {
    if t < t_light {
        return 0.0;
    }
    if width <= 0.0 {
        return 1.0;
    }
    let f = (t - t_light) * d / width;
    if f > 1.0 {
        1.0
    } else {
        f
    }
}

/// Full burn fraction max(F1, F2) of the module docs for a JWL particle of density `rho` [kg/m³].
#[inline(always)]
pub fn burn_fraction_jwl(jwl: &Jwl, t: f64, t_light: f64, rho: f64, width: f64) -> f64 {
    let p = jwl.params();
    let f1 = burn_fraction(t, t_light, p.d_cj, width);
    if f1 >= 1.0 {
        return 1.0;
    }
    let (rho_cj, _, _) = jwl.cj_state();
    let f2 = (1.0 - p.rho0 / rho) / (1.0 - p.rho0 / rho_cj);
    let f = if f2 > f1 { f2 } else { f1 };
    if f > 1.0 {
        1.0
    } else {
        f
    }
}

/// Fills `t_light` [s] for every particle: the lighting time of JWL particles from the initiation
/// `points` [m] lit at `t0` [s] (one time per point), `f64::INFINITY` for other materials.
pub fn lighting_times<const D: usize>(
    x: &[[f64; D]],
    mat: &[u32],
    materials: &[Material],
    points: &[[f64; D]],
    t0: &[f64],
    t_light: &mut [f64],
) -> Result<()> {
    let n = x.len();
    if mat.len() != n || t_light.len() != n {
        return Err(Error::LengthMismatch {
            what: "lighting-time arrays",
            expected: n,
            got: t_light.len(),
        });
    }
    if t0.len() != points.len() {
        return Err(Error::LengthMismatch {
            what: "initiation times",
            expected: points.len(),
            got: t0.len(),
        });
    }
    for i in 0..n {
        let m = materials.get(mat[i] as usize).ok_or(Error::OutOfRange {
            what: "material id",
            value: mat[i] as f64,
            min: 0.0,
            max: materials.len() as f64 - 1.0,
        })?;
        t_light[i] = f64::INFINITY;
        if let Material::Jwl(j) = m {
            let d = j.params().d_cj;
            for (p, &tk) in points.iter().zip(t0) {
                let mut r2 = 0.0;
                for k in 0..D {
                    let t = x[i][k] - p[k];
                    r2 += t * t;
                }
                let t = tk + crate::math::sqrt(r2) / d;
                if t < t_light[i] {
                    t_light[i] = t;
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eos::MieGruneisen;

    #[test]
    fn lighting_times_from_two_points_and_ramp() {
        let mats = [Material::Jwl(Jwl::tnt()), Material::MieGruneisen(MieGruneisen::water())];
        let x = [[0.0], [0.01], [0.05], [0.02]];
        let mat = [0, 0, 0, 1];
        let mut tl = [0.0; 4];
        lighting_times(&x, &mat, &mats, &[[0.0], [0.06]], &[0.0, 1e-6], &mut tl).unwrap();
        let d = 6930.0;
        assert_eq!(tl[0], 0.0);
        assert!((tl[1] - 0.01 / d).abs() < 1e-18);
        assert!((tl[2] - (1e-6 + 0.01 / d)).abs() < 1e-15);
        assert!(tl[3].is_infinite());
        assert_eq!(burn_fraction(0.0, 1e-6, d, 1e-3), 0.0);
        assert!((burn_fraction(1e-6 + 0.5e-3 / d, 1e-6, d, 1e-3) - 0.5).abs() < 1e-9);
        assert_eq!(burn_fraction(1.0, 1e-6, d, 1e-3), 1.0);
    }
}
