//! C ABI for the `bem3d` module: the panel integrals of a 3-D Laplace BEM on flat triangles with
//! linear elements (a point against a panel, a points × panels block, collocation rows at the
//! nodes), sphere meshes and the exterior Dirichlet → Neumann solve, for a host that builds its own
//! BEM.
//!
//! A mesh crosses as `vertices` (3 doubles per node, x y z [m]) and `triangles` (3 `uint32_t` node
//! indices per triangle, counter-clockwise about the outward normal). Matrices are row-major
//! doubles. To keep every result finite the C ABI accepts coordinates of magnitude up to
//! [`MAX_COORD`] and triangles whose longest edge is at least [`MIN_EDGE`]; the core also rejects
//! slivers (area below `1e-12` of the longest edge squared).
//!
//! ```c
//! UndexBem3dRules rules; undex_bem3d_rules_default(&rules);
//! size_t nn, nt; undex_bem3d_sphere_counts(UNDEX_SPHERE_BASE_OCTAHEDRON, 16, &nn, &nt);
//! undex_bem3d_sphere_mesh(UNDEX_SPHERE_BASE_OCTAHEDRON, 16, 1.0, centre, v, nn, t, nt);
//! undex_bem3d_assemble_rows(v, nn, t, nt, &rules, 0, nn, S, K, nn * nn);   // or row blocks per thread
//! undex_bem3d_neumann_from_dirichlet(S, K, nn, u, q, ws, ws_len);
//! ```
//!
//! The 3-D bubble dynamics (`undex::bem3d::bubble`, nondimensional as the axisymmetric BEM):
//!
//! ```c
//! UndexBubble3dParams p; undex_bem3d_bubble_params_benchmark(100.0, 1.4, v_ref, &p);
//! size_t wl; undex_bem3d_bubble_workspace_len(nn, &wl);            // nn² + 48 nn doubles
//! UndexBubble3dState st;
//! undex_bem3d_bubble_start(&p, t, nt, r0, centre, 0.0, v, phi, nn, ws, wl, &st);  // v: a sphere mesh
//! while (...) undex_bem3d_bubble_step(&p, &st, t, nt, v, phi, nn, ws, wl);
//! UndexBubble3dDiagnostics d; undex_bem3d_bubble_diagnostics(&st, &d);
//! ```
//!
//! The flow at the host's points (φ, velocity, ∂φ/∂t, pressure in SI; `undex::bem3d::field`), and
//! the surface motion of the current state:
//!
//! ```c
//! size_t fl; undex_bem3d_field_workspace_len(nn, m, &fl);           // nn² + 55 nn + 6 m doubles
//! UndexField3dSample out[m];                                          // points: 3 m doubles [m]
//! undex_bem3d_field(&p, &scaling, t, nt, v, phi, nn, m, points, out, fws, fl);
//! undex_bem3d_bubble_normal_derivative(&st, ws, wl, q, nn);          // after start / refresh / step
//! undex_bem3d_bubble_node_rates(&st, ws, wl, velocity, dphidt, nn);
//! ```
//!
//! Every function checks its pointers, lengths and size products, refuses overlapping outputs
//! (`UNDEX_STATUS_OVERLAP`), returns a status and writes its outputs only on success.

// `!(x > y)` is deliberate: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::{disjoint, guard, in_ref, mul, out_mut, slice_mut, slice_ref, Buf};
use crate::bem::BemScaling;
use crate::bem3d::bubble::{
    node_rates, normal_derivative, refine_at_wall, refresh_rigid as bubble_refresh, rigid_potential,
    start_rigid as bubble_start, step_rigid as bubble_step, workspace_len as bubble_workspace_len, workspace_len_rigid,
};
use crate::bem3d::field::{
    field_at_si, field_at_si_rigid, field_workspace_len, field_workspace_len_rigid, flow_workspace_len_rigid,
    influence_gradient, rigid_load_si, surface_blocks, Field3dSample, PanelGradient,
};
use crate::bem3d::mesh::refine_scratch_len;
use crate::bem3d::rigid::{cache_len as rigid_cache_len, prepare as rigid_prepare};
use crate::bem3d::{
    assemble_rows, influence, influence_block, neumann_from_dirichlet, solve_workspace_len, sphere_counts, sphere_mesh,
    Bem3dRules, Bubble3dDiagnostics, Bubble3dParams, Bubble3dState, Mesh, PanelInfluence, SphereBase,
};
use crate::bem3d::{RigidSurface, WallRefine};
use crate::error::{Error, Result};
use crate::Status;

/// Largest coordinate magnitude accepted [m] (keeps every product in the integrals finite).
pub const MAX_COORD: f64 = 1e50;
/// Shortest accepted longest edge of a triangle [m].
pub const MIN_EDGE: f64 = 1e-50;
/// Largest node or triangle count accepted (indices are `uint32_t`).
const MAX_COUNT: usize = u32::MAX as usize;

fn check_coords(v: &[f64], what: &'static str) -> Result<()> {
    for &x in v {
        if !x.is_finite() {
            return Err(Error::NonFinite { what });
        }
        if !(crate::math::abs(x) <= MAX_COORD) {
            return Err(Error::OutOfRange {
                what,
                value: x,
                min: -MAX_COORD,
                max: MAX_COORD,
            });
        }
    }
    Ok(())
}

fn check_count(n: usize, what: &'static str) -> Result<()> {
    if n == 0 || n > MAX_COUNT {
        return Err(Error::OutOfRange {
            what,
            value: n as f64,
            min: 1.0,
            max: MAX_COUNT as f64,
        });
    }
    Ok(())
}

/// The panel's longest edge must be at least [`MIN_EDGE`].
fn check_panel(a: &[[f64; 3]; 3]) -> Result<()> {
    let g = crate::bem3d::PanelGeom::new(a);
    if !(g.h2 >= MIN_EDGE * MIN_EDGE) || !(g.area > crate::bem3d::MIN_ASPECT * g.h2) {
        return Err(Error::InvalidParameter {
            what: "degenerate panel (edge below MIN_EDGE or a sliver)",
        });
    }
    Ok(())
}

/// Views and checks a mesh: counts, coordinates and every triangle.
///
/// # Safety
/// `vertices` must point to `3 n_nodes` readable doubles, `triangles` to `3 n_triangles` readable
/// `uint32_t`.
unsafe fn mesh_view<'a>(
    vertices: *const f64,
    n_nodes: usize,
    triangles: *const u32,
    n_triangles: usize,
) -> Result<Mesh<'a>> {
    check_count(n_nodes, "n_nodes")?;
    check_count(n_triangles, "n_triangles")?;
    // SAFETY: caller contract; lengths are checked products.
    let v = unsafe { slice_ref(vertices, mul(3, n_nodes, "3 n_nodes")?, "vertices") }?;
    let t = unsafe { slice_ref(triangles, mul(3, n_triangles, "3 n_triangles")?, "triangles") }?;
    check_coords(v, "vertices")?;
    let mesh = Mesh::new(v, t)?;
    for j in 0..mesh.n_triangles() {
        check_panel(&mesh.panel(j))?;
    }
    Ok(mesh)
}

/// The checks every mesh call shares: the output length (`outs`: the two output pointers, their
/// length, the length the call needs and its description), the outputs overlap neither each other
/// nor the mesh, the rules or the `extra` input; then the mesh (see [`mesh_view`]) and the rules are
/// viewed.
///
/// # Safety
/// As [`mesh_view`]; `rules` must be NULL or point to a readable `UndexBem3dRules`.
unsafe fn mesh_call<'a>(
    mesh: (*const f64, usize, *const u32, usize),
    rules: *const Bem3dRules,
    extra: Buf,
    outs: (*mut f64, *mut f64, usize, usize, &'static str),
) -> Result<(Mesh<'a>, &'a Bem3dRules)> {
    let (vertices, n_nodes, triangles, n_triangles) = mesh;
    let (slp_out, dlp_out, out_len, want, what) = outs;
    if out_len != want {
        return Err(Error::LengthMismatch {
            what,
            expected: want,
            got: out_len,
        });
    }
    disjoint(
        &[&[
            extra,
            Buf::of("vertices", vertices, n_nodes.saturating_mul(3)),
            Buf::of("triangles", triangles, n_triangles.saturating_mul(3)),
            Buf::of("rules", rules, 1),
        ]],
        &[&[
            Buf::of("slp_out", slp_out, out_len),
            Buf::of("dlp_out", dlp_out, out_len),
        ]],
    )?;
    // SAFETY: caller contract.
    let m = unsafe { mesh_view(vertices, n_nodes, triangles, n_triangles) }?;
    let r = unsafe { in_ref(rules, "rules") }?;
    Ok((m, r))
}

fn all_finite(x: &[f64]) -> Result<()> {
    if x.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(Error::NonFinite { what: "bem3d result" })
    }
}

