//! The seed's 4 g PETN bubble at 1 m depth (physics.md §0), in free field and with the charge
//! 0.19 m above a rigid plate, by the BEM stage alone, from an initial gas sphere until the jet
//! detector fires (or the film between bubble and plate closes).
//!
//! Initial state (model, not tuned to the experiment): a gas sphere with the volume of the charge
//! (a 15 mm × 15 mm PETN cylinder, 2.651 cm³, 4 g → 1509 kg/m³) at rest, with the seed's
//! adiabatic bubble-gas law, eq. (15): P_g = 1.39·10⁵ (W/V)^1.25 Pa (Cole 1948; Wang & Khoo 2004)
//! evaluated at W/V = 1509 kg/m³, and λ = 1.25 for the expansion. Water 1000 kg/m³, g = 9.81 m/s²,
//! p_atm = 101325 Pa, depth 1.0 m, no vapour pressure.
//!
//! Run: `cargo run --release --example bubble [nodes]` (default 65 nodes). Writes `output/bubble/{free_field,near_wall}/`
//! `summary.json`, `history.csv` and `surface_final.csv` (the last surface).

use std::fmt::Write as _;
use std::time::Instant;
use undex::bem::*;

struct Outcome {
    r_max_m: f64,
    t_r_max_ms: f64,
    t_jet_ms: Option<f64>,
    jet_speed_mps: Option<f64>,
    peak_pole_speed_mps: f64,
    wall_time_s: f64,
    end: String,
}

