//! The bubble gas at the BEM → SPH hand-off (seed §2.3.2).
//!
//! * ρ_g = W / V_g (seed eq. 14): the whole charge mass fills the bubble.
//! * P_g = 1.39e5 (W/V_g)^γ, γ = 1.25 (seed eq. 15, after Cole 1948 and Wang & Khoo 2004), through
//!   [`crate::eos::AdiabaticGas`].
//! * Gas velocity: the seed interpolates it linearly from the surrounding water. We interpolate along
//!   the axial line through the particle, between the two points where that line meets the bubble
//!   surface (the upper and lower intersections), using the surface velocities there: the velocity
//!   field is then continuous with the water at the surface and linear inside, as the seed states.

use crate::eos::AdiabaticGas;
use crate::error::{Error, Result};

/// Gas density [kg/m³] and pressure [Pa] of charge mass `w` [kg] in bubble volume `vg` [m³]
/// (seed eqs. 14–15).
pub fn bubble_gas_state(gas: &AdiabaticGas, w: f64, vg: f64) -> Result<(f64, f64)> {
    let p = gas.pressure_from_mass_volume(w, vg)?;
    Ok((w / vg, p))
}

/// Velocity [m/s] inside the bubble at meridian point (pr, pz), linearly interpolated in z between the
/// surface crossings of the line r = pr, with the surface velocity `u_surf` given at the meridian
/// nodes (r, z) (top → bottom) and interpolated linearly along each segment.
///
/// Errors if the line r = pr does not cross the surface twice around pz (point outside the bubble).
pub fn interpolate_gas_velocity(r: &[f64], z: &[f64], u_surf: &[[f64; 2]], pr: f64, pz: f64) -> Result<[f64; 2]> {
    let n = r.len();
    if z.len() != n || u_surf.len() != n {
        return Err(Error::LengthMismatch {
            what: "surface velocity",
            expected: n,
            got: u_surf.len(),
        });
    }
    // Crossings of the vertical line r = pr: nearest above and nearest below pz.
    type Crossing = Option<(f64, [f64; 2])>;
    let (mut above, mut below): (Crossing, Crossing) = (None, None);
    for k in 0..n.saturating_sub(1) {
        let (ra, rb) = (r[k], r[k + 1]);
        if (ra <= pr) != (rb <= pr) || (pr == 0.0 && (ra == 0.0 || rb == 0.0)) {
            let t = if rb != ra { (pr - ra) / (rb - ra) } else { 0.0 };
            let t = t.clamp(0.0, 1.0);
            let zc = z[k] + t * (z[k + 1] - z[k]);
            let u = [
                u_surf[k][0] + t * (u_surf[k + 1][0] - u_surf[k][0]),
                u_surf[k][1] + t * (u_surf[k + 1][1] - u_surf[k][1]),
            ];
            if zc >= pz {
                if above.is_none_or(|(za, _)| zc < za) {
                    above = Some((zc, u));
                }
            } else if below.is_none_or(|(zb, _)| zc > zb) {
                below = Some((zc, u));
            }
        }
    }
    match (above, below) {
        (Some((za, ua)), Some((zb, ub))) => {
            let t = if za > zb { (pz - zb) / (za - zb) } else { 0.5 };
            Ok([ub[0] + t * (ua[0] - ub[0]), ub[1] + t * (ua[1] - ub[1])])
        }
        _ => Err(Error::OutOfRange {
            what: "gas point outside the bubble",
            value: pz,
            min: f64::NAN,
            max: f64::NAN,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::PI;

    #[test]
    fn eq14_15_state() {
        let g = AdiabaticGas::seed_bubble();
        let (rho, p) = bubble_gas_state(&g, 0.004, 0.01).unwrap();
        assert!((rho - 0.4).abs() < 1e-15);
        assert!((p - 1.39e5 * 0.4f64.powf(1.25)).abs() < 1e-9 * p);
        assert!(bubble_gas_state(&g, 0.004, -1.0).is_err());
    }

    #[test]
    fn linear_field_is_reproduced_inside_a_sphere() {
        // Surface velocity of a uniformly translating + axially stretching field u = (0, a + b z):
        // linear in z, so the interpolant must reproduce it exactly inside.
        let n = 65;
        let (mut r, mut z, mut u) = ([0.0; 65], [0.0; 65], [[0.0; 2]; 65]);
        for k in 0..n {
            let th = PI * k as f64 / (n - 1) as f64;
            r[k] = if k == n - 1 { 0.0 } else { 0.5 * th.sin() };
            z[k] = 0.5 * th.cos();
            u[k] = [0.0, 3.0 - 8.0 * z[k]];
        }
        for &(pr, pz) in &[(0.0, 0.1), (0.2, -0.3), (0.45, 0.05), (0.1, 0.45)] {
            let v = interpolate_gas_velocity(&r, &z, &u, pr, pz).unwrap();
            assert!((v[1] - (3.0 - 8.0 * pz)).abs() < 1e-9, "({pr},{pz}): {v:?}");
            assert!(v[0].abs() < 1e-12);
        }
        assert!(interpolate_gas_velocity(&r, &z, &u, 0.6, 0.0).is_err());
    }
}
