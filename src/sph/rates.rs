//! Rates of seed eqs. (1)–(3) for mixed materials, with Monaghan viscosity and the axisymmetric hoop
//! terms.
//!
//! With the pair density ρ* (ρ in Cartesian runs, η = 2π r ρ in the axisymmetric mode, see
//! [`super::geometry`]), the pair "pressure" q (p, or Q = 2π r p) and the pair volume V_j = m_j/ρ*_j:
//!
//! * continuity (seed eq. 1): dρ_i/dt = ρ_i Σ_j V_j v_ij·∇_iW_ij [− ρ_i v_r,i/r_i];
//! * momentum (seed eq. 2, σ = −p I): dv_i/dt = −Σ_j [(q_i + q_j)V_j/ρ*_i + m_j Π_ij] ∇_iW_ij + g
//!   [+ 2π p_i/η_i ê_r];
//! * energy (seed eq. 3): de_i/dt = ½ Σ_j [(q_i + q_j)V_j/ρ*_i] v_ij·∇_iW_ij plus the viscous
//!   heating ½ Σ_j m_j Π_ij ṽ_ij·∇_iW_ij; in the axisymmetric mode instead de_i/dt =
//!   (p_i/ρ_i²) dρ_i/dt plus the same viscous heating (the hoop work is inside dρ/dt),
//!
//! where W is evaluated with h̄_ij = (h_i + h_j)/2, the bracketed terms are the axisymmetric hoop
//! terms, and ṽ is the velocity used for viscosity (the dummy velocity for walls, Adami et al. 2012
//! eq. 23). Since m_i (q_i + q_j)V_j/ρ*_i = m_i m_j (q_i + q_j)/(ρ*_i ρ*_j), the pair forces are
//! antisymmetric: momentum and total energy are conserved to round-off in Cartesian runs (in the
//! axisymmetric mode to truncation error, see [`super::geometry`]).
//!
//! With [`SphParams::visc_reconstruct`], the linear term of Π_ij takes the limited reconstruction of
//! the pair's velocity jump from the particles' velocity gradients ([`velocity_gradient`], computed
//! in one neighbour pass before the rates, in lane groups like the rate pass, with the limiter's
//! extremes swept over the separations it kept; [`super::viscosity::reconstructed_vr`]).
//!
//! With [`SphParams::contact_riemann`], pairs of different fluid materials use the acoustic
//! Riemann pressure p* instead of p_i + p_j and Π_ij, and the contact velocity u* in their work and
//! continuity terms ([`contact_pair`]; Parshikov & Medin 2002).
//!
//! Pressure comes from each particle's own equation of state (`materials[mat[i]]`), scaled by the
//! burn fraction for explosives ([`super::burn`]). EoS errors propagate; a non-finite state is
//! [`Error::ParticleLost`].

use super::burn::burn_fraction_jwl;
use super::correction::{finish, pair_directions, Correction, GradientCorrection};
use super::exec::Avx2;
use super::geometry::{r_eff, ring};
use super::neighbours::{Neighbours, GHOST};
#[cfg(doc)]
use super::viscosity::reconstructed_vr;
use super::viscosity::{mirrored_gradient, monaghan_terms, reconstructed_vr_lanes, right_divide, VelocityGradient};
use super::{Particles, SphParams, WALL};
use crate::eos::{Eos, Material};
use crate::error::{Error, Result};
use crate::kernel::{Kernel, SUPPORT};
use core::mem::MaybeUninit;
// The SSE2 intrinsic on x86-64, which the compiler packs across the lanes of [`pair_core`].
use crate::math::sqrt;

/// The per-particle data the pair loop reads, packed together (one or two cache lines per
/// neighbour). Built by [`pack`].
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Packed<const D: usize> {
    /// Position [m].
    pub x: [f64; D],
    /// Velocity [m/s] (walls: prescribed wall velocity u_w).
    pub v: [f64; D],
    /// Smoothing length [m].
    pub h: f64,
    /// Pair volume V = m/ρ* [m^D].
    pub vol: f64,
    /// q · V, with q = p [Pa] (Cartesian) or 2π r p [Pa m] (axisymmetric), V = m/ρ*.
    pub qv: f64,
    /// Mass [kg] (wall dummies: ρ_w × volume).
    pub m: f64,
    /// Pair density ρ* = ρ or 2π r ρ [kg/m^D].
    pub rs: f64,
    /// Sound speed [m/s].
    pub c: f64,
    /// Velocity for the viscous term [m/s] (walls: dummy velocity ṽ_w).
    pub vv: [f64; D],
    /// Pair pressure q = p or 2π r p.
    pub q: f64,
    /// Density [kg/m³].
    pub rho: f64,
    /// Pressure [Pa] (burn-scaled; walls: extrapolated p_w).
    pub p: f64,
    /// Kind ([`super::FLUID`] or [`WALL`]) as a float (0 or 1).
    pub wall: f64,
    /// 1/ρ* (saves a division per pair).
    pub rs_inv: f64,
    /// Material index as a float (contact pairs are pairs of different materials).
    pub mat: f64,
    /// Ring factor ρ*/ρ: 1 (Cartesian) or 2π r_eff (axisymmetric; negated for mirror ghosts, like q) [m].
    pub ring: f64,
}

impl<const D: usize> Default for Packed<D> {
    fn default() -> Self {
        Packed {
            x: [0.0; D],
            v: [0.0; D],
            h: 1.0,
            vol: 0.0,
            qv: 0.0,
            m: 0.0,
            rs: 1.0,
            c: 0.0,
            vv: [0.0; D],
            q: 0.0,
            rho: 1.0,
            p: 0.0,
            wall: 0.0,
            rs_inv: 1.0,
            mat: 0.0,
            ring: 1.0,
        }
    }
}

impl<const D: usize> Packed<D> {
    /// The mirror image across the axis r = 0: r → −r, v_r → −v_r, Q → −Q (axisymmetric only).
    #[inline(always)]
    pub fn mirrored(&self) -> Self {
        let mut g = *self;
        g.x[0] = -g.x[0];
        g.v[0] = -g.v[0];
        g.vv[0] = -g.vv[0];
        g.q = -g.q;
        g.qv = -g.qv;
        g.ring = -g.ring;
        g
    }

    /// Sets the derived pair quantities (ρ*, V, m, q, qV) from ρ, p, c and the particle's `m` entry
    /// `m_in`: the mass of a fluid particle, the (ring) volume of a wall dummy, whose pair volume is
    /// fixed while its mass follows the extrapolated density (Adami et al. 2012 use fixed dummy volumes).
    #[inline(always)]
    pub fn set_thermo(&mut self, params: &SphParams, rho: f64, p: f64, c: f64, m_in: f64) {
        let f = ring(params.geometry, self.x[0], self.h);
        self.rho = rho;
        self.p = p;
        self.c = c;
        self.rs = f * rho;
        self.rs_inv = 1.0 / self.rs;
        self.ring = f;
        if self.wall != 0.0 {
            self.vol = m_in / f;
            self.m = rho * m_in;
        } else {
            self.m = m_in;
            self.vol = m_in / self.rs;
        }
        self.q = f * (p - params.p_background);
        self.qv = self.q * self.vol;
    }
}

/// Time derivatives of one particle. For wall particles, `dv` is the force the fluid exerts on the
/// dummy divided by its mass (the wall load), and `drho = de = 0`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rate<const D: usize> {
    /// dρ/dt [kg/(m³ s)].
    pub drho: f64,
    /// dv/dt [m/s²].
    pub dv: [f64; D],
    /// de/dt [J/(kg s)].
    pub de: f64,
    /// max_j |μ_ij| over approaching pairs [m/s] (viscous time-step limit).
    pub mu_max: f64,
    /// Viscous heating ½ Σ_j m_j Π_ij ṽ_ij·∇_iW_ij [J/(kg s)] (included in `de`).
    pub heat: f64,
    /// Discrete radial derivative of the radius, D[r] = Σ_j V_j (x_j,0 − x_i,0) ∂W_ij/∂x_i,0 [-]
    /// (≈ 1; normalises the axisymmetric hoop terms, see [`particle_rate`]).
    pub dr: f64,
    /// Σ over contact pairs of 2 V_j (∂W/∂r / r) r_ij (u_i − u*) [1/s] (their part of dρ_i/dt before
    /// the factor ρ_i; the axisymmetric energy equation takes it out of (p_i/ρ_i²) dρ_i/dt, see
    /// [`contact_pair`]).
    pub drho_contact: f64,
    /// Σ over contact pairs of their work rate [J/(kg s)] (included in `de`).
    pub de_contact: f64,
    /// Density diffusion D_i [kg/(m³ s)] ([`SphParams::density_diffusion`]; included in `drho`,
    /// not in `de`).
    pub drho_diff: f64,
}

impl<const D: usize> Default for Rate<D> {
    fn default() -> Self {
        Rate {
            drho: 0.0,
            dv: [0.0; D],
            de: 0.0,
            mu_max: 0.0,
            heat: 0.0,
            dr: 0.0,
            drho_contact: 0.0,
            de_contact: 0.0,
            drho_diff: 0.0,
        }
    }
}

/// EoS pass for one particle: position, velocity and thermodynamic state at time `t` [s].
/// Wall particles get their pressure and density later from [`super::walls`]; here they keep their
/// current values.
#[inline]
pub fn pack_one<const D: usize>(
    i: usize,
    parts: &Particles<'_, D>,
    materials: &[Material],
    params: &SphParams,
    t: f64,
) -> Result<Packed<D>> {
    let (x, v, rho, e) = (parts.x[i], parts.v[i], parts.rho[i], parts.e[i]);
    let ok = rho.is_finite() && e.is_finite() && (0..D).all(|k| x[k].is_finite() && v[k].is_finite());
    if !ok {
        return Err(Error::ParticleLost { particle: i });
    }
    let mut pk = Packed {
        x,
        v,
        vv: v,
        h: parts.h[i],
        m: parts.m[i],
        mat: parts.mat[i] as f64,
        ..Packed::default()
    };
    let mat = &materials[parts.mat[i] as usize];
    let wall = parts.kind[i] == WALL;
    pk.wall = if wall { 1.0 } else { 0.0 };
    let (p, c) = if wall {
        (parts.p[i], parts.c[i])
    } else {
        let (p, c) = mat.pressure_sound_speed(rho, e)?;
        if let Material::Jwl(j) = mat {
            let tl = parts.t_light.get(i).copied().unwrap_or(f64::INFINITY);
            (p * burn_fraction_jwl(j, t, tl, rho, params.burn_width), c)
        } else {
            (p, c)
        }
    };
    pk.set_thermo(params, rho, p, c, parts.m[i]);
    Ok(pk)
}

