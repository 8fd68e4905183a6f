//! Stage 2 runner in SI (`undex::driver::bem_stage`) against closed forms and an SI Rayleigh–Plesset
//! oracle: a free-field sphere from rest, the Neumann hand-off on a sphere, the water state around a
//! pulsating sphere, and the seed's near-wall bubble through to the jet with its output files.
use undex::driver::bem_stage::*;
use undex::driver::cases::Ambient;
use undex::driver::output::CaseDir;

/// Ambient without gravity (so a free-field bubble stays spherical): p∞ = 10⁵ Pa.
fn ambient_no_gravity() -> Ambient {
    Ambient {
        p_atm: 1.0e5,
        depth: 0.0,
        rho: 1000.0,
        g: 0.0,
        p_vapour: 0.0,
    }
}

/// SI Rayleigh–Plesset oracle: ρ (R R̈ + 1.5 Ṙ²) = p0 (R0/R)^{3λ} − p∞ from rest at R0 (RK4, fine
/// fixed step). Returns (R_max [m], t(R_max) [s], period = time of the first minimum [s]).
fn rp_si(r0: f64, p0: f64, lambda: f64, p_inf: f64, rho: f64) -> (f64, f64, f64) {
    let f = |r: f64, v: f64| (p0 * (r0 / r).powf(3.0 * lambda) - p_inf) / (rho * r) - 1.5 * v * v / r;
    let (mut r, mut v, mut t) = (r0, 0.0f64, 0.0);
    let dt = 2e-8;
    let (mut r_max, mut t_max, mut past) = (r0, 0.0, false);
    loop {
        let (k1r, k1v) = (v, f(r, v));
        let (k2r, k2v) = (v + 0.5 * dt * k1v, f(r + 0.5 * dt * k1r, v + 0.5 * dt * k1v));
        let (k3r, k3v) = (v + 0.5 * dt * k2v, f(r + 0.5 * dt * k2r, v + 0.5 * dt * k2v));
        let (k4r, k4v) = (v + dt * k3v, f(r + dt * k3r, v + dt * k3v));
        let vn = v + dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        r += dt / 6.0 * (k1r + 2.0 * k2r + 2.0 * k3r + k4r);
        if !past && v > 0.0 && vn <= 0.0 {
            past = true;
            r_max = r;
            t_max = t + dt * v / (v - vn);
        }
        if past && v < 0.0 && vn >= 0.0 {
            return (r_max, t_max, t + dt * (-v) / (vn - v));
        }
        v = vn;
        t += dt;
    }
}

#[test]
fn free_field_sphere_from_rest_matches_rayleigh_plesset_in_si() {
    let amb = ambient_no_gravity();
    let (r0, p0, lambda) = (0.02, 5.0e6, 1.25);
    let (rm, tm, period) = rp_si(r0, p0, lambda, amb.p_inf(), amb.rho);
    let mut cfg = BemStageConfig::new(amb, None, 33);
    cfg.lambda = lambda;
    cfg.t_max = 1.05 * period;
    cfg.frames = 4;
    cfg.references.radius.push((rm, "RP R_max".into()));
    cfg.references.times.push((period, "RP period".into()));
    let case = CaseDir::create(std::env::temp_dir().join("undex_bem_stage_test"), "free_field").unwrap();
    let log = case.log().unwrap();
    let start = BemStart::sphere(r0, p0, 0.0, 25); // resampled to 33 nodes
    let res = run_bem_stage(&cfg, &start, Some((&case, &log))).unwrap();
    // first minimum of R_eq after the maximum, refined by a parabola through the three samples
    let h = &res.history;
    let k = (1..h.len() - 1)
        .find(|&k| h[k].t > res.t_r_max && h[k].r_eq <= h[k - 1].r_eq && h[k].r_eq < h[k + 1].r_eq)
        .expect("a minimum of R_eq");
    let (t, y) = (
        [h[k - 1].t, h[k].t, h[k + 1].t],
        [h[k - 1].r_eq, h[k].r_eq, h[k + 1].r_eq],
    );
    let (d1, d2) = ((y[1] - y[0]) / (t[1] - t[0]), (y[2] - y[1]) / (t[2] - t[1]));
    let a = (d2 - d1) / (t[2] - t[0]);
    let t_min = 0.5 * (t[0] + t[1]) - d1 / (2.0 * a);
    let e0 = h[h.len() / 10].e_total;
    let e_dev = h[h.len() / 10..]
        .iter()
        .map(|s| (s.e_total / e0 - 1.0).abs())
        .fold(0.0, f64::max);
    println!(
        "SI sphere R0 = {r0} m, p0 = {p0:.2e} Pa, lambda {lambda}: R_max {:.5} m vs RP {rm:.5} m ({:+.3} %), \
         t(R_max) {:.4} ms vs {:.4} ms ({:+.3} %), period {:.4} ms vs {:.4} ms ({:+.3} %), {} steps, \
         energy drift {:.2e}, end: {}",
        res.r_max,
        100.0 * (res.r_max / rm - 1.0),
        res.t_r_max * 1e3,
        tm * 1e3,
        100.0 * (res.t_r_max / tm - 1.0),
        t_min * 1e3,
        period * 1e3,
        100.0 * (t_min / period - 1.0),
        res.steps,
        e_dev,
        res.end_reason
    );
    assert!((res.r_max / rm - 1.0).abs() < 2e-3);
    assert!((res.t_r_max / tm - 1.0).abs() < 5e-3);
    assert!((t_min / period - 1.0).abs() < 2e-3);
    assert_eq!(res.end_reason, "time limit");
    assert!(res.t_jet.is_none() && res.min_wall_gap.is_nan());
    for f in [
        "bem_history.csv",
        "bem_radius.png",
        "bem_poles.png",
        "2_bem_pulsation_meridian.pvd",
        "2_bem_pulsation_surface.pvd",
    ] {
        assert!(case.file(f).is_file(), "{f} missing");
    }
    let (cols, rows) = undex::driver::output::csv::read_csv(case.file("bem_history.csv")).unwrap();
    assert_eq!(cols.len(), 10);
    assert_eq!(rows.len(), h.len());
}

