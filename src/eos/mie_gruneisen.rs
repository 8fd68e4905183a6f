//! Mie–Grüneisen equation of state for water with a cubic Us–up Hugoniot (seed eqs. 5–6).
//!
//! With μ = ρ/ρ0 − 1 and E = ρ0 e the internal energy per unit *initial* volume (the seed's and
//! LS-DYNA `*EOS_GRUNEISEN` convention; our API takes e per unit mass and converts):
//!
//! * compression (μ > 0, seed eq. 6):
//!   p = ρ0C0²μ[1 + (1 − γ0/2)μ − (a/2)μ²] / [1 − (S1−1)μ − S2 μ²/(μ+1) − S3 μ³/(μ+1)²]² + (γ0 + aμ)E;
//! * expansion (μ ≤ 0, seed eq. 5): p = ρ0C0²μ + (γ0 + aμ)E.
//!
//! Eq. (6) is p_H(μ)(1 − γ0 η/2) + …, i.e. the Hugoniot p_H = ρ0 Us up of the fit
//! Us = C0/(1 − S1η − S2η² − S3η³), η = μ/(1+μ), shifted by the Grüneisen term (Steinberg 1987,
//! UCID-20974). Parameters: Steinberg's water set of docs/physics.md §2 (S2 = −1.986, S3 = 0.2268), and the
//! Rice–Walsh set fitted to measured water Hugoniot data ([`MieGruneisenParams::WATER_RICE_WALSH`]).
//!
//! **Compression limit.** The denominator of eq. (6) equals (1+μ)²(1 − S1η − S2η² − S3η³)², which
//! vanishes at the smallest root η* ∈ (0, 1) of the cubic (if any). States at or beyond
//! μ_max = η*/(1 − η*) return [`Error::CompressionLimit`]; we never return an infinite pressure.
//! (For the Steinberg set the cubic has no root in (0, 1): μ_max = ∞.)
//!
//! **Expansion policy.** Water cannot sustain large tension: the pressure is floored at the
//! cavitation pressure `p_min` (a parameter; 0 Pa in [`MieGruneisenParams::WATER`]),
//! a "pressure cut-off" model as in hydrocodes (e.g. AUTODYN's hydrodynamic tensile limit). The sound
//! speed keeps the unfloored ∂p/∂ρ but uses the floored pressure in its (p/ρ²) ∂p/∂e term, so time
//! steps stay well defined (c² > 0) in cavitated regions.

use super::{check_state, sound_speed_from_c2, Eos};
use crate::error::{finite, positive, Error, Result};

/// Mie–Grüneisen parameters (plain scalars, `#[repr(C)]`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MieGruneisenParams {
    /// Reference density ρ0 [kg/m³].
    pub rho0: f64,
    /// Bulk sound speed C0 [m/s].
    pub c0: f64,
    /// Linear Us–up coefficient S1 [-].
    pub s1: f64,
    /// Quadratic coefficient S2 [-].
    pub s2: f64,
    /// Cubic coefficient S3 [-].
    pub s3: f64,
    /// Grüneisen coefficient γ0 [-].
    pub gamma0: f64,
    /// First-order volume correction a [-].
    pub a: f64,
    /// Cavitation (minimum) pressure [Pa]: pressures below it are floored to it.
    pub p_min: f64,
}

impl MieGruneisenParams {
    /// Water, Steinberg (1987) set (docs/physics.md §2), with a cavitation floor `p_min` = 0 Pa: water
    /// cavitates rather than sustain tension.
    pub const WATER: MieGruneisenParams = MieGruneisenParams {
        rho0: 1000.0,
        c0: 1480.0,
        s1: 2.56,
        s2: -1.986,
        s3: 0.2268,
        gamma0: 0.50,
        a: 0.0,
        p_min: 0.0,
    };

