//! Local mesh refinement of the 3-D BEM (`bem3d::refine_marked`, conforming longest-edge bisection,
//! Rivara 1984): conformity, orientation, closed surface, volume, a linear φ carried exactly, the
//! curved (PN) edge nodes' distance to the sphere, the smallest angle under repeated refinement,
//! and the capacity error. Oracles: the exact sphere, the unrefined polyhedron, a linear function.

use undex::bem3d::bubble::volume_moments;
use undex::bem3d::{
    node_normals, refine_marked, refine_scratch_len, sphere_counts, sphere_mesh, EdgeSplit, Mesh, SphereBase,
};
use undex::Error;

/// A mesh with spare capacity: `(x, phi, tri, n_nodes, n_tri)`.
struct Buf {
    x: Vec<f64>,
    phi: Vec<f64>,
    tri: Vec<u32>,
    nn: usize,
    nt: usize,
}

fn icosphere(k: usize, cap: usize) -> Buf {
    let (nn, nt) = sphere_counts(SphereBase::Icosahedron, k).unwrap();
    let (mut x, mut tri) = (vec![0.0; 3 * nn], vec![0u32; 3 * nt]);
    sphere_mesh(SphereBase::Icosahedron, k, 1.0, [0.0; 3], &mut x, &mut tri).unwrap();
    // a linear φ
    let phi: Vec<f64> = x.chunks(3).map(lin).collect();
    x.resize(3 * cap, 0.0);
    let mut phi = phi;
    phi.resize(cap, 0.0);
    tri.resize(3 * 4 * cap, 0);
    Buf { x, phi, tri, nn, nt }
}

fn lin(p: &[f64]) -> f64 {
    0.3 + 1.7 * p[0] - 0.4 * p[1] + 2.2 * p[2]
}

fn refine(b: &mut Buf, split: EdgeSplit<'_>, mark: impl FnMut(usize, &[[f64; 3]; 3]) -> bool) -> Result<(), Error> {
    let s = refine_scratch_len(b.nt);
    let (mut keys, mut mids) = (vec![0u64; s], vec![0u32; s]);
    let (nn, nt) = refine_marked(
        &mut b.x, &mut b.phi, b.nn, &mut b.tri, b.nt, split, &mut keys, &mut mids, mark,
    )?;
    (b.nn, b.nt) = (nn, nt);
    Ok(())
}

fn volume(b: &Buf) -> f64 {
    volume_moments(&Mesh::new(&b.x[..3 * b.nn], &b.tri[..3 * b.nt]).unwrap()).0
}

/// Conforming, closed and consistently oriented: every directed edge once and its reverse once
/// (so every edge is shared by exactly two triangles), every node used, every triangle facing
/// outward (normal · centroid > 0 on a sphere about the origin); Euler characteristic 2.
fn check_closed(b: &Buf) {
    let t = &b.tri[..3 * b.nt];
    let mut dir: Vec<(u32, u32)> = t
        .chunks(3)
        .flat_map(|c| (0..3).map(move |e| (c[e], c[(e + 1) % 3])))
        .collect();
    dir.sort_unstable();
    assert!(dir.windows(2).all(|w| w[0] != w[1]), "a directed edge twice");
    for &(a, c) in &dir {
        assert!(dir.binary_search(&(c, a)).is_ok(), "edge {a}-{c} without its twin");
    }
    let mut used = vec![false; b.nn];
    for c in t.chunks(3) {
        c.iter().for_each(|&i| used[i as usize] = true);
        let p: Vec<[f64; 3]> = c.iter().map(|&i| node(b, i as usize)).collect();
        let e1 = [0, 1, 2].map(|k| p[1][k] - p[0][k]);
        let e2 = [0, 1, 2].map(|k| p[2][k] - p[0][k]);
        let n = [
            e1[1] * e2[2] - e1[2] * e2[1],
            e1[2] * e2[0] - e1[0] * e2[2],
            e1[0] * e2[1] - e1[1] * e2[0],
        ];
        let cen: f64 = (0..3).map(|k| n[k] * (p[0][k] + p[1][k] + p[2][k])).sum();
        assert!(cen > 0.0, "inward triangle");
    }
    assert!(used.iter().all(|&u| u));
    assert_eq!(b.nn as i64 - (dir.len() / 2) as i64 + b.nt as i64, 2);
    Mesh::new(&b.x[..3 * b.nn], &b.tri[..3 * b.nt]).unwrap();
}

fn node(b: &Buf, i: usize) -> [f64; 3] {
    [b.x[3 * i], b.x[3 * i + 1], b.x[3 * i + 2]]
}