/// Writes the default quadrature switch (exact integrals within 2 panel sizes, the 7-point rule to 6,
/// the 3-point rule beyond).
///
/// # Safety
/// `out` must be NULL or point to a writable `UndexBem3dRules`.
#[no_mangle]
pub unsafe extern "C" fn undex_bem3d_rules_default(out: *mut Bem3dRules) -> Status {
    // SAFETY: caller contract.
    guard(|| {
        *unsafe { out_mut(out, "out") }? = Bem3dRules::DEFAULT;
        Ok(())
    })
}

/// Single- and double-layer coefficients of one panel (`vertices`: 9 doubles, three points
/// counter-clockwise about its normal) at the point `x` (3 doubles): `out->slp[j]` =
/// ∫ N_j/(4πR) dA [m], `out->dlp[j]` = ∫ N_j ∂(1/(4πR))/∂n_y dA, j the panel's vertex. `x_in_plane`
/// (0/1) declares `x` a vertex of the panel (a collocation node on its own panel): then the double
/// layer is 0 and the single layer the exact self integral. `rules` selects exact formulas or Gauss
/// rules by distance (`undex_bem3d_rules_default`).
///
/// # Safety
/// `x` must point to 3 readable doubles, `vertices` to 9, `rules` to a readable `UndexBem3dRules`,
/// `out` to a writable `UndexPanelInfluence`.
#[no_mangle]
pub unsafe extern "C" fn undex_bem3d_panel_influence(
    x: *const f64,
    vertices: *const f64,
    x_in_plane: u32,
    rules: *const Bem3dRules,
    out: *mut PanelInfluence,
) -> Status {
    guard(|| {
        disjoint(
            &[&[
                Buf::of("x", x, 3),
                Buf::of("vertices", vertices, 9),
                Buf::of("rules", rules, 1),
            ]],
            &[&[Buf::of("out", out, 1)]],
        )?;
        // SAFETY: caller contract; checked disjoint above.
        let xs = unsafe { slice_ref(x, 3, "x") }?;
        let vs = unsafe { slice_ref(vertices, 9, "vertices") }?;
        let rules = unsafe { in_ref(rules, "rules") }?;
        let out = unsafe { out_mut(out, "out") }?;
        if x_in_plane > 1 {
            return Err(Error::InvalidParameter {
                what: "x_in_plane (0 or 1)",
            });
        }
        rules.validate()?;
        check_coords(xs, "x")?;
        check_coords(vs, "vertices")?;
        let a = [[vs[0], vs[1], vs[2]], [vs[3], vs[4], vs[5]], [vs[6], vs[7], vs[8]]];
        check_panel(&a)?;
        let f = influence(&[xs[0], xs[1], xs[2]], &a, x_in_plane == 1, rules);
        all_finite(&f.slp)?;
        all_finite(&f.dlp)?;
        *out = f;
        Ok(())
    })
}

/// Influence block of every panel of a mesh on every point: `slp_out[(p·T + t)·3 + j]` and
/// `dlp_out[...]` for point `p` (`points`: 3 doubles each), panel `t`, its vertex `j`; `out_len`
/// must equal `3 · n_points · n_triangles`. A point that equals a vertex of a panel is treated as
/// lying on it (self integral).
///
/// # Safety
/// `points` must point to `3 n_points` readable doubles, the mesh as in the module doc, `rules`
/// readable, `slp_out` and `dlp_out` to `out_len` writable doubles each.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn undex_bem3d_influence_block(
    points: *const f64,
    n_points: usize,
    vertices: *const f64,
    n_nodes: usize,
    triangles: *const u32,
    n_triangles: usize,
    rules: *const Bem3dRules,
    slp_out: *mut f64,
    dlp_out: *mut f64,
    out_len: usize,
) -> Status {
    guard(|| {
        check_count(n_points, "n_points")?;
        let np3 = mul(3, n_points, "3 n_points")?;
        let want = mul(np3, n_triangles, "3 n_points n_triangles")?;
        let outs = (slp_out, dlp_out, out_len, want, "out_len (3 n_points n_triangles)");
        // SAFETY: caller contract.
        let (mesh, rules) = unsafe {
            mesh_call(
                (vertices, n_nodes, triangles, n_triangles),
                rules,
                Buf::of("points", points, np3),
                outs,
            )
        }?;
        // SAFETY: caller contract; checked disjoint from the outputs by mesh_call.
        let pts = unsafe { slice_ref(points, np3, "points") }?;
        check_coords(pts, "points")?;
        let s = unsafe { slice_mut(slp_out, out_len, "slp_out") }?;
        let d = unsafe { slice_mut(dlp_out, out_len, "dlp_out") }?;
        // every input is checked before the first write, and bounded inputs give finite results
        influence_block(pts, &mesh, rules, s, d)
    })
}

/// Collocation rows `row0 .. row0 + n_rows` of the nodal single-layer matrix S and double-layer
/// matrix K (row-major `n_rows × n_nodes`, `out_len = n_rows · n_nodes`); either output may be
/// NULL (not assembled), not both. Rows are independent: a host may give row blocks to threads and
/// gets bit-identical matrices for any split. The exterior free term is `c_i = 1 + Σ_j K_ij`.
///
/// # Safety
/// The mesh as in the module doc, `rules` readable, `slp_out` / `dlp_out` NULL or pointing to
/// `out_len` writable doubles.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn undex_bem3d_assemble_rows(
    vertices: *const f64,
    n_nodes: usize,
    triangles: *const u32,
    n_triangles: usize,
    rules: *const Bem3dRules,
    row0: usize,
    n_rows: usize,
    slp_out: *mut f64,
    dlp_out: *mut f64,
    out_len: usize,
) -> Status {
    guard(|| {
        if slp_out.is_null() && dlp_out.is_null() {
            return Err(Error::NullPointer {
                what: "slp_out and dlp_out (one may be NULL, not both)",
            });
        }
        if n_rows == 0 || row0 >= n_nodes || n_rows > n_nodes - row0 {
            return Err(Error::OutOfRange {
                what: "rows row0 .. row0 + n_rows within the nodes",
                value: row0 as f64 + n_rows as f64,
                min: 1.0,
                max: n_nodes as f64,
            });
        }
        let want = mul(n_rows, n_nodes, "n_rows n_nodes")?;
        let outs = (slp_out, dlp_out, out_len, want, "out_len (n_rows n_nodes)");
        // SAFETY: caller contract.
        let (mesh, rules) = unsafe {
            mesh_call(
                (vertices, n_nodes, triangles, n_triangles),
                rules,
                Buf::of("none", core::ptr::null::<f64>(), 0),
                outs,
            )
        }?;
        // SAFETY: caller contract; the outputs are checked disjoint from the inputs by mesh_call.
        let s = if slp_out.is_null() {
            None
        } else {
            Some(unsafe { slice_mut(slp_out, out_len, "slp_out") }?)
        };
        let d = if dlp_out.is_null() {
            None
        } else {
            Some(unsafe { slice_mut(dlp_out, out_len, "dlp_out") }?)
        };
        assemble_rows(&mesh, rules, row0, s, d)
    })
}

/// Writes the workspace length (doubles) of [`undex_bem3d_neumann_from_dirichlet`] for `n_nodes`
/// nodes (`n² + 2n`).
///
/// # Safety
/// `out_len` must be NULL or point to a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn undex_bem3d_solve_workspace_len(n_nodes: usize, out_len: *mut usize) -> Status {
    guard(|| {
        check_count(n_nodes, "n_nodes")?;
        let nn = mul(n_nodes, n_nodes, "n_nodes²")?;
        let len = super::add(nn, mul(2, n_nodes, "2 n_nodes")?, "workspace")?;
        debug_assert_eq!(len, solve_workspace_len(n_nodes));
        // SAFETY: caller contract.
        *unsafe { out_mut(out_len, "out_len") }? = len;
        Ok(())
    })
}