    /// Water fitted to measured Hugoniot data from weak shocks to 25 GPa, "Rice–Walsh water"
    /// (`docs/water_hugoniot.md`, `tests/eos_water_hugoniot.rs`): the same Mie–Grüneisen form and
    /// Grüneisen term as [`Self::WATER`] (ρ0 = 1000 kg/m³, γ0 = 0.5, a = 0, p_min = 0 Pa), with
    ///
    /// * C0 = 1483 m/s, the sound speed of water at 20 °C (Del Grosso & Mader 1972, J. Acoust. Soc.
    ///   Am. 52:1442) and the intercept of Rice & Walsh's fit;
    /// * S1 = 1.75, the weak-shock slope dUs/dup|₀ = (1 + B/2A)/2 for the acoustic nonlinearity
    ///   parameter B/A = 5.0 of water at 20 °C (Beyer 1960, J. Acoust. Soc. Am. 32:719);
    /// * S2 = 1.685, S3 = −3.970: least squares in C0/Us to Rice & Walsh's fit of their
    ///   explosive-driven data, Us = 1.483 + 25.306 log10(1 + up/5.190) km/s (Rice & Walsh 1957,
    ///   J. Chem. Phys. 26:824), at up = 0.75 … 3 km/s (2–20 GPa), with the Us(up) turnover of the
    ///   cubic pushed to η = 0.55 (Us increases with up up to up = 4.3 km/s, 34 GPa).
    ///
    /// Us within 1.5 % of Rice & Walsh over 0.75–3.5 km/s (2–25 GPa), within 1.1 % of the gas-gun
    /// fit of Nagayama et al. (2002) over 0.1–0.5 km/s. Beyond 34 GPa the fitted Hugoniot turns over
    /// (its pressure falls with compression): a water for the range this problem visits, not for
    /// stronger shocks.
    pub const WATER_RICE_WALSH: MieGruneisenParams = MieGruneisenParams {
        rho0: 1000.0,
        c0: 1483.0,
        s1: 1.75,
        s2: 1.685,
        s3: -3.970,
        gamma0: 0.50,
        a: 0.0,
        p_min: 0.0,
    };
}

/// A validated Mie–Grüneisen equation of state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MieGruneisen {
    p: MieGruneisenParams,
    mu_max: f64,
}

/// Smallest root in (0, 1) of f(η) = 1 − S1η − S2η² − S3η³, if any. The cubic can have up to three
/// roots and we need the first: (0, 1) is split at the stationary points of f (the roots of the
/// quadratic f′), so that f is monotone on each piece and the first piece whose right end has f ≤ 0
/// brackets exactly the first root, which bisection then finds to machine precision. A few hundred
/// flops, so validating a parameter set per call stays cheap.
fn first_root(s1: f64, s2: f64, s3: f64) -> Option<f64> {
    let f = |x: f64| 1.0 - x * (s1 + x * (s2 + x * s3));
    // Stationary points: 3 S3 η² + 2 S2 η + S1 = 0 (numerically stable quadratic formula).
    let (a, b, c) = (3.0 * s3, 2.0 * s2, s1);
    let mut st = [f64::NAN; 2];
    if a != 0.0 {
        let disc = b * b - 4.0 * a * c;
        if disc >= 0.0 {
            let q = -0.5 * (b + if b >= 0.0 { 1.0 } else { -1.0 } * crate::math::sqrt(disc));
            st = [q / a, c / q];
        }
    } else if b != 0.0 {
        st[0] = -c / b;
    }
    if st[1] < st[0] {
        st.swap(0, 1);
    }
    let mut ends = [1.0; 3];
    let mut n = 0;
    for x in st {
        if x > 0.0 && x < 1.0 {
            ends[n] = x;
            n += 1;
        }
    }
    let mut lo = 0.0; // f(0) = 1 > 0
    for &end in &ends[..=n] {
        if f(end) <= 0.0 {
            let mut hi = end;
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if f(mid) > 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return Some(lo);
        }
        lo = end;
    }
    None
}

impl MieGruneisen {
    /// Validates the parameters (ρ0, C0 > 0; all finite; γ0 ≥ 0) and computes the compression limit.
    pub fn new(p: MieGruneisenParams) -> Result<Self> {
        positive(p.rho0, "Mie-Grueneisen rho0")?;
        positive(p.c0, "Mie-Grueneisen C0")?;
        for (x, w) in [
            (p.s1, "S1"),
            (p.s2, "S2"),
            (p.s3, "S3"),
            (p.gamma0, "gamma0"),
            (p.a, "a"),
            (p.p_min, "p_min"),
        ] {
            finite(x, w)?;
        }
        if p.gamma0 < 0.0 {
            return Err(Error::InvalidParameter {
                what: "Mie-Grueneisen gamma0 must be >= 0",
            });
        }
        let mu_max = match first_root(p.s1, p.s2, p.s3) {
            Some(eta) => eta / (1.0 - eta),
            None => f64::INFINITY,
        };
        // A Hugoniot denominator with a root at (or rounding to) η = 0 admits no compression at all.
        if mu_max.is_nan() || mu_max <= 0.0 {
            return Err(Error::InvalidParameter {
                what: "Mie-Grueneisen S1, S2, S3 leave no admissible compression (mu_max = 0)",
            });
        }
        Ok(MieGruneisen { p, mu_max })
    }

