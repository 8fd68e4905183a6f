//! The flow of a 3-D bubble state at host points: φ, ∇φ, ∂φ/∂t and the pressure
//! p = p∞ − ρ (∂φ/∂t + ½|∇φ|² + g (x − x_ref)·up) (unsteady Bernoulli equation; gravity along
//! −`up`, the undisturbed pressure p∞ at `x_ref`), the 3-D counterpart of [`crate::bem::field`].
//!
//! * **φ and ∇φ**: Green's representation formula in the water, `φ(y) = Σ_j D_j(y) φ_j − Σ_j S_j(y) q_j`
//!   (`q = ∂φ/∂n` from the boundary solve, the wall by the image `y → R y`), and its gradient from
//!   the gradients of the panel integrals, [`influence_gradient_exact`], closed form for every
//!   point off the surface (see below).
//! * **∂φ/∂t** is a second harmonic field (decaying, ∂/∂n = 0 on the wall). Its Dirichlet data on
//!   the bubble follow from the nodes moving with the fluid: `φ_t = Dφ/Dt − |∇φ|²` (= the dynamic
//!   condition `1 − ½|∇φ|² − ε (V_ref/V)^λ − δ² (x − x_ref)·up`), from [`super::bubble::node_rates`];
//!   its normal derivative `q_t` from a second Dirichlet → Neumann problem on the same matrices
//!   (`S q_t = (K − diag c) φ_t`, the auxiliary problem of Blake, Taib & Doherty 1986, J. Fluid
//!   Mech. 170, §2, as the axisymmetric field). The same representation formula with (φ_t, q_t)
//!   then gives ∂φ/∂t anywhere in the water.
//!
//! [`Flow3d::new`] prepares a state (one [`super::bubble::refresh`] for q and the node rates, one
//! assembly of S and K with the image and one LU for q_t: the cost of two RK stages), then
//! [`Flow3d::at`] costs one pass over the panels per point (two with a wall).
//!
//! **Panel gradients.** With the notation of [`super::panel`] (`w` the height over the panel's
//! plane, `ρ₀` the foot, per edge `u_k`, `l_k`, `t_k`, `l±`, `R±`, `R₀`, `f_k`) and the edge
//! integrals `E0_k = ∫ ds/R³ = (l⁺R⁻ − l⁻R⁺)/(R₀² R⁺R⁻)` (rationalised to
//! `(l⁺² − l⁻²)/(R⁺R⁻(l⁺R⁻ + l⁻R⁺))` when the foot lies beyond the edge's ends),
//! `E1_k = ∫ s ds/R³ = 1/R⁻ − 1/R⁺` and `J_jk = ∫_edge N_j/R³ ds = (N_j(ρ₀) + t_k g_j·u_k) E0_k + (g_j·l_k) E1_k`:
//!
//! * `4π ∇S_j = N_j(ρ₀) ∫(ρ−ρ₀)/R³ + T g_j − 4π D_j n`, with
//!   `T g = g ∫1/R − Σ_k (t_k f_k u_k + (R⁺ − R⁻) l_k)(u_k·g)` (the tensor `∫(ρ−ρ₀)⊗(ρ−ρ₀)/R³` by
//!   one integration by parts in the plane);
//! * `4π ∇D_j = g_j Ω − w Σ_k u_k J_jk − n (Σ_k t_k J_jk + Σ_k (g_j·u_k) f_k)`: the in-plane part
//!   by moving the derivative from `ρ₀` to the integration point (one edge integral), the normal
//!   part from `∂_w(w/R³) = Δ_ρ(1/R)` (Laplace's equation) and Green's identity on the triangle.
//!
//! Beyond [`FAR_RATIO`] panel sizes the 7-point rule (degree 5) of the same kernels is used, where
//! the closed forms would lose digits to cancellation.
//!
//! Units: the nondimensional ones of [`super::bubble`] ([`Flow3d::at`]); [`Flow3d::at_si`] and
//! [`field_at_si`] take the points in metres (the state's frame times the length scale) and return
//! SI with a [`BemScaling`] (a unit scaling, `BemScaling::from_si(1, 1, 0, 1)`, returns the
//! nondimensional values with the pressure as (p − p_v)/Δp).
//!
//! ```
//! use undex::bem3d::bubble::{start, workspace_len};
//! use undex::bem3d::field::{flow_workspace_len, Flow3d};
//! use undex::bem3d::{sphere_counts, sphere_mesh, Bubble3dParams, Bubble3dState, SphereBase};
//! let (nn, nt) = sphere_counts(SphereBase::Icosahedron, 4).unwrap();
//! let (mut x, mut tri) = (vec![0.0; 3 * nn], vec![0u32; 3 * nt]);
//! sphere_mesh(SphereBase::Icosahedron, 4, 0.5, [0.0; 3], &mut x, &mut tri).unwrap();
//! // a bubble of radius 0.5 at rest, gas at ε = 2 (Rayleigh–Plesset: R R̈ = p_g − 1)
//! let p = Bubble3dParams::benchmark(2.0, 1.4, 4.0 / 3.0 * std::f64::consts::PI * 0.125);
//! let (mut phi, mut st) = (vec![0.0; nn], Bubble3dState::default());
//! let mut ws = vec![0.0; workspace_len(nn)];
//! start(&p, &tri, 0.5, [0.0; 3], 0.0, &mut st, &mut x, &mut phi, &mut ws).unwrap();
//! let mut fws = vec![0.0; flow_workspace_len(nn)];
//! let flow = Flow3d::new(&p, &tri, &x, &phi, &mut fws).unwrap();
//! let s = flow.at(&[0.0, 0.6, 0.8]).unwrap(); // r = 1
//! // at rest: p − p∞ = R² R̈ / r = 0.5 (p_g − 1), p∞ = 1
//! assert!((s.pressure - 1.5).abs() < 1e-2 * 0.5);
//! ```

