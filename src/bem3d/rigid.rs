//! Rigid structures as Neumann panels of their own beside the 3-D bubble (issue 14): a fixed,
//! **closed** triangulated surface (a sphere, a box, a cylinder with caps, several closed bodies in
//! one mesh) in the water, counter-clockwise seen from the water (normals into the water, the
//! bubble's convention), with `∂φ/∂n = 0` at its nodes and the plane wall's image acting on it
//! and on the bubble as in [`super::bubble`]. An open sheet (a plate of zero thickness) is not a
//! boundary this collocation can represent (its two faces coincide): panel a plate as a thin closed
//! box.
//!
//! **Mixed system** (the 3-D form of [`crate::bem::cylinder`]'s): nodes `b` on the bubble (φ known,
//! q = ∂φ/∂n unknown) and `r` on the structure (q = 0, φ unknown), one equation per node of both,
//! `c_i φ_i = Σ_j K_ij φ_j − Σ_j S_ij q_j` with `j` over all nodes and `G` including the wall
//! image; the unknowns moved to the left:
//!
//! ```text
//! Σ_{j∈b} S_ij q_j − Σ_{j∈r} (K_ij − c_i δ_ij) φ_j = Σ_{j∈b} (K_ij − c_i δ_ij) φ_j
//! ```
//!
//! an `N × N` system, `N = n_b + n_r`, solved by one dense LU ([`crate::bem::linalg`]); the solution
//! is `(q_b, φ_r)`. Free terms from the rigid mode of each closed surface, its direct part only
//! (`c_i = 1 + Σ_{j on i's surface} K⁰_ij`): the other closed surface and the wall image lie
//! outside it, where a closed double layer sums to 0.
//!
//! **Cache**: the structure's rows in its own columns, `−(K_rr − diag c_r)` (`n_r²`, with the
//! wall image), do not change in time and are assembled once by [`prepare`] into a caller buffer
//! of [`cache_len`]; its header records `n_r`, the triangle count and a 64-bit fingerprint (FNV-1a)
//! of the structure's coordinates, triangles and the wall, which [`RigidSurface::new`] checks, so a
//! stale cache is refused (`InvalidState`). Each evaluation then assembles only the blocks that
//! move: the bubble's rows against all panels and the structure's rows against the bubble's panels
//! (`(n_b + n_r) T_b + n_b T_r` panel integrals instead of `(n_b + n_r)(T_b + T_r)`).
//!
//! **Bubble integrals**: with `q = 0` on the structure, the kinetic energy of the water
//! `½ ∫|∇φ|² dV = −½ ∮_bubble φ q dS − ½ ∮_structure φ q dS` keeps only the bubble's integral, and
//! the energy balance of the stepper is unchanged (the fixed structure does no work). The Kelvin
//! impulse reported stays the bubble's `−∮_bubble φ n dS` (the structure, held fixed, takes up
//! the rest of the fluid's impulse).

use super::assemble::Mesh;
use super::bubble::Bubble3dParams;
use super::bubble::{volume_moments, ROW_BLOCK};
use super::panel::{dot, influence_geom, sub, Bem3dRules, PanelGeom};
use crate::bem::linalg::{lu_factor, lu_solve};
use crate::error::{Error, Result};

/// Header doubles of the structure cache: `n_r`, the triangle count, the fingerprint's two halves.
pub const CACHE_HEADER: usize = 4;

/// Length (f64) of the structure cache of [`prepare`] for `n_r` nodes, `None` on overflow.
pub const fn cache_len(n_r: usize) -> Option<usize> {
    match n_r.checked_mul(n_r) {
        Some(v) => v.checked_add(CACHE_HEADER),
        None => None,
    }
}

/// Workspace (f64) of the mixed solve for `n_b` bubble and `n_r` structure nodes: the `N²` matrix,
/// the pivots and the solution (`N = n_b + n_r`), `None` on overflow.
pub const fn mixed_workspace_len(n_b: usize, n_r: usize) -> Option<usize> {
    let n = match n_b.checked_add(n_r) {
        Some(n) => n,
        None => return None,
    };
    match n.checked_mul(n) {
        Some(nn) => nn.checked_add(2 * n),
        None => None,
    }
}

