//! The 3-D BEM operators on the unit sphere against their analytic spectra, and the exterior
//! Dirichlet → Neumann problem with a known solution.
//!
//! Oracles: on the unit sphere the single layer `S Y_l = Y_l/(2l + 1)` and, because
//! `∂G/∂n_y = −G/2` there, the double layer (principal value) `K Y_l = −Y_l/(2(2l + 1))`
//! (Nédélec 2001, §3.8; Steinbach 2008, §6.6); a point source `u = 1/|x − x₀|` inside the sphere is
//! harmonic outside with `∂u/∂n = −(x − x₀)·n/|x − x₀|³`. Flat triangles carry an O(h²) geometry
//! error, so the errors must fall by about 4 per halving of h.

// Index loops mirror the formulas (vertex j, node i).
#![allow(clippy::needless_range_loop)]

use undex::bem3d::{
    assemble_rows, exterior_free_term, neumann_from_dirichlet, solve_workspace_len, sphere_counts, sphere_mesh,
    Bem3dRules, Mesh, SphereBase,
};

struct Ops {
    v: Vec<f64>,
    n: usize,
    s: Vec<f64>,
    k: Vec<f64>,
}

fn ops(k: usize, rules: &Bem3dRules) -> Ops {
    let (nn, nt) = sphere_counts(SphereBase::Octahedron, k).unwrap();
    let (mut v, mut t) = (vec![0.0; 3 * nn], vec![0u32; 3 * nt]);
    sphere_mesh(SphereBase::Octahedron, k, 1.0, [0.0; 3], &mut v, &mut t).unwrap();
    let mesh = Mesh::new(&v, &t).unwrap();
    let (mut s, mut kk) = (vec![0.0; nn * nn], vec![0.0; nn * nn]);
    assemble_rows(&mesh, rules, 0, Some(&mut s), Some(&mut kk)).unwrap();
    Ops { v, n: nn, s, k: kk }
}

fn apply(m: &[f64], n: usize, u: &[f64]) -> Vec<f64> {
    (0..n).map(|i| (0..n).map(|j| m[i * n + j] * u[j]).sum()).collect()
}

fn rel_rms(a: &[f64], b: &[f64]) -> f64 {
    let num: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
    let den: f64 = b.iter().map(|y| y * y).sum();
    (num / den).sqrt()
}

/// The harmonics used: (degree l, name, Y(x, y, z)) on the unit sphere.
type Harmonic = (u32, &'static str, fn(f64, f64, f64) -> f64);
const HARMONICS: [Harmonic; 4] = [
    (0, "1", |_, _, _| 1.0),
    (1, "z", |_, _, z| z),
    (2, "3z²−1", |_, _, z| 3.0 * z * z - 1.0),
    (2, "xy", |x, y, _| x * y),
];

/// Relative rms errors against the eigenvalues for each harmonic: `S`, the bare principal value
/// `K`, and `K − c` with the free term `c` (exact sphere: `−(l + 1)/(2l + 1)`).
fn eigen_errors(o: &Ops) -> Vec<[f64; 3]> {
    let mut c = vec![0.0; o.n];
    exterior_free_term(&o.k, o.n, &mut c).unwrap();
    HARMONICS
        .iter()
        .map(|&(l, _, y)| {
            let u: Vec<f64> = (0..o.n)
                .map(|i| y(o.v[3 * i], o.v[3 * i + 1], o.v[3 * i + 2]))
                .collect();
            let ls = 1.0 / (2.0 * l as f64 + 1.0);
            let su = apply(&o.s, o.n, &u);
            let ku = apply(&o.k, o.n, &u);
            let kcu: Vec<f64> = ku.iter().zip(&c).zip(&u).map(|((k, c), u)| k - c * u).collect();
            let want_s: Vec<f64> = u.iter().map(|x| ls * x).collect();
            let want_k: Vec<f64> = u.iter().map(|x| -0.5 * ls * x).collect();
            let want_kc: Vec<f64> = u.iter().map(|x| -(l as f64 + 1.0) * ls * x).collect();
            [rel_rms(&su, &want_s), rel_rms(&ku, &want_k), rel_rms(&kcu, &want_kc)]
        })
        .collect()
}

#[test]
fn sphere_spectra_converge_at_the_expected_orders() {
    let levels = [4usize, 8, 16];
    let errs: Vec<Vec<[f64; 3]>> = levels
        .iter()
        .map(|&k| eigen_errors(&ops(k, &Bem3dRules::DEFAULT)))
        .collect();
    // S: O(h²) (geometry). Bare K at a node: O(h), because the solid angle of a polyhedral vertex
    // differs from 2π by O(h) (the angles between neighbouring panels); K − c: O(h²), the vertex
    // error cancels. K − c on Y₀ is −1 by the rigid-mode construction of c, so it has no order.
    let expected = [2.0, 1.0, 2.0];
    for (h, &(l, name, _)) in HARMONICS.iter().enumerate() {
        for (m, &k) in levels.iter().enumerate() {
            let [es, ek, ekc] = errs[m][h];
            println!(
                "l={l} Y={name:6} triangles {:5}: S {es:.3e}  K {ek:.3e}  K-c {ekc:.3e}",
                8 * k * k
            );
        }
        for (which, op) in ["S", "K", "K-c"].into_iter().enumerate() {
            let e = |m: usize| errs[m][h][which];
            if which == 2 && l == 0 {
                assert!(e(2) < 1e-12, "rigid mode: {}", e(2));
                continue;
            }
            let order = (e(1) / e(2)).log2();
            println!(
                "  {op}: observed order {order:.2} (512 → 2048 triangles), expected {}",
                expected[which]
            );
            assert!(e(0) > e(1) && e(1) > e(2), "{op} l={l} {name}: not decreasing");
            assert!(order > expected[which] - 0.2, "{op} l={l} {name}: order {order}");
        }
    }
}

/// Exterior free term of a convex polyhedral vertex from its geometry alone: the interior solid
/// angle of the cone of its n faces is Σ (dihedral angles) − (n − 2)π = 2π − Σ_e acos(n₁·n₂) over
/// the n edges at the vertex (n₁, n₂ the outward normals of the two faces at edge e), so
/// c = 1 − Ω_int/4π = ½ + Σ_e acos(n₁·n₂)/4π.
fn vertex_free_term(v: &[f64], t: &[u32], node: u32) -> f64 {
    let normal = |f: &[u32]| -> [f64; 3] {
        let p: Vec<[f64; 3]> = f
            .iter()
            .map(|&i| [v[3 * i as usize], v[3 * i as usize + 1], v[3 * i as usize + 2]])
            .collect();
        let a = [p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]];
        let b = [p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]];
        let c = [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ];
        let m = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
        [c[0] / m, c[1] / m, c[2] / m]
    };
    let faces: Vec<&[u32]> = t.chunks(3).filter(|f| f.contains(&node)).collect();
    let mut sum = 0.0;
    for (a, fa) in faces.iter().enumerate() {
        for fb in faces.iter().skip(a + 1) {
            // faces sharing an edge through the node share two nodes
            if fa.iter().filter(|i| fb.contains(i)).count() == 2 {
                let (na, nb) = (normal(fa), normal(fb));
                sum += (na[0] * nb[0] + na[1] * nb[1] + na[2] * nb[2]).clamp(-1.0, 1.0).acos();
            }
        }
    }
    0.5 + sum / (4.0 * std::f64::consts::PI)
}

