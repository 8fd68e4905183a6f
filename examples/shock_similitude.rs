//! Shock similitude: a spherical TNT charge detonated at its centre in Mie–Grüneisen water, in the
//! axisymmetric (r, z) mode. Prints the peak pressure at 10, 15, 20 and 30 charge radii beside Cole's
//! law P_m = 52.4 MPa (W^{1/3}/R)^{1.13} (physics.md §3; W in kg, R in m) and writes
//! `output/shock_similitude/summary.json` (with the decay times θ beside Cole's θ law) and the gauge
//! histories to `output/shock_similitude/gauges.csv`.
//!
//! Run: `cargo run --release --example shock_similitude [-- --coarse | --per-rc N] [--alpha A]
//! [--beta B] [--raw]` (default 12 particles per charge radius, `--coarse` 6; α = 1, β = 10).
//!
//! Set-up: W = 1 kg TNT (JWL, ρ0 = 1630 kg/m³, e0 = E0/ρ0), programmed burn from the centre at
//! D = 6930 m/s; water (Steinberg Mie–Grüneisen) at ambient pressure 101325 Pa through the energy
//! offset E = p_amb/γ0 (physics.md §2); Monaghan viscosity α = 1, β = 10 on the reconstructed pair
//! velocity jumps (`SphParams::visc_reconstruct`: limited linear reconstruction to the pair midpoint,
//! Christensen 1990, Frontiere, Raskin & Owen 2017, Rosswog 2020; `--raw` for the seed's form on the
//! raw jumps); gauges on the equator z = 0 (away from the axis). The water ball extends to 34 charge
//! radii with a free outer surface; the run stops before the wave reflected there returns to the
//! last gauge.
//!
//! Beside Cole's law the example prints an independent reference: the same (lattice) charge in exact
//! spherical symmetry by the 1-D Lagrangian Godunov solver `driver::sphere1d` at 100 cells per
//! charge radius (≈ 2 % below its converged limit; `examples/sphere1d.rs`), also in the JSON as
//! `p_reference_1d_mpa`.
//!
//! **Measured** (2 cores). SPH/Cole − 1 at 10, 15, 20, 30 R_c, target ±15 %:
//!
//! | run | 10 R_c | 15 R_c | 20 R_c | 30 R_c | SPH/1-D reference − 1 | wall time |
//! |---|---|---|---|---|---|---|
//! | 6 per R_c (`--coarse`) | −17.7 % | −23.5 % | −27.1 % | −31.4 % | −17.4, −16.7, −16.7, −17.5 % | 154 s |
//! | 12 per R_c (default) | −3.7 % | −10.4 % | −14.7 % | −19.8 % | −3.4, −2.5, −2.6, −3.5 % | 1181 s (1061 s on the previous session's faster day) |
//! | 6 per R_c, `--coarse --raw` | −30 % | −38 % | −42 % | −48 % | −30, −33, −34, −37 % | |
//! | 1-D reference, converged (`sphere1d`) | +2.0 % | −5.8 % | −10.1 % | −14.5 % | — | |
//!
//! Decay time θ (peak to peak/e) at 12 per R_c: 0.0621, 0.0745, 0.0836, 0.0959 ms at 10, 15, 20,
//! 30 R_c (Cole's θ law −22, −15, −10, −6 %; the 1-D reference −14 … −15 % at every distance: the
//! SPH pulse is a little shorter). At 6 per R_c the 30 R_c tail has a dip and bump near peak/e, so
//! θ there (0.055 ms) is not meaningful. Gauge histories: `output/shock_similitude/gauges.csv`.
//!
//! **The target is not met**, and at 30 R_c it cannot be met by a solver that is right for these
//! equations of state: the converged exact-symmetry solution with the same JWL TNT and Steinberg
//! water decays with exponent 1.29 (Cole 1.13) and sits 14.5 % below Cole at 30 R_c. The SPH error
//! against that reference falls with resolution: 17 % at 6 per R_c, 3 % at 12 (where 10–20 R_c are
//! within 15 % of Cole); `tests/sph_spherical_shock.rs`: 36–37 % at 3 per R_c, 22–23 % at 5, at 5
//! and 8 R_c. A van Leer pair limiter (the one of Frontiere et al. and
//! Rosswog) gave +4.2, −2.3, −6.2, −11.1 % vs Cole at 6 per R_c, but through a shock overshoot that
//! does not converge away (+10 … +13 % on a steady weak water shock; `tests/sph_water_shock.rs`), so
//! it is not used.

