//! Three-dimensional bubble dynamics on the panel core (issue 14): a closed surface of flat
//! triangles with linear φ, moved with the fluid, nondimensional as the axisymmetric BEM
//! ([`crate::bem::bubble`]; scales R_max, Δp = p∞ − p_v, √(Δp/ρ), R_max √(ρ/Δp), see
//! [`crate::bem::scaling`]).
//!
//! * **Boundary integral equation** at the nodes (water outside, `n` outward from the bubble):
//!   `c_i φ_i = Σ_j K_ij φ_j − Σ_j S_ij q_j`, `q = ∂φ/∂n`, `S`, `K` the collocation matrices of
//!   [`super::assemble`] with the rigid wall by images: the Green function `G(x, y) + G(x, R y)`,
//!   `R` the reflection in the wall plane (arbitrary unit normal), whose panel integrals over the
//!   real panels are those of the same panel at the reflected collocation point `R x` (`|x − R y| =
//!   |R x − y|`). The free term `c_i = 1 + Σ_j K⁽⁰⁾_ij` comes from the direct part only (the rigid mode;
//!   the image point lies outside the bubble, where the double layer of a closed surface sums to 0).
//! * **Kinematics** (seed eq. 12): `Dx/Dt = ∇φ = P_i ḡ_i + q_i n_i`, `ḡ_i` the area-weighted mean
//!   over the node's triangles of the linear element's (constant) surface gradient, `P_i` the
//!   projection on the plane normal to the area-weighted node normal `n_i`.
//! * **Dynamics** (seed eq. 13 in material form): `Dφ/Dt = 1 + ½|∇φ|² − ε (V_ref/V)^λ − δ² (x − x_ref)·e_up`,
//!   gravity along −`e_up` (any direction).
//! * **Time stepping** as the axisymmetric BEM: classical RK4 with
//!   `Δt = Δφ / (1 + ½ max|u|² + ε (V_ref/V)^λ)` (capped at `dt_max`), the velocity of the new state
//!   solved for after each step and reused as the first stage of the next.
//! * **Mesh regularisation**: every `smooth_every` steps an area-weighted tangential Laplacian
//!   smoothing (each node moved by `ω` times the tangential part of the offset from the
//!   area-weighted centroid of its triangles, Field 1988, Commun. Appl. Numer. Methods 4, "Laplacian
//!   smoothing and Delaunay triangulations", in the area-weighted form; the tangential restriction
//!   keeps the surface in place to second order), φ carried to the new position with the surface
//!   gradient (`φ += ḡ·Δx`). This is the redistribution of Zhang, Yeo, Khoo & Wang 2001 (the seed's
//!   ref. 48) in its simplest form: the nodes slide along the surface, the shape is not smoothed.
//!   Within 0.05 of a wall the axisymmetric BEM's film limiter applies: a node keeps at least the
//!   smallest wall gap of itself and its neighbours before the smoothing.
//! * **Surface fairing** (optional, [`Bubble3dParams::fair_weight`]): with the smoothing, Taubin's
//!   (1995) λ|μ pair of Laplacian passes of the normal offset and φ, which damps the node-to-node
//!   sawtooth of a nearly flat surface next to a wall (the role of the axisymmetric BEM's five-point
//!   filter) without shrinking smooth shapes; optionally only within a wall band
//!   ([`Bubble3dParams::fair_band`]). After the passes the enclosed volume is restored to round-off
//!   by a uniform normal offset (Desbrun et al. 1999's volume restoration, `restore_volume`).
//! * **Local refinement next to the wall** ([`refine_at_wall`], [`WallRefine`]): triangles larger
//!   than `max(h_min, alpha · gap)` are bisected by the conforming longest-edge scheme of
//!   [`super::mesh::refine_marked`] (Rivara 1984) at the edge midpoints, so the refined polyhedron
//!   and φ are the old ones and only the next solve sees the finer panels; the caller's buffers
//!   carry the spare capacity and the workspace grows with the node count (`driver::bubble3d`).
//! * **Jet detector**: the node with the largest inward normal speed −u·n (the jet tip); the
//!   distance from it along its velocity to the first other triangle of the surface (ray–triangle
//!   intersection, Möller & Trumbore 1997) is the jet's remaining gap; it fires below
//!   `jet_distance`.
//! * **Diagnostics**: volume, centroid, Kelvin impulse `I = −∮ φ n dS` (n outward; Blake 1988),
//!   kinetic `−½ ∮ φ q dS`, potential `V − δ² ∫ (x − x_ref)·e_up dV`, gas `ε V_ref (V_ref/V)^{λ−1}/(λ−1)`
//!   and total energy, all exact for the linear elements on the flat triangles.

use super::assemble::Mesh;
use super::panel::{cross, dot, influence_geom, sub, Bem3dRules, PanelGeom};
use super::rigid::RigidSurface;
use crate::bem::bubble::{adiabatic_gas_energy, adiabatic_gas_pressure};
use crate::bem::linalg::{lu_factor, lu_solve};
use crate::error::{finite, positive, Error, Result};
use crate::math::{abs, cbrt, sqrt, PI};

/// Nondimensional parameters of a 3-D bubble run and the numerical controls (the quantities of
/// [`crate::bem::BemParams`], with gravity and the wall in any direction).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bubble3dParams {
    /// Strength ε = p_g0/Δp [-].
    pub epsilon: f64,
    /// Polytropic exponent λ (> 1) [-].
    pub lambda: f64,
    /// Buoyancy parameter δ = √(ρ g R_max/Δp) [-] (0: no gravity).
    pub delta: f64,
    /// Reference volume V_ref at which the gas pressure is ε [-].
    pub v_ref: f64,
    /// Unit vector "up" (gravity acts along −`up`) [-].
    pub up: [f64; 3],
    /// Point where the undisturbed pressure equals p∞ (the inception point) [-].
    pub x_ref: [f64; 3],
    /// A point of the rigid wall plane (when `has_wall` ≠ 0) [-].
    pub wall_point: [f64; 3],
    /// Unit normal of the wall, pointing into the water (toward the bubble) [-].
    pub wall_normal: [f64; 3],
    /// Potential increment Δφ of the time-step rule [-].
    pub dphi: f64,
    /// Largest time step [-].
    pub dt_max: f64,
    /// The jet detector fires when the jet tip is closer than this to the opposite side [-].
    pub jet_distance: f64,
    /// Smallest admissible node–wall gap; below it a step fails with `FilmClosed` [-].
    pub film_gap: f64,
    /// Relaxation ω ∈ [0, 1] of the tangential smoothing [-].
    pub smooth_weight: f64,
    /// Largest admissible relative energy error of a new state (0: no check) [-].
    pub energy_tol: f64,
    /// Smallest admissible time step (0: no check) [-].
    pub dt_min: f64,
    /// 1: rigid plane wall; 0: free field.
    pub has_wall: u32,
    /// Smooth tangentially every this many steps (0: never).
    pub smooth_every: u32,
    /// Taubin weight λ ∈ [0, 0.5] of the surface fairing that runs with the tangential smoothing
    /// (0: none; [`Self::benchmark`] 0): two Laplacian passes of the node's normal offset and of φ,
    /// λ then μ = λ/(0.1 λ − 1), which damp the node-to-node sawtooth and keep smooth shapes
    /// (no shrinking; Taubin 1995) [-]. With it the enclosed volume is restored after the smoothing
    /// and fairing by a uniform normal offset (Desbrun et al. 1999's volume restoration).
    pub fair_weight: f64,
    /// Wall band of the fairing [-] (≥ 0; 0: the whole surface; ignored without a wall): the
    /// fairing weight of a node is `fair_weight` where its wall gap is below `fair_band`, tapers
    /// linearly to 0 at `2 fair_band` and is 0 beyond, so that only the nearly flat surface facing
    /// the wall, where the node-to-node sawtooth grows, is faired and the jet is left alone.
    pub fair_band: f64,
}

impl Bubble3dParams {
    /// Free-field benchmark: strength ε, exponent λ, reference volume `v_ref`, no gravity (up = +z),
    /// Δφ = 0.01, dt_max = 0.01, jet distance 0.05, tangential smoothing ω = 0.5 every 5 steps.
    pub fn benchmark(epsilon: f64, lambda: f64, v_ref: f64) -> Self {
        Bubble3dParams {
            epsilon,
            lambda,
            delta: 0.0,
            v_ref,
            up: [0.0, 0.0, 1.0],
            x_ref: [0.0; 3],
            wall_point: [0.0; 3],
            wall_normal: [0.0, 0.0, 1.0],
            dphi: 0.01,
            dt_max: 0.01,
            jet_distance: 0.05,
            film_gap: 1e-3,
            smooth_weight: 0.5,
            energy_tol: 0.0,
            dt_min: 0.0,
            has_wall: 0,
            smooth_every: 5,
            fair_weight: 0.0,
            fair_band: 0.0,
        }
    }

