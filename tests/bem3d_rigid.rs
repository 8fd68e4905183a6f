//! Rigid structures as Neumann panels beside the 3-D bubble (src/bem3d/rigid.rs).
//!
//! Static oracle: a point source near a rigid sphere, Weiss's sphere theorem (Weiss 1944, "On
//! hydrodynamical images: arbitrary irrotational flow disturbed by a sphere", Proc. Camb. Phil. Soc.
//! 40): for `φ₀ = m/|x − x₀|`, `|x₀| = f` outside the sphere of radius `a` about the origin, the
//! sphere's image is a source `m a/f` at the inverse point `b e` (`b = a²/f`, `e = x₀/f`) plus a
//! uniform line sink of strength `−m/a` per unit length from the centre to `b e`; its closed form
//! is checked here by `∂φ/∂n = 0` on the sphere (analytic gradient and central differences).
//! Dynamic oracle: a bubble beside a large panelled box against the same bubble with the plane wall
//! by images (the validated path).
use undex::bem3d::bubble::{
    refresh_rigid, rigid_potential, start, start_rigid, step, step_rigid, workspace_len, workspace_len_rigid,
};
use undex::bem3d::rigid::{cache_len, mixed_solve, mixed_workspace_len, neumann_solve, prepare};
use undex::bem3d::*;

type V3 = [f64; 3];