use std::time::Instant;
use undex::driver::output::csv::CsvWriter;
use undex::driver::sphere1d::{run_charge_in_water, ChargeInWater};
use undex::driver::spherical_charge::SphericalCharge;
use undex::similitude::{shock_decay_time, Pulse};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let flag = |name: &str| -> Option<f64> {
        args.iter()
            .position(|a| a == name)
            .map(|k| args.get(k + 1).and_then(|s| s.parse().ok()).expect("flag value"))
    };
    // Default 12 particles per charge radius (20 min on 2 cores); `--coarse` 6 (≈ 3 min).
    let coarse = args.iter().any(|a| a == "--coarse");
    let problem = SphericalCharge {
        per_rc: flag("--per-rc").unwrap_or(if coarse { 6.0 } else { 12.0 }),
        alpha: flag("--alpha").unwrap_or(1.0),
        beta: flag("--beta").unwrap_or(10.0),
        // The viscosity acts on the reconstructed pair velocity jumps (SphParams::visc_reconstruct);
        // `--raw` gives the seed's form on the raw jumps, for comparison.
        visc_reconstruct: !args.iter().any(|a| a == "--raw"),
        ..SphericalCharge::default()
    };
    let built = problem.build().unwrap_or_else(|e| panic!("set-up: {e}"));
    let (mut sys, rc, w_charge) = (built.sys, built.rc, built.charge_lattice_kg);
    println!(
        "charge W = {:.4} kg (lattice; nominal {} kg), Rc = {:.4} m, dx = {:.3} mm ({} per Rc), {} particles, \
         water p0 = {:.0} Pa, reconstructed viscosity {}",
        w_charge,
        problem.charge_kg,
        rc,
        built.dx * 1e3,
        problem.per_rc,
        sys.len(),
        built.p_water,
        problem.visc_reconstruct
    );
    let ks = [10.0, 15.0, 20.0, 30.0];
    sys.gauges = ks.iter().map(|k| [k * rc, 0.0]).collect();
    let e_start = sys.totals().energy;
    let t_end = 31.0 * rc / 1480.0;
    let start = Instant::now();
    let mut steps = 0;
    let mut next_report = 0.0;
    while sys.t < t_end {
        let info = sys
            .step(t_end - sys.t + 1e-12)
            .unwrap_or_else(|e| panic!("step {steps} at t = {:.4e} s: {e}", sys.t));
        steps += 1;
        if sys.t >= next_report {
            println!(
                "  t = {:7.3} ms, step {steps:6}, dt = {:.2e} s, h_max = {:.2} mm, max neighbours {}, {:.0} s",
                sys.t * 1e3,
                info.dt,
                info.h_max * 1e3,
                info.neighbours_max,
                start.elapsed().as_secs_f64()
            );
            next_report += t_end / 10.0;
        }
    }
    let wall = start.elapsed().as_secs_f64();
    let peaks = sys.gauge_peaks();
    // Independent reference: the same charge (the lattice mass) in exact spherical symmetry, 1-D
    // Lagrangian Godunov at 100 cells per charge radius (converged to about 2 %: examples/sphere1d.rs).
    let t_ref = Instant::now();
    let reference = run_charge_in_water(&ChargeInWater {
        charge_kg: w_charge,
        gauges_over_rc: ks
            .iter()
            .map(|k| k / (w_charge / problem.charge_kg).cbrt()) // the same radii k R_c in reference units
            .collect(),
        ..ChargeInWater::default()
    })
    .unwrap_or_else(|e| panic!("1-D reference: {e}"));
    let wall_ref = t_ref.elapsed().as_secs_f64();
    // Decay time θ (peak to peak/e) of each SPH gauge's history.
    let theta: Vec<f64> = (0..ks.len())
        .map(|k| {
            let mut pulse = Pulse::default();
            for (t, p) in &sys.gauge_history {
                pulse.push(*t, p[k]);
            }
            pulse.theta
        })
        .collect();
    let mut r_over = Vec::new();
    let mut p_sph = Vec::new();
    let mut p_cole = Vec::new();
    let mut p_ref = Vec::new();
    println!(
        "{:>8} {:>10} {:>12} {:>12} {:>8} {:>14} {:>8}",
        "R/Rc", "R [m]", "SPH [MPa]", "Cole [MPa]", "diff", "1-D ref [MPa]", "diff"
    );
    for ((k, (pk, tk)), g) in ks.iter().zip(&peaks).zip(&reference.gauges) {
        let r = k * rc;
        let cole = 52.4 * (w_charge.cbrt() / r).powf(1.13);
        let mpa = pk / 1e6;
        let refp = g.peak / 1e6;
        println!(
            "{k:8.0} {r:10.3} {mpa:12.2} {cole:12.2} {:+7.1}% {refp:14.2} {:+7.1}%   (peak at t = {:.3} ms)",
            100.0 * (mpa / cole - 1.0),
            100.0 * (mpa / refp - 1.0),
            tk * 1e3
        );
        r_over.push(*k);
        p_sph.push(mpa);
        p_cole.push(cole);
        p_ref.push(refp);
    }
    println!(
        "{:>8} {:>10} {:>12} {:>14}   decay time θ (peak to peak/e)",
        "R/Rc", "SPH [ms]", "Cole [ms]", "1-D ref [ms]"
    );
    let mut th_cole = Vec::new();
    let mut th_ref = Vec::new();
    for ((k, th), g) in ks.iter().zip(&theta).zip(&reference.gauges) {
        let c = shock_decay_time(w_charge, k * rc).unwrap();
        println!(
            "{k:8.0} {:10.4} {:12.4} {:14.4}   SPH/Cole {:+.1} %",
            th * 1e3,
            c * 1e3,
            g.theta * 1e3,
            100.0 * (th / c - 1.0)
        );
        th_cole.push(c * 1e3);
        th_ref.push(g.theta * 1e3);
    }
    let theta_ms: Vec<f64> = theta.iter().map(|t| t * 1e3).collect();
    let e_end = sys.totals().energy;
    println!(
        "{steps} steps, wall time {wall:.1} s (1-D reference {wall_ref:.1} s); total energy {:.4e} J -> {:.4e} J ({:+.2} %)",
        e_start,
        e_end,
        100.0 * (e_end / e_start - 1.0)
    );
    let arr = |v: &[f64]| v.iter().map(|x| format!("{x:.6}")).collect::<Vec<_>>().join(", ");
    let js = format!(
        "{{\n  \"r_over_rc\": [{}],\n  \"p_peak_mpa\": [{}],\n  \"p_cole_mpa\": [{}],\n  \"p_reference_1d_mpa\": [{}],\n  \"theta_ms\": [{}],\n  \"theta_cole_ms\": [{}],\n  \"theta_reference_1d_ms\": [{}],\n  \"wall_time_s\": {wall:.3},\n  \"particles_per_rc\": {},\n  \"visc_reconstruct\": {},\n  \"charge_kg\": {w_charge:.6},\n  \"particles\": {},\n  \"steps\": {steps}\n}}\n",
        arr(&r_over),
        arr(&p_sph),
        arr(&p_cole),
        arr(&p_ref),
        arr(&theta_ms),
        arr(&th_cole),
        arr(&th_ref),
        problem.per_rc,
        problem.visc_reconstruct,
        sys.len()
    );
    std::fs::create_dir_all("output/shock_similitude").unwrap();
    // The gauge histories, for plotting the pulses against Cole's exponential.
    let mut csv = CsvWriter::create(
        "output/shock_similitude/gauges.csv",
        &["t_ms", "p_10rc_mpa", "p_15rc_mpa", "p_20rc_mpa", "p_30rc_mpa"],
    )
    .unwrap();
    for (t, p) in &sys.gauge_history {
        let mut row = vec![t * 1e3];
        row.extend(p.iter().map(|x| x / 1e6));
        csv.row(&row).unwrap();
    }
    csv.flush().unwrap();
    std::fs::write("output/shock_similitude/summary.json", js).unwrap();
    println!("wrote output/shock_similitude/summary.json");
}