fn fnv(h: u64, bits: u64) -> u64 {
    let mut h = h;
    for k in 0..8 {
        h ^= (bits >> (8 * k)) & 0xff;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// FNV-1a over the structure's coordinates and triangles and the wall parameters.
fn fingerprint(p: &Bubble3dParams, vertices: &[f64], triangles: &[u32]) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for v in vertices {
        h = fnv(h, v.to_bits());
    }
    for &t in triangles {
        h = fnv(h, t as u64);
    }
    h = fnv(h, p.has_wall as u64);
    if p.has_wall != 0 {
        for c in p.wall_point.iter().chain(&p.wall_normal) {
            h = fnv(h, c.to_bits());
        }
    }
    h
}

fn header(n_r: usize, n_t: usize, fp: u64) -> [f64; CACHE_HEADER] {
    [n_r as f64, n_t as f64, (fp >> 32) as f64, (fp & 0xffff_ffff) as f64]
}

/// Reflection of `x` in the wall plane.
#[inline]
fn reflect(p: &Bubble3dParams, x: &[f64; 3]) -> [f64; 3] {
    let d = dot(&sub(x, &p.wall_point), &p.wall_normal);
    core::array::from_fn(|k| x[k] - 2.0 * d * p.wall_normal[k])
}

/// Every panel of `src` (direct and, with a wall, its image) at the points `point(r)` of the rows
/// `r0 .. r1`: `sink(r, node j of src, S, K, K⁰)` with the image included in `S`, `K` and `K⁰` the
/// direct double layer alone (for the free term). `own(r)`: the row's node index in `src`, when
/// the row is a node of `src` (the self panels).
fn panel_sweep(
    p: &Bubble3dParams,
    src: &Mesh<'_>,
    rows: (usize, usize),
    point: impl Fn(usize) -> [f64; 3],
    own: impl Fn(usize) -> Option<usize>,
    mut sink: impl FnMut(usize, usize, f64, f64, f64),
) {
    let rules = Bem3dRules::DEFAULT;
    for t in 0..src.n_triangles() {
        let idx = src.triangle(t);
        let g = PanelGeom::new(&src.panel(t));
        for r in rows.0..rows.1 {
            let x = point(r);
            let on = own(r).is_some_and(|i| idx.contains(&i));
            let f = influence_geom(&x, &g, on, &rules);
            let mut s = f.slp;
            let mut d = f.dlp;
            if p.has_wall != 0 {
                let fi = influence_geom(&reflect(p, &x), &g, false, &rules);
                for j in 0..3 {
                    s[j] += fi.slp[j];
                    d[j] += fi.dlp[j];
                }
            }
            for j in 0..3 {
                sink(r, idx[j], s[j], d[j], f.dlp[j]);
            }
        }
    }
}

/// Checks a structure mesh: valid ([`Mesh::new`]), closed volume positive (triangles
/// counter-clockwise seen from the water), every node in the water with a wall.
fn check_structure<'a>(p: &Bubble3dParams, vertices: &'a [f64], triangles: &'a [u32]) -> Result<Mesh<'a>> {
    let mesh = Mesh::new(vertices, triangles)?;
    let (v, _) = volume_moments(&mesh);
    if !(v > 0.0) {
        return Err(Error::NonPositive {
            what: "rigid structure volume (a closed surface, counter-clockwise seen from the water)",
            value: v,
        });
    }
    if p.has_wall != 0 {
        for i in 0..mesh.n_nodes() {
            let g = dot(&sub(&mesh.node(i), &p.wall_point), &p.wall_normal);
            if !(g > 0.0) {
                return Err(Error::InvalidParameter {
                    what: "rigid structure node on or behind the wall",
                });
            }
        }
    }
    Ok(mesh)
}

/// Distance from `x` to the triangle `a` (closest point by the Voronoi regions of the vertices,
/// edges and face; Ericson 2005, "Real-Time Collision Detection", §5.1.5).
fn point_triangle_distance(x: &[f64; 3], a: &[[f64; 3]; 3]) -> f64 {
    let ab = sub(&a[1], &a[0]);
    let ac = sub(&a[2], &a[0]);
    let ap = sub(x, &a[0]);
    let at = |u: f64, v: f64| -> [f64; 3] { core::array::from_fn(|k| a[0][k] + u * ab[k] + v * ac[k]) };
    let dist = |c: [f64; 3]| {
        let d = sub(x, &c);
        crate::math::sqrt(dot(&d, &d))
    };
    let (d1, d2) = (dot(&ab, &ap), dot(&ac, &ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return dist(a[0]);
    }
    let bp = sub(x, &a[1]);
    let (d3, d4) = (dot(&ab, &bp), dot(&ac, &bp));
    if d3 >= 0.0 && d4 <= d3 {
        return dist(a[1]);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return dist(at(d1 / (d1 - d3), 0.0));
    }
    let cp = sub(x, &a[2]);
    let (d5, d6) = (dot(&ab, &cp), dot(&ac, &cp));
    if d6 >= 0.0 && d5 <= d6 {
        return dist(a[2]);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return dist(at(0.0, d2 / (d2 - d6)));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        let bc = sub(&a[2], &a[1]);
        return dist(core::array::from_fn(|k| a[1][k] + w * bc[k]));
    }
    let denom = 1.0 / (va + vb + vc);
    dist(at(vb * denom, vc * denom))
}

/// Smallest distance from a node of the bubble to the structure's triangles: the film between
/// them ([`super::bubble`] fails with `FilmClosed` below `film_gap`, as for the wall).
pub fn structure_gap(bubble: &Mesh<'_>, rigid: &RigidSurface<'_>) -> f64 {
    let mut g = f64::MAX;
    for t in 0..rigid.mesh.n_triangles() {
        let a = rigid.mesh.panel(t);
        for i in 0..bubble.n_nodes() {
            g = g.min(point_triangle_distance(&bubble.node(i), &a));
        }
    }
    g
}

/// Assembles the constant block of a closed rigid structure (`vertices` 3 n_r f64, `triangles`
/// counter-clockwise seen from the water) with the wall of `p`: `−(K_rr − diag c_r)` into
/// `cache[CACHE_HEADER..]` and the header (module doc). `cache` has [`cache_len`]`(n_r)` f64.
/// Errors before anything is written: parameters, mesh, orientation (volume ≤ 0), a node on or
/// behind the wall, the cache length; should the block come out non-finite (not expected for a
/// valid mesh) the header is cleared, so the cache is refused rather than stale.
pub fn prepare(p: &Bubble3dParams, vertices: &[f64], triangles: &[u32], cache: &mut [f64]) -> Result<()> {
    p.validate()?;
    let mesh = check_structure(p, vertices, triangles)?;
    let nr = mesh.n_nodes();
    let need = cache_len(nr).ok_or(Error::OutOfRange {
        what: "rigid structure n_nodes²",
        value: nr as f64 * nr as f64,
        min: 0.0,
        max: usize::MAX as f64,
    })?;
    if cache.len() != need {
        return Err(Error::LengthMismatch {
            what: "rigid structure cache (n_r² + 4)",
            expected: need,
            got: cache.len(),
        });
    }
    let (head, block) = cache.split_at_mut(CACHE_HEADER);
    block.fill(0.0);
    let mut b0 = 0;
    while b0 < nr {
        let b1 = (b0 + ROW_BLOCK).min(nr);
        let mut csum = [0.0; ROW_BLOCK];
        panel_sweep(
            p,
            &mesh,
            (b0, b1),
            |r| mesh.node(r),
            Some,
            |r, j, _s, d, d0| {
                block[r * nr + j] -= d;
                csum[r - b0] += d0;
            },
        );
        for r in b0..b1 {
            block[r * nr + r] += 1.0 + csum[r - b0];
        }
        b0 = b1;
    }
    if !block.iter().all(|v| v.is_finite()) {
        head.fill(0.0);
        return Err(Error::NonFinite {
            what: "rigid structure block",
        });
    }
    head.copy_from_slice(&header(nr, mesh.n_triangles(), fingerprint(p, vertices, triangles)));
    Ok(())
}

/// A closed rigid structure with its prepared cache ([`prepare`]), as the 3-D bubble calls take it.
#[derive(Debug, Clone, Copy)]
pub struct RigidSurface<'a> {
    mesh: Mesh<'a>,
    block: &'a [f64],
    fp: u64,
}

impl<'a> RigidSurface<'a> {
    /// Views the structure and its cache; refuses (`InvalidState`) a cache that was not prepared
    /// for these coordinates, triangles and the wall of `p` (the header's fingerprint).
    pub fn new(p: &Bubble3dParams, vertices: &'a [f64], triangles: &'a [u32], cache: &'a [f64]) -> Result<Self> {
        let mesh = check_structure(p, vertices, triangles)?;
        let nr = mesh.n_nodes();
        let need = cache_len(nr).unwrap_or(usize::MAX);
        if cache.len() != need {
            return Err(Error::LengthMismatch {
                what: "rigid structure cache (n_r² + 4)",
                expected: need,
                got: cache.len(),
            });
        }
        let fp = fingerprint(p, vertices, triangles);
        if cache[..CACHE_HEADER] != header(nr, mesh.n_triangles(), fp) {
            return Err(Error::InvalidState {
                what: "rigid structure cache not prepared for this structure and wall (call prepare)",
            });
        }
        Ok(RigidSurface {
            mesh,
            block: &cache[CACHE_HEADER..],
            fp,
        })
    }

    /// Number of structure nodes.
    pub fn n_nodes(&self) -> usize {
        self.mesh.n_nodes()
    }

    /// The structure's mesh.
    pub fn mesh(&self) -> &Mesh<'a> {
        &self.mesh
    }

    /// The fingerprint of the structure and wall the cache was prepared for.
    pub fn fingerprint(&self) -> u64 {
        self.fp
    }
}

