//! The flow of a 3-D bubble state at host points (`undex::bem3d::field`): the panel gradients
//! against finite differences of the exact panel integrals, the field of a spherical bubble against
//! the exact potential flow and the Rayleigh–Plesset pressure field, the wall image against an exact
//! source + image flow, ∇φ against finite differences of the field's own φ in space, ∂φ/∂t against
//! a difference in time of two stepped states. Numbers are printed (`--nocapture`).

// Index loops mirror the formulas.
#![allow(clippy::needless_range_loop)]

use undex::bem::BemScaling;
use undex::bem3d::bubble::{start, step, workspace_len};
use undex::bem3d::field::{
    field_at_si, field_workspace_len, flow_workspace_len, influence_gradient, influence_gradient_exact, Field3dSample,
    Flow3d, FAR_RATIO,
};
use undex::bem3d::{
    influence_exact, oriented_icosphere, sphere_counts, sphere_mesh, Bubble3dParams, Bubble3dState, PanelGeom,
    SphereBase,
};

const PI: f64 = std::f64::consts::PI;

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|a| a * a).sum::<f64>().sqrt()
}

fn unit(v: [f64; 3]) -> [f64; 3] {
    let l = norm(&v);
    v.map(|a| a / l)
}

/// Central differences of the exact panel integrals (`tests/bem3d_panel.rs` checks those against
/// an adaptive quadrature) against the closed-form gradients, at points near (1 % of the panel
/// size), on the panel's plane outside it, and far; the 7-point path against the closed forms.
#[test]
fn panel_gradients_match_finite_differences() {
    let a = [[0.1, -0.2, 0.05], [1.1, 0.1, -0.1], [0.3, 0.9, 0.2]];
    let g = PanelGeom::new(&a);
    let h = g.h2.sqrt();
    let (n, c) = (g.n, g.c);
    let mid01: [f64; 3] = std::array::from_fn(|d| 0.5 * (a[0][d] + a[1][d]));
    let e01 = unit(std::array::from_fn(|d| a[1][d] - a[0][d]));
    let out01 = unit(std::array::from_fn(|d| mid01[d] - c[d]));
    let pts: Vec<([f64; 3], f64, &str)> = vec![
        (
            std::array::from_fn(|d| c[d] + 0.01 * h * n[d]),
            0.01 * h,
            "1 % above the centroid",
        ),
        (
            std::array::from_fn(|d| c[d] - 0.01 * h * n[d]),
            0.01 * h,
            "1 % below the centroid",
        ),
        (
            std::array::from_fn(|d| mid01[d] + 0.01 * h * n[d]),
            0.01 * h,
            "1 % above an edge midpoint",
        ),
        (
            std::array::from_fn(|d| a[2][d] + 0.01 * h * (n[d] + 0.3 * e01[d])),
            0.01 * h,
            "near a vertex",
        ),
        (
            std::array::from_fn(|d| mid01[d] + 0.2 * h * out01[d]),
            0.05 * h,
            "in the plane beyond an edge",
        ),
        (
            std::array::from_fn(|d| a[0][d] - 0.5 * h * e01[d]),
            0.05 * h,
            "in the plane on an edge's line",
        ),
        (
            std::array::from_fn(|d| c[d] + 0.7 * h * n[d] + 0.4 * h * e01[d]),
            0.1 * h,
            "0.7 above",
        ),
        (
            std::array::from_fn(|d| c[d] + 12.0 * h * unit([0.3, -1.0, 0.5])[d]),
            h,
            "12 sizes away",
        ),
    ];
    let mut worst: f64 = 0.0;
    for (x, scale, what) in &pts {
        let (f, gr) = influence_gradient_exact(x, &a);
        let e = influence_exact(x, &a, false);
        for j in 0..3 {
            assert!(
                (f.slp[j] - e.slp[j]).abs() <= 1e-13 * e.slp[j].abs().max(1e-3),
                "{what}: slp value"
            );
            assert!((f.dlp[j] - e.dlp[j]).abs() <= 1e-13, "{what}: dlp value");
        }
        let dh = 1e-4 * scale;
        let mut fd = [[[0.0; 3]; 3]; 2];
        for d in 0..3 {
            let (mut xp, mut xm) = (*x, *x);
            xp[d] += dh;
            xm[d] -= dh;
            let (fp, fm) = (influence_exact(&xp, &a, false), influence_exact(&xm, &a, false));
            for j in 0..3 {
                fd[0][j][d] = (fp.slp[j] - fm.slp[j]) / (2.0 * dh);
                fd[1][j][d] = (fp.dlp[j] - fm.dlp[j]) / (2.0 * dh);
            }
        }
        let (mut es, mut ed, mut ms, mut md) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for j in 0..3 {
            for d in 0..3 {
                es = es.max((gr.slp[j][d] - fd[0][j][d]).abs());
                ed = ed.max((gr.dlp[j][d] - fd[1][j][d]).abs());
                ms = ms.max(fd[0][j][d].abs());
                md = md.max(fd[1][j][d].abs());
            }
        }
        println!(
            "{what:32}: |∇S − FD|/|∇S| = {:.2e}, |∇D − FD|/|∇D| = {:.2e}",
            es / ms,
            ed / md
        );
        worst = worst.max(es / ms).max(ed / md);
        assert!(
            es <= 1e-6 * ms && ed <= 1e-6 * md,
            "{what}: slp {es:e} of {ms:e}, dlp {ed:e} of {md:e}"
        );
    }
    // the 7-point path beyond FAR_RATIO against the closed forms
    for ratio in [FAR_RATIO * 1.01, 100.0] {
        let x: [f64; 3] = std::array::from_fn(|d| c[d] + ratio * h * unit([0.5, 0.2, 0.8])[d]);
        let (fq, gq) = influence_gradient(&x, &g);
        let (fe, ge) = influence_gradient_exact(&x, &a);
        let m = ge.slp.iter().flatten().fold(0.0f64, |s, v| s.max(v.abs()));
        let md = ge.dlp.iter().flatten().fold(0.0f64, |s, v| s.max(v.abs()));
        let es = (0..9)
            .map(|k| (gq.slp[k / 3][k % 3] - ge.slp[k / 3][k % 3]).abs())
            .fold(0.0, f64::max);
        let ed = (0..9)
            .map(|k| (gq.dlp[k / 3][k % 3] - ge.dlp[k / 3][k % 3]).abs())
            .fold(0.0, f64::max);
        let ev = (0..3).map(|j| (fq.slp[j] / fe.slp[j] - 1.0).abs()).fold(0.0, f64::max);
        println!(
            "7-point rule at {ratio:.1} sizes: ∇S {:.2e}, ∇D {:.2e}, S {:.2e}",
            es / m,
            ed / md,
            ev
        );
        assert!(es < 1e-8 * m && ed < 1e-8 * md && ev < 1e-9);
    }
    println!("worst near/far closed-form gradient error against finite differences: {worst:.2e}");
}