#[test]
fn free_term_matches_the_solid_angle_of_each_vertex() {
    // the row sums of K (every panel of the closed surface, near and far) against the vertex cone
    for (k, rules, tol) in [
        (4usize, Bem3dRules::EXACT, 1e-12),
        (8, Bem3dRules::EXACT, 1e-12),
        (8, Bem3dRules::DEFAULT, 1e-5),
    ] {
        let (nn, nt) = sphere_counts(SphereBase::Octahedron, k).unwrap();
        let (mut v, mut t) = (vec![0.0; 3 * nn], vec![0u32; 3 * nt]);
        sphere_mesh(SphereBase::Octahedron, k, 1.0, [0.0; 3], &mut v, &mut t).unwrap();
        let o = ops(k, &rules);
        let mut c = vec![0.0; o.n];
        exterior_free_term(&o.k, o.n, &mut c).unwrap();
        let mut worst: f64 = 0.0;
        let mut dev: f64 = 0.0;
        for i in 0..nn {
            worst = worst.max((c[i] - vertex_free_term(&v, &t, i as u32)).abs());
            dev = dev.max((c[i] - 0.5).abs());
        }
        println!(
            "triangles {:4} {rules:?}: max |c − c_vertex| = {worst:.2e}, max |c − ½| = {dev:.3e}",
            nt
        );
        assert!(worst < tol, "{worst:e}");
    }
}

/// Relative rms error of ∂u/∂n for the exterior problem of a point source at `x0`.
fn dudn_rel_error(k: usize, rules: &Bem3dRules, x0: [f64; 3]) -> f64 {
    let o = ops(k, rules);
    let n = o.n;
    let mut u = vec![0.0; n];
    let mut q_exact = vec![0.0; n];
    for i in 0..n {
        let x = [o.v[3 * i], o.v[3 * i + 1], o.v[3 * i + 2]];
        let d = [x[0] - x0[0], x[1] - x0[1], x[2] - x0[2]];
        let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        u[i] = 1.0 / r;
        // outward normal of the unit sphere at x is x
        q_exact[i] = -(d[0] * x[0] + d[1] * x[1] + d[2] * x[2]) / (r * r * r);
    }
    let mut q = vec![0.0; n];
    let mut ws = vec![0.0; solve_workspace_len(n)];
    neumann_from_dirichlet(&o.s, &o.k, n, &u, &mut q, &mut ws).unwrap();
    rel_rms(&q, &q_exact)
}

#[test]
fn exterior_dirichlet_to_neumann_converges() {
    let x0 = [0.2, -0.1, 0.3];
    let e: Vec<f64> = [4usize, 8, 16]
        .iter()
        .map(|&k| dudn_rel_error(k, &Bem3dRules::DEFAULT, x0))
        .collect();
    let exact16 = dudn_rel_error(16, &Bem3dRules::EXACT, x0);
    println!("dudn_rel_error (128, 512, 2048 triangles): {e:?}; 2048 all-exact integrals: {exact16:.3e}");
    let order = (e[1] / e[2]).log2();
    println!("observed order {order:.2}");
    assert!(e[0] > e[1] && e[1] > e[2]);
    assert!(order > 1.8, "order {order}");
    // the far-field Gauss rules change the answer by far less than the discretisation error
    assert!((e[2] - exact16).abs() < 0.05 * exact16, "{} vs {exact16}", e[2]);
}