fn run(case: &str, wall: Option<f64>, n: usize) -> std::io::Result<Outcome> {
    let w_charge = 0.004; // kg
    let v_charge = std::f64::consts::PI * 0.0075 * 0.0075 * 0.015; // m³
    let rho_charge = w_charge / v_charge;
    let gas = undex::eos::AdiabaticGasParams::SEED_BUBBLE;
    let p_gas0 = gas.k * rho_charge.powf(gas.gamma);
    let r_init = (3.0 * v_charge / (4.0 * std::f64::consts::PI)).cbrt();
    let si = SiBubbleParams {
        rho: 1000.0,
        p_atm: 101_325.0,
        gravity: 9.81,
        depth: 1.0,
        p_vapour: 0.0,
        r_init,
        p_gas_init: p_gas0,
        lambda: gas.gamma,
        wall_distance: wall.unwrap_or(0.0),
        has_wall: wall.is_some() as u32,
        reserved: 0,
    };
    let setup = setup_si(&si).expect("valid SI set-up");
    let sc = setup.scaling;
    let mut p = setup.params;
    p.dphi = 0.01;
    p.dt_max = 0.005;
    p.smooth_every = 2;
    p.redistribute_every = 4;
    p.film_gap = 1e-4;
    println!(
        "[{case}] charge {:.2} kg/m³, R0 = {:.4} m, p_g0 = {:.3e} Pa (seed eq. 15), RP scale R_max = {:.4} m, \
         eps = {:.1}, delta = {:.4}, gamma = {}",
        rho_charge,
        r_init,
        p_gas0,
        sc.length,
        p.epsilon,
        p.delta,
        wall.map(|d| format!("{:.3}", d / sc.length)).unwrap_or("-".into())
    );
    let mut r = vec![0.0; n];
    let mut z = vec![0.0; n];
    let mut phi = vec![0.0; n];
    init_sphere(setup.r_init, 0.0, 0.0, &mut r, &mut z, &mut phi).unwrap();
    let mut st = BubbleState::new(n);
    let mut ws = vec![0.0; workspace_len(n)];
    let t0 = Instant::now();
    refresh(&p, &mut st, &r, &z, &phi, &mut ws).expect("initial solve");
    let mut csv = String::from("t_ms,r_eq_m,z_top_m,z_bottom_m,w_top_mps,w_bottom_mps,z_centroid_m,wall_gap_m\n");
    let (mut r_max, mut t_r_max) = (0.0, 0.0);
    let mut end = String::from("time limit");
    let row = |st: &BubbleState, csv: &mut String| {
        let d = &st.diag;
        let _ = writeln!(
            csv,
            "{:.6},{:.6},{:.6},{:.6},{:.4},{:.4},{:.6},{:.6e}",
            d.t * sc.time * 1e3,
            d.r_eq * sc.length,
            d.z_top * sc.length,
            d.z_bottom * sc.length,
            d.w_top * sc.velocity,
            d.w_bottom * sc.velocity,
            d.z_centroid * sc.length,
            if d.wall_gap.is_finite() {
                d.wall_gap * sc.length
            } else {
                -1.0
            }
        );
    };
    row(&st, &mut csv);
    while st.t * sc.time < 0.1 {
        match step(&p, &mut st, &mut r, &mut z, &mut phi, &mut ws) {
            Ok(()) => {}
            Err(e) => {
                end = format!("stopped: {e}");
                break;
            }
        }
        if st.diag.r_eq > r_max {
            r_max = st.diag.r_eq;
            t_r_max = st.t;
        }
        row(&st, &mut csv);
        if st.jet_fired != 0 {
            end = String::from("jet detector fired");
            break;
        }
    }
    let wall_time = t0.elapsed().as_secs_f64();
    let dir = format!("output/bubble/{case}");
    std::fs::create_dir_all(&dir)?;
    std::fs::write(format!("{dir}/history.csv"), csv)?;
    let mut surf = String::from("r_m,z_m,phi_m2ps\n");
    for i in 0..n {
        let _ = writeln!(
            surf,
            "{:.6e},{:.6e},{:.6e}",
            r[i] * sc.length,
            z[i] * sc.length,
            phi[i] * sc.potential()
        );
    }
    std::fs::write(format!("{dir}/surface_final.csv"), surf)?;
    let out = Outcome {
        r_max_m: r_max * sc.length,
        t_r_max_ms: t_r_max * sc.time * 1e3,
        t_jet_ms: (st.jet_fired != 0).then_some(st.t_jet * sc.time * 1e3),
        jet_speed_mps: (st.jet_fired != 0).then_some(st.jet_speed * sc.velocity),
        peak_pole_speed_mps: st.peak_pole_speed * sc.velocity,
        wall_time_s: wall_time,
        end,
    };
    let num = |x: Option<f64>| x.map(|v| format!("{v:.6}")).unwrap_or("null".into());
    let json = format!(
        "{{\n  \"r_max_m\": {:.6},\n  \"t_r_max_ms\": {:.6},\n  \"t_jet_ms\": {},\n  \"jet_speed_mps\": {},\n  \
         \"peak_pole_speed_mps\": {:.6},\n  \"wall_time_s\": {:.6},\n  \"nodes\": {n},\n  \"steps\": {},\n  \
         \"end\": \"{}\",\n  \"model\": \"gas sphere of the charge volume at rest, seed eq. 15 pressure, lambda 1.25\"\n}}\n",
        out.r_max_m,
        out.t_r_max_ms,
        num(out.t_jet_ms),
        num(out.jet_speed_mps),
        out.peak_pole_speed_mps,
        out.wall_time_s,
        st.steps,
        out.end
    );
    std::fs::write(format!("{dir}/summary.json"), json)?;
    println!(
        "[{case}] {}: t = {:.3} ms after {} steps, R_max = {:.4} m at {:.2} ms, jet at {} ms with {} m/s, \
         peak pole speed {:.1} m/s, {:.2} s wall",
        out.end,
        st.t * sc.time * 1e3,
        st.steps,
        out.r_max_m,
        out.t_r_max_ms,
        num(out.t_jet_ms),
        num(out.jet_speed_mps),
        out.peak_pole_speed_mps,
        wall_time
    );
    Ok(out)
}

fn main() -> std::io::Result<()> {
    // node count: first argument (default 65)
    let n = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(65usize);
    let ff = run("free_field", None, n)?;
    let nw = run("near_wall", Some(0.19), n)?;
    let f = |x: Option<f64>| x.map(|v| format!("{v:.2}")).unwrap_or("—".into());
    println!("\ncomparison with the seed (physics.md §0):");
    println!(
        "  free field: R_max {:.4} m (experiment 0.2705, seed 0.2633 at 22.25 ms); t(R_max) {:.2} ms",
        ff.r_max_m, ff.t_r_max_ms
    );
    println!(
        "              jet onset {} ms (experiment 43.23–44.56, seed 43.43–44.62), jet speed {} m/s",
        f(ff.t_jet_ms),
        f(ff.jet_speed_mps)
    );
    println!(
        "  near wall:  R_max {:.4} m (experiment 0.2710, seed 0.2633); t(R_max) {:.2} ms",
        nw.r_max_m, nw.t_r_max_ms
    );
    println!(
        "              jet {} ms with {} m/s (seed ≈ 90 m/s at ≈ 50 ms); peak pole speed {:.1} m/s (seed ≈ 114.7)",
        f(nw.t_jet_ms),
        f(nw.jet_speed_mps),
        nw.peak_pole_speed_mps
    );
    println!("              ({})", nw.end);
    Ok(())
}