use super::assemble::Mesh;
use super::bubble::{node_rates, normal_derivative, refresh, workspace_len as bubble_workspace_len};
use super::bubble::{refresh_rigid, rigid_potential, workspace_len_rigid};
use super::bubble::{Bubble3dParams, Bubble3dState};
use super::panel::{cross, dot, normal_area, solid_angle, sub, PanelGeom, PanelInfluence};
use super::rigid::{mixed_solve_into, mixed_workspace_len, RigidSurface};
use crate::bem::linalg::{lu_factor, lu_solve};
use crate::bem::BemScaling;
use crate::error::{Error, Result};
use crate::math::{abs, ln, sqrt, PI};

/// 1/(4π).
const INV_4PI: f64 = 1.0 / (4.0 * PI);

/// Distance from a panel's centroid, in longest edges, beyond which [`influence_gradient`] uses the
/// 7-point rule: its error there is below 1e-9 of a coefficient, and the closed forms' cancellation
/// (≈ (d/h)² ε) is still below 1e-12.
pub const FAR_RATIO: f64 = 30.0;

/// Gradients with respect to the point `x` of a panel's single- and double-layer coefficients
/// ([`PanelInfluence`]): `slp[j]` = ∇S_j [1], `dlp[j]` = ∇D_j [1/m], j the panel's vertex.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C)]
pub struct PanelGradient {
    /// ∇S_j, j = vertex 0, 1, 2 of the panel.
    pub slp: [[f64; 3]; 3],
    /// ∇D_j, j = vertex 0, 1, 2 of the panel.
    pub dlp: [[f64; 3]; 3],
}

/// Per-edge quantities of the closed forms.
#[derive(Clone, Copy, Default)]
struct Edge {
    u: [f64; 3],
    l: [f64; 3],
    t: f64,
    f: f64,
    e0: f64,
    e1: f64,
    rd: f64,
}

/// Edge `k` of panel `a` seen from `x` (`dv`, `rv`: vertex offsets from `x` and their lengths).
fn edge(a: &[[f64; 3]; 3], n: &[f64; 3], w: f64, dv: &[[f64; 3]; 3], rv: &[f64; 3], k: usize) -> Edge {
    let (p, q) = (k, (k + 1) % 3);
    let e = sub(&a[q], &a[p]);
    let len = sqrt(dot(&e, &e));
    let l = e.map(|c| c / len);
    let u = cross(&l, n);
    let t = dot(&dv[p], &u);
    let (lm, lp) = (dot(&dv[p], &l), dot(&dv[q], &l));
    let (rm, rp) = (rv[p], rv[q]);
    let r02 = t * t + w * w;
    // ln((R⁺ + l⁺)/(R⁻ + l⁻)) without cancellation; infinite only for a point on the edge
    let f = if lm >= 0.0 {
        ln((rp + lp) / (rm + lm))
    } else if lp <= 0.0 {
        ln((rm - lm) / (rp - lp))
    } else {
        ln((rp + lp) * (rm - lm) / r02)
    };
    let e0 = if lm * lp > 0.0 {
        (lp - lm) * (lp + lm) / (rp * rm * (lp * rm + lm * rp))
    } else {
        (lp * rm - lm * rp) / (r02 * rp * rm)
    };
    Edge {
        u,
        l,
        t,
        f,
        e0,
        e1: 1.0 / rm - 1.0 / rp,
        rd: rp - rm,
    }
}