/// A bubble of radius `r` at the origin with φ = `phi0` on a `k`-division icosphere, started by
/// the stepper (the polyhedron holds exactly 4/3 π r³).
fn sphere_state(
    p: &Bubble3dParams,
    k: usize,
    r: f64,
    phi0: f64,
) -> (Vec<u32>, Vec<f64>, Vec<f64>, Bubble3dState, Vec<f64>) {
    let (nn, nt) = sphere_counts(SphereBase::Icosahedron, k).unwrap();
    let (mut x, mut tri) = (vec![0.0; 3 * nn], vec![0u32; 3 * nt]);
    sphere_mesh(SphereBase::Icosahedron, k, r, [0.0; 3], &mut x, &mut tri).unwrap();
    let mut phi = vec![0.0; nn];
    let mut ws = vec![0.0; workspace_len(nn)];
    let mut st = Bubble3dState::default();
    start(p, &tri, r, [0.0; 3], phi0, &mut st, &mut x, &mut phi, &mut ws).unwrap();
    (tri, x, phi, st, ws)
}

/// The flow around a spherical bubble of radius R = 0.5, surface potential φ0 = −0.1 (so
/// Ṙ = −φ0/R = 0.2) and gas pressure ε = 2 (R̈ from the Rayleigh–Plesset equation
/// R R̈ + 3/2 Ṙ² = p_g − 1): φ = φ0 R/r, u = Ṙ R²/r² r̂, and the Rayleigh–Plesset pressure field
/// p(r) = 1 + (R²R̈ + 2RṘ²)/r − R⁴Ṙ²/(2r⁴) (nondimensional, p∞ = 1), at points 1.5 to 6 radii
/// from the centre in directions along no mesh axis, on three icospheres: relative errors fall at
/// the flat-triangle order 2.
#[test]
fn spherical_bubble_field_against_rayleigh_plesset() {
    let (r, phi0, eps) = (0.5f64, -0.1, 2.0);
    let p = Bubble3dParams::benchmark(eps, 1.4, 4.0 / 3.0 * PI * r * r * r);
    let rd = -phi0 / r;
    let rdd = (eps - 1.0 - 1.5 * rd * rd) / r;
    let dirs = [
        unit([0.3, -0.5, 0.81]),
        unit([-0.9, 0.2, -0.33]),
        unit([0.1, 0.7, -0.6]),
    ];
    let radii = [0.75, 1.2, 3.0];
    let mut errs = Vec::new();
    for k in [3usize, 4, 6] {
        let (tri, x, phi, _st, _) = sphere_state(&p, k, r, phi0);
        let mut ws = vec![0.0; flow_workspace_len(phi.len())];
        let flow = Flow3d::new(&p, &tri, &x, &phi, &mut ws).unwrap();
        assert!((flow.gas_pressure() - eps).abs() < 1e-12);
        let mut e = [0.0f64; 4]; // φ, u, φ_t, p − p∞
        for d in &dirs {
            for &rr in &radii {
                let y = d.map(|c| c * rr);
                let s = flow.at(&y).unwrap();
                let ph = phi0 * r / rr;
                let u = rd * r * r / (rr * rr);
                let pt = -(r * r * rdd + 2.0 * r * rd * rd) / rr;
                let pr = 1.0 + (r * r * rdd + 2.0 * r * rd * rd) / rr - r.powi(4) * rd * rd / (2.0 * rr.powi(4));
                let du: Vec<f64> = (0..3).map(|q| s.velocity[q] - u * d[q]).collect();
                e[0] = e[0].max((s.phi / ph - 1.0).abs());
                e[1] = e[1].max(norm(&du) / u);
                e[2] = e[2].max((s.phi_t / pt - 1.0).abs());
                e[3] = e[3].max(((s.pressure - 1.0) / (pr - 1.0) - 1.0).abs());
            }
        }
        println!(
            "sphere, {:4} triangles: max rel. error φ {:.3e}, u {:.3e}, φ_t {:.3e}, p − p∞ {:.3e}",
            tri.len() / 3,
            e[0],
            e[1],
            e[2],
            e[3]
        );
        errs.push((k, e));
    }
    for w in errs.windows(2) {
        let ((k0, a), (k1, b)) = (w[0], w[1]);
        let order: Vec<f64> = (0..4)
            .map(|q| (a[q] / b[q]).ln() / (k1 as f64 / k0 as f64).ln())
            .collect();
        println!(
            "orders k = {k0} → {k1}: φ {:.2}, u {:.2}, φ_t {:.2}, p {:.2}",
            order[0], order[1], order[2], order[3]
        );
        assert!(order.iter().all(|&o| o > 1.7), "orders {order:?}");
    }
    let fine = errs.last().unwrap().1;
    assert!(fine.iter().all(|&v| v < 1.5e-2), "720 triangles: {fine:?}");
    // the SI wrapper: a unit scaling returns the nondimensional values, a real one scales them
    let (tri, x, phi, _, _) = sphere_state(&p, 3, r, phi0);
    let pts = [[0.0, 0.9, 0.3], [1.1, -0.4, 0.2]];
    let mut out = [Field3dSample::default(); 2];
    let mut ws = vec![0.0; field_workspace_len(phi.len(), 2)];
    let unit_sc = BemScaling::from_si(1.0, 1.0, 0.0, 1.0).unwrap();
    field_at_si(&p, &unit_sc, &tri, &x, &phi, &pts, &mut out, &mut ws).unwrap();
    let sc = BemScaling::from_si(998.0, 2.0e5, 2.3e3, 0.3).unwrap();
    let pts_m = pts.map(|v| v.map(|c| c * 0.3));
    let mut out_si = [Field3dSample::default(); 2];
    field_at_si(&p, &sc, &tri, &x, &phi, &pts_m, &mut out_si, &mut ws).unwrap();
    for (a, b) in out.iter().zip(&out_si) {
        assert!((b.pressure - (2.3e3 + (2.0e5 - 2.3e3) * a.pressure)).abs() < 1e-9 * b.pressure);
        assert!((b.velocity[1] - a.velocity[1] * sc.velocity).abs() < 1e-12 * sc.velocity);
        assert!((b.phi - a.phi * 0.3 * sc.velocity).abs() < 1e-12 * sc.velocity);
    }
    // inside the bubble: refused, nothing written
    let before = out;
    let bad = [[0.0, 0.9, 0.3], [0.1, 0.0, 0.0]];
    assert!(field_at_si(&p, &unit_sc, &tri, &x, &phi, &bad, &mut out, &mut ws).is_err());
    assert_eq!(before, out);
}

