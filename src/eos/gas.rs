//! Explosion gas: the ideal gas p = (γ − 1) ρ e, and the seed's adiabatic bubble-gas law
//! (seed eq. 15, after Cole 1948 and Wang & Khoo 2004): P_g = K (W/V_g)^γ with K = 1.39e5 and γ = 1.25.

use super::{check_state, sound_speed_from_c2, Eos};
use crate::error::{finite, positive, Error, Result};
use crate::math::powf;

/// Ideal-gas parameters.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IdealGasParams {
    /// Ratio of specific heats γ [-] (> 1).
    pub gamma: f64,
}

/// A validated ideal gas, p = (γ − 1) ρ e.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IdealGas {
    p: IdealGasParams,
}

impl IdealGas {
    /// Validates γ > 1.
    pub fn new(p: IdealGasParams) -> Result<Self> {
        finite(p.gamma, "gamma")?;
        if p.gamma <= 1.0 {
            return Err(Error::InvalidParameter {
                what: "ideal gas gamma must be > 1",
            });
        }
        Ok(IdealGas { p })
    }

    /// The parameters.
    pub fn params(&self) -> &IdealGasParams {
        &self.p
    }
}

impl Eos for IdealGas {
    #[inline]
    fn pressure_from_density_energy(&self, rho: f64, e: f64) -> Result<f64> {
        check_state(rho, e)?;
        Ok((self.p.gamma - 1.0) * rho * e)
    }

    #[inline]
    fn pressure_sound_speed(&self, rho: f64, e: f64) -> Result<(f64, f64)> {
        check_state(rho, e)?;
        let p = (self.p.gamma - 1.0) * rho * e;
        Ok((p, sound_speed_from_c2(self.p.gamma * p / rho)?))
    }

    #[inline]
    fn energy_from_density_pressure(&self, rho: f64, p: f64) -> Result<f64> {
        check_state(rho, p)?;
        Ok(p / ((self.p.gamma - 1.0) * rho))
    }
}

/// Parameters of the adiabatic (isentropic) gas law P = K ρ^γ.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdiabaticGasParams {
    /// Adiabatic constant K [Pa·(m³/kg)^γ].
    pub k: f64,
    /// Exponent γ [-].
    pub gamma: f64,
}

impl AdiabaticGasParams {
    /// The seed's bubble gas, eq. (15): K = 1.39e5, γ = 1.25 (ρ in kg/m³, P in Pa).
    pub const SEED_BUBBLE: AdiabaticGasParams = AdiabaticGasParams { k: 1.39e5, gamma: 1.25 };
}

/// A validated adiabatic gas law P = K ρ^γ (seed eq. 15 with ρ = W/V_g, eq. 14).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdiabaticGas {
    p: AdiabaticGasParams,
}

impl AdiabaticGas {
    /// Validates K > 0 and γ > 1.
    pub fn new(p: AdiabaticGasParams) -> Result<Self> {
        positive(p.k, "adiabatic constant K")?;
        finite(p.gamma, "gamma")?;
        if p.gamma <= 1.0 {
            return Err(Error::InvalidParameter {
                what: "adiabatic gamma must be > 1",
            });
        }
        Ok(AdiabaticGas { p })
    }

    /// The seed's eq. (15) gas.
    pub fn seed_bubble() -> Self {
        AdiabaticGas {
            p: AdiabaticGasParams::SEED_BUBBLE,
        }
    }

    /// The parameters.
    pub fn params(&self) -> &AdiabaticGasParams {
        &self.p
    }

    /// Pressure [Pa] at gas density ρ [kg/m³].
    #[inline]
    pub fn pressure_from_density(&self, rho: f64) -> Result<f64> {
        positive(rho, "gas density")?;
        Ok(self.p.k * powf(rho, self.p.gamma))
    }

    /// Gas pressure [Pa] of charge mass `w` [kg] filling volume `v` [m³] (seed eqs. 14–15).
    #[inline]
    pub fn pressure_from_mass_volume(&self, w: f64, v: f64) -> Result<f64> {
        positive(w, "charge mass")?;
        positive(v, "bubble volume")?;
        self.pressure_from_density(w / v)
    }