/// Exact single- and double-layer coefficients of panel `a` at `x` and their gradients with respect
/// to `x` (module doc), for `x` off the panel (on it the gradients are singular: non-finite values).
/// A degenerate panel gives zeros.
pub fn influence_gradient_exact(x: &[f64; 3], a: &[[f64; 3]; 3]) -> (PanelInfluence, PanelGradient) {
    let (n, area) = normal_area(a);
    let mut f = PanelInfluence::default();
    let mut gr = PanelGradient::default();
    if !(area > 0.0) {
        return (f, gr);
    }
    let w = dot(&sub(x, &a[0]), &n);
    let dv = [sub(&a[0], x), sub(&a[1], x), sub(&a[2], x)];
    let rv = dv.map(|d| sqrt(dot(&d, &d)));
    let ed: [Edge; 3] = core::array::from_fn(|k| edge(a, &n, w, &dv, &rv, k));
    let (mut i1, mut irho, mut irho3) = (0.0, [0.0; 3], [0.0; 3]); // ∫1/R, ∫(ρ−ρ₀)/R, ∫(ρ−ρ₀)/R³
    for (k, e) in ed.iter().enumerate() {
        let (p, q) = (k, (k + 1) % 3);
        let lm = dot(&dv[p], &e.l);
        let lp = dot(&dv[q], &e.l);
        let r02 = e.t * e.t + w * w;
        let aw = abs(w);
        let beta = crate::math::atan2(e.t * lp, r02 + aw * rv[q]) - crate::math::atan2(e.t * lm, r02 + aw * rv[p]);
        i1 += e.t * e.f - aw * beta;
        let s = 0.5 * (r02 * e.f + lp * rv[q] - lm * rv[p]);
        for d in 0..3 {
            irho[d] += s * e.u[d];
            irho3[d] -= e.f * e.u[d];
        }
    }
    let omega = solid_angle(x, a);
    for j in 0..3 {
        // g_j = n × (a_{j+2} − a_{j+1}) / 2A; N_j(ρ₀) = g_j·(x − a_{j+1})
        let c = cross(&n, &sub(&a[(j + 2) % 3], &a[(j + 1) % 3]));
        let g = c.map(|v| v / (2.0 * area));
        let nj = dot(&g, &sub(x, &a[(j + 1) % 3]));
        f.slp[j] = INV_4PI * (nj * i1 + dot(&g, &irho));
        f.dlp[j] = INV_4PI * (nj * omega + w * dot(&g, &irho3));
        let mut tg = g.map(|v| v * i1);
        let (mut tj, mut uf, mut uj) = (0.0, 0.0, [0.0; 3]);
        for e in &ed {
            let gu = dot(&g, &e.u);
            let jj = (nj + e.t * gu) * e.e0 + dot(&g, &e.l) * e.e1;
            tj += e.t * jj;
            uf += gu * e.f;
            for d in 0..3 {
                tg[d] -= (e.t * e.f * e.u[d] + e.rd * e.l[d]) * gu;
                uj[d] += e.u[d] * jj;
            }
        }
        for d in 0..3 {
            gr.slp[j][d] = INV_4PI * (nj * irho3[d] + tg[d]) - f.dlp[j] * n[d];
            gr.dlp[j][d] = INV_4PI * (g[d] * omega - w * uj[d] - (tj + uf) * n[d]);
        }
    }
    (f, gr)
}

/// Radon's 7-point rule (degree 5; Stroud 1971, T2:5-1), the panel integrals' own.
use super::panel::TRI7 as RADON7;

/// [`influence_gradient_exact`] within [`FAR_RATIO`] panel sizes of the panel's centroid, the
/// 7-point rule beyond.
pub fn influence_gradient(x: &[f64; 3], g: &PanelGeom) -> (PanelInfluence, PanelGradient) {
    let dc = sub(x, &g.c);
    if dot(&dc, &dc) <= FAR_RATIO * FAR_RATIO * g.h2 {
        return influence_gradient_exact(x, &g.a);
    }
    let mut f = PanelInfluence::default();
    let mut gr = PanelGradient::default();
    for (lam, wq) in RADON7 {
        let y: [f64; 3] = core::array::from_fn(|d| lam[0] * g.a[0][d] + lam[1] * g.a[1][d] + lam[2] * g.a[2][d]);
        let r = sub(x, &y);
        let ir = 1.0 / sqrt(dot(&r, &r));
        let ir3 = ir * ir * ir;
        let rn = dot(&r, &g.n);
        let s = wq * g.area * INV_4PI;
        for j in 0..3 {
            let c = s * lam[j];
            f.slp[j] += c * ir;
            f.dlp[j] += c * rn * ir3;
            for d in 0..3 {
                gr.slp[j][d] -= c * r[d] * ir3;
                gr.dlp[j][d] += c * (g.n[d] * ir3 - 3.0 * rn * r[d] * ir3 * ir * ir);
            }
        }
    }
    (f, gr)
}

/// φ, ∇φ, ∂φ/∂t and the pressure at one point: nondimensional from [`Flow3d::at`] (pressure as
/// (p − p_v)/Δp), SI from [`Flow3d::at_si`].
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Field3dSample {
    /// Velocity potential φ [m²/s].
    pub phi: f64,
    /// Velocity ∇φ [m/s].
    pub velocity: [f64; 3],
    /// ∂φ/∂t [m²/s²].
    pub phi_t: f64,
    /// Pressure p∞ − ρ (φ_t + ½|∇φ|² + g (x − x_ref)·up) [Pa].
    pub pressure: f64,
}

/// Doubles per [`Field3dSample`].
const SAMPLE_LEN: usize = 6;

impl Field3dSample {
    fn to_array(self) -> [f64; SAMPLE_LEN] {
        let u = self.velocity;
        [self.phi, u[0], u[1], u[2], self.phi_t, self.pressure]
    }

    fn from_slice(v: &[f64]) -> Self {
        Field3dSample {
            phi: v[0],
            velocity: [v[1], v[2], v[3]],
            phi_t: v[4],
            pressure: v[5],
        }
    }
}

/// Rows of the double-layer matrix held at once by the q_t solve (the stepper's block).
use super::bubble::ROW_BLOCK;

/// The scratch part of a [`Flow3d`] workspace: the refresh of the bubble, then S, its pivots and
/// `ROW_BLOCK` rows of K.
const fn scratch_len(n: usize) -> usize {
    let a = bubble_workspace_len(n);
    let b = n.saturating_mul(n).saturating_add(n.saturating_mul(ROW_BLOCK + 1));
    if a > b {
        a
    } else {
        b
    }
}

