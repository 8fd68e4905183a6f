//! The products' particle volume in an expanding bubble (issue 11, the graded stage-1 stall): a
//! gas sphere as dense as the explosive (ideal gas γ = 1.4, ρ = 1630 kg/m³, e = 4.29 MJ/kg, the
//! JWL TNT's e0, so p = 2.8 GPa; radius 6 dx) expanding in a Steinberg water ball (radius 40 dx,
//! free surface) at rest, axisymmetric, one uniform lattice (dx = 1 mm), the stage's contact
//! treatment (`contact_riemann`) and the kernel-gradient correction of the continuity equation
//! (`GradientCorrection::Continuity`, which since this test also covers the contact pairs).
//!
//! Oracles, neither from the SPH rates: (1) the gas particles' volume Σ m/ρ must equal the volume
//! of the region they occupy, measured independently by the colour-function interface of the
//! SPH → BEM hand-off (`coupling::interface`, as `tests/sph_interface.rs` does); (2) the bubble
//! volume of the exact-symmetry solution of the same problem, the spherical Lagrangian Godunov
//! solver of `driver::sphere1d` (120 cells in the gas, same EoS, free outer surface at p = 0),
//! whose gas volume is its interface node's sphere.
//!
//! Measured (dx = 1 mm; docs/sph_contact.md has the diagnosis):
//!
//! | t [µs] | 3 | 12 | 24 | 48 |
//! |---|---|---|---|---|
//! | raw continuity (the runaway): Σ m/ρ / interface volume | 1.06 | 1.15 | 1.39 | 1.84 |
//! | raw: Σ m/ρ / 1-D sphere | 0.99 | 1.05 | 1.30 | 3.03 |
//! | raw: mean radial first moment D[r] of the gas particles | 1.03 | 1.09 | 1.37 | 2.77 |
//! | corrected continuity (this test): Σ m/ρ / 1-D sphere | | 0.97 | 0.99 | 1.01 |
//! | corrected: interface volume / 1-D sphere | | 0.91 | 0.91 | 0.89 |
//! | corrected: Σ m/ρ / interface volume | | 1.07 | 1.09 | 1.13 |
//!
//! The runaway is a feedback of the raw continuity equation, dρ_i/dt = ρ_i Σ_j V_j v_ij·∇W_ij: its
//! divergence estimate scales with the neighbours' volumes V_j (through the kernel's first moment,
//! D[r] above), so where the gas volumes are too large the gas expands too fast and its volumes
//! grow further; the gas particles' h follows, their kernels fill with water, and the moment error
//! grows (D[r] 2.8 at 48 µs). The first excess comes from the contact pairs (their Riemann u*
//! carries the pressure difference of pairs up to 2.6 h apart). The corrected continuity,
//! ρ_i Σ_j V_j v_ij·(L_i∇W_ij) with L_i = M_i⁻¹, M_i = Σ_j V_j x_ji ⊗ ∇W_ij, is exact for a linear
//! velocity field whatever the V_j, which breaks the feedback; the contact pairs take L_i too
//! (`rates::contact_continuity_corrected`; `tests/sph_contact.rs` checks the exactness across a
//! contact). Mass is carried by the particles and momentum and the pair work keep the raw
//! gradient: mass, momentum and total energy are conserved as before.
//!
//! With it the gas's Σ m/ρ follows the exact bubble within 3 %; what is left between Σ m/ρ and the
//! colour-function interface (7–13 %) is mostly the interface's own lag behind the exact bubble
//! (9–11 % at 6 particles per gas radius), so the bounds below are: Σ m/ρ within 5 % of the exact
//! sphere, and within 15 % of the interface volume (the interface's error against the exact
//! sphere plus the 5 %).

mod sph_common;

use undex::driver::handoff::sph_to_bem;
use undex::driver::sphere1d::{Config, Outer, Sphere1d, Symmetry};
use undex::eos::{Eos, IdealGas, IdealGasParams, Material, MieGruneisen};
use undex::sph::GradientCorrection;