/// Whether the pair (a, b) gets the contact treatment: [`SphParams::contact_riemann`] is set and
/// a, b are fluid particles of different materials.
#[inline(always)]
pub fn is_contact<const D: usize>(params: &SphParams, a: &Packed<D>, b: &Packed<D>) -> bool {
    params.contact_riemann && a.mat != b.mat && a.wall == 0.0 && b.wall == 0.0
}

/// Linearised (acoustic) Riemann problem of a contact pair along the line of centres, seen from
/// `a` (Parshikov & Medin 2002, JCP 180:358, eqs. 20–21; Inutsuka 2002, JCP 179:238): with
/// `dx` = x_a − x_b, r = |dx|, ê = dx/r, u = v·ê, acoustic impedances Z = ρ c, b on the left
/// and a on the right of the contact,
///
/// p* = (Z_b p_a + Z_a p_b − Z_a Z_b (u_a − u_b))/(Z_a + Z_b),
/// u* = (Z_a u_a + Z_b u_b + p_b − p_a)/(Z_a + Z_b)
///
/// (an approaching pair, u_a − u_b < 0, raises p*). p* is floored at 0, the vacuum limit of the
/// Riemann problem (the linearisation would otherwise put the pair in tension).
///
/// Returns (q_F, q_E, w): q_F = (f_a + f_b)(p* − p_b) replaces the pair pressure q_a + q_b in the
/// momentum equation (f the ring factor, 1 in Cartesian runs; p_b the background pressure), q_E =
/// (f_a + f_b) p* its value in the work term, and w = r (u_a − u*). With the pair force on a
/// F_a = −m_a m_b q_F/(ρ*_a ρ*_b) ∇_aW_ab, a receives the work m_a de_a/dt = −F_a·(v_a − u* ê)
/// (with q_E), i.e. de_a/dt = q_E V_b/ρ*_a (∂W/∂r / r) w; the two sides add up to the power of
/// the pair force (−(F_a·v_a + F_b·v_b)), so total energy is conserved pairwise, and each side
/// gets p* times its own compression relative to the contact. The continuity equation of a contact
/// pair uses the same relative velocity, dρ_a/dt ∋ 2 ρ_a V_b (∂W/∂r / r) w (Parshikov & Medin 2002
/// eq. 25), so that de = (p*/ρ²) dρ holds pair by pair: with v_ab instead (the brief's first
/// version) the work at the contact velocity heats the first water row without compressing it, and
/// it cavitates worse (76 % vs 48 % in `tests/sph_interface.rs`). Seen from b (dx → −dx) p* and
/// the q are the same, u* → −u*, bit for bit.
#[inline(always)]
pub fn contact_pair<const D: usize>(
    params: &SphParams,
    a: &Packed<D>,
    b: &Packed<D>,
    dx: &[f64; D],
    r: f64,
) -> (f64, f64, f64) {
    let (va, vb) = along(&a.v, &b.v, dx);
    let (ua, ub) = (va / r, vb / r);
    let (za, zb) = (a.rho * a.c, b.rho * b.c);
    let zs_inv = 1.0 / (za + zb);
    let ps = ((zb * a.p + za * b.p) - za * zb * (ua - ub)) * zs_inv;
    let ps = if ps > 0.0 { ps } else { 0.0 };
    let us = ((za * ua + zb * ub) + (b.p - a.p)) * zs_inv;
    let fs = a.ring + b.ring;
    (fs * (ps - params.p_background), fs * ps, va - us * r)
}

/// (v_a·x_ab, v_b·x_ab) [m²/s] for the pair's velocities `va`, `vb` and separation `dx`.
#[inline(always)]
fn along<const D: usize>(va: &[f64; D], vb: &[f64; D], dx: &[f64; D]) -> (f64, f64) {
    let mut a = 0.0;
    let mut b = 0.0;
    for k in 0..D {
        a += va[k] * dx[k];
        b += vb[k] * dx[k];
    }
    (a, b)
}

/// Whether the pair (a, b) is a fluid–wall pair with the Riemann wall ([`SphParams::wall_riemann`]).
#[inline(always)]
pub fn is_wall_riemann<const D: usize>(params: &SphParams, a: &Packed<D>, b: &Packed<D>) -> bool {
    params.wall_riemann && a.wall != b.wall
}

/// The Riemann wall (Zhang, Hu & Adams 2017, JCP 335:605, §3.3; the dummy as the mirror image
/// of the fluid, as in Adami, Hu & Adams 2012): the pair of a fluid particle and a dummy, seen from
/// `a` (either may be the dummy), as the acoustic Riemann problem along the line of centres between
/// the fluid particle and a mirror state with the dummy's extrapolated pressure p_w (seed eq. 8),
/// the dummy velocity ṽ_w (normal component mirrored, Adami eqs. 22–23) and the fluid's own
/// impedance Z = ρ c on both sides:
///
/// p* = ½ (p_a + p_b) − ½ Z (u_a − u_b),  u* = ½ (u_a + u_b) (the wall's normal velocity),
///
/// with u = v·ê (ê = x_ab/r; the dummy's ṽ_w). A fluid particle approaching a rigid wall at the
/// speed U (ṽ_w,n = −U) sees p* = p + ρ c U, the acoustic reflection at a rigid wall (water
/// hammer), at once and whatever its distance, instead of the pressure that its own compression
/// has built up so far: the wall pushes back before the particle reaches the dummies. p* is floored
/// at 0 (the vacuum limit). Returns (q_F, q_E, w) as [`contact_pair`] does, used in the same way
/// (the pair's Monaghan Π replaced, work and continuity relative to u*). At rest (u = 0, p_w = p)
/// it is the seed's pair term.
#[inline(always)]
pub fn wall_pair<const D: usize>(
    params: &SphParams,
    a: &Packed<D>,
    b: &Packed<D>,
    dx: &[f64; D],
    r: f64,
) -> (f64, f64, f64) {
    let fluid = if a.wall == 0.0 { a } else { b };
    let (ua_v, ub_v) = (
        if a.wall == 0.0 { &a.v } else { &a.vv },
        if b.wall == 0.0 { &b.v } else { &b.vv },
    );
    let (va, vb) = along(ua_v, ub_v, dx);
    let (va_real, _) = along(&a.v, &a.v, dx);
    let r_inv = 1.0 / r;
    let (ua, ub) = (va * r_inv, vb * r_inv);
    let z = fluid.rho * fluid.c;
    let ps = 0.5 * ((a.p + b.p) - z * (ua - ub));
    let ps = if ps > 0.0 { ps } else { 0.0 };
    // The contact velocity at a rigid wall is the wall's: the mean of the fluid's and the mirror
    // state's (with ṽ_w,n = 2 u_w,n − û_n, u* = u_w,n where û = u_a). The acoustic term
    // (p_b − p_a)/(2Z) of a contact is left out: a rigid wall does not yield to a pressure jump,
    // and in hydrostatic equilibrium (p_w = p_a + ρ g Δz) it would compress the fluid at rest.
    let us = 0.5 * (ua + ub);
    let fs = a.ring + b.ring;
    (fs * (ps - params.p_background), fs * ps, va_real - us * r)
}

/// The Riemann treatment of the pair (a, b), if it has one: [`contact_pair`] for contact pairs,
/// [`wall_pair`] for fluid–wall pairs with the Riemann wall.
#[inline(always)]
fn riemann_pair<const D: usize>(
    params: &SphParams,
    a: &Packed<D>,
    b: &Packed<D>,
    dx: &[f64; D],
    r: f64,
) -> Option<(f64, f64, f64)> {
    if is_contact(params, a, b) {
        Some(contact_pair(params, a, b, dx, r))
    } else if is_wall_riemann(params, a, b) {
        Some(wall_pair(params, a, b, dx, r))
    } else {
        None
    }
}

/// The quantities a pair shares between its two sides (one-sided and symmetric updates alike), for
/// `L` pairs of one particle side by side (lane `l` holds pair l; the pair loop of
/// [`particle_rate`] runs four lanes at once so that the compiler can use packed arithmetic, the
/// single-pair updates one). Every lane is computed by the same expressions, so a pair's values do
/// not depend on its lane or on `L`.
struct PairCore<const L: usize, const D: usize> {
    /// Inside the kernel support and not coincident (the other lanes carry harmless values).
    inside: [bool; L],
    /// x_ij = x_i − x_j [m].
    dx: [[f64; D]; L],
    /// r_ij [m].
    r: [f64; L],
    /// ∇_iW_ij = f x_ij [1/m^(D+2)].
    f: [f64; L],
    /// v_ij · x_ij [m²/s].
    vdx: [f64; L],
    /// ṽ_ij · x_ij [m²/s].
    vvdx: [f64; L],
    /// Monaghan Π_ij.
    pi_ij: [f64; L],
    /// μ_ij [m/s] (≤ 0).
    mu: [f64; L],
    /// The one-sided terms of `pi` for a pair without the contact treatment: force factor
    /// s = ((q_i V_j + q_j V_j)/ρ*_i + m_j Π_ij) f (dv_i −= s x_ij), and the pair's parts of de_i,
    /// the viscous heating, dρ_i (before the factor ρ_i) and D[r].
    s: [f64; L],
    /// Part of de_i/dt.
    de: [f64; L],
    /// Part of the viscous heating.
    heat: [f64; L],
    /// Part of Σ V_j v_ij·∇W.
    drho: [f64; L],
    /// Part of D[r].
    dr: [f64; L],
    /// Part of the density diffusion D_i ([`diffusion_pair`]; 0 without it).
    diff: [f64; L],
}