/// Assembles and solves the mixed system (module doc) for the bubble `bubble` with potential
/// `phi` (n_b) beside `rigid`: `a` (N²) and `piv` (N) scratch, the solution `(q_b, φ_r)` into `sol`
/// (N). Errors: a singular matrix, a non-finite solution.
pub(super) fn mixed_solve_into(
    p: &Bubble3dParams,
    bubble: &Mesh<'_>,
    phi: &[f64],
    rigid: &RigidSurface<'_>,
    a: &mut [f64],
    piv: &mut [f64],
    sol: &mut [f64],
) -> Result<()> {
    let (nb, nr) = (bubble.n_nodes(), rigid.n_nodes());
    let n = nb + nr;
    let a = &mut a[..n * n];
    let (piv, sol) = (&mut piv[..n], &mut sol[..n]);
    a.fill(0.0);
    sol.fill(0.0);
    let node = |r: usize| {
        if r < nb {
            bubble.node(r)
        } else {
            rigid.mesh.node(r - nb)
        }
    };
    let mut b0 = 0;
    while b0 < n {
        let b1 = (b0 + ROW_BLOCK).min(n);
        let mut csum = [0.0; ROW_BLOCK];
        panel_sweep(
            p,
            bubble,
            (b0, b1),
            node,
            |r| (r < nb).then_some(r),
            |r, j, s, d, d0| {
                a[r * n + j] += s;
                sol[r] += d * phi[j];
                csum[r - b0] += d0;
            },
        );
        let bubble_rows = (b0, b1.min(nb));
        if bubble_rows.0 < bubble_rows.1 {
            panel_sweep(
                p,
                &rigid.mesh,
                bubble_rows,
                node,
                |_| None,
                |r, j, _s, d, _d0| a[r * n + nb + j] -= d,
            );
        }
        for r in b0..b1 {
            if r < nb {
                sol[r] -= (1.0 + csum[r - b0]) * phi[r];
            } else {
                let i = r - nb;
                a[r * n + nb..(r + 1) * n].copy_from_slice(&rigid.block[i * nr..(i + 1) * nr]);
            }
        }
        b0 = b1;
    }
    lu_factor(a, n, piv)?;
    lu_solve(a, n, piv, sol);
    if !sol.iter().all(|v| v.is_finite()) {
        return Err(Error::NonFinite {
            what: "mixed bubble / structure solution",
        });
    }
    Ok(())
}

