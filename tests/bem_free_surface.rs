//! A bubble below a fully nonlinear free surface (issue 12 item 1; `bem::free_surface`).
//!
//! Oracles: first-order image theory for a far surface (T/T_R − 1 = −0.41 R_max/(2γ), the
//! negative image; Rattray 1951 for the sign-reversed wall; tests/bem_tank.rs), the jet and Kelvin
//! impulse pointing away from the surface (Blake & Gibson 1981), and the conservation of the total
//! energy (kinetic on both boundaries + work against p∞ + free-surface potential energy).
use undex::bem::*;

/// Rayleigh collapse time of an empty cavity from R = 1 [-].
const T_RAYLEIGH: f64 = 0.914681;

struct FsRun {
    p: BemParams,
    st: FreeSurfaceState,
    y: [Vec<f64>; 6],
    ws: Vec<f64>,
}

impl FsRun {
    /// A bubble of radius `r0` at rest at the origin, the surface at `gamma` truncated at `radius`.
    fn new(p: BemParams, n: usize, m: usize, gamma: f64, radius: f64, r0: f64) -> FsRun {
        let mut y = [
            vec![0.0; n],
            vec![0.0; n],
            vec![0.0; n],
            vec![0.0; m],
            vec![0.0; m],
            vec![0.0; m],
        ];
        {
            let [rb, zb, pb, rf, zf, pf] = &mut y;
            init_sphere(r0, 0.0, 0.0, rb, zb, pb).unwrap();
            init_free_surface(gamma, radius, 3.0, rf, zf, pf).unwrap();
        }
        let mut run = FsRun {
            p,
            st: FreeSurfaceState {
                n_bubble: n,
                n_surface: m,
                grading: 3.0,
                ..Default::default()
            },
            y,
            ws: vec![0.0; free_surface_workspace_len(n, m)],
        };
        let (p, mut st, mut ws) = (run.p, run.st, core::mem::take(&mut run.ws));
        free_surface_refresh(&p, &mut st, &run.nodes_ref(), &mut ws).unwrap();
        (run.st, run.ws) = (st, ws);
        run
    }

    fn nodes_ref(&mut self) -> FreeSurfaceNodes<'_> {
        let [rb, zb, pb, rf, zf, pf] = &mut self.y;
        FreeSurfaceNodes {
            rb,
            zb,
            phib: pb,
            rf,
            zf,
            phif: pf,
        }
    }

    fn step(&mut self) -> undex::Result<()> {
        let p = self.p;
        let mut st = self.st;
        let mut ws = core::mem::take(&mut self.ws);
        let r = {
            let mut nodes = self.nodes_ref();
            free_surface_step(&p, &mut st, &mut nodes, &mut ws)
        };
        self.ws = ws;
        if r.is_ok() {
            self.st = st;
        }
        r
    }
}

fn cavity_params(surface: f64) -> BemParams {
    let mut p = BemParams::benchmark(0.0, 1.4, 1.0);
    p.surface_z = surface; // the undisturbed height (has_surface stays 0: no linear image)
    p.smooth_every = 2;
    p.redistribute_every = 4;
    p
}

/// Runs to the jet (or t = 2); returns (run, largest energy error while R_eq > 0.2).
fn collapse(gamma: f64, radius: f64, n: usize, m: usize) -> (FsRun, f64) {
    let mut run = FsRun::new(cavity_params(gamma), n, m, gamma, radius, 1.0);
    let mut drift = 0.0f64;
    while run.st.jet_fired == 0 && run.st.t < 2.0 {
        run.step().unwrap();
        if run.st.diag.bubble.r_eq > 0.2 {
            drift = drift.max(run.st.energy_error);
        }
    }
    (run, drift)
}

