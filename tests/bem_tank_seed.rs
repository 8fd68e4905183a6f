//! The seed's two bubbles in stage 2 with and without the tank (issue 12 item 3): the gas sphere
//! of the 4 g PETN charge (seed eq. 15 pressure, at rest), 1 m deep, 41 nodes, as the README table
//! reports: unbounded, + free surface (linearised, H = 1 m above), + floor (1 m below; behind the
//! plate of the near-wall case it has no effect). Oracle for the direction and size of the
//! changes: first-order image theory (Rattray 1951; tests/bem_tank.rs): T/T0 − 1 ≈ 0.41 Σ s_i
//! R_max/D_i, the free surface's image −1 at 2H, the floor's +1 at 2 m.
use undex::driver::bem_stage::{run_bem_stage, BemStageConfig, BemStageResult, BemStart};
use undex::driver::cases::{Ambient, Tank};

fn run(standoff: Option<f64>, surface: Option<f64>, floor: Option<f64>) -> BemStageResult {
    run_with(standoff, surface, floor, None)
}

fn run_with(standoff: Option<f64>, surface: Option<f64>, floor: Option<f64>, walls: Option<f64>) -> BemStageResult {
    let mut cfg = BemStageConfig::new(Ambient::seed(), standoff, 41);
    cfg.frames = 0;
    cfg.free_surface_height = surface;
    cfg.floor_depth = floor;
    cfg.side_wall_radius = walls;
    let res = run_bem_stage(&cfg, &BemStart::seed_gas_sphere(41), None).unwrap();
    println!(
        "standoff {standoff:?}, surface {surface:?}, floor {floor:?}, walls {walls:?}: {}; R_max {:.4} m at {:.2} ms, jet {:?} ms, direction {}, {} steps",
        res.end_reason,
        res.r_max,
        res.t_r_max * 1e3,
        res.t_jet.map(|t| (t * 1e5).round() / 1e2),
        res.jet_direction,
        res.steps
    );
    last_state(&res);
    res
}

/// The last sample: where a run stopped before its jet, the poles' speeds say which side leads.
fn last_state(res: &BemStageResult) {
    if let (Some(a), Some(b)) = (res.history.first(), res.history.last()) {
        println!(
            "    last sample t = {:.2} ms: R_eq {:.4} m, w_top {:+.1} m/s, w_bottom {:+.1} m/s (leading: {}), \
             centroid moved {:+.4} m",
            b.t * 1e3,
            b.r_eq,
            b.w_top,
            b.w_bottom,
            if -b.w_top >= b.w_bottom {
                "top, down"
            } else {
                "bottom, up"
            },
            b.z_centroid - a.z_centroid
        );
    }
}

#[test]
#[ignore = "slow: about 3 min for both on 2 cores; cargo test --test bem_tank_seed -- --ignored"]
fn seed_free_field_bubble_in_the_tank() {
    let h = 1.0;
    let open = run(None, None, None);
    let fs = run(None, Some(h), None);
    let tank = run(None, Some(h), Some(1.0));
    let r_max = open.r_max;
    let t_open = open.t_r_max;
    // the surface alone shortens the expansion by ≈ 0.41 R_max/(2H) (to first order)
    let theory = -0.41 * r_max / (2.0 * h);
    let change = fs.t_r_max / t_open - 1.0;
    println!("t(R_max): surface {change:+.4} vs image theory {theory:+.4}");
    assert!(change < 0.0 && (change - theory).abs() < 0.35 * theory.abs());
    // the floor at the same distance compensates its image; the translations (−1 at 4 m, …) remain
    let tank_change = tank.t_r_max / t_open - 1.0;
    let theory_tank = -0.41 * r_max * 2.0 * std::f64::consts::LN_2 / 4.0;
    println!("t(R_max): surface + floor {tank_change:+.4} vs image theory {theory_tank:+.4}");
    assert!(tank_change < 0.0 && tank_change > change);
    for r in [&open, &fs, &tank] {
        assert!(r.error.is_none(), "{:?}", r.error);
    }
}

#[test]
#[ignore = "slow: about 3 min for both on 2 cores; cargo test --test bem_tank_seed -- --ignored"]
fn seed_near_wall_bubble_in_the_tank() {
    let open = run(Some(0.19), None, None);
    let fs = run(Some(0.19), Some(1.0), None);
    let tank = run(Some(0.19), Some(1.0), Some(1.0));
    // the floor lies behind the plate: no effect at all
    assert_eq!(fs.history.len(), tank.history.len());
    assert_eq!(fs.r_max, tank.r_max);
    // the surface shortens the expansion and the jet comes earlier, still toward the plate
    assert!(fs.t_r_max < open.t_r_max);
    assert_eq!((open.jet_direction, fs.jet_direction), (-1, -1));
    assert!(fs.t_jet.unwrap() < open.t_jet.unwrap());
}

/// The cylinder's part of the regular Green's function at the charge (z = 0 on the axis) of a
/// container with a rigid plane w < 0, the surface h > 0 and a rigid cylinder a [1/m] (the
/// eigenfunction series of tests/bem_tank_walls.rs; I1 by series, K1 by its integral).
fn cylinder_sum(w: f64, h: f64, a: f64) -> f64 {
    let i1 = |x: f64| {
        let (mut t, mut s) = (0.5 * x, 0.0);
        for k in 0..60 {
            s += t;
            t *= 0.25 * x * x / ((k as f64 + 1.0) * (k as f64 + 2.0));
        }
        s
    };
    let k1 = |x: f64| {
        (1..30_000)
            .map(|k| (-x * (k as f64 * 1e-3).cosh()).exp() * (k as f64 * 1e-3).cosh())
            .sum::<f64>()
            * 1e-3
            + 0.5e-3 * (-x).exp()
    };
    let l = h - w;
    (0..40)
        .map(|m| {
            let mu = (m as f64 + 0.5) * std::f64::consts::PI / l;
            let c = (mu * w).cos();
            4.0 / l * c * c * k1(mu * a) / i1(mu * a)
        })
        .sum()
}