/// The shared pair quantities of particle `pi` with the `L` neighbours `pj`; `inside` is false
/// outside the kernel support (skin entries) and for coincident points, whose lanes are computed
/// with r² = (SUPPORT h̄)² and must be ignored. One division per pair: 1/(r² h̄ (r² + (η h̄)²) ρ̄)
/// gives 1/r, 1/h̄ (for the kernel, [`Kernel::dw_q`]) and the two reciprocals of the Monaghan term
/// ([`super::viscosity::monaghan_terms`]); no data-dependent branch (the reconstruction aside).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn pair_core<const L: usize, const R: bool, K: Kernel, const D: usize>(
    k: &K,
    params: &SphParams,
    pi: &Packed<D>,
    pj: &[&Packed<D>; L],
    gi: &VelocityGradient<D>,
    gj: &[&VelocityGradient<D>; L],
) -> PairCore<L, D> {
    let mut c = PairCore {
        inside: [false; L],
        dx: [[0.0; D]; L],
        r: [0.0; L],
        f: [0.0; L],
        vdx: [0.0; L],
        vvdx: [0.0; L],
        pi_ij: [0.0; L],
        mu: [0.0; L],
        s: [0.0; L],
        de: [0.0; L],
        heat: [0.0; L],
        drho: [0.0; L],
        dr: [0.0; L],
        diff: [0.0; L],
    };
    let mut r2 = [0.0; L];
    for l in 0..L {
        for a in 0..D {
            c.dx[l][a] = pi.x[a] - pj[l].x[a];
            r2[l] += c.dx[l][a] * c.dx[l][a];
        }
    }
    // Short loops over the lanes, one step each, so that the compiler unrolls them and packs the
    // lanes into vector registers.
    let mut hbar = [0.0; L];
    let mut rhobar = [0.0; L];
    let mut cbar = [0.0; L];
    for l in 0..L {
        hbar[l] = 0.5 * (pi.h + pj[l].h);
        rhobar[l] = 0.5 * (pi.rs + pj[l].rs);
        cbar[l] = 0.5 * (pi.c + pj[l].c);
    }
    for l in 0..L {
        let rmax = SUPPORT * hbar[l];
        let rmax2 = rmax * rmax;
        c.inside[l] = r2[l] < rmax2 && r2[l] != 0.0;
        r2[l] = if c.inside[l] { r2[l] } else { rmax2 };
    }
    if L == 1 && !c.inside[0] {
        return c; // a single pair outside the support: nothing more to compute
    }
    // The square root and the one division of the pair run side by side (neither waits for the
    // other): 1/(r² h̄ (r² + η²h̄²) ρ̄) gives 1/r², 1/h̄ and 1/((r² + η²h̄²) ρ̄).
    for l in 0..L {
        c.r[l] = sqrt(r2[l]);
    }
    let mut den = [0.0; L];
    let mut b = [0.0; L];
    let mut hb = [0.0; L];
    let mut inv = [0.0; L];
    for l in 0..L {
        let eh = params.eta * hbar[l];
        den[l] = r2[l] + eh * eh;
        b[l] = den[l] * rhobar[l];
        hb[l] = hbar[l] * b[l];
        inv[l] = 1.0 / (r2[l] * hb[l]);
    }
    let mut h_inv = [0.0; L];
    let mut b_inv = [0.0; L]; // 1/((r² + η²h̄²) ρ̄)
    let mut r_inv = [0.0; L];
    let mut q = [0.0; L];
    for l in 0..L {
        h_inv[l] = r2[l] * b[l] * inv[l];
        b_inv[l] = r2[l] * hbar[l] * inv[l];
        r_inv[l] = c.r[l] * (hb[l] * inv[l]); // r/r²
        q[l] = c.r[l] * h_inv[l];
    }
    for l in 0..L {
        c.f[l] = k.dw_q::<D>(q[l], h_inv[l]) * r_inv[l]; // ∇_i W = f · dx
    }
    for l in 0..L {
        for a in 0..D {
            c.vdx[l] += (pi.v[a] - pj[l].v[a]) * c.dx[l][a]; // v_ij · x_ij
            c.vvdx[l] += (pi.vv[a] - pj[l].vv[a]) * c.dx[l][a]; // ṽ_ij · x_ij
        }
    }
    let mut vr_lin = c.vvdx;
    if R {
        // η_ij from the larger h (see [`reconstructed_vr`]); lanes outside the support keep v·x.
        let mut hmax = [0.0; L];
        for l in 0..L {
            hmax[l] = if pi.h > pj[l].h { pi.h } else { pj[l].h };
        }
        let rec = reconstructed_vr_lanes(&c.vvdx, &c.dx, &c.r, &hmax, params.reconstruct_eta_c(), gi, gj);
        for l in 0..L {
            vr_lin[l] = if c.inside[l] { rec[l] } else { c.vvdx[l] };
        }
    }
    let (alpha, beta) = params.viscosity_coefficients();
    for l in 0..L {
        let (pi_ij, mu) = monaghan_terms(
            alpha,
            beta,
            vr_lin[l],
            c.vvdx[l],
            hbar[l] * rhobar[l] * b_inv[l],
            cbar[l],
            den[l] * b_inv[l],
        );
        c.pi_ij[l] = pi_ij;
        c.mu[l] = mu;
    }
    for l in 0..L {
        let t = side_terms(pi, pj[l], &c.dx[l], c.f[l], c.vdx[l], c.vvdx[l], c.pi_ij[l]);
        c.s[l] = t.s;
        c.de[l] = t.de;
        c.heat[l] = t.heat;
        c.drho[l] = t.drho;
        c.dr[l] = t.dr;
    }
    let (delta, hydro) = params.density_diffusion.coefficients();
    if delta != 0.0 {
        for l in 0..L {
            c.diff[l] = diffusion_term(params, delta, hydro, pi, pj[l], &c.dx[l], hbar[l], cbar[l], c.f[l]);
        }
    }
    c
}

/// The plain pair terms (neither a Riemann pair nor corrected) of side a of a pair (partner b),
/// from the pair's shared quantities: [`side_terms`].
#[derive(Clone, Copy)]
struct SideTerms {
    /// Force factor s = ((q_a V_b + q_b V_b)/ρ*_a + m_b Π_ab) f: dv_a −= s x_ab.
    s: f64,
    /// Part of de_a/dt.
    de: f64,
    /// Part of the viscous heating of a.
    heat: f64,
    /// Part of Σ V_b v_ab·∇_aW (dρ_a/dt before the factor ρ_a).
    drho: f64,
    /// Part of D[r] of a.
    dr: f64,
}

/// The plain pair terms of side a (partner b): `dx` = x_a − x_b, ∇_aW_ab = f `dx`, `vdx` = v_ab·x_ab,
/// `vvdx` = ṽ_ab·x_ab, `pi_ab` = Π_ab (the last three are the same from either side). One function
/// for every side of every pair: the lanes of [`pair_core`] (the one-sided pass and the i side of
/// the symmetric one) and the j side of the symmetric pass ([`accumulate_symmetric`], with
/// x_ji = −x_ij), so that a pair term is written once.
#[inline(always)]
fn side_terms<const D: usize>(
    pa: &Packed<D>,
    pb: &Packed<D>,
    dx: &[f64; D],
    f: f64,
    vdx: f64,
    vvdx: f64,
    pi_ab: f64,
) -> SideTerms {
    let pres = (pa.q * pb.vol + pb.qv) * pa.rs_inv;
    let visc = pb.m * pi_ab;
    SideTerms {
        s: (pres + visc) * f,
        de: 0.5 * f * (pres * vdx + visc * vvdx),
        heat: 0.5 * f * visc * vvdx,
        drho: pb.vol * vdx * f,
        dr: pb.vol * (pb.x[0] - pa.x[0]) * f * dx[0],
    }
}

/// The density-diffusion term of side a of a pair (partner b; `dx` = x_a − x_b): the factor of
/// [`diffusion_factor`] times V_b w_ab ([`diffusion_ring_weight`]).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn diffusion_term<const D: usize>(
    params: &SphParams,
    delta: f64,
    hydro: bool,
    pa: &Packed<D>,
    pb: &Packed<D>,
    dx: &[f64; D],
    hbar: f64,
    cbar: f64,
    f: f64,
) -> f64 {
    diffusion_factor(params, delta, hydro, pa, pb, dx, hbar, cbar, f) * pb.vol * diffusion_ring_weight(pa, pb)
}

/// The symmetric factor of the density-diffusion pair term ([`super::DensityDiffusion`]): for
/// i, j fluid particles of one material −2 δ h̄ c̄ (ρ_j − ρ_i − Δρ^H_ji) f, with ∇_iW_ij = f x_ij
/// (so that ψ_ij·∇_iW_ij = −2 (ρ_j − ρ_i − Δρ^H_ji) f), Δρ^H_ji = ρ̄ g·(x_j − x_i)/c̄² with the
/// hydrostatic correction (Fourtakas et al. 2019) and 0 without; 0 for other pairs. Seen from j
/// (x_ij → −x_ij) it changes sign, bit for bit. D_i gets this times V_j w_ij.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn diffusion_factor<const D: usize>(
    params: &SphParams,
    delta: f64,
    hydro: bool,
    pi: &Packed<D>,
    pj: &Packed<D>,
    dx: &[f64; D],
    hbar: f64,
    cbar: f64,
    f: f64,
) -> f64 {
    let same = pi.mat == pj.mat && pi.wall == 0.0 && pj.wall == 0.0;
    let mut drho = pj.rho - pi.rho;
    if hydro {
        // ρ^H_j − ρ^H_i = ρ̄ g·(x_j − x_i)/c̄² = −ρ̄ g·x_ij/c̄².
        let mut gdx = 0.0;
        for a in 0..D {
            gdx += params.gravity[a] * dx[a];
        }
        let rho_bar = 0.5 * (pi.rho + pj.rho);
        drho += rho_bar * gdx / (cbar * cbar);
    }
    let g = -2.0 * delta * hbar * cbar * drho * f;
    if same {
        g
    } else {
        0.0
    }
}

/// The axisymmetric weight w_ij = (r_i + r_j)/(2 r_i) of the density-diffusion term (regularised
/// radii, |·| for the mirror images across the axis); 1 in Cartesian runs (ring factors 1).
#[inline(always)]
fn diffusion_ring_weight<const D: usize>(pi: &Packed<D>, pj: &Packed<D>) -> f64 {
    let (ri, rj) = (crate::math::abs(pi.ring), crate::math::abs(pj.ring));
    (ri + rj) / (2.0 * ri)
}

/// Contribution of neighbour `pj` to the rates of particle `pi` (one-sided), accumulated into
/// `acc`. Returns without effect for pairs outside the kernel support.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn pair_one_sided<K: Kernel, const D: usize>(
    k: &K,
    params: &SphParams,
    pi: &Packed<D>,
    pj: &Packed<D>,
    gi: &VelocityGradient<D>,
    gj: &VelocityGradient<D>,
    acc: &mut Rate<D>,
) {
    if params.visc_reconstruct {
        pair_one_sided_g::<true, K, D>(k, params, pi, pj, gi, gj, None, acc)
    } else {
        pair_one_sided_g::<false, K, D>(k, params, pi, pj, gi, gj, None, acc)
    }
}

/// [`pair_one_sided`] with the viscosity form fixed at compile time (`R`: reconstructed), so that
/// the raw form's pair loop carries no trace of the reconstruction.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn pair_one_sided_g<const R: bool, K: Kernel, const D: usize>(
    k: &K,
    params: &SphParams,
    pi: &Packed<D>,
    pj: &Packed<D>,
    gi: &VelocityGradient<D>,
    gj: &VelocityGradient<D>,
    corr: Option<(&Correction<D>, &Correction<D>)>,
    acc: &mut Rate<D>,
) {
    let c = pair_core::<1, R, K, D>(k, params, pi, &[pj], gi, &[gj]);
    accumulate_one_sided(params, pi, pj, &c, 0, corr, acc);
}

