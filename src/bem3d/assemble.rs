//! Meshes of flat triangles, influence blocks (points × panels), collocation matrices at the nodes,
//! the free term from the rigid-mode identity, and the exterior Dirichlet → Neumann solve.
//!
//! Boundary integral equation (collocation at the nodes `x_i`, linear elements, outward normal `n`
//! of the closed surface, water outside; Brebbia, Telles & Wrobel 1984, eq. 3.37 for the exterior
//! domain): `c(x_i) u(x_i) = Σ_j K_ij u_j − Σ_j S_ij q_j` with `q = ∂u/∂n`, `S_ij = Σ_T S_{T,j}(x_i)`
//! and `K_ij = Σ_T D_{T,j}(x_i)` summed over the panels `T` that hold node `j`. The exterior free
//! term follows from the rigid mode of the interior problem (u ≡ 1 inside: `Σ_j K_ij = −(1 − c_i)`),
//! `c_i = 1 + Σ_j K_ij`, which is the solid angle at the node over 4π and makes the discrete
//! operator exact for constants.

use super::panel::{influence_geom, Bem3dRules, PanelGeom};
use crate::bem::linalg::{lu_factor, lu_solve};
use crate::error::{Error, Result};

/// Smallest accepted ratio of a triangle's area to its longest edge squared (an equilateral one has
/// √3/4 ≈ 0.43): slivers below it make the shape-function gradients meaningless.
pub const MIN_ASPECT: f64 = 1e-12;

/// A closed or open surface of flat triangles: `vertices` 3 f64 per node [m], `triangles` 3 node
/// indices per triangle (counter-clockwise about the outward normal).
#[derive(Debug, Clone, Copy)]
pub struct Mesh<'a> {
    vertices: &'a [f64],
    triangles: &'a [u32],
}

impl<'a> Mesh<'a> {
    /// Checks the lengths (multiples of 3), the coordinates (finite), the indices (in range, three
    /// different nodes per triangle) and the shapes (area above [`MIN_ASPECT`] times the longest
    /// edge squared).
    pub fn new(vertices: &'a [f64], triangles: &'a [u32]) -> Result<Mesh<'a>> {
        if vertices.len() % 3 != 0 || vertices.is_empty() {
            return Err(Error::LengthMismatch {
                what: "vertices (3 per node)",
                expected: 3 * (vertices.len() / 3).max(1),
                got: vertices.len(),
            });
        }
        if triangles.len() % 3 != 0 || triangles.is_empty() {
            return Err(Error::LengthMismatch {
                what: "triangles (3 per triangle)",
                expected: 3 * (triangles.len() / 3).max(1),
                got: triangles.len(),
            });
        }
        if vertices.iter().any(|v| !v.is_finite()) {
            return Err(Error::NonFinite { what: "mesh vertices" });
        }
        let nn = vertices.len() / 3;
        for t in triangles.chunks_exact(3) {
            if t.iter().any(|&i| i as usize >= nn) {
                return Err(Error::InvalidParameter {
                    what: "triangle node index out of range",
                });
            }
            if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
                return Err(Error::InvalidParameter {
                    what: "triangle with a repeated node",
                });
            }
        }
        let mesh = Mesh { vertices, triangles };
        for t in 0..mesh.n_triangles() {
            let g = PanelGeom::new(&mesh.panel(t));
            if !(g.area > MIN_ASPECT * g.h2) {
                return Err(Error::InvalidParameter {
                    what: "degenerate triangle (area below 1e-12 of its longest edge squared)",
                });
            }
        }
        Ok(mesh)
    }

    /// Number of nodes.
    pub fn n_nodes(&self) -> usize {
        self.vertices.len() / 3
    }

    /// Number of triangles.
    pub fn n_triangles(&self) -> usize {
        self.triangles.len() / 3
    }

    /// Coordinates of node `i` [m].
    #[inline]
    pub fn node(&self, i: usize) -> [f64; 3] {
        [self.vertices[3 * i], self.vertices[3 * i + 1], self.vertices[3 * i + 2]]
    }

    /// Node indices of triangle `t`.
    #[inline]
    pub fn triangle(&self, t: usize) -> [usize; 3] {
        let s = &self.triangles[3 * t..3 * t + 3];
        [s[0] as usize, s[1] as usize, s[2] as usize]
    }

    /// Vertex coordinates of triangle `t` [m].
    #[inline]
    pub fn panel(&self, t: usize) -> [[f64; 3]; 3] {
        let [a, b, c] = self.triangle(t);
        [self.node(a), self.node(b), self.node(c)]
    }
}

