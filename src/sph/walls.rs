//! Rigid walls by dummy particles (Adami, Hu & Adams 2012, JCP 231:7057; seed eqs. 7–9).
//!
//! A wall is a few layers (four in the seed) of dummy particles of kind [`WALL`]. Before every rate
//! evaluation each dummy w gets, from its fluid neighbours f (Adami eq. 27, seed eq. 8),
//!
//! p_w = [Σ_f p_f W_wf + (g − a_w) · Σ_f ρ_f x_wf W_wf] / Σ_f W_wf,  x_wf = x_w − x_f,
//!
//! its density from p_w by seed eq. (9), ρ_w = ρ_r (p_w/B0 + 1)^{1/δ} ([`WallDensity::Tait`]), or by
//! inverting its own material's EoS at fixed e ([`WallDensity::MaterialInverse`], Newton), and the
//! velocity used in the viscous term (Adami eqs. 22–23): with û_w = Σ_f v_f W_wf / Σ_f W_wf,
//! no slip ṽ_w = 2u_w − û_w, free slip ṽ_w = û_w + 2((u_w − û_w)·n) n (only the normal relative
//! velocity is mirrored). The continuity and pressure terms use the prescribed wall velocity u_w.
//! Moving walls: positions and velocities of dummies follow u_w and the prescribed acceleration a_w
//! ([`super::SphParams::wall_accel`]), which also enters p_w above.
//!
//! A dummy without fluid neighbours gets `wall_p_default` and keeps its density.
//! The load on the wall is the rate `dv` of the dummies times their mass ([`super::Rate`]).
//!
//! **A wall that holds, and no silent leak.** With [`super::SphParams::wall_surface`] set, every
//! step ends with [`hold_off`] (the rigid wall's impenetrability as a constraint on the particles'
//! cells, for what the dummies' pressure does not hold: light gas squeezed against the wall) and
//! then [`check_penetration`]: a fluid particle behind the wall surface, inside the slab the dummies
//! fill, is [`Error::WallPenetrated`] (index and position), never carried on as if it were fluid.

use super::neighbours::{Neighbours, GHOST};
use super::rates::Packed;
use super::{SphParams, WallDensity, WallSlip, WALL};
use crate::eos::{Eos, Material};
use crate::error::{Error, Result};
use crate::kernel::Kernel;

/// Extrapolated state of one dummy particle.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallAux<const D: usize> {
    /// Wall pressure p_w [Pa] (seed eq. 8).
    pub p: f64,
    /// Wall density ρ_w [kg/m³] (seed eq. 9 or EoS inverse).
    pub rho: f64,
    /// Sound speed at (ρ_w, e_w) [m/s].
    pub c: f64,
    /// Dummy velocity for viscosity ṽ_w [m/s].
    pub vv: [f64; D],
}

impl<const D: usize> Default for WallAux<D> {
    fn default() -> Self {
        WallAux {
            p: 0.0,
            rho: 1.0,
            c: 0.0,
            vv: [0.0; D],
        }
    }
}

/// Density of a dummy from its pressure.
fn wall_density(params: &SphParams, mat: &Material, e: f64, p: f64, rho_guess: f64) -> Result<f64> {
    match params.wall_density {
        WallDensity::Tait => {
            let [rr, b0, delta] = params.wall_tait;
            let mut x = p / b0 + 1.0;
            // Tension beyond −B0 would need zero density: floor the ratio (documented cut-off).
            if x < 1e-3 {
                x = 1e-3;
            }
            Ok(rr * crate::math::powf(x, 1.0 / delta))
        }
        WallDensity::MaterialInverse => {
            // Newton's method with a finite-difference slope ∂p/∂ρ|_e (monotone EoS assumed).
            let mut rho = rho_guess;
            for _ in 0..100 {
                let pr = mat.pressure_from_density_energy(rho, e)?;
                let dr = 1e-7 * rho;
                let slope = (mat.pressure_from_density_energy(rho + dr, e)? - pr) / dr;
                if slope.is_nan() || slope <= 0.0 {
                    break;
                }
                let mut nr = rho - (pr - p) / slope;
                if nr <= 0.5 * rho {
                    nr = 0.5 * rho;
                } else if nr >= 2.0 * rho {
                    nr = 2.0 * rho;
                }
                if crate::math::abs(nr - rho) <= 1e-10 * rho {
                    return Ok(nr);
                }
                rho = nr;
            }
            Err(Error::NotConverged {
                what: "wall density from the EoS inverse",
            })
        }
    }
}