/// Adds lane `l` of `c` (the pair of `pi` with `pj`) to the rates of `pi`; nothing for a lane
/// outside the support. `corr`: the kernel-gradient corrections (L_i, L_j) of the pair
/// ([`SphParams::gradient_correction`]), None without.
#[inline(always)]
fn accumulate_one_sided<const L: usize, const D: usize>(
    params: &SphParams,
    pi: &Packed<D>,
    pj: &Packed<D>,
    c: &PairCore<L, D>,
    l: usize,
    corr: Option<(&Correction<D>, &Correction<D>)>,
    acc: &mut Rate<D>,
) {
    if !c.inside[l] {
        return;
    }
    let side = PairSide {
        pa: pi,
        pb: pj,
        dx: c.dx[l],
        r: c.r[l],
        f: c.f[l],
        pi_ab: c.pi_ij[l],
        mu: c.mu[l],
    };
    let plain = SideTerms {
        s: c.s[l],
        de: c.de[l],
        heat: c.heat[l],
        drho: c.drho[l],
        dr: c.dr[l],
    };
    let riemann = riemann_pair(params, pi, pj, &side.dx, side.r);
    accumulate_side(params, &side, &plain, riemann, c.diff[l], corr, acc);
}

/// One side of a pair inside the support, seen from particle a (partner b): the shared quantities
/// of [`PairCore`] with `dx` = x_a − x_b (∇_aW_ab = f `dx`).
struct PairSide<'p, const D: usize> {
    pa: &'p Packed<D>,
    pb: &'p Packed<D>,
    dx: [f64; D],
    r: f64,
    f: f64,
    pi_ab: f64,
    mu: f64,
}

/// The per-side pair kernel: adds side a of a pair to the rates of a, for the one-sided pass and
/// for both sides of the symmetric one ([`accumulate_one_sided`], [`accumulate_symmetric`]). A
/// Riemann pair (`riemann`: [`riemann_pair`] seen from a; with the corrected continuity of a
/// contact pair, [`contact_continuity_corrected`], where `corr` is given), else the corrected
/// terms ([`accumulate_corrected`]) where `corr` = (L_a, L_b) is given, else the `plain` terms
/// ([`side_terms`]); then a's density diffusion `diff` ([`diffusion_term`]) and its largest |μ|.
#[inline(always)]
fn accumulate_side<const D: usize>(
    params: &SphParams,
    side: &PairSide<'_, D>,
    plain: &SideTerms,
    riemann: Option<(f64, f64, f64)>,
    diff: f64,
    corr: Option<(&Correction<D>, &Correction<D>)>,
    acc: &mut Rate<D>,
) {
    let (pa, pb, dx, r, f) = (side.pa, side.pb, &side.dx, side.r, side.f);
    if let Some((qf, qe, w)) = riemann {
        let sv = pb.vol * pa.rs_inv;
        let s = qf * sv * f;
        for a in 0..D {
            acc.dv[a] -= s * dx[a];
        }
        let de = qe * sv * f * w;
        acc.de += de;
        acc.de_contact += de;
        let wc = match corr {
            Some((ca, _)) if is_contact(params, pa, pb) => contact_continuity_corrected(pa, pb, &ca.l, dx, r, w),
            _ => w,
        };
        let dd = 2.0 * pb.vol * wc * f;
        acc.drho += dd;
        acc.drho_contact += dd;
        acc.dr += plain.dr;
    } else if let Some((ca, cb)) = corr {
        accumulate_corrected(params, side, ca, cb, acc);
    } else {
        for a in 0..D {
            acc.dv[a] -= plain.s * dx[a];
        }
        acc.de += plain.de;
        acc.heat += plain.heat;
        acc.drho += plain.drho;
        acc.dr += plain.dr;
    }
    acc.drho_diff += diff;
    let amu = -side.mu;
    acc.mu_max = if amu > acc.mu_max { amu } else { acc.mu_max };
}

/// The relative-velocity term of a contact pair's continuity ([`contact_pair`]) with the corrected
/// gradient ([`SphParams::gradient_correction`]). The raw term is w = r (u_a − u*) along x_ab
/// (u = v·ê, ê = x_ab/r, `w` as the pair returns it); with the corrected direction y = L_a x_ab,
/// which is not along x_ab, the pair also needs the velocity of the contact across the line of
/// centres, which the one-dimensional Riemann problem leaves open: it is taken as the mean of the
/// pair's, so the term is (u_a − u*)(ê·y) + ½ (v_a − v_b)_⊥·y (⊥: the part normal to ê). This is
/// Galilean invariant and equals the ordinary pair's ½ (v_a − v_b)·y when u* is the mean of u_a and
/// u_b, so that the continuity sum of a particle with contact pairs is the consistent divergence
/// too (Σ_j V_j (x_j − x_a) ⊗ L_a∇_aW_aj = I over all its neighbours; test
/// `corrected_continuity_is_exact_across_a_contact`). With y = x_ab it is w. Without it a
/// particle's continuity rate scales with its neighbours' volumes V_j: where they are too large
/// the divergence is overestimated and the volumes grow faster still (the dense-gas runaway of
/// `tests/sph_contact_bubble.rs`, docs/sph_contact.md). Mass is carried by the particles, so any
/// continuity form conserves it; momentum and the pair work keep the raw gradient (energy
/// conserved as before). Returns the term to multiply by 2 V_b ∂W/∂r / r.
#[inline(always)]
fn contact_continuity_corrected<const D: usize>(
    pa: &Packed<D>,
    pb: &Packed<D>,
    l: &[[f64; D]; D],
    dx: &[f64; D],
    r: f64,
    w: f64,
) -> f64 {
    let (mut dvy, mut dy, mut dvd) = (0.0, 0.0, 0.0);
    for a in 0..D {
        let mut y = 0.0;
        for b in 0..D {
            y += l[a][b] * dx[b];
        }
        let dv = pa.v[a] - pb.v[a];
        dvy += dv * y;
        dy += dx[a] * y;
        dvd += dv * dx[a];
    }
    let r2_inv = 1.0 / (r * r);
    w * dy * r2_inv + 0.5 * (dvy - dvd * dy * r2_inv)
}

/// The non-Riemann terms of side a of a pair with the corrected pair gradients
/// ([`super::correction`]; `ca`, `cb` = L_a, L_b): continuity along L_a x_ab, force, work, viscous
/// heating and D[r] along the momentum's direction (½(L_a + L_b) x_ab with
/// [`GradientCorrection::Full`], ½(L̃_a + L̃_b) x_ab with [`GradientCorrection::FullLimited`], x_ab
/// otherwise; [`pair_directions`]). Seen from b (x_ba = −x_ab, L_b and L_a swapped)
/// the momentum's direction changes sign bit for bit, so the pair forces stay antisymmetric.
#[inline(always)]
fn accumulate_corrected<const D: usize>(
    params: &SphParams,
    side: &PairSide<'_, D>,
    ca: &Correction<D>,
    cb: &Correction<D>,
    acc: &mut Rate<D>,
) {
    let (pa, pb, f) = (side.pa, side.pb, side.f);
    let (dc, dg) = pair_directions(params.gradient_correction, ca, cb, &side.dx);
    let (mut vc, mut vg, mut vvg) = (0.0, 0.0, 0.0);
    for a in 0..D {
        let (dv, dvv) = (pa.v[a] - pb.v[a], pa.vv[a] - pb.vv[a]);
        vc += dv * dc[a];
        vg += dv * dg[a];
        vvg += dvv * dg[a];
    }
    let pres = (pa.q * pb.vol + pb.qv) * pa.rs_inv;
    let visc = pb.m * side.pi_ab;
    let s = (pres + visc) * f;
    for a in 0..D {
        acc.dv[a] -= s * dg[a];
    }
    acc.de += 0.5 * f * (pres * vg + visc * vvg);
    acc.heat += 0.5 * f * visc * vvg;
    acc.drho += pb.vol * vc * f;
    acc.dr += pb.vol * (pb.x[0] - pa.x[0]) * f * dg[0];
}

/// The symmetric pair update: the contributions of the pair (i, j) to both particles, from the same
/// shared quantities (r, ∇W, Π). Bit-identical to two calls of [`pair_one_sided`] (tested).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn pair_symmetric<K: Kernel, const D: usize>(
    k: &K,
    params: &SphParams,
    pi: &Packed<D>,
    pj: &Packed<D>,
    gi: &VelocityGradient<D>,
    gj: &VelocityGradient<D>,
    acc_i: &mut Rate<D>,
    acc_j: &mut Rate<D>,
) {
    let c = if params.visc_reconstruct {
        pair_core::<1, true, K, D>(k, params, pi, &[pj], gi, &[gj])
    } else {
        pair_core::<1, false, K, D>(k, params, pi, &[pj], gi, &[gj])
    };
    accumulate_symmetric(params, pi, pj, &c, 0, None, acc_i, acc_j);
}

/// Adds lane `l` of `c` (the pair of `pi` with `pj`) to the rates of both particles (`acc_i`,
/// `acc_j`); nothing for a lane outside the support. Both sides go through the same per-side
/// kernel ([`accumulate_side`]): the i side with the one-sided terms of `c` (as
/// [`accumulate_one_sided`]), the j side with the same pair quantities seen from j (x_ji = −x_ij,
/// v_ji·x_ji = v_ij·x_ij, ∇_jW_ji = f x_ji, the corrections swapped), so each side is bit-identical
/// to a one-sided evaluation from that side. `corr`: (L_i, L_j), None without the correction.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn accumulate_symmetric<const L: usize, const D: usize>(
    params: &SphParams,
    pi: &Packed<D>,
    pj: &Packed<D>,
    c: &PairCore<L, D>,
    l: usize,
    corr: Option<(&Correction<D>, &Correction<D>)>,
    acc_i: &mut Rate<D>,
    acc_j: &mut Rate<D>,
) {
    if !c.inside[l] {
        return;
    }
    let (f, r) = (c.f[l], c.r[l]);
    let side_i = PairSide {
        pa: pi,
        pb: pj,
        dx: c.dx[l],
        r,
        f,
        pi_ab: c.pi_ij[l],
        mu: c.mu[l],
    };
    let plain_i = SideTerms {
        s: c.s[l],
        de: c.de[l],
        heat: c.heat[l],
        drho: c.drho[l],
        dr: c.dr[l],
    };
    // The Riemann treatment is a property of the pair: asked once, then seen from each side (p*
    // and the q are the same from both, u* changes sign, bit for bit).
    let riemann_i = riemann_pair(params, pi, pj, &side_i.dx, r);
    accumulate_side(params, &side_i, &plain_i, riemann_i, c.diff[l], corr, acc_i);
    let mut ndx = [0.0; D];
    for a in 0..D {
        ndx[a] = -c.dx[l][a];
    }
    let riemann_j = match riemann_i {
        Some(_) => riemann_pair(params, pj, pi, &ndx, r),
        None => None,
    };
    let plain = side_terms(pj, pi, &ndx, f, c.vdx[l], c.vvdx[l], c.pi_ij[l]);
    // Density diffusion seen from j (ψ_ji = −ψ_ij, bit for bit).
    let (delta, hydro) = params.density_diffusion.coefficients();
    let diff = if delta != 0.0 {
        let (hbar, cbar) = (0.5 * (pj.h + pi.h), 0.5 * (pj.c + pi.c));
        diffusion_term(params, delta, hydro, pj, pi, &ndx, hbar, cbar, f)
    } else {
        0.0
    };
    let side = PairSide {
        pa: pj,
        pb: pi,
        dx: ndx,
        r,
        f,
        pi_ab: c.pi_ij[l],
        mu: c.mu[l],
    };
    accumulate_side(
        params,
        &side,
        &plain,
        riemann_j,
        diff,
        corr.map(|(ci, cj)| (cj, ci)),
        acc_j,
    );
}