/// Workspace (f64) of [`Flow3d::new`] for `n` nodes (saturating).
pub const fn flow_workspace_len(n: usize) -> usize {
    scratch_len(n).saturating_add(n.saturating_mul(7))
}

/// Workspace (f64) of [`Flow3d::new_rigid`] for `n` bubble nodes beside a structure of `n_r` nodes:
/// the scratch of the rigid refresh or of the second mixed solve, whichever is longer, then
/// `7 n + 2 n_r` (`None` on overflow; `n_r = 0` is not [`flow_workspace_len`]: use that one
/// without a structure).
pub const fn flow_workspace_len_rigid(n: usize, n_r: usize) -> Option<usize> {
    let (a, b) = match (workspace_len_rigid(n, n_r), mixed_workspace_len(n, n_r)) {
        (Some(a), Some(b)) => (a, b),
        _ => return None,
    };
    let scratch = if a > b { a } else { b };
    match n.checked_mul(7) {
        Some(s7) => match scratch.checked_add(s7) {
            Some(v) => match n_r.checked_mul(2) {
                Some(r2) => v.checked_add(r2),
                None => None,
            },
            None => None,
        },
        None => None,
    }
}

/// Workspace (f64) of [`field_at_si`] for `n` nodes and `m` points (saturating).
pub const fn field_workspace_len(n: usize, m: usize) -> usize {
    flow_workspace_len(n).saturating_add(m.saturating_mul(SAMPLE_LEN))
}

/// The flow of one 3-D bubble state prepared for evaluation at any number of points: both boundary
/// problems solved, in the caller's workspace.
pub struct Flow3d<'a> {
    p: Bubble3dParams,
    mesh: Mesh<'a>,
    phi: &'a [f64],
    q: &'a [f64],
    phit: &'a [f64],
    qt: &'a [f64],
    p_gas: f64,
    /// The structure beside the bubble: its mesh, φ and φ_t at its nodes (∂/∂n of both 0).
    rigid: Option<(Mesh<'a>, &'a [f64], &'a [f64])>,
}

impl<'a> Flow3d<'a> {
    /// Solves the two boundary problems of the state (`x`: 3n node coordinates, `phi`: n, triangles
    /// `tri` counter-clockwise seen from the water) with parameters `p`, in `ws`
    /// ([`flow_workspace_len`]`(n)`). Errors: those of [`super::bubble::refresh`] (bad parameters
    /// or surface, a closed film), a short workspace, a singular or non-finite solve.
    pub fn new(p: &Bubble3dParams, tri: &'a [u32], x: &'a [f64], phi: &'a [f64], ws: &'a mut [f64]) -> Result<Self> {
        p.validate()?;
        let n = phi.len();
        let need = flow_workspace_len(n);
        if ws.len() < need {
            return Err(Error::WorkspaceTooSmall {
                needed: need,
                got: ws.len(),
            });
        }
        let (scratch, rest) = ws.split_at_mut(scratch_len(n));
        let (q, rest) = rest.split_at_mut(n);
        let (vel, rest) = rest.split_at_mut(3 * n);
        let (phit, rest) = rest.split_at_mut(n);
        let (qt, _) = rest.split_at_mut(n);
        let mut st = Bubble3dState {
            n_nodes: n,
            ..Default::default()
        };
        let bw = &mut scratch[..bubble_workspace_len(n)];
        refresh(p, &mut st, tri, x, phi, bw)?;
        surface_data(&st, bw, q, vel, phit)?;
        let mesh = Mesh::new(x, tri)?;
        neumann_with_image(p, &mesh, phit, scratch, qt)?;
        Ok(Flow3d {
            p: *p,
            mesh,
            phi,
            q,
            phit,
            qt,
            p_gas: st.diag.p_gas,
            rigid: None,
        })
    }

