//! Two-phase expansion across a material interface with a large jump in smoothing length: a
//! high-pressure ideal-gas sphere (γ = 1.4, ρ = 100 kg/m³, p = 1 GPa; a stand-in for detonation
//! products) expanding in Mie–Grüneisen water, axisymmetric, 6 particles per gas radius.
//!
//! Oracles: (1) total energy Σ m (e + v²/2) is conserved (the axisymmetric scheme conserves it to
//! truncation error); (2) the gas particles' volume Σ m/ρ must equal the volume of the region they
//! occupy, measured independently by the colour-function interface of the SPH → BEM hand-off
//! (`coupling::interface`); (3) the water next to the gas must not be expanded below its reference
//! density (pressure continuity: the gas pushes on the water, so the water at the interface is
//! compressed, not cavitated).
//!
//! (3) is a known defect, so its test is `#[ignore]`d (run with `--ignored`); measured at 12 µs
//! (gas volume 4× its initial volume): energy drift −0.64 %, gas Σ m/ρ / interface volume 0.94,
//! median water density within 2 dx 1009 kg/m³, but 48 % of those water particles sit at the
//! cavitation floor p = 0 while the gas is at ~130 MPa. Mechanism (equator profile): the light
//! outer gas particles are accelerated ~5× faster than the first water row by the initial pressure
//! jump, ram it, rebound; from ~2 µs the first water row lags the second in compression
//! (ρ 1079 vs 1133) and by 4 µs it is at ρ 965, p = 0, between gas at 584 MPa and water at
//! 278 MPa. The same happens in the stage-1 detonation (32 products particles, dx ≈ 1.8 mm), where
//! the first water row is at p = 0 from ~1.5 µs on and the products' Σ m/ρ ends at 9 % of the
//! interface volume at 0.267 ms. Neither the Hernquist–Katz kernel average nor the standard
//! (ρ_i⁻² + ρ_j⁻²) momentum form removes it (the latter breaks energy conservation).
//!
//! The acoustic-Riemann contact treatment (`SphParams::contact_riemann`, Parshikov & Medin 2002;
//! p* and u* instead of p_i + p_j and Π_ij for gas–water pairs, also in their continuity term)
//! removes it: at 12 µs energy drift −0.72 %, gas Σ m/ρ / interface volume 1.04, median water
//! density within 2 dx 1013 kg/m³, 0 % of it cavitated; those tests run with the flag on.

mod sph_common;

use undex::driver::handoff::sph_to_bem;
use undex::driver::sph_par::SphSystem;

const DX: f64 = 1e-3;
const RG: f64 = 6.0 * DX;
const ROUT: f64 = 30.0 * DX;
const RHO_G: f64 = 100.0;
const P_G: f64 = 1.0e9;
/// γ of the gas (`sph_common::gas_sphere_in_water`).
const GAMMA: f64 = 1.4;
const GAS: u32 = 0;

struct Run {
    e0: f64,
    e1: f64,
    v_part: f64,
    v_iface: f64,
    water_rho_med: f64,
    water_cavitated: f64,
    gas_p_med: f64,
    t: f64,
    contact: bool,
}