/// Exterior Dirichlet → Neumann: from the full `n × n` matrices S and K (`undex_bem3d_assemble_rows`)
/// and the potential `u` at the nodes, the normal derivative `q` (outward normal) of
/// `S q = (K − diag c) u`, `c_i = 1 + Σ_j K_ij`, by dense LU with partial pivoting in `ws`
/// (`undex_bem3d_solve_workspace_len`). `q` is written only on success and only when finite;
/// `UNDEX_STATUS_SINGULAR_MATRIX` for a singular S.
///
/// # Safety
/// `slp` and `dlp` must point to `n_nodes²` readable doubles, `u` to `n_nodes`, `q_out` to
/// `n_nodes` writable doubles, `ws` to `ws_len` writable doubles.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn undex_bem3d_neumann_from_dirichlet(
    slp: *const f64,
    dlp: *const f64,
    n_nodes: usize,
    u: *const f64,
    q_out: *mut f64,
    ws: *mut f64,
    ws_len: usize,
) -> Status {
    guard(|| {
        check_count(n_nodes, "n_nodes")?;
        let nn = mul(n_nodes, n_nodes, "n_nodes²")?;
        disjoint(
            &[&[
                Buf::of("slp", slp, nn),
                Buf::of("dlp", dlp, nn),
                Buf::of("u", u, n_nodes),
            ]],
            &[&[Buf::of("q_out", q_out, n_nodes), Buf::of("ws", ws, ws_len)]],
        )?;
        // SAFETY: caller contract; checked disjoint above.
        let s = unsafe { slice_ref(slp, nn, "slp") }?;
        let k = unsafe { slice_ref(dlp, nn, "dlp") }?;
        let u = unsafe { slice_ref(u, n_nodes, "u") }?;
        let q = unsafe { slice_mut(q_out, n_nodes, "q_out") }?;
        let ws = unsafe { slice_mut(ws, ws_len, "ws") }?;
        all_finite(s)?;
        all_finite(k)?;
        neumann_from_dirichlet(s, k, n_nodes, u, q, ws)
    })
}

fn sphere_base(base: u32) -> Result<SphereBase> {
    match base {
        0 => Ok(SphereBase::Icosahedron),
        1 => Ok(SphereBase::Octahedron),
        _ => Err(Error::InvalidParameter {
            what: "sphere base (UNDEX_SPHERE_BASE_ICOSAHEDRON or _OCTAHEDRON)",
        }),
    }
}

/// Node and triangle counts of a sphere mesh (`base`: an `UndexSphereBase` code) with `k`
/// divisions per base edge.
///
/// # Safety
/// `out_nodes`, `out_triangles` must be NULL or point to writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn undex_bem3d_sphere_counts(
    base: u32,
    k: usize,
    out_nodes: *mut usize,
    out_triangles: *mut usize,
) -> Status {
    guard(|| {
        disjoint(
            &[],
            &[&[
                Buf::of("out_nodes", out_nodes, 1),
                Buf::of("out_triangles", out_triangles, 1),
            ]],
        )?;
        let (nn, nt) = sphere_counts(sphere_base(base)?, k)?;
        // SAFETY: caller contract; checked disjoint above.
        let a = unsafe { out_mut(out_nodes, "out_nodes") }?;
        let b = unsafe { out_mut(out_triangles, "out_triangles") }?;
        *a = nn;
        *b = nt;
        Ok(())
    })
}

/// Writes a sphere mesh of radius `radius` [m] about `centre` (3 doubles) [m]: `vertices_out`
/// (3 n_nodes doubles) and `triangles_out` (3 n_triangles `uint32_t`), the counts from
/// [`undex_bem3d_sphere_counts`].
///
/// # Safety
/// `centre` must point to 3 readable doubles, the outputs to the stated number of writable elements.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn undex_bem3d_sphere_mesh(
    base: u32,
    k: usize,
    radius: f64,
    centre: *const f64,
    vertices_out: *mut f64,
    n_nodes: usize,
    triangles_out: *mut u32,
    n_triangles: usize,
) -> Status {
    guard(|| {
        let b = sphere_base(base)?;
        let (nn, nt) = sphere_counts(b, k)?;
        if n_nodes != nn || n_triangles != nt {
            return Err(Error::LengthMismatch {
                what: "n_nodes / n_triangles (undex_bem3d_sphere_counts)",
                expected: nn,
                got: n_nodes,
            });
        }
        disjoint(
            &[&[Buf::of("centre", centre, 3)]],
            &[&[
                Buf::of("vertices_out", vertices_out, 3 * nn),
                Buf::of("triangles_out", triangles_out, 3 * nt),
            ]],
        )?;
        // SAFETY: caller contract; checked disjoint above.
        let c = unsafe { slice_ref(centre, 3, "centre") }?;
        check_coords(c, "centre")?;
        check_coords(&[radius], "radius")?;
        let v = unsafe { slice_mut(vertices_out, 3 * nn, "vertices_out") }?;
        let t = unsafe { slice_mut(triangles_out, 3 * nt, "triangles_out") }?;
        sphere_mesh(b, k, radius, [c[0], c[1], c[2]], v, t)
    })
}

/// Writes the free-field benchmark parameters of a 3-D bubble (strength `epsilon`, exponent
/// `lambda`, reference volume `v_ref`; see `undex::bem3d::Bubble3dParams::benchmark`), validated.
///
/// # Safety
/// `out` must be NULL or point to a writable `UndexBubble3dParams`.
#[no_mangle]
pub unsafe extern "C" fn undex_bem3d_bubble_params_benchmark(
    epsilon: f64,
    lambda: f64,
    v_ref: f64,
    out: *mut Bubble3dParams,
) -> Status {
    guard(|| {
        let p = Bubble3dParams::benchmark(epsilon, lambda, v_ref);
        p.validate()?;
        // SAFETY: caller contract.
        *unsafe { out_mut(out, "out") }? = p;
        Ok(())
    })
}

/// Writes the workspace length (doubles) of the 3-D bubble calls for `n_nodes` nodes (`n² + 48 n`).
///
/// # Safety
/// `out_len` must be NULL or point to a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn undex_bem3d_bubble_workspace_len(n_nodes: usize, out_len: *mut usize) -> Status {
    guard(|| {
        check_count(n_nodes, "n_nodes")?;
        let len = super::add(
            mul(n_nodes, n_nodes, "n_nodes²")?,
            mul(48, n_nodes, "48 n_nodes")?,
            "workspace",
        )?;
        debug_assert_eq!(len, bubble_workspace_len(n_nodes));
        // SAFETY: caller contract.
        *unsafe { out_mut(out_len, "out_len") }? = len;
        Ok(())
    })
}

/// The buffers a 3-D bubble call writes: nodes, φ, workspace, state.
fn bubble_bufs(v: *mut f64, phi: *mut f64, n: usize, ws: (*mut f64, usize), st: *mut Bubble3dState) -> [Buf; 4] {
    [
        Buf::of("vertices", v, n.saturating_mul(3)),
        Buf::of("phi", phi, n),
        Buf::of("ws", ws.0, ws.1),
        Buf::of("state", st, 1),
    ]
}

/// Checks the counts, that the outputs overlap neither each other nor the inputs, and views the
/// triangles, nodes, φ and workspace.
///
/// # Safety
/// As [`undex_bem3d_bubble_step`].
#[allow(clippy::type_complexity)]
unsafe fn bubble_views<'a>(
    params: *const Bubble3dParams,
    tri: (*const u32, usize),
    node: (*mut f64, *mut f64, usize),
    ws: (*mut f64, usize),
    state: *mut Bubble3dState,
    extra: &[Buf],
) -> Result<(
    &'a Bubble3dParams,
    &'a [u32],
    &'a mut [f64],
    &'a mut [f64],
    &'a mut [f64],
)> {
    let (triangles, n_triangles) = tri;
    let (vertices, phi, n_nodes) = node;
    check_count(n_nodes, "n_nodes")?;
    check_count(n_triangles, "n_triangles")?;
    let n3 = mul(3, n_nodes, "3 n_nodes")?;
    let t3 = mul(3, n_triangles, "3 n_triangles")?;
    disjoint(
        &[
            &[Buf::of("params", params, 1), Buf::of("triangles", triangles, t3)],
            extra,
        ],
        &[&bubble_bufs(vertices, phi, n_nodes, ws, state)],
    )?;
    // SAFETY: caller contract; lengths are checked products, the buffers checked disjoint above.
    let p = unsafe { in_ref(params, "params") }?;
    let t = unsafe { slice_ref(triangles, t3, "triangles") }?;
    let v = unsafe { slice_mut(vertices, n3, "vertices") }?;
    let f = unsafe { slice_mut(phi, n_nodes, "phi") }?;
    let w = unsafe { slice_mut(ws.0, ws.1, "ws") }?;
    check_coords(v, "vertices")?;
    Ok((p, t, v, f, w))
}

/// Starts a 3-D bubble from the caller's closed mesh (`vertices`, 3 n_nodes doubles, scaled in place
/// about `centre` (3 doubles) so that the polyhedron holds exactly 4/3 π `radius`³; `triangles`
/// counter-clockwise seen from the water, e.g. `undex_bem3d_sphere_mesh`), φ = `phi0` everywhere,
/// a fresh `*state_out` and the velocity in `ws` (`undex_bem3d_bubble_workspace_len`). All or
/// nothing: on error `vertices`, `phi` and `*state_out` are untouched.
///
/// # Safety
/// `params` readable, `triangles` 3 n_triangles readable `uint32_t`, `centre` 3 readable doubles,
/// `vertices` 3 n_nodes and `phi` n_nodes writable doubles, `ws` ws_len writable doubles,
/// `state_out` writable.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn undex_bem3d_bubble_start(
    params: *const Bubble3dParams,
    triangles: *const u32,
    n_triangles: usize,
    radius: f64,
    centre: *const f64,
    phi0: f64,
    vertices: *mut f64,
    phi: *mut f64,
    n_nodes: usize,
    ws: *mut f64,
    ws_len: usize,
    state_out: *mut Bubble3dState,
) -> Status {
    // SAFETY: caller contract (a NULL structure).
    unsafe {
        undex_bem3d_bubble_start_rigid(
            params,
            core::ptr::null(),
            triangles,
            n_triangles,
            radius,
            centre,
            phi0,
            vertices,
            phi,
            n_nodes,
            ws,
            ws_len,
            state_out,
        )
    }
}