/// Lanes of the pair loop of [`particle_rate`] in 3-D (twice as many in 1-D and 2-D, measured
/// faster there).
const LANES: usize = 4;
/// Lanes with the reconstructed viscosity: one. Measured (3-D lattice of `examples/sph_bench.rs`,
/// one thread, CPU time per evaluation): two lanes +50 %, four +40 % against one, even with the
/// reconstruction in lane form ([`reconstructed_vr_lanes`]): the close-pair factor's `exp` call
/// inside the lane pipeline spills it.
const LANES_R: usize = 1;

/// The pair sums of particle `i` over its list `entries`, in list order: groups of [`LANES`]
/// entries through [`pair_core`] side by side, then accumulated one by one (so the sums are those
/// of a loop over single pairs, bit for bit); groups with an axis ghost and the tail one by one.
/// `grad` is used with `R` only.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn pair_loop<const G: usize, const R: bool, K: Kernel, const D: usize>(
    k: &K,
    params: &SphParams,
    packed: &[Packed<D>],
    grad: &[VelocityGradient<D>],
    corr: &[Correction<D>],
    entries: &[u32],
    i: usize,
    acc: &mut Rate<D>,
) {
    let pi = &packed[i];
    let zero = [[0.0; D]; D];
    let gi = if R { &grad[i] } else { &zero };
    let on = !corr.is_empty();
    let one = |e: u32, acc: &mut Rate<D>| one_sided_entry::<R, K, D>(k, params, packed, grad, corr, i, e, acc);
    let mut groups = entries.chunks_exact(G);
    for g in &mut groups {
        let mut any_ghost = 0;
        for &e in g {
            any_ghost |= e & GHOST;
        }
        if any_ghost != 0 {
            for &e in g {
                one(e, acc);
            }
            continue;
        }
        let pj: [&Packed<D>; G] = core::array::from_fn(|l| &packed[g[l] as usize]);
        let gj: [&VelocityGradient<D>; G] = core::array::from_fn(|l| if R { &grad[g[l] as usize] } else { &zero });
        let c = pair_core::<G, R, K, D>(k, params, pi, &pj, gi, &gj);
        for l in 0..G {
            let cr = if on {
                Some((&corr[i], &corr[g[l] as usize]))
            } else {
                None
            };
            accumulate_one_sided(params, pi, pj[l], &c, l, cr, acc);
        }
    }
    for &e in groups.remainder() {
        one(e, acc);
    }
}

/// The one-sided pair of particle `i` with its list entry `e` (an axis ghost as the mirror image of
/// its particle, with the mirrored velocity gradient and correction), added to `acc`; `grad` is
/// used with `R` only, `corr` where it is not empty (the kernel-gradient correction).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn one_sided_entry<const R: bool, K: Kernel, const D: usize>(
    k: &K,
    params: &SphParams,
    packed: &[Packed<D>],
    grad: &[VelocityGradient<D>],
    corr: &[Correction<D>],
    i: usize,
    e: u32,
    acc: &mut Rate<D>,
) {
    let zero = [[0.0; D]; D];
    let (pi, gi) = (&packed[i], if R { &grad[i] } else { &zero });
    let on = !corr.is_empty();
    let j = (e & !GHOST) as usize;
    if e & GHOST != 0 {
        let g = packed[j].mirrored();
        let gj = if R { mirrored_gradient(&grad[j]) } else { zero };
        let cj = if on { corr[j].mirrored() } else { Correction::default() };
        let cr = if on { Some((&corr[i], &cj)) } else { None };
        pair_one_sided_g::<R, K, D>(k, params, pi, &g, gi, &gj, cr, acc);
    } else {
        let gj = if R { &grad[j] } else { &zero };
        let cr = if on { Some((&corr[i], &corr[j])) } else { None };
        pair_one_sided_g::<R, K, D>(k, params, pi, &packed[j], gi, gj, cr, acc);
    }
}

/// All rates of particle `i` from its neighbour list (gather form, fixed neighbour order), with
/// gravity and the axisymmetric hoop terms. `grad` holds the velocity gradients of
/// [`velocity_gradient`] for [`SphParams::visc_reconstruct`] (may be empty otherwise: zero gradients);
/// `corr` the kernel-gradient corrections of [`super::correction::correction`] for
/// [`SphParams::gradient_correction`] (empty: the raw gradient).
#[inline]
pub fn particle_rate<K: Kernel, N: Neighbours + ?Sized, const D: usize>(
    k: &K,
    params: &SphParams,
    packed: &[Packed<D>],
    grad: &[VelocityGradient<D>],
    corr: &[Correction<D>],
    lists: &N,
    i: usize,
) -> Rate<D> {
    particle_rate_impl(k, params, packed, grad, corr, lists, i)
}