fn dot(a: &V3, b: &V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm(a: &V3) -> f64 {
    dot(a, a).sqrt()
}

/// A source of unit strength at `x0` beside the sphere of radius `a` at the origin.
struct Weiss {
    x0: V3,
    a: f64,
    f: f64,
    b: f64,
    e: V3,
}

impl Weiss {
    fn new(x0: V3, a: f64) -> Self {
        let f = norm(&x0);
        Weiss {
            x0,
            a,
            f,
            b: a * a / f,
            e: x0.map(|c| c / f),
        }
    }

    /// The incident potential 1/|x − x0| and its gradient.
    fn incident(&self, x: &V3) -> (f64, V3) {
        let d: V3 = core::array::from_fn(|k| x[k] - self.x0[k]);
        let r = norm(&d);
        (1.0 / r, d.map(|c| -c / (r * r * r)))
    }

    /// The sphere's image field (point source + line sink) and its gradient.
    fn image(&self, x: &V3) -> (f64, V3) {
        let (a, b, e) = (self.a, self.b, &self.e);
        let m_img = a / self.f;
        let xb: V3 = core::array::from_fn(|k| x[k] - b * e[k]);
        let (rb, r0, z) = (norm(&xb), norm(x), dot(x, e));
        let mut phi = m_img / rb;
        let mut g: V3 = xb.map(|c| -m_img * c / (rb * rb * rb));
        // L = ∫_0^b ds/|x − s e|, in the form without cancellation
        let (l, gl): (f64, V3) = if z > 0.0 {
            let (u, w) = (r0 + z, rb + z - b);
            (
                (u / w).ln(),
                core::array::from_fn(|k| (x[k] / r0 + e[k]) / u - (xb[k] / rb + e[k]) / w),
            )
        } else {
            let (u, w) = (rb + b - z, r0 - z);
            (
                (u / w).ln(),
                core::array::from_fn(|k| (xb[k] / rb - e[k]) / u - (x[k] / r0 - e[k]) / w),
            )
        };
        phi -= l / a;
        for k in 0..3 {
            g[k] -= gl[k] / a;
        }
        (phi, g)
    }

    fn total(&self, x: &V3) -> (f64, V3) {
        let (p0, g0) = self.incident(x);
        let (p1, g1) = self.image(x);
        (p0 + p1, core::array::from_fn(|k| g0[k] + g1[k]))
    }
}

fn oct_sphere(k: usize, r: f64, c: V3) -> (Vec<f64>, Vec<u32>) {
    let (nn, nt) = sphere_counts(SphereBase::Octahedron, k).unwrap();
    let (mut v, mut t) = (vec![0.0; 3 * nn], vec![0u32; 3 * nt]);
    sphere_mesh(SphereBase::Octahedron, k, r, c, &mut v, &mut t).unwrap();
    (v, t)
}

fn at(v: &[f64], i: usize) -> V3 {
    [v[3 * i], v[3 * i + 1], v[3 * i + 2]]
}

fn rel_rms(a: &[f64], b: &[f64]) -> f64 {
    let e: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
    let s: f64 = b.iter().map(|y| y * y).sum();
    (e / s).sqrt()
}

const X0: V3 = [0.5, -0.3, 1.6];

fn free_params() -> Bubble3dParams {
    Bubble3dParams::benchmark(1.0, 1.4, 1.0)
}

#[test]
fn weiss_image_has_no_normal_flow_on_the_sphere() {
    let w = Weiss::new(X0, 1.0);
    let (v, _) = oct_sphere(8, 1.0, [0.0; 3]);
    let h = 1e-5;
    let mut worst: f64 = 0.0;
    for i in 0..v.len() / 3 {
        let x = at(&v, i);
        let n = x.map(|c| c / norm(&x));
        let (_, g) = w.total(&x);
        let (_, g0) = w.incident(&x);
        worst = worst.max(dot(&g, &n).abs() / norm(&g0));
        // central differences of the closed-form potential: the gradient itself
        let (_, gi) = w.image(&x);
        for k in 0..3 {
            let (mut xp, mut xm) = (x, x);
            xp[k] += h;
            xm[k] -= h;
            let fd = (w.image(&xp).0 - w.image(&xm).0) / (2.0 * h);
            assert!((fd - gi[k]).abs() < 1e-7 * norm(&g0), "gradient {k}: {fd} vs {}", gi[k]);
        }
    }
    println!("Weiss: max |∂φ/∂n| / |∇φ₀| on the sphere {worst:.2e}");
    assert!(worst < 1e-12, "{worst}");
}

/// (a) Pure Neumann: the sphere's scattered field from `∂φ/∂n = −∂φ₀/∂n`; relative rms error of
/// φ at the nodes against the Weiss image.
fn neumann_error(k: usize) -> f64 {
    let w = Weiss::new(X0, 1.0);
    let (v, t) = oct_sphere(k, 1.0, [0.0; 3]);
    let n = v.len() / 3;
    let (mut q, mut exact) = (vec![0.0; n], vec![0.0; n]);
    for i in 0..n {
        let x = at(&v, i);
        let nr = x.map(|c| c / norm(&x));
        q[i] = -dot(&w.incident(&x).1, &nr);
        exact[i] = w.image(&x).0;
    }
    let mut phi = vec![0.0; n];
    let mut ws = vec![0.0; mixed_workspace_len(0, n).unwrap()];
    neumann_solve(&free_params(), &v, &t, &q, &mut phi, &mut ws).unwrap();
    rel_rms(&phi, &exact)
}

#[test]
fn neumann_sphere_matches_the_weiss_image() {
    let e: Vec<f64> = [4, 8, 16].iter().map(|&k| neumann_error(k)).collect();
    let o1 = (e[0] / e[1]).log2();
    let o2 = (e[1] / e[2]).log2();
    println!(
        "Neumann sphere (128 / 512 / 2048 triangles): φ error {:.3e} {:.3e} {:.3e}, orders {o1:.2} {o2:.2}",
        e[0], e[1], e[2]
    );
    // measured: 1.24e-1, 3.57e-2, 9.24e-3 (orders 1.80, 1.95): O(h²), the first pair pre-asymptotic
    assert!(e[2] < 1.2e-2, "{e:?}");
    assert!(o1 > 1.7 && o2 > 1.85, "{o1} {o2}");
}

/// (b) Mixed: a "bubble" sphere of radius 0.3 about the source with φ from the exact field, the
/// rigid sphere with ∂φ/∂n = 0: relative rms errors of q on the bubble and φ on the sphere.
fn mixed_error(kb: usize, kr: usize) -> (f64, f64) {
    let w = Weiss::new(X0, 1.0);
    let (vr, tr) = oct_sphere(kr, 1.0, [0.0; 3]);
    let (vb, tb) = oct_sphere(kb, 0.3, X0);
    let (nb, nr) = (vb.len() / 3, vr.len() / 3);
    let p = free_params();
    let mut cache = vec![0.0; cache_len(nr).unwrap()];
    prepare(&p, &vr, &tr, &mut cache).unwrap();
    let rigid = RigidSurface::new(&p, &vr, &tr, &cache).unwrap();
    let mut phi_b = vec![0.0; nb];
    let mut q_exact = vec![0.0; nb];
    for i in 0..nb {
        let x = at(&vb, i);
        let d: V3 = core::array::from_fn(|k| x[k] - X0[k]);
        let (ph, g) = w.total(&x);
        phi_b[i] = ph;
        q_exact[i] = dot(&g, &d.map(|c| c / norm(&d)));
    }
    let phi_r_exact: Vec<f64> = (0..nr).map(|i| w.total(&at(&vr, i)).0).collect();
    let (mut q, mut phi_r) = (vec![0.0; nb], vec![0.0; nr]);
    let mut ws = vec![0.0; mixed_workspace_len(nb, nr).unwrap()];
    mixed_solve(&p, &tb, &vb, &phi_b, &rigid, &mut q, &mut phi_r, &mut ws).unwrap();
    (rel_rms(&q, &q_exact), rel_rms(&phi_r, &phi_r_exact))
}

#[test]
fn mixed_bubble_and_sphere_match_the_weiss_field() {
    let e: Vec<(f64, f64)> = [(2, 4), (4, 8), (8, 16)]
        .iter()
        .map(|&(a, b)| mixed_error(a, b))
        .collect();
    let oq = [(e[0].0 / e[1].0).log2(), (e[1].0 / e[2].0).log2()];
    let op = [(e[0].1 / e[1].1).log2(), (e[1].1 / e[2].1).log2()];
    println!(
        "mixed (bubble 32 / 128 / 512, sphere 128 / 512 / 2048 triangles): q error {:.3e} {:.3e} {:.3e} \
         (orders {:.2} {:.2}), φ on the sphere {:.3e} {:.3e} {:.3e} (orders {:.2} {:.2})",
        e[0].0, e[1].0, e[2].0, oq[0], oq[1], e[0].1, e[1].1, e[2].1, op[0], op[1]
    );
    // measured: q 1.56e-1, 3.89e-2, 9.51e-3 (orders 2.01, 2.03); φ 5.16e-2, 1.50e-2, 4.00e-3
    // (orders 1.79, 1.90): O(h²), φ's first pair pre-asymptotic
    assert!(e[2].0 < 1.2e-2 && e[2].1 < 5e-3, "{e:?}");
    assert!(oq[0] > 1.9 && oq[1] > 1.9, "{oq:?}");
    assert!(op[0] > 1.7 && op[1] > 1.85, "{op:?}");
}

/// Closed box surface on the lattice `xs × ys × zs` (increasing coordinates): the boundary nodes,
/// each boundary quad split in two, counter-clockwise seen from outside (the water).
fn box_mesh(xs: &[f64], ys: &[f64], zs: &[f64]) -> (Vec<f64>, Vec<u32>) {
    use std::collections::HashMap;
    let (nx, ny, nz) = (xs.len() - 1, ys.len() - 1, zs.len() - 1);
    let mut id: HashMap<[usize; 3], u32> = HashMap::new();
    let (mut v, mut t) = (Vec::new(), Vec::new());
    let mut node = |c: [usize; 3], v: &mut Vec<f64>| -> u32 {
        *id.entry(c).or_insert_with(|| {
            v.extend_from_slice(&[xs[c[0]], ys[c[1]], zs[c[2]]]);
            (v.len() / 3 - 1) as u32
        })
    };
    let dims = [nx, ny, nz];
    // each face: fixed axis `a` at index 0 or its end; (u, v) the other two axes with u × v outward
    for a in 0..3 {
        for side in 0..2 {
            let (mut u, mut w) = ((a + 1) % 3, (a + 2) % 3);
            if side == 0 {
                core::mem::swap(&mut u, &mut w);
            }
            let fixed = if side == 0 { 0 } else { dims[a] };
            for i in 0..dims[u] {
                for j in 0..dims[w] {
                    let c = |di: usize, dj: usize| {
                        let mut c = [0; 3];
                        c[a] = fixed;
                        c[u] = i + di;
                        c[w] = j + dj;
                        c
                    };
                    let q = [c(0, 0), c(1, 0), c(1, 1), c(0, 1)].map(|c| node(c, &mut v));
                    t.extend_from_slice(&[q[0], q[1], q[2], q[0], q[2], q[3]]);
                }
            }
        }
    }
    (v, t)
}

#[test]
fn box_mesh_is_closed_and_outward() {
    let (v, t) = box_mesh(&[-1.0, 0.0, 2.0], &[0.0, 1.0], &[-0.5, 0.0, 0.25, 0.5]);
    let mesh = Mesh::new(&v, &t).unwrap();
    let (vol, _) = undex::bem3d::bubble::volume_moments(&mesh);
    assert!((vol - 3.0).abs() < 1e-12, "{vol}");
    // closed: every directed edge once, its reverse once
    let mut edges = std::collections::HashSet::new();
    for tri in t.chunks(3) {
        for k in 0..3 {
            assert!(edges.insert((tri[k], tri[(k + 1) % 3])));
        }
    }
    assert!(edges.iter().all(|&(a, b)| edges.contains(&(b, a))));
}

/// Coordinates ±`s` (mirrored, with 0) of a graded lattice line.
fn mirrored(s: &[f64]) -> Vec<f64> {
    let mut v: Vec<f64> = s.iter().rev().map(|x| -x).collect();
    v.push(0.0);
    v.extend_from_slice(s);
    v
}

/// Vertex of the parabola through three samples (t, r).
fn parabola_peak(t: [f64; 3], r: [f64; 3]) -> (f64, f64) {
    let d1 = (r[1] - r[0]) / (t[1] - t[0]);
    let d2 = (r[2] - r[1]) / (t[2] - t[1]);
    let c = (d2 - d1) / (t[2] - t[0]);
    let b = d1 - c * (t[0] + t[1]);
    let tm = -b / (2.0 * c);
    let a = r[1] - b * t[1] - c * t[1] * t[1];
    (tm, a + b * tm + c * tm * tm)
}

/// Growth of an ε = 100 bubble (icosphere `k`, R0 = 0.1651 at the origin) to its maximum, beside
/// the structure `rigid` (free-field parameters) or with `p`'s wall by images: (R_max, t(R_max),
/// centroid z at R_max, max |E/E₀ − 1|, steps).
fn grow(p: &Bubble3dParams, k: usize, rigid: Option<&RigidSurface<'_>>) -> [f64; 5] {
    let r0 = 0.16510;
    let (nn, nt) = sphere_counts(SphereBase::Icosahedron, k).unwrap();
    let (mut x, mut tri) = (vec![0.0; 3 * nn], vec![0u32; 3 * nt]);
    sphere_mesh(SphereBase::Icosahedron, k, r0, [0.0; 3], &mut x, &mut tri).unwrap();
    let len = match rigid {
        Some(r) => workspace_len_rigid(nn, r.n_nodes()).unwrap(),
        None => workspace_len(nn),
    };
    let mut ws = vec![0.0; len];
    let mut phi = vec![0.0; nn];
    let mut st = Bubble3dState::default();
    start_rigid(p, rigid, &tri, r0, [0.0; 3], 0.0, &mut st, &mut x, &mut phi, &mut ws).unwrap();
    let e0 = st.diag.e_total;
    let mut hist = vec![(0.0, st.diag.r_eq, st.diag.centroid[2])];
    let mut drift: f64 = 0.0;
    loop {
        step_rigid(p, rigid, &mut st, &tri, &mut x, &mut phi, &mut ws).unwrap();
        drift = drift.max((st.diag.e_total / e0 - 1.0).abs());
        hist.push((st.t, st.diag.r_eq, st.diag.centroid[2]));
        let m = hist.len();
        if m >= 3 && hist[m - 2].1 > hist[m - 1].1 && hist[m - 2].1 >= hist[m - 3].1 {
            let (a, b, c) = (hist[m - 3], hist[m - 2], hist[m - 1]);
            let (tm, rm) = parabola_peak([a.0, b.0, c.0], [a.1, b.1, c.1]);
            let zc = b.2 + (tm - b.0) * (c.2 - a.2) / (c.0 - a.0);
            return [rm, tm, zc, drift, st.steps as f64];
        }
        assert!(st.t < 2.0, "no maximum");
    }
}

/// The plate: a closed box, top face on the wall plane z = −γ, `half` the half-width, graded
/// lattice `s` (the positive coordinates) in x and y, thickness 0.5.
fn plate(gamma: f64, s: &[f64]) -> (Vec<f64>, Vec<u32>) {
    let l = mirrored(s);
    box_mesh(&l, &l, &[-gamma - 0.5, -gamma])
}

/// Bubble beside a panelled plate against the same bubble with the plane wall by images.
fn plate_against_image_wall(plates: &[&[f64]], k: usize) -> Vec<[f64; 3]> {
    let gamma = 1.5;
    let r0 = 0.16510;
    let pw = Bubble3dParams::near_wall(100.0, 1.4, r0, gamma, 0.0, [0.0, 0.0, 1.0], [0.0, 0.0, 1.0]);
    let wall = grow(&pw, k, None);
    let free = grow(&Bubble3dParams { has_wall: 0, ..pw }, k, None);
    println!(
        "image wall γ = {gamma}: R_max {:.5}, t(R_max) {:.5}, centroid z {:+.5}, energy {:.2e}, {} steps; \
         free field: R_max {:.5}, t(R_max) {:.5}",
        wall[0], wall[1], wall[2], wall[3], wall[4], free[0], free[1]
    );
    let pf = Bubble3dParams { has_wall: 0, ..pw };
    let mut out = Vec::new();
    for s in plates {
        let (v, t) = plate(gamma, s);
        let mut cache = vec![0.0; cache_len(v.len() / 3).unwrap()];
        prepare(&pf, &v, &t, &mut cache).unwrap();
        let rigid = RigidSurface::new(&pf, &v, &t, &cache).unwrap();
        let b = grow(&pf, k, Some(&rigid));
        // relative differences against the image wall; the centroid shift relative to the wall's
        let d = [b[0] / wall[0] - 1.0, b[1] / wall[1] - 1.0, b[2] / wall[2] - 1.0];
        println!(
            "plate half-width {}, {} nodes / {} triangles: R_max {:.5} ({:+.3} %), t(R_max) {:.5} ({:+.3} %), \
             centroid z {:+.5} ({:+.2} %), energy {:.2e}",
            s[s.len() - 1],
            v.len() / 3,
            t.len() / 3,
            b[0],
            100.0 * d[0],
            b[1],
            100.0 * d[1],
            b[2],
            100.0 * d[2],
            b[3]
        );
        out.push(d);
    }
    // the wall must matter at this stand-off (t(R_max) +12 % over the free field), and the largest
    // plate must carry more than half of that effect
    assert!(
        (free[1] / wall[1] - 1.0).abs() > 2.0 * out[out.len() - 1][1].abs(),
        "{out:?}"
    );
    out
}

/// Ignored: 2–3 min (dev profile, loaded 2-core machine; 183 s in the last run). Measured 2026-12-22 (80-triangle bubble,
/// γ = 1.5, plates of half-width 2 / 4.5, 242 / 450 nodes, graded): R_max −0.124 % / −0.078 %,
/// t(R_max) −7.42 % / −4.08 %, centroid z −22.4 % / −0.31 % against the image wall; the finite
/// plate lets flux round its edges, an error that falls slowly with the half-width (t(R_max):
/// ×0.55 for ×2.25 in width).
#[test]
#[ignore]
fn bubble_beside_a_plate_approaches_the_image_wall() {
    let small: &[f64] = &[0.3, 0.6, 1.0, 1.5, 2.0];
    let large: &[f64] = &[0.3, 0.6, 1.0, 1.5, 2.2, 3.2, 4.5];
    let d = plate_against_image_wall(&[small, large], 2);
    for q in 0..3 {
        assert!(d[1][q].abs() < d[0][q].abs(), "{d:?}");
    }
    // the measured values above, with 25 % margin
    assert!(
        d[1][0].abs() < 1e-3 && d[1][1].abs() < 0.05 && d[1][2].abs() < 0.02,
        "{d:?}"
    );
}

/// A small sphere far from the bubble changes nothing to first order: thirty steps with the structure
/// against thirty without (radius 0.2 at 30 bubble radii: its effect on the bubble is of order
/// (a/d)³), φ on the structure against the free bubble's own potential there (the sphere's
/// disturbance of the nearly uniform field there is O(a/d)); a cache prepared for another wall is
/// refused, and a failing step leaves everything as it was.
#[test]
fn distant_structure_leaves_the_bubble_free() {
    let r0 = 0.16510;
    let p = Bubble3dParams::benchmark(100.0, 1.4, 4.0 / 3.0 * std::f64::consts::PI * r0 * r0 * r0);
    let (vr, tr) = oct_sphere(4, 0.2, [30.0 * r0, 0.0, 0.0]);
    let nr = vr.len() / 3;
    let mut cache = vec![0.0; cache_len(nr).unwrap()];
    prepare(&p, &vr, &tr, &mut cache).unwrap();
    let rigid = RigidSurface::new(&p, &vr, &tr, &cache).unwrap();
    let (nn, nt) = sphere_counts(SphereBase::Icosahedron, 2).unwrap();
    let (mut x0, mut tri) = (vec![0.0; 3 * nn], vec![0u32; 3 * nt]);
    sphere_mesh(SphereBase::Icosahedron, 2, r0, [0.0; 3], &mut x0, &mut tri).unwrap();
    let (mut xa, mut xb) = (x0.clone(), x0.clone());
    let (mut pa, mut pb) = (vec![0.0; nn], vec![0.0; nn]);
    let (mut sa, mut sb) = (Bubble3dState::default(), Bubble3dState::default());
    let mut wa = vec![0.0; workspace_len(nn)];
    let mut wb = vec![0.0; workspace_len_rigid(nn, nr).unwrap()];
    start(&p, &tri, r0, [0.0; 3], 0.0, &mut sa, &mut xa, &mut pa, &mut wa).unwrap();
    start_rigid(
        &p,
        Some(&rigid),
        &tri,
        r0,
        [0.0; 3],
        0.0,
        &mut sb,
        &mut xb,
        &mut pb,
        &mut wb,
    )
    .unwrap();
    for _ in 0..30 {
        step(&p, &mut sa, &tri, &mut xa, &mut pa, &mut wa).unwrap();
        step_rigid(&p, Some(&rigid), &mut sb, &tri, &mut xb, &mut pb, &mut wb).unwrap();
    }
    let dr = sb.diag.r_eq / sa.diag.r_eq - 1.0;
    let de = sb.diag.e_total / sa.diag.e_total - 1.0;
    println!("distant sphere: t = {:.4}, ΔR_eq/R_eq {dr:.2e}, ΔE/E {de:.2e}", sa.t);
    assert!((sa.t / sb.t - 1.0).abs() < 1e-6);
    assert!(dr.abs() < 1e-6 && de.abs() < 1e-6, "{dr} {de}");
    // φ on the structure against the free bubble's potential at its nodes
    let mut phir = vec![0.0; nr];
    rigid_potential(&sb, nr, &wb, &mut phir).unwrap();
    let mut q = vec![0.0; nn];
    undex::bem3d::bubble::normal_derivative(&sa, &wa, &mut q).unwrap();
    let mut free = vec![0.0; nr];
    undex::bem3d::bubble::potential_at(&p, &tri, &xa, &pa, &q, &vr, &mut free).unwrap();
    let e = rel_rms(&phir, &free);
    println!("φ on the distant sphere against the free bubble's field: {e:.2e}");
    assert!(e < 2e-2, "{e}");
    // a cache for another wall is refused; a failing step changes nothing
    let pw = Bubble3dParams::near_wall(100.0, 1.4, r0, 1.5, 0.0, [0.0, 0.0, 1.0], [0.0, 0.0, 1.0]);
    assert!(matches!(
        RigidSurface::new(&pw, &vr, &tr, &cache),
        Err(undex::Error::InvalidState { .. })
    ));
    let (xs, ps, ss, ws) = (xb.clone(), pb.clone(), sb, wb.clone());
    let bad = Bubble3dParams { dphi: -1.0, ..p };
    assert!(step_rigid(&bad, Some(&rigid), &mut sb, &tri, &mut xb, &mut pb, &mut wb).is_err());
    let mut short = wb[..wb.len() - 1].to_vec();
    assert!(matches!(
        step_rigid(&p, Some(&rigid), &mut sb, &tri, &mut xb, &mut pb, &mut short),
        Err(undex::Error::WorkspaceTooSmall { .. })
    ));
    assert!(xs == xb && ps == pb && ss == sb && ws == wb);
    // the refresh of the same nodes reproduces the committed structure potential
    refresh_rigid(&p, Some(&rigid), &mut sb, &tri, &xb, &pb, &mut wb).unwrap();
    let mut phir2 = vec![0.0; nr];
    rigid_potential(&sb, nr, &wb, &mut phir2).unwrap();
    assert_eq!(phir, phir2);
}

/// The field at host points with a structure (`Flow3d::new_rigid`): the bubble sphere about the
/// source with the exact Weiss potential; φ and ∇φ at points in the water (between the bubble and
/// the sphere, behind the sphere, just off its surface) against the exact field: relative errors
/// on two meshes; a point inside the structure is refused.
fn flow_errors(kb: usize, kr: usize) -> (f64, f64) {
    use undex::bem3d::field::{flow_workspace_len_rigid, Flow3d};
    let w = Weiss::new(X0, 1.0);
    let (vr, tr) = oct_sphere(kr, 1.0, [0.0; 3]);
    let (vb, tb) = oct_sphere(kb, 0.3, X0);
    let (nb, nr) = (vb.len() / 3, vr.len() / 3);
    let p = free_params();
    let mut cache = vec![0.0; cache_len(nr).unwrap()];
    prepare(&p, &vr, &tr, &mut cache).unwrap();
    let rigid = RigidSurface::new(&p, &vr, &tr, &cache).unwrap();
    let phi_b: Vec<f64> = (0..nb).map(|i| w.total(&at(&vb, i)).0).collect();
    let mut ws = vec![0.0; flow_workspace_len_rigid(nb, nr).unwrap()];
    let flow = Flow3d::new_rigid(&p, Some(&rigid), &tb, &vb, &phi_b, &mut ws).unwrap();
    let f = norm(&X0);
    let pts: [V3; 5] = [
        X0.map(|c| 1.2 * c / f), // between the sphere (r = 1) and the bubble (r ≥ 1.40)
        [-1.3, 0.2, -0.5],
        [1.5, 1.0, 0.3],
        [0.63, 0.0, 0.84], // 1.05 from the centre
        [0.0, -0.8, 0.75], // 1.097 from the centre
    ];
    let (mut ep, mut eg): (f64, f64) = (0.0, 0.0);
    for y in &pts {
        let s = flow.at(y).unwrap();
        let (phi, g) = w.total(y);
        ep = ep.max((s.phi - phi).abs() / phi.abs());
        let d: V3 = core::array::from_fn(|k| s.velocity[k] - g[k]);
        eg = eg.max(norm(&d) / norm(&g));
    }
    assert!(matches!(
        flow.at(&[0.1, 0.2, 0.3]),
        Err(undex::Error::OutOfRange { .. })
    ));
    assert_eq!(flow.rigid_phi().len(), nr);
    (ep, eg)
}

#[test]
fn field_beside_a_structure_matches_the_weiss_field() {
    let a = flow_errors(4, 8);
    let b = flow_errors(8, 16);
    let (op, og) = ((a.0 / b.0).log2(), (a.1 / b.1).log2());
    println!(
        "field with a structure (bubble 128 / 512, sphere 512 / 2048 triangles): φ {:.3e} {:.3e} (order {op:.2}), \
         ∇φ {:.3e} {:.3e} (order {og:.2})",
        a.0, b.0, a.1, b.1
    );
    // measured: φ 2.06e-2, 5.48e-3 (order 1.91), ∇φ 4.65e-2, 1.21e-2 (order 1.94)
    assert!(b.0 < 1e-2 && b.1 < 2e-2, "{a:?} {b:?}");
    assert!(op > 1.7 && og > 1.7, "{op} {og}");
}

/// The set-up of the time-derivative tests: a bubble of radius 0.3 (320-triangle icosphere) started
/// growing (φ = −R Ṙ on its surface, Ṙ = 0.2) beside a rigid sphere of radius 0.5 centred 1 below it.
struct GrowingBeside {
    p: Bubble3dParams,
    vr: Vec<f64>,
    tr: Vec<u32>,
    cache: Vec<f64>,
    x: Vec<f64>,
    tri: Vec<u32>,
    phi: Vec<f64>,
    ws: Vec<f64>,
    st: Bubble3dState,
}

fn growing_beside_a_sphere() -> GrowingBeside {
    let r0 = 0.3;
    let p = Bubble3dParams::benchmark(2.0, 1.4, 4.0 / 3.0 * std::f64::consts::PI * r0 * r0 * r0);
    let (vr, tr) = oct_sphere(8, 0.5, [0.0, 0.0, -1.0]);
    let nr = vr.len() / 3;
    let mut cache = vec![0.0; cache_len(nr).unwrap()];
    prepare(&p, &vr, &tr, &mut cache).unwrap();
    let rigid = RigidSurface::new(&p, &vr, &tr, &cache).unwrap();
    let (nn, nt) = sphere_counts(SphereBase::Icosahedron, 4).unwrap();
    let (mut x, mut tri) = (vec![0.0; 3 * nn], vec![0u32; 3 * nt]);
    sphere_mesh(SphereBase::Icosahedron, 4, r0, [0.0; 3], &mut x, &mut tri).unwrap();
    let mut phi = vec![0.0; nn];
    let mut ws = vec![0.0; workspace_len_rigid(nn, nr).unwrap()];
    let mut st = Bubble3dState::default();
    start_rigid(
        &p,
        Some(&rigid),
        &tri,
        r0,
        [0.0; 3],
        -r0 * 0.2,
        &mut st,
        &mut x,
        &mut phi,
        &mut ws,
    )
    .unwrap();
    GrowingBeside {
        p,
        vr,
        tr,
        cache,
        x,
        tri,
        phi,
        ws,
        st,
    }
}

/// ∂φ/∂t of the field with a structure against the change of φ at a host point over one step of
/// the stepper with the structure: `(φ(t₁) − φ(t₀))/Δt = ½(φ_t(t₀) + φ_t(t₁)) + O(Δt²)` (the moving
/// mesh's O(h²) error is the larger term, as in `tests/bem3d_field.rs`).
#[test]
fn field_time_derivative_beside_a_structure_matches_the_step() {
    use undex::bem3d::field::{flow_workspace_len_rigid, Flow3d};
    let GrowingBeside {
        p,
        vr,
        tr,
        cache,
        mut x,
        tri,
        mut phi,
        mut ws,
        mut st,
    } = growing_beside_a_sphere();
    let (nn, nr) = (phi.len(), vr.len() / 3);
    let rigid = RigidSurface::new(&p, &vr, &tr, &cache).unwrap();
    let y = [0.45, 0.1, -0.2];
    let mut fws = vec![0.0; flow_workspace_len_rigid(nn, nr).unwrap()];
    let s0 = Flow3d::new_rigid(&p, Some(&rigid), &tri, &x, &phi, &mut fws)
        .unwrap()
        .at(&y)
        .unwrap();
    let t0 = st.t;
    step_rigid(&p, Some(&rigid), &mut st, &tri, &mut x, &mut phi, &mut ws).unwrap();
    let s1 = Flow3d::new_rigid(&p, Some(&rigid), &tri, &x, &phi, &mut fws)
        .unwrap()
        .at(&y)
        .unwrap();
    let dt = st.t - t0;
    let lhs = (s1.phi - s0.phi) / dt;
    let rhs = 0.5 * (s0.phi_t + s1.phi_t);
    println!(
        "φ_t beside a structure (320 triangles): Δφ/Δt {lhs:.6e}, mean φ_t {rhs:.6e}, rel. {:.2e}",
        lhs / rhs - 1.0
    );
    // measured −4.9e-4 (tests/bem3d_field.rs's free-field bound at 180 triangles: 2e-2)
    assert!((lhs / rhs - 1.0).abs() < 2e-2, "{lhs} {rhs}");
}

/// The flow on the structure's surface (`Flow3d::rigid_surface`): the Weiss set-up's surface
/// velocity at the sphere's nodes against the exact (tangential) gradient, on two meshes.
fn surface_velocity_error(kb: usize, kr: usize) -> f64 {
    use undex::bem3d::field::{flow_workspace_len_rigid, Flow3d};
    let w = Weiss::new(X0, 1.0);
    let (vr, tr) = oct_sphere(kr, 1.0, [0.0; 3]);
    let (vb, tb) = oct_sphere(kb, 0.3, X0);
    let (nb, nr) = (vb.len() / 3, vr.len() / 3);
    let p = free_params();
    let mut cache = vec![0.0; cache_len(nr).unwrap()];
    prepare(&p, &vr, &tr, &mut cache).unwrap();
    let rigid = RigidSurface::new(&p, &vr, &tr, &cache).unwrap();
    let phi_b: Vec<f64> = (0..nb).map(|i| w.total(&at(&vb, i)).0).collect();
    let mut ws = vec![0.0; flow_workspace_len_rigid(nb, nr).unwrap()];
    let flow = Flow3d::new_rigid(&p, Some(&rigid), &tb, &vb, &phi_b, &mut ws).unwrap();
    let (mut u, mut pr) = (vec![0.0; 3 * nr], vec![0.0; nr]);
    flow.rigid_surface(&mut u, &mut pr).unwrap();
    let (mut e2, mut s2) = (0.0, 0.0);
    for i in 0..nr {
        let g = w.total(&at(&vr, i)).1;
        for k in 0..3 {
            e2 += (u[3 * i + k] - g[k]).powi(2);
            s2 += g[k] * g[k];
        }
    }
    (e2 / s2).sqrt()
}

#[test]
fn structure_surface_velocity_matches_the_weiss_field() {
    let a = surface_velocity_error(4, 8);
    let b = surface_velocity_error(8, 16);
    let o = (a / b).log2();
    println!("surface velocity on the sphere (512 / 2048 triangles): {a:.3e} {b:.3e} (order {o:.2})");
    // measured 1.06e-1, 3.02e-2 (order 1.81): the area-weighted linear-element surface gradient
    // converges at about O(h²) on these meshes (φ on the sphere itself: 1.5e-2, 4.0e-3)
    assert!(b < 3.5e-2 && o > 1.6, "{a} {b} {o}");
}

/// φ_t on the (fixed) structure's nodes against the change of φ there over one step:
/// `(φ_r(t₁) − φ_r(t₀))/Δt = ½(φ_t(t₀) + φ_t(t₁))`, and the surface pressure against Bernoulli from
/// the same numbers.
#[test]
fn structure_time_derivative_matches_the_step() {
    use undex::bem3d::field::{flow_workspace_len_rigid, Flow3d};
    let GrowingBeside {
        p,
        vr,
        tr,
        cache,
        mut x,
        tri,
        mut phi,
        mut ws,
        mut st,
    } = growing_beside_a_sphere();
    let (nn, nr) = (phi.len(), vr.len() / 3);
    let rigid = RigidSurface::new(&p, &vr, &tr, &cache).unwrap();
    let mut fws = vec![0.0; flow_workspace_len_rigid(nn, nr).unwrap()];
    let (u, mut pr) = (vec![0.0; 3 * nr], vec![0.0; nr]);
    let mut u = u;
    let (a0, t0) = {
        let f = Flow3d::new_rigid(&p, Some(&rigid), &tri, &x, &phi, &mut fws).unwrap();
        f.rigid_surface(&mut u, &mut pr).unwrap();
        // Bernoulli from the flow's own numbers
        for i in 0..nr {
            let u2: f64 = (0..3).map(|k| u[3 * i + k] * u[3 * i + k]).sum();
            assert!((pr[i] - (1.0 - f.rigid_phi_t()[i] - 0.5 * u2)).abs() < 1e-12);
        }
        ((f.rigid_phi().to_vec(), f.rigid_phi_t().to_vec()), st.t)
    };
    step_rigid(&p, Some(&rigid), &mut st, &tri, &mut x, &mut phi, &mut ws).unwrap();
    let f1 = Flow3d::new_rigid(&p, Some(&rigid), &tri, &x, &phi, &mut fws).unwrap();
    let dt = st.t - t0;
    let lhs: Vec<f64> = (0..nr).map(|i| (f1.rigid_phi()[i] - a0.0[i]) / dt).collect();
    let rhs: Vec<f64> = (0..nr).map(|i| 0.5 * (f1.rigid_phi_t()[i] + a0.1[i])).collect();
    let e = rel_rms(&lhs, &rhs);
    println!("φ_t on the structure against Δφ/Δt over a step: {e:.2e} (rms, relative)");
    // measured 4.5e-4 (the fixed nodes see no mesh motion; O(Δt²) and the mesh's change)
    assert!(e < 2e-2, "{e}");
}

/// The bubble integrals with a structure (`q = 0` on it: the kinetic energy is the bubble's
/// `−½∮φq`, the fixed structure does no work): an ε = 100 bubble (80 triangles) grows to its
/// maximum beside a rigid sphere (radius 0.5, centre 1.2 below the bubble's); the total energy
/// is conserved as well as in free field with the same bubble mesh, and the bubble is pushed away
/// from the sphere while it grows (the structure's image is a source of the bubble's sign: Bjerknes
/// repulsion, Blake & Gibson 1987, Annu. Rev. Fluid Mech. 19). Measured: energy 4.66e-2 against
/// 4.20e-2 free (the 80-triangle bubble's error), centroid +0.018 at R_max.
#[test]
fn energy_is_conserved_and_a_growing_bubble_is_repelled_by_a_sphere() {
    let r0 = 0.16510;
    let p = Bubble3dParams::benchmark(100.0, 1.4, 4.0 / 3.0 * std::f64::consts::PI * r0 * r0 * r0);
    let (vr, tr) = oct_sphere(4, 0.5, [0.0, 0.0, -1.2]);
    let mut cache = vec![0.0; cache_len(vr.len() / 3).unwrap()];
    prepare(&p, &vr, &tr, &mut cache).unwrap();
    let rigid = RigidSurface::new(&p, &vr, &tr, &cache).unwrap();
    let free = grow(&p, 2, None);
    let beside = grow(&p, 2, Some(&rigid));
    println!(
        "free: R_max {:.5} at {:.5}, energy {:.2e}; beside the sphere: R_max {:.5} at {:.5}, centroid z {:+.5}, \
         energy {:.2e}",
        free[0], free[1], free[3], beside[0], beside[1], beside[2], beside[3]
    );
    assert!(
        beside[3] < 1.25 * free[3] + 2e-3,
        "energy {} vs free {}",
        beside[3],
        free[3]
    );
    assert!(beside[2] > 1e-3, "centroid {}", beside[2]);
    assert!(free[2].abs() < 1e-10, "free centroid {}", free[2]);
}

/// The film between the bubble and a structure: `wall_gap` is the smallest node–structure distance
/// (against the exact distance to the flat face of a box), and a bubble closer than `film_gap`
/// fails with `FilmClosed`, writing nothing.
#[test]
fn bubble_structure_film_is_checked() {
    let r0 = 0.2;
    let p = Bubble3dParams::benchmark(100.0, 1.4, 4.0 / 3.0 * std::f64::consts::PI * r0 * r0 * r0);
    // the box's top face z = −0.3 under the bubble, wider than it
    let (v, t) = box_mesh(
        &[-1.0, -0.5, 0.0, 0.5, 1.0],
        &[-1.0, -0.5, 0.0, 0.5, 1.0],
        &[-0.8, -0.3],
    );
    let mut cache = vec![0.0; cache_len(v.len() / 3).unwrap()];
    prepare(&p, &v, &t, &mut cache).unwrap();
    let rigid = RigidSurface::new(&p, &v, &t, &cache).unwrap();
    let (nn, nt) = sphere_counts(SphereBase::Icosahedron, 2).unwrap();
    let (mut x, mut tri) = (vec![0.0; 3 * nn], vec![0u32; 3 * nt]);
    sphere_mesh(SphereBase::Icosahedron, 2, r0, [0.0; 3], &mut x, &mut tri).unwrap();
    let mut phi = vec![0.0; nn];
    let mut ws = vec![0.0; workspace_len_rigid(nn, v.len() / 3).unwrap()];
    let mut st = Bubble3dState::default();
    start_rigid(
        &p,
        Some(&rigid),
        &tri,
        r0,
        [0.0; 3],
        0.0,
        &mut st,
        &mut x,
        &mut phi,
        &mut ws,
    )
    .unwrap();
    let zmin = (0..nn).map(|i| x[3 * i + 2]).fold(f64::MAX, f64::min);
    println!(
        "film: wall_gap {:.6}, lowest node to the face {:.6}",
        st.diag.wall_gap,
        zmin + 0.3
    );
    assert!((st.diag.wall_gap - (zmin + 0.3)).abs() < 1e-14);
    // closer than film_gap: refused, nothing written
    let near = Bubble3dParams {
        film_gap: st.diag.wall_gap * 1.01,
        ..p
    };
    let (x0, phi0, st0) = (x.clone(), phi.clone(), st);
    assert!(matches!(
        refresh_rigid(&near, Some(&rigid), &mut st, &tri, &x, &phi, &mut ws),
        Err(undex::Error::FilmClosed { .. })
    ));
    assert!(x == x0 && phi == phi0 && st == st0);
}