/// A closed rigid structure beside a 3-D bubble (`undex::bem3d::rigid`): its nodes (3 n_nodes
/// doubles), triangles (3 n_triangles `uint32_t`, counter-clockwise seen from the water) and the
/// cache `undex_bem3d_rigid_prepare` filled for it and the same wall (cache_len doubles). Read only.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct Rigid3d {
    /// Node coordinates, 3 per node.
    pub vertices: *const f64,
    /// Number of nodes.
    pub n_nodes: usize,
    /// Node indices, 3 per triangle.
    pub triangles: *const u32,
    /// Number of triangles.
    pub n_triangles: usize,
    /// The prepared cache (`undex_bem3d_rigid_cache_len(n_nodes)` doubles).
    pub cache: *const f64,
    /// Its length.
    pub cache_len: usize,
}

/// The structure's record (copied) and the input buffers it names (none for NULL).
///
/// # Safety
/// `rigid` NULL or readable, its pointers as [`Rigid3d`] says.
unsafe fn rigid_bufs(rigid: *const Rigid3d) -> Result<(Option<Rigid3d>, [Buf; 4])> {
    let none = Buf::of("none", core::ptr::null::<f64>(), 0);
    if rigid.is_null() {
        return Ok((None, [none; 4]));
    }
    // SAFETY: caller contract; copied, no borrow kept.
    let r = *unsafe { in_ref(rigid, "rigid") }?;
    check_count(r.n_nodes, "rigid n_nodes")?;
    check_count(r.n_triangles, "rigid n_triangles")?;
    Ok((
        Some(r),
        [
            Buf::of("rigid", rigid, 1),
            Buf::of("rigid vertices", r.vertices, mul(3, r.n_nodes, "3 rigid n_nodes")?),
            Buf::of(
                "rigid triangles",
                r.triangles,
                mul(3, r.n_triangles, "3 rigid n_triangles")?,
            ),
            Buf::of("rigid cache", r.cache, r.cache_len),
        ],
    ))
}

/// Views a structure (after [`rigid_bufs`] and the disjointness check): the mesh checks of
/// [`mesh_view`], the cache against its fingerprint.
///
/// # Safety
/// As [`rigid_bufs`].
unsafe fn rigid_view<'a>(p: &Bubble3dParams, r: Option<Rigid3d>) -> Result<Option<RigidSurface<'a>>> {
    let Some(r) = r else { return Ok(None) };
    // SAFETY: caller contract; lengths are checked products.
    let m = unsafe { mesh_view(r.vertices, r.n_nodes, r.triangles, r.n_triangles) }?;
    let v = unsafe { slice_ref(r.vertices, 3 * r.n_nodes, "rigid vertices") }?;
    let t = unsafe { slice_ref(r.triangles, 3 * r.n_triangles, "rigid triangles") }?;
    let c = unsafe { slice_ref(r.cache, r.cache_len, "rigid cache") }?;
    debug_assert_eq!(m.n_nodes(), r.n_nodes);
    RigidSurface::new(p, v, t, c).map(Some)
}

/// [`undex_bem3d_bubble_start`] beside a rigid structure (`rigid`, NULL: none; `ws` of
/// `undex_bem3d_bubble_rigid_workspace_len`).
///
/// # Safety
/// As [`undex_bem3d_bubble_start`]; `rigid` NULL or a readable [`Rigid3d`] whose buffers are
/// readable for their lengths.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn undex_bem3d_bubble_start_rigid(
    params: *const Bubble3dParams,
    rigid: *const Rigid3d,
    triangles: *const u32,
    n_triangles: usize,
    radius: f64,
    centre: *const f64,
    phi0: f64,
    vertices: *mut f64,
    phi: *mut f64,
    n_nodes: usize,
    ws: *mut f64,
    ws_len: usize,
    state_out: *mut Bubble3dState,
) -> Status {
    guard(|| {
        // SAFETY: caller contract.
        let (r, rb) = unsafe { rigid_bufs(rigid) }?;
        let extra = [Buf::of("centre", centre, 3), rb[0], rb[1], rb[2], rb[3]];
        let (p, t, v, f, w) = unsafe {
            bubble_views(
                params,
                (triangles, n_triangles),
                (vertices, phi, n_nodes),
                (ws, ws_len),
                state_out,
                &extra,
            )
        }?;
        let c = unsafe { slice_ref(centre, 3, "centre") }?;
        check_coords(c, "centre")?;
        check_coords(&[radius], "radius")?;
        let rs = unsafe { rigid_view(p, r) }?;
        let st = unsafe { out_mut(state_out, "state_out") }?;
        bubble_start(p, rs.as_ref(), t, radius, [c[0], c[1], c[2]], phi0, st, v, f, w)
    })
}

/// Advances the 3-D bubble by one RK4 step (`undex::bem3d::bubble::step`: Δt from the Δφ rule,
/// smoothing when due, the jet detector, `UNDEX_STATUS_FILM_CLOSED` below the film gap,
/// `UNDEX_STATUS_BEM_UNRESOLVED` on the energy / time-step guards). Atomic: on error `vertices`,
/// `phi`, `*state` and the velocity held by `ws` are exactly as before. `ws` must be the workspace
/// of the previous call for this bubble; `state->n_nodes` must equal `n_nodes`.
///
/// # Safety
/// As [`undex_bem3d_bubble_start`]; `state` readable and writable.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn undex_bem3d_bubble_step(
    params: *const Bubble3dParams,
    state: *mut Bubble3dState,
    triangles: *const u32,
    n_triangles: usize,
    vertices: *mut f64,
    phi: *mut f64,
    n_nodes: usize,
    ws: *mut f64,
    ws_len: usize,
) -> Status {
    // SAFETY: caller contract (a NULL structure).
    unsafe {
        undex_bem3d_bubble_step_rigid(
            params,
            core::ptr::null(),
            state,
            triangles,
            n_triangles,
            vertices,
            phi,
            n_nodes,
            ws,
            ws_len,
        )
    }
}

/// [`undex_bem3d_bubble_step`] beside a rigid structure (`rigid`, NULL: none; the structure of the
/// previous call, or the velocity is re-solved first).
///
/// # Safety
/// As [`undex_bem3d_bubble_step`] and [`undex_bem3d_bubble_start_rigid`].
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn undex_bem3d_bubble_step_rigid(
    params: *const Bubble3dParams,
    rigid: *const Rigid3d,
    state: *mut Bubble3dState,
    triangles: *const u32,
    n_triangles: usize,
    vertices: *mut f64,
    phi: *mut f64,
    n_nodes: usize,
    ws: *mut f64,
    ws_len: usize,
) -> Status {
    guard(|| {
        // SAFETY: caller contract.
        let (r, rb) = unsafe { rigid_bufs(rigid) }?;
        let (p, t, v, f, w) = unsafe {
            bubble_views(
                params,
                (triangles, n_triangles),
                (vertices, phi, n_nodes),
                (ws, ws_len),
                state,
                &rb,
            )
        }?;
        let rs = unsafe { rigid_view(p, r) }?;
        let st = unsafe { out_mut(state, "state") }?;
        if st.n_nodes != n_nodes {
            return Err(Error::LengthMismatch {
                what: "state n_nodes",
                expected: st.n_nodes,
                got: n_nodes,
            });
        }
        bubble_step(p, rs.as_ref(), st, t, v, f, w)
    })
}

/// Copies the diagnostics of the current 3-D state (volume, centroid, Kelvin impulse, energies, gas
/// pressure, wall and jet gaps); the jet detector's record is in the state itself (`jet_fired`,
/// `t_jet`, `jet_speed`, `jet_direction`).
///
/// # Safety
/// `state` readable, `out` writable.
#[no_mangle]
pub unsafe extern "C" fn undex_bem3d_bubble_diagnostics(
    state: *const Bubble3dState,
    out: *mut Bubble3dDiagnostics,
) -> Status {
    guard(|| {
        disjoint(&[&[Buf::of("state", state, 1)]], &[&[Buf::of("out", out, 1)]])?;
        // SAFETY: caller contract; checked disjoint above.
        let st = unsafe { in_ref(state, "state") }?;
        let d = st.diag;
        let v = [
            d.t,
            d.volume,
            d.r_eq,
            d.e_total,
            d.p_gas,
            d.max_speed,
            d.wall_gap,
            d.jet_gap,
        ];
        if !v.iter().chain(&d.centroid).chain(&d.kelvin).all(|x| x.is_finite()) {
            return Err(Error::NonFinite {
                what: "3-D bubble diagnostics",
            });
        }
        *unsafe { out_mut(out, "out") }? = d;
        Ok(())
    })
}

