//! A BEM that reports its own failure (issue 12 item 4). The seed's near-wall bubble (γ = 0.7,
//! ε ≈ 1.18·10⁴, λ = 1.25, δ = 0.155, as in `bem_near_wall_jet.rs`) collapses onto the wall with
//! only 13 nodes: without a guard every step returns Ok while the total energy — a constant of
//! exact potential flow (kinetic + work against p∞ and gravity + gas internal energy) — grows by
//! more than 100 % and the Δφ rule shrinks the step below 10⁻⁶ (measured before the guard
//! existed: E/E0 − 1 = 2.5 and Δt = 1·10⁻⁷ when the jet detector fired). The oracle is the
//! conservation law: with a tolerance the stepper must refuse the step at which the energy error
//! passes it (the error carries the values, the state stays the last good one), and the same
//! tolerance must not fire on a resolved run of the same bubble (41 nodes, the regression test's
//! resolution) before the jet.
#[path = "bem_common/mod.rs"]
mod common;
use common::*;
use undex::bem::*;
use undex::Error;

fn seed_params() -> (BemParams, f64) {
    let p_gas0 = undex::driver::bem_stage::SeedGasSphere::new().p_gas; // seed eq. 15 [Pa]
    let dp = 101_325.0 + 1000.0 * 9.81 * 1.0; // p∞ at 1 m depth [Pa]
    let eps = p_gas0 / dp;
    let r0 = 1.0 / rp_volume_ratio(eps, 1.25).cbrt();
    let mut p = BemParams::near_wall(eps, 1.25, r0, 0.7, 0.155);
    p.dphi = 0.01;
    p.dt_max = 0.005;
    p.smooth_every = 2;
    p.redistribute_every = 4;
    p.film_gap = 1e-4;
    (p, r0)
}

/// Steps until the jet, an error or t = 3; returns the error (if any) and the largest energy error
/// seen on accepted states.
fn run_to_end(p: BemParams, n: usize, r0: f64) -> (Run, Option<Error>, f64) {
    let mut run = Run::sphere(p, n, r0, 0.0);
    let mut worst = 0.0f64;
    while run.st.jet_fired == 0 && run.st.t < 3.0 {
        let before = (run.st, run.r.clone(), run.z.clone(), run.phi.clone());
        if let Err(e) = run.step() {
            // a refused step leaves the state as it was
            assert_eq!(run.st, before.0);
            assert_eq!((&run.r, &run.z, &run.phi), (&before.1, &before.2, &before.3));
            return (run, Some(e), worst);
        }
        // the state's energy error is what the conservation law says it is
        let d = run.st.diag;
        let rel = ((d.e_total - run.st.e_ref) / run.st.e_ref).abs();
        assert!((rel - run.st.energy_error).abs() <= 1e-12 * (1.0 + rel));
        worst = worst.max(rel);
    }
    (run, None, worst)
}

#[test]
fn too_few_nodes_fail_the_energy_check_and_enough_nodes_pass_it() {
    let (mut p, r0) = seed_params();
    p.energy_tol = 0.3;
    let (run, err, worst) = run_to_end(p, 13, r0);
    println!(
        "13 nodes, tolerance 0.3: {err:?} at t = {:.4}, worst accepted error {worst:.3e}",
        run.st.t
    );
    match err {
        Some(Error::BemUnresolved {
            energy_error,
            energy_tol,
            t,
            ..
        }) => {
            assert!(energy_error > 0.3 && energy_tol == 0.3, "{energy_error} {energy_tol}");
            assert!(t > run.st.t, "the error's time is that of the refused state");
        }
        other => panic!("expected BemUnresolved, got {other:?}"),
    }
    assert!(worst <= 0.3);
    assert_eq!(run.st.jet_fired, 0, "the guard fires before the (spurious) jet");
    // a tolerance of a tenth of that on the resolved bubble reaches the jet toward the wall
    p.energy_tol = 0.03;
    let (run, err, worst) = run_to_end(p, 41, r0);
    println!(
        "41 nodes, tolerance 0.03: {err:?}, jet {} at t = {:.4}, worst error {worst:.3e}",
        run.st.jet_fired, run.st.t_jet
    );
    assert!(err.is_none(), "{err:?}");
    assert_eq!((run.st.jet_fired, run.st.jet_direction), (1, -1));
}

/// Runs to t = 0.5 without a floor (the first steps at ε ≈ 10⁴ have Δt = Δφ/(1 + p_g) ≈ 10⁻⁶),
/// then with the floor `dt_min` until the jet, an error or t = 3.
fn run_with_floor(mut p: BemParams, n: usize, r0: f64, dt_min: f64) -> (Run, Option<Error>) {
    let mut run = Run::sphere(p, n, r0, 0.0);
    while run.st.t < 0.5 {
        run.step().unwrap();
    }
    p.dt_min = dt_min;
    run.p = p;
    while run.st.jet_fired == 0 && run.st.t < 3.0 {
        if let Err(e) = run.step() {
            return (run, Some(e));
        }
        assert!(run.st.dt >= dt_min);
    }
    (run, None)
}

#[test]
fn too_few_nodes_fail_the_time_step_floor() {
    let (p, r0) = seed_params();
    let (run, err) = run_with_floor(p, 13, r0, 1e-5);
    println!(
        "13 nodes, floor 1e-5: {err:?} at t = {:.5}, energy error {:.3}",
        run.st.t, run.st.energy_error
    );
    match err {
        Some(Error::BemUnresolved { dt, dt_min, .. }) => assert!(dt < dt_min && dt_min == 1e-5, "{dt}"),
        other => panic!("expected BemUnresolved, got {other:?}"),
    }
    assert_eq!(run.st.jet_fired, 0);
    // the collapse it stopped had already lost energy conservation: the floor is a second symptom
    assert!(run.st.energy_error > 0.3, "{}", run.st.energy_error);
    // the resolved bubble never needs a step that small before its jet
    let (run, err) = run_with_floor(p, 41, r0, 1e-5);
    println!("41 nodes, floor 1e-5: {err:?}, jet at t = {:.4}", run.st.t_jet);
    assert!(err.is_none(), "{err:?}");
    assert_eq!(run.st.jet_fired, 1);
}