/// (R, Ṙ) of the SI Rayleigh–Plesset solution from rest at R0 at time `t_at` [s].
fn rp_si_state(r0: f64, p0: f64, lambda: f64, p_inf: f64, rho: f64, t_at: f64) -> (f64, f64) {
    let f = |r: f64, v: f64| (p0 * (r0 / r).powf(3.0 * lambda) - p_inf) / (rho * r) - 1.5 * v * v / r;
    let (mut r, mut v) = (r0, 0.0f64);
    let steps = 200_000;
    let dt = t_at / steps as f64;
    for _ in 0..steps {
        let (k1r, k1v) = (v, f(r, v));
        let (k2r, k2v) = (v + 0.5 * dt * k1v, f(r + 0.5 * dt * k1r, v + 0.5 * dt * k1v));
        let (k3r, k3v) = (v + 0.5 * dt * k2v, f(r + 0.5 * dt * k2r, v + 0.5 * dt * k2v));
        let (k4r, k4v) = (v + dt * k3v, f(r + dt * k3r, v + dt * k3v));
        v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        r += dt / 6.0 * (k1r + 2.0 * k2r + 2.0 * k3r + k4r);
    }
    (r, v)
}

#[test]
fn moving_start_continues_the_rayleigh_plesset_solution() {
    // a sphere handed over at t0 = 1 ms of the RP solution from rest (R, Ṙ > 0, p_g on the
    // adiabat; φ = −R Ṙ): the BEM run from there must reach the R_max and the period of the solution
    // from rest, which checks that a nonzero start potential and t0 are carried through the scaling
    let amb = ambient_no_gravity();
    let (r0, p0, lambda) = (0.02, 5.0e6, 1.25);
    let (rm, tm, period) = rp_si(r0, p0, lambda, amb.p_inf(), amb.rho);
    let t0 = 1.0e-3;
    let (r1, v1) = rp_si_state(r0, p0, lambda, amb.p_inf(), amb.rho, t0);
    let p1 = p0 * (r0 / r1).powf(3.0 * lambda);
    let mut cfg = BemStageConfig::new(amb, None, 33);
    cfg.lambda = lambda;
    cfg.t_max = tm;
    let start = BemStart {
        t0,
        ..BemStart::sphere(r1, p1, v1, 33)
    };
    let res = run_bem_stage(&cfg, &start, None).unwrap();
    // R_max by a parabola through the samples around the largest one
    let h = &res.history;
    let k = (1..h.len() - 1)
        .max_by(|&a, &b| h[a].r_eq.total_cmp(&h[b].r_eq))
        .unwrap();
    let (t, y) = (
        [h[k - 1].t, h[k].t, h[k + 1].t],
        [h[k - 1].r_eq, h[k].r_eq, h[k + 1].r_eq],
    );
    let (d1, d2) = ((y[1] - y[0]) / (t[1] - t[0]), (y[2] - y[1]) / (t[2] - t[1]));
    let a = (d2 - d1) / (t[2] - t[0]);
    let t_peak = 0.5 * (t[0] + t[1]) - d1 / (2.0 * a);
    println!(
        "start at t0 = {} ms: R = {r1:.5} m, R' = {v1:.3} m/s, p_g = {p1:.4e} Pa (scale R_max {:.4} m); \
         R_max {:.5} m vs RP {rm:.5} m ({:+.3} %), t(R_max) {:.4} ms vs {:.4} ms ({:+.3} %) [RP period {:.3} ms]",
        t0 * 1e3,
        res.final_state.scaling.length,
        res.r_max,
        100.0 * (res.r_max / rm - 1.0),
        t_peak * 1e3,
        tm * 1e3,
        100.0 * (t_peak / tm - 1.0),
        period * 1e3
    );
    assert!((res.history[0].t - t0).abs() < 1e-12);
    assert!((res.history[0].r_eq / r1 - 1.0).abs() < 1e-3);
    assert!((res.r_max / rm - 1.0).abs() < 2e-3);
    assert!((t_peak / tm - 1.0).abs() < 2e-3);
}

