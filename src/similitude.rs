//! Empirical similitude laws of underwater explosions (Cole 1948, *Underwater Explosions*; the forms
//! and constants of `reference/physics.md` §3), used as independent references for the simulated
//! shock and bubble. W is the TNT-equivalent charge mass [kg], R the distance [m], H the depth [m].
//!
//! Other explosives enter through a TNT equivalence by detonation energy per mass:
//! PETN → 1.33 (5.706/4.294 MJ/kg, physics.md §3).

use crate::error::{positive, Result};
use crate::math::{cbrt, powf};

/// TNT equivalence factor of PETN by detonation energy per mass (physics.md §3).
pub const PETN_TNT_EQUIVALENCE: f64 = 1.33;

/// Peak shock pressure [Pa]: P_m = 52.4 MPa · (W^{1/3}/R)^{1.13}, valid for R ≳ 10 charge radii.
pub fn shock_peak_pressure(w_tnt: f64, r: f64) -> Result<f64> {
    positive(w_tnt, "charge mass")?;
    positive(r, "distance")?;
    Ok(52.4e6 * powf(cbrt(w_tnt) / r, 1.13))
}

/// Shock decay constant [s]: θ = 0.0925 ms · W^{1/3} (W^{1/3}/R)^{−0.22}.
pub fn shock_decay_time(w_tnt: f64, r: f64) -> Result<f64> {
    positive(w_tnt, "charge mass")?;
    positive(r, "distance")?;
    let w3 = cbrt(w_tnt);
    Ok(0.0925e-3 * w3 * powf(w3 / r, -0.22))
}

/// First bubble period [s]: T = 2.11 s · W^{1/3}/(H + 10.3)^{5/6} (free field, H in m of water).
pub fn bubble_period(w_tnt: f64, depth: f64) -> Result<f64> {
    positive(w_tnt, "charge mass")?;
    positive(depth + 10.3, "depth + 10.3 m")?;
    Ok(2.11 * cbrt(w_tnt) / powf(depth + 10.3, 5.0 / 6.0))
}

/// Maximum bubble radius [m]: R_max = 3.38 m · W^{1/3}/(H + 10.3)^{1/3}.
pub fn bubble_max_radius(w_tnt: f64, depth: f64) -> Result<f64> {
    positive(w_tnt, "charge mass")?;
    positive(depth + 10.3, "depth + 10.3 m")?;
    Ok(3.38 * cbrt(w_tnt) / cbrt(depth + 10.3))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_charge_numbers_of_physics_md() {
        // physics.md §3 [D]: 4 g PETN at H = 1 m gives R_max ≈ 0.263 m and T ≈ 49 ms.
        let w = 0.004 * PETN_TNT_EQUIVALENCE;
        let r = bubble_max_radius(w, 1.0).unwrap();
        let t = bubble_period(w, 1.0).unwrap();
        std::println!("4 g PETN at 1 m: R_max = {r:.4} m, T = {:.2} ms", t * 1e3);
        assert!((r - 0.263).abs() < 0.0015);
        assert!((t - 0.049).abs() < 0.0005);
        // Cole's law at 1 m for 1 kg TNT is the constant itself.
        assert!((shock_peak_pressure(1.0, 1.0).unwrap() - 52.4e6).abs() < 1e-6);
        assert!((shock_decay_time(1.0, 1.0).unwrap() - 0.0925e-3).abs() < 1e-15);
        assert!(shock_peak_pressure(-1.0, 1.0).is_err());
    }
}