/// A source inside the unit sphere plus its image in an inclined wall is the exact exterior flow
/// with the wall: the field's φ and ∇φ at points of the water (and on the wall, where the normal
/// velocity vanishes) against it, on two meshes (order ≈ 2).
#[test]
fn wall_image_field_matches_source_and_image() {
    let nw = unit([0.3, -0.4, 0.866]);
    let x0 = [0.2, -0.1, 0.15];
    let pts = [[1.3, 0.2, -0.1], [-0.5, 0.9, 0.6], [0.1, -0.2, 1.25], [0.9, 1.1, -0.7]];
    let mut errs = Vec::new();
    for k in [4usize, 8] {
        let (nn, nt) = sphere_counts(SphereBase::Icosahedron, k).unwrap();
        let (mut x, mut tri) = (vec![0.0; 3 * nn], vec![0u32; 3 * nt]);
        sphere_mesh(SphereBase::Icosahedron, k, 1.0, [0.0; 3], &mut x, &mut tri).unwrap();
        let mut p = Bubble3dParams::benchmark(0.0, 1.4, 1.0);
        p.has_wall = 1;
        p.wall_normal = nw;
        p.wall_point = nw.map(|a| -1.4 * a);
        let d0: f64 = (0..3).map(|q| (x0[q] - p.wall_point[q]) * nw[q]).sum();
        let xi: [f64; 3] = std::array::from_fn(|q| x0[q] - 2.0 * d0 * nw[q]);
        let exact = |y: &[f64; 3]| -> (f64, [f64; 3]) {
            let (mut u, mut g) = (0.0, [0.0; 3]);
            for s in [x0, xi] {
                let r = norm(&std::array::from_fn::<f64, 3, _>(|q| y[q] - s[q]));
                u += 1.0 / r;
                for q in 0..3 {
                    g[q] -= (y[q] - s[q]) / r.powi(3);
                }
            }
            (u, g)
        };
        let phi: Vec<f64> = x.chunks(3).map(|y| exact(&[y[0], y[1], y[2]]).0).collect();
        let mut ws = vec![0.0; flow_workspace_len(nn)];
        let flow = Flow3d::new(&p, &tri, &x, &phi, &mut ws).unwrap();
        // points of the water, and three points on the wall plane
        let mut all: Vec<[f64; 3]> = pts.to_vec();
        for t in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.3, 0.3, 0.3]] {
            let tt: f64 = (0..3).map(|q| t[q] * nw[q]).sum();
            all.push(std::array::from_fn(|q| p.wall_point[q] + 0.8 * (t[q] - tt * nw[q])));
        }
        let (mut ep, mut eu, mut un_wall) = (0.0f64, 0.0f64, 0.0f64);
        for (i, y) in all.iter().enumerate() {
            let s = flow.at(y).unwrap();
            let (u, g) = exact(y);
            ep = ep.max((s.phi / u - 1.0).abs());
            let du: Vec<f64> = (0..3).map(|q| s.velocity[q] - g[q]).collect();
            eu = eu.max(norm(&du) / norm(&g));
            if i >= pts.len() {
                let un: f64 = (0..3).map(|q| s.velocity[q] * nw[q]).sum();
                un_wall = un_wall.max(un.abs() / norm(&s.velocity));
            }
        }
        // behind the wall: refused
        let behind: [f64; 3] = std::array::from_fn(|q| p.wall_point[q] - 0.1 * nw[q]);
        assert!(flow.at(&behind).is_err());
        println!(
            "wall image, {nt:4} triangles: max rel. error φ {ep:.3e}, ∇φ {eu:.3e}; |u·n|/|u| on the wall {un_wall:.1e}"
        );
        assert!(un_wall < 1e-12);
        errs.push((ep, eu));
    }
    let (a, b) = (errs[0], errs[1]);
    let (op, ou) = ((a.0 / b.0).log2(), (a.1 / b.1).log2());
    println!("wall image orders 320 → 1280 triangles: φ {op:.2}, ∇φ {ou:.2}");
    assert!(op > 1.7 && ou > 1.7 && b.0 < 5e-3 && b.1 < 1e-2, "{errs:?}");
}

