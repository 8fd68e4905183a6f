//! The cell-order permutation of a stage's particle set (`SphSystem::sort_by_cells`, which the
//! stages run at set-up and again when the symmetric pair pass's far pairs grow): a short run of
//! the near-wall stage 1 with and without it gives the same physics to round-off (oracle: the run
//! in the order the stage builds, dummies after the fluid; the two differ only in the summation
//! order of the pair sums), and the symmetric pair pass runs in both, with far pairs only in the
//! unsorted one. The set runs as stage 1 does, with the corrected continuity (issue 11), which the
//! symmetric pass takes too.

use undex::driver::cases::{CaseConfig, Resolution};
use undex::driver::sph_par::SphSystem;
use undex::driver::sph_stage::build_detonation;
use undex::sph::GradientCorrection;

/// The near-wall stage-1 set at 3 mm to r, z ≤ 0.15 m (≈ 5 800 particles: above the 4 096 of the
/// symmetric pass's smallest blocks).
fn stage1() -> SphSystem<2> {
    let res = Resolution {
        sph1_dx: 3e-3,
        sph1_extent: 0.15,
        ..Resolution::coarse_test()
    };
    let (mut sys, ..) = build_detonation(&CaseConfig::near_wall(res)).unwrap();
    assert_eq!(sys.params.gradient_correction, GradientCorrection::Continuity);
    sys.rebuild().unwrap();
    sys.evaluate().unwrap();
    sys
}

/// Largest |a_i − b_map(i)| over the particles, and the largest |b|, of one per-particle field.
fn dev<T: Copy>(a: &[T], b: &[T], map: &[usize], f: impl Fn(T) -> f64) -> (f64, f64) {
    map.iter().enumerate().fold((0.0f64, 0.0f64), |(d, s), (i, &m)| {
        (d.max((f(a[i]) - f(b[m])).abs()), s.max(f(b[m]).abs()))
    })
}

#[test]
fn stage_one_in_cell_order_gives_the_same_physics() {
    let mut a = stage1();
    let mut b = stage1();
    let n = a.len();
    assert!(n >= 4096, "n = {n}");
    let mut map = b.sort_by_cells().unwrap();
    b.reorder = true;
    let steps = 12;
    for k in 0..2 * steps {
        if k == steps {
            // Sorting again mid-run, with the lists kept (permuted) and reused.
            let p = b.sort_by_cells().unwrap();
            map = p.iter().map(|&q| map[q]).collect();
        }
        let reorders = b.reorders();
        a.step(f64::INFINITY).unwrap();
        b.step(f64::INFINITY).unwrap();
        assert_eq!(
            b.reorders(),
            reorders,
            "no automatic reorder this early: the map stays valid"
        );
    }
    let (pa, pb) = (a.last_built_plan().unwrap(), b.last_built_plan().unwrap());
    println!(
        "as built: {pa:?}\ncell order: {pb:?}; {} vs {} list builds",
        a.rebuild_count(),
        b.rebuild_count()
    );
    assert!(
        pa.block.is_some() && pb.block.is_some(),
        "the symmetric pass runs in both"
    );
    assert!(pa.far_entries > 0, "the dummies after the fluid are far pairs");
    assert!(
        pb.far_entries * 1000 < pb.entries,
        "cell order leaves (almost) no far pairs"
    );
    assert!((a.t - b.t).abs() <= 1e-12 * a.t, "t: {} vs {}", a.t, b.t);
    // Every field to 1e-12 of its largest magnitude after 24 steps (measured: 2–6e-16, round-off;
    // the positions to 6e-16 of the spacing).
    for (what, (d, s)) in [
        ("x_r", dev(&b.x, &a.x, &map, |x| x[0])),
        ("x_z", dev(&b.x, &a.x, &map, |x| x[1])),
        ("v_r", dev(&b.v, &a.v, &map, |v| v[0])),
        ("v_z", dev(&b.v, &a.v, &map, |v| v[1])),
        ("rho", dev(&b.rho, &a.rho, &map, |x| x)),
        ("e", dev(&b.e, &a.e, &map, |x| x)),
        ("p", dev(&b.p, &a.p, &map, |x| x)),
    ] {
        println!("{what}: max deviation {d:.3e} of {s:.3e}");
        assert!(s > 0.0 && d <= 1e-12 * s, "{what}: {d} of {s}");
    }
    // The same particles: masses, materials and kinds follow the permutation exactly.
    assert!((0..n).all(|i| b.m[i] == a.m[map[i]] && b.mat[i] == a.mat[map[i]] && b.kind[i] == a.kind[map[i]]));
}