    /// Density [kg/m³] from pressure [Pa], the inverse of eq. (15).
    #[inline]
    pub fn density_from_pressure(&self, p: f64) -> Result<f64> {
        positive(p, "gas pressure")?;
        Ok(powf(p / self.p.k, 1.0 / self.p.gamma))
    }

    /// Bubble volume [m³] at which charge mass `w` [kg] has pressure `p` [Pa].
    #[inline]
    pub fn volume_from_mass_pressure(&self, w: f64, p: f64) -> Result<f64> {
        positive(w, "charge mass")?;
        Ok(w / self.density_from_pressure(p)?)
    }

    /// Internal energy of the gas [J] in volume `v` [m³] at pressure `p` [Pa]: p V/(γ − 1)
    /// (the ideal gas with the same γ, as the BEM energy balance uses).
    #[inline]
    pub fn energy_from_pressure_volume(&self, p: f64, v: f64) -> f64 {
        p * v / (self.p.gamma - 1.0)
    }

    /// Isentropic sound speed [m/s], c² = γ P/ρ.
    #[inline]
    pub fn sound_speed_from_density(&self, rho: f64) -> Result<f64> {
        let p = self.pressure_from_density(rho)?;
        sound_speed_from_c2(self.p.gamma * p / rho)
    }
}

impl Eos for AdiabaticGas {
    #[inline]
    fn pressure_from_density_energy(&self, rho: f64, e: f64) -> Result<f64> {
        check_state(rho, e)?;
        self.pressure_from_density(rho)
    }
    #[inline]
    fn pressure_sound_speed(&self, rho: f64, e: f64) -> Result<(f64, f64)> {
        check_state(rho, e)?;
        let p = self.pressure_from_density(rho)?;
        Ok((p, sound_speed_from_c2(self.p.gamma * p / rho)?))
    }
    #[inline]
    fn energy_from_density_pressure(&self, rho: f64, p: f64) -> Result<f64> {
        check_state(rho, p)?;
        Ok(p / ((self.p.gamma - 1.0) * rho))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eos::testutil::fd_sound_speed;

    #[test]
    fn seed_eq15_and_inverse() {
        let g = AdiabaticGas::seed_bubble();
        // Independent evaluation: 4 g in 1 litre → ρ = 4 kg/m³, P = 1.39e5 · 4^1.25.
        let p = g.pressure_from_mass_volume(0.004, 1e-3).unwrap();
        assert!((p - 1.39e5 * 4f64.powf(1.25)).abs() < 1e-6 * p);
        let v = g.volume_from_mass_pressure(0.004, p).unwrap();
        assert!((v - 1e-3).abs() < 1e-12);
        // Isentropic: P V^γ constant under compression at fixed mass.
        let p2 = g.pressure_from_mass_volume(0.004, 0.5e-3).unwrap();
        assert!((p2 * (0.5e-3f64).powf(1.25) / (p * (1e-3f64).powf(1.25)) - 1.0).abs() < 1e-12);
        assert!(g.pressure_from_mass_volume(0.004, 0.0).is_err());
        assert!(AdiabaticGas::new(AdiabaticGasParams { k: 1.0, gamma: 1.0 }).is_err());
    }

    #[test]
    fn ideal_gas_sound_speed() {
        let g = IdealGas::new(IdealGasParams { gamma: 1.4 }).unwrap();
        let (p, c) = g.pressure_sound_speed(1.0, 2.5).unwrap();
        assert!((p - 1.0).abs() < 1e-15);
        assert!((c - 1.4f64.sqrt()).abs() < 1e-15);
        assert!((c / fd_sound_speed(&g, 1.0, 2.5) - 1.0).abs() < 1e-6);
        assert!(IdealGas::new(IdealGasParams { gamma: 0.9 }).is_err());
    }
}
