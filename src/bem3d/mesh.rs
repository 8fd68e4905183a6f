//! Sphere meshes of flat triangles on caller buffers: an icosahedron or an octahedron whose faces are
//! cut into `k²` triangles by a regular barycentric grid, every grid point projected radially onto
//! the sphere ("geodesic" spheres; Baumgardner & Frederickson 1985 for the icosahedral one).
//!
//! * icosphere: `20 k²` triangles, `10 k² + 2` nodes;
//! * octasphere: `8 k²` triangles, `4 k² + 2` nodes (k = 16: 2048 triangles, k = 32: 8192, the sizes
//!   of the bempp-cl comparison in docs/bem3d.md).
//!
//! Node numbering is deterministic and needs no hash table: the base vertices first, then the
//! `k − 1` interior points of each base edge (from its lower-numbered end), then the interior points
//! of each base face. Triangles are counter-clockwise seen from outside (outward normals).

use crate::error::{Error, Result};
use crate::math::sqrt;

/// The base polyhedron of a sphere mesh.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SphereBase {
    /// Regular icosahedron (20 faces): the most uniform triangles.
    Icosahedron = 0,
    /// Regular octahedron (8 faces): 8 k² triangles (bempp-cl's `regular_sphere` sizes).
    Octahedron = 1,
}

/// Largest number of divisions per base edge accepted (keeps node indices far inside `u32`).
pub const MAX_DIVISIONS: usize = 4096;

const PHI: f64 = 1.618_033_988_749_895; // golden ratio (1 + √5)/2

const ICO_V: [[f64; 3]; 12] = [
    [-1.0, PHI, 0.0],
    [1.0, PHI, 0.0],
    [-1.0, -PHI, 0.0],
    [1.0, -PHI, 0.0],
    [0.0, -1.0, PHI],
    [0.0, 1.0, PHI],
    [0.0, -1.0, -PHI],
    [0.0, 1.0, -PHI],
    [PHI, 0.0, -1.0],
    [PHI, 0.0, 1.0],
    [-PHI, 0.0, -1.0],
    [-PHI, 0.0, 1.0],
];

const ICO_F: [[usize; 3]; 20] = [
    [0, 11, 5],
    [0, 5, 1],
    [0, 1, 7],
    [0, 7, 10],
    [0, 10, 11],
    [1, 5, 9],
    [5, 11, 4],
    [11, 10, 2],
    [10, 7, 6],
    [7, 1, 8],
    [3, 9, 4],
    [3, 4, 2],
    [3, 2, 6],
    [3, 6, 8],
    [3, 8, 9],
    [4, 9, 5],
    [2, 4, 11],
    [6, 2, 10],
    [8, 6, 7],
    [9, 8, 1],
];

const OCT_V: [[f64; 3]; 6] = [
    [1.0, 0.0, 0.0],
    [-1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, -1.0, 0.0],
    [0.0, 0.0, 1.0],
    [0.0, 0.0, -1.0],
];

const OCT_F: [[usize; 3]; 8] = [
    [0, 2, 4],
    [2, 1, 4],
    [1, 3, 4],
    [3, 0, 4],
    [2, 0, 5],
    [1, 2, 5],
    [3, 1, 5],
    [0, 3, 5],
];

fn base(b: SphereBase) -> (&'static [[f64; 3]], &'static [[usize; 3]]) {
    match b {
        SphereBase::Icosahedron => (&ICO_V, &ICO_F),
        SphereBase::Octahedron => (&OCT_V, &OCT_F),
    }
}

/// Number of base edges (Euler: E = V + F − 2).
fn n_edges(b: SphereBase) -> usize {
    let (v, f) = base(b);
    v.len() + f.len() - 2
}

