//! Stage 1 alone: the seed's charge detonated in water (free field or 0.19 m above the plate), then
//! the SPH → BEM hand-off state extracted from the particles.
//!
//! Run: `cargo run --release --example detonation [-- --near-wall] [--fine | --per-rc N] [--t-end-ms T]`; with
//! `--per-rc N` the stage-1 lattice is graded, N particles per charge column radius near the charge
//! (`Resolution::graded`). Writes
//! `output/detonation_<case>/` (particle frames for ParaView, gauge CSV, log).

use undex::driver::cases::{CaseConfig, Resolution};
use undex::driver::handoff::sph_to_bem;
use undex::driver::output::CaseDir;
use undex::driver::sph_par::SphSystem;
use undex::driver::sph_stage::{run_detonation, PRODUCTS, WATER};
use undex::eos::{isentrope_energy, Eos, MieGruneisen};
use undex::similitude::{shock_peak_pressure, PETN_TNT_EQUIVALENCE};
use undex::sph::FLUID;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let per_rc = args
        .iter()
        .position(|a| a == "--per-rc")
        .map(|k| {
            args.get(k + 1)
                .and_then(|s| s.parse::<usize>().ok())
                .ok_or("--per-rc N")
        })
        .transpose()?;
    let res = match per_rc {
        Some(n) => Resolution::graded(n),
        None if args.iter().any(|a| a == "--fine") => Resolution::fine(),
        None => Resolution::default_run(),
    };
    let mut res = res;
    if let Some(k) = args.iter().position(|a| a == "--t-end-ms") {
        res.t_handoff = 1e-3
            * args
                .get(k + 1)
                .and_then(|s| s.parse::<f64>().ok())
                .ok_or("--t-end-ms T")?;
    }
    let case = if args.iter().any(|a| a == "--near-wall") {
        CaseConfig::near_wall(res)
    } else {
        CaseConfig::free_field(res)
    };
    let dir = CaseDir::create("output", &format!("detonation_{}", case.name))?;
    let log = dir.log()?;
    let det = run_detonation(&case, Some((&dir, &log)))?;
    let w_tnt = det.products_mass * PETN_TNT_EQUIVALENCE;
    for g in &det.gauges {
        let d = (g.pos[0] * g.pos[0] + g.pos[1] * g.pos[1]).sqrt();
        if g.name.starts_with("p_r") {
            let cole = shock_peak_pressure(w_tnt, d)?;
            println!(
                "{:>18}: peak {:8.2} MPa at {:.4} ms; Cole (TNT-equivalent {:.2} g) {:8.2} MPa ({:+.1} %)",
                g.name,
                g.peak / 1e6,
                g.t_peak * 1e3,
                w_tnt * 1e3,
                cole / 1e6,
                100.0 * (g.peak / cole - 1.0)
            );
        } else {
            println!(
                "{:>18}: peak {:8.2} MPa at {:.4} ms",
                g.name,
                g.peak / 1e6,
                g.t_peak * 1e3
            );
        }
    }
    let h = sph_to_bem(&det.sys, PRODUCTS, case.resolution.bem_nodes)?;
    let s = &h.state;
    println!(
        "hand-off at t = {:.3} ms: V0 = {:.4e} m³ (particles {:.4e}), R_eq = {:.2} mm, P0 = {:.3} MPa, \
         mean u_n = {:.1} m/s, products mass {:.4} g (initial {:.4} g)",
        h.t * 1e3,
        s.v0,
        s.v_particles,
        1e3 * (3.0 * s.v0 / (4.0 * std::f64::consts::PI)).cbrt(),
        s.p0 / 1e6,
        s.mean_normal_speed,
        s.gas_mass * 1e3,
        det.products_mass * 1e3
    );
    println!(
        "energies: products internal {:.0} J, products kinetic {:.0} J, water kinetic {:.0} J, P0(mass-weighted) V0/(λ−1) {:.0} J; \
         {} steps in {:.1} s",
        h.products_internal_energy,
        h.products_kinetic_energy,
        h.water_kinetic_energy,
        s.p0 * s.v0 / 0.25,
        det.steps,
        det.wall_time
    );
    let r_eq = (3.0 * s.v0 / (4.0 * std::f64::consts::PI)).cbrt();
    println!(
        "hand-off summary ({}, {} particles): V0 = {:.4e} m³, p0 = {:.3} MPa, products internal energy {:.0} J, \
         R² Ṙ = {:.4} m³/s",
        case.resolution.name,
        det.sys.len(),
        s.v0,
        s.p0 / 1e6,
        h.products_internal_energy,
        r_eq * r_eq * s.mean_normal_speed
    );
    water_energy_budget(
        &det.sys,
        (3.0 * s.v0 / (4.0 * std::f64::consts::PI)).cbrt(),
        case.ambient.p_inf(),
    )?;
    Ok(())
}

/// The water's energy at the hand-off, split into kinetic, reversible compression (the internal
/// energy on the isentrope through the ambient state at the particle's density) and heat (the rest,
/// m (e − e_s(ρ)): what shocks and viscosity left behind), the heat also within 2 R_eq of the charge
/// centre (the water next to the products) and beyond.
fn water_energy_budget(sys: &SphSystem<2>, r_eq: f64, p_inf: f64) -> Result<(), Box<dyn std::error::Error>> {
    let water = MieGruneisen::water();
    let rho0 = water.params().rho0;
    let e_amb = water.energy_from_density_pressure(rho0, p_inf)?;
    let (mut kin, mut comp, mut heat, mut heat_near, mut m_near) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for i in 0..sys.len() {
        if sys.kind[i] != FLUID || sys.mat[i] != WATER {
            continue;
        }
        let m = sys.m[i];
        let v2 = sys.v[i][0] * sys.v[i][0] + sys.v[i][1] * sys.v[i][1];
        kin += 0.5 * m * v2;
        let es = isentrope_energy(&water, rho0, e_amb, sys.rho[i], 200)?;
        comp += m * (es - e_amb);
        let q = m * (sys.e[i] - es);
        heat += q;
        let d = (sys.x[i][0] * sys.x[i][0] + sys.x[i][1] * sys.x[i][1]).sqrt();
        if d < 2.0 * r_eq {
            heat_near += q;
            m_near += m;
        }
    }
    println!(
        "water at the hand-off: kinetic {kin:.0} J, isentropic compression {comp:.0} J, heat m(e - e_s(rho)) {heat:.0} J \
         ({heat_near:.0} J within 2 R_eq = {:.1} mm of the centre, {:.2} g of water there)",
        2e3 * r_eq,
        m_near * 1e3
    );
    Ok(())
}