/// Defines `$with(avx2, args…)`: `$imp(args…)`, run as a private copy `$avx` compiled for AVX2
/// (`#[target_feature(enable = "avx2")]`, the same source inlined: bit-identical results, see
/// [`Avx2`]) where `avx2` is given; the signature is `$imp`'s, its generics in brackets.
macro_rules! avx2_dispatch {
    ($(#[$meta:meta])* pub fn $with:ident, $avx:ident => $imp:ident [$($gen:tt)*]
     ($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)?) => {
        $(#[$meta])*
        #[inline]
        #[allow(clippy::too_many_arguments)]
        pub fn $with<$($gen)*>(avx2: Option<Avx2>, $($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            if avx2.is_some() {
                // SAFETY: `Avx2` proves that the CPU supports AVX2.
                return unsafe { $avx($($arg),*) };
            }
            let _ = avx2;
            $imp($($arg),*)
        }

        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2")]
        #[allow(clippy::too_many_arguments)]
        fn $avx<$($gen)*>($($arg: $ty),*) $(-> $ret)? {
            $imp($($arg),*)
        }
    };
}

avx2_dispatch! {
    /// [`particle_rate`], compiled for AVX2 where `avx2` is given (the same source, bit-identical
    /// results; see [`Avx2`]).
    pub fn particle_rate_with, particle_rate_avx2 => particle_rate_impl
        [K: Kernel, N: Neighbours + ?Sized, const D: usize]
        (k: &K, params: &SphParams, packed: &[Packed<D>], grad: &[VelocityGradient<D>], corr: &[Correction<D>],
         lists: &N, i: usize) -> Rate<D>
}

#[inline(always)]
fn particle_rate_impl<K: Kernel, N: Neighbours + ?Sized, const D: usize>(
    k: &K,
    params: &SphParams,
    packed: &[Packed<D>],
    grad: &[VelocityGradient<D>],
    corr: &[Correction<D>],
    lists: &N,
    i: usize,
) -> Rate<D> {
    let pi = &packed[i];
    let mut acc = Rate::default();
    if params.visc_reconstruct && grad.len() == packed.len() {
        pair_loop::<LANES_R, true, K, D>(k, params, packed, grad, corr, lists.of(i), i, &mut acc);
    } else {
        // Raw jumps (or no gradients supplied: zero slopes, i.e. the same).
        if D < 3 {
            pair_loop::<{ 2 * LANES }, false, K, D>(k, params, packed, &[], corr, lists.of(i), i, &mut acc);
        } else {
            pair_loop::<LANES, false, K, D>(k, params, packed, &[], corr, lists.of(i), i, &mut acc);
        }
    }
    finish_rate(params, pi, hoop_corrected(params, corr, i), acc)
}

/// The rates of particle `pi` from its pair sums `acc`: walls keep only their load; the factor ρ_i
/// of the continuity sum, gravity, the axisymmetric hoop terms and energy equation, and the density
/// diffusion. Shared by the one-sided pass ([`particle_rate`]) and the symmetric one
/// ([`pair_sums_symmetric_with`]).
#[inline(always)]
pub fn finish_rate<const D: usize>(params: &SphParams, pi: &Packed<D>, corrected: bool, mut acc: Rate<D>) -> Rate<D> {
    let axi = params.geometry.axi();
    if pi.wall != 0.0 {
        acc.drho = 0.0;
        acc.de = 0.0;
        acc.drho_diff = 0.0;
        return acc;
    }
    // Continuity in the seed's form: dρ_i/dt = ρ_i Σ V_j v_ij·∇W.
    acc.drho *= pi.rho;
    for a in 0..D {
        acc.dv[a] += params.gravity[a];
    }
    if axi {
        let re = r_eff(pi.x[0], pi.h);
        let vr = pi.v[0];
        // Continuity hoop term −ρ v_r/r with the same discrete factor D[r] as the hoop force below,
        // so that the hoop work in the energy equation matches the hoop force's power.
        acc.drho -= pi.rho * vr / re * if corrected { 1.0 } else { acc.dr };
        // Hoop force 2π p/η = p/(ρ r), times the discrete derivative D[r] = Σ_j V_j (r_j − r_i) ∂_rW
        // (≈ 1 + O(kernel-moment error)): for a uniform pressure the pair term is
        // −(2π p/η)(D[r] + 2 r_i Σ_j V_j ∂_rW), and Σ_j V_j ∂_rW vanishes in the interior, so the
        // interior is in exact balance (with the analytic factor 1 the ~1 % moment error of D[r]
        // leaves a spurious radial force ∝ p/(ρ r) near the axis).
        let hoop = (pi.p - params.p_background) / (pi.rho * re) * acc.dr;
        acc.dv[0] += hoop;
        // Energy in the thermodynamically consistent form de/dt = (p/ρ²) dρ/dt + viscous heating:
        // the pair form of seed eq. (3) weights neighbours by r_j/r_i near the axis, which drives
        // the internal energy of axis particles negative in strong shocks.
        // Contact pairs ([`contact_pair`]) carry their own work instead of (p_i/ρ_i) V_j v_ij·∇W.
        if acc.drho_contact != 0.0 || acc.de_contact != 0.0 {
            acc.de = pi.p / (pi.rho * pi.rho) * (acc.drho - pi.rho * acc.drho_contact) + acc.de_contact + acc.heat;
        } else {
            acc.de = pi.p / (pi.rho * pi.rho) * acc.drho + acc.heat;
        }
    }
    // Density diffusion last: in dρ/dt, not in the energy equation ([`super::DensityDiffusion`]).
    acc.drho += acc.drho_diff;
    acc
}

/// Whether particle `i` carries an active kernel-gradient correction ([`super::correction`]): then
/// the factor of its axisymmetric continuity hoop term −ρ_i v_r,i/r_i, Σ_j V_j (r_j − r_i)(L_i∇_iW_ij)_r,
/// is 1 by construction; otherwise it is `dr`, the discrete D[r] of the hoop force.
#[inline(always)]
pub(super) fn hoop_corrected<const D: usize>(params: &SphParams, corr: &[Correction<D>], i: usize) -> bool {
    params.gradient_correction != GradientCorrection::Off && corr.get(i).is_some_and(|c| c.active != 0.0)
}

/// The smallest block of the symmetric pass ([`symmetric_block`]) [particles].
const SYM_BLOCK_MIN: usize = 1024;

/// How the symmetric pair pass ([`pair_sums_symmetric_with`]) would run on a set of lists
/// ([`symmetric_plan`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SymmetricPlan {
    /// Block size B [particles], or `None` where the pass does not apply (then the one-sided
    /// pass runs).
    pub block: Option<usize>,
    /// List entries (axis ghosts aside) whose pair spans at least B indices: an upper bound on the
    /// entries the pass adds one-sided ("far" pairs, see [`pair_sums_symmetric_with`]); with no
    /// block, the entries spanning at least the largest admissible block.
    pub far_entries: usize,
    /// List entries (axis ghosts aside).
    pub entries: usize,
}

/// [`symmetric_block`] reads the lists of one particle in `SYM_SAMPLE`, in runs of [`SYM_RUN`]
/// consecutive particles (whose lists lie side by side in memory: strided single lists cost a
/// cache miss each, 1.4 % of a raw step).
const SYM_SAMPLE: usize = 16;
/// See [`SYM_SAMPLE`].
const SYM_RUN: usize = 16;

/// The block size B of the symmetric pair pass ([`pair_sums_symmetric_with`]) for these lists, or
/// `None` where it does not apply: the rule of [`symmetric_plan`] on the lists of one particle in
/// 16 (the runs 0..16, 256..272, …), what an evaluation runs. B only decides which pairs the pass takes
/// once and which one-sided, never the result's correctness; the sample depends on the lists
/// alone (not on the thread count or the evaluated range), so the rates stay bit-identical
/// across thread counts and ranges. The full sweep of [`symmetric_plan`] cost about 5 % of a
/// reconstructed evaluation on one thread (serial, 10 % with two).
pub fn symmetric_block<N: Neighbours + ?Sized>(lists: &N, n: usize) -> Option<usize> {
    plan_sampled(lists, n, SYM_SAMPLE).block
}

/// The plan of the symmetric pair pass for these lists: B is a power of two, at least 1024, with
/// n ≥ 4 B (two blocks per phase at least): the smallest such B for which at most 1/64 of the
/// entries span B or more indices (pairs that span less than B are always taken once, both
/// particles updated; the others, "far", are added one-sided to each particle, as the one-sided
/// pass does); failing that, the largest admissible B if at most a quarter of the entries are
/// far; otherwise `None`. It depends on the lists only, never on the thread count. One serial
/// sweep over the entries (a histogram of the index spans by powers of two).
pub fn symmetric_plan<N: Neighbours + ?Sized>(lists: &N, n: usize) -> SymmetricPlan {
    plan_sampled(lists, n, 1)
}

/// [`symmetric_plan`] from the lists of one particle in `stride`: the runs of [`SYM_RUN`]
/// particles from 0, `stride` · [`SYM_RUN`], … (entries counted over those lists only).
fn plan_sampled<N: Neighbours + ?Sized>(lists: &N, n: usize, stride: usize) -> SymmetricPlan {
    // hist[k]: entries whose span d has bit length k (2^(k−1) ≤ d < 2^k).
    let mut hist = [0usize; 65];
    for start in (0..n).step_by(stride.max(1) * SYM_RUN) {
        let end = if start + SYM_RUN < n { start + SYM_RUN } else { n };
        for i in start..end {
            for &e in lists.of(i) {
                if e & GHOST == 0 {
                    let d = (e as usize).abs_diff(i);
                    hist[(usize::BITS - d.leading_zeros()) as usize] += 1;
                }
            }
        }
    }
    let entries: usize = hist.iter().sum();
    // Entries spanning at least 2^b: bit length above b.
    let far_at = |b: u32| hist[b as usize + 1..].iter().sum::<usize>();
    let b_min = SYM_BLOCK_MIN.trailing_zeros();
    let mut plan = SymmetricPlan {
        block: None,
        far_entries: far_at(b_min),
        entries,
    };
    let mut b = b_min;
    while b < usize::BITS - 1 && n / 4 >= 1usize << b {
        plan.far_entries = far_at(b);
        if plan.far_entries * 64 <= entries {
            plan.block = Some(1 << b);
            return plan;
        }
        b += 1;
    }
    if b > b_min && plan.far_entries * 4 <= entries {
        plan.block = Some(1 << (b - 1));
    }
    plan
}

avx2_dispatch! {
    /// One task of the symmetric pair pass (issue 15; measured in `examples/sph_bench.rs`): the pair
    /// sums of every pair once, both particles updated from the same shared quantities
    /// ([`pair_symmetric`]). `out` is the rate slice of particles `base ..`, 2 `block` long (shorter
    /// only where it ends at the last particle; `block` B from [`symmetric_plan`], `base` a multiple
    /// of B); the task takes the entries of its first B particles i. A pair is *near* when the blocks
    /// of i and j (index / B) are equal or adjacent: the task of the lower block takes it once, both
    /// particles updated (j > i in `out`); a *far* pair (blocks two or more apart) is added to i alone
    /// by i's task ([`pair_one_sided`]; j's task adds j's side), as are the axis-ghost entries (j sees
    /// its own ghost of i). The caller runs the tasks of the even blocks (chunks of 2 B from 0, `out`
    /// zeroed first), then those of the odd blocks (chunks of 2 B from B), then [`finish_rate`] per
    /// particle. No two tasks of a phase write the same particle and every particle receives its pair
    /// terms in a fixed order (its list order within a task, the even phase first), so the rates are
    /// bit-identical for any thread count; the order differs from the one-sided pass's, so the two
    /// agree to round-off. `corr`: the kernel-gradient corrections ([`super::correction::correction`],
    /// [`SphParams::gradient_correction`]; empty: the raw gradient): each side of a pair takes its
    /// own L in its continuity term (L_i for i, L_j for j) and, with [`GradientCorrection::Full`],
    /// the symmetrised ½(L_i + L_j) in force and work, which changes sign between the sides, so
    /// the pair forces stay antisymmetric (with [`GradientCorrection::Continuity`] the force keeps
    /// the raw gradient).
    pub fn pair_sums_symmetric_with, pair_sums_symmetric_avx2 => pair_sums_symmetric_impl
        [K: Kernel, N: Neighbours + ?Sized, const D: usize]
        (k: &K, params: &SphParams, packed: &[Packed<D>], grad: &[VelocityGradient<D>], corr: &[Correction<D>],
         lists: &N, base: usize, block: usize, out: &mut [Rate<D>])
}

#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn pair_sums_symmetric_impl<K: Kernel, N: Neighbours + ?Sized, const D: usize>(
    k: &K,
    params: &SphParams,
    packed: &[Packed<D>],
    grad: &[VelocityGradient<D>],
    corr: &[Correction<D>],
    lists: &N,
    base: usize,
    block: usize,
    out: &mut [Rate<D>],
) {
    let s = Sums {
        packed,
        grad,
        corr,
        base,
        block,
    };
    // The correction fixed at compile time too (`C`), so that the uncorrected pass carries no
    // trace of it (measured: +14 % instructions in a raw 3-D step with a run-time test).
    let raw = Sums { grad: &[], ..s };
    match (params.visc_reconstruct && grad.len() == packed.len(), !corr.is_empty()) {
        (true, true) => symmetric_sums::<LANES_R, true, true, K, N, D>(k, params, &s, lists, out),
        (true, false) => symmetric_sums::<LANES_R, true, false, K, N, D>(k, params, &s, lists, out),
        (false, true) if D < 3 => symmetric_sums::<{ 2 * LANES }, false, true, K, N, D>(k, params, &raw, lists, out),
        (false, false) if D < 3 => symmetric_sums::<{ 2 * LANES }, false, false, K, N, D>(k, params, &raw, lists, out),
        (false, true) => symmetric_sums::<LANES, false, true, K, N, D>(k, params, &raw, lists, out),
        (false, false) => symmetric_sums::<LANES, false, false, K, N, D>(k, params, &raw, lists, out),
    }
}

/// The inputs of one task of the symmetric pass ([`pair_sums_symmetric_with`]).
#[derive(Clone, Copy)]
struct Sums<'a, const D: usize> {
    packed: &'a [Packed<D>],
    grad: &'a [VelocityGradient<D>],
    corr: &'a [Correction<D>],
    base: usize,
    block: usize,
}

