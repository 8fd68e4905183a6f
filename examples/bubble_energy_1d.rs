//! Energy budget of the seed's charge at the SPH → BEM hand-off time (0.267 ms) in exact spherical
//! symmetry: a 4 g PETN 1.77 sphere (the pipeline's JWL set, `driver::cases`) lit at its centre in
//! Steinberg Mie–Grüneisen water at the case's ambient pressure (1 m depth), by the 1-D Lagrangian
//! Godunov solver `driver::sphere1d`. Prints the products' internal energy, the water's kinetic
//! energy, its reversible compression energy (internal energy on the isentrope through the ambient
//! state, at each cell's density) and its heat m (e − e_s(ρ)) near the bubble (within 2 R_eq) and
//! beyond, for comparison with the stage-1 SPH budget that `examples/detonation.rs` prints.
//!
//! Run: `cargo run --release --example bubble_energy_1d [-- --per-rc 25,50,100] [--t-end-ms T]`
//! (default T = 0.267 ms, the hand-off time; an earlier T compares with a stage-1 run stopped there,
//! `examples/detonation.rs --t-end-ms T`).

use undex::driver::cases::CaseConfig;
use undex::driver::cases::Resolution;
use undex::driver::handoff::afterflow_kinetic_energy;
use undex::driver::sphere1d::ChargeInWater;
use undex::eos::{isentrope_energy, Eos, Jwl, MieGruneisen};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let per: Vec<usize> = args
        .iter()
        .position(|a| a == "--per-rc")
        .and_then(|k| args.get(k + 1))
        .map(|s| s.split(',').map(|x| x.parse().expect("--per-rc N,N")).collect())
        .unwrap_or_else(|| vec![25, 50, 100]);
    let case = CaseConfig::near_wall(Resolution::default_run());
    let jwl = Jwl::new(case.charge.explosive).unwrap();
    let water = MieGruneisen::water();
    let p_inf = case.ambient.p_inf();
    let rho_w = water.params().rho0;
    let e_w = water.energy_from_density_pressure(rho_w, p_inf).unwrap();
    let w = case.charge.mass;
    let rc = (3.0 * w / (4.0 * std::f64::consts::PI * jwl.params().rho0)).cbrt();
    let t_end = args
        .iter()
        .position(|a| a == "--t-end-ms")
        .and_then(|k| args.get(k + 1))
        .map_or(0.267e-3, |s| 1e-3 * s.parse::<f64>().expect("--t-end-ms T"));
    // The shock is at ≈ 0.45 m at 0.267 ms: the water reaches well beyond it.
    let r_out = (0.05 + 3000.0 * t_end).min(0.8);
    println!(
        "{w:.4} kg PETN sphere, R_c = {:.3} mm, p_inf = {p_inf:.0} Pa, to {t_end:.3e} s, water to {r_out} m",
        rc * 1e3
    );
    for &n in &per {
        let prob = ChargeInWater {
            charge_kg: w,
            cells_per_rc: n,
            r_out_over_rc: r_out / rc,
            t_end: Some(t_end),
            p_amb: p_inf,
            gauges_over_rc: vec![],
            explosive: case.charge.explosive,
            ..ChargeInWater::default()
        };
        let mut s = prob.build().unwrap();
        let e_start = s.energy().total();
        s.run_until(t_end).unwrap();
        let r_eq = s.nodes()[n];
        let (mut prod, mut kin, mut comp, mut heat, mut heat_near) = (0.0, 0.0, 0.0, 0.0, 0.0);
        let mut hottest: f64 = 0.0;
        for j in 0..s.len() {
            let m = s.masses()[j];
            let (rho_j, p_j) = (s.density()[j], s.pressure()[j]);
            if j < n {
                // The charge's cells (the first n) hold the products.
                prod += m * jwl.energy_from_density_pressure(rho_j, p_j).unwrap();
                continue;
            }
            let ej = water.energy_from_density_pressure(rho_j, p_j).unwrap();
            let uj = s.velocity()[j];
            kin += 0.5 * m * uj * uj;
            let es = isentrope_energy(&water, rho_w, e_w, rho_j, 200).unwrap();
            comp += m * (es - e_w);
            heat += m * (ej - es);
            hottest = hottest.max(ej - es);
            let rj = 0.5 * (s.nodes()[j] + s.nodes()[j + 1]);
            if rj < 2.0 * r_eq {
                heat_near += m * (ej - es);
            }
        }
        let u_b = s.velocity()[n];
        // Bubble energy as the BEM would start it: the products' internal energy plus the
        // incompressible afterflow 2π ρ R³ Ṙ² of the interface speed.
        let v0 = 4.0 / 3.0 * std::f64::consts::PI * r_eq.powi(3);
        let afterflow = afterflow_kinetic_energy(v0, u_b, rho_w);
        // R_max of a spherical bubble that starts with that energy, the products expanding
        // adiabatically with λ = 1.25 (the BEM's gas law, ≈ JWL's 1 + ω far out): the energy balance
        // p_inf (V − V0) = E − E_gas0 (V0/V)^{λ−1}, solved by fixed-point iteration.
        let mut v = 100.0 * v0;
        for _ in 0..100 {
            v = v0 + (prod + afterflow - prod * (v0 / v).powf(0.25)) / p_inf;
        }
        let r_max = (3.0 * v / (4.0 * std::f64::consts::PI)).cbrt();
        println!(
            "{n:4} per R_c at {:.3} ms: V0 = {v0:.4e} m³, p0 (products, mass-weighted) = {:.3} MPa",
            t_end * 1e3,
            (0..n).map(|j| s.masses()[j] * s.pressure()[j]).sum::<f64>()
                / (0..n).map(|j| s.masses()[j]).sum::<f64>()
                / 1e6
        );
        println!(
            "{n:4} per R_c: source strength R² Ṙ = {:.4} m³/s, afterflow 2πρR³Ṙ² = {afterflow:.0} J, products + afterflow = {:.0} J, \
             energy-balance R_max = {r_max:.4} m",
            r_eq * r_eq * u_b,
            prod + afterflow
        );
        println!(
            "{n:4} per R_c: bubble R = {:.2} mm, interface u = {:.1} m/s; products internal {prod:.0} J, water kinetic {kin:.0} J, \
             compression {comp:.0} J, heat {heat:.0} J ({heat_near:.0} J within 2 R = {:.1} mm; hottest cell {:.2e} J/kg); \
             energy now {:.0} J of {e_start:.0} J (both with the water's ambient internal energy)",
            r_eq * 1e3,
            s.velocity()[n],
            2e3 * r_eq,
            hottest,
            s.energy().total()
        );
    }
}