/// Whether `x` is (bitwise) one of the panel's vertices: a collocation node on its own panel.
#[inline(always)]
fn is_vertex(x: &[f64; 3], a: &[[f64; 3]; 3]) -> bool {
    a.iter().any(|v| v == x)
}

fn check_len(what: &'static str, got: usize, expected: usize) -> Result<()> {
    if got != expected {
        return Err(Error::LengthMismatch { what, expected, got });
    }
    Ok(())
}

/// Influence block of every panel on every point: for point `p` (3 f64 each in `points` [m]) and
/// panel `t`, `slp[(p·T + t)·3 + j]` and `dlp[(p·T + t)·3 + j]` hold `S_{t,j}(x_p)`, `D_{t,j}(x_p)`
/// of the panel's vertex `j` (see [`super::panel`]). A point that is a vertex of a panel is treated
/// as lying in its plane. Lengths: `points` 3·P, `slp` and `dlp` 3·P·T; nothing written on error.
pub fn influence_block(
    points: &[f64],
    mesh: &Mesh<'_>,
    rules: &Bem3dRules,
    slp: &mut [f64],
    dlp: &mut [f64],
) -> Result<()> {
    rules.validate()?;
    if points.len() % 3 != 0 {
        return Err(Error::LengthMismatch {
            what: "points (3 per point)",
            expected: 3 * (points.len() / 3),
            got: points.len(),
        });
    }
    if points.iter().any(|v| !v.is_finite()) {
        return Err(Error::NonFinite { what: "points" });
    }
    let (np, nt) = (points.len() / 3, mesh.n_triangles());
    let len = np
        .checked_mul(nt)
        .and_then(|v| v.checked_mul(3))
        .ok_or(Error::OutOfRange {
            what: "points × panels",
            value: np as f64 * nt as f64,
            min: 0.0,
            max: usize::MAX as f64,
        })?;
    check_len("slp block", slp.len(), len)?;
    check_len("dlp block", dlp.len(), len)?;
    for t in 0..nt {
        let g = PanelGeom::new(&mesh.panel(t));
        for p in 0..np {
            let x = [points[3 * p], points[3 * p + 1], points[3 * p + 2]];
            let f = influence_geom(&x, &g, is_vertex(&x, &g.a), rules);
            let o = (p * nt + t) * 3;
            slp[o..o + 3].copy_from_slice(&f.slp);
            dlp[o..o + 3].copy_from_slice(&f.dlp);
        }
    }
    Ok(())
}

/// Rows handled together, so that each panel's geometry is computed once per block of rows.
const ROW_BLOCK: usize = 16;

/// Collocation rows `row0 .. row0 + R` of the nodal single-layer matrix `S` and double-layer
/// matrix `K` (row-major, `R × N`, N nodes; see the module doc); either output may be `None`.
/// Every entry is summed over the panels in panel order, so a caller may split the rows over threads
/// and get bit-identical matrices for any split. Nothing written on error.
pub fn assemble_rows(
    mesh: &Mesh<'_>,
    rules: &Bem3dRules,
    row0: usize,
    slp: Option<&mut [f64]>,
    dlp: Option<&mut [f64]>,
) -> Result<()> {
    rules.validate()?;
    let n = mesh.n_nodes();
    let len = slp.as_deref().or(dlp.as_deref()).map_or(0, |s| s.len());
    if len % n != 0 || row0 > n || len / n > n - row0 {
        return Err(Error::LengthMismatch {
            what: "matrix rows (a multiple of n_nodes, within the node count)",
            expected: (n - row0.min(n)).saturating_mul(n),
            got: len,
        });
    }
    if let (Some(s), Some(d)) = (slp.as_deref(), dlp.as_deref()) {
        check_len("dlp rows", d.len(), s.len())?;
    }
    let (mut slp, mut dlp) = (slp, dlp);
    if let Some(s) = slp.as_deref_mut() {
        s.fill(0.0);
    }
    if let Some(d) = dlp.as_deref_mut() {
        d.fill(0.0);
    }
    let rows = len / n;
    let mut b0 = 0;
    while b0 < rows {
        let b1 = (b0 + ROW_BLOCK).min(rows);
        for t in 0..mesh.n_triangles() {
            let idx = mesh.triangle(t);
            let g = PanelGeom::new(&mesh.panel(t));
            for r in b0..b1 {
                let x = mesh.node(row0 + r);
                let f = influence_geom(&x, &g, idx.contains(&(row0 + r)), rules);
                if let Some(s) = slp.as_deref_mut() {
                    for j in 0..3 {
                        s[r * n + idx[j]] += f.slp[j];
                    }
                }
                if let Some(d) = dlp.as_deref_mut() {
                    for j in 0..3 {
                        d[r * n + idx[j]] += f.dlp[j];
                    }
                }
            }
        }
        b0 = b1;
    }
    Ok(())
}

