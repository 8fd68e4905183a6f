//! Panel integrals of the 3-D BEM against an adaptive brute-force reference quadrature.
//!
//! Oracle: the integrals ∫ N_j/(4πR) and ∫ N_j w/(4πR³) over the triangle computed here by adaptive
//! subdivision (each triangle split into four until a degree-2 edge-midpoint rule on the parent and
//! on its children agree to 1e-14), independent of the closed forms and Gauss rules under test.

// Index loops mirror the formulas (vertex j, node i).
#![allow(clippy::needless_range_loop)]

use undex::bem3d::{influence, influence_exact, Bem3dRules, PanelInfluence};

type P = [f64; 3];

fn lerp3(a: &[P; 3], l: [f64; 3]) -> P {
    core::array::from_fn(|d| l[0] * a[0][d] + l[1] * a[1][d] + l[2] * a[2][d])
}

/// Area and unit normal of a triangle.
fn area_normal(a: &[P; 3]) -> (f64, P) {
    let u: P = core::array::from_fn(|d| a[1][d] - a[0][d]);
    let v: P = core::array::from_fn(|d| a[2][d] - a[0][d]);
    let c = [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ];
    let m = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
    (0.5 * m, [c[0] / m, c[1] / m, c[2] / m])
}

fn area(a: &[P; 3]) -> f64 {
    area_normal(a).0
}

fn normal(a: &[P; 3]) -> P {
    area_normal(a).1
}

/// The six integrands at barycentric point `l` of the big panel `big`.
fn integrand(x: &P, big: &[P; 3], n: &P, l: [f64; 3]) -> [f64; 6] {
    let y = lerp3(big, l);
    let r = ((x[0] - y[0]).powi(2) + (x[1] - y[1]).powi(2) + (x[2] - y[2]).powi(2)).sqrt();
    let w = (x[0] - y[0]) * n[0] + (x[1] - y[1]) * n[1] + (x[2] - y[2]) * n[2];
    let g = 1.0 / (4.0 * std::f64::consts::PI * r);
    [
        l[0] * g,
        l[1] * g,
        l[2] * g,
        l[0] * g * w / (r * r),
        l[1] * g * w / (r * r),
        l[2] * g * w / (r * r),
    ]
}

/// Edge-midpoint rule on the sub-triangle with barycentric corners `sub` (of `big`).
fn rule(x: &P, big: &[P; 3], n: &P, sub: &[[f64; 3]; 3]) -> [f64; 6] {
    let a_sub = area(&[lerp3(big, sub[0]), lerp3(big, sub[1]), lerp3(big, sub[2])]);
    let mut s = [0.0; 6];
    for (p, q) in [(0, 1), (1, 2), (2, 0)] {
        let m = core::array::from_fn(|d| 0.5 * (sub[p][d] + sub[q][d]));
        let f = integrand(x, big, n, m);
        for k in 0..6 {
            s[k] += f[k] * a_sub / 3.0;
        }
    }
    s
}

fn children(s: &[[f64; 3]; 3]) -> [[[f64; 3]; 3]; 4] {
    let m = |p: usize, q: usize| -> [f64; 3] { core::array::from_fn(|d| 0.5 * (s[p][d] + s[q][d])) };
    let (m01, m12, m20) = (m(0, 1), m(1, 2), m(2, 0));
    [[s[0], m01, m20], [m01, s[1], m12], [m20, m12, s[2]], [m01, m12, m20]]
}