    /// A bubble of initial radius `r0` centred at the origin (= `x_ref`), a rigid plane wall at the
    /// standoff γ = `gamma` from it on the side `−wall_normal` (`wall_normal` points from the wall
    /// into the water), gravity along −`up` with buoyancy δ = `delta`: the 3-D counterpart of
    /// [`crate::bem::BemParams::near_wall`] (which is the case `up = wall_normal`), for a wall at
    /// any angle to gravity. `wall_normal` and `up` are normalised here; the rest is
    /// [`Self::benchmark`].
    pub fn near_wall(
        epsilon: f64,
        lambda: f64,
        r0: f64,
        gamma: f64,
        delta: f64,
        wall_normal: [f64; 3],
        up: [f64; 3],
    ) -> Self {
        let unit = |v: [f64; 3]| {
            let l = sqrt(dot(&v, &v));
            v.map(|c| c / l)
        };
        let n = unit(wall_normal);
        Bubble3dParams {
            delta,
            up: unit(up),
            has_wall: 1,
            wall_normal: n,
            wall_point: n.map(|c| -gamma * c),
            ..Self::benchmark(epsilon, lambda, 4.0 / 3.0 * PI * r0 * r0 * r0)
        }
    }

    /// Validates the parameters (unit vectors to 1e-9).
    pub fn validate(&self) -> Result<()> {
        finite(self.epsilon, "epsilon")?;
        finite(self.lambda, "lambda")?;
        if self.epsilon < 0.0 || self.delta < 0.0 || !(self.lambda > 1.0) {
            return Err(Error::InvalidParameter {
                what: "need epsilon ≥ 0, delta ≥ 0 and lambda > 1",
            });
        }
        finite(self.delta, "delta")?;
        positive(self.v_ref, "v_ref")?;
        positive(self.dphi, "dphi")?;
        positive(self.dt_max, "dt_max")?;
        positive(self.jet_distance, "jet_distance")?;
        finite(self.film_gap, "film_gap")?;
        for v in [self.up, self.x_ref, self.wall_point, self.wall_normal] {
            for c in v {
                finite(c, "bubble3d vector parameter")?;
            }
        }
        for u in [self.up, self.wall_normal] {
            if !(abs(dot(&u, &u) - 1.0) < 1e-9) {
                return Err(Error::InvalidParameter {
                    what: "up and wall_normal must be unit vectors",
                });
            }
        }
        for (x, what) in [
            (self.smooth_weight, "smooth_weight"),
            (self.energy_tol, "energy_tol"),
            (self.dt_min, "dt_min"),
        ] {
            finite(x, what)?;
            if x < 0.0 {
                return Err(Error::NonPositive { what, value: x });
            }
        }
        finite(self.fair_weight, "fair_weight")?;
        finite(self.fair_band, "fair_band")?;
        if !(0.0..=0.5).contains(&self.fair_weight) || self.fair_band < 0.0 {
            return Err(Error::InvalidParameter {
                what: "fair_weight must be in [0, 0.5] and fair_band ≥ 0",
            });
        }
        if self.smooth_weight > 1.0 || self.has_wall > 1 {
            return Err(Error::InvalidParameter {
                what: "smooth_weight must be ≤ 1 and has_wall 0 or 1",
            });
        }
        Ok(())
    }

    /// Gas pressure ε (V_ref/V)^λ at volume `v` [-].
    #[inline]
    pub fn gas_pressure(&self, v: f64) -> f64 {
        adiabatic_gas_pressure(self.epsilon, self.v_ref, self.lambda, v)
    }

    /// Gas internal energy ε V_ref (V_ref/V)^{λ−1}/(λ − 1) at volume `v` [-].
    #[inline]
    pub fn gas_energy(&self, v: f64) -> f64 {
        adiabatic_gas_energy(self.epsilon, self.v_ref, self.lambda, v)
    }

    /// Signed distance of `x` from the wall plane (positive in the water).
    #[inline]
    fn gap(&self, x: &[f64; 3]) -> f64 {
        dot(&sub(x, &self.wall_point), &self.wall_normal)
    }

    /// Reflection of `x` in the wall plane.
    #[inline]
    fn reflect(&self, x: &[f64; 3]) -> [f64; 3] {
        let d = dot(&sub(x, &self.wall_point), &self.wall_normal);
        core::array::from_fn(|k| x[k] - 2.0 * d * self.wall_normal[k])
    }
}

/// Diagnostics of the current 3-D state (nondimensional).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Bubble3dDiagnostics {
    /// Time [-].
    pub t: f64,
    /// Volume V [-].
    pub volume: f64,
    /// Equivalent radius (3V/4π)^{1/3} [-].
    pub r_eq: f64,
    /// Centroid of the bubble volume [-].
    pub centroid: [f64; 3],
    /// Kelvin impulse −∮ φ n dS (n outward from the bubble) [units R_max³ √(ρ Δp), i.e. N·s].
    pub kelvin: [f64; 3],
    /// Kinetic energy of the water −½ ∮ φ ∂φ/∂n dS [units Δp R_max³].
    pub e_kinetic: f64,
    /// Potential energy V − δ² ∫ (x − x_ref)·up dV [-].
    pub e_potential: f64,
    /// Internal energy of the gas [-].
    pub e_gas: f64,
    /// e_kinetic + e_potential + e_gas [-].
    pub e_total: f64,
    /// Gas pressure [-].
    pub p_gas: f64,
    /// Smallest node–wall gap, or node–structure distance beside a rigid structure (NO_GAP = the
    /// largest finite double, DBL_MAX, in free field) [-].
    pub wall_gap: f64,
    /// Largest node speed [-].
    pub max_speed: f64,
    /// Distance from the jet tip (the node of largest inward normal speed) along its velocity to
    /// the opposite side of the surface (NO_GAP = DBL_MAX when the ray leaves the bubble without a hit) [-].
    pub jet_gap: f64,
    /// Index of that node (as f64).
    pub jet_node: f64,
}

/// Time-stepping state of one 3-D bubble.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Bubble3dState {
    /// Number of nodes.
    pub n_nodes: usize,
    /// Steps taken.
    pub steps: u64,
    /// Time [-].
    pub t: f64,
    /// Last time step [-].
    pub dt: f64,
    /// Time at which the jet detector fired [-].
    pub t_jet: f64,
    /// Speed of the jet tip when it fired [-].
    pub jet_speed: f64,
    /// Unit direction of the jet tip's velocity when it fired.
    pub jet_direction: [f64; 3],
    /// Diagnostics of the current state.
    pub diag: Bubble3dDiagnostics,
    /// Total energy of the start state [-].
    pub e_ref: f64,
    /// Relative energy error |E − E_ref|/|E_ref| of the current state [-].
    pub energy_error: f64,
    /// 1 when the workspace holds the velocity of the current nodes.
    pub velocity_valid: u32,
    /// 1 once the jet detector has fired.
    pub jet_fired: u32,
}

/// Rows of the double-layer matrix held at once (the rest of `K` is never stored).
pub(super) const ROW_BLOCK: usize = 16;

/// Workspace (f64) [`step`] needs for `n` nodes: `n²` for the single-layer matrix and its factors,
/// `(ROW_BLOCK + 32) n` for the rest.
pub const fn workspace_len(n: usize) -> usize {
    n.saturating_mul(n).saturating_add(n.saturating_mul(ROW_BLOCK + 32))
}

struct Work<'a> {
    s: &'a mut [f64],
    piv: &'a mut [f64],
    krow: &'a mut [f64],
    /// ∂φ/∂n of the state being evaluated.
    qs: &'a mut [f64],
    /// ∂φ/∂n of the current nodes.
    q: &'a mut [f64],
    nrm: &'a mut [f64],
    grad: &'a mut [f64],
    wsum: &'a mut [f64],
    y0: &'a mut [f64],
    acc: &'a mut [f64],
    k1: &'a mut [f64],
    k: &'a mut [f64],
    tmp: &'a mut [f64],
    /// The rigid structure beside the bubble and its blocks ([`super::rigid`]), if any.
    rigid: Option<RigidWork<'a>>,
}

/// The mixed solve's blocks of the workspace, after the bubble's own ([`workspace_len_rigid`]).
struct RigidWork<'a> {
    surface: &'a RigidSurface<'a>,
    /// Fingerprint of the structure whose solution the committed blocks hold (2 f64).
    tag: &'a mut [f64],
    a: &'a mut [f64],
    piv: &'a mut [f64],
    /// Solution (q on the bubble, φ on the structure) of the state being evaluated.
    sol: &'a mut [f64],
    /// φ on the structure of the current nodes.
    phir: &'a mut [f64],
}

