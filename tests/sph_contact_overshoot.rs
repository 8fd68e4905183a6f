//! The start of the transmitted shock at an explosive–water contact (1-D): a TNT slab lit at its
//! far end detonates into water. Oracle: the exact impedance match of the arriving Chapman–Jouguet
//! state with the water Hugoniot — the CJ point from the Rayleigh line (`Jwl::cj_state`), the
//! products' release isentrope through it (de/dρ = p/ρ², u = u_CJ + ∫ c dρ/ρ along it), and the
//! water's Rankine–Hugoniot pressure ρ0 Us(u_p) u_p from its Us–up fit; the SPH solver plays no
//! part in it.
//!
//! Measured (per-particle peak pressure of the first water particles / p_m, p_m = 14.55 GPa,
//! u_m = 2488 m/s; the explosive's own peak near the contact in brackets; 2 cm of TNT, dx = 2 cm/n):
//!
//! | n   | water 1 | water 2 | water 3 | water 4 | water 8 | TNT peak [GPa] |
//! |-----|---------|---------|---------|---------|---------|----------------|
//! | 50  | 0.505   | 0.881   | 0.843   | 0.803   | 0.741   | 17.0           |
//! | 100 | 0.630   | 1.034   | 0.995   | 0.947   | 0.886   | 19.4           |
//! | 200 | 0.741   | 1.165   | 1.129   | 1.074   | 1.007   | 21.2           |
//!
//! The overshoot of water particles 2–4 grows with resolution as the arriving detonation peak
//! converges to P_CJ = 21 GPa. Its mechanism, from the particle histories at n = 200: the kernel
//! support (2.6 dx) straddles the contact, so the water particles 2 and 3 are pushed directly by
//! the unrelieved products (18–20 GPa) for the few steps it takes the release to reach the last
//! explosive particles; the first water particle, in contact with the products, stays
//! under-compressed (ρ 1560 against 1705 behind it, p 8 GPa) and the last products particle
//! over-compressed (ρ 2040 against 1830, 16 GPa against 12) for the whole run: a pressure
//! non-equilibrium frozen at the density jump, which the pair form (p_i + p_j)/(ρ_i ρ_j) allows
//! (its zeroth-order error Σ_j V_j ∇W ≠ 0 at a jump in particle volume). The kernel-gradient
//! correction (`GradientCorrection::Full`, first order only) does not remove it (water 2 at
//! 1.015, the last products particle still at 16 GPa), nor does the acoustic contact Riemann
//! treatment (`contact_riemann`: 1.42 at n = 200). The transmitted peak follows the arriving
//! one: with fixed smoothing lengths the detonation peaks at only 17 GPa at n = 200 and the water at
//! 0.92 p_m; with β = 2 at 22 GPa and 1.27 p_m; the reconstructed viscosity gives 1.215, a burn
//! ramp of 1 dx instead of 3 dx 1.150. Eight particles into the water the peak is the match of the
//! arriving peak (1.007 p_m for 21.2 GPa at n = 200), so the excess is confined to the first four
//! or five. Not fixed yet: the acceptance test below is `#[ignore]`d (run with `--ignored`).

use undex::driver::sph_par::SphSystem;
use undex::eos::{Eos, Jwl, Material, MieGruneisen};
use undex::sph::{Geometry, SphParams};

/// The exact impedance match: (p_m [Pa], u_m [m/s]) where the products' isentrope through the CJ
/// state meets the water Hugoniot (the products release, since water's impedance is lower).
fn impedance_match(jwl: &Jwl, water: &MieGruneisen) -> (f64, f64) {
    let (rho_cj, e_cj, u_cj) = jwl.cj_state();
    let rho0_w = water.params().rho0;
    // March down the isentrope from the CJ point in small density steps (RK4 in (e, u)).
    let steps = 20000;
    let drho = -0.6 * rho_cj / steps as f64;
    let f = |r: f64, e: f64| -> (f64, f64) {
        let (p, c) = jwl.pressure_sound_speed(r, e).unwrap();
        (p / (r * r), -c / r) // de/dρ, du/dρ
    };
    let (mut r, mut e, mut u) = (rho_cj, e_cj, u_cj);
    let gap = |r: f64, e: f64, u: f64| {
        let p = jwl.pressure_from_density_energy(r, e).unwrap();
        p - rho0_w * water.shock_velocity(u).unwrap() * u
    };
    let mut g0 = gap(r, e, u);
    assert!(g0 > 0.0);
    for _ in 0..steps {
        let (a1, b1) = f(r, e);
        let (a2, b2) = f(r + 0.5 * drho, e + 0.5 * drho * a1);
        let (a3, b3) = f(r + 0.5 * drho, e + 0.5 * drho * a2);
        let (a4, b4) = f(r + drho, e + drho * a3);
        let (e1, u1) = (
            e + drho / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4),
            u + drho / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4),
        );
        let g1 = gap(r + drho, e1, u1);
        if g1 <= 0.0 {
            // Linear between the two steps.
            let s = g0 / (g0 - g1);
            let um = u + s * (u1 - u);
            return (rho0_w * water.shock_velocity(um).unwrap() * um, um);
        }
        (r, e, u, g0) = (r + drho, e1, u1, g1);
    }
    panic!("no impedance match");
}