/// Adaptive reference: the six integrals to about 1e-13 absolute.
fn reference(x: &P, big: &[P; 3]) -> PanelInfluence {
    let n = normal(big);
    let root = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut total = [0.0; 6];
    let mut stack = vec![(root, rule(x, big, &n, &root), 0u32)];
    while let Some((s, coarse, depth)) = stack.pop() {
        let kids = children(&s);
        let vals: Vec<[f64; 6]> = kids.iter().map(|k| rule(x, big, &n, k)).collect();
        let mut fine = [0.0; 6];
        for v in &vals {
            for k in 0..6 {
                fine[k] += v[k];
            }
        }
        let err = (0..6).map(|k| (fine[k] - coarse[k]).abs()).fold(0.0, f64::max);
        if err < 1e-14 || depth > 40 {
            for k in 0..6 {
                // one Richardson step for the O(h⁴)-per-triangle rule error of smooth parts
                total[k] += fine[k] + (fine[k] - coarse[k]) / 15.0;
            }
        } else {
            for (k, v) in kids.into_iter().zip(vals) {
                stack.push((k, v, depth + 1));
            }
        }
    }
    PanelInfluence {
        slp: [total[0], total[1], total[2]],
        dlp: [total[3], total[4], total[5]],
    }
}

/// A scalene, tilted panel of longest edge ≈ 1.3.
const PANEL: [P; 3] = [[0.1, -0.2, 0.3], [1.2, 0.1, 0.1], [0.3, 0.9, 0.6]];

fn offset(base: P, along_normal: f64) -> P {
    let n = normal(&PANEL);
    core::array::from_fn(|d| base[d] + along_normal * n[d])
}

fn max_rel(a: &PanelInfluence, b: &PanelInfluence) -> f64 {
    let scale = b.slp.iter().chain(b.dlp.iter()).fold(0.0f64, |m, v| m.max(v.abs()));
    a.slp
        .iter()
        .zip(b.slp.iter())
        .chain(a.dlp.iter().zip(b.dlp.iter()))
        .map(|(x, y)| (x - y).abs() / scale)
        .fold(0.0, f64::max)
}

#[test]
fn exact_integrals_match_the_adaptive_reference_near_and_on_the_panel() {
    let h = 1.3;
    let c = lerp3(&PANEL, [1.0 / 3.0; 3]);
    let mid01 = lerp3(&PANEL, [0.5, 0.5, 0.0]);
    let near_v2 = lerp3(&PANEL, [0.02, 0.03, 0.95]);
    // a point in the plane, just outside edge 1–2
    let out12 = lerp3(&PANEL, [-0.01, 0.5, 0.51]);
    let cases: Vec<(&str, P)> = vec![
        ("centroid, 1 % of h above", offset(c, 0.01 * h)),
        ("centroid, 1 % of h below", offset(c, -0.01 * h)),
        ("edge midpoint, 1 % above", offset(mid01, 0.01 * h)),
        ("near vertex 2, 1 % above", offset(near_v2, 0.01 * h)),
        ("vertex 0, 1 % above", offset(PANEL[0], 0.01 * h)),
        ("in plane, outside edge 1-2", out12),
        ("outside edge 1-2, 1 % above", offset(out12, 0.01 * h)),
        ("centroid, 0.3 h above", offset(c, 0.3 * h)),
        ("beside, 1.5 h", offset([2.0, 1.0, -0.2], 0.2)),
        ("far, 8 h", [8.0, -6.0, 5.0]),
    ];
    for (name, x) in cases {
        let got = influence_exact(&x, &PANEL, false);
        let want = reference(&x, &PANEL);
        let e = max_rel(&got, &want);
        println!("{name:32} max rel err {e:.2e}  slp {:?}", got.slp);
        assert!(e < 1e-9, "{name}: {e:e}\n got {got:?}\nwant {want:?}");
    }
}