/// A bubble near an inclined wall with gravity at an angle to it, early in its growth (t ≈ 0.03,
/// where φ_t at the points is large and changes by ≈ 3 % per step):
/// the field's ∇φ against central differences of its own φ (the representation formula is
/// harmonic and smooth in the water, so they agree to the difference's error), and ∂φ/∂t against
/// the change of φ at fixed points over one step, (φ(t₁) − φ(t₀))/Δt = ½(φ_t(t₀) + φ_t(t₁)) + O(Δt²),
/// on two meshes.
#[test]
fn field_derivatives_match_differences_in_space_and_time() {
    let nw = unit([0.0, -0.5, 1.0]);
    let up = [0.0, 0.0, 1.0];
    let r0 = 0.1651;
    let mut p = Bubble3dParams::near_wall(100.0, 1.4, r0, 1.5, 0.25, nw, up);
    p.smooth_every = 0;
    p.dphi = 0.02;
    let pts = [[1.1, 0.3, 0.2], [-0.35, 0.8, 0.9], [0.3, -1.2, 0.5]];
    let mut mismatch = Vec::new();
    for k in [3usize, 4] {
        let (nn, nt) = sphere_counts(SphereBase::Icosahedron, k).unwrap();
        let (mut x, mut tri) = (vec![0.0; 3 * nn], vec![0u32; 3 * nt]);
        oriented_icosphere(k, r0, [0.0; 3], nw.map(|c| -c), up, &mut x, &mut tri).unwrap();
        let mut phi = vec![0.0; nn];
        let mut ws = vec![0.0; workspace_len(nn)];
        let mut st = Bubble3dState::default();
        start(&p, &tri, r0, [0.0; 3], 0.0, &mut st, &mut x, &mut phi, &mut ws).unwrap();
        while st.t < 0.03 {
            step(&p, &mut st, &tri, &mut x, &mut phi, &mut ws).unwrap();
        }
        let mut fws = vec![0.0; flow_workspace_len(nn)];
        let s0: Vec<Field3dSample> = {
            let flow = Flow3d::new(&p, &tri, &x, &phi, &mut fws).unwrap();
            // space: central differences of φ
            let mut worst: f64 = 0.0;
            for y in &pts {
                let s = flow.at(y).unwrap();
                let h = 1e-4;
                let fd: Vec<f64> = (0..3)
                    .map(|d| {
                        let (mut a, mut b) = (*y, *y);
                        a[d] += h;
                        b[d] -= h;
                        (flow.at(&a).unwrap().phi - flow.at(&b).unwrap().phi) / (2.0 * h)
                    })
                    .collect();
                let du: Vec<f64> = (0..3).map(|d| s.velocity[d] - fd[d]).collect();
                worst = worst.max(norm(&du) / norm(&s.velocity));
            }
            println!(
                "{nt} triangles, t = {:.4}, R_eq = {:.3}: |∇φ − FD(φ)|/|∇φ| = {worst:.2e}",
                st.t, st.diag.r_eq
            );
            assert!(worst < 1e-6);
            pts.iter().map(|y| flow.at(y).unwrap()).collect()
        };
        let t0 = st.t;
        step(&p, &mut st, &tri, &mut x, &mut phi, &mut ws).unwrap();
        let dt = st.t - t0;
        let flow = Flow3d::new(&p, &tri, &x, &phi, &mut fws).unwrap();
        let mut worst: f64 = 0.0;
        for (y, a) in pts.iter().zip(&s0) {
            let b = flow.at(y).unwrap();
            let fd = (b.phi - a.phi) / dt;
            let mean = 0.5 * (a.phi_t + b.phi_t);
            worst = worst.max((fd / mean - 1.0).abs());
        }
        println!("{nt} triangles, Δt = {dt:.2e}: |Δφ/Δt − mean φ_t|/|φ_t| = {worst:.3e}");
        mismatch.push(worst);
    }
    // a discretisation error of the moving mesh (Δt² is 10⁻⁶ here): it falls at O(h²)
    let order = (mismatch[0] / mismatch[1]).ln() / (4.0f64 / 3.0).ln();
    println!("time-difference mismatch order 180 → 320 triangles: {order:.2}");
    assert!(order > 1.5 && mismatch[1] < 1.5e-2, "{mismatch:?}");
}

