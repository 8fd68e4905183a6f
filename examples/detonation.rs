//! Stage 1 alone: the seed's charge detonated in water (free field or 0.19 m above the plate), then
//! the SPH → BEM hand-off state extracted from the particles.
//!
//! Run: `cargo run --release --example detonation [-- --near-wall] [--fine]`. Writes
//! `output/detonation_<case>/` (particle frames for ParaView, gauge CSV, log).

use undex::driver::cases::{CaseConfig, Resolution};
use undex::driver::handoff::sph_to_bem;
use undex::driver::output::CaseDir;
use undex::driver::sph_stage::{run_detonation, PRODUCTS};
use undex::similitude::{shock_peak_pressure, PETN_TNT_EQUIVALENCE};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let res = if args.iter().any(|a| a == "--fine") {
        Resolution::fine()
    } else {
        Resolution::default_run()
    };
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
    Ok(())
}
