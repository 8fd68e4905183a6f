//! The tank's planes by images (issue 12, items 1–2 in their first-order form): a free surface
//! linearised about its undisturbed plane (φ = 0 there, a negative image; Blake & Gibson 1981 §2)
//! and a rigid floor (positive image), alone and together ([`Wall::Tank`], the image series of two
//! parallel planes).
//!
//! Oracle for the periods: first-order image theory. A Rayleigh cavity (ε = 0, R0 = 1 at rest)
//! near one rigid plane at standoff γ collapses in T_R (1 + 0.205/γ) (Rattray 1951; 0.205 =
//! 0.41 · ½, the image at distance 2γ). To first order the images superpose: with images of
//! signs s_i at distances D_i from the bubble centre, T/T_R = 1 + 0.41 Σ s_i / D_i. The sums are
//! written out here, to many more terms than the code's series, independently of `Wall::images`.
//! Jets: a bubble below a free surface jets away from it, downward, and its Kelvin impulse points
//! down (Blake & Gibson 1981, 1987).
#[path = "bem_common/mod.rs"]
mod common;
use common::*;
use undex::bem::*;

/// Rayleigh collapse time of an empty cavity from R = 1 [-] (0.914681 √(ρ/Δp) R_max).
const T_RAYLEIGH: f64 = 0.914681;

fn cavity(p: BemParams, n: usize) -> Run {
    let mut run = Run::sphere(p, n, 1.0, 0.0);
    while run.st.jet_fired == 0 && run.st.t < 2.0 {
        run.step().unwrap();
    }
    run
}

fn cavity_params(wall: Option<f64>, surface: Option<f64>) -> BemParams {
    let mut p = BemParams::benchmark(0.0, 1.4, 1.0);
    if let Some(w) = wall {
        p.has_wall = 1;
        p.wall_z = w;
    }
    if let Some(h) = surface {
        p.has_surface = 1;
        p.surface_z = h;
    }
    p.smooth_every = 2;
    p.redistribute_every = 4;
    p
}

/// Σ s_i / D_i over the images of a bubble at z = 0 between a rigid plane z = w < 0 and a
/// free surface z = h > 0 (either may be absent), summed directly to ±`terms` periods.
fn image_sum(w: Option<f64>, h: Option<f64>) -> f64 {
    match (w, h) {
        (None, None) => 0.0,
        (Some(w), None) => 1.0 / (2.0 * w.abs()),
        (None, Some(h)) => -1.0 / (2.0 * h),
        (Some(w), Some(h)) => {
            // images: translations by 2k(h − w), sign (−1)^k; mirrors in w + k(h − w), sign (−1)^k
            let l = h - w;
            let mut s = 0.0;
            let terms = 200_000i64;
            for k in -terms..=terms {
                let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
                let wt = if k.abs() == terms { 0.5 } else { 1.0 };
                let mirror = w + k as f64 * l;
                s += wt * sign / (2.0 * mirror.abs());
                if k != 0 {
                    s += wt * sign / (2.0 * (k as f64 * l).abs());
                }
            }
            s
        }
    }
}

#[test]
fn collapse_time_against_first_order_image_theory() {
    // (rigid plane, free surface): far surface, far floor, the two together (symmetric and not)
    let cases = [
        (None, Some(4.0)),
        (Some(-4.0), None),
        (Some(-4.0), Some(4.0)),
        (Some(-3.0), Some(5.0)),
    ];
    for (w, h) in cases {
        let run = cavity(cavity_params(w, h), 25);
        assert_eq!(run.st.jet_fired, 1);
        let change = run.st.t_jet / T_RAYLEIGH - 1.0;
        let theory = 0.41 * image_sum(w, h);
        println!(
            "rigid {w:?}, surface {h:?}: collapse at {:.5}, T/T_R - 1 = {change:+.5} vs image theory {theory:+.5}, jet direction {}",
            run.st.t_jet, run.st.jet_direction
        );
        // first order in 1/γ: the difference is O(γ⁻²) plus the BEM's own collapse-time error
        // (a few 10⁻³ at 25 nodes, bem_rayleigh_collapse.rs)
        assert!(
            (change - theory).abs() < 0.006 + 0.15 * theory.abs(),
            "{change} vs {theory}"
        );
    }
}

#[test]
fn cavity_below_a_free_surface_jets_away_and_conserves_energy() {
    // an empty cavity (ε = 0) from R = 1 at rest, the linearised surface at γ = 2 above it
    // (Blake & Gibson 1981: the jet forms on the side away from the surface)
    let p = cavity_params(None, Some(2.0));
    let mut run = Run::sphere(p, 25, 1.0, 0.0);
    let e0 = run.st.diag.e_total;
    let (mut drift, mut kz_min) = (0.0f64, 0.0f64);
    while run.st.jet_fired == 0 && run.st.t < 2.0 {
        run.step().unwrap();
        let d = run.st.diag;
        // the energy until the last stage of the collapse (R_eq < 0.2, where the 25-node jet is
        // under-resolved, as in free field)
        if d.r_eq > 0.2 {
            drift = drift.max((d.e_total / e0 - 1.0).abs());
        }
        kz_min = kz_min.min(d.kelvin_z);
    }
    let d = run.st.diag;
    println!(
        "cavity, surface at 2: jet {} at t = {:.4}, direction {}, speed {:.3}, Kelvin impulse {:.4} (min {kz_min:.4}), centroid {:.4}, energy drift {drift:.2e}",
        run.st.jet_fired, run.st.t_jet, run.st.jet_direction, run.st.jet_speed, d.kelvin_z, d.z_centroid
    );
    assert_eq!(run.st.jet_fired, 1);
    assert_eq!(
        run.st.jet_direction, -1,
        "the jet must point away from the free surface"
    );
    assert!(
        d.kelvin_z < 0.0,
        "Kelvin impulse must point away from the surface: {}",
        d.kelvin_z
    );
    assert!(
        d.z_centroid < 0.0,
        "the cavity migrates away from the surface: {}",
        d.z_centroid
    );
    // kinetic (½∮φ ∂φ/∂n over the bubble: φ = 0 on the surface plane) + work against p∞ is a
    // constant of the motion
    assert!(drift < 0.01, "energy drift {drift}");
}