/// Exterior free term `c_i = 1 + Σ_j K_ij` from the full `N × N` double-layer matrix (the rigid-mode
/// identity; ½ at a smooth point, the exterior solid angle over 4π at a vertex) into `c` (length N).
pub fn exterior_free_term(dlp: &[f64], n: usize, c: &mut [f64]) -> Result<()> {
    check_len("dlp matrix", dlp.len(), square(n)?)?;
    check_len("free term", c.len(), n)?;
    for i in 0..n {
        c[i] = 1.0 + dlp[i * n..(i + 1) * n].iter().sum::<f64>();
    }
    Ok(())
}

/// Workspace (f64) of [`neumann_from_dirichlet`] for `n` nodes: the factored matrix, the pivots and
/// the right-hand side.
pub const fn solve_workspace_len(n: usize) -> usize {
    n.saturating_mul(n).saturating_add(n.saturating_mul(2))
}

/// `n²`, refused when it overflows.
fn square(n: usize) -> Result<usize> {
    n.checked_mul(n).ok_or(Error::OutOfRange {
        what: "n_nodes²",
        value: n as f64 * n as f64,
        min: 0.0,
        max: usize::MAX as f64,
    })
}

/// Solves the exterior Dirichlet problem: given the potential `u` at the nodes, the normal derivative
/// `q = ∂u/∂n` (outward normal) from `S q = (K − diag c) u`, `c` from [`exterior_free_term`],
/// by dense LU with partial pivoting ([`crate::bem::linalg`]). `slp` and `dlp` are the full `N × N`
/// matrices from [`assemble_rows`] (not modified); `ws` has [`solve_workspace_len`]`(N)` f64.
/// `q` is written only on success and only when finite.
pub fn neumann_from_dirichlet(
    slp: &[f64],
    dlp: &[f64],
    n: usize,
    u: &[f64],
    q: &mut [f64],
    ws: &mut [f64],
) -> Result<()> {
    let nn = square(n)?;
    check_len("slp matrix", slp.len(), nn)?;
    check_len("dlp matrix", dlp.len(), nn)?;
    check_len("u", u.len(), n)?;
    check_len("q", q.len(), n)?;
    if ws.len() < solve_workspace_len(n) {
        return Err(Error::WorkspaceTooSmall {
            needed: solve_workspace_len(n),
            got: ws.len(),
        });
    }
    if u.iter().any(|v| !v.is_finite()) {
        return Err(Error::NonFinite { what: "u" });
    }
    let (a, rest) = ws.split_at_mut(nn);
    let (piv, rest) = rest.split_at_mut(n);
    let b = &mut rest[..n];
    for i in 0..n {
        let row = &dlp[i * n..(i + 1) * n];
        let c = 1.0 + row.iter().sum::<f64>();
        b[i] = row.iter().zip(u).map(|(k, v)| k * v).sum::<f64>() - c * u[i];
    }
    a.copy_from_slice(slp);
    lu_factor(a, n, piv)?;
    lu_solve(a, n, piv, b);
    if b.iter().any(|v| !v.is_finite()) {
        return Err(Error::NonFinite { what: "dudn" });
    }
    q.copy_from_slice(b);
    Ok(())
}