/// Workspace (f64) of [`start_rigid`], [`step_rigid`], [`refresh_rigid`] for `n` bubble nodes
/// beside a structure of `n_r` nodes: the bubble's [`workspace_len`]`(n)` (same layout, so the
/// getters read it unchanged) followed by the mixed system's `N² + 2N` (`N = n + n_r`), 2 for the
/// structure's fingerprint and `n_r` for φ on the structure; `None` on overflow. (With a structure
/// the bubble's own `n²` block is unused.)
pub const fn workspace_len_rigid(n: usize, n_r: usize) -> Option<usize> {
    let base = workspace_len(n);
    if base == usize::MAX {
        return None;
    }
    match super::rigid::mixed_workspace_len(n, n_r) {
        Some(m) => match base.checked_add(m) {
            Some(v) => v.checked_add(2 + n_r),
            None => None,
        },
        None => None,
    }
}

fn split_work_with<'a>(ws: &'a mut [f64], n: usize, rigid: Option<&'a RigidSurface<'a>>) -> Result<Work<'a>> {
    let nr = rigid.map_or(0, |r| r.n_nodes());
    let need = match rigid {
        None => workspace_len(n),
        Some(_) => workspace_len_rigid(n, nr).unwrap_or(usize::MAX),
    };
    if ws.len() < need {
        return Err(Error::WorkspaceTooSmall {
            needed: need,
            got: ws.len(),
        });
    }
    let (ws, ext) = ws.split_at_mut(workspace_len(n));
    let rigid = rigid.map(|surface| {
        let m = n + nr;
        let (tag, rest) = ext.split_at_mut(2);
        let (a, rest) = rest.split_at_mut(m * m);
        let (piv, rest) = rest.split_at_mut(m);
        let (sol, rest) = rest.split_at_mut(m);
        let (phir, _) = rest.split_at_mut(nr);
        RigidWork {
            surface,
            tag,
            a,
            piv,
            sol,
            phir,
        }
    });
    let (s, rest) = ws.split_at_mut(n * n);
    let (piv, rest) = rest.split_at_mut(n);
    let (krow, rest) = rest.split_at_mut(ROW_BLOCK * n);
    let (qs, rest) = rest.split_at_mut(n);
    let (q, rest) = rest.split_at_mut(n);
    let (nrm, rest) = rest.split_at_mut(3 * n);
    let (grad, rest) = rest.split_at_mut(3 * n);
    let (wsum, rest) = rest.split_at_mut(n);
    let (y0, rest) = rest.split_at_mut(4 * n);
    let (acc, rest) = rest.split_at_mut(4 * n);
    let (k1, rest) = rest.split_at_mut(4 * n);
    let (k, rest) = rest.split_at_mut(4 * n);
    let (tmp, _) = rest.split_at_mut(4 * n);
    Ok(Work {
        s,
        piv,
        krow,
        qs,
        q,
        nrm,
        grad,
        wsum,
        y0,
        acc,
        k1,
        k,
        tmp,
        rigid,
    })
}

#[inline(always)]
fn at3(v: &[f64], i: usize) -> [f64; 3] {
    [v[3 * i], v[3 * i + 1], v[3 * i + 2]]
}

/// Volume moments of the closed surface (divergence theorem over the tetrahedra from the origin):
/// `(V, ∫ x dV)`.
pub fn volume_moments(mesh: &Mesh<'_>) -> (f64, [f64; 3]) {
    let mut v = 0.0;
    let mut m = [0.0; 3];
    for t in 0..mesh.n_triangles() {
        let [a, b, c] = mesh.panel(t);
        let d = dot(&a, &cross(&b, &c)) / 6.0;
        v += d;
        for k in 0..3 {
            m[k] += d * (a[k] + b[k] + c[k]) / 4.0;
        }
    }
    (v, m)
}

/// Result of one evaluation of the right-hand side.
#[derive(Clone, Copy)]
struct Eval {
    volume: f64,
    moment: [f64; 3],
    max_u2: f64,
    p_gas: f64,
    gap: f64,
}

/// The value of [`Bubble3dDiagnostics::wall_gap`] without a wall and of
/// [`Bubble3dDiagnostics::jet_gap`] when the jet ray leaves the bubble without a hit: the largest
/// finite `f64` (`DBL_MAX` in C), so that every diagnostic stays finite.
pub const NO_GAP: f64 = f64::MAX;

/// Smallest node–wall gap ([`NO_GAP`] without a wall).
fn wall_gap(p: &Bubble3dParams, x: &[f64]) -> f64 {
    if p.has_wall == 0 {
        return NO_GAP;
    }
    (0..x.len() / 3).fold(NO_GAP, |g, i| {
        g.min(dot(&sub(&at3(x, i), &p.wall_point), &p.wall_normal))
    })
}

/// Assembles the single-layer matrix (with the wall image) into `w.s` and the right-hand side
/// `(K − diag c) φ` into `w.qs`, the double-layer rows a block at a time.
fn assemble_system(p: &Bubble3dParams, mesh: &Mesh<'_>, phi: &[f64], w: &mut Work<'_>) {
    assemble_dirichlet(p, mesh, phi, w.s, w.krow, w.qs);
}

/// The exterior Dirichlet → Neumann system of the bubble's equation for the surface values `u`:
/// the single-layer matrix S (n × n, with the wall image) into `s` and the right-hand side
/// `(K − diag c) u` into `rhs` (n), with the free term c_i = 1 + Σ_j K⁰_ij from the direct part;
/// the double-layer rows are built [`ROW_BLOCK`] at a time in `krow` (≥ ROW_BLOCK · n). Shared by
/// the stepper (u = φ) and the field's second problem (u = φ_t, [`super::field`]).
pub(super) fn assemble_dirichlet(
    p: &Bubble3dParams,
    mesh: &Mesh<'_>,
    u: &[f64],
    s: &mut [f64],
    krow: &mut [f64],
    rhs: &mut [f64],
) {
    let n = mesh.n_nodes();
    let rules = Bem3dRules::DEFAULT;
    s[..n * n].fill(0.0);
    let mut b0 = 0;
    while b0 < n {
        let b1 = (b0 + ROW_BLOCK).min(n);
        let kr = &mut krow[..(b1 - b0) * n];
        kr.fill(0.0);
        let mut csum = [0.0; ROW_BLOCK];
        for t in 0..mesh.n_triangles() {
            let idx = mesh.triangle(t);
            let g = PanelGeom::new(&mesh.panel(t));
            for r in b0..b1 {
                let x = mesh.node(r);
                let f = influence_geom(&x, &g, idx.contains(&r), &rules);
                let (srow, krow) = (&mut s[r * n..(r + 1) * n], &mut kr[(r - b0) * n..(r - b0 + 1) * n]);
                for j in 0..3 {
                    srow[idx[j]] += f.slp[j];
                    krow[idx[j]] += f.dlp[j];
                    csum[r - b0] += f.dlp[j];
                }
                if p.has_wall != 0 {
                    let fi = influence_geom(&p.reflect(&x), &g, false, &rules);
                    for j in 0..3 {
                        srow[idx[j]] += fi.slp[j];
                        krow[idx[j]] += fi.dlp[j];
                    }
                }
            }
        }
        for r in b0..b1 {
            let krow = &kr[(r - b0) * n..(r - b0 + 1) * n];
            let c = 1.0 + csum[r - b0];
            rhs[r] = krow.iter().zip(u).map(|(k, v)| k * v).sum::<f64>() - c * u[r];
        }
        b0 = b1;
    }
}

/// Area-weighted node normals into `w.nrm` and area-weighted surface gradients of `phi` into
/// `w.grad` (not yet projected), node area sums into `w.wsum`.
fn node_geometry(mesh: &Mesh<'_>, phi: &[f64], w: &mut Work<'_>) {
    w.nrm.fill(0.0);
    w.grad.fill(0.0);
    w.wsum.fill(0.0);
    for t in 0..mesh.n_triangles() {
        let idx = mesh.triangle(t);
        let a = mesh.panel(t);
        let nn = cross(&sub(&a[1], &a[0]), &sub(&a[2], &a[0])); // 2 A n
        let area2 = sqrt(dot(&nn, &nn));
        let un: [f64; 3] = core::array::from_fn(|k| nn[k] / area2);
        // ∇N_j = n × (a_{j+2} − a_{j+1}) / 2A
        let mut g = [0.0; 3];
        for j in 0..3 {
            let e = cross(&un, &sub(&a[(j + 2) % 3], &a[(j + 1) % 3]));
            for k in 0..3 {
                g[k] += phi[idx[j]] * e[k] / area2;
            }
        }
        for &i in &idx {
            for k in 0..3 {
                w.nrm[3 * i + k] += nn[k];
                w.grad[3 * i + k] += area2 * g[k];
            }
            w.wsum[i] += area2;
        }
    }
    let n = mesh.n_nodes();
    for i in 0..n {
        let nv = at3(w.nrm, i);
        let len = sqrt(dot(&nv, &nv));
        for k in 0..3 {
            w.nrm[3 * i + k] = nv[k] / len;
            w.grad[3 * i + k] /= w.wsum[i];
        }
    }
}