/// Re-solves the velocity and diagnostics of a 3-D bubble after the host set its nodes or φ by hand
/// (`undex::bem3d::bubble::refresh`): the nodes `vertices` (3 n_nodes doubles) and `phi` are read,
/// not changed; `*state` (whose `n_nodes` must equal `n_nodes`) and the velocity held by `ws` are
/// written only on success.
///
/// # Safety
/// `params` readable, `triangles` 3 n_triangles readable `uint32_t`, `vertices` 3 n_nodes and `phi`
/// n_nodes readable doubles, `ws` ws_len writable doubles, `state` readable and writable.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn undex_bem3d_bubble_refresh(
    params: *const Bubble3dParams,
    state: *mut Bubble3dState,
    triangles: *const u32,
    n_triangles: usize,
    vertices: *const f64,
    phi: *const f64,
    n_nodes: usize,
    ws: *mut f64,
    ws_len: usize,
) -> Status {
    // SAFETY: caller contract (a NULL structure).
    unsafe {
        undex_bem3d_bubble_refresh_rigid(
            params,
            core::ptr::null(),
            state,
            triangles,
            n_triangles,
            vertices,
            phi,
            n_nodes,
            ws,
            ws_len,
        )
    }
}

/// [`undex_bem3d_bubble_refresh`] beside a rigid structure (`rigid`, NULL: none); φ on the
/// structure then from `undex_bem3d_bubble_rigid_potential`.
///
/// # Safety
/// As [`undex_bem3d_bubble_refresh`] and [`undex_bem3d_bubble_start_rigid`].
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn undex_bem3d_bubble_refresh_rigid(
    params: *const Bubble3dParams,
    rigid: *const Rigid3d,
    state: *mut Bubble3dState,
    triangles: *const u32,
    n_triangles: usize,
    vertices: *const f64,
    phi: *const f64,
    n_nodes: usize,
    ws: *mut f64,
    ws_len: usize,
) -> Status {
    guard(|| {
        check_count(n_nodes, "n_nodes")?;
        check_count(n_triangles, "n_triangles")?;
        let n3 = mul(3, n_nodes, "3 n_nodes")?;
        let t3 = mul(3, n_triangles, "3 n_triangles")?;
        // SAFETY: caller contract.
        let (r, rb) = unsafe { rigid_bufs(rigid) }?;
        disjoint(
            &[
                &[
                    Buf::of("params", params, 1),
                    Buf::of("triangles", triangles, t3),
                    Buf::of("vertices", vertices, n3),
                    Buf::of("phi", phi, n_nodes),
                ],
                &rb,
            ],
            &[&[Buf::of("ws", ws, ws_len), Buf::of("state", state, 1)]],
        )?;
        // SAFETY: caller contract; lengths are checked products, the writable ranges disjoint.
        let p = unsafe { in_ref(params, "params") }?;
        let t = unsafe { slice_ref(triangles, t3, "triangles") }?;
        let v = unsafe { slice_ref(vertices, n3, "vertices") }?;
        let f = unsafe { slice_ref(phi, n_nodes, "phi") }?;
        let w = unsafe { slice_mut(ws, ws_len, "ws") }?;
        let st = unsafe { out_mut(state, "state") }?;
        check_coords(v, "vertices")?;
        let rs = unsafe { rigid_view(p, r) }?;
        if st.n_nodes != n_nodes {
            return Err(Error::LengthMismatch {
                what: "state n_nodes",
                expected: st.n_nodes,
                got: n_nodes,
            });
        }
        bubble_refresh(p, rs.as_ref(), st, t, v, f, w)
    })
}

/// Views the state and the stepping workspace of a 3-D bubble for the getters: `state->n_nodes`
/// must equal `n_nodes`, the workspace hold the velocity of the current nodes (after
/// `undex_bem3d_bubble_start`, `_refresh` or `_step`: else `UNDEX_STATUS_INVALID_STATE`), and the
/// blocks to be copied must be finite.
///
/// # Safety
/// `state` readable, `ws` `ws_len` readable doubles.
unsafe fn getter_view<'a>(
    state: *const Bubble3dState,
    ws: *const f64,
    ws_len: usize,
    n_nodes: usize,
) -> Result<(&'a Bubble3dState, &'a [f64])> {
    // SAFETY: caller contract.
    let st = unsafe { in_ref(state, "state") }?;
    let w = unsafe { slice_ref(ws, ws_len, "ws") }?;
    if st.n_nodes != n_nodes {
        return Err(Error::LengthMismatch {
            what: "state n_nodes",
            expected: st.n_nodes,
            got: n_nodes,
        });
    }
    let (q, rates) = surface_blocks(st, w)?;
    all_finite(q)?;
    all_finite(rates)?;
    Ok((st, w))
}

/// ∂φ/∂n (outward from the bubble) at the current nodes of a 3-D bubble into `q_out` (`n_nodes`
/// doubles), from the velocity held by `ws` (`undex::bem3d::bubble::normal_derivative`).
///
/// # Safety
/// `state` readable, `ws` `ws_len` readable doubles, `q_out` `n_nodes` writable doubles.
#[no_mangle]
pub unsafe extern "C" fn undex_bem3d_bubble_normal_derivative(
    state: *const Bubble3dState,
    ws: *const f64,
    ws_len: usize,
    q_out: *mut f64,
    n_nodes: usize,
) -> Status {
    guard(|| {
        check_count(n_nodes, "n_nodes")?;
        disjoint(
            &[&[Buf::of("state", state, 1), Buf::of("ws", ws, ws_len)]],
            &[&[Buf::of("q_out", q_out, n_nodes)]],
        )?;
        // SAFETY: caller contract; checked disjoint above.
        let (st, w) = unsafe { getter_view(state, ws, ws_len, n_nodes) }?;
        let q = unsafe { slice_mut(q_out, n_nodes, "q_out") }?;
        normal_derivative(st, w, q)
    })
}

/// The node velocities (`velocity_out`, 3 n_nodes doubles, x y z per node) and Dφ/Dt
/// (`dphidt_out`, n_nodes doubles) of the current nodes of a 3-D bubble, from the velocity held by
/// `ws` (`undex::bem3d::bubble::node_rates`; nondimensional). ∂φ/∂t at a node is
/// Dφ/Dt − |velocity|².
///
/// # Safety
/// `state` readable, `ws` `ws_len` readable doubles, the outputs writable.
#[no_mangle]
pub unsafe extern "C" fn undex_bem3d_bubble_node_rates(
    state: *const Bubble3dState,
    ws: *const f64,
    ws_len: usize,
    velocity_out: *mut f64,
    dphidt_out: *mut f64,
    n_nodes: usize,
) -> Status {
    guard(|| {
        check_count(n_nodes, "n_nodes")?;
        let n3 = mul(3, n_nodes, "3 n_nodes")?;
        disjoint(
            &[&[Buf::of("state", state, 1), Buf::of("ws", ws, ws_len)]],
            &[&[
                Buf::of("velocity_out", velocity_out, n3),
                Buf::of("dphidt_out", dphidt_out, n_nodes),
            ]],
        )?;
        // SAFETY: caller contract; checked disjoint above.
        let (st, w) = unsafe { getter_view(state, ws, ws_len, n_nodes) }?;
        let vel = unsafe { slice_mut(velocity_out, n3, "velocity_out") }?;
        let dp = unsafe { slice_mut(dphidt_out, n_nodes, "dphidt_out") }?;
        node_rates(st, w, vel, dp)
    })
}

/// Largest number of host points per call of [`undex_bem3d_field`].
const MAX_FIELD_POINTS: usize = 1 << 24;

fn check_points(n_points: usize) -> Result<()> {
    if n_points == 0 || n_points > MAX_FIELD_POINTS {
        return Err(Error::OutOfRange {
            what: "n_points",
            value: n_points as f64,
            min: 1.0,
            max: MAX_FIELD_POINTS as f64,
        });
    }
    Ok(())
}