#[test]
fn far_surface_shortens_the_collapse_as_image_theory_says() {
    let gamma = 4.0;
    let theory = -0.41 / (2.0 * gamma);
    let mut changes = Vec::new();
    for radius in [15.0, 30.0] {
        let (run, drift) = collapse(gamma, radius, 25, 41);
        let change = run.st.t_jet / T_RAYLEIGH - 1.0;
        let d = run.st.diag;
        println!(
            "gamma {gamma}, truncation {radius}: collapse {:.5}, T/T_R - 1 = {change:+.5} vs image theory {theory:+.5}, jet {}, Kelvin {:.4}, spike {:.4}, edge {:.2e}, energy drift {drift:.2e}, {} steps",
            run.st.t_jet, run.st.jet_direction, d.bubble.kelvin_z, d.spike, d.edge_elevation, run.st.steps
        );
        assert_eq!(run.st.jet_fired, 1);
        assert!(
            (change - theory).abs() < 0.006 + 0.15 * theory.abs(),
            "{change} vs {theory}"
        );
        assert!(drift < 0.01, "energy drift {drift}");
        changes.push(change);
    }
    // the truncation radius: doubling it changes the collapse time by < 10⁻³ of T_R
    assert!((changes[0] - changes[1]).abs() < 1e-3, "{changes:?}");
}

#[test]
fn close_surface_repels_the_cavity_and_follows_its_inflow() {
    // γ = 2 (Blake & Gibson 1981: the surface repels a collapsing bubble, the jet forms on the far
    // side and points away from it); a cavity collapsing from rest is a sink, so the surface above
    // it is drawn down (the spike of a gas bubble comes from its growth and rebound)
    let (run, drift) = collapse(2.0, 15.0, 25, 41);
    let d = run.st.diag;
    println!(
        "gamma 2: jet {} at {:.4} (direction {}), Kelvin impulse {:.4}, centroid {:.4}, spike {:.4}, energy drift {drift:.2e} (surface kinetic {:.4}), {} steps",
        run.st.jet_fired, run.st.t_jet, run.st.jet_direction, d.bubble.kelvin_z, d.bubble.z_centroid, d.spike, d.e_kinetic_surface, run.st.steps
    );
    assert_eq!(
        (run.st.jet_fired, run.st.jet_direction),
        (1, -1),
        "jet away from the surface"
    );
    assert!(d.bubble.kelvin_z < 0.0 && d.bubble.z_centroid < 0.0);
    assert!(
        d.spike < 0.0,
        "the surface above the collapsing cavity is drawn down: {}",
        d.spike
    );
    assert!(drift < 0.01, "energy drift {drift}");
}

#[test]
fn energy_with_gravity_includes_the_surface_potential_energy() {
    // a gas bubble (ε = 100, λ = 1.4, R_max = 1 by Rayleigh–Plesset) 2 R_max below the surface
    // with buoyancy δ = 0.3: the surface's ½ δ² ∫ η² dA is part of the conserved energy
    let r0 = 0.1651;
    let mut p = BemParams::benchmark(100.0, 1.4, r0);
    (p.delta, p.surface_z) = (0.3, 2.0);
    p.smooth_every = 2;
    p.redistribute_every = 4;
    let (n, m) = (25, 41);
    let mut run = FsRun::new(p, n, m, 2.0, 15.0, r0);
    let (mut drift, mut epf_max) = (0.0f64, 0.0f64);
    while run.st.t < 1.0 {
        run.step().unwrap();
        drift = drift.max(run.st.energy_error);
        epf_max = epf_max.max(run.st.diag.e_potential_surface);
    }
    let d = run.st.diag;
    println!(
        "gas bubble, delta 0.3, surface at 2: t {:.3} R_eq {:.4}, spike {:.4}, surface potential energy max {epf_max:.3e} (E_ref {:.3}), energy drift {drift:.2e}",
        run.st.t, d.bubble.r_eq, d.spike, run.st.e_ref
    );
    // the surface term is larger than the error: without it the energy would not balance
    assert!(epf_max / run.st.e_ref > drift, "{epf_max} vs {drift}");
    assert!(drift < 0.01, "energy drift {drift}");
}