/// Tangential part of the node gradient `i` (projected on the plane normal to the node normal).
#[inline]
fn tangential_gradient(w: &Work<'_>, i: usize) -> [f64; 3] {
    let (g, nv) = (at3(w.grad, i), at3(w.nrm, i));
    let gn = dot(&g, &nv);
    core::array::from_fn(|k| g[k] - gn * nv[k])
}

fn check_nodes(n: usize, tri: &[u32], x: &[f64], phi: &[f64]) -> Result<()> {
    if n < 4 || x.len() != 3 * n || phi.len() != n || tri.len() % 3 != 0 || tri.len() < 12 {
        return Err(Error::LengthMismatch {
            what: "3-D bubble arrays (x: 3 n, phi: n, n ≥ 4, triangles: 3 per triangle, ≥ 4)",
            expected: 3 * n,
            got: x.len(),
        });
    }
    Ok(())
}

/// Evaluates the velocity and Dφ/Dt of the state (x, φ) into `kout` (u: 3n, then Dφ/Dt: n), with
/// ∂φ/∂n in `w.qs` and the node geometry in `w.nrm`, `w.grad`.
fn evaluate(
    p: &Bubble3dParams,
    tri: &[u32],
    x: &[f64],
    phi: &[f64],
    w: &mut Work<'_>,
    kout: &mut [f64],
) -> Result<Eval> {
    if !(x.iter().all(|v| v.is_finite()) && phi.iter().all(|v| v.is_finite())) {
        return Err(Error::NonFinite {
            what: "3-D BEM node state",
        });
    }
    let mesh = Mesh::new(x, tri)?;
    let n = mesh.n_nodes();
    let mut gap = wall_gap(p, x);
    if let Some(r) = w.rigid.as_ref() {
        gap = gap.min(super::rigid::structure_gap(&mesh, r.surface));
    }
    if gap < p.film_gap {
        return Err(Error::FilmClosed { gap });
    }
    let (volume, moment) = volume_moments(&mesh);
    if !(volume > 0.0) {
        return Err(Error::NonPositive {
            what: "bubble volume (triangles must be counter-clockwise seen from the water)",
            value: volume,
        });
    }
    match w.rigid.as_mut() {
        None => {
            assemble_system(p, &mesh, phi, w);
            lu_factor(w.s, n, w.piv)?;
            lu_solve(w.s, n, w.piv, w.qs);
        }
        Some(r) => {
            super::rigid::mixed_solve_into(p, &mesh, phi, r.surface, r.a, r.piv, r.sol)?;
            w.qs.copy_from_slice(&r.sol[..n]);
        }
    }
    node_geometry(&mesh, phi, w);
    let p_gas = p.gas_pressure(volume);
    let d2 = p.delta * p.delta;
    let mut max_u2: f64 = 0.0;
    for i in 0..n {
        let gt = tangential_gradient(w, i);
        let nv = at3(w.nrm, i);
        let u: [f64; 3] = core::array::from_fn(|k| gt[k] + w.qs[i] * nv[k]);
        let u2 = dot(&u, &u);
        max_u2 = max_u2.max(u2);
        kout[3 * i..3 * i + 3].copy_from_slice(&u);
        let h = dot(&sub(&mesh.node(i), &p.x_ref), &p.up);
        kout[3 * n + i] = 1.0 + 0.5 * u2 - p_gas - d2 * h;
    }
    if !kout.iter().all(|v| v.is_finite()) {
        return Err(Error::NonFinite {
            what: "3-D BEM node velocity",
        });
    }
    Ok(Eval {
        volume,
        moment,
        max_u2,
        p_gas,
        gap,
    })
}

/// Möller–Trumbore ray–triangle intersection: the ray parameter `s > 0` of the hit, if any.
fn ray_hit(o: &[f64; 3], d: &[f64; 3], a: &[[f64; 3]; 3]) -> Option<f64> {
    let e1 = sub(&a[1], &a[0]);
    let e2 = sub(&a[2], &a[0]);
    let pv = cross(d, &e2);
    let det = dot(&e1, &pv);
    if abs(det) < 1e-300 {
        return None;
    }
    let tv = sub(o, &a[0]);
    let u = dot(&tv, &pv) / det;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let qv = cross(&tv, &e1);
    let v = dot(d, &qv) / det;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let s = dot(&e2, &qv) / det;
    (s > 0.0).then_some(s)
}

/// The jet tip (node of largest inward normal speed) and the distance along its velocity to the
/// first triangle not holding it: `(node, gap, speed, direction)`.
fn jet_probe(mesh: &Mesh<'_>, vel: &[f64], nrm: &[f64]) -> (usize, f64, f64, [f64; 3]) {
    let n = mesh.n_nodes();
    let mut tip = 0;
    let mut best = f64::NEG_INFINITY;
    for i in 0..n {
        let un = -dot(&at3(vel, i), &at3(nrm, i));
        if un > best {
            best = un;
            tip = i;
        }
    }
    let u = at3(vel, tip);
    let speed = sqrt(dot(&u, &u));
    if !(speed > 0.0) {
        return (tip, NO_GAP, 0.0, [0.0; 3]);
    }
    let d: [f64; 3] = core::array::from_fn(|k| u[k] / speed);
    let o = mesh.node(tip);
    let mut gap = NO_GAP;
    for t in 0..mesh.n_triangles() {
        if mesh.triangle(t).contains(&tip) {
            continue;
        }
        if let Some(s) = ray_hit(&o, &d, &mesh.panel(t)) {
            gap = gap.min(s);
        }
    }
    (tip, gap, speed, d)
}

/// Fills `st.diag` for the state (x, φ) just evaluated (∂φ/∂n in `w.qs`, velocity `vel`) and runs
/// the jet detector.
#[allow(clippy::too_many_arguments)]
fn diagnostics(
    p: &Bubble3dParams,
    st: &mut Bubble3dState,
    mesh: &Mesh<'_>,
    phi: &[f64],
    w: &Work<'_>,
    vel: &[f64],
    e: Eval,
) -> Result<()> {
    let mut kel = [0.0; 3];
    let mut ek = 0.0;
    for t in 0..mesh.n_triangles() {
        let idx = mesh.triangle(t);
        let a = mesh.panel(t);
        let nn = cross(&sub(&a[1], &a[0]), &sub(&a[2], &a[0])); // 2 A n
        let (ph, qq) = (idx.map(|i| phi[i]), idx.map(|i| w.qs[i]));
        let psum = ph[0] + ph[1] + ph[2];
        for k in 0..3 {
            kel[k] -= psum / 6.0 * nn[k];
        }
        // ∫ φ q dA = A/12 (Σ φ_j q_j + Σ φ_j Σ q_j), A = |nn|/2
        let pq = ph[0] * qq[0] + ph[1] * qq[1] + ph[2] * qq[2];
        ek -= 0.5 * sqrt(dot(&nn, &nn)) / 24.0 * (pq + psum * (qq[0] + qq[1] + qq[2]));
    }
    let v = e.volume;
    let d2 = p.delta * p.delta;
    let h = dot(&e.moment, &p.up) - dot(&p.x_ref, &p.up) * v;
    let (tip, jet_gap, speed, dir) = jet_probe(mesh, vel, w.nrm);
    let d = &mut st.diag;
    d.t = st.t;
    d.volume = v;
    d.r_eq = cbrt(3.0 * v / (4.0 * PI));
    d.centroid = e.moment.map(|m| m / v);
    d.kelvin = kel;
    d.e_kinetic = ek;
    d.e_potential = v - d2 * h;
    d.e_gas = p.gas_energy(v);
    d.e_total = ek + d.e_potential + d.e_gas;
    d.p_gas = e.p_gas;
    d.wall_gap = e.gap;
    d.max_speed = sqrt(e.max_u2);
    d.jet_gap = jet_gap;
    d.jet_node = tip as f64;
    if st.jet_fired == 0 && jet_gap < p.jet_distance {
        st.jet_fired = 1;
        st.t_jet = st.t;
        st.jet_speed = speed;
        st.jet_direction = dir;
    }
    if st.steps == 0 {
        st.e_ref = d.e_total;
    }
    st.energy_error = abs(d.e_total - st.e_ref) / abs(st.e_ref);
    let all = [
        d.volume,
        d.e_kinetic,
        d.e_total,
        d.p_gas,
        d.max_speed,
        kel[0],
        kel[1],
        kel[2],
    ];
    if !all.iter().all(|x| x.is_finite()) || !st.energy_error.is_finite() {
        return Err(Error::NonFinite {
            what: "3-D BEM diagnostics",
        });
    }
    Ok(())
}