/// The mixed solve on its own: the bubble surface (`x` 3 n_b, `tri`, water outside) with the
/// Dirichlet data `phi` (n_b) beside the structure `rigid` (∂φ/∂n = 0), the wall of `p`:
/// `q_b = ∂φ/∂n` on the bubble (n_b) and `phi_r = φ` on the structure (n_r), written only on
/// success; `ws` has [`mixed_workspace_len`]`(n_b, n_r)` f64.
#[allow(clippy::too_many_arguments)]
pub fn mixed_solve(
    p: &Bubble3dParams,
    tri: &[u32],
    x: &[f64],
    phi: &[f64],
    rigid: &RigidSurface<'_>,
    q_b: &mut [f64],
    phi_r: &mut [f64],
    ws: &mut [f64],
) -> Result<()> {
    p.validate()?;
    let mesh = Mesh::new(x, tri)?;
    let (nb, nr) = (mesh.n_nodes(), rigid.n_nodes());
    if phi.len() != nb || q_b.len() != nb || phi_r.len() != nr {
        return Err(Error::LengthMismatch {
            what: "mixed solve arrays (phi, q_b: n_b; phi_r: n_r)",
            expected: nb,
            got: phi.len(),
        });
    }
    if !phi.iter().all(|v| v.is_finite()) {
        return Err(Error::NonFinite { what: "phi" });
    }
    let need = mixed_workspace_len(nb, nr).unwrap_or(usize::MAX);
    if ws.len() < need {
        return Err(Error::WorkspaceTooSmall {
            needed: need,
            got: ws.len(),
        });
    }
    let n = nb + nr;
    let (a, rest) = ws.split_at_mut(n * n);
    let (piv, rest) = rest.split_at_mut(n);
    let sol = &mut rest[..n];
    mixed_solve_into(p, &mesh, phi, rigid, a, piv, sol)?;
    q_b.copy_from_slice(&sol[..nb]);
    phi_r.copy_from_slice(&sol[nb..]);
    Ok(())
}