#[test]
fn potential_from_uniform_normal_velocity_on_a_sphere() {
    // φ = −R U on a sphere whose wall moves outward at U (free field, closed form)
    let (rad, u) = (0.1, 3.0);
    let s = BemStart::sphere(rad, 1e5, 0.0, 41);
    let z: Vec<f64> = s.z.iter().map(|v| v + 0.05).collect(); // off the origin: no difference in free field
    let phi = potential_from_normal_velocity(&s.r, &z, None, &vec![u; 41]).unwrap();
    let err = phi.iter().map(|p| (p + rad * u).abs()).fold(0.0, f64::max) / (rad * u);
    println!(
        "Neumann hand-off on a sphere: phi = {:.6} m²/s vs -R U = {:.6}, max rel. error {err:.2e}",
        phi[20],
        -rad * u
    );
    assert!(err < 1e-4);
    assert!(potential_from_normal_velocity(&s.r, &z, None, &[u; 3]).is_err());
}

#[test]
fn water_state_around_a_pulsating_sphere_matches_closed_forms_in_si() {
    let amb = ambient_no_gravity();
    let (rad, rdot, p_gas) = (0.1, 2.0, 3.0e5);
    let mut cfg = BemStageConfig::new(amb, None, 41);
    cfg.t_max = 0.0; // no step: the start state
    let start = BemStart::sphere(rad, p_gas, rdot, 41);
    let res = run_bem_stage(&cfg, &start, None).unwrap();
    let fin = &res.final_state;
    let (rho, p_inf) = (amb.rho, amb.p_inf());
    let rddot = ((p_gas - p_inf) / rho - 1.5 * rdot * rdot) / rad;
    let un = fin.normal_velocity();
    let un_err = un.iter().map(|v| (v - rdot).abs()).fold(0.0, f64::max) / rdot;
    let pts: Vec<[f64; 2]> = [(1.1, 0.4), (1.5, 1.3), (3.0, 2.2), (8.0, 0.0)]
        .iter()
        .map(|&(k, th): &(f64, f64)| [k * rad * th.sin(), k * rad * th.cos()])
        .collect();
    let ws = fin.water_state(&pts).unwrap();
    let mut worst = [0.0f64; 4];
    for (pt, w) in pts.iter().zip(&ws) {
        let d = pt[0].hypot(pt[1]);
        let phi = -rad * rad * rdot / d;
        let u = rad * rad * rdot / (d * d);
        let (ur, uz) = (u * pt[0] / d, u * pt[1] / d);
        let phit = -(2.0 * rad * rdot * rdot + rad * rad * rddot) / d;
        let p = p_inf - rho * (phit + 0.5 * u * u);
        let e = [
            (w.phi / phi - 1.0).abs(),
            (w.velocity[0] - ur).hypot(w.velocity[1] - uz) / u,
            (w.phi_t / phit - 1.0).abs(),
            (w.pressure - p).abs() / (p_gas - p_inf).abs(),
        ];
        println!(
            "r = {d:.3} m: phi {:.6} vs {phi:.6} m²/s, |u| {:.5} vs {u:.5} m/s, phi_t {:.3} vs {phit:.3} m²/s², p {:.1} vs {p:.1} Pa",
            w.phi,
            w.velocity[0].hypot(w.velocity[1]),
            w.phi_t,
            w.pressure
        );
        for k in 0..4 {
            worst[k] = worst[k].max(e[k]);
        }
    }
    println!(
        "outward normal velocity err {un_err:.2e}; max rel. errors: phi {:.2e}, u {:.2e}, phi_t {:.2e}, p {:.2e} (of p_g - p_inf)",
        worst[0], worst[1], worst[2], worst[3]
    );
    assert!(un_err < 1e-4);
    assert!(worst[0] < 1e-4 && worst[1] < 1e-3 && worst[2] < 1e-4 && worst[3] < 1e-4);
    // inside the bubble: an error, not a value
    assert!(fin.water_state(&[[0.0, 0.01]]).is_err());
    assert_eq!(res.steps, 0);
    assert!((fin.volume / (4.0 / 3.0 * std::f64::consts::PI * rad.powi(3)) - 1.0).abs() < 1e-3);
}

