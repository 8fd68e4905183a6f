//! The seed's near-wall bubble in nondimensional form (docs/physics.md §0, §4): a gas sphere of the 4 g
//! PETN charge volume with the seed's eq. 15 pressure (ε = p_g0/Δp ≈ 1.18·10⁴, λ = 1.25), buoyancy
//! δ = 0.155, a rigid wall at γ = 0.7 below the inception point. The bubble grows onto the wall,
//! flattens on it with a thin water film, collapses and forms a jet toward the wall (seed §3.3:
//! Bjerknes attraction dominates since γδ = 0.11 < 0.442, the null-Kelvin-impulse value of Blake,
//! Taib & Doherty 1986). The run must reach the jet detector without the film closing, conserve the
//! energy of the potential flow and point the jet at the wall.
#[path = "bem_common/mod.rs"]
mod common;
use common::*;
use undex::bem::*;

#[test]
fn seed_bubble_at_gamma_0_7_jets_toward_the_wall() {
    let p_gas0 = undex::driver::bem_stage::SeedGasSphere::new().p_gas; // seed eq. 15 [Pa]
    let dp = 101_325.0 + 1000.0 * 9.81 * 1.0; // p∞ at 1 m depth, no vapour pressure [Pa]
    let eps = p_gas0 / dp;
    let lambda = 1.25;
    let r0 = 1.0 / rp_volume_ratio(eps, lambda).cbrt();
    let (gamma, delta) = (0.7, 0.155);
    let mut p = BemParams::near_wall(eps, lambda, r0, gamma, delta);
    p.dphi = 0.01;
    p.dt_max = 0.005;
    p.smooth_every = 2;
    p.redistribute_every = 4;
    p.film_gap = 1e-4;
    let n = 41;
    let mut run = Run::sphere(p, n, r0, 0.0);
    let mut e_ref = f64::NAN;
    let (mut gap_min, mut r_max, mut e_dev) = (f64::INFINITY, 0.0f64, 0.0f64);
    while run.st.jet_fired == 0 && run.st.t < 3.0 {
        run.step().unwrap();
        let d = run.st.diag;
        // the energy from t = 0.05 on (the first steps, at ε ≈ 10⁴, lose a little to the time step)
        if e_ref.is_nan() && d.t > 0.05 {
            e_ref = d.e_total;
        }
        if e_ref.is_finite() {
            e_dev = e_dev.max((d.e_total / e_ref - 1.0).abs());
        }
        gap_min = gap_min.min(d.wall_gap);
        r_max = r_max.max(d.r_eq);
    }
    let st = run.st;
    println!(
        "eps = {eps:.1}, R0 = {r0:.5}, gamma = {gamma}, delta = {delta}, {n} nodes: jet fired {} at t = {:.4} \
         after {} steps, direction {} (-1 = toward the wall), jet speed {:.3}, R_max = {r_max:.4}, \
         bottom pole gap at the jet {:.2e}, minimum film gap {gap_min:.2e}, max |E/E_ref - 1| = {e_dev:.2e}",
        st.jet_fired,
        st.t_jet,
        st.steps,
        st.jet_direction,
        st.jet_speed,
        st.diag.z_bottom + gamma
    );
    assert_eq!(st.jet_fired, 1, "no jet before t = 3");
    assert_eq!(st.jet_direction, -1, "the jet must point at the wall");
    assert!(gap_min > 0.0, "film closed: {gap_min}");
    // the bubble reached the wall (R_max > γ) and flattened on it
    assert!(r_max > gamma, "R_max {r_max}");
    assert!(e_dev < 0.02, "energy drift {e_dev}");
}