    /// Steinberg water (docs/physics.md §2).
    pub fn water() -> Self {
        Self::new(MieGruneisenParams::WATER).expect("the built-in water set is valid")
    }

    /// Rice–Walsh water, fitted to measured Hugoniot data ([`MieGruneisenParams::WATER_RICE_WALSH`]).
    pub fn water_rice_walsh() -> Self {
        Self::new(MieGruneisenParams::WATER_RICE_WALSH).expect("the built-in water set is valid")
    }

    /// The parameters.
    pub fn params(&self) -> &MieGruneisenParams {
        &self.p
    }

    /// Largest admissible compression μ_max (∞ when the Hugoniot denominator has no root).
    pub fn compression_limit(&self) -> f64 {
        self.mu_max
    }

    /// Shock velocity Us [m/s] of the cubic fit at particle speed `up` [m/s]: solves
    /// Us = C0/(1 − S1η − S2η² − S3η³) with η = up/Us for its smallest root η (the weakest shock
    /// with that particle speed) by bisection. Errors when the fit has no shock with that `up`
    /// (a set whose Us(up) turns over before it reaches `up`).
    pub fn shock_velocity(&self, up: f64) -> Result<f64> {
        positive(up, "particle speed")?;
        let p = &self.p;
        let f = |eta: f64| 1.0 - eta * (p.s1 + eta * (p.s2 + eta * p.s3));
        // g(η) = C0 η − up f(η) = 0, from −up at η = 0; g is a cubic, so it need not be monotone
        // (a set whose Us(up) turns over): bracket its first sign change on a grid finer than the
        // spacing of a cubic's roots can be resolved at f64 (256 cells), then bisect.
        let g = |eta: f64| p.c0 * eta - up * f(eta);
        let end = first_root(p.s1, p.s2, p.s3).unwrap_or(1.0);
        const CELLS: usize = 256;
        let mut lo = 0.0;
        let mut hi = f64::NAN;
        for k in 1..=CELLS {
            let x = end * k as f64 / CELLS as f64;
            if g(x) >= 0.0 {
                hi = x;
                break;
            }
            lo = x;
        }
        if hi.is_nan() {
            return Err(Error::OutOfRange {
                what: "particle speed",
                value: up,
                min: 0.0,
                max: f64::INFINITY,
            });
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if g(mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok(up / (0.5 * (lo + hi)))
    }

    /// Cold (E = 0) pressure and its μ-derivative.
    #[inline(always)]
    fn cold(&self, mu: f64) -> Result<(f64, f64)> {
        let p = &self.p;
        let k = p.rho0 * p.c0 * p.c0;
        if mu <= 0.0 {
            return Ok((k * mu, k));
        }
        if mu >= self.mu_max {
            return Err(Error::CompressionLimit {
                mu,
                mu_max: self.mu_max,
            });
        }
        let b = 1.0 - 0.5 * p.gamma0;
        let num = k * mu * (1.0 + b * mu - 0.5 * p.a * mu * mu);
        let dnum = k * (1.0 + 2.0 * b * mu - 1.5 * p.a * mu * mu);
        let m1 = mu + 1.0;
        let den = 1.0 - (p.s1 - 1.0) * mu - p.s2 * mu * mu / m1 - p.s3 * mu * mu * mu / (m1 * m1);
        let dden = -(p.s1 - 1.0)
            - p.s2 * (mu * mu + 2.0 * mu) / (m1 * m1)
            - p.s3 * (mu * mu * mu + 3.0 * mu * mu) / (m1 * m1 * m1);
        let d2 = den * den;
        Ok((num / d2, dnum / d2 - 2.0 * num * dden / (d2 * den)))
    }
}

impl Eos for MieGruneisen {
    #[inline]
    fn pressure_from_density_energy(&self, rho: f64, e: f64) -> Result<f64> {
        self.pressure_sound_speed(rho, e).map(|(p, _)| p)
    }

    #[inline]
    fn pressure_sound_speed(&self, rho: f64, e: f64) -> Result<(f64, f64)> {
        check_state(rho, e)?;
        let p = &self.p;
        let mu = rho / p.rho0 - 1.0;
        let (pc, dpc) = self.cold(mu)?;
        let big_e = p.rho0 * e;
        let g = p.gamma0 + p.a * mu;
        let pr = pc + g * big_e;
        // ∂p/∂ρ|_e = (dpc/dμ + a E)/ρ0 ; ∂p/∂e|_ρ = g ρ0.
        let pf = if pr < p.p_min { p.p_min } else { pr };
        // In cavitated (floored) states the (p/ρ²) ∂p/∂e term uses the floored pressure: with the
        // unfloored one, c² turns negative in strong tension (spalled water behind a free surface).
        let c2 = (dpc + p.a * big_e) / p.rho0 + pf / (rho * rho) * g * p.rho0;
        let c = sound_speed_from_c2(c2)?;
        Ok((pf, c))
    }

    #[inline]
    fn energy_from_density_pressure(&self, rho: f64, pr: f64) -> Result<f64> {
        check_state(rho, pr)?;
        let p = &self.p;
        let mu = rho / p.rho0 - 1.0;
        let g = p.gamma0 + p.a * mu;
        if g == 0.0 {
            return Err(Error::InvalidParameter {
                what: "Mie-Grueneisen with zero Grueneisen term cannot invert for energy",
            });
        }
        let (pc, _) = self.cold(mu)?;
        Ok((pr - pc) / (g * p.rho0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eos::testutil::fd_sound_speed;

    #[test]
    fn hugoniot_identity() {
        // On the Hugoniot (Rankine–Hugoniot from the Us–up fit): p_H = ρ0 Us up, ρ = ρ0 Us/(Us − up),
        // e_H = ½ p_H (1/ρ0 − 1/ρ). Eq. (6) at (ρ, e_H) must give p_H.
        let w = MieGruneisen::water();
        let p = w.params();
        for &up in &[50.0, 200.0, 500.0, 1000.0, 2000.0, 3000.0] {
            let us = w.shock_velocity(up).unwrap();
            let eta = up / us;
            // Independent check of the fit itself.
            let f = 1.0 - p.s1 * eta - p.s2 * eta * eta - p.s3 * eta * eta * eta;
            assert!((us - p.c0 / f).abs() < 1e-6 * us);
            let ph = p.rho0 * us * up;
            let rho = p.rho0 * us / (us - up);
            let eh = 0.5 * ph * (1.0 / p.rho0 - 1.0 / rho);
            let pe = w.pressure_from_density_energy(rho, eh).unwrap();
            std::println!(
                "up = {up:6.0} m/s: Us = {us:7.1} m/s, p_H = {:.4} GPa, eq.6 = {:.4} GPa",
                ph / 1e9,
                pe / 1e9
            );
            assert!((pe / ph - 1.0).abs() < 1e-9);
        }
        // docs/physics.md §2: the Steinberg set gives Us ≈ 3.49 km/s at up = 1 km/s.
        let us = w.shock_velocity(1000.0).unwrap();
        assert!((us - 3490.0).abs() < 10.0, "Us(1 km/s) = {us}");
    }

    #[test]
    fn continuous_at_zero_compression() {
        let w = MieGruneisen::new(MieGruneisenParams {
            p_min: -1e12,
            ..MieGruneisenParams::WATER
        })
        .unwrap();
        for &e in &[0.0, 100.0, 1e4] {
            let d = 1e-9;
            let (pl, cl) = w.pressure_sound_speed(1000.0 * (1.0 - d), e).unwrap();
            let (pr, cr) = w.pressure_sound_speed(1000.0 * (1.0 + d), e).unwrap();
            // No jump: across ±d the difference is the bulk modulus times 2d (to first order).
            let k = 1000.0 * 1480.0 * 1480.0;
            assert!(((pr - pl) / (2.0 * k * d) - 1.0).abs() < 1e-3, "{pl} {pr}");
            assert!((cl - cr).abs() < 1e-3, "{cl} {cr}");
        }
        // Bulk modulus at μ = 0: ρ0 C0² = 2.1904 GPa.
        let (_, c) = w.pressure_sound_speed(1000.0, 0.0).unwrap();
        assert!((1000.0 * c * c - 2.1904e9).abs() < 1e3);
    }

    #[test]
    fn sound_speed_matches_finite_difference() {
        let w = MieGruneisen::new(MieGruneisenParams {
            p_min: -1e12,
            ..MieGruneisenParams::WATER
        })
        .unwrap();
        for &(rho, e) in &[
            (1000.0, 200.0),
            (1100.0, 1e4),
            (1500.0, 2e5),
            (1800.0, 6e5),
            (990.0, 50.0),
        ] {
            let (_, c) = w.pressure_sound_speed(rho, e).unwrap();
            let fd = fd_sound_speed(&w, rho, e);
            assert!((c / fd - 1.0).abs() < 1e-5, "rho={rho}: {c} vs {fd}");
        }
    }

    #[test]
    fn compression_limit_is_an_error_not_infinity() {
        // The "+S2" set some codes carry (docs/physics.md §2 sign warning) has a pole at finite μ.
        let stiff = MieGruneisen::new(MieGruneisenParams {
            s2: 1.986,
            s3: 1.2268,
            ..MieGruneisenParams::WATER
        })
        .unwrap();
        let mu_max = stiff.compression_limit();
        assert!(mu_max.is_finite() && mu_max > 0.0);
        // The cubic vanishes there: independent check of the root.
        let eta = mu_max / (1.0 + mu_max);
        let f = 1.0 - 2.56 * eta - 1.986 * eta * eta - 1.2268 * eta * eta * eta;
        assert!(f.abs() < 1e-9);
        let rho = 1000.0 * (1.0 + mu_max * 1.001);
        assert!(matches!(
            stiff.pressure_from_density_energy(rho, 0.0),
            Err(Error::CompressionLimit { .. })
        ));
        let ok = stiff
            .pressure_from_density_energy(1000.0 * (1.0 + 0.9 * mu_max), 0.0)
            .unwrap();
        assert!(ok.is_finite() && ok > 0.0);
        // The Steinberg set has no pole in (0, 1).
        assert!(MieGruneisen::water().compression_limit().is_infinite());
    }

    #[test]
    fn cavitation_floor_and_ambient_energy() {
        let w = MieGruneisen::water();
        assert_eq!(w.pressure_from_density_energy(900.0, 0.0).unwrap(), 0.0);
        // Ambient state: e = p_amb/(γ0 ρ0) gives p_amb at ρ0.
        let e = w.energy_from_density_pressure(1000.0, 101325.0).unwrap();
        assert!((e - 101325.0 / (0.5 * 1000.0)).abs() < 1e-9);
        assert!((w.pressure_from_density_energy(1000.0, e).unwrap() - 101325.0).abs() < 1e-6);
        assert!(w.pressure_from_density_energy(0.0, 0.0).is_err());
        assert!(w.pressure_from_density_energy(1000.0, f64::NAN).is_err());
    }

    #[test]
    fn sets_without_admissible_compression_are_refused() {
        // S1 = 1e300: 1 − S1 η vanishes at η = 1e-300, below the root finder's resolution (2^-200),
        // so μ_max rounds to 0: no compression is admissible and the set must be refused.
        for s1 in [1e300, f64::MAX] {
            let p = MieGruneisenParams {
                s1,
                ..MieGruneisenParams::WATER
            };
            assert!(MieGruneisen::new(p).is_err(), "S1 = {s1} accepted");
        }
        // A stiff but usable set stays accepted (root at η = 1e-3).
        let p = MieGruneisenParams {
            s1: 1e3,
            s2: 0.0,
            s3: 0.0,
            ..MieGruneisenParams::WATER
        };
        assert!(MieGruneisen::new(p).unwrap().compression_limit() > 0.0);
    }

    #[test]
    fn first_root_matches_a_brute_force_scan() {
        // Oracle: the first sign change of f on a fine grid (to the grid spacing), for cubics with
        // none, one and three roots in (0, 1), and the two sets of the docs/physics.md §2 sign warning.
        let sets = [
            (2.56, -1.986, 0.2268),
            (2.56, 1.986, 1.2268),
            (-1.0, 0.0, 0.0),
            (8.25, -18.75, 12.5), // f = −12.5 (η − 0.2)(η − 0.5)(η − 0.8): three roots, first 0.2
            (6.0, -27.5, 36.0),
            (0.5, 0.5, 0.0), // root exactly at η = 1
            (0.0, 0.0, 4.0),
        ];
        assert!((first_root(8.25, -18.75, 12.5).unwrap() - 0.2).abs() < 1e-12);
        for (s1, s2, s3) in sets {
            let f = |x: f64| 1.0 - x * (s1 + x * (s2 + x * s3));
            let n = 1_000_000;
            let brute = (1..n).map(|i| i as f64 / n as f64).find(|&x| f(x) <= 0.0);
            let got = first_root(s1, s2, s3);
            std::println!("S = ({s1}, {s2}, {s3}): first root {got:?}, scan {brute:?}");
            match (got, brute) {
                (Some(g), Some(b)) => assert!((g - b).abs() <= 1.0 / n as f64, "{g} vs {b}"),
                (None, None) => {}
                (Some(g), None) => assert!(g > 1.0 - 1.0 / n as f64, "root {g} the scan did not see"),
                (None, Some(b)) => panic!("missed the root near {b}"),
            }
        }
    }
}