/// Smallest angle [rad] of the mesh.
fn min_angle(b: &Buf) -> f64 {
    let mut m = f64::MAX;
    for c in b.tri[..3 * b.nt].chunks(3) {
        for e in 0..3 {
            let (p, q, r) = (
                node(b, c[e] as usize),
                node(b, c[(e + 1) % 3] as usize),
                node(b, c[(e + 2) % 3] as usize),
            );
            let u = [0, 1, 2].map(|k| q[k] - p[k]);
            let v = [0, 1, 2].map(|k| r[k] - p[k]);
            let d: f64 = (0..3).map(|k| u[k] * v[k]).sum();
            let nu: f64 = u.iter().map(|a| a * a).sum::<f64>().sqrt();
            let nv: f64 = v.iter().map(|a| a * a).sum::<f64>().sqrt();
            m = m.min((d / (nu * nv)).clamp(-1.0, 1.0).acos());
        }
    }
    m
}

const V_SPHERE: f64 = 4.0 / 3.0 * std::f64::consts::PI;

#[test]
fn uniform_midpoint_refinement_is_the_next_geodesic_level_and_keeps_the_polyhedron() {
    let mut b = icosphere(2, 2000);
    let v0 = volume(&b);
    refine(&mut b, EdgeSplit::Midpoint, |_, _| true).unwrap();
    // every edge bisected: 42 + 120 nodes, 4 × 80 triangles (the k = 4 counts)
    assert_eq!((b.nn, b.nt), sphere_counts(SphereBase::Icosahedron, 4).unwrap());
    check_closed(&b);
    // the same polyhedron: the volume to round-off, a linear φ exactly at every new node
    let v1 = volume(&b);
    println!("midpoint: V {v0:.15} → {v1:.15}");
    assert!((v1 / v0 - 1.0).abs() < 1e-14);
    for i in 0..b.nn {
        assert!((b.phi[i] - lin(&b.x[3 * i..3 * i + 3])).abs() < 1e-14, "node {i}");
    }
}

#[test]
fn curved_edge_nodes_converge_to_the_sphere() {
    // the new nodes' largest distance to the sphere and the volume error after a uniform pass:
    // flat midpoint, PN curve with the area-weighted normals, PN curve with the exact normals
    let mut rows = vec![];
    for k in [4usize, 8, 16] {
        let mut out = [0.0; 6];
        for s in 0..3 {
            let mut b = icosphere(k, 20 * 4 * k * k * 2);
            let n0 = b.nn;
            let mut nrm = vec![0.0; 3 * b.nn];
            if s == 1 {
                node_normals(&b.x, b.nn, &b.tri, b.nt, &mut nrm).unwrap();
            } else {
                nrm.copy_from_slice(&b.x[..3 * b.nn]); // unit sphere: the exact normal is x
            }
            let split = if s == 0 {
                EdgeSplit::Midpoint
            } else {
                EdgeSplit::Curved(&nrm)
            };
            refine(&mut b, split, |_, _| true).unwrap();
            check_closed(&b);
            out[2 * s] = (n0..b.nn)
                .map(|i| (node(&b, i).iter().map(|c| c * c).sum::<f64>().sqrt() - 1.0).abs())
                .fold(0.0, f64::max);
            out[2 * s + 1] = (volume(&b) / V_SPHERE - 1.0).abs();
        }
        println!(
            "k {k}: distance to the sphere / volume error: midpoint {:.3e} / {:.3e}, PN (area-weighted normals) \
             {:.3e} / {:.3e}, PN (exact normals) {:.3e} / {:.3e}",
            out[0], out[1], out[2], out[3], out[4], out[5]
        );
        rows.push(out);
    }
    // observed orders over k = 4 → 16 (two halvings of h)
    let order = |c: usize| (rows[0][c] / rows[2][c]).log2() / 2.0;
    let (o_mid, o_pn, o_exact) = (order(0), order(2), order(4));
    let (v_mid, v_pn, v_exact) = (order(1), order(3), order(5));
    println!("orders: distance {o_mid:.2} / {o_pn:.2} / {o_exact:.2}, volume {v_mid:.2} / {v_pn:.2} / {v_exact:.2}");
    // the midpoint's sagitta h²/8R: order 2; the PN midpoint is O(h⁴) with exact normals and
    // O(h · normal error) = O(h³) with the area-weighted ones
    assert!((1.9..2.1).contains(&o_mid), "{o_mid}");
    assert!(o_pn > 2.7, "{o_pn}");
    assert!(o_exact > 3.7, "{o_exact}");
    // volume: O(h²) in every case (the old nodes' polyhedron), but the curved pass is the fine
    // mesh's error, about a quarter of the midpoint's (which keeps the coarse polyhedron's volume)
    for r in &rows {
        assert!(r[3] < 0.4 * r[1] && r[5] < 0.4 * r[1], "{r:?}");
    }
    for v in [v_mid, v_pn, v_exact] {
        assert!((1.9..2.1).contains(&v), "{v}");
    }
}