/// The C harness's set-up (ffi-tests/test_bem3d_field.c): a spherical bubble (R = 0.5, φ0 = −0.1,
/// ε = 2, 320 triangles) in SI (ρ = 1000 kg/m³, p∞ = 1.5 bar, p_v = 2340 Pa, R_max = 0.3 m): the
/// pressure at two host points against the Rayleigh–Plesset field, printed for the C harness's
/// comparison with this Rust value.
#[test]
fn c_harness_reference_field() {
    let (r, phi0, eps) = (0.5f64, -0.1, 2.0);
    let p = Bubble3dParams::benchmark(eps, 1.4, 4.0 / 3.0 * PI * r * r * r);
    let (tri, x, phi, _, _) = sphere_state(&p, 4, r, phi0);
    let sc = BemScaling::from_si(1000.0, 1.5e5, 2340.0, 0.3).unwrap();
    let pts = [[0.6 * 0.3, -0.3 * 0.3, 0.5 * 0.3], [-0.3, 0.4 * 0.3, 0.2 * 0.3]];
    let mut out = [Field3dSample::default(); 2];
    let mut ws = vec![0.0; field_workspace_len(phi.len(), 2)];
    field_at_si(&p, &sc, &tri, &x, &phi, &pts, &mut out, &mut ws).unwrap();
    let (rs, rds) = (r * sc.length, -phi0 / r * sc.velocity);
    let rdds = (eps - 1.0 - 1.5 * (phi0 / r).powi(2)) / r * sc.velocity * sc.velocity / sc.length;
    for (y, s) in pts.iter().zip(&out) {
        let d = norm(y);
        let rp = sc.p_inf + sc.density * (rs * rs * rdds + 2.0 * rs * rds * rds) / d
            - sc.density * rs.powi(4) * rds * rds / (2.0 * d.powi(4));
        println!(
            "C harness reference: pressure at {y:?} m = {:.17e} Pa (Rayleigh–Plesset {rp:.6e}, p − p∞ {:+.3} %)",
            s.pressure,
            100.0 * ((s.pressure - sc.p_inf) / (rp - sc.p_inf) - 1.0)
        );
        assert!(((s.pressure - sc.p_inf) / (rp - sc.p_inf) - 1.0).abs() < 1e-2);
    }
}