/// Evaluates (x, φ) into `w.k`, `w.qs` and fills the diagnostics of `st`.
fn solve_state(
    p: &Bubble3dParams,
    st: &mut Bubble3dState,
    tri: &[u32],
    x: &[f64],
    phi: &[f64],
    w: &mut Work<'_>,
) -> Result<()> {
    let mut k = core::mem::take(&mut w.k);
    let e = evaluate(p, tri, x, phi, w, k);
    w.k = core::mem::take(&mut k);
    let e = e?;
    st.velocity_valid = 1;
    let mesh = Mesh::new(x, tri)?;
    diagnostics(p, st, &mesh, phi, w, w.k, e)
}

/// [`Error::BemUnresolved`] when the energy error exceeds `energy_tol` or the step is below `dt_min`
/// (each check off at 0), as the axisymmetric BEM's guard.
fn check_resolution(p: &Bubble3dParams, energy_error: f64, t: f64, dt: f64) -> Result<()> {
    if (p.energy_tol > 0.0 && energy_error > p.energy_tol) || dt < p.dt_min {
        return Err(Error::BemUnresolved {
            energy_error,
            energy_tol: p.energy_tol,
            dt,
            dt_min: p.dt_min,
            t,
        });
    }
    Ok(())
}

/// Runs `f` on the node block (x: 3n, φ: n) of `w.y0`.
fn on_y0<R>(w: &mut Work<'_>, f: impl FnOnce(&mut [f64], &mut [f64], &mut Work<'_>) -> Result<R>) -> Result<R> {
    let mut y = core::mem::take(&mut w.y0);
    let n = y.len() / 4;
    let res = {
        let (yx, yp) = y.split_at_mut(3 * n);
        f(yx, yp, w)
    };
    w.y0 = core::mem::take(&mut y);
    res
}

/// Writes a sphere start: the caller's nodes `x` (3n) scaled about `center` so that the polyhedron's
/// volume is exactly `4/3 π radius³`, φ = `phi0`, a fresh state and its velocity; all or nothing.
/// The triangles must be counter-clockwise seen from outside (e.g. [`super::sphere_mesh`]).
#[allow(clippy::too_many_arguments)]
pub fn start(
    p: &Bubble3dParams,
    tri: &[u32],
    radius: f64,
    center: [f64; 3],
    phi0: f64,
    st: &mut Bubble3dState,
    x: &mut [f64],
    phi: &mut [f64],
    ws: &mut [f64],
) -> Result<()> {
    start_rigid(p, None, tri, radius, center, phi0, st, x, phi, ws)
}

/// [`start`] beside a rigid structure ([`super::rigid`]; `None`: [`start`]); `ws` has
/// [`workspace_len_rigid`]`(n, n_r)` f64. φ on the structure: [`rigid_potential`].
#[allow(clippy::too_many_arguments)]
pub fn start_rigid(
    p: &Bubble3dParams,
    rigid: Option<&RigidSurface<'_>>,
    tri: &[u32],
    radius: f64,
    center: [f64; 3],
    phi0: f64,
    st: &mut Bubble3dState,
    x: &mut [f64],
    phi: &mut [f64],
    ws: &mut [f64],
) -> Result<()> {
    p.validate()?;
    positive(radius, "radius")?;
    finite(phi0, "phi0")?;
    let n = phi.len();
    check_nodes(n, tri, x, phi)?;
    let mut w = split_work_with(ws, n, rigid)?;
    let mut s = Bubble3dState {
        n_nodes: n,
        ..Default::default()
    };
    on_y0(&mut w, |yx, yp, w| {
        yx.copy_from_slice(x);
        let (v, _) = volume_moments(&Mesh::new(yx, tri)?);
        let _ = positive(v, "start volume")?;
        let scale = cbrt(4.0 / 3.0 * PI * radius * radius * radius / v);
        for i in 0..n {
            for k in 0..3 {
                yx[3 * i + k] = center[k] + scale * (yx[3 * i + k] - center[k]);
            }
        }
        yp.fill(phi0);
        solve_state(p, &mut s, tri, yx, yp, w)
    })?;
    commit(&mut w, x, phi);
    *st = s;
    Ok(())
}

/// Commit: the nodes in `w.y0` and their velocity become the current state.
fn commit(w: &mut Work<'_>, x: &mut [f64], phi: &mut [f64]) {
    let n = phi.len();
    x.copy_from_slice(&w.y0[..3 * n]);
    phi.copy_from_slice(&w.y0[3 * n..]);
    keep_velocity(w);
}

/// The velocity, ∂φ/∂n (and φ on a structure, with its fingerprint) of the state just solved
/// become those of the current nodes.
fn keep_velocity(w: &mut Work<'_>) {
    w.k1.copy_from_slice(w.k);
    w.q.copy_from_slice(w.qs);
    let n = w.q.len();
    if let Some(r) = w.rigid.as_mut() {
        r.phir.copy_from_slice(&r.sol[n..]);
        r.tag.copy_from_slice(&fingerprint_tag(r.surface));
    }
}

/// The structure's fingerprint as two exactly representable f64.
fn fingerprint_tag(r: &RigidSurface<'_>) -> [f64; 2] {
    let fp = r.fingerprint();
    [(fp >> 32) as f64, (fp & 0xffff_ffff) as f64]
}

/// Solves for the velocity of the current nodes and fills `st.diag` (after setting the nodes by
/// hand); on error `st` and the workspace's velocity are left as they were.
pub fn refresh(
    p: &Bubble3dParams,
    st: &mut Bubble3dState,
    tri: &[u32],
    x: &[f64],
    phi: &[f64],
    ws: &mut [f64],
) -> Result<()> {
    refresh_rigid(p, None, st, tri, x, phi, ws)
}

/// [`refresh`] beside a rigid structure ([`start_rigid`]).
pub fn refresh_rigid(
    p: &Bubble3dParams,
    rigid: Option<&RigidSurface<'_>>,
    st: &mut Bubble3dState,
    tri: &[u32],
    x: &[f64],
    phi: &[f64],
    ws: &mut [f64],
) -> Result<()> {
    p.validate()?;
    let n = st.n_nodes;
    check_nodes(n, tri, x, phi)?;
    let mut w = split_work_with(ws, n, rigid)?;
    let mut s = *st;
    solve_state(p, &mut s, tri, x, phi, &mut w)?;
    keep_velocity(&mut w);
    *st = s;
    Ok(())
}

/// Advances the bubble by one RK4 step (Δt from the Δφ rule), smooths when due, solves for the new
/// velocity, updates the diagnostics and the jet detector. Compute → validate → commit: on error
/// `x`, `phi`, `st` and the velocity held in the workspace are as they were.
pub fn step(
    p: &Bubble3dParams,
    st: &mut Bubble3dState,
    tri: &[u32],
    x: &mut [f64],
    phi: &mut [f64],
    ws: &mut [f64],
) -> Result<()> {
    step_rigid(p, None, st, tri, x, phi, ws)
}

/// [`step`] beside a rigid structure ([`start_rigid`]). A workspace whose velocity was solved with
/// another structure (its fingerprint) is re-solved first, as after [`refine_at_wall`].
pub fn step_rigid(
    p: &Bubble3dParams,
    rigid: Option<&RigidSurface<'_>>,
    st: &mut Bubble3dState,
    tri: &[u32],
    x: &mut [f64],
    phi: &mut [f64],
    ws: &mut [f64],
) -> Result<()> {
    p.validate()?;
    let n = st.n_nodes;
    check_nodes(n, tri, x, phi)?;
    finite(st.t, "3-D BEM state time")?;
    let mut w = split_work_with(ws, n, rigid)?;
    let mut s = *st;
    let stale = w
        .rigid
        .as_ref()
        .is_some_and(|r| r.tag[..] != fingerprint_tag(r.surface)[..]);
    if s.velocity_valid != 1 || stale {
        s.velocity_valid = 0;
        solve_state(p, &mut s, tri, x, phi, &mut w)?;
        keep_velocity(&mut w);
    }
    let ms = s.diag.max_speed;
    let dt = (p.dphi / (1.0 + 0.5 * ms * ms + s.diag.p_gas)).min(p.dt_max);
    if !(dt.is_finite() && dt > 0.0 && s.t + dt > s.t) {
        return Err(Error::NonPositive {
            what: "3-D BEM time step",
            value: dt,
        });
    }
    check_resolution(p, s.energy_error, s.t, dt)?;
    rk_stages(p, tri, x, phi, &mut w, dt)?;
    s.t += dt;
    s.dt = dt;
    s.steps += 1;
    on_y0(&mut w, |yx, yp, w| {
        if p.smooth_every > 0 && s.steps % p.smooth_every as u64 == 0 && p.smooth_weight > 0.0 {
            regularise(p, tri, yx, yp, w)?;
        }
        solve_state(p, &mut s, tri, yx, yp, w)
    })?;
    check_resolution(p, s.energy_error, s.t, dt)?;
    commit(&mut w, x, phi);
    *st = s;
    Ok(())
}