/// Oracle for the self panel: polar coordinates about the vertex `i`. Along the ray to the point
/// `e(t) = a_{i+1} + t (a_{i+2} − a_{i+1})` of the opposite edge, dA/R = dr dθ and N_j is linear
/// in r, so ∫ N_j/R dA = ∫ |e − a_i| (N_j(a_i) + N_j(e))/2 dθ, a smooth integral in t
/// (dθ = |d × d'|/|d|² dt, d = e − a_i), done here by the composite midpoint rule.
fn self_reference(i: usize) -> [f64; 3] {
    let a = &PANEL;
    let (p, q) = ((i + 1) % 3, (i + 2) % 3);
    let n = 200_000;
    let mut s = [0.0; 3];
    for k in 0..n {
        let t = (k as f64 + 0.5) / n as f64;
        let d: P = core::array::from_fn(|m| a[p][m] + t * (a[q][m] - a[p][m]) - a[i][m]);
        let dp: P = core::array::from_fn(|m| a[q][m] - a[p][m]);
        let c = [
            d[1] * dp[2] - d[2] * dp[1],
            d[2] * dp[0] - d[0] * dp[2],
            d[0] * dp[1] - d[1] * dp[0],
        ];
        let dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        let dth = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt() / dd / n as f64;
        let r = dd.sqrt();
        // N at the vertex and at the edge point e: N_i = 1 → 0, N_p = 0 → 1 − t, N_q = 0 → t
        let mut nsum = [0.0; 3];
        nsum[i] = 1.0;
        nsum[p] = 1.0 - t;
        nsum[q] = t;
        for j in 0..3 {
            s[j] += r * 0.5 * nsum[j] * dth / (4.0 * std::f64::consts::PI);
        }
    }
    s
}

#[test]
fn self_panel_single_layer_is_exact_at_each_vertex() {
    for j in 0..3 {
        let x = PANEL[j];
        let got = influence_exact(&x, &PANEL, true);
        let want = self_reference(j);
        assert_eq!(got.dlp, [0.0; 3]);
        let e = (0..3)
            .map(|m| (got.slp[m] - want[m]).abs() / want[m])
            .fold(0.0, f64::max);
        println!("vertex {j}: slp {:?} rel err {e:.2e}", got.slp);
        assert!(e < 1e-9, "vertex {j}: {e:e}");
        // the auto-switching entry point takes the same path for the self panel
        assert_eq!(influence(&x, &PANEL, true, &Bem3dRules::DEFAULT), got);
        // and the single layer is continuous as the point comes down onto the vertex (the double
        // layer jumps there by the vertex angle over 4π)
        let above = influence_exact(&offset(x, 1e-9), &PANEL, false);
        let e_cont = (0..3)
            .map(|m| (above.slp[m] - got.slp[m]).abs() / got.slp[m])
            .fold(0.0, f64::max);
        assert!(e_cont < 1e-7, "{e_cont:e}");
    }
}

#[test]
fn default_rules_stay_within_their_documented_error() {
    // over a shell of points from 1 to 30 panel sizes: the documented bound of Bem3dRules::DEFAULT is
    // 5e-4 of a coefficient's size (the 3-point rule just beyond 6 panel sizes); its effect on a
    // solution is checked in bem3d_sphere (dudn with DEFAULT vs EXACT)
    let h = 1.3;
    let c = lerp3(&PANEL, [1.0 / 3.0; 3]);
    let mut worst: f64 = 0.0;
    for k in 0..400 {
        let t = k as f64 * 0.618_033_988_749_895;
        let dir = [t.cos() * (1.7 * t).sin(), t.sin() * (1.7 * t).sin(), (1.7 * t).cos()];
        let d = h * (1.0 + 29.0 * ((k * 37) % 400) as f64 / 400.0);
        let x: P = core::array::from_fn(|m| c[m] + d * dir[m]);
        let ex = influence_exact(&x, &PANEL, false);
        let q = influence(&x, &PANEL, false, &Bem3dRules::DEFAULT);
        let s_scale = ex.slp.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let d_scale = ex.slp.iter().fold(0.0f64, |m, v| m.max(v.abs())) / d; // |D| ≲ |S|/d
        for j in 0..3 {
            worst = worst.max((q.slp[j] - ex.slp[j]).abs() / s_scale);
            worst = worst.max((q.dlp[j] - ex.dlp[j]).abs() / d_scale);
        }
    }
    println!("worst relative quadrature error, 1–30 panel sizes: {worst:.2e}");
    assert!(worst < 5e-4, "{worst:e}");
}