/// Index of the base edge {a, b} in the order the faces first meet their edges.
fn edge_index(faces: &[[usize; 3]], a: usize, b: usize) -> usize {
    let key = (a.min(b), a.max(b));
    let mut count = 0;
    for (fi, f) in faces.iter().enumerate() {
        for e in 0..3 {
            let (p, q) = (f[e], f[(e + 1) % 3]);
            let k = (p.min(q), p.max(q));
            // an edge is numbered by the first face that lists it
            let seen_before = faces[..fi]
                .iter()
                .any(|g| (0..3).any(|m| (g[m].min(g[(m + 1) % 3]), g[m].max(g[(m + 1) % 3])) == k));
            if seen_before {
                continue;
            }
            if k == key {
                return count;
            }
            count += 1;
        }
    }
    usize::MAX
}

/// Node and triangle counts of a sphere mesh with `k` divisions per base edge:
/// `(nodes, triangles)`. Errors when `k` is 0 or above [`MAX_DIVISIONS`].
pub fn sphere_counts(b: SphereBase, k: usize) -> Result<(usize, usize)> {
    if k == 0 || k > MAX_DIVISIONS {
        return Err(Error::OutOfRange {
            what: "divisions per base edge",
            value: k as f64,
            min: 1.0,
            max: MAX_DIVISIONS as f64,
        });
    }
    let (v, f) = base(b);
    let nodes = v.len() + n_edges(b) * (k - 1) + f.len() * (k - 1) * (k.saturating_sub(2)) / 2;
    Ok((nodes, f.len() * k * k))
}

/// Global node index of the grid point (i, j) of base face `fi` (barycentric weights
/// `(k − i − j, i, j) / k` on the face's vertices `f[0], f[1], f[2]`).
fn grid_node(b: SphereBase, k: usize, fi: usize, i: usize, j: usize) -> usize {
    let (v, faces) = base(b);
    let f = faces[fi];
    let l0 = k - i - j;
    let w = [l0, i, j];
    // a base vertex
    for m in 0..3 {
        if w[m] == k {
            return f[m];
        }
    }
    // on a base edge: exactly one weight is zero
    for m in 0..3 {
        if w[m] == 0 {
            let (p, q) = (f[(m + 1) % 3], f[(m + 2) % 3]);
            let wp = w[(m + 1) % 3]; // weight of p: steps from q towards p
            let e = edge_index(faces, p, q);
            // position counted from the lower-numbered end
            let pos = if p < q { k - wp } else { wp };
            return v.len() + e * (k - 1) + (pos - 1);
        }
    }
    // interior: rows i = 1..k−2, j = 1..k−1−i
    let per_face = (k - 1) * (k - 2) / 2;
    let mut off = 0;
    for ii in 1..i {
        off += k - 1 - ii;
    }
    v.len() + n_edges(b) * (k - 1) + fi * per_face + off + (j - 1)
}

/// Writes a sphere mesh of radius `radius` [m] centred at `centre` [m]: `vertices` (3 per node,
/// x y z) and `triangles` (3 node indices per triangle, counter-clockwise seen from outside), with
/// the lengths from [`sphere_counts`]. Writes nothing on error.
pub fn sphere_mesh(
    b: SphereBase,
    k: usize,
    radius: f64,
    centre: [f64; 3],
    vertices: &mut [f64],
    triangles: &mut [u32],
) -> Result<()> {
    let (nn, nt) = sphere_counts(b, k)?;
    crate::error::positive(radius, "sphere radius")?;
    for c in centre {
        crate::error::finite(c, "sphere centre")?;
    }
    if vertices.len() != 3 * nn {
        return Err(Error::LengthMismatch {
            what: "vertices",
            expected: 3 * nn,
            got: vertices.len(),
        });
    }
    if triangles.len() != 3 * nt {
        return Err(Error::LengthMismatch {
            what: "triangles",
            expected: 3 * nt,
            got: triangles.len(),
        });
    }
    let (v, faces) = base(b);
    let mut t = 0;
    for (fi, f) in faces.iter().enumerate() {
        for i in 0..=k {
            for j in 0..=k - i {
                let l0 = (k - i - j) as f64;
                let mut p = [0.0; 3];
                for d in 0..3 {
                    p[d] = l0 * v[f[0]][d] + i as f64 * v[f[1]][d] + j as f64 * v[f[2]][d];
                }
                let s = radius / sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
                let g = grid_node(b, k, fi, i, j);
                for d in 0..3 {
                    vertices[3 * g + d] = centre[d] + s * p[d];
                }
                // the two triangles of the grid cell with lower corner (i, j)
                if i + j < k {
                    let tri = [g, grid_node(b, k, fi, i + 1, j), grid_node(b, k, fi, i, j + 1)];
                    for m in 0..3 {
                        triangles[3 * t + m] = tri[m] as u32;
                    }
                    t += 1;
                }
                if i + j + 1 < k {
                    let tri = [
                        grid_node(b, k, fi, i + 1, j),
                        grid_node(b, k, fi, i + 1, j + 1),
                        grid_node(b, k, fi, i, j + 1),
                    ];
                    for m in 0..3 {
                        triangles[3 * t + m] = tri[m] as u32;
                    }
                    t += 1;
                }
            }
        }
    }
    debug_assert_eq!(t, nt);
    Ok(())
}