/// The task of [`pair_sums_symmetric_with`] with `G` lanes, the viscosity form `R` and the
/// correction `C` (`s.corr` not empty) fixed at compile time: the near pairs (j > i) of particle i are collected in list order into groups of
/// `G` and go through [`pair_core`] side by side (as the one-sided lane pass does), then both
/// sides are accumulated lane by lane in lane order ([`accumulate_symmetric`], with the pair's
/// corrections (L_i, L_j) with `C`); the last incomplete group pair by pair.
/// Far pairs and axis ghosts are added one-sided as they come ([`one_sided_entry`]). The order
/// depends on the lists and `block` only, so it is the same for any thread count. With `G` = 1
/// (the reconstructed form) every pair is taken as it comes, in list order.
#[inline(always)]
fn symmetric_sums<const G: usize, const R: bool, const C: bool, K: Kernel, N: Neighbours + ?Sized, const D: usize>(
    k: &K,
    params: &SphParams,
    s: &Sums<'_, D>,
    lists: &N,
    out: &mut [Rate<D>],
) {
    let (packed, grad, corr, base, block) = (s.packed, s.grad, s.corr, s.base, s.block);
    let zero = [[0.0; D]; D];
    let g = |j: usize| if R { &grad[j] } else { &zero };
    let cr = |i: usize, j: usize| if C { Some((&corr[i], &corr[j])) } else { None };
    let own = if block < out.len() { block } else { out.len() };
    for li in 0..own {
        let i = base + li;
        let pi = &packed[i];
        let mut near = [0usize; G];
        let mut nn = 0;
        for &e in lists.of(i) {
            let j = (e & !GHOST) as usize;
            if e & GHOST != 0 {
                one_sided_entry::<R, K, D>(k, params, packed, grad, corr, i, e, &mut out[li]);
                continue;
            }
            if j > i && j - base < out.len() {
                // Near (j in this block or the next): the pair once, both sides, in groups of G.
                near[nn] = j - base;
                nn += 1;
                if nn == G {
                    nn = 0;
                    let pj: [&Packed<D>; G] = core::array::from_fn(|l| &packed[base + near[l]]);
                    let gj: [&VelocityGradient<D>; G] = core::array::from_fn(|l| g(base + near[l]));
                    let c = pair_core::<G, R, K, D>(k, params, pi, &pj, g(i), &gj);
                    for l in 0..G {
                        let (a, b) = out.split_at_mut(near[l]);
                        accumulate_symmetric(params, pi, pj[l], &c, l, cr(i, base + near[l]), &mut a[li], &mut b[0]);
                    }
                }
            } else if j > i || j + block < base {
                // Far (two blocks or more apart): i's side only; j adds its own.
                one_sided_entry::<R, K, D>(k, params, packed, grad, corr, i, e, &mut out[li]);
            }
            // Otherwise j < i is near: the pair belongs to j's task (j's block or the previous).
        }
        for &lj in &near[..nn] {
            let j = base + lj;
            let c = pair_core::<1, R, K, D>(k, params, pi, &[&packed[j]], g(i), &[g(j)]);
            let (a, b) = out.split_at_mut(lj);
            accumulate_symmetric(params, pi, &packed[j], &c, 0, cr(i, j), &mut a[li], &mut b[0]);
        }
    }
}

/// The first-order consistent SPH velocity gradient of particle `i` (Randles & Libersky 1996, CMAME
/// 139:375; Bonet & Lok 1999, CMAME 180:97): G_i = B_i M_i⁻¹ with B = Σ_j V_j (v_j − v_i) ⊗ ∇_iW_ij and
/// the moment matrix M = Σ_j V_j (x_j − x_i) ⊗ ∇_iW_ij, which makes G exact for linear velocity
/// fields also in truncated supports (free surfaces, walls, the axis). Fluid neighbours and the
/// axis mirror images only (wall dummies carry a prescribed velocity, not the flow's); in the
/// axisymmetric mode V_j is the meridian-plane volume, so G is the (r, z) gradient. Zero for wall
/// particles and where M is singular (too few neighbours): no reconstruction there. Used by the
/// reconstructed viscosity ([`SphParams::visc_reconstruct`]).
#[inline]
pub fn velocity_gradient<K: Kernel, N: Neighbours + ?Sized, const D: usize>(
    k: &K,
    packed: &[Packed<D>],
    lists: &N,
    i: usize,
) -> VelocityGradient<D> {
    moments_impl::<true, false, K, N, D>(k, packed, lists, i).0
}

avx2_dispatch! {
    /// [`velocity_gradient`], compiled for AVX2 where `avx2` is given (bit-identical; see [`Avx2`]).
    pub fn velocity_gradient_with, velocity_gradient_avx2 => velocity_gradient_one
        [K: Kernel, N: Neighbours + ?Sized, const D: usize]
        (k: &K, packed: &[Packed<D>], lists: &N, i: usize) -> VelocityGradient<D>
}

#[inline(always)]
fn velocity_gradient_one<K: Kernel, N: Neighbours + ?Sized, const D: usize>(
    k: &K,
    packed: &[Packed<D>],
    lists: &N,
    i: usize,
) -> VelocityGradient<D> {
    moments_impl::<true, false, K, N, D>(k, packed, lists, i).0
}

avx2_dispatch! {
    /// The kernel-gradient correction of particle `i` ([`super::correction::correction`]),
    /// compiled for AVX2 where `avx2` is given (bit-identical; see [`Avx2`]).
    pub fn correction_with, correction_avx2 => correction_one
        [K: Kernel, N: Neighbours + ?Sized, const D: usize]
        (k: &K, packed: &[Packed<D>], lists: &N, i: usize) -> Correction<D>
}

/// [`super::correction::correction`]: the moment sums of [`moments_impl`] without the gradient.
#[inline(always)]
pub(super) fn correction_one<K: Kernel, N: Neighbours + ?Sized, const D: usize>(
    k: &K,
    packed: &[Packed<D>],
    lists: &N,
    i: usize,
) -> Correction<D> {
    moments_impl::<false, true, K, N, D>(k, packed, lists, i).1
}

avx2_dispatch! {
    /// [`velocity_gradient`] and [`super::correction::correction`] of particle `i` in one
    /// neighbour pass (the square root, division and kernel gradient of each pair once; both
    /// results bit for bit those of the separate passes), compiled for AVX2 where `avx2` is given.
    pub fn gradient_and_correction_with, gradient_and_correction_avx2 => gradient_and_correction_one
        [K: Kernel, N: Neighbours + ?Sized, const D: usize]
        (k: &K, packed: &[Packed<D>], lists: &N, i: usize) -> (VelocityGradient<D>, Correction<D>)
}

#[inline(always)]
fn gradient_and_correction_one<K: Kernel, N: Neighbours + ?Sized, const D: usize>(
    k: &K,
    packed: &[Packed<D>],
    lists: &N,
    i: usize,
) -> (VelocityGradient<D>, Correction<D>) {
    moments_impl::<true, true, K, N, D>(k, packed, lists, i)
}

/// Lanes of the gradient pass in 3-D (twice as many in 1-D and 2-D), as in the rate pass.
const LANES_G: usize = 4;

/// Room for the separations of one particle's in-support pairs, kept by the gradient pass for the
/// limiter sweep; a particle with more such pairs sweeps its list a second time instead.
const GRAD_KEEP: usize = 160;

/// The running sums of the moment pass ([`moments_impl`]) for one particle, accumulated pair by
/// pair in list order: the upper triangle of M over the fluid neighbours (the velocity
/// gradient's; the correction's fluid part too); for the velocity gradient B, the range
/// [dv_lo, dv_hi] of the neighbours' velocity differences (with 0, the particle itself) and the
/// number of pairs; for the kernel-gradient correction the upper triangle of M over the wall
/// dummies, `mw` (its M is `m` + `mw`: every neighbour in the support). Small, so that it lives in
/// registers; the separations kept for the limiter sweep are in a [`GradKeep`] beside it.
#[derive(Clone, Copy)]
struct GradSums<const D: usize> {
    b: VelocityGradient<D>,
    m: VelocityGradient<D>,
    dv_lo: [f64; D],
    dv_hi: [f64; D],
    /// Number of pairs summed (those beyond [`GRAD_KEEP`] are not kept).
    pairs: usize,
    /// The wall dummies' part of the correction's M_i (upper triangle).
    mw: VelocityGradient<D>,
    /// With the correction: the range (h_min, h_max) of the fluid neighbours inside the support,
    /// the particle itself included (the limiter weight of `GradientCorrection::FullLimited`,
    /// [`super::correction::limiter`]).
    hr: (f64, f64),
}

/// The separations x_i − x_j of the first [`GRAD_KEEP`] pairs summed into a [`GradSums`]; only
/// the first [`GradSums::pairs`] are written (no zeroing: measured 3 % of a stage-1 step).
type GradKeep<const D: usize> = [MaybeUninit<[f64; D]>; GRAD_KEEP];

impl<const D: usize> GradSums<D> {
    /// Adds one pair: `vi`, `vj` the velocities, `w` with V_j ∇_iW_ij = w · `dx`, `dx` = x_i − x_j.
    #[inline(always)]
    fn add(&mut self, keep: &mut GradKeep<D>, vi: &[f64; D], vj: &[f64; D], w: f64, dx: &[f64; D]) {
        for a in 0..D {
            let dv = vj[a] - vi[a];
            self.dv_lo[a] = if dv < self.dv_lo[a] { dv } else { self.dv_lo[a] };
            self.dv_hi[a] = if dv > self.dv_hi[a] { dv } else { self.dv_hi[a] };
            let wdv = w * dv;
            let wdx = w * dx[a];
            for c in 0..D {
                self.b[a][c] += wdv * dx[c];
            }
            // M as in [`add_moment`] (upper triangle), interleaved with B.
            for c in a..D {
                self.m[a][c] -= wdx * dx[c];
            }
        }
        if self.pairs < GRAD_KEEP {
            keep[self.pairs] = MaybeUninit::new(*dx);
        }
        self.pairs += 1;
    }

    /// The kept separations ([`GradSums::pairs`] ≤ [`GRAD_KEEP`]).
    #[inline(always)]
    fn kept<'k>(&self, keep: &'k GradKeep<D>) -> &'k [[f64; D]] {
        let n = if self.pairs < GRAD_KEEP { self.pairs } else { GRAD_KEEP };
        // SAFETY: `add` wrote entries 0..n (one per pair summed, in order), and `MaybeUninit<T>`
        // has the layout of `T`.
        unsafe { core::slice::from_raw_parts(keep.as_ptr().cast::<[f64; D]>(), n) }
    }
}

/// Adds the moment term −w x_ij ⊗ x_ij (V_j ∇_iW_ij = w `dx`) to the upper triangle of `m` (M is
/// symmetric: the lower one is copied at the end).
#[inline(always)]
fn add_moment<const D: usize>(m: &mut VelocityGradient<D>, w: f64, dx: &[f64; D]) {
    for a in 0..D {
        let wdx = w * dx[a];
        for c in a..D {
            m[a][c] -= wdx * dx[c];
        }
    }
}