/// Seed eqs. (8)–(9) for dummy `i` from the packed fluid state (its list holds fluid particles only).
#[allow(clippy::too_many_arguments)]
pub fn wall_one<K: Kernel, N: Neighbours + ?Sized, const D: usize>(
    k: &K,
    params: &SphParams,
    materials: &[Material],
    packed: &[Packed<D>],
    lists: &N,
    i: usize,
    mat: u32,
    e: f64,
    normal: Option<&[f64; D]>,
) -> Result<WallAux<D>> {
    let pw = &packed[i];
    let mut sw = 0.0;
    let mut sp = 0.0;
    let mut sr = [0.0; D];
    let mut sv = [0.0; D];
    for &en in lists.of(i) {
        let pf = if en & GHOST != 0 {
            packed[(en & !GHOST) as usize].mirrored()
        } else {
            packed[en as usize]
        };
        let mut r2 = 0.0;
        let mut dx = [0.0; D];
        for a in 0..D {
            dx[a] = pw.x[a] - pf.x[a];
            r2 += dx[a] * dx[a];
        }
        let (w, _) = k.w_dw::<D>(crate::math::sqrt(r2), 0.5 * (pw.h + pf.h));
        if w == 0.0 {
            continue;
        }
        sw += w;
        sp += pf.p * w;
        for a in 0..D {
            sr[a] += pf.rho * dx[a] * w;
            sv[a] += pf.v[a] * w;
        }
    }
    let material = &materials[mat as usize];
    if sw == 0.0 {
        let p = params.wall_p_default;
        let rho = pw.rho;
        let (_, c) = material.pressure_sound_speed(rho, e)?;
        return Ok(WallAux { p, rho, c, vv: pw.v });
    }
    let mut ga = 0.0;
    for a in 0..D {
        ga += (params.gravity[a] - params.wall_accel[a]) * sr[a];
    }
    let p = (sp + ga) / sw;
    crate::error::finite(p, "wall pressure")?;
    let rho = wall_density(params, material, e, p, pw.rho)?;
    let (_, c) = material.pressure_sound_speed(rho, e)?;
    let mut uh = [0.0; D];
    for a in 0..D {
        uh[a] = sv[a] / sw;
    }
    let mut vv = [0.0; D];
    match params.wall_slip {
        WallSlip::NoSlip => {
            for a in 0..D {
                vv[a] = 2.0 * pw.v[a] - uh[a];
            }
        }
        WallSlip::FreeSlip => {
            let n = normal.ok_or(Error::InvalidParameter {
                what: "free-slip walls need normals",
            })?;
            let mut dn = 0.0;
            for a in 0..D {
                dn += (pw.v[a] - uh[a]) * n[a];
            }
            for a in 0..D {
                vv[a] = uh[a] + 2.0 * dn * n[a];
            }
        }
    }
    Ok(WallAux { p, rho, c, vv })
}

/// Copies the dummy states into the packed array and the particle arrays (serial, O(N)).
#[allow(clippy::too_many_arguments)]
pub fn apply<const D: usize>(
    params: &SphParams,
    kind: &[u32],
    aux: &[WallAux<D>],
    m: &[f64],
    packed: &mut [Packed<D>],
    rho: &mut [f64],
    p: &mut [f64],
    c: &mut [f64],
) {
    for i in 0..kind.len() {
        if kind[i] == WALL {
            let a = &aux[i];
            packed[i].vv = a.vv;
            packed[i].set_thermo(params, a.rho, a.p, a.c, m[i]);
            rho[i] = a.rho;
            p[i] = a.p;
            c[i] = a.c;
        }
    }
}

/// The surface of a rigid plane wall for the penetration check ([`check_penetration`]): the plane
/// x[`axis`] = `position` with the fluid on the side `side` (+1 or −1), over the tangential box
/// `[lo, hi]` (the `axis` component ignored), backed by a slab of dummies `depth` thick (layers ×
/// spacing). Vectors have three components; the first D are used. [`WallPlane::surface`] gives the
/// surface of a dummy plane.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallSurface {
    /// Normal axis (0 .. D).
    pub axis: u32,
    /// +1 when the fluid lies at larger coordinates, −1 otherwise.
    pub side: f64,
    /// Coordinate of the wall surface [m].
    pub position: f64,
    /// Tangential lower bounds [m].
    pub lo: [f64; 3],
    /// Tangential upper bounds [m].
    pub hi: [f64; 3],
    /// Thickness of the dummy slab behind the surface [m].
    pub depth: f64,
}