#[test]
fn seed_near_wall_bubble_in_si_jets_toward_the_plate() {
    // the seed's 4 g PETN bubble (gas sphere of the charge volume at rest, seed eq. 15 pressure),
    // charge 0.19 m above the plate, 1 m deep: the run reaches the jet detector, jet downward
    let mut cfg = BemStageConfig::new(Ambient::seed(), Some(0.19), 41);
    cfg.frames = 0;
    let res = run_bem_stage(&cfg, &BemStart::seed_gas_sphere(41), None).unwrap();
    println!(
        "near wall (SI, 41 nodes): {} at {:.2} ms, R_max {:.4} m at {:.2} ms, jet {:?} ms {:?} m/s direction {}, \
         min gap {:.2e} m, {} steps",
        res.end_reason,
        res.final_state.t * 1e3,
        res.r_max,
        res.t_r_max * 1e3,
        res.t_jet.map(|t| t * 1e3),
        res.jet_speed,
        res.jet_direction,
        res.min_wall_gap,
        res.steps
    );
    assert_eq!(res.end_reason, "jet detector fired");
    assert_eq!(res.jet_direction, -1);
    assert!(res.min_wall_gap > 0.0);
    // the water state of the final surface is there for the BEM → SPH hand-off; beyond the plate
    // it is refused
    let w = res.final_state.water_state(&[[1.0, 0.0]]).unwrap();
    println!(
        "water state 1 m away: p = {:.1} Pa (p_inf {:.1})",
        w[0].pressure,
        Ambient::seed().p_inf()
    );
    assert!(w[0].pressure.is_finite());
    assert!(res.final_state.water_state(&[[0.0, -0.5]]).is_err());
}

#[test]
fn resampling_keeps_the_sphere_and_bad_starts_are_refused() {
    // 25 → 61 nodes along the splines: new nodes on the sphere, φ = a + b z reproduced
    let s = BemStart::sphere(0.1, 1e5, 0.0, 25);
    let phi: Vec<f64> = s.z.iter().map(|z| 1.0 + 3.0 * z).collect();
    let (r, z, p) = resample_meridian(&s.r, &s.z, &phi, 61).unwrap();
    let (mut e_geo, mut e_phi, mut e_gap) = (0.0f64, 0.0f64, 0.0f64);
    let h = std::f64::consts::PI * 0.1 / 60.0;
    for i in 0..61 {
        e_geo = e_geo.max((r[i].hypot(z[i]) - 0.1).abs() / 0.1);
        e_phi = e_phi.max((p[i] - 1.0 - 3.0 * z[i]).abs());
        if i > 0 {
            e_gap = e_gap.max(((r[i] - r[i - 1]).hypot(z[i] - z[i - 1]) - h).abs() / h);
        }
    }
    println!("resampled sphere: radius err {e_geo:.2e}, phi err {e_phi:.2e}, spacing dev {e_gap:.2e}");
    assert!(e_geo < 1e-4 && e_phi < 1e-3 && e_gap < 1e-2);
    let cfg = BemStageConfig::new(ambient_no_gravity(), None, 33);
    let bad = |f: &dyn Fn(&mut BemStart)| {
        let mut s = BemStart::sphere(0.1, 1e6, 0.0, 25);
        f(&mut s);
        run_bem_stage(&cfg, &s, None).map(|_| ()).unwrap_err()
    };
    let errs = [
        bad(&|s| s.r[0] = 0.01),      // not on the axis
        bad(&|s| s.z.reverse()),      // bottom to top
        bad(&|s| s.phi.truncate(20)), // length mismatch
        bad(&|s| s.z[7] = f64::NAN),  // non-finite
        bad(&|s| s.p_gas = -1.0),     // negative pressure
        bad(&|s| s.r[5] = -0.02),     // negative radius
    ];
    for e in &errs {
        println!("refused: {e}");
    }
    let wall = BemStageConfig::new(ambient_no_gravity(), Some(0.05), 33);
    // a sphere of radius 0.1 around the origin reaches through a plate 0.05 below it
    let e = run_bem_stage(&wall, &BemStart::sphere(0.1, 1e6, 0.0, 25), None)
        .map(|_| ())
        .unwrap_err();
    println!("refused: {e}");
}