/// Workspace length (doubles) of [`undex_bem3d_field`] with checked arithmetic.
fn field_len(n_nodes: usize, n_points: usize) -> Result<usize> {
    check_count(n_nodes, "n_nodes")?;
    check_points(n_points)?;
    // every term is a product of n_nodes² at most; the core's lengths saturate, so an overflow
    // shows as usize::MAX
    mul(n_nodes, n_nodes, "n_nodes²")?;
    let len = field_workspace_len(n_nodes, n_points);
    if len == usize::MAX {
        return Err(Error::OutOfRange {
            what: "field workspace length",
            value: n_nodes as f64,
            min: 1.0,
            max: MAX_COUNT as f64,
        });
    }
    Ok(len)
}

/// Writes the workspace length (doubles) of [`undex_bem3d_field`] for `n_nodes` nodes and
/// `n_points` host points (n² + 55 n + 6 n_points: the stepping workspace, 7 n, 6 per point).
///
/// # Safety
/// `out_len` must be NULL or point to a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn undex_bem3d_field_workspace_len(
    n_nodes: usize,
    n_points: usize,
    out_len: *mut usize,
) -> Status {
    guard(|| {
        let len = field_len(n_nodes, n_points)?;
        // SAFETY: caller contract.
        *unsafe { out_mut(out_len, "out_len") }? = len;
        Ok(())
    })
}

/// The flow of a 3-D bubble state at the host's points, SI: φ [m²/s], velocity ∇φ [m/s],
/// ∂φ/∂t [m²/s²] and the pressure p = p∞ − ρ (∂φ/∂t + ½|∇φ|² + g (x − x_ref)·up) [Pa] at
/// `n_points` points `points` (x y z each, [m]: the state's frame times `scaling->length`), into
/// `out[0..n_points]` (see `undex::bem3d::field`). The state is the nondimensional one of
/// [`undex_bem3d_bubble_step`] (`vertices`, `phi`, `triangles`, `params`); `scaling` (e.g. from
/// `undex_bem_setup_si`; a unit scaling, ρ = p∞ = length = 1 and p_v = 0, gives the nondimensional
/// values with the pressure as (p − p_v)/Δp) converts to SI. ∂φ/∂t comes from the second boundary
/// problem, solved here in `ws` (`undex_bem3d_field_workspace_len`, scratch: the stepping workspace
/// is not touched). Statuses: `OUT_OF_RANGE` for a point inside the bubble or behind the wall,
/// `NON_FINITE` for a non-finite point or result (a point on the surface), `FILM_CLOSED` and the
/// other statuses of `undex_bem3d_bubble_refresh` for a bad state, `OVERLAP` when `out` or `ws`
/// overlaps anything. `out` is written only on success.
///
/// # Safety
/// `params`, `scaling` readable; `triangles` 3 n_triangles readable `uint32_t`; `vertices`
/// 3 n_nodes, `phi` n_nodes and `points` 3 n_points readable doubles; `out` n_points writable
/// samples; `ws` ws_len writable doubles.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn undex_bem3d_field(
    params: *const Bubble3dParams,
    scaling: *const BemScaling,
    triangles: *const u32,
    n_triangles: usize,
    vertices: *const f64,
    phi: *const f64,
    n_nodes: usize,
    n_points: usize,
    points: *const f64,
    out: *mut Field3dSample,
    ws: *mut f64,
    ws_len: usize,
) -> Status {
    guard(|| {
        field_len(n_nodes, n_points)?;
        check_count(n_triangles, "n_triangles")?;
        let n3 = mul(3, n_nodes, "3 n_nodes")?;
        let t3 = mul(3, n_triangles, "3 n_triangles")?;
        let p3 = mul(3, n_points, "3 n_points")?;
        disjoint(
            &[&[
                Buf::of("params", params, 1),
                Buf::of("scaling", scaling, 1),
                Buf::of("triangles", triangles, t3),
                Buf::of("vertices", vertices, n3),
                Buf::of("phi", phi, n_nodes),
                Buf::of("points", points, p3),
            ]],
            &[&[Buf::of("out", out, n_points), Buf::of("ws", ws, ws_len)]],
        )?;
        // SAFETY: caller contract; lengths are checked products, the writable ranges disjoint.
        let p = unsafe { in_ref(params, "params") }?;
        let sc = unsafe { in_ref(scaling, "scaling") }?;
        let mesh = unsafe { mesh_view(vertices, n_nodes, triangles, n_triangles) }?;
        let t = unsafe { slice_ref(triangles, t3, "triangles") }?;
        let v = unsafe { slice_ref(vertices, n3, "vertices") }?;
        let f = unsafe { slice_ref(phi, n_nodes, "phi") }?;
        let pts = unsafe { slice_ref(points, p3, "points") }?;
        let o = unsafe { slice_mut(out, n_points, "out") }?;
        let w = unsafe { slice_mut(ws, ws_len, "ws") }?;
        debug_assert_eq!(mesh.n_nodes(), n_nodes);
        check_coords(pts, "points")?;
        // SAFETY: [f64; 3] has the size and alignment of three f64 and no padding.
        let pts = unsafe { core::slice::from_raw_parts(pts.as_ptr() as *const [f64; 3], n_points) };
        field_at_si(p, sc, t, v, f, pts, o, w)
    })
}

/// Single- and double-layer coefficients of one panel (`vertices`: 9 doubles) at the point `x`
/// (3 doubles, off the panel) and their gradients with respect to `x`: `grad_out->slp[j]` = ∇S_j,
/// `grad_out->dlp[j]` = ∇D_j (closed form within 30 panel sizes, the 7-point rule beyond; see
/// `undex::bem3d::field`). A point on the panel gives `UNDEX_STATUS_NON_FINITE`.
///
/// # Safety
/// `x` 3 and `vertices` 9 readable doubles, `out` a writable `UndexPanelInfluence`, `grad_out` a
/// writable `UndexPanelGradient`.
#[no_mangle]
pub unsafe extern "C" fn undex_bem3d_panel_gradient(
    x: *const f64,
    vertices: *const f64,
    out: *mut PanelInfluence,
    grad_out: *mut PanelGradient,
) -> Status {
    guard(|| {
        disjoint(
            &[&[Buf::of("x", x, 3), Buf::of("vertices", vertices, 9)]],
            &[&[Buf::of("out", out, 1), Buf::of("grad_out", grad_out, 1)]],
        )?;
        // SAFETY: caller contract; checked disjoint above.
        let xs = unsafe { slice_ref(x, 3, "x") }?;
        let vs = unsafe { slice_ref(vertices, 9, "vertices") }?;
        check_coords(xs, "x")?;
        check_coords(vs, "vertices")?;
        let a = [[vs[0], vs[1], vs[2]], [vs[3], vs[4], vs[5]], [vs[6], vs[7], vs[8]]];
        check_panel(&a)?;
        let (f, g) = influence_gradient(&[xs[0], xs[1], xs[2]], &crate::bem3d::PanelGeom::new(&a));
        all_finite(&f.slp)?;
        all_finite(&f.dlp)?;
        for j in 0..3 {
            all_finite(&g.slp[j])?;
            all_finite(&g.dlp[j])?;
        }
        let o = unsafe { out_mut(out, "out") }?;
        let go = unsafe { out_mut(grad_out, "grad_out") }?;
        *o = f;
        *go = g;
        Ok(())
    })
}

/// Writes the cache length (doubles) of a rigid structure of `n_nodes` nodes (`n² + 4`).
///
/// # Safety
/// `out_len` must be NULL or point to a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn undex_bem3d_rigid_cache_len(n_nodes: usize, out_len: *mut usize) -> Status {
    guard(|| {
        check_count(n_nodes, "n_nodes")?;
        let len = super::add(mul(n_nodes, n_nodes, "n_nodes²")?, 4, "rigid cache")?;
        debug_assert_eq!(Some(len), rigid_cache_len(n_nodes));
        // SAFETY: caller contract.
        *unsafe { out_mut(out_len, "out_len") }? = len;
        Ok(())
    })
}