    /// [`Self::new`] beside a rigid structure (`None`: [`Self::new`]): both boundary problems are
    /// the mixed ones of [`super::rigid`] (∂φ/∂n = ∂φ_t/∂n = 0 on the fixed structure), `ws` of
    /// [`flow_workspace_len_rigid`]`(n, n_r)`; [`Self::at`] then adds the structure's double layer
    /// (φ and φ_t at its nodes) and refuses points inside it. φ and φ_t on the structure:
    /// [`Self::rigid_phi`], [`Self::rigid_phi_t`].
    pub fn new_rigid(
        p: &Bubble3dParams,
        rigid: Option<&RigidSurface<'a>>,
        tri: &'a [u32],
        x: &'a [f64],
        phi: &'a [f64],
        ws: &'a mut [f64],
    ) -> Result<Self> {
        let Some(r) = rigid else {
            return Self::new(p, tri, x, phi, ws);
        };
        p.validate()?;
        let (n, nr) = (phi.len(), r.n_nodes());
        let need = flow_workspace_len_rigid(n, nr).unwrap_or(usize::MAX);
        if ws.len() < need {
            return Err(Error::WorkspaceTooSmall {
                needed: need,
                got: ws.len(),
            });
        }
        let (scratch, rest) = ws.split_at_mut(need - 7 * n - 2 * nr);
        let (q, rest) = rest.split_at_mut(n);
        let (vel, rest) = rest.split_at_mut(3 * n);
        let (phit, rest) = rest.split_at_mut(n);
        let (qt, rest) = rest.split_at_mut(n);
        let (phir, rest) = rest.split_at_mut(nr);
        let (phitr, _) = rest.split_at_mut(nr);
        let mut st = Bubble3dState {
            n_nodes: n,
            ..Default::default()
        };
        let bw = &mut scratch[..workspace_len_rigid(n, nr).unwrap_or(usize::MAX)];
        refresh_rigid(p, Some(r), &mut st, tri, x, phi, bw)?;
        surface_data(&st, bw, q, vel, phit)?;
        rigid_potential(&st, nr, bw, phir)?;
        let mesh = Mesh::new(x, tri)?;
        let m = n + nr;
        let (a, rest) = scratch.split_at_mut(m * m);
        let (piv, rest) = rest.split_at_mut(m);
        let sol = &mut rest[..m];
        mixed_solve_into(p, &mesh, phit, r, a, piv, sol)?;
        qt.copy_from_slice(&sol[..n]);
        phitr.copy_from_slice(&sol[n..]);
        Ok(Flow3d {
            p: *p,
            mesh,
            phi,
            q,
            phit,
            qt,
            p_gas: st.diag.p_gas,
            rigid: Some((*r.mesh(), phir, phitr)),
        })
    }

    /// φ at the structure's nodes (empty without a structure).
    pub fn rigid_phi(&self) -> &[f64] {
        self.rigid.as_ref().map_or(&[], |r| r.1)
    }

    /// The flow on the structure's surface at its nodes: the velocity (3 per node; tangential, the
    /// area-weighted mean of the linear elements' surface gradients of φ projected on the plane of
    /// the area-weighted node normal, as the bubble's) into `velocity`, and the pressure
    /// `1 − φ_t − ½|u|² − δ² (x − x_ref)·up` (nondimensional, the convention of [`Self::at`]) into
    /// `pressure` (1 per node): the load on the structure. Errors: no structure (`InvalidState`),
    /// lengths, a non-finite result; outputs written only on success.
    pub fn rigid_surface(&self, velocity: &mut [f64], pressure: &mut [f64]) -> Result<()> {
        let Some((m, _, _)) = &self.rigid else {
            return Err(Error::InvalidState {
                what: "no rigid structure in this flow (Flow3d::new_rigid)",
            });
        };
        let nr = m.n_nodes();
        if velocity.len() != 3 * nr || pressure.len() != nr {
            return Err(Error::LengthMismatch {
                what: "structure surface outputs (velocity 3 n_r, pressure n_r)",
                expected: nr,
                got: pressure.len(),
            });
        }
        let node = |i: usize| self.rigid_node(i);
        // check every node first, then write: nothing written on error
        for i in 0..nr {
            let (u, pr) = node(i);
            if !(u.iter().all(|v| v.is_finite()) && pr.is_finite()) {
                return Err(Error::NonFinite {
                    what: "structure surface flow",
                });
            }
        }
        for i in 0..nr {
            let (u, pr) = node(i);
            velocity[3 * i..3 * i + 3].copy_from_slice(&u);
            pressure[i] = pr;
        }
        Ok(())
    }

    /// Velocity and pressure (nondimensional) at structure node `i` ([`Self::rigid_surface`]);
    /// zeros without a structure.
    fn rigid_node(&self, i: usize) -> ([f64; 3], f64) {
        let Some((m, phir, phitr)) = &self.rigid else {
            return ([0.0; 3], 0.0);
        };
        let d2 = self.p.delta * self.p.delta;
        let u = surface_velocity(m, phir, i);
        let h = dot(&sub(&m.node(i), &self.p.x_ref), &self.p.up);
        (u, 1.0 - phitr[i] - 0.5 * dot(&u, &u) - d2 * h)
    }

    /// ∂φ/∂t at the structure's nodes (empty without a structure).
    pub fn rigid_phi_t(&self) -> &[f64] {
        self.rigid.as_ref().map_or(&[], |r| r.2)
    }

    /// ∂φ/∂n at the nodes (outward from the bubble).
    pub fn q(&self) -> &[f64] {
        self.q
    }

    /// ∂φ/∂t at the nodes.
    pub fn phi_t(&self) -> &[f64] {
        self.phit
    }

    /// ∂(∂φ/∂t)/∂n at the nodes.
    pub fn q_t(&self) -> &[f64] {
        self.qt
    }

    /// Gas pressure ε (V_ref/V)^λ of the state [-].
    pub fn gas_pressure(&self) -> f64 {
        self.p_gas
    }