/// Exterior Neumann problem on a closed structure alone (with the wall of `p`): the potential
/// `phi` (n) at the nodes of the field outside (decaying at infinity) with the normal derivative
/// `q` (n, into the water), from `(K − diag c) φ = S q`; `ws` has `n² + 2n` f64 (the
/// [`mixed_workspace_len`]`(0, n)`). `phi` written only on success.
pub fn neumann_solve(
    p: &Bubble3dParams,
    vertices: &[f64],
    triangles: &[u32],
    q: &[f64],
    phi: &mut [f64],
    ws: &mut [f64],
) -> Result<()> {
    p.validate()?;
    let mesh = check_structure(p, vertices, triangles)?;
    let n = mesh.n_nodes();
    if q.len() != n || phi.len() != n {
        return Err(Error::LengthMismatch {
            what: "Neumann solve arrays (q, phi: n)",
            expected: n,
            got: q.len(),
        });
    }
    if !q.iter().all(|v| v.is_finite()) {
        return Err(Error::NonFinite { what: "q" });
    }
    let need = mixed_workspace_len(0, n).unwrap_or(usize::MAX);
    if ws.len() < need {
        return Err(Error::WorkspaceTooSmall {
            needed: need,
            got: ws.len(),
        });
    }
    let (a, rest) = ws.split_at_mut(n * n);
    let (piv, rest) = rest.split_at_mut(n);
    let b = &mut rest[..n];
    a.fill(0.0);
    b.fill(0.0);
    let mut b0 = 0;
    while b0 < n {
        let b1 = (b0 + ROW_BLOCK).min(n);
        let mut csum = [0.0; ROW_BLOCK];
        panel_sweep(
            p,
            &mesh,
            (b0, b1),
            |r| mesh.node(r),
            Some,
            |r, j, s, d, d0| {
                a[r * n + j] += d;
                b[r] += s * q[j];
                csum[r - b0] += d0;
            },
        );
        for r in b0..b1 {
            a[r * n + r] -= 1.0 + csum[r - b0];
        }
        b0 = b1;
    }
    lu_factor(a, n, piv)?;
    lu_solve(a, n, piv, b);
    if !b.iter().all(|v| v.is_finite()) {
        return Err(Error::NonFinite {
            what: "Neumann solution",
        });
    }
    phi.copy_from_slice(b);
    Ok(())
}