impl WallSurface {
    /// Checks axis < D, side = ±1, finite bounds and a positive depth.
    pub fn validate<const D: usize>(&self) -> Result<()> {
        let ok = (self.axis as usize) < D
            && (self.side == 1.0 || self.side == -1.0)
            && self.position.is_finite()
            && self.depth.is_finite()
            && self.depth > 0.0
            && (0..D).all(|k| k == self.axis as usize || (self.lo[k].is_finite() && self.hi[k].is_finite()));
        if ok {
            Ok(())
        } else {
            Err(Error::InvalidParameter {
                what: "wall surface: axis < D, side = ±1, finite bounds, depth > 0",
            })
        }
    }

    /// Signed distance of `x` from the surface, positive on the fluid side [m], where `x` lies over
    /// the wall (tangential coordinates inside `[lo, hi]`); `None` beside it.
    #[inline]
    pub fn distance<const D: usize>(&self, x: &[f64; D]) -> Option<f64> {
        let axis = self.axis as usize;
        for k in 0..D {
            if k != axis && !(x[k] >= self.lo[k] && x[k] <= self.hi[k]) {
                return None;
            }
        }
        Some(self.side * (x[axis] - self.position))
    }
}

/// The no-leak check of a step: a fluid particle over the wall of [`super::SphParams::wall_surface`]
/// and behind its surface, inside the dummy slab (0 < −distance ≤ depth), is
/// [`Error::WallPenetrated`] with its index and position (the first such particle). Nothing to do
/// without a wall surface.
pub fn check_penetration<const D: usize>(params: &SphParams, x: &[[f64; D]], kind: &[u32]) -> Result<()> {
    let Some(s) = params.wall_surface else {
        return Ok(());
    };
    for (i, (xi, &k)) in x.iter().zip(kind).enumerate() {
        if k == WALL {
            continue;
        }
        if let Some(d) = s.distance(xi) {
            if d < 0.0 && -d <= s.depth {
                let mut position = [0.0; 3];
                position[..D].copy_from_slice(xi);
                return Err(Error::WallPenetrated {
                    particle: i,
                    position,
                    depth: -d,
                });
            }
        }
    }
    Ok(())
}

/// The fraction ζ of a fluid particle's own spacing s_i = h_i/κ that [`hold_off`] keeps between it and a
/// rigid wall surface: ½, the half-width of the particle's cell (the particle stands for the fluid
/// in the cell of width s_i around it, and that cell must not reach into the wall).
pub const HOLD_FRACTION: f64 = 0.5;