    /// The flow at the point `y` (nondimensional, the state's frame). Errors:
    /// [`Error::OutOfRange`] for a point inside the bubble (winding number of the surface above ½)
    /// or behind the wall, [`Error::NonFinite`] for a non-finite point or result (a point on the
    /// surface).
    pub fn at(&self, y: &[f64; 3]) -> Result<Field3dSample> {
        if !y.iter().all(|v| v.is_finite()) {
            return Err(Error::NonFinite { what: "field point" });
        }
        let p = &self.p;
        let gap = dot(&sub(y, &p.wall_point), &p.wall_normal);
        // a point on the wall plane (to rounding) is in the water
        if p.has_wall != 0 && gap < -1e-12 * (1.0 + sqrt(dot(y, y))) {
            return Err(Error::OutOfRange {
                what: "field point behind the wall (distance from the wall plane)",
                value: gap,
                min: 0.0,
                max: f64::MAX,
            });
        }
        let mut acc = [0.0; 10]; // φ, ∇φ, φ_t, ∇φ_t, solid angle
        self.accumulate(y, false, &mut acc);
        if let Some((rm, phir, phitr)) = &self.rigid {
            let mut ar = [0.0; 10];
            accumulate_panels(rm, phir, None, phitr, None, y, false, &mut ar);
            let winding = -ar[9] / (4.0 * PI);
            if !(winding < 0.5) {
                return Err(Error::OutOfRange {
                    what: "field point inside the rigid structure (winding number of its surface)",
                    value: winding,
                    min: 0.0,
                    max: 0.5,
                });
            }
            for k in 0..8 {
                acc[k] += ar[k];
            }
        }
        let winding = -acc[9] / (4.0 * PI);
        if !(winding < 0.5) {
            return Err(Error::OutOfRange {
                what: "field point inside the bubble (winding number of the surface)",
                value: winding,
                min: 0.0,
                max: 0.5,
            });
        }
        if p.has_wall != 0 {
            let yi = reflect(p, y);
            let mut ai = [0.0; 10];
            self.accumulate(&yi, true, &mut ai);
            if let Some((rm, phir, phitr)) = &self.rigid {
                accumulate_panels(rm, phir, None, phitr, None, &yi, true, &mut ai);
            }
            // ∇ of φ(R y) is R ∇φ(R y): reflect the image's gradients
            for off in [1, 5] {
                let g = reflect_vec(p, &[ai[off], ai[off + 1], ai[off + 2]]);
                ai[off..off + 3].copy_from_slice(&g);
            }
            for k in 0..8 {
                acc[k] += ai[k];
            }
        }
        let u = [acc[1], acc[2], acc[3]];
        let h = dot(&sub(y, &p.x_ref), &p.up);
        let pressure = 1.0 - acc[4] - 0.5 * dot(&u, &u) - p.delta * p.delta * h;
        let s = Field3dSample {
            phi: acc[0],
            velocity: u,
            phi_t: acc[4],
            pressure,
        };
        if !s.to_array().iter().all(|v| v.is_finite()) {
            return Err(Error::NonFinite {
                what: "3-D BEM field at a point (on the bubble surface?)",
            });
        }
        Ok(s)
    }

    /// [`Self::at`] for a point `y_m` in metres (the state's frame times `sc.length`), SI results.
    pub fn at_si(&self, sc: &BemScaling, y_m: &[f64; 3]) -> Result<Field3dSample> {
        let v = self.at(&y_m.map(|c| c / sc.length))?;
        let s = Field3dSample {
            phi: v.phi * sc.potential(),
            velocity: v.velocity.map(|c| c * sc.velocity),
            phi_t: v.phi_t * sc.velocity * sc.velocity,
            pressure: sc.pressure_si(v.pressure),
        };
        if !s.to_array().iter().all(|v| v.is_finite()) {
            return Err(Error::NonFinite {
                what: "3-D BEM field at a point (SI)",
            });
        }
        Ok(s)
    }

    /// Adds the representation formula's sums at `y` over the bubble's panels into `acc`: φ, ∇φ,
    /// φ_t, ∇φ_t, and (when not `image`) the total solid angle.
    fn accumulate(&self, y: &[f64; 3], image: bool, acc: &mut [f64; 10]) {
        accumulate_panels(
            &self.mesh,
            self.phi,
            Some(self.q),
            self.phit,
            Some(self.qt),
            y,
            image,
            acc,
        );
    }
}

/// The representation formula's sums at `y` over the panels of `m` with nodal φ, ∂φ/∂n (`None`: 0,
/// a rigid structure), φ_t, ∂φ_t/∂n into `acc` (φ, ∇φ, φ_t, ∇φ_t; the solid angle when not `image`).
#[allow(clippy::too_many_arguments)]
fn accumulate_panels(
    m: &Mesh<'_>,
    phi: &[f64],
    q: Option<&[f64]>,
    phit: &[f64],
    qt: Option<&[f64]>,
    y: &[f64; 3],
    image: bool,
    acc: &mut [f64; 10],
) {
    for t in 0..m.n_triangles() {
        let idx = m.triangle(t);
        let (f, g) = influence_gradient(y, &PanelGeom::new(&m.panel(t)));
        for j in 0..3 {
            let i = idx[j];
            let (ph, pt) = (phi[i], phit[i]);
            let (qi, qti) = (q.map_or(0.0, |q| q[i]), qt.map_or(0.0, |q| q[i]));
            acc[0] += f.dlp[j] * ph - f.slp[j] * qi;
            acc[4] += f.dlp[j] * pt - f.slp[j] * qti;
            for d in 0..3 {
                acc[1 + d] += g.dlp[j][d] * ph - g.slp[j][d] * qi;
                acc[5 + d] += g.dlp[j][d] * pt - g.slp[j][d] * qti;
            }
            if !image {
                acc[9] += 4.0 * PI * f.dlp[j];
            }
        }
    }
}