#[test]
fn local_refinement_is_conforming_and_keeps_its_angles() {
    let mut b = icosphere(4, 6000);
    let (v0, a0, nt0) = (volume(&b), min_angle(&b), b.nt);
    // three passes on a cap around +z, each marking the triangles whose centroid is above 0.7
    for pass in 0..3 {
        refine(&mut b, EdgeSplit::Midpoint, |_, c| {
            (c[0][2] + c[1][2] + c[2][2]) / 3.0 > 0.7
        })
        .unwrap();
        check_closed(&b);
        let a = min_angle(&b);
        println!(
            "pass {pass}: {} nodes, {} triangles, min angle {:.2}° (start {:.2}°)",
            b.nn,
            b.nt,
            a.to_degrees(),
            a0.to_degrees()
        );
        assert!(a >= 0.5 * a0, "Rivara's bound");
    }
    assert!(b.nt > 2 * nt0);
    assert!((volume(&b) / v0 - 1.0).abs() < 1e-13);
    for i in 0..b.nn {
        assert!((b.phi[i] - lin(&b.x[3 * i..3 * i + 3])).abs() < 1e-13);
    }
    // the cap is fine, the far side untouched: longest edge by region
    let (mut cap, mut far) = (0.0f64, 0.0f64);
    for c in b.tri[..3 * b.nt].chunks(3) {
        let p = [0, 1, 2].map(|m| node(&b, c[m] as usize));
        let h = (0..3)
            .map(|e| {
                (0..3)
                    .map(|k| (p[e][k] - p[(e + 1) % 3][k]).powi(2))
                    .sum::<f64>()
                    .sqrt()
            })
            .fold(0.0, f64::max);
        let z = (p[0][2] + p[1][2] + p[2][2]) / 3.0;
        if z > 0.9 {
            cap = cap.max(h);
        }
        if z < -0.2 {
            far = far.max(h);
        }
    }
    println!("longest edge: cap {cap:.4}, far side {far:.4}");
    // the 4T-LE partition keeps the median to the longest edge (≈ 0.87 h in an equilateral
    // parent), so a pass shrinks the longest edge by ≈ 0.6, three passes by ≈ 0.2
    assert!(cap < 0.3 * far);
    // the far side is untouched: the same nodes below z = −0.2 as before
    let ico = icosphere(4, 162);
    let below = |x: &[f64], n: usize| (0..n).filter(|&i| x[3 * i + 2] < -0.2).count();
    assert_eq!(below(&b.x, b.nn), below(&ico.x, ico.nn));
}

#[test]
fn capacity_shortfall_is_an_error_with_the_size_and_writes_nothing() {
    let full = {
        let mut b = icosphere(2, 1000);
        refine(&mut b, EdgeSplit::Midpoint, |t, _| t % 3 == 0).unwrap();
        (b.nn, b.nt)
    };
    let (nn0, nt0) = sphere_counts(SphereBase::Icosahedron, 2).unwrap();
    // nodes one short, then triangles one short
    for (cap_n, cap_t, needed) in [(full.0 - 1, 4 * full.1, 3 * full.0), (full.0, full.1 - 1, 3 * full.1)] {
        let mut b = icosphere(2, cap_n);
        b.tri.truncate(3 * cap_t);
        let before = (b.x.clone(), b.phi.clone(), b.tri.clone());
        match refine(&mut b, EdgeSplit::Midpoint, |t, _| t % 3 == 0) {
            Err(Error::WorkspaceTooSmall { needed: n, .. }) => assert_eq!(n, needed),
            other => panic!("{other:?}"),
        }
        assert_eq!((b.nn, b.nt), (nn0, nt0));
        assert!(before == (b.x.clone(), b.phi.clone(), b.tri.clone()));
    }
    // scratch too short, bad indices
    let mut b = icosphere(2, 1000);
    let (mut k, mut m) = (vec![0u64; 3 * b.nt - 1], vec![0u32; 3 * b.nt]);
    let r = refine_marked(
        &mut b.x,
        &mut b.phi,
        b.nn,
        &mut b.tri,
        b.nt,
        EdgeSplit::Midpoint,
        &mut k,
        &mut m,
        |_, _| true,
    );
    assert!(matches!(r, Err(Error::WorkspaceTooSmall { .. })));
    b.tri[0] = b.nn as u32;
    assert!(refine(&mut b, EdgeSplit::Midpoint, |_, _| true).is_err());
}