/// Prepares the cache of a closed rigid structure (`undex::bem3d::rigid::prepare`: the constant
/// structure–structure block of the mixed system with the wall of `params`, and a fingerprint of
/// the structure and the wall that the bubble calls check): `vertices` 3 n_nodes doubles,
/// `triangles` 3 n_triangles `uint32_t` counter-clockwise seen from the water (volume > 0), every
/// node in the water, the wall point (with a wall) within ±1e50 (`UNDEX_STATUS_OUT_OF_RANGE`);
/// `cache` of `undex_bem3d_rigid_cache_len(n_nodes)` doubles, written only on success.
///
/// # Safety
/// `params` readable, `vertices` and `triangles` readable for their lengths, `cache` cache_len
/// writable doubles.
#[no_mangle]
pub unsafe extern "C" fn undex_bem3d_rigid_prepare(
    params: *const Bubble3dParams,
    vertices: *const f64,
    n_nodes: usize,
    triangles: *const u32,
    n_triangles: usize,
    cache: *mut f64,
    cache_len: usize,
) -> Status {
    guard(|| {
        check_count(n_nodes, "n_nodes")?;
        check_count(n_triangles, "n_triangles")?;
        disjoint(
            &[&[
                Buf::of("params", params, 1),
                Buf::of("vertices", vertices, mul(3, n_nodes, "3 n_nodes")?),
                Buf::of("triangles", triangles, mul(3, n_triangles, "3 n_triangles")?),
            ]],
            &[&[Buf::of("cache", cache, cache_len)]],
        )?;
        // SAFETY: caller contract; lengths are checked products, the output disjoint.
        let p = unsafe { in_ref(params, "params") }?;
        let m = unsafe { mesh_view(vertices, n_nodes, triangles, n_triangles) }?;
        let v = unsafe { slice_ref(vertices, 3 * m.n_nodes(), "vertices") }?;
        let t = unsafe { slice_ref(triangles, 3 * m.n_triangles(), "triangles") }?;
        let c = unsafe { slice_mut(cache, cache_len, "cache") }?;
        // a wall beyond MAX_COORD would put the image points where the integrals overflow (the
        // core would then fail after writing the block)
        if p.has_wall != 0 {
            check_coords(&p.wall_point, "wall_point")?;
        }
        rigid_prepare(p, v, t, c)
    })
}

/// Writes the workspace length (doubles) of the 3-D bubble calls for `n_nodes` bubble nodes beside
/// a structure of `n_rigid` nodes (`n² + 48 n + (n + n_r)² + 2 (n + n_r) + 2 + n_r`).
///
/// # Safety
/// `out_len` must be NULL or point to a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn undex_bem3d_bubble_rigid_workspace_len(
    n_nodes: usize,
    n_rigid: usize,
    out_len: *mut usize,
) -> Status {
    guard(|| {
        check_count(n_nodes, "n_nodes")?;
        check_count(n_rigid, "n_rigid")?;
        let base = super::add(
            mul(n_nodes, n_nodes, "n_nodes²")?,
            mul(48, n_nodes, "48 n_nodes")?,
            "workspace",
        )?;
        let m = super::add(n_nodes, n_rigid, "n_nodes + n_rigid")?;
        let mixed = super::add(mul(m, m, "(n + n_r)²")?, mul(2, m, "2 (n + n_r)")?, "workspace")?;
        let len = super::add(
            super::add(base, mixed, "workspace")?,
            super::add(2, n_rigid, "workspace")?,
            "workspace",
        )?;
        debug_assert_eq!(Some(len), workspace_len_rigid(n_nodes, n_rigid));
        // SAFETY: caller contract.
        *unsafe { out_mut(out_len, "out_len") }? = len;
        Ok(())
    })
}

/// φ on the `n_rigid` nodes of the structure beside the current nodes (`phi_out`, n_rigid doubles;
/// `undex::bem3d::bubble::rigid_potential`), from a workspace of
/// `undex_bem3d_bubble_rigid_workspace_len` after `_start_rigid`, `_refresh_rigid` or `_step_rigid`;
/// refused when not finite.
///
/// # Safety
/// `state` readable, `ws` ws_len readable doubles, `phi_out` n_rigid writable doubles.
#[no_mangle]
pub unsafe extern "C" fn undex_bem3d_bubble_rigid_potential(
    state: *const Bubble3dState,
    ws: *const f64,
    ws_len: usize,
    n_nodes: usize,
    phi_out: *mut f64,
    n_rigid: usize,
) -> Status {
    guard(|| {
        check_count(n_nodes, "n_nodes")?;
        check_count(n_rigid, "n_rigid")?;
        disjoint(
            &[&[Buf::of("state", state, 1), Buf::of("ws", ws, ws_len)]],
            &[&[Buf::of("phi_out", phi_out, n_rigid)]],
        )?;
        // SAFETY: caller contract; checked disjoint above.
        let st = unsafe { in_ref(state, "state") }?;
        let w = unsafe { slice_ref(ws, ws_len, "ws") }?;
        if st.n_nodes != n_nodes {
            return Err(Error::LengthMismatch {
                what: "state n_nodes",
                expected: st.n_nodes,
                got: n_nodes,
            });
        }
        let out = unsafe { slice_mut(phi_out, n_rigid, "phi_out") }?;
        let need = workspace_len_rigid(n_nodes, n_rigid).unwrap_or(usize::MAX);
        if w.len() < need {
            return Err(Error::LengthMismatch {
                what: "structure potential workspace",
                expected: need,
                got: w.len(),
            });
        }
        all_finite(&w[need - n_rigid..need])?;
        rigid_potential(st, n_rigid, w, out)
    })
}

/// Writes the scratch length (entries of each of `keys`, `mids`) of
/// `undex_bem3d_bubble_refine_at_wall` for `n_triangles` triangles (`3 n_triangles`).
///
/// # Safety
/// `out_len` must be NULL or point to a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn undex_bem3d_refine_scratch_len(n_triangles: usize, out_len: *mut usize) -> Status {
    guard(|| {
        check_count(n_triangles, "n_triangles")?;
        let len = mul(3, n_triangles, "3 n_triangles")?;
        debug_assert_eq!(len, refine_scratch_len(n_triangles));
        // SAFETY: caller contract.
        *unsafe { out_mut(out_len, "out_len") }? = len;
        Ok(())
    })
}

/// One pass of local refinement of the bubble surface next to the wall
/// (`undex::bem3d::bubble::refine_at_wall`, controls `*refine`): the first `state->n_nodes` nodes of
/// `vertices` (3 per node) and `phi`, the first `n_triangles` triangles of `triangles`; the spare
/// capacity (`node_capacity` nodes, `tri_capacity` triangles) takes the new ones; `keys`, `mids`
/// scratch of `undex_bem3d_refine_scratch_len(n_triangles)` entries. On success `state->n_nodes`
/// and `*n_triangles_out` hold the new counts and, when they changed, the velocity is marked
/// invalid (call `undex_bem3d_bubble_refresh` with a workspace for the new count). A capacity
/// shortfall is `UNDEX_STATUS_WORKSPACE_TOO_SMALL`; on any error nothing but the scratch is written.
///
/// # Safety
/// `params`, `refine` readable; `state` readable and writable; `vertices` 3 node_capacity and
/// `phi` node_capacity writable doubles; `triangles` 3 tri_capacity writable `uint32_t`; `keys`
/// and `mids` scratch_len writable entries; `n_triangles_out` writable.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn undex_bem3d_bubble_refine_at_wall(
    params: *const Bubble3dParams,
    refine: *const WallRefine,
    state: *mut Bubble3dState,
    vertices: *mut f64,
    phi: *mut f64,
    node_capacity: usize,
    triangles: *mut u32,
    n_triangles: usize,
    tri_capacity: usize,
    keys: *mut u64,
    mids: *mut u32,
    scratch_len: usize,
    n_triangles_out: *mut usize,
) -> Status {
    guard(|| {
        check_count(node_capacity, "node_capacity")?;
        check_count(tri_capacity, "tri_capacity")?;
        check_count(n_triangles, "n_triangles")?;
        let n3 = mul(3, node_capacity, "3 node_capacity")?;
        let t3 = mul(3, tri_capacity, "3 tri_capacity")?;
        disjoint(
            &[&[Buf::of("params", params, 1), Buf::of("refine", refine, 1)]],
            &[&[
                Buf::of("state", state, 1),
                Buf::of("vertices", vertices, n3),
                Buf::of("phi", phi, node_capacity),
                Buf::of("triangles", triangles, t3),
                Buf::of("keys", keys, scratch_len),
                Buf::of("mids", mids, scratch_len),
                Buf::of("n_triangles_out", n_triangles_out, 1),
            ]],
        )?;
        // SAFETY: caller contract; lengths are checked products, the outputs disjoint.
        let p = unsafe { in_ref(params, "params") }?;
        let r = unsafe { in_ref(refine, "refine") }?;
        let st = unsafe { out_mut(state, "state") }?;
        let v = unsafe { slice_mut(vertices, n3, "vertices") }?;
        let f = unsafe { slice_mut(phi, node_capacity, "phi") }?;
        let t = unsafe { slice_mut(triangles, t3, "triangles") }?;
        let k = unsafe { slice_mut(keys, scratch_len, "keys") }?;
        let m = unsafe { slice_mut(mids, scratch_len, "mids") }?;
        let out = unsafe { out_mut(n_triangles_out, "n_triangles_out") }?;
        let n = st.n_nodes;
        if n == 0 || n > node_capacity || n_triangles > tri_capacity {
            return Err(Error::LengthMismatch {
                what: "state n_nodes (≤ node_capacity) or n_triangles (≤ tri_capacity)",
                expected: node_capacity,
                got: n,
            });
        }
        check_coords(&v[..3 * n], "vertices")?;
        let mut s = *st;
        // the counts stay within the capacities, themselves ≤ MAX_COUNT
        let (_, nt) = refine_at_wall(p, r, &mut s, v, f, t, n_triangles, k, m)?;
        *st = s;
        *out = nt;
        Ok(())
    })
}