#[test]
#[ignore = "slow: about 4 min on 2 cores; cargo test --release --test bem_tank_seed -- --ignored"]
fn seed_bubbles_in_the_tank_with_its_walls() {
    let a = Tank::SIDE_WALL_RADIUS;
    let tank = run(None, Some(1.0), Some(1.0));
    let walls = run_with(None, Some(1.0), Some(1.0), Some(a));
    let near = run(Some(0.19), Some(1.0), Some(1.0));
    let near_walls = run_with(Some(0.19), Some(1.0), Some(1.0), Some(a));
    // (with the walls the free-field collapse may end under-resolved before a jet: reported)
    // first-order theory: the walls lengthen the expansion by 0.41 R_max H_cyl (an estimate only:
    // 0.41 R_max H_cyl is not small here)
    let change = walls.t_r_max / tank.t_r_max - 1.0;
    let theory = 0.41 * tank.r_max * cylinder_sum(-1.0, 1.0, a);
    let change_near = near_walls.t_r_max / near.t_r_max - 1.0;
    let theory_near = 0.41 * near.r_max * cylinder_sum(-0.19, 1.0, a);
    println!(
        "t(R_max): the walls {change:+.4} (first order {theory:+.4}); near wall {change_near:+.4} (first order {theory_near:+.4})"
    );
    assert!(change > 0.0 && change_near > 0.0);
    assert!((change / theory - 1.0).abs() < 0.5 && (change_near / theory_near - 1.0).abs() < 0.5);
}

/// One stage-2 variant from the stage-1 hand-off `h1` of `case`: the case's tank replaced by
/// `tank` (None: unbounded), as the pipeline starts stage 2 (`driver::pipeline::run_case`).
fn from_handoff(
    case: &undex::driver::cases::CaseConfig,
    h1: &undex::driver::handoff::SphToBem,
    tank: Option<Tank>,
) -> BemStageResult {
    use undex::driver::bem_stage::potential_from_normal_velocity_in;
    let mut c = *case;
    c.tank = tank;
    let mut cfg = BemStageConfig::for_case(&c);
    cfg.frames = 0;
    let lambda = undex::driver::pipeline::LAMBDA;
    let p0 = (lambda - 1.0) * h1.products_internal_energy / h1.state.v0;
    let phi = potential_from_normal_velocity_in(&h1.r, &h1.z, cfg.wall_si(), &h1.un_outward).unwrap();
    let start = BemStart {
        t0: h1.t,
        r: h1.r.clone(),
        z: h1.z.clone(),
        phi,
        p_gas: p0,
    };
    let t = std::time::Instant::now();
    let res = run_bem_stage(&cfg, &start, None).unwrap();
    println!(
        "{} {:?}: {}; R_max {:.4} m at {:.2} ms, jet {:?} ms, direction {}, {} steps, {:.0} s",
        case.name,
        c.boundaries(),
        res.end_reason,
        res.r_max,
        res.t_r_max * 1e3,
        res.t_jet.map(|t| (t * 1e5).round() / 1e2),
        res.jet_direction,
        res.steps,
        t.elapsed().as_secs_f64()
    );
    last_state(&res);
    res
}

/// The README's table of the seed cases in the tank (issue 12 item 3): stage 1 once per case at
/// the default resolution, then stage 2 from its hand-off unbounded, with the free surface, with
/// surface + floor, and with the side walls too. Oracle for the ordering: the first-order image
/// and eigenfunction estimates above (the surface shortens, the floor and the walls lengthen).
#[test]
#[ignore = "slow: stage 1 twice (≈ 2–4 min each) and eight stage-2 runs; \
            cargo test --release --test bem_tank_seed seed_cases_table -- --ignored --nocapture"]
fn seed_cases_table_from_the_sph_handoff() {
    use undex::driver::cases::{CaseConfig, Resolution};
    use undex::driver::handoff::sph_to_bem;
    use undex::driver::sph_stage::{run_detonation, PRODUCTS};
    for case in [
        CaseConfig::free_field(Resolution::default_run()),
        CaseConfig::near_wall(Resolution::default_run()),
    ] {
        let det = run_detonation(&case, None).unwrap();
        let h1 = sph_to_bem(&det.sys, PRODUCTS, case.resolution.bem_nodes).unwrap();
        let amb = case.ambient;
        let surface_only = Tank {
            floor_depth: None,
            ..Tank::seed(&amb)
        };
        let rows = [
            from_handoff(&case, &h1, None),
            from_handoff(&case, &h1, Some(surface_only)),
            from_handoff(&case, &h1, Some(Tank::seed(&amb))),
            from_handoff(&case, &h1, Some(Tank::seed_with_walls(&amb))),
        ];
        // (a run may end at the energy guard before its jet: the rows report it)
        // the surface shortens the expansion, the walls lengthen it
        assert!(rows[1].t_r_max < rows[0].t_r_max);
        assert!(rows[3].t_r_max > rows[2].t_r_max);
    }
}