/// ∂φ/∂n, the node velocities and φ_t = Dφ/Dt − |u|² (the nodes move with the fluid) of a
/// refreshed state from its workspace.
fn surface_data(st: &Bubble3dState, bw: &[f64], q: &mut [f64], vel: &mut [f64], phit: &mut [f64]) -> Result<()> {
    normal_derivative(st, bw, q)?;
    node_rates(st, bw, vel, phit)?;
    for i in 0..q.len() {
        let u = [vel[3 * i], vel[3 * i + 1], vel[3 * i + 2]];
        phit[i] -= dot(&u, &u);
    }
    Ok(())
}

/// Surface velocity of φ (nodal values `phi` on `m`) at node `i`: the area-weighted mean of the
/// linear elements' surface gradients over the node's triangles, projected on the plane of the
/// area-weighted node normal (a pass over the triangles per node: O(n T), small beside the dense
/// solve the structure already costs).
fn surface_velocity(m: &Mesh<'_>, phi: &[f64], i: usize) -> [f64; 3] {
    let (mut g, mut nrm, mut w) = ([0.0; 3], [0.0; 3], 0.0);
    for t in 0..m.n_triangles() {
        let idx = m.triangle(t);
        if !idx.contains(&i) {
            continue;
        }
        let a = m.panel(t);
        let nn = cross(&sub(&a[1], &a[0]), &sub(&a[2], &a[0])); // 2 A n
        let area2 = sqrt(dot(&nn, &nn));
        let un: [f64; 3] = core::array::from_fn(|k| nn[k] / area2);
        for j in 0..3 {
            // ∇N_j = n × (a_{j+2} − a_{j+1}) / 2A, weighted by 2A
            let e = cross(&un, &sub(&a[(j + 2) % 3], &a[(j + 1) % 3]));
            for k in 0..3 {
                g[k] += phi[idx[j]] * e[k];
            }
        }
        for k in 0..3 {
            nrm[k] += nn[k];
        }
        w += area2;
    }
    let l = sqrt(dot(&nrm, &nrm));
    let nv = nrm.map(|c| c / l);
    let gi = g.map(|c| c / w);
    let gn = dot(&gi, &nv);
    core::array::from_fn(|k| gi[k] - gn * nv[k])
}

/// Reflection of the point `x` in the wall plane.
fn reflect(p: &Bubble3dParams, x: &[f64; 3]) -> [f64; 3] {
    let d = dot(&sub(x, &p.wall_point), &p.wall_normal);
    core::array::from_fn(|k| x[k] - 2.0 * d * p.wall_normal[k])
}

/// Reflection of the vector `v` in the wall plane.
fn reflect_vec(p: &Bubble3dParams, v: &[f64; 3]) -> [f64; 3] {
    let d = dot(v, &p.wall_normal);
    core::array::from_fn(|k| v[k] - 2.0 * d * p.wall_normal[k])
}

/// The exterior Dirichlet → Neumann problem of the bubble's equation (the matrices of
/// [`super::bubble`]: S and K at the nodes with the wall image, the free term `c_i = 1 + Σ_j K⁰_ij`
/// from the direct part): `S qt = (K − diag c) u`, in `scratch` (n² + 17 n).
fn neumann_with_image(
    p: &Bubble3dParams,
    mesh: &Mesh<'_>,
    u: &[f64],
    scratch: &mut [f64],
    qt: &mut [f64],
) -> Result<()> {
    let n = mesh.n_nodes();
    let (s, rest) = scratch.split_at_mut(n * n);
    let (piv, rest) = rest.split_at_mut(n);
    super::bubble::assemble_dirichlet(p, mesh, u, s, &mut rest[..ROW_BLOCK * n], qt);
    lu_factor(s, n, piv)?;
    lu_solve(s, n, piv, qt);
    if !qt.iter().all(|v| v.is_finite()) {
        return Err(Error::NonFinite {
            what: "3-D BEM dphi_t/dn",
        });
    }
    Ok(())
}

/// φ, ∇φ, ∂φ/∂t and the pressure (SI, module doc) at the points `points_m` ([m], the state's frame
/// times `sc.length`) of the nondimensional state (`x`, `phi`, triangles `tri`) with parameters `p`,
/// into `out` (one sample per point); `ws` has [`field_workspace_len`]`(n, m)` elements. All or
/// nothing: on any error (a point inside the bubble or behind the wall, a bad state, a short
/// buffer) `out` is left as it was.
#[allow(clippy::too_many_arguments)]
pub fn field_at_si(
    p: &Bubble3dParams,
    sc: &BemScaling,
    tri: &[u32],
    x: &[f64],
    phi: &[f64],
    points_m: &[[f64; 3]],
    out: &mut [Field3dSample],
    ws: &mut [f64],
) -> Result<()> {
    field_at_si_rigid(p, None, sc, tri, x, phi, points_m, out, ws)
}

/// Workspace (f64) of [`field_at_si_rigid`] for `n` bubble nodes, a structure of `n_r` nodes
/// (0: none, [`field_workspace_len`]) and `m` points; `None` on overflow.
pub const fn field_workspace_len_rigid(n: usize, n_r: usize, m: usize) -> Option<usize> {
    let flow = if n_r == 0 {
        flow_workspace_len(n)
    } else {
        match flow_workspace_len_rigid(n, n_r) {
            Some(v) => v,
            None => return None,
        }
    };
    match m.checked_mul(SAMPLE_LEN) {
        Some(ms) => flow.checked_add(ms),
        None => None,
    }
}