/// Stages 2–4 of classical RK4 from (x, φ) with velocity `w.k1`; the new state goes to `w.y0`.
fn rk_stages(p: &Bubble3dParams, tri: &[u32], x: &[f64], phi: &[f64], w: &mut Work<'_>, dt: f64) -> Result<()> {
    let coef = [0.5 * dt, 0.5 * dt, dt];
    let weight = [2.0, 2.0, 1.0];
    w.acc.copy_from_slice(w.k1);
    for stage in 0..3 {
        let kk: &[f64] = if stage == 0 { w.k1 } else { w.k };
        combine(x, phi, kk, coef[stage], w.y0);
        let mut k = core::mem::take(&mut w.k);
        let e = on_y0(w, |yx, yp, w| evaluate(p, tri, yx, yp, w, &mut *k));
        w.k = core::mem::take(&mut k);
        e?;
        for (a, b) in w.acc.iter_mut().zip(w.k.iter()) {
            *a += weight[stage] * b;
        }
    }
    combine(x, phi, w.acc, dt / 6.0, w.y0);
    Ok(())
}

/// `out` ← (x, φ) + `c` · `k`.
fn combine(x: &[f64], phi: &[f64], k: &[f64], c: f64, out: &mut [f64]) {
    let n3 = x.len();
    for i in 0..n3 {
        out[i] = x[i] + c * k[i];
    }
    for i in 0..phi.len() {
        out[n3 + i] = phi[i] + c * k[n3 + i];
    }
}

/// Wall gap below which the smoothing is limited (the axisymmetric BEM's `FILM_BAND`, 0.05 R_max).
const FILM_BAND: f64 = 0.05;

/// The neighbourhood sums both mesh passes use, from the current surface: node normals, gradients
/// and area sums ([`node_geometry`]), then in `w.tmp` the area-weighted sum of the triangle
/// centroids (3n) and the smallest wall gap over the node's triangles (n, `f64::MAX` without a
/// wall), in `w.acc` the area-weighted sum of the triangles' mean φ (n). (`w.acc` is free after the
/// RK stages.)
fn node_stencil(p: &Bubble3dParams, tri: &[u32], x: &[f64], phi: &[f64], w: &mut Work<'_>) -> Result<()> {
    let n = phi.len();
    let mesh = Mesh::new(x, tri)?;
    node_geometry(&mesh, phi, w);
    let (c, gmin) = w.tmp.split_at_mut(3 * n);
    c.fill(0.0);
    gmin[..n].fill(f64::MAX);
    w.acc[..n].fill(0.0);
    for t in 0..mesh.n_triangles() {
        let idx = mesh.triangle(t);
        let a = mesh.panel(t);
        let nn = cross(&sub(&a[1], &a[0]), &sub(&a[2], &a[0]));
        let area2 = sqrt(dot(&nn, &nn));
        let g3 = if p.has_wall != 0 {
            a.iter().map(|xi| p.gap(xi)).fold(f64::MAX, f64::min)
        } else {
            f64::MAX
        };
        let pm = (phi[idx[0]] + phi[idx[1]] + phi[idx[2]]) / 3.0;
        for &i in &idx {
            for k in 0..3 {
                c[3 * i + k] += area2 * (a[0][k] + a[1][k] + a[2][k]) / 3.0;
            }
            w.acc[i] += area2 * pm;
            gmin[i] = gmin[i].min(g3);
        }
    }
    Ok(())
}

/// The film limiter of both mesh passes: with a wall, the move `d` of a node at `xi` whose
/// neighbourhood's smallest gap `gm` is below [`FILM_BAND`] is shortened (not turned) so that the
/// node keeps at least that gap.
fn film_limit(p: &Bubble3dParams, xi: &[f64; 3], gm: f64, d: [f64; 3]) -> [f64; 3] {
    if p.has_wall == 0 {
        return d;
    }
    let g = p.gap(xi);
    let toward = dot(&d, &p.wall_normal);
    if gm < FILM_BAND && toward < 0.0 && g + toward < gm {
        let s = ((gm - g) / toward).clamp(0.0, 1.0);
        d.map(|v| s * v)
    } else {
        d
    }
}

/// Area-weighted tangential Laplacian smoothing with relaxation `p.smooth_weight` (module doc), φ
/// carried along with the surface gradient; the neighbourhood of [`node_stencil`].
///
/// **Film limiter** (the axisymmetric BEM's, [`crate::bem::bubble`]; [`film_limit`]): with a wall,
/// a node whose gap is below [`FILM_BAND`] keeps at least the smallest gap of itself and its
/// neighbours before the smoothing: on the high-curvature rim of a thin film the tangent-plane
/// move cuts the chord toward the wall, which step after step closed the film numerically.
fn smooth_tangential(p: &Bubble3dParams, tri: &[u32], x: &mut [f64], phi: &mut [f64], w: &mut Work<'_>) -> Result<()> {
    let n = phi.len();
    let omega = p.smooth_weight;
    node_stencil(p, tri, x, phi, w)?;
    for i in 0..n {
        let xi = at3(x, i);
        let ci: [f64; 3] = core::array::from_fn(|k| w.tmp[3 * i + k] / w.wsum[i]);
        let nv = at3(w.nrm, i);
        let d = sub(&ci, &xi);
        let dn = dot(&d, &nv);
        let dt: [f64; 3] = core::array::from_fn(|k| omega * (d[k] - dn * nv[k]));
        let dt = film_limit(p, &xi, w.tmp[3 * n + i], dt);
        let gt = tangential_gradient(w, i);
        phi[i] += dot(&gt, &dt);
        for k in 0..3 {
            x[3 * i + k] += dt[k];
        }
    }
    Ok(())
}

/// Local refinement of the bubble surface next to the wall ([`refine_at_wall`]): a triangle is
/// refined when its size `h = √(4A/√3)` (the side of the equilateral triangle of its area `A`;
/// one 4-triangle split halves it) exceeds `max(h_min, alpha · gap)`, `gap` the smallest wall gap
/// of its corners, so that the panels facing a thin film come down to `h_min` and the mesh is
/// graded away from the wall (a size at most `alpha` times the distance to the wall).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallRefine {
    /// Smallest triangle size the criterion asks for [-] (> 0).
    pub h_min: f64,
    /// Grading: largest size / wall gap away from the film [-] (≥ 0).
    pub alpha: f64,
}

impl WallRefine {
    /// Validates the controls.
    pub fn validate(&self) -> Result<()> {
        positive(self.h_min, "wall refinement h_min")?;
        finite(self.alpha, "wall refinement alpha")?;
        if self.alpha < 0.0 {
            return Err(Error::NonPositive {
                what: "wall refinement alpha",
                value: self.alpha,
            });
        }
        Ok(())
    }

    /// Whether the triangle with corners `c` is to be refined (never without a wall).
    pub fn wants(&self, p: &Bubble3dParams, c: &[[f64; 3]; 3]) -> bool {
        if p.has_wall == 0 {
            return false;
        }
        let gap = c
            .iter()
            .map(|x| dot(&sub(x, &p.wall_point), &p.wall_normal))
            .fold(f64::MAX, f64::min);
        let nn = cross(&sub(&c[1], &c[0]), &sub(&c[2], &c[0])); // 2 A n
        let h2 = 2.0 * sqrt(dot(&nn, &nn)) / sqrt(3.0); // 4 A/√3
        let lim = self.h_min.max(self.alpha * gap);
        h2 > lim * lim
    }
}

