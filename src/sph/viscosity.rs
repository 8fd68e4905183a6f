//! Monaghan artificial viscosity (Monaghan & Gingold 1983; Monaghan 1992, ARA&A 30:543, eq. 4.1;
//! physics.md §5): for approaching pairs (v_ij · x_ij < 0)
//!
//! Π_ij = (−α c̄_ij μ_ij + β μ_ij²) / ρ̄_ij,  μ_ij = h̄_ij v_ij·x_ij / (r_ij² + (η h̄_ij)²),
//!
//! with bars for pair means and η = 0.1 (so the regulariser is (0.1 h̄)²). It enters the momentum
//! equation as −Σ_j m_j Π_ij ∇_i W_ij and the energy equation as ½ Σ_j m_j Π_ij v_ij·∇_i W_ij (seed
//! eqs. 2–3). In the axisymmetric mode ρ̄ is the mean planar density η̄ = mean of 2π r ρ, so that Π
//! has the scaling of the planar pressure term Q/η² (Brookshaw 2003), and α, β are scaled by 4/5
//! to keep the 3-D effective viscosity ([`super::SphParams::viscosity_coefficients`]).

/// Monaghan Π_ij [m⁵/(kg s²) in 3-D] and the signed μ_ij [m/s] for one pair.
///
/// `vr` = v_ij · x_ij [m²/s], `r2` = r_ij² [m²], `hbar` [m], `cbar` [m/s], `rhobar` [kg/m^D].
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn monaghan(alpha: f64, beta: f64, eta: f64, vr: f64, r2: f64, hbar: f64, cbar: f64, rhobar: f64) -> (f64, f64) {
    if vr >= 0.0 {
        return (0.0, 0.0);
    }
    let e = eta * hbar;
    let mu = hbar * vr / (r2 + e * e);
    ((-alpha * cbar * mu + beta * mu * mu) / rhobar, mu)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viscosity_is_dissipative_and_only_for_approaching_pairs() {
        // Receding pair: no viscosity.
        assert_eq!(monaghan(1.0, 2.0, 0.1, 0.3, 1.0, 1.0, 1.0, 1.0), (0.0, 0.0));
        // Approaching: Π > 0 (a repulsive extra pressure), μ < 0.
        let (pi, mu) = monaghan(1.0, 10.0, 0.1, -0.5, 0.8, 1.0, 2.0, 3.0);
        let mu_ref = -0.5 / (0.8 + 0.01);
        assert!((mu - mu_ref).abs() < 1e-15);
        assert!((pi - (-2.0 * mu_ref + 10.0 * mu_ref * mu_ref) / 3.0).abs() < 1e-14);
        assert!(pi > 0.0);
    }
}