/// The moment-pass pairs of particle `pi` with the `L` neighbours `pj` side by side (the kernel
/// gradient of every lane by the same expressions, so a pair's value does not depend on its lane
/// or on `L`), then added to `s` one by one in lane order: with `V` the velocity gradient's sums
/// (fluid neighbours inside the kernel support: wall dummies and coincident points are left out),
/// with `C` the correction's moments (every neighbour inside the support, coincident points left
/// out: the fluid part is the gradient's M, the walls' a sum of their own). The square root, the
/// division and the kernel gradient once per pair for both.
#[inline(always)]
fn gradient_lanes<const L: usize, const V: bool, const C: bool, K: Kernel, const D: usize>(
    k: &K,
    pi: &Packed<D>,
    pj: &[&Packed<D>; L],
    s: &mut GradSums<D>,
    keep: &mut GradKeep<D>,
) {
    let mut dx = [[0.0; D]; L];
    let mut r2 = [0.0; L];
    for l in 0..L {
        for a in 0..D {
            dx[l][a] = pi.x[a] - pj[l].x[a];
            r2[l] += dx[l][a] * dx[l][a];
        }
    }
    let mut inside = [false; L];
    let mut fluid = [false; L];
    let mut hbar = [0.0; L];
    for l in 0..L {
        hbar[l] = 0.5 * (pi.h + pj[l].h);
        let rmax = SUPPORT * 0.5 * (pi.h + pj[l].h);
        let rmax2 = rmax * rmax;
        inside[l] = r2[l] < rmax2 && r2[l] != 0.0;
        fluid[l] = inside[l] && pj[l].wall == 0.0;
        // Lanes not used get harmless values.
        let used = if C { inside[l] } else { fluid[l] };
        r2[l] = if used { r2[l] } else { rmax2 };
    }
    let mut w = [0.0; L];
    for l in 0..L {
        let r = sqrt(r2[l]);
        // One division: 1/(r² h̄) gives 1/h̄ and 1/r (as the rate pass forms them).
        let inv = 1.0 / (r2[l] * hbar[l]);
        let h_inv = r2[l] * inv;
        let dw = k.dw_q::<D>(r * h_inv, h_inv);
        w[l] = pj[l].vol * dw * (r * hbar[l] * inv); // V_j ∇_iW = w · dx
    }
    if C {
        for l in 0..L {
            let hj = if fluid[l] { pj[l].h } else { pi.h };
            s.hr.0 = if hj < s.hr.0 { hj } else { s.hr.0 };
            s.hr.1 = if hj > s.hr.1 { hj } else { s.hr.1 };
        }
    }
    for l in 0..L {
        if V && fluid[l] {
            s.add(keep, &pi.v, &pj[l].v, w[l], &dx[l]);
        } else if C && fluid[l] {
            add_moment(&mut s.m, w[l], &dx[l]);
        } else if C && inside[l] {
            add_moment(&mut s.mw, w[l], &dx[l]);
        }
    }
}

/// The sums of the moment pass of particle `i` over its list in list order: groups of `G`
/// entries through [`gradient_lanes`] side by side; groups with an axis ghost and the tail one by
/// one.
#[inline(always)]
fn gradient_sums<const G: usize, const V: bool, const C: bool, K: Kernel, const D: usize>(
    k: &K,
    packed: &[Packed<D>],
    entries: &[u32],
    i: usize,
    keep: &mut GradKeep<D>,
) -> GradSums<D> {
    let pi = &packed[i];
    let zero = [[0.0; D]; D];
    let mut s = GradSums {
        b: zero,
        m: zero,
        dv_lo: [0.0; D],
        dv_hi: [0.0; D],
        pairs: 0,
        mw: zero,
        hr: (pi.h, pi.h),
    };
    let one = |e: u32, s: &mut GradSums<D>, keep: &mut GradKeep<D>| {
        let j = (e & !GHOST) as usize;
        if e & GHOST != 0 {
            let g = packed[j].mirrored();
            gradient_lanes::<1, V, C, K, D>(k, pi, &[&g], s, keep);
        } else {
            gradient_lanes::<1, V, C, K, D>(k, pi, &[&packed[j]], s, keep);
        }
    };
    // The same grouping as [`pair_loop`]'s, written out: a shared closure-based visitor was
    // measured 30 % slower in the raw rate pass.
    let mut groups = entries.chunks_exact(G);
    for g in &mut groups {
        let mut any_ghost = 0;
        for &e in g {
            any_ghost |= e & GHOST;
        }
        if any_ghost != 0 {
            for &e in g {
                one(e, &mut s, keep);
            }
            continue;
        }
        let pj: [&Packed<D>; G] = core::array::from_fn(|l| &packed[g[l] as usize]);
        gradient_lanes::<G, V, C, K, D>(k, pi, &pj, &mut s, keep);
    }
    for &e in groups.remainder() {
        one(e, &mut s, keep);
    }
    s
}

/// One neighbour pass for particle `i`: the sums in lane groups ([`gradient_sums`]), with `V`
/// the velocity gradient (B, M and the neighbours' velocity range, keeping the separations of
/// the pairs; then G = B M⁻¹ and its limiter, [`limited_gradient`]), with `C` the kernel-gradient
/// correction's moments (then L from M = `m` + `mw`, exactly symmetric, [`super::correction::finish`]).
/// What is not asked for is zero (G) or the identity (L); wall particles get both.
#[inline(always)]
fn moments_impl<const V: bool, const C: bool, K: Kernel, N: Neighbours + ?Sized, const D: usize>(
    k: &K,
    packed: &[Packed<D>],
    lists: &N,
    i: usize,
) -> (VelocityGradient<D>, Correction<D>) {
    let zero = [[0.0; D]; D];
    if packed[i].wall != 0.0 {
        return (zero, Correction::default());
    }
    let mut keep: GradKeep<D> = [MaybeUninit::uninit(); GRAD_KEEP];
    let s = if D < 3 {
        gradient_sums::<{ 2 * LANES_G }, V, C, K, D>(k, packed, lists.of(i), i, &mut keep)
    } else {
        gradient_sums::<LANES_G, V, C, K, D>(k, packed, lists.of(i), i, &mut keep)
    };
    let g = if V {
        limited_gradient(packed, lists, i, &s, &keep)
    } else {
        zero
    };
    let c = if C {
        let mut mc = zero;
        for a in 0..D {
            for c in a..D {
                mc[a][c] = s.m[a][c] + s.mw[a][c];
                mc[c][a] = mc[a][c];
            }
        }
        finish(&mc, s.hr)
    } else {
        Correction::default()
    };
    (g, c)
}

/// G = B M⁻¹ of particle `i` from its sums `s`, limited: the limiter's extremes from the
/// separations kept in `keep` (a second pass over the list only for a particle with more than
/// [`GRAD_KEEP`] in-support pairs). Zero where M is singular.
#[inline(always)]
fn limited_gradient<N: Neighbours + ?Sized, const D: usize>(
    packed: &[Packed<D>],
    lists: &N,
    i: usize,
    s: &GradSums<D>,
    keep: &GradKeep<D>,
) -> VelocityGradient<D> {
    let zero = [[0.0; D]; D];
    let mut m = s.m;
    for a in 0..D {
        for c in 0..a {
            m[a][c] = m[c][a];
        }
    }
    let Some(mut g) = right_divide(&s.b, &m) else {
        return zero;
    };
    // Barth & Jespersen (1989, AIAA 89-0366) limiting, as for meshless MUSCL (Hopkins 2015, MNRAS
    // 450:53, app. B): each component's slope is scaled so that the reconstruction to every pair
    // midpoint, v_i + ½ G (x_j − x_i), stays within the range of the neighbours' values. Next to a
    // plateau (the foot of a shock) the slope vanishes, and the pair across the foot keeps its full
    // viscosity; without it the kernel-averaged gradients make neighbours in a shock front look
    // "smooth" and the front rings (+27 % overshoot of a 30 MPa water shock).
    // The limiter min over pairs of dv_hi/d (for d above the range) is dv_hi/max d (division is
    // monotone), and likewise below: the sweep only tracks the extreme excursions.
    let mut half_g = zero;
    for a in 0..D {
        for c in 0..D {
            half_g[a][c] = -0.5 * g[a][c];
        }
    }
    let mut d_max = [f64::NEG_INFINITY; D];
    let mut d_min = [f64::INFINITY; D];
    let mut extremes = |dx: &[f64; D]| {
        for a in 0..D {
            let mut d = 0.0;
            for c in 0..D {
                d += half_g[a][c] * dx[c];
            }
            d_max[a] = if d > d_max[a] { d } else { d_max[a] };
            d_min[a] = if d < d_min[a] { d } else { d_min[a] };
        }
    };
    if s.pairs <= GRAD_KEEP {
        for dx in s.kept(keep) {
            extremes(dx);
        }
    } else {
        gradient_pairs(packed, lists, i, |_, dx, _| extremes(&dx));
    }
    let mut psi = [1.0f64; D];
    for a in 0..D {
        // Excursions below 1e-10 of the neighbour range are round-off (a linear field at a free
        // surface has its extremum at the particle itself).
        let tol = 1e-10 * (s.dv_hi[a] - s.dv_lo[a]);
        if d_max[a] > s.dv_hi[a] + tol {
            let lim = s.dv_hi[a] / d_max[a];
            psi[a] = if lim < psi[a] { lim } else { psi[a] };
        }
        if d_min[a] < s.dv_lo[a] - tol {
            let lim = s.dv_lo[a] / d_min[a];
            psi[a] = if lim < psi[a] { lim } else { psi[a] };
        }
    }
    for a in 0..D {
        for c in 0..D {
            g[a][c] *= psi[a];
        }
    }
    g
}

/// Calls `f(p_j, x_i − x_j, r²)` for every fluid neighbour of `i` (axis mirror images included,
/// wall dummies left out) inside the kernel support: the pairs of the gradient estimate (here the
/// limiter's second sweep for particles with more than [`GRAD_KEEP`] of them).
#[inline(always)]
fn gradient_pairs<N: Neighbours + ?Sized, F: FnMut(&Packed<D>, [f64; D], f64), const D: usize>(
    packed: &[Packed<D>],
    lists: &N,
    i: usize,
    mut f: F,
) {
    let pi = &packed[i];
    for &e in lists.of(i) {
        let mirrored;
        let pj = if e & GHOST != 0 {
            mirrored = packed[(e & !GHOST) as usize].mirrored();
            &mirrored
        } else {
            &packed[e as usize]
        };
        if pj.wall != 0.0 {
            continue;
        }
        let mut dx = [0.0; D];
        let mut r2 = 0.0;
        for a in 0..D {
            dx[a] = pi.x[a] - pj.x[a];
            r2 += dx[a] * dx[a];
        }
        let rmax = SUPPORT * 0.5 * (pi.h + pj.h);
        if r2 < rmax * rmax && r2 != 0.0 {
            f(pj, dx, r2);
        }
    }
}