/// One pass of local refinement next to the wall ([`WallRefine`]) of the current surface by
/// conforming longest-edge bisection ([`super::mesh::refine_marked`], edge midpoints: the refined
/// polyhedron is the old one, its volume and φ (linear on each triangle) unchanged, so only the
/// resolution of the next solve changes). `x`, `phi`, `tri` hold `st.n_nodes` nodes and `n_tri`
/// triangles and have spare capacity for the new ones; `keys`, `mids` are scratch of
/// [`super::mesh::refine_scratch_len`]`(n_tri)`. Returns the new `(n_nodes, n_tri)`; when they
/// changed, `st.n_nodes` is updated and the velocity marked invalid: call [`refresh`] with a
/// workspace of [`workspace_len`] for the new node count before the next [`step`] (which would
/// otherwise solve for it itself). All or nothing (a capacity shortfall is
/// `WorkspaceTooSmall { needed, got }`).
#[allow(clippy::too_many_arguments)]
pub fn refine_at_wall(
    p: &Bubble3dParams,
    r: &WallRefine,
    st: &mut Bubble3dState,
    x: &mut [f64],
    phi: &mut [f64],
    tri: &mut [u32],
    n_tri: usize,
    keys: &mut [u64],
    mids: &mut [u32],
) -> Result<(usize, usize)> {
    p.validate()?;
    r.validate()?;
    let n = st.n_nodes;
    let (nn, nt) = super::mesh::refine_marked(
        x,
        phi,
        n,
        tri,
        n_tri,
        super::mesh::EdgeSplit::Midpoint,
        keys,
        mids,
        |_, c| r.wants(p, c),
    )?;
    if (nn, nt) != (n, n_tri) {
        st.n_nodes = nn;
        st.velocity_valid = 0;
    }
    Ok((nn, nt))
}

/// Weight (0 … 1) of the fairing at a node with wall gap `gap` ([`Bubble3dParams::fair_band`]):
/// 1 within the band, a linear taper to 0 at twice the band, 0 beyond; 1 everywhere without a
/// wall or a band.
fn fair_taper(p: &Bubble3dParams, gap: f64) -> f64 {
    if p.has_wall == 0 || p.fair_band <= 0.0 {
        1.0
    } else {
        (2.0 - gap / p.fair_band).clamp(0.0, 1.0)
    }
}

/// One pass of the surface fairing ([`Bubble3dParams::fair_weight`]): every node moved by `lam`
/// times the normal part of the offset to the area-weighted centroid of its triangles, φ by `lam`
/// times the offset of the area-weighted mean of φ over them (the linear element's mean), both
/// with the old geometry and scaled by [`fair_taper`]; the film limiter of [`smooth_tangential`].
/// Taubin 1995 ("A signal processing approach to fair surface design", SIGGRAPH): the pair λ,
/// μ = λ/(0.1 λ − 1) has the pass band k < 0.1 of the (normalised) Laplacian, so the sawtooth
/// (k ≈ 1–2) is damped by a factor ≈ 0.6–0.8 per pair at λ = 0.33 and the sphere's curvature
/// (k ≈ h²) is kept. The neighbourhood of [`node_stencil`].
fn fair_pass(
    p: &Bubble3dParams,
    tri: &[u32],
    x: &mut [f64],
    phi: &mut [f64],
    w: &mut Work<'_>,
    lam: f64,
) -> Result<()> {
    let n = phi.len();
    node_stencil(p, tri, x, phi, w)?;
    for i in 0..n {
        let xi = at3(x, i);
        let li = lam * fair_taper(p, p.gap(&xi));
        if li == 0.0 {
            continue;
        }
        let nv = at3(w.nrm, i);
        let dn = (0..3)
            .map(|k| (w.tmp[3 * i + k] / w.wsum[i] - xi[k]) * nv[k])
            .sum::<f64>();
        let dx = film_limit(p, &xi, w.tmp[3 * n + i], core::array::from_fn(|k| li * dn * nv[k]));
        for k in 0..3 {
            x[3 * i + k] += dx[k];
        }
        phi[i] += li * (w.acc[i] / w.wsum[i] - phi[i]);
    }
    Ok(())
}

/// Iterations at most of [`restore_volume`] (each shrinks the volume error by the relative change
/// of the surface's area under the offset, ≈ 10⁻³; round-off is reached in 3–4).
const VOLUME_ITERATIONS: usize = 8;

/// Restores the enclosed volume `v0` after the mesh passes by a uniform offset `d` along the node
/// normals of every node outside the film band (with a wall, nodes whose gap is below
/// [`FILM_BAND`] stay where the film limiter put them), the volume restoration of Desbrun, Meyer,
/// Schröder & Barr 1999 ("Implicit fairing of irregular meshes using diffusion and curvature flow",
/// SIGGRAPH, §5.3) done as a normal offset instead of their scaling about the centroid (which would
/// move the nodes facing the wall toward it). `d` solves `V(d) = v0` by the chord method with the
/// slope `dV/dd = Σ_i |Σ_t 2A_t n_t| / 6` (the exact derivative at `d = 0`), to round-off; φ moves
/// with the node as `φ += q d` (`q` = ∂φ/∂n of the step's start state, `w.q`). Uses `w.tmp` (3n),
/// `w.nrm`.
fn restore_volume(
    p: &Bubble3dParams,
    tri: &[u32],
    x: &mut [f64],
    phi: &mut [f64],
    w: &mut Work<'_>,
    v0: f64,
) -> Result<()> {
    let n = phi.len();
    w.tmp[..3 * n].fill(0.0);
    {
        let mesh = Mesh::new(x, tri)?;
        for t in 0..mesh.n_triangles() {
            let a = mesh.panel(t);
            let nn = cross(&sub(&a[1], &a[0]), &sub(&a[2], &a[0]));
            for &i in &mesh.triangle(t) {
                for k in 0..3 {
                    w.tmp[3 * i + k] += nn[k];
                }
            }
        }
    }
    let movable = |xi: &[f64; 3]| p.has_wall == 0 || p.gap(xi) >= FILM_BAND;
    let mut slope = 0.0;
    for i in 0..n {
        let nv = at3(w.tmp, i);
        let len = sqrt(dot(&nv, &nv));
        let on = movable(&at3(x, i)) && len > 0.0;
        for k in 0..3 {
            w.nrm[3 * i + k] = if on { nv[k] / len } else { 0.0 };
        }
        if on {
            slope += len / 6.0;
        }
    }
    if !(slope > 0.0) {
        return Ok(());
    }
    let mut d_total = 0.0;
    for _ in 0..VOLUME_ITERATIONS {
        let (v, _) = volume_moments(&Mesh::new(x, tri)?);
        let d = (v0 - v) / slope;
        if !(abs(v0 - v) > 4.0 * f64::EPSILON * abs(v0)) || !d.is_finite() {
            break;
        }
        for (xk, nk) in x.iter_mut().zip(w.nrm.iter()) {
            *xk += d * nk;
        }
        d_total += d;
    }
    for i in 0..n {
        if w.nrm[3 * i] != 0.0 || w.nrm[3 * i + 1] != 0.0 || w.nrm[3 * i + 2] != 0.0 {
            phi[i] += w.q[i] * d_total;
        }
    }
    Ok(())
}

/// The mesh passes of a smoothing step: the tangential smoothing, then with
/// [`Bubble3dParams::fair_weight`] the Taubin pair of fairing passes and the volume restoration to
/// the volume before the passes.
fn regularise(p: &Bubble3dParams, tri: &[u32], x: &mut [f64], phi: &mut [f64], w: &mut Work<'_>) -> Result<()> {
    let v0 = volume_moments(&Mesh::new(x, tri)?).0;
    smooth_tangential(p, tri, x, phi, w)?;
    if p.fair_weight > 0.0 {
        let lam = p.fair_weight;
        fair_pass(p, tri, x, phi, w, lam)?;
        fair_pass(p, tri, x, phi, w, lam / (0.1 * lam - 1.0))?;
        restore_volume(p, tri, x, phi, w, v0)?;
    }
    Ok(())
}

/// ∂φ/∂n (outward) at the current nodes, from the velocity held in the workspace (valid after
/// [`start`], [`refresh`] or [`step`]).
pub fn normal_derivative(st: &Bubble3dState, ws: &[f64], q: &mut [f64]) -> Result<()> {
    let n = st.n_nodes;
    if st.velocity_valid != 1 {
        return Err(Error::InvalidState {
            what: "no velocity in the workspace (call refresh)",
        });
    }
    if ws.len() < workspace_len(n) || q.len() != n {
        return Err(Error::LengthMismatch {
            what: "normal derivative output (n) or workspace",
            expected: n,
            got: q.len(),
        });
    }
    let off = n * n + n + ROW_BLOCK * n + n;
    q.copy_from_slice(&ws[off..off + n]);
    Ok(())
}