fn run(t_end: f64, contact_riemann: bool) -> Run {
    let e_g = P_G / ((GAMMA - 1.0) * RHO_G);
    let mut sys = sph_common::gas_sphere_in_water(DX, RG, ROUT, RHO_G, e_g, |p| p.contact_riemann = contact_riemann);
    let energy = |s: &SphSystem<2>| -> f64 {
        (0..s.len())
            .map(|i| s.m[i] * (s.e[i] + 0.5 * (s.v[i][0] * s.v[i][0] + s.v[i][1] * s.v[i][1])))
            .sum()
    };
    let e0 = energy(&sys);
    sys.run_until(t_end, f64::INFINITY).unwrap();
    let e1 = energy(&sys);
    let gas_idx: Vec<usize> = (0..sys.len()).filter(|&i| sys.mat[i] == GAS).collect();
    let v_part: f64 = gas_idx.iter().map(|&i| sys.m[i] / sys.rho[i]).sum();
    let h = sph_to_bem(&sys, GAS, 33).unwrap();
    // Water particles within 2 dx of a gas particle.
    let mut near: Vec<usize> = (0..sys.len())
        .filter(|&i| sys.mat[i] != GAS)
        .filter(|&i| {
            gas_idx.iter().any(|&j| {
                let (a, b) = (sys.x[i][0] - sys.x[j][0], sys.x[i][1] - sys.x[j][1]);
                a * a + b * b < 4.0 * DX * DX
            })
        })
        .collect();
    near.sort_by(|&a, &b| sys.rho[a].partial_cmp(&sys.rho[b]).unwrap());
    let mut gp: Vec<f64> = gas_idx.iter().map(|&i| sys.p[i]).collect();
    gp.sort_by(|a, b| a.partial_cmp(b).unwrap());
    Run {
        e0,
        e1,
        v_part,
        v_iface: h.state.v0,
        water_rho_med: near.get(near.len() / 2).map_or(f64::NAN, |&i| sys.rho[i]),
        water_cavitated: near.iter().filter(|&&i| sys.p[i] <= 1.0).count() as f64 / near.len().max(1) as f64,
        gas_p_med: gp[gp.len() / 2],
        t: sys.t,
        contact: contact_riemann,
    }
}

fn report(r: &Run) {
    println!(
        "contact_riemann {}: t = {:.1} us: energy {:.6e} -> {:.6e} J ({:+.3} %); gas sum m/rho {:.4e} m3 vs interface {:.4e} m3 \
         (ratio {:.3}); water within 2 dx: median rho {:.1} kg/m3, cavitated fraction {:.2}; gas median p {:.1} MPa",
        r.contact,
        r.t * 1e6,
        r.e0,
        r.e1,
        100.0 * (r.e1 / r.e0 - 1.0),
        r.v_part,
        r.v_iface,
        r.v_part / r.v_iface,
        r.water_rho_med,
        r.water_cavitated,
        r.gas_p_med / 1e6
    );
}

#[test]
fn gas_sphere_in_water_conserves_energy() {
    let r = run(12e-6, false);
    report(&r);
    assert!((r.e1 / r.e0 - 1.0).abs() < 0.01, "energy drift over 1 %");
}

/// Known defect (see the module docs): fails at present; run with `--ignored`.
#[test]
#[ignore = "known defect: ~48 % of the water next to a 130 MPa gas sphere cavitates at p = 0 (interface contact treatment missing; issue 3 note)"]
fn gas_volume_matches_interface_and_water_stays_compressed() {
    let r = run(12e-6, false);
    report(&r);
    assert!(
        (r.v_part / r.v_iface - 1.0).abs() < 0.15,
        "gas particle volume vs interface volume"
    );
    assert!(r.water_rho_med > 1000.0, "water at the interface expanded");
    assert!(r.water_cavitated < 0.05, "water at the interface cavitated");
}

/// The same gas sphere with the acoustic-Riemann contact treatment
/// (`SphParams::contact_riemann`, Parshikov & Medin 2002): total energy is still conserved.
#[test]
fn gas_sphere_in_water_conserves_energy_with_contact_riemann() {
    let r = run(12e-6, true);
    report(&r);
    assert!((r.e1 / r.e0 - 1.0).abs() < 0.01, "energy drift over 1 %");
}

/// Oracles (2) and (3) with the acoustic-Riemann contact treatment, which removes the defect.
#[test]
fn gas_volume_matches_interface_and_water_stays_compressed_with_contact_riemann() {
    let r = run(12e-6, true);
    report(&r);
    assert!(
        (r.v_part / r.v_iface - 1.0).abs() < 0.15,
        "gas particle volume vs interface volume"
    );
    assert!(r.water_rho_med > 1000.0, "water at the interface expanded");
    assert!(r.water_cavitated < 0.05, "water at the interface cavitated");
}