/// The impenetrability of the rigid wall of [`super::SphParams::wall_surface`] as a unilateral
/// constraint on the fluid particles' cells, applied at the end of a step (positions `x`, velocities
/// `v`, specific energies `e` [J/kg] at t + dt; `x0` the positions at t): the rigid-wall condition
/// (v − u_w)·n ≥ 0 on the wall (the wall is at rest; n its normal into the fluid; Adami, Hu & Adams
/// 2012 §2.3 impose it weakly, through the dummies' mirrored velocity, which is what a particle
/// much lighter or smaller than the dummies can overrun). For each fluid particle over the wall,
/// with d its distance from the surface and d_c = ζ s_i ([`HOLD_FRACTION`], s_i = h_i/κ):
///
/// * its cell stays off the wall: d(t + dt) ← max(d(t + dt), d_c), along n only (its ring factor
///   and its tangential motion are unchanged). A cell that grows against the wall (gas expanding
///   after being squeezed onto it) thus moves its centre away, as the fluid of a cell whose
///   wall-side face stays on a rigid wall does;
/// * inside d < d_c a velocity towards the wall is stopped, v_n ← 0 (a perfectly inelastic contact
///   with the rigid wall, whose impulse the wall takes up), and its kinetic energy ½ v_n² per unit
///   mass becomes internal energy, so that the total energy is conserved.
///
/// The dummies' pressure still carries the load: in the runs of `tests/sph_wall_hold.rs` the
/// constraint acts only on the light gas squeezed against the plate (the water is held off by the
/// Riemann wall alone). A particle that was behind the surface at t is left to
/// [`check_penetration`]. Nothing to do without a wall surface or with κ = 0 (fixed h: d_c = 0,
/// the surface itself).
#[allow(clippy::too_many_arguments)]
pub fn hold_off<const D: usize>(
    params: &SphParams,
    x0: &[[f64; D]],
    x: &mut [[f64; D]],
    v: &mut [[f64; D]],
    e: &mut [f64],
    h: &[f64],
    kind: &[u32],
) {
    let Some(s) = params.wall_surface else {
        return;
    };
    let axis = s.axis as usize;
    if axis >= D {
        return; // refused by SphParams::validate
    }
    let kappa = params.h_factor;
    for i in 0..x.len() {
        if kind[i] == WALL {
            continue;
        }
        let (Some(d0), Some(d1)) = (s.distance(&x0[i]), s.distance(&x[i])) else {
            continue;
        };
        if d0 < 0.0 {
            continue;
        }
        let dc = if kappa > 0.0 { HOLD_FRACTION * h[i] / kappa } else { 0.0 };
        if d1 < dc {
            x[i][axis] = s.position + s.side * dc;
        }
        let vn = s.side * v[i][axis];
        if d1 < dc && vn < 0.0 {
            v[i][axis] = 0.0;
            e[i] += 0.5 * vn * vn;
        }
    }
}

/// An axis-aligned wall plane of dummy particles: the wall surface is `x[axis] = position`, the
/// fluid is on the side `side` (+1 or −1), the dummies fill `layers` layers of spacing `dx` [m]
/// behind it, and the tangential coordinates span `[lo, hi]` (the `axis` component is ignored).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallPlane<const D: usize> {
    /// Normal axis (0 .. D).
    pub axis: usize,
    /// +1 when the fluid lies at larger coordinates, −1 otherwise.
    pub side: f64,
    /// Coordinate of the wall surface [m].
    pub position: f64,
    /// Tangential lower bounds [m].
    pub lo: [f64; D],
    /// Tangential upper bounds [m].
    pub hi: [f64; D],
    /// Particle spacing [m].
    pub dx: f64,
    /// Number of layers (4 in the seed).
    pub layers: usize,
}

impl<const D: usize> WallPlane<D> {
    fn counts(&self) -> Result<[usize; D]> {
        if self.axis >= D || !(self.side == 1.0 || self.side == -1.0) || self.layers == 0 {
            return Err(Error::InvalidParameter {
                what: "wall plane: axis < D, side = ±1, layers > 0",
            });
        }
        crate::error::positive(self.dx, "wall spacing")?;
        let mut c = [1usize; D];
        for k in 0..D {
            if k == self.axis {
                c[k] = self.layers;
            } else {
                let l = self.hi[k] - self.lo[k];
                if !(l.is_finite() && l > 0.0) {
                    return Err(Error::InvalidParameter {
                        what: "wall plane: need lo < hi",
                    });
                }
                c[k] = (l / self.dx + 0.5) as usize;
                c[k] = c[k].max(1);
            }
        }
        Ok(c)
    }

    /// The surface of this wall for the penetration check ([`check_penetration`]): tangentially
    /// the span of its dummies, depth layers × spacing.
    pub fn surface(&self) -> WallSurface {
        let mut lo = [0.0; 3];
        let mut hi = [0.0; 3];
        lo[..D].copy_from_slice(&self.lo);
        hi[..D].copy_from_slice(&self.hi);
        WallSurface {
            axis: self.axis as u32,
            side: self.side,
            position: self.position,
            lo,
            hi,
            depth: self.layers as f64 * self.dx,
        }
    }

    /// Number of dummies.
    #[allow(clippy::len_without_is_empty)]
    pub fn len(&self) -> Result<usize> {
        Ok(self.counts()?.iter().product())
    }