/// The views of `field::surface_blocks` (the C ABI's finiteness check before its getters copy)
/// equal what `normal_derivative` and `node_rates` copy, after a start and after steps.
#[test]
fn surface_blocks_are_what_the_getters_copy() {
    use undex::bem3d::bubble::{node_rates, normal_derivative};
    use undex::bem3d::field::surface_blocks;
    let r0 = 0.1651;
    let mut p = Bubble3dParams::near_wall(100.0, 1.4, r0, 1.5, 0.3, unit([0.2, 0.1, 1.0]), [0.0, 0.0, 1.0]);
    p.dphi = 0.05;
    let (nn, nt) = sphere_counts(SphereBase::Icosahedron, 2).unwrap();
    let (mut x, mut tri) = (vec![0.0; 3 * nn], vec![0u32; 3 * nt]);
    sphere_mesh(SphereBase::Icosahedron, 2, r0, [0.0; 3], &mut x, &mut tri).unwrap();
    let mut phi = vec![0.0; nn];
    let mut ws = vec![0.0; workspace_len(nn)];
    let mut st = Bubble3dState::default();
    start(&p, &tri, r0, [0.0; 3], 0.0, &mut st, &mut x, &mut phi, &mut ws).unwrap();
    for it in 0..7 {
        let (mut q, mut vel, mut dp) = (vec![0.0; nn], vec![0.0; 3 * nn], vec![0.0; nn]);
        normal_derivative(&st, &ws, &mut q).unwrap();
        node_rates(&st, &ws, &mut vel, &mut dp).unwrap();
        let (bq, br) = surface_blocks(&st, &ws).unwrap();
        assert_eq!(bq, &q[..], "step {it}");
        assert_eq!(&br[..3 * nn], &vel[..], "step {it}");
        assert_eq!(&br[3 * nn..], &dp[..], "step {it}");
        assert!(it == 0 || q.iter().any(|&v| v != q[0]), "a non-uniform state");
        step(&p, &mut st, &tri, &mut x, &mut phi, &mut ws).unwrap();
    }
    st.velocity_valid = 0;
    assert!(surface_blocks(&st, &ws).is_err());
}