/// The seed's free-field bubble in the tank, nondimensional (ε = p_g0/Δp of seed eq. 15 at the
/// charge volume, λ = 1.25, δ = 0.155, R_max = 1 by Rayleigh–Plesset ≈ 0.30 m, so the surface at
/// H = 1 m is 3.3 R_max above and the floor 3.3 R_max below): the nonlinear surface against the
/// linearised one of the pipeline (`Wall::Tank`). Both must agree to first order; the test reports
/// the difference the linearisation makes on t(R_max) and the jet.
#[test]
#[ignore = "slow: 50 s on 2 cores; cargo test --test bem_free_surface -- --ignored"]
fn seed_bubble_nonlinear_against_linearised_surface() {
    let seed = undex::driver::bem_stage::SeedGasSphere::new();
    let dp = 101_325.0 + 1000.0 * 9.81 * 1.0;
    let eps = seed.p_gas / dp;
    let r0 = 1.0 / rp_volume_ratio(eps, 1.25).cbrt();
    let r_max_si = seed.radius / r0;
    let h = 1.0 / r_max_si;
    let mut p = BemParams::near_wall(eps, 1.25, r0, h, 0.155);
    p.smooth_every = 2;
    p.redistribute_every = 4;
    p.dt_max = 0.005;
    let (n, m) = (25, 41);
    // nonlinear surface at +h, floor at −h by its image
    let mut pn = p;
    pn.surface_z = h;
    let mut run = FsRun::new(pn, n, m, h, 15.0, r0);
    let (mut rm_n, mut tm_n, mut spike_max) = (0.0f64, 0.0, f64::NEG_INFINITY);
    while run.st.jet_fired == 0 && run.st.t < 3.0 {
        run.step().unwrap();
        let d = run.st.diag;
        if d.bubble.r_eq > rm_n {
            (rm_n, tm_n) = (d.bubble.r_eq, d.bubble.t);
        }
        spike_max = spike_max.max(d.spike);
    }
    let (jet_n, drift_n) = (run.st.t_jet, run.st.energy_error);
    // linearised surface
    let mut pl = p;
    (pl.has_surface, pl.surface_z) = (1, h);
    let (mut r, mut z, mut phi) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut ws = vec![0.0; workspace_len(n)];
    let mut st = BubbleState::new(n);
    start_sphere(&pl, r0, 0.0, 0.0, &mut st, &mut r, &mut z, &mut phi, &mut ws).unwrap();
    let (mut rm_l, mut tm_l) = (0.0f64, 0.0);
    while st.jet_fired == 0 && st.t < 3.0 {
        step(&pl, &mut st, &mut r, &mut z, &mut phi, &mut ws).unwrap();
        if st.diag.r_eq > rm_l {
            (rm_l, tm_l) = (st.diag.r_eq, st.t);
        }
    }
    println!(
        "seed bubble, H = {h:.3} R_max, floor -{h:.3}: nonlinear R_max {rm_n:.4} at {tm_n:.4}, jet {jet_n:.4} (direction {}), spike max {spike_max:.4}, energy error {drift_n:.2e}; linearised R_max {rm_l:.4} at {tm_l:.4}, jet {:.4} (direction {})",
        run.st.jet_direction, st.t_jet, st.jet_direction
    );
    assert_eq!((run.st.jet_fired, st.jet_fired), (1, 1));
    // first order: the two agree to O((R_max/H)²) of the period, a few per cent of its change
    assert!((tm_n / tm_l - 1.0).abs() < 0.01, "{tm_n} vs {tm_l}");
    assert!((jet_n / st.t_jet - 1.0).abs() < 0.02, "{jet_n} vs {}", st.t_jet);
}

#[test]
#[ignore = "a measurement for docs/bem_tank.md (no published number compared); 1-2 min"]
fn spike_above_a_gas_bubble_at_gamma_1() {
    // ε = 100, λ = 1.4, R_max = 1, no gravity, the surface 1 R_max above the inception point
    let r0 = 0.1651;
    let mut p = BemParams::benchmark(100.0, 1.4, r0);
    p.surface_z = 1.0;
    p.smooth_every = 2;
    p.redistribute_every = 4;
    let mut run = FsRun::new(p, 25, 41, 1.0, 15.0, r0);
    let mut spike_max = 0.0f64;
    let mut end = String::new();
    while run.st.jet_fired == 0 && run.st.t < 3.0 {
        if let Err(e) = run.step() {
            end = format!("{e}");
            break;
        }
        spike_max = spike_max.max(run.st.diag.spike);
        if run.st.steps % 100 == 0 {
            let d = run.st.diag;
            println!(
                "t {:.4} R_eq {:.4} spike {:.4} top {:.4} bottom {:.4} energy error {:.2e}",
                d.bubble.t, d.bubble.r_eq, d.spike, d.bubble.z_top, d.bubble.z_bottom, run.st.energy_error
            );
        }
    }
    println!(
        "gamma 1: end {end:?} at t {:.4}, jet {} direction {}, spike {:.4} (max {spike_max:.4})",
        run.st.t, run.st.jet_fired, run.st.jet_direction, run.st.diag.spike
    );
}