    /// Writes the positions and unit normals (towards the fluid) of the dummies, layer by layer.
    pub fn fill(&self, x: &mut [[f64; D]], normal: &mut [[f64; D]]) -> Result<usize> {
        let c = self.counts()?;
        let n: usize = c.iter().product();
        if x.len() < n || normal.len() < n {
            return Err(Error::LengthMismatch {
                what: "wall plane output",
                expected: n,
                got: x.len().min(normal.len()),
            });
        }
        let mut idx = [0usize; D];
        for out in 0..n {
            let mut p = [0.0; D];
            for k in 0..D {
                p[k] = if k == self.axis {
                    self.position - self.side * (idx[k] as f64 + 0.5) * self.dx
                } else {
                    self.lo[k] + (idx[k] as f64 + 0.5) * self.dx
                };
            }
            x[out] = p;
            let mut nn = [0.0; D];
            nn[self.axis] = self.side;
            normal[out] = nn;
            for k in 0..D {
                idx[k] += 1;
                if idx[k] < c[k] {
                    break;
                }
                idx[k] = 0;
            }
        }
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sph::{Geometry, FLUID};

    /// The plane z = 0 (fluid above), over 0 ≤ x ≤ 1, 4 mm dummies × 4 layers; κ = 1.3.
    fn params() -> SphParams {
        let mut p = SphParams::new(Geometry::Cartesian, [-1.0, -1.0, 0.0], [2.0, 2.0, 0.0]);
        p.h_factor = 1.3;
        p.wall_surface = Some(WallSurface {
            axis: 1,
            side: 1.0,
            position: 0.0,
            lo: [0.0; 3],
            hi: [1.0, 0.0, 0.0],
            depth: 0.016,
        });
        p
    }

    #[test]
    fn hold_off_stops_an_approaching_cell_at_the_wall_and_keeps_the_energy() {
        let p = params();
        let h = 1.3 * 2e-3; // own spacing 2 mm: the cell's half-width is 1 mm
                            // 0: approaching, ends inside the hold zone; 1: receding inside it; 2: beside the wall;
                            // 3: behind the surface already at t (left to the check); 4: approaching, still outside.
        let x0 = [[0.5, 1.5e-3], [0.5, 0.5e-3], [1.5, 1.5e-3], [0.5, -1e-4], [0.5, 5e-3]];
        let mut x = [[0.5, 0.2e-3], [0.5, 0.8e-3], [1.5, 0.2e-3], [0.5, -2e-4], [0.5, 4e-3]];
        let v0 = [[3.0, -40.0], [3.0, 30.0], [0.0, -40.0], [0.0, -1.0], [0.0, -40.0]];
        let mut v = v0;
        let e0 = [1e5; 5];
        let mut e = e0;
        let hs = [h; 5];
        let kind = [FLUID; 5];
        let x_in = x;
        hold_off(&p, &x0, &mut x, &mut v, &mut e, &hs, &kind);
        // 0: put at the cell's half-width, normal velocity stopped, its kinetic energy kept as heat.
        assert!((x[0][1] - 1e-3).abs() < 1e-15 && x[0][0] == 0.5);
        assert_eq!(v[0], [3.0, 0.0]);
        let ke = |u: &[f64; 2]| 0.5 * (u[0] * u[0] + u[1] * u[1]);
        assert!(((ke(&v[0]) + e[0]) - (ke(&v0[0]) + e0[0])).abs() < 1e-9 * e0[0]);
        // 1: receding inside the zone: its cell is pushed off the wall, its velocity kept.
        assert!((x[1][1] - 1e-3).abs() < 1e-15 && v[1] == v0[1] && e[1] == e0[1]);
        // 2, 3, 4: untouched.
        for k in 2..5 {
            assert_eq!((x[k], v[k], e[k]), (x_in[k], v0[k], e0[k]), "particle {k}");
        }
        // The check still sees particle 3 behind the surface.
        assert!(matches!(
            check_penetration(&p, &x, &kind),
            Err(Error::WallPenetrated { particle: 3, .. })
        ));
    }

    #[test]
    fn hold_off_does_nothing_without_a_wall_surface() {
        let mut p = params();
        p.wall_surface = None;
        let x0 = [[0.5, 1.5e-3]];
        let mut x = [[0.5, 0.2e-3]];
        let mut v = [[0.0, -40.0]];
        let mut e = [1e5];
        hold_off(&p, &x0, &mut x, &mut v, &mut e, &[2.6e-3], &[FLUID]);
        assert_eq!((x, v, e), ([[0.5, 0.2e-3]], [[0.0, -40.0]], [1e5]));
    }
}