/// [`field_at_si`] beside a rigid structure ([`Flow3d::new_rigid`]; `None`: [`field_at_si`]);
/// `ws` has [`field_workspace_len_rigid`]`(n, n_r, m)` elements. A point inside the structure is
/// refused as one inside the bubble. All or nothing.
#[allow(clippy::too_many_arguments)]
pub fn field_at_si_rigid(
    p: &Bubble3dParams,
    rigid: Option<&RigidSurface<'_>>,
    sc: &BemScaling,
    tri: &[u32],
    x: &[f64],
    phi: &[f64],
    points_m: &[[f64; 3]],
    out: &mut [Field3dSample],
    ws: &mut [f64],
) -> Result<()> {
    sc.validate()?;
    let m = points_m.len();
    if out.len() != m {
        return Err(Error::LengthMismatch {
            what: "field samples (one per point)",
            expected: m,
            got: out.len(),
        });
    }
    let nr = rigid.map_or(0, |r| r.n_nodes());
    let need = field_workspace_len_rigid(phi.len(), nr, m).unwrap_or(usize::MAX);
    if ws.len() < need {
        return Err(Error::WorkspaceTooSmall {
            needed: need,
            got: ws.len(),
        });
    }
    let (fws, stage) = ws.split_at_mut(need - m * SAMPLE_LEN);
    let flow = Flow3d::new_rigid(p, rigid, tri, x, phi, fws)?;
    for (pt, dst) in points_m.iter().zip(stage.chunks_exact_mut(SAMPLE_LEN)) {
        dst.copy_from_slice(&flow.at_si(sc, pt)?.to_array());
    }
    for (o, src) in out.iter_mut().zip(stage.chunks_exact(SAMPLE_LEN)) {
        *o = Field3dSample::from_slice(src);
    }
    Ok(())
}

/// The load on the structure in SI ([`Flow3d::rigid_surface`] scaled by `sc`): the surface
/// velocity [m/s] (3 per structure node) and the pressure [Pa] (1 per node) of the state beside
/// `rigid`; `ws` of [`flow_workspace_len_rigid`]`(n, n_r)`. Outputs written only on success.
#[allow(clippy::too_many_arguments)]
pub fn rigid_load_si(
    p: &Bubble3dParams,
    rigid: &RigidSurface<'_>,
    sc: &BemScaling,
    tri: &[u32],
    x: &[f64],
    phi: &[f64],
    velocity: &mut [f64],
    pressure: &mut [f64],
    ws: &mut [f64],
) -> Result<()> {
    sc.validate()?;
    let nr = rigid.n_nodes();
    if velocity.len() != 3 * nr || pressure.len() != nr {
        return Err(Error::LengthMismatch {
            what: "structure load outputs (velocity 3 n_r, pressure n_r)",
            expected: nr,
            got: pressure.len(),
        });
    }
    let flow = Flow3d::new_rigid(p, Some(rigid), tri, x, phi, ws)?;
    for i in 0..nr {
        let (u, pr) = flow.rigid_node(i);
        let (u, pr) = (u.map(|c| c * sc.velocity), sc.pressure_si(pr));
        if !(u.iter().all(|v| v.is_finite()) && pr.is_finite()) {
            return Err(Error::NonFinite {
                what: "structure load (SI)",
            });
        }
    }
    for i in 0..nr {
        let (u, pr) = flow.rigid_node(i);
        velocity[3 * i..3 * i + 3].copy_from_slice(&u.map(|c| c * sc.velocity));
        pressure[i] = sc.pressure_si(pr);
    }
    Ok(())
}

/// The stepping workspace's blocks that [`normal_derivative`] (∂φ/∂n, n) and [`node_rates`]
/// (velocity 3n, then Dφ/Dt n) copy, as read-only views: `(q, rates)`, for a caller that must check
/// them before copying (the C ABI writes its outputs only when they are finite). The offsets follow
/// the workspace layout of [`super::bubble`] (`tests/bem3d_field.rs` checks that these views equal
/// what the two getters copy). Errors as the getters.
pub fn surface_blocks<'w>(st: &Bubble3dState, ws: &'w [f64]) -> Result<(&'w [f64], &'w [f64])> {
    let n = st.n_nodes;
    if st.velocity_valid != 1 {
        return Err(Error::InvalidState {
            what: "no velocity in the workspace (call refresh)",
        });
    }
    let need = bubble_workspace_len(n);
    if n < 4 || ws.len() < need {
        return Err(Error::WorkspaceTooSmall {
            needed: need,
            got: ws.len(),
        });
    }
    // s (n²), piv (n), K rows (16 n), q of the evaluated state (n), q (n), normals and gradients
    // (6 n), area sums (n), y0 (4 n), acc (4 n), k1 (4 n: velocity, Dφ/Dt)
    let q0 = n * n + 18 * n;
    let k1 = n * n + 34 * n;
    Ok((&ws[q0..q0 + n], &ws[k1..k1 + 4 * n]))
}