/// Workspace length (doubles) of [`undex_bem3d_field_rigid`] (`n_points` ≥ 1) or of
/// [`undex_bem3d_rigid_load`] (`n_points` = 0), checked.
fn field_rigid_len(n_nodes: usize, n_rigid: usize, n_points: usize) -> Result<usize> {
    check_count(n_nodes, "n_nodes")?;
    check_count(n_rigid, "n_rigid")?;
    if n_points > 0 {
        check_points(n_points)?;
    }
    let total = super::add(n_nodes, n_rigid, "n_nodes + n_rigid")?;
    mul(total, total, "(n_nodes + n_rigid)²")?;
    let len = if n_points == 0 {
        flow_workspace_len_rigid(n_nodes, n_rigid)
    } else {
        field_workspace_len_rigid(n_nodes, n_rigid, n_points)
    };
    len.ok_or(Error::OutOfRange {
        what: "field workspace length",
        value: total as f64,
        min: 1.0,
        max: MAX_COUNT as f64,
    })
}

/// Writes the workspace length (doubles) of [`undex_bem3d_field_rigid`] for `n_nodes` bubble
/// nodes beside a structure of `n_rigid` nodes and `n_points` host points, or (`n_points` = 0) of
/// [`undex_bem3d_rigid_load`].
///
/// # Safety
/// `out_len` must be NULL or point to a writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn undex_bem3d_field_rigid_workspace_len(
    n_nodes: usize,
    n_rigid: usize,
    n_points: usize,
    out_len: *mut usize,
) -> Status {
    guard(|| {
        let len = field_rigid_len(n_nodes, n_rigid, n_points)?;
        // SAFETY: caller contract.
        *unsafe { out_mut(out_len, "out_len") }? = len;
        Ok(())
    })
}

/// The inputs the two structure field calls share, checked disjoint from `outs`; views them.
///
/// # Safety
/// As [`undex_bem3d_field_rigid`].
#[allow(clippy::type_complexity)]
unsafe fn rigid_field_views<'a>(
    params: *const Bubble3dParams,
    scaling: *const BemScaling,
    rigid: *const Rigid3d,
    tri: (*const u32, usize),
    node: (*const f64, *const f64, usize),
    extra: Buf,
    outs: &[Buf],
) -> Result<(
    &'a Bubble3dParams,
    &'a BemScaling,
    Option<Rigid3d>,
    &'a [u32],
    &'a [f64],
    &'a [f64],
)> {
    let (triangles, n_triangles) = tri;
    let (vertices, phi, n_nodes) = node;
    check_count(n_triangles, "n_triangles")?;
    let n3 = mul(3, n_nodes, "3 n_nodes")?;
    let t3 = mul(3, n_triangles, "3 n_triangles")?;
    // SAFETY: caller contract.
    let (r, rb) = unsafe { rigid_bufs(rigid) }?;
    disjoint(
        &[
            &[
                Buf::of("params", params, 1),
                Buf::of("scaling", scaling, 1),
                Buf::of("triangles", triangles, t3),
                Buf::of("vertices", vertices, n3),
                Buf::of("phi", phi, n_nodes),
                extra,
            ],
            &rb,
        ],
        &[outs],
    )?;
    // SAFETY: caller contract; lengths are checked products, the writable ranges disjoint.
    let p = unsafe { in_ref(params, "params") }?;
    let sc = unsafe { in_ref(scaling, "scaling") }?;
    let mesh = unsafe { mesh_view(vertices, n_nodes, triangles, n_triangles) }?;
    debug_assert_eq!(mesh.n_nodes(), n_nodes);
    let t = unsafe { slice_ref(triangles, t3, "triangles") }?;
    let v = unsafe { slice_ref(vertices, n3, "vertices") }?;
    let f = unsafe { slice_ref(phi, n_nodes, "phi") }?;
    Ok((p, sc, r, t, v, f))
}

/// [`undex_bem3d_field`] beside a rigid structure (`rigid`; NULL: none, then `ws` as for
/// [`undex_bem3d_field`]): φ, velocity, ∂φ/∂t and pressure (SI) at the host points with the
/// structure's double layer, `UNDEX_STATUS_OUT_OF_RANGE` for a point inside the structure as for
/// one inside the bubble; `ws` of `undex_bem3d_field_rigid_workspace_len`. `out` written only on
/// success.
///
/// # Safety
/// As [`undex_bem3d_field`]; `rigid` NULL or a readable [`Rigid3d`] with readable buffers.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn undex_bem3d_field_rigid(
    params: *const Bubble3dParams,
    scaling: *const BemScaling,
    rigid: *const Rigid3d,
    triangles: *const u32,
    n_triangles: usize,
    vertices: *const f64,
    phi: *const f64,
    n_nodes: usize,
    n_points: usize,
    points: *const f64,
    out: *mut Field3dSample,
    ws: *mut f64,
    ws_len: usize,
) -> Status {
    guard(|| {
        check_count(n_nodes, "n_nodes")?;
        check_points(n_points)?;
        let p3 = mul(3, n_points, "3 n_points")?;
        // SAFETY: caller contract.
        let (p, sc, r, t, v, f) = unsafe {
            rigid_field_views(
                params,
                scaling,
                rigid,
                (triangles, n_triangles),
                (vertices, phi, n_nodes),
                Buf::of("points", points, p3),
                &[Buf::of("out", out, n_points), Buf::of("ws", ws, ws_len)],
            )
        }?;
        let pts = unsafe { slice_ref(points, p3, "points") }?;
        check_coords(pts, "points")?;
        let rs = unsafe { rigid_view(p, r) }?;
        let o = unsafe { slice_mut(out, n_points, "out") }?;
        let w = unsafe { slice_mut(ws, ws_len, "ws") }?;
        // SAFETY: [f64; 3] has the size and alignment of three f64 and no padding.
        let pts = unsafe { core::slice::from_raw_parts(pts.as_ptr() as *const [f64; 3], n_points) };
        field_at_si_rigid(p, rs.as_ref(), sc, t, v, f, pts, o, w)
    })
}

/// The load on a rigid structure beside the bubble (`undex::bem3d::field::rigid_load_si`): the
/// surface velocity [m/s] (`velocity_out`, 3 n_rigid doubles) and pressure [Pa] (`pressure_out`,
/// n_rigid doubles) at the structure's nodes, p = p∞ − ρ(∂φ/∂t + ½|u|² + g (x − x_ref)·up) with
/// ∂φ/∂t from the mixed second problem; `ws` of `undex_bem3d_field_rigid_workspace_len(n_nodes,
/// n_rigid, 0)`. Outputs written only on success.
///
/// # Safety
/// As [`undex_bem3d_field_rigid`]; `rigid` non-NULL; the outputs writable for their lengths.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn undex_bem3d_rigid_load(
    params: *const Bubble3dParams,
    scaling: *const BemScaling,
    rigid: *const Rigid3d,
    triangles: *const u32,
    n_triangles: usize,
    vertices: *const f64,
    phi: *const f64,
    n_nodes: usize,
    velocity_out: *mut f64,
    pressure_out: *mut f64,
    n_rigid: usize,
    ws: *mut f64,
    ws_len: usize,
) -> Status {
    guard(|| {
        check_count(n_nodes, "n_nodes")?;
        check_count(n_rigid, "n_rigid")?;
        if rigid.is_null() {
            return Err(Error::NullPointer { what: "rigid" });
        }
        let n3 = mul(3, n_rigid, "3 n_rigid")?;
        // SAFETY: caller contract.
        let (p, sc, r, t, v, f) = unsafe {
            rigid_field_views(
                params,
                scaling,
                rigid,
                (triangles, n_triangles),
                (vertices, phi, n_nodes),
                Buf::of("none", core::ptr::null::<f64>(), 0),
                &[
                    Buf::of("velocity_out", velocity_out, n3),
                    Buf::of("pressure_out", pressure_out, n_rigid),
                    Buf::of("ws", ws, ws_len),
                ],
            )
        }?;
        let rs = unsafe { rigid_view(p, r) }?.ok_or(Error::NullPointer { what: "rigid" })?;
        if rs.n_nodes() != n_rigid {
            return Err(Error::LengthMismatch {
                what: "n_rigid (the structure's node count)",
                expected: rs.n_nodes(),
                got: n_rigid,
            });
        }
        let vo = unsafe { slice_mut(velocity_out, n3, "velocity_out") }?;
        let po = unsafe { slice_mut(pressure_out, n_rigid, "pressure_out") }?;
        let w = unsafe { slice_mut(ws, ws_len, "ws") }?;
        rigid_load_si(p, &rs, sc, t, v, f, vo, po, w)
    })
}
