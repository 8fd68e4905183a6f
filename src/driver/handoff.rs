//! The two hand-offs of the pipeline on the driver's particle and surface types (seed §2.3).
//!
//! The geometry and the interpolation live in the `no_std` core ([`crate::coupling`]); this module
//! gathers the particle arrays for them and reports what was handed over, so that each hand-off can
//! be checked (volume, pressure, energy, mass, momentum).

use std::prelude::rust_2021::*;

use crate::coupling::interface::{extract_interface, MeridianParticles, SphToBemState};
use crate::coupling::meridian;
use crate::driver::error::{InStage, RunResult};
use crate::driver::sph_par::SphSystem;
use crate::kernel::KernelKind;
use crate::math::PI;
use crate::sph::geometry::r_eff;
use crate::sph::FLUID;

const HANDOFF1: &str = "hand-off SPH -> BEM";

/// The SPH → BEM hand-off: the bubble surface extracted from the particles and what it carries.
#[derive(Debug, Clone)]
pub struct SphToBem {
    /// Time [s].
    pub t: f64,
    /// Meridian nodes r [m], top pole → bottom pole.
    pub r: Vec<f64>,
    /// Meridian nodes z [m].
    pub z: Vec<f64>,
    /// Water velocity (u_r, u_z) at the nodes [m/s].
    pub u: Vec<[f64; 2]>,
    /// Outward normal velocity of the bubble wall at the nodes [m/s].
    pub un_outward: Vec<f64>,
    /// Volume, pressure and mean normal speed from the core extraction.
    pub state: SphToBemState,
    /// Internal energy of the products Σ m e [J].
    pub products_internal_energy: f64,
    /// Kinetic energy of the products [J].
    pub products_kinetic_energy: f64,
    /// Kinetic energy of the water [J].
    pub water_kinetic_energy: f64,
}

/// Kinetic energy [J] of the incompressible monopole afterflow, 2π ρ R³ Ṙ², around a sphere of
/// volume `v0` [m³] whose wall moves out at `un` [m/s] in water of density `rho` [kg/m³]: the
/// water's share of the bubble energy the BEM starts from.
pub fn afterflow_kinetic_energy(v0: f64, un: f64, rho: f64) -> f64 {
    let r = (3.0 * v0 / (4.0 * PI)).cbrt();
    2.0 * PI * rho * r * r * r * un * un
}

/// Extracts the bubble from an axisymmetric particle set (products = material `gas_material`) as
/// `n_nodes` meridian nodes (seed §2.3.1; colour function, see [`crate::coupling::interface`]).
pub fn sph_to_bem(sys: &SphSystem<2>, gas_material: u32, n_nodes: usize) -> RunResult<SphToBem> {
    let idx: Vec<usize> = (0..sys.len()).filter(|&i| sys.kind[i] == FLUID).collect();
    let pos: Vec<[f64; 2]> = idx.iter().map(|&i| sys.x[i]).collect();
    let vel: Vec<[f64; 2]> = idx.iter().map(|&i| sys.v[i]).collect();
    // Meridian area A = m/(2π r ρ) of each particle (regularised on the axis as the solver does).
    let area: Vec<f64> = idx
        .iter()
        .map(|&i| sys.m[i] / (2.0 * PI * r_eff(sys.x[i][0], sys.h[i]) * sys.rho[i]))
        .collect();
    let h: Vec<f64> = idx.iter().map(|&i| sys.h[i]).collect();
    let mass: Vec<f64> = idx.iter().map(|&i| sys.m[i]).collect();
    let p: Vec<f64> = idx.iter().map(|&i| sys.p[i]).collect();
    let mat: Vec<u32> = idx.iter().map(|&i| sys.mat[i]).collect();
    let set = MeridianParticles {
        pos: &pos,
        vel: &vel,
        area: &area,
        h: &h,
        mass: &mass,
        pressure: &p,
        material: &mat,
        gas_material,
    };
    let (mut r, mut z, mut u) = (vec![0.0; n_nodes], vec![0.0; n_nodes], vec![[0.0; 2]; n_nodes]);
    let kernel: KernelKind = sys.params.kernel;
    let state = extract_interface(&kernel, &set, &mut r, &mut z, &mut u).in_stage(HANDOFF1)?;
    let (mut nr, mut nz) = (vec![0.0; n_nodes], vec![0.0; n_nodes]);
    meridian::outward_normals(&r, &z, &mut nr, &mut nz).in_stage(HANDOFF1)?;
    let un_outward = (0..n_nodes).map(|k| u[k][0] * nr[k] + u[k][1] * nz[k]).collect();
    let (mut ei, mut ek_g, mut ek_w) = (0.0, 0.0, 0.0);
    for &i in &idx {
        let v2 = sys.v[i][0] * sys.v[i][0] + sys.v[i][1] * sys.v[i][1];
        if sys.mat[i] == gas_material {
            ei += sys.m[i] * sys.e[i];
            ek_g += 0.5 * sys.m[i] * v2;
        } else {
            ek_w += 0.5 * sys.m[i] * v2;
        }
    }
    Ok(SphToBem {
        t: sys.t,
        r,
        z,
        u,
        un_outward,
        state,
        products_internal_energy: ei,
        products_kinetic_energy: ek_g,
        water_kinetic_energy: ek_w,
    })
}