const DX: f64 = 1e-3;
/// Gas radius and water-ball radius [m].
const RG: f64 = 6.0 * DX;
const ROUT: f64 = 40.0 * DX;

/// (Σ m/ρ, interface volume) [m³] of the gas at each time of `times` [s].
fn gas_volumes(rho_g: f64, e_g: f64, times: &[f64]) -> Vec<(f64, f64)> {
    let mut sys = sph_common::gas_sphere_in_water(DX, RG, ROUT, rho_g, e_g, |p| {
        p.contact_riemann = true;
        p.gradient_correction = GradientCorrection::Continuity;
    });
    let mut out = Vec::new();
    for &t in times {
        sys.run_until(t, f64::INFINITY).unwrap();
        let vp: f64 = (0..sys.len())
            .filter(|&i| sys.mat[i] == 0)
            .map(|i| sys.m[i] / sys.rho[i])
            .sum();
        let v_iface = sph_to_bem(&sys, 0, 33).unwrap().state.v0;
        out.push((vp, v_iface));
    }
    out
}

/// The gas volume [m³] of the same problem in exact spherical symmetry (spherical Lagrangian
/// Godunov, `driver::sphere1d`: 120 cells in the gas, the water cells of the same width, free
/// outer surface at p = 0) at each time of `times` [s].
fn gas_volume_1d(rho_g: f64, e_g: f64, times: &[f64]) -> Vec<f64> {
    let gas = IdealGas::new(IdealGasParams { gamma: 1.4 }).unwrap();
    let water = MieGruneisen::water();
    let e_w = water.energy_from_density_pressure(1000.0, 101_325.0).unwrap();
    let ng = 120;
    let d = RG / ng as f64;
    let nw = ((ROUT - RG) / d).round() as usize;
    let nodes: Vec<f64> = (0..=ng + nw).map(|i| i as f64 * d).collect();
    let mat: Vec<usize> = (0..ng + nw).map(|i| usize::from(i >= ng)).collect();
    let rho: Vec<f64> = mat.iter().map(|&m| if m == 0 { rho_g } else { 1000.0 }).collect();
    let e: Vec<f64> = mat.iter().map(|&m| if m == 0 { e_g } else { e_w }).collect();
    let cfg = Config::new(Symmetry::Spherical, Outer::Free { p: 0.0 });
    let mats = vec![Material::IdealGas(gas), Material::MieGruneisen(water)];
    let mut s = Sphere1d::new(cfg, mats, nodes, mat, &rho, &vec![0.0; ng + nw], &e).unwrap();
    times
        .iter()
        .map(|&t| {
            s.run_until(t).unwrap();
            let r = s.nodes()[ng];
            4.0 / 3.0 * std::f64::consts::PI * r * r * r
        })
        .collect()
}

#[test]
fn dense_gas_particle_volume_matches_its_bubble() {
    // Bounds: see the module notes (measured 0.97, 0.99, 1.01 of the exact sphere; 1.07, 1.09, 1.13
    // of the interface volume; the raw continuity: 1.05, 1.30, 3.03 and 1.15, 1.39, 1.84).
    let times = [12e-6, 24e-6, 48e-6];
    let sph = gas_volumes(1630.0, 4.29e6, &times);
    let exact = gas_volume_1d(1630.0, 4.29e6, &times);
    for ((t, (vp, vi)), v1) in times.iter().zip(&sph).zip(&exact) {
        println!(
            "t = {:.0} us: gas sum m/rho / interface volume {:.3}, / 1-D sphere {:.3}; interface / 1-D sphere {:.3}",
            t * 1e6,
            vp / vi,
            vp / v1,
            vi / v1
        );
    }
    for ((vp, vi), v1) in sph.iter().zip(&exact) {
        assert!((vp / v1 - 1.0).abs() < 0.05, "{sph:?} against {exact:?}");
        assert!((vp / vi - 1.0).abs() < 0.15, "{sph:?}");
    }
}