/// Writes an icosphere ([`sphere_mesh`] with [`SphereBase::Icosahedron`], `k` divisions) turned so
/// that its base vertex 5, `(0, 1, φ)/|·|`, lies along the unit vector `pole` and its mirror plane
/// `x = 0` (which holds that vertex) becomes the plane of `pole` and `in_plane` (any vector not
/// parallel to `pole`). The mesh is then mirror-symmetric about that plane, with a node on `pole`
/// and one on `−pole` (vertex 6 is antipodal to 5): the set-up of the 3-D bubble runs, whose
/// problems are symmetric about the plane of the wall normal and gravity and whose jet forms on
/// the wall's axis. Writes nothing on error.
pub fn oriented_icosphere(
    k: usize,
    radius: f64,
    centre: [f64; 3],
    pole: [f64; 3],
    in_plane: [f64; 3],
    vertices: &mut [f64],
    triangles: &mut [u32],
) -> Result<()> {
    let unit = |v: [f64; 3]| -> Option<[f64; 3]> {
        let l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        (l > 0.0 && l.is_finite()).then(|| v.map(|c| c / l))
    };
    let a = unit(pole).ok_or(Error::InvalidParameter {
        what: "icosphere pole must be a finite non-zero vector",
    })?;
    let d = in_plane[0] * a[0] + in_plane[1] * a[1] + in_plane[2] * a[2];
    let b = unit(core::array::from_fn(|i| in_plane[i] - d * a[i]))
        .filter(|_| in_plane.iter().all(|c| c.is_finite()))
        .ok_or(Error::InvalidParameter {
            what: "icosphere in-plane vector must be finite and not parallel to the pole",
        })?;
    let c = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    // the frame of the base mesh: vertex 5 (a0), the unit vector of x = 0 ⟂ it (b0), a0 × b0 = e_x
    for x in centre {
        crate::error::finite(x, "sphere centre")?;
    }
    let l = sqrt(1.0 + PHI * PHI);
    let (a0, b0) = ([0.0, 1.0 / l, PHI / l], [0.0, -PHI / l, 1.0 / l]);
    sphere_mesh(SphereBase::Icosahedron, k, radius, [0.0; 3], vertices, triangles)?;
    for v in vertices.chunks_mut(3) {
        let p = [v[0], v[1], v[2]];
        let (pa, pb, pc) = (
            p[0] * a0[0] + p[1] * a0[1] + p[2] * a0[2],
            p[0] * b0[0] + p[1] * b0[1] + p[2] * b0[2],
            p[0],
        );
        for i in 0..3 {
            v[i] = centre[i] + pa * a[i] + pb * b[i] + pc * c[i];
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Local refinement: conforming longest-edge bisection (Rivara 1984)
// ---------------------------------------------------------------------------------------------

/// Where the node that bisects an edge is placed ([`refine_marked`]).
#[derive(Debug, Clone, Copy)]
pub enum EdgeSplit<'a> {
    /// The edge midpoint: the refined polyhedron is the old one (same surface, same volume to
    /// round-off), φ linear along the edge is carried exactly.
    Midpoint,
    /// The midpoint of the cubic edge curve of the PN triangles (Vlachos, Peters, Boyd & Mitchell
    /// 2001, "Curved PN triangles", I3D, eq. 3: control points `(2a + b − ((b − a)·n_a) n_a)/3`),
    /// from unit node normals `normals` (3 per node, e.g. [`node_normals`]):
    /// `m = (a + b)/2 − (((b − a)·n_a) n_a + ((a − b)·n_b) n_b)/8`. On a sphere with exact normals the
    /// new node is off the sphere by O(h⁴) instead of the midpoint's h²/(8R).
    Curved(&'a [f64]),
}

/// Scratch length (entries of each of the two scratch slices) [`refine_marked`] needs for
/// `n_triangles` triangles: one per half-edge, `3 n_triangles`.
pub const fn refine_scratch_len(n_triangles: usize) -> usize {
    n_triangles.saturating_mul(3)
}

/// Area-weighted unit node normals (3 per node) of the first `n_tri` triangles of `tri` on the
/// first `n_nodes` nodes of `x` into `out[..3 n_nodes]` (a node in no triangle gets a zero normal).
pub fn node_normals(x: &[f64], n_nodes: usize, tri: &[u32], n_tri: usize, out: &mut [f64]) -> Result<()> {
    check_refine_mesh(x, n_nodes, tri, n_tri)?;
    if out.len() < 3 * n_nodes {
        return Err(Error::LengthMismatch {
            what: "node normals (3 per node)",
            expected: 3 * n_nodes,
            got: out.len(),
        });
    }
    let out = &mut out[..3 * n_nodes];
    out.fill(0.0);
    for t in tri[..3 * n_tri].chunks_exact(3) {
        let p = [0, 1, 2].map(|m| node3(x, t[m] as usize));
        let nn = cross3(sub3(p[1], p[0]), sub3(p[2], p[0])); // 2 A n
        for &i in t {
            for k in 0..3 {
                out[3 * i as usize + k] += nn[k];
            }
        }
    }
    for v in out.chunks_exact_mut(3) {
        let l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        if l > 0.0 {
            v.iter_mut().for_each(|c| *c /= l);
        }
    }
    Ok(())
}

#[inline]
fn node3(x: &[f64], i: usize) -> [f64; 3] {
    [x[3 * i], x[3 * i + 1], x[3 * i + 2]]
}

#[inline]
fn sub3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline]
fn dot3(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline]
fn cross3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn check_refine_mesh(x: &[f64], n_nodes: usize, tri: &[u32], n_tri: usize) -> Result<()> {
    if n_nodes.checked_mul(3).is_none_or(|l| l > x.len()) || n_tri.checked_mul(3).is_none_or(|l| l > tri.len()) {
        return Err(Error::LengthMismatch {
            what: "refinement mesh (x: 3 per node, tri: 3 per triangle, within the buffers)",
            expected: n_nodes.saturating_mul(3),
            got: x.len(),
        });
    }
    if n_nodes > u32::MAX as usize / 2 {
        return Err(Error::InvalidParameter {
            what: "refinement mesh: too many nodes for u32 indices",
        });
    }
    for t in tri[..3 * n_tri].chunks_exact(3) {
        if t.iter().any(|&i| i as usize >= n_nodes) || t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
            return Err(Error::InvalidParameter {
                what: "refinement mesh: node index out of range or repeated in a triangle",
            });
        }
    }
    Ok(())
}

/// Key of the undirected edge {a, b}.
#[inline]
fn edge_key(a: u32, b: u32) -> u64 {
    ((a.min(b) as u64) << 32) | a.max(b) as u64
}

/// No node on this edge yet / the edge is to be bisected (node not numbered yet).
const UNMARKED: u32 = u32::MAX;
const MARKED: u32 = u32::MAX - 1;

/// Index of the edge {a, b} in the sorted unique keys.
#[inline]
fn edge_id(keys: &[u64], a: u32, b: u32) -> usize {
    keys.binary_search(&edge_key(a, b)).unwrap_or(usize::MAX)
}

/// The local index `e` (edge from corner e to corner e + 1) of the longest edge of triangle `t`,
/// ties broken by the edge key so that the choice is the same however the triangle is numbered.
fn longest_edge(x: &[f64], t: &[u32]) -> usize {
    let mut best = (f64::NEG_INFINITY, 0u64, 0usize);
    for e in 0..3 {
        let (a, b) = (t[e], t[(e + 1) % 3]);
        let d = sub3(node3(x, a as usize), node3(x, b as usize));
        let cand = (dot3(d, d), edge_key(a, b), e);
        if cand.0 > best.0 || (cand.0 == best.0 && cand.1 > best.1) {
            best = cand;
        }
    }
    best.2
}

/// Conforming local refinement by longest-edge bisection (Rivara 1984, "Algorithms for refining
/// triangular grids suitable for adaptive and multigrid techniques", IJNME 20, the 2T/3T/4T-LE
/// partitions), one pass:
///
/// 1. every triangle `t` with `mark(t, corners)` has its three edges marked;
/// 2. closure: every triangle with a marked edge has its longest edge marked too, repeated until
///    nothing changes (longest-edge propagation; terminates, each pass marks at least one edge);
/// 3. each marked edge gets one new node ([`EdgeSplit`]), φ the mean of its end values (the linear
///    element on the edge);
/// 4. each triangle with marked edges is bisected at the midpoint `m` of its longest edge, and each
///    half whose other edge is marked is bisected again from `m` (1, 2, 3 marked edges → 2, 3, 4
///    triangles). Both triangles of an edge split it at the same node, so the mesh stays conforming,
///    closed and consistently oriented (each child keeps its parent's orientation); the smallest
///    angle of repeated longest-edge bisection stays above half the initial one (Rivara 1984).
///
/// The mesh is the first `n_nodes` nodes of `x` (3 per node) and `phi`, the first `n_tri`
/// triangles of `tri`; the buffers' spare capacity takes the new nodes (numbered after the old ones
/// in the order of their edge keys) and triangles (the first child of a triangle replaces it, the
/// others are appended). `keys` and `mids` are scratch of [`refine_scratch_len`] entries. Returns
/// the new `(n_nodes, n_tri)`. All or nothing: errors (with `WorkspaceTooSmall { needed, got }` in
/// elements of `x` (3 per node), `phi` or `tri` when the capacity runs out, `needed` the length
/// this pass needs) write nothing but the scratch.
#[allow(clippy::too_many_arguments)]
pub fn refine_marked(
    x: &mut [f64],
    phi: &mut [f64],
    n_nodes: usize,
    tri: &mut [u32],
    n_tri: usize,
    split: EdgeSplit<'_>,
    keys: &mut [u64],
    mids: &mut [u32],
    mut mark: impl FnMut(usize, &[[f64; 3]; 3]) -> bool,
) -> Result<(usize, usize)> {
    check_refine_mesh(x, n_nodes, tri, n_tri)?;
    let need = refine_scratch_len(n_tri);
    for got in [keys.len(), mids.len()] {
        if got < need {
            return Err(Error::WorkspaceTooSmall { needed: need, got });
        }
    }
    if phi.len() < n_nodes {
        return Err(Error::LengthMismatch {
            what: "refinement phi (1 per node)",
            expected: n_nodes,
            got: phi.len(),
        });
    }
    if let EdgeSplit::Curved(nrm) = split {
        if nrm.len() < 3 * n_nodes || nrm[..3 * n_nodes].iter().any(|v| !v.is_finite()) {
            return Err(Error::LengthMismatch {
                what: "refinement node normals (3 finite values per node)",
                expected: 3 * n_nodes,
                got: nrm.len(),
            });
        }
    }
    // the unique edges, sorted
    let t_old = &tri[..3 * n_tri];
    for (k, t) in t_old.chunks_exact(3).enumerate() {
        for e in 0..3 {
            keys[3 * k + e] = edge_key(t[e], t[(e + 1) % 3]);
        }
    }
    let keys = &mut keys[..need];
    keys.sort_unstable();
    let mut n_edges = 0;
    for i in 0..need {
        if i == 0 || keys[i] != keys[n_edges - 1] {
            keys[n_edges] = keys[i];
            n_edges += 1;
        }
    }
    let (keys, mids) = (&keys[..n_edges], &mut mids[..n_edges]);
    mids.fill(UNMARKED);
    mark_edges(x, t_old, keys, mids, &mut mark);
    // counts and capacity
    let n_new = mids.iter().filter(|&&m| m == MARKED).count();
    let mut t_new = n_tri;
    for t in t_old.chunks_exact(3) {
        t_new += (0..3)
            .filter(|&e| mids[edge_id(keys, t[e], t[(e + 1) % 3])] == MARKED)
            .count();
    }
    let nodes = n_nodes + n_new;
    if nodes > u32::MAX as usize / 2 {
        return Err(Error::InvalidParameter {
            what: "refinement: too many nodes for u32 indices",
        });
    }
    for (needed, got) in [(3 * nodes, x.len()), (nodes, phi.len()), (3 * t_new, tri.len())] {
        if needed > got {
            return Err(Error::WorkspaceTooSmall { needed, got });
        }
    }
    // new nodes (nothing fails from here on)
    let mut next = n_nodes;
    for (e, m) in mids.iter_mut().enumerate() {
        if *m != MARKED {
            continue;
        }
        let (a, b) = ((keys[e] >> 32) as usize, (keys[e] & 0xffff_ffff) as usize);
        let (pa, pb) = (node3(x, a), node3(x, b));
        let mut pm: [f64; 3] = core::array::from_fn(|k| 0.5 * (pa[k] + pb[k]));
        if let EdgeSplit::Curved(nrm) = split {
            let (na, nb) = (node3(nrm, a), node3(nrm, b));
            let (wa, wb) = (dot3(sub3(pb, pa), na), dot3(sub3(pa, pb), nb));
            for k in 0..3 {
                pm[k] -= (wa * na[k] + wb * nb[k]) / 8.0;
            }
        }
        x[3 * next..3 * next + 3].copy_from_slice(&pm);
        phi[next] = 0.5 * (phi[a] + phi[b]);
        *m = next as u32;
        next += 1;
    }
    // the partitions
    let mut tn = n_tri;
    for k in 0..n_tri {
        let t = [tri[3 * k], tri[3 * k + 1], tri[3 * k + 2]];
        let mid_of = |e: usize| mids[edge_id(keys, t[e], t[(e + 1) % 3])];
        if (0..3).all(|e| mid_of(e) == UNMARKED) {
            continue;
        }
        let l = longest_edge(x, &t);
        let (a, b, c) = (t[l], t[(l + 1) % 3], t[(l + 2) % 3]);
        let (m, p, q) = (mid_of(l), mid_of((l + 1) % 3), mid_of((l + 2) % 3));
        let mut put = |k_out: usize, v: [u32; 3]| tri[3 * k_out..3 * k_out + 3].copy_from_slice(&v);
        // (a, b, c) → (a, m, c) + (m, b, c); then b–c at p and c–a at q, each from m
        if q == UNMARKED {
            put(k, [a, m, c]);
        } else {
            put(k, [a, m, q]);
            put(tn, [m, c, q]);
            tn += 1;
        }
        if p == UNMARKED {
            put(tn, [m, b, c]);
            tn += 1;
        } else {
            put(tn, [m, b, p]);
            put(tn + 1, [m, p, c]);
            tn += 2;
        }
    }
    debug_assert_eq!((next, tn), (nodes, t_new));
    Ok((nodes, t_new))
}

/// Steps 1–2 of [`refine_marked`]: the user's marks and the longest-edge closure.
fn mark_edges(
    x: &[f64],
    t_old: &[u32],
    keys: &[u64],
    mids: &mut [u32],
    mark: &mut impl FnMut(usize, &[[f64; 3]; 3]) -> bool,
) {
    for (k, t) in t_old.chunks_exact(3).enumerate() {
        let corners = [0, 1, 2].map(|m| node3(x, t[m] as usize));
        if mark(k, &corners) {
            for e in 0..3 {
                mids[edge_id(keys, t[e], t[(e + 1) % 3])] = MARKED;
            }
        }
    }
    loop {
        let mut changed = false;
        for t in t_old.chunks_exact(3) {
            let ids = [0, 1, 2].map(|e| edge_id(keys, t[e], t[(e + 1) % 3]));
            if ids.iter().any(|&i| mids[i] == MARKED) {
                let l = ids[longest_edge(x, t)];
                if mids[l] != MARKED {
                    mids[l] = MARKED;
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(b: SphereBase, k: usize) {
        let (nn, nt) = sphere_counts(b, k).unwrap();
        let mut v = [0.0; 3 * 1000];
        let mut t = [0u32; 3 * 2000];
        sphere_mesh(b, k, 2.0, [1.0, 0.0, 0.0], &mut v[..3 * nn], &mut t[..3 * nt]).unwrap();
        // Euler characteristic, every node used, radius, orientation (outward), closed surface
        let edges_expected = nn + nt - 2;
        assert_eq!(3 * nt, 2 * edges_expected);
        let mut used = [false; 1000];
        let mut vol = 0.0;
        for tri in t[..3 * nt].chunks(3) {
            let p: [[f64; 3]; 3] = core::array::from_fn(|m| {
                let g = tri[m] as usize;
                used[g] = true;
                [v[3 * g] - 1.0, v[3 * g + 1], v[3 * g + 2]]
            });
            // signed volume of the tetrahedron (centre, p0, p1, p2): positive for outward triangles
            let c = [
                p[1][1] * p[2][2] - p[1][2] * p[2][1],
                p[1][2] * p[2][0] - p[1][0] * p[2][2],
                p[1][0] * p[2][1] - p[1][1] * p[2][0],
            ];
            let six_v = p[0][0] * c[0] + p[0][1] * c[1] + p[0][2] * c[2];
            assert!(six_v > 0.0);
            vol += six_v / 6.0;
        }
        assert!(used[..nn].iter().all(|&u| u));
        for g in 0..nn {
            let r = ((v[3 * g] - 1.0).powi(2) + v[3 * g + 1].powi(2) + v[3 * g + 2].powi(2)).sqrt();
            assert!((r - 2.0).abs() < 1e-14);
        }
        let exact = 4.0 / 3.0 * core::f64::consts::PI * 8.0;
        assert!(vol < exact && vol > 0.3 * exact);
        if k >= 4 {
            assert!(vol > 0.9 * exact, "k {k}: {vol} vs {exact}");
        }
        // closed and consistently oriented: each directed edge once, and its reverse once
        let tris = &t[..3 * nt];
        for a in tris.chunks(3) {
            for e in 0..3 {
                let (p, q) = (a[e], a[(e + 1) % 3]);
                let count = |x: u32, y: u32| {
                    tris.chunks(3)
                        .filter(|b| (0..3).any(|m| b[m] == x && b[(m + 1) % 3] == y))
                        .count()
                };
                assert_eq!((count(p, q), count(q, p)), (1, 1));
            }
        }
    }

    #[test]
    fn spheres_are_closed_outward_and_on_the_sphere() {
        for k in 1..6 {
            check(SphereBase::Icosahedron, k);
            check(SphereBase::Octahedron, k);
        }
        assert_eq!(sphere_counts(SphereBase::Octahedron, 16).unwrap(), (1026, 2048));
        assert_eq!(sphere_counts(SphereBase::Icosahedron, 4).unwrap(), (162, 320));
        assert!(sphere_counts(SphereBase::Octahedron, 0).is_err());
    }
}