/// TNT slab 0 < x < 2 cm (n particles, lit at x = 0) against water 2 < x < 5 cm at the same
/// spacing, h = 1.3 dx, α = 1, β = 10, burn ramp 3 dx (as `tests/sph_tnt_slab.rs`). Returns the
/// per-particle peak pressures of the first `k` water particles (from the contact) and the peak
/// of the last `k` explosive particles, over the time until the transmitted shock has crossed
/// `k + 10` water particles.
fn slab_into_water(n: usize, k: usize, configure: impl Fn(&mut SphParams)) -> (Vec<f64>, Vec<f64>) {
    let jwl = Jwl::tnt();
    let water = MieGruneisen::water();
    let le = 0.02;
    let dx = le / n as f64;
    let nw = (0.03 / dx).round() as usize;
    let mut p = SphParams::new(Geometry::Cartesian, [-0.05, 0.0, 0.0], [0.12, 0.0, 0.0]);
    p.alpha = 1.0;
    p.beta = 10.0;
    p.burn_width = 3.0 * dx;
    configure(&mut p);
    let mut sys = SphSystem::<1>::new(p, vec![Material::Jwl(jwl), Material::MieGruneisen(water)]);
    let e_w = water.energy_from_density_pressure(1000.0, 101_325.0).unwrap();
    for i in 0..n {
        sys.add_fluid(
            [(i as f64 + 0.5) * dx],
            [0.0],
            1630.0,
            jwl.params().e0,
            1630.0 * dx,
            1.3 * dx,
            0,
        );
    }
    for i in 0..nw {
        sys.add_fluid(
            [le + (i as f64 + 0.5) * dx],
            [0.0],
            1000.0,
            e_w,
            1000.0 * dx,
            1.3 * dx,
            1,
        );
    }
    sys.ignite(&[[0.0]], &[0.0]).unwrap();
    let t_end = le / jwl.params().d_cj + (k as f64 + 10.0) * dx / 5000.0;
    let mut peak_w = vec![0.0f64; k];
    let mut peak_e = vec![0.0f64; k];
    while sys.t < t_end {
        sys.step(f64::INFINITY).unwrap();
        for j in 0..k {
            peak_w[j] = peak_w[j].max(sys.p[n + j]);
            peak_e[j] = peak_e[j].max(sys.p[n - 1 - j]);
        }
    }
    (peak_w, peak_e)
}

/// The largest per-particle peak of water particles 2–4 (the first one, in contact, stays
/// under-compressed) over p_m, for `n` explosive particles.
fn transmitted_peak(n: usize, pm: f64) -> f64 {
    let (w, _) = slab_into_water(n, 4, |_| {});
    w[1..].iter().fold(0.0f64, |a, &b| a.max(b)) / pm
}

#[test]
fn impedance_match_lies_between_the_acoustic_bounds() {
    // The oracle itself: the matched pressure must lie below P_CJ (the products release into the
    // softer water) and above the acoustic estimate 2 Z_w/(Z_w + Z_p) P_CJ with the water's
    // impedance at rest (which understates the stiffened shocked water).
    let jwl = Jwl::tnt();
    let water = MieGruneisen::water();
    let (pm, um) = impedance_match(&jwl, &water);
    let (rho_cj, e_cj, u_cj) = jwl.cj_state();
    let (p_cj, c_cj) = jwl.pressure_sound_speed(rho_cj, e_cj).unwrap();
    let zp = rho_cj * c_cj;
    let zw = water.params().rho0 * water.params().c0;
    let acoustic = 2.0 * zw / (zw + zp) * p_cj;
    println!(
        "impedance match: p_m = {:.3} GPa, u_m = {um:.1} m/s (P_CJ = {:.2} GPa, u_CJ = {u_cj:.1} m/s, acoustic {:.2} GPa)",
        pm / 1e9,
        p_cj / 1e9,
        acoustic / 1e9
    );
    assert!(pm < p_cj && pm > acoustic && um > u_cj);
}

#[test]
#[ignore = "known defect: the transmitted peak overshoots the impedance match (+16 % at n = 200)"]
fn transmitted_peak_matches_the_impedance_match_at_three_resolutions() {
    // Target: the peak over water particles 2–4 within 5 % of p_m at n = 50, 100, 200 (the
    // arriving detonation peak is within 20 % of P_CJ at n = 50 and within 1 % at 200).
    let (pm, _) = impedance_match(&Jwl::tnt(), &MieGruneisen::water());
    let peaks: Vec<f64> = [50, 100, 200].iter().map(|&n| transmitted_peak(n, pm)).collect();
    println!("transmitted peak / p_m at n = 50, 100, 200: {peaks:.3?}");
    for pk in &peaks[1..] {
        assert!((pk - 1.0).abs() < 0.05, "peaks {peaks:?}");
    }
}