/// φ on the `n_r` nodes of the structure beside the current nodes (`out`, n_r), from a workspace
/// of [`workspace_len_rigid`] after [`start_rigid`], [`refresh_rigid`] or [`step_rigid`].
pub fn rigid_potential(st: &Bubble3dState, n_r: usize, ws: &[f64], out: &mut [f64]) -> Result<()> {
    let n = st.n_nodes;
    if st.velocity_valid != 1 {
        return Err(Error::InvalidState {
            what: "no velocity in the workspace (call refresh)",
        });
    }
    let need = workspace_len_rigid(n, n_r).unwrap_or(usize::MAX);
    if ws.len() < need || out.len() != n_r {
        return Err(Error::LengthMismatch {
            what: "structure potential output (n_r) or workspace",
            expected: n_r,
            got: out.len(),
        });
    }
    let m = n + n_r;
    let off = workspace_len(n) + 2 + m * m + 2 * m;
    out.copy_from_slice(&ws[off..off + n_r]);
    Ok(())
}

/// Node velocities (3n) and Dφ/Dt (n) of the current nodes, from the workspace.
pub fn node_rates(st: &Bubble3dState, ws: &[f64], vel: &mut [f64], dphidt: &mut [f64]) -> Result<()> {
    let n = st.n_nodes;
    if st.velocity_valid != 1 {
        return Err(Error::InvalidState {
            what: "no velocity in the workspace (call refresh)",
        });
    }
    if ws.len() < workspace_len(n) || vel.len() != 3 * n || dphidt.len() != n {
        return Err(Error::LengthMismatch {
            what: "node rates output (3n and n) or workspace",
            expected: 3 * n,
            got: vel.len(),
        });
    }
    // k1 block: after s, piv, krow, qs, q, nrm, grad, wsum, y0, acc
    let off = n * n + n + ROW_BLOCK * n + 2 * n + 7 * n + 8 * n;
    vel.copy_from_slice(&ws[off..off + 3 * n]);
    dphidt.copy_from_slice(&ws[off + 3 * n..off + 4 * n]);
    Ok(())
}

/// Potential at points `pts` (3 f64 each) in the water from the surface values: the representation
/// formula `u(y) = Σ_j K_j(y) φ_j − Σ_j S_j(y) q_j` with the wall image (`q` from
/// [`normal_derivative`]); `out` has one f64 per point, written only on success. Points on or
/// inside the bubble, or behind the wall, get meaningless values (not checked).
pub fn potential_at(
    p: &Bubble3dParams,
    tri: &[u32],
    x: &[f64],
    phi: &[f64],
    q: &[f64],
    pts: &[f64],
    out: &mut [f64],
) -> Result<()> {
    p.validate()?;
    let mesh = Mesh::new(x, tri)?;
    let n = mesh.n_nodes();
    if phi.len() != n || q.len() != n || pts.len() % 3 != 0 || out.len() != pts.len() / 3 {
        return Err(Error::LengthMismatch {
            what: "potential_at arrays (phi, q: n; pts: 3 per point; out: 1 per point)",
            expected: n,
            got: phi.len(),
        });
    }
    if !(phi.iter().chain(q).chain(pts).all(|v| v.is_finite())) {
        return Err(Error::NonFinite {
            what: "potential_at inputs",
        });
    }
    let rules = Bem3dRules::DEFAULT;
    for (k, o) in out.iter_mut().enumerate() {
        let y = at3(pts, k);
        let yi = p.reflect(&y);
        let mut u = 0.0;
        for t in 0..mesh.n_triangles() {
            let idx = mesh.triangle(t);
            let g = PanelGeom::new(&mesh.panel(t));
            let mut f = influence_geom(&y, &g, false, &rules);
            if p.has_wall != 0 {
                let fi = influence_geom(&yi, &g, false, &rules);
                for j in 0..3 {
                    f.slp[j] += fi.slp[j];
                    f.dlp[j] += fi.dlp[j];
                }
            }
            for j in 0..3 {
                u += f.dlp[j] * phi[idx[j]] - f.slp[j] * q[idx[j]];
            }
        }
        if !u.is_finite() {
            return Err(Error::NonFinite {
                what: "potential at a point",
            });
        }
        *o = u;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bem3d::{sphere_counts, sphere_mesh, SphereBase};

    /// A 320-triangle unit icosphere with uncorrelated radial node noise of ±2 % and a φ of the
    /// same kind, `q` = the radial coordinate (any smooth field): `(tri, x, phi, q)`.
    fn rough_sphere(
        c: [f64; 3],
    ) -> (
        std::vec::Vec<u32>,
        std::vec::Vec<f64>,
        std::vec::Vec<f64>,
        std::vec::Vec<f64>,
    ) {
        let (nn, nt) = sphere_counts(SphereBase::Icosahedron, 4).unwrap();
        let (mut x, mut tri) = (std::vec![0.0; 3 * nn], std::vec![0u32; 3 * nt]);
        sphere_mesh(SphereBase::Icosahedron, 4, 1.0, [0.0; 3], &mut x, &mut tri).unwrap();
        let mut phi = std::vec![0.0; nn];
        let mut q = std::vec![0.0; nn];
        for i in 0..nn {
            let h = libm::sin(12.9898 * i as f64 + 0.3) * 43758.5453; // a hash in [−1, 1]
            let s = 2.0 * (h - libm::floor(h)) - 1.0;
            for k in 0..3 {
                x[3 * i + k] = c[k] + (1.0 + 0.02 * s) * x[3 * i + k];
            }
            phi[i] = -0.2 + 0.01 * s;
            q[i] = 0.3 + 0.1 * x[3 * i + 2];
        }
        (tri, x, phi, q)
    }

    /// Volume restoration (Desbrun et al. 1999, as a normal offset): the volume of a rough sphere
    /// after the smoothing and the Taubin pair equals the volume before to round-off, free and next
    /// to a wall (nodes in the film band held, the fairing in a wall band); without the
    /// restoration the same passes change it by far more (the test can fail).
    #[test]
    fn fairing_keeps_the_volume_to_round_off() {
        let mut free = Bubble3dParams::benchmark(100.0, 1.4, 1.0);
        free.fair_weight = 0.33;
        let mut wall = Bubble3dParams::near_wall(100.0, 1.4, 1.0, 1.04, 0.2, [0.0, 0.0, 1.0], [0.0, 0.0, 1.0]);
        wall.fair_weight = 0.33;
        wall.fair_band = 0.3;
        for p in [free, wall] {
            let (tri, x0, phi0, q) = rough_sphere([0.0; 3]);
            let n = phi0.len();
            let mut ws = std::vec![0.0; workspace_len(n)];
            let v0 = volume_moments(&Mesh::new(&x0, &tri).unwrap()).0;
            let (mut x, mut phi) = (x0.clone(), phi0.clone());
            let (mut xu, mut phu) = (x0.clone(), phi0.clone());
            {
                let mut w = split_work_with(&mut ws, n, None).unwrap();
                w.q.copy_from_slice(&q);
                regularise(&p, &tri, &mut x, &mut phi, &mut w).unwrap();
                // the same passes without the restoration
                smooth_tangential(&p, &tri, &mut xu, &mut phu, &mut w).unwrap();
                fair_pass(&p, &tri, &mut xu, &mut phu, &mut w, 0.33).unwrap();
                fair_pass(&p, &tri, &mut xu, &mut phu, &mut w, 0.33 / (0.033 - 1.0)).unwrap();
            }
            let v1 = volume_moments(&Mesh::new(&x, &tri).unwrap()).0;
            let vu = volume_moments(&Mesh::new(&xu, &tri).unwrap()).0;
            std::println!(
                "wall {}: V0 {v0:.15}, restored {:+.2e}, unrestored {:+.2e} (relative)",
                p.has_wall,
                v1 / v0 - 1.0,
                vu / v0 - 1.0
            );
            assert!((v1 / v0 - 1.0).abs() < 1e-14, "restored volume {v1} against {v0}");
            assert!(
                (vu / v0 - 1.0).abs() > 1e-5,
                "the passes changed the volume only by {}",
                vu / v0 - 1.0
            );
            // the roughness is damped: the rms radial deviation shrinks (a pair damps uncorrelated
            // node noise, k ≈ 1, by ≈ 0.9 and the sawtooth, k ≈ 2, by ≈ 0.6)
            let rough = |x: &[f64]| {
                let r: std::vec::Vec<f64> = x
                    .chunks(3)
                    .map(|v| sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]))
                    .collect();
                let m = r.iter().sum::<f64>() / r.len() as f64;
                sqrt(r.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / r.len() as f64)
            };
            if p.has_wall == 0 {
                std::println!("rms radial deviation {:.4e} → {:.4e}", rough(&x0), rough(&x));
                assert!(rough(&x) < 0.95 * rough(&x0), "{} vs {}", rough(&x), rough(&x0));
            }
        }
    }
}