/// The wall load, the quantity an FSI host asks for: a bubble growing near a wall below it with
/// gravity along the wall normal (an axisymmetric problem), R = 0.5, φ0 = −0.1, ε = 2, γ = 1.5,
/// δ = 0.3: the pressure on the wall (and at two points of the water) from the 3-D field against
/// the axisymmetric BEM's field of the same state (`bem::field_pressure`, 81 nodes, its own second
/// boundary problem and image), its dynamic part −ρ(φ_t + ½|u|²), on three icospheres (order ≈ 2).
#[test]
fn wall_pressure_against_the_axisymmetric_field() {
    use undex::bem::{field_pressure, field_pressure_workspace_len, init_sphere, BemFieldSample, BemParams};
    let (r0, phi0, eps, gamma, delta) = (0.5f64, -0.1, 2.0, 1.5, 0.3);
    let sc = BemScaling::from_si(1.0, 1.0, 0.0, 1.0).unwrap(); // nondimensional
                                                               // (r, z): the wall below the centre and off it, and two points of the water
    let rz = [[0.0, -gamma], [0.6, -gamma], [1.5, -gamma], [0.9, 0.4], [0.0, 1.2]];
    let pa = BemParams::near_wall(eps, 1.4, r0, gamma, delta);
    let na = 81;
    let (mut r, mut z, mut ph) = (vec![0.0; na], vec![0.0; na], vec![0.0; na]);
    init_sphere(r0, 0.0, phi0, &mut r, &mut z, &mut ph).unwrap();
    let mut axi = [BemFieldSample::default(); 5];
    let mut wsa = vec![0.0; field_pressure_workspace_len(na, rz.len())];
    field_pressure(&pa, &sc, &r, &z, &ph, &rz, &mut axi, &mut wsa).unwrap();
    let p3 = Bubble3dParams::near_wall(eps, 1.4, r0, gamma, delta, [0.0, 0.0, 1.0], [0.0, 0.0, 1.0]);
    let az = 0.7f64; // the meridian plane's azimuth (along no mesh axis)
    let pts: Vec<[f64; 3]> = rz.iter().map(|q| [q[0] * az.cos(), q[0] * az.sin(), q[1]]).collect();
    let mut errs = Vec::new();
    for k in [3usize, 4, 6] {
        let (tri, x, phi, _, _) = sphere_state(&p3, k, r0, phi0);
        let mut out = vec![Field3dSample::default(); pts.len()];
        let mut ws = vec![0.0; field_workspace_len(phi.len(), pts.len())];
        field_at_si(&p3, &sc, &tri, &x, &phi, &pts, &mut out, &mut ws).unwrap();
        let mut e: f64 = 0.0;
        for (i, (s, a)) in out.iter().zip(&axi).enumerate() {
            // the dynamic part, without the hydrostatic −δ² z both add alike
            let hyd = -delta * delta * rz[i][1];
            let ds = s.pressure - 1.0 - hyd;
            let da = a.pressure - 1.0 - hyd;
            e = e.max((ds / da - 1.0).abs());
            if k == 6 {
                println!(
                    "  (r, z) = ({:.1}, {:.1}): p − p∞ − ρg(z_ref − z), 3-D {ds:.6}, axisymmetric {da:.6}; u_z {:.5} / {:.5}",
                    rz[i][0], rz[i][1], s.velocity[2], a.u_z
                );
            }
        }
        println!(
            "wall load, {:4} triangles: max rel. error of the dynamic p − p∞ {e:.3e}",
            tri.len() / 3
        );
        errs.push(e);
    }
    let o1 = (errs[0] / errs[1]).ln() / (4.0f64 / 3.0).ln();
    let o2 = (errs[1] / errs[2]).ln() / (6.0f64 / 4.0).ln();
    println!("orders: {o1:.2}, {o2:.2}");
    assert!(o1 > 1.5 && o2 > 1.5 && errs[2] < 1e-2, "{errs:?}");
}
