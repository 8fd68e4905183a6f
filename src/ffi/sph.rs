//! C ABI for the `sph` module: a C host with its own particle arrays (structure of arrays, positions
//! and velocities as `n × dim` row-major doubles) builds neighbour lists, evaluates rates (EoS,
//! dummy walls, seed eqs. 1–3 with viscosity) and advances steps, with caller-owned workspaces whose
//! lengths it queries first (`undex_sph_workspace_len`).
//!
//! `dim` is 1, 2 or 3 (2 for the axisymmetric mode, whose coordinates are (r, z)). Materials cross
//! as [`SphMaterial`] (a tag plus the four parameter structs). Wall dummies carry their volume in
//! `m` (see `undex::sph::Particles`).

#![allow(clippy::needless_range_loop)]

use super::{add, byte_len, disjoint, guard, in_ref, mul, out_mut, slice_mut, slice_ref, Buf};
use crate::eos::{
    IdealGas, IdealGasParams, Jwl, JwlParams, Material, MieGruneisen, MieGruneisenParams, Tait, TaitParams,
};
use crate::error::{Error, Result};
use crate::sph::integrate::{evaluate_detached, step, Constants, ParticlesRef, Workspace};
use crate::sph::neighbours::{bin, build, grid_for, h_max, visit_neighbours, Cells, CellsRef, Grid, NeighbourLists};
use crate::sph::rates::{Packed, Rate};
use crate::sph::walls::{WallAux, WallSurface};
use crate::sph::{Correction, DensityDiffusion, Geometry, GradientCorrection, Particles, Serial, SphParams};
use crate::Status;

/// Material tag of [`SphMaterial`].
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SphMaterialKind {
    /// JWL detonation products (`jwl`).
    Jwl = 0,
    /// Mie–Grüneisen water (`mie_gruneisen`).
    MieGruneisen = 1,
    /// Tait water (`tait`).
    Tait = 2,
    /// Ideal gas (`ideal_gas`).
    IdealGas = 3,
}

/// A material for the C ABI: `kind` ([`SphMaterialKind`] as a number) selects which parameter set
/// is used; the others are ignored.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct SphMaterial {
    /// [`SphMaterialKind`] code.
    pub kind: u32,
    /// JWL parameters.
    pub jwl: JwlParams,
    /// Mie–Grüneisen parameters.
    pub mie_gruneisen: MieGruneisenParams,
    /// Tait parameters.
    pub tait: TaitParams,
    /// Ideal-gas parameters.
    pub ideal_gas: IdealGasParams,
}

/// Views of the caller's particle arrays (all of length `n`; `x`, `v`, `normal`: `n × dim`).
/// `normal` may be NULL when no wall uses free slip; `t_light` may be NULL without explosives.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct SphParticles {
    /// Number of particles.
    pub n: usize,
    /// Positions [m], n × dim.
    pub x: *mut f64,
    /// Velocities [m/s], n × dim.
    pub v: *mut f64,
    /// Densities [kg/m³].
    pub rho: *mut f64,
    /// Specific internal energies [J/kg].
    pub e: *mut f64,
    /// Smoothing lengths [m].
    pub h: *mut f64,
    /// Pressures [Pa] (output).
    pub p: *mut f64,
    /// Sound speeds [m/s] (output).
    pub c: *mut f64,
    /// Masses [kg] (wall dummies: volume [m^dim]).
    pub m: *const f64,
    /// Material ids (index into the material array).
    pub mat: *const u32,
    /// Kinds: 0 fluid, 1 wall.
    pub kind: *const u32,
    /// Lighting times [s] (NULL: none lit).
    pub t_light: *const f64,
    /// Wall normals, n × dim (NULL allowed without free-slip walls).
    pub normal: *const f64,
}

/// Workspace lengths for [`undex_sph_step`] and [`undex_sph_evaluate`].
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SphWorkspaceLen {
    /// Doubles in `dwork`.
    pub doubles: usize,
    /// `uint32_t`s in `iwork`.
    pub indices: usize,
}

/// Solver parameters for the C ABI: the fields of `undex::sph::SphParams`, with the enums as codes
/// (`kernel`: `UndexKernelKind`; `geometry`: `UndexGeometry`; `wall_slip`: `UndexWallSlip`;
/// `wall_density`: `UndexWallDensity`). Fill it with [`undex_sph_params_default`] and adjust.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphConfig {
    /// Kernel code (0 cubic spline, 1 Wendland C2).
    pub kernel: u32,
    /// Geometry code (0 Cartesian, 1 axisymmetric).
    pub geometry: u32,
    /// Monaghan α [-].
    pub alpha: f64,
    /// Monaghan β [-].
    pub beta: f64,
    /// Viscosity regulariser η / h̄ [-].
    pub eta: f64,
    /// Courant number [-].
    pub cfl: f64,
    /// Force time-step coefficient [-].
    pub cfl_force: f64,
    /// Smoothing-length factor κ (0: fixed h) [-].
    pub h_factor: f64,
    /// Neighbour-list skin [-].
    pub skin: f64,
    /// Gravity [m/s²].
    pub gravity: [f64; 3],
    /// Wall acceleration [m/s²].
    pub wall_accel: [f64; 3],
    /// Wall slip code (0 free slip, 1 no slip).
    pub wall_slip: u32,
    /// Wall density code (0 seed eq. 9, 1 EoS inverse).
    pub wall_density: u32,
    /// Seed eq. (9) parameters [ρ_r kg/m³, B0 Pa, δ -].
    pub wall_tait: [f64; 3],
    /// Pressure of a dummy without fluid neighbours [Pa].
    pub wall_p_default: f64,
    /// Background pressure subtracted in the momentum equation [Pa] (0: the seed's form).
    pub p_background: f64,
    /// 1: pairs of different materials interact through the acoustic Riemann problem at their contact
    /// (`SphParams::contact_riemann`); 0: the seed's pair terms.
    pub contact_riemann: u32,
    /// Nonzero: the reconstructed artificial viscosity (`SphParams::visc_reconstruct`, Frontiere et
    /// al. 2017, Rosswog 2020); 0: the seed's Monaghan viscosity on the raw velocity jumps.
    pub visc_reconstruct: u32,
    /// Kernel-gradient correction (`SphParams::gradient_correction`, Bonet & Lok 1999): 0 off (the
    /// seed's form), 1 the continuity equation only, 2 continuity, momentum and energy (symmetrised,
    /// conservative), 3 as 2 with the momentum and energy correction switched off across a
    /// non-uniform support such as a shock front (`GradientCorrection::FullLimited`).
    pub gradient_correction: u32,
    /// Density diffusion in the continuity equation (`SphParams::density_diffusion`, δ-SPH):
    /// 0 off (the seed's form), 1 Molteni & Colagrossi 2009, 2 the same with the hydrostatic
    /// correction of Fourtakas et al. 2019.
    pub density_diffusion: u32,
    /// Its coefficient δ [-] (0.1 usual; ignored when `density_diffusion` is 0).
    pub density_diffusion_delta: f64,
    /// Nonzero: every step keeps the fluid particles' cells off `wall_surface` (`walls::hold_off`)
    /// and checks that no fluid particle is behind it (`SphParams::wall_surface`; one that is
    /// returns `UNDEX_STATUS_WALL_PENETRATED`); 0: neither.
    pub wall_check: u32,
    /// Nonzero: the Riemann wall (`SphParams::wall_riemann`, Zhang, Hu & Adams 2017); 0: the
    /// seed's pair terms with the dummies.
    pub wall_riemann: u32,
    /// The rigid wall surface of the check (ignored when `wall_check` is 0).
    pub wall_surface: WallSurface,
    /// Programmed-burn ramp length [m].
    pub burn_width: f64,
    /// Domain lower corner [m].
    pub lo: [f64; 3],
    /// Domain upper corner [m].
    pub hi: [f64; 3],
}

fn code_err(what: &'static str, v: u32, max: f64) -> Error {
    Error::OutOfRange {
        what,
        value: v as f64,
        min: 0.0,
        max,
    }
}

impl SphConfig {
    fn from_params(p: &SphParams) -> Self {
        SphConfig {
            kernel: p.kernel as u32,
            geometry: p.geometry as u32,
            alpha: p.alpha,
            beta: p.beta,
            eta: p.eta,
            cfl: p.cfl,
            cfl_force: p.cfl_force,
            h_factor: p.h_factor,
            skin: p.skin,
            gravity: p.gravity,
            wall_accel: p.wall_accel,
            wall_slip: p.wall_slip as u32,
            wall_density: p.wall_density as u32,
            wall_tait: p.wall_tait,
            wall_p_default: p.wall_p_default,
            p_background: p.p_background,
            contact_riemann: p.contact_riemann as u32,
            visc_reconstruct: p.visc_reconstruct as u32,
            gradient_correction: p.gradient_correction as u32,
            density_diffusion: match p.density_diffusion {
                DensityDiffusion::Off => 0,
                DensityDiffusion::MolteniColagrossi { .. } => 1,
                DensityDiffusion::Fourtakas { .. } => 2,
            },
            density_diffusion_delta: p.density_diffusion.coefficients().0,
            wall_check: p.wall_surface.is_some() as u32,
            wall_riemann: p.wall_riemann as u32,
            wall_surface: p.wall_surface.unwrap_or(WallSurface {
                axis: 0,
                side: 1.0,
                position: 0.0,
                lo: [0.0; 3],
                hi: [0.0; 3],
                depth: 0.0,
            }),
            burn_width: p.burn_width,
            lo: p.lo,
            hi: p.hi,
        }
    }

    fn to_params(self) -> Result<SphParams> {
        let kernel = crate::kernel::KernelKind::from_u32(self.kernel).ok_or(code_err("kernel", self.kernel, 1.0))?;
        let geometry = Geometry::from_u32(self.geometry).ok_or(code_err("geometry", self.geometry, 1.0))?;
        let wall_slip = match self.wall_slip {
            0 => crate::sph::WallSlip::FreeSlip,
            1 => crate::sph::WallSlip::NoSlip,
            k => return Err(code_err("wall_slip", k, 1.0)),
        };
        let wall_density = match self.wall_density {
            0 => crate::sph::WallDensity::Tait,
            1 => crate::sph::WallDensity::MaterialInverse,
            k => return Err(code_err("wall_density", k, 1.0)),
        };
        let delta = self.density_diffusion_delta;
        let density_diffusion = match self.density_diffusion {
            0 => DensityDiffusion::Off,
            1 => DensityDiffusion::MolteniColagrossi { delta },
            2 => DensityDiffusion::Fourtakas { delta },
            k => return Err(code_err("density_diffusion", k, 2.0)),
        };
        let gradient_correction = match self.gradient_correction {
            0 => GradientCorrection::Off,
            1 => GradientCorrection::Continuity,
            2 => GradientCorrection::Full,
            3 => GradientCorrection::FullLimited,
            k => return Err(code_err("gradient_correction", k, 3.0)),
        };
        Ok(SphParams {
            kernel,
            geometry,
            alpha: self.alpha,
            beta: self.beta,
            eta: self.eta,
            cfl: self.cfl,
            cfl_force: self.cfl_force,
            h_factor: self.h_factor,
            skin: self.skin,
            gravity: self.gravity,
            wall_accel: self.wall_accel,
            wall_slip,
            wall_density,
            wall_tait: self.wall_tait,
            wall_p_default: self.wall_p_default,
            p_background: self.p_background,
            burn_width: self.burn_width,
            lo: self.lo,
            hi: self.hi,
            // Not exposed through the C ABI (yet): the seed's form.
            contact_riemann: self.contact_riemann != 0,
            visc_reconstruct: self.visc_reconstruct != 0,
            density_diffusion,
            wall_riemann: self.wall_riemann != 0,
            gradient_correction,
            wall_surface: if self.wall_check != 0 {
                Some(self.wall_surface)
            } else {
                None
            },
        })
    }
}

fn config(ptr: *const SphConfig) -> Result<SphParams> {
    // SAFETY: caller contract (readable SphConfig or NULL).
    unsafe { in_ref(ptr, "params") }?.to_params()
}

fn material(m: &SphMaterial) -> Result<Material> {
    Ok(match m.kind {
        0 => Material::Jwl(Jwl::new(m.jwl)?),
        1 => Material::MieGruneisen(MieGruneisen::new(m.mie_gruneisen)?),
        2 => Material::Tait(Tait::new(m.tait)?),
        3 => Material::IdealGas(IdealGas::new(m.ideal_gas)?),
        k => {
            return Err(Error::OutOfRange {
                what: "material kind",
                value: k as f64,
                min: 0.0,
                max: 3.0,
            })
        }
    })
}

const MAX_MATERIALS: usize = 16;

fn materials(ptr: *const SphMaterial, n: usize, out: &mut [Material; MAX_MATERIALS]) -> Result<usize> {
    if n == 0 || n > MAX_MATERIALS {
        return Err(Error::OutOfRange {
            what: "material count",
            value: n as f64,
            min: 1.0,
            max: MAX_MATERIALS as f64,
        });
    }
    // SAFETY: the caller passes `n` materials.
    let ms = unsafe { slice_ref(ptr, n, "materials") }?;
    for (o, m) in out.iter_mut().zip(ms) {
        *o = material(m)?;
    }
    Ok(n)
}

fn doubles_per<T>() -> usize {
    core::mem::size_of::<T>() / 8
}

/// `dim` ∈ {1, 2, 3}, checked before any length is derived from it (a wrong `dim` must be reported
/// as such, not as an overlap of buffers whose lengths it made up).
fn check_dim(dim: u32) -> Result<()> {
    if (1..=3).contains(&dim) {
        Ok(())
    } else {
        Err(dim_err(dim))
    }
}

fn dim_err(dim: u32) -> Error {
    Error::OutOfRange {
        what: "dim",
        value: dim as f64,
        min: 1.0,
        max: 3.0,
    }
}

/// Calls `f::<D>(args)` for the run-time dimension `dim` (1, 2 or 3).
macro_rules! by_dim {
    ($dim:expr, $f:ident ( $($a:expr),* $(,)? )) => {
        match $dim {
            1 => $f::<1>($($a),*),
            2 => $f::<2>($($a),*),
            3 => $f::<3>($($a),*),
            d => Err(dim_err(d)),
        }
    };
}

/// Largest particle count: neighbour indices are `uint32_t` with bit 31 flagging axis ghosts.
const MAX_PARTICLES: usize = (1 << 31) - 1;

fn check_count(n: usize) -> Result<()> {
    if n > MAX_PARTICLES {
        return Err(Error::OutOfRange {
            what: "particle count",
            value: n as f64,
            min: 0.0,
            max: MAX_PARTICLES as f64,
        });
    }
    Ok(())
}

/// Workspace lengths (checked: a size that overflows is an error, never a short length).
fn ws_len<const D: usize>(n: usize, cap: usize, cells: usize) -> Result<SphWorkspaceLen> {
    check_count(n)?;
    let per = doubles_per::<Packed<D>>()
        + doubles_per::<Rate<D>>()
        + doubles_per::<WallAux<D>>()
        + 2 * D
        + 5
        + D * D
        + doubles_per::<Correction<D>>();
    let d = add(mul(n, per, "workspace doubles")?, cells, "workspace doubles")?;
    let i = add(
        add(cells, 1, "workspace indices")?,
        add(
            mul(n, cap, "n * cap")?,
            mul(n, 2, "workspace indices")?,
            "workspace indices",
        )?,
        "workspace indices",
    )?;
    byte_len::<f64>(d, "workspace doubles")?;
    byte_len::<u32>(i, "workspace indices")?;
    Ok(SphWorkspaceLen { doubles: d, indices: i })
}

/// Splits `count` elements of type `T` (made of f64 only) off the front of `buf`.
fn carve<'a, T: Copy>(buf: &mut &'a mut [f64], count: usize) -> &'a mut [T] {
    const { assert!(core::mem::size_of::<T>() % 8 == 0 && core::mem::align_of::<T>() <= 8) };
    let k = count * doubles_per::<T>();
    let b = core::mem::take(buf);
    let (head, tail) = b.split_at_mut(k);
    *buf = tail;
    // SAFETY: T is a #[repr(C)] aggregate of f64 only (size a multiple of 8, alignment ≤ 8), so any
    // bit pattern of `k` doubles is a valid `[T; count]`; the region is exclusively borrowed.
    unsafe { core::slice::from_raw_parts_mut(head.as_mut_ptr() as *mut T, count) }
}

fn carve_u32<'a>(buf: &mut &'a mut [u32], count: usize) -> &'a mut [u32] {
    let b = core::mem::take(buf);
    let (head, tail) = b.split_at_mut(count);
    *buf = tail;
    head
}

/// Every smoothing length finite and > 0, every position finite (before any grid is set up).
fn check_geometry<const D: usize>(x: &[[f64; D]], h: &[f64]) -> Result<()> {
    for (i, (xi, &hi)) in x.iter().zip(h).enumerate() {
        if !(hi.is_finite() && hi > 0.0) {
            return Err(Error::NonPositive {
                what: "smoothing length",
                value: hi,
            });
        }
        if !xi.iter().all(|c| c.is_finite()) {
            return Err(Error::ParticleLost { particle: i });
        }
    }
    Ok(())
}

/// Lighting times may be +∞ (never lit) but not NaN or −∞.
fn check_t_light(t_light: &[f64]) -> Result<()> {
    match t_light.iter().position(|t| t.is_nan() || *t == f64::NEG_INFINITY) {
        Some(_) => Err(Error::NonFinite { what: "t_light" }),
        None => Ok(()),
    }
}

/// The byte ranges of the particle arrays: (read-only fields, state fields).
fn particle_bufs(p: &SphParticles, dim: usize) -> ([Buf; 5], [Buf; 7]) {
    let (n, nd) = (p.n, p.n.saturating_mul(dim));
    (
        [
            Buf::of("m", p.m, n),
            Buf::of("mat", p.mat, n),
            Buf::of("kind", p.kind, n),
            Buf::of("t_light", p.t_light, n),
            Buf::of("normal", p.normal, nd),
        ],
        [
            Buf::of("x", p.x, nd),
            Buf::of("v", p.v, nd),
            Buf::of("rho", p.rho, n),
            Buf::of("e", p.e, n),
            Buf::of("h", p.h, n),
            Buf::of("p", p.p, n),
            Buf::of("c", p.c, n),
        ],
    )
}

/// The seven state arrays (x, v, ρ, e, h, p, c) of a [`SphParticles`] through `$view`
/// (`slice_mut` or `slice_ref`), for dimension `$d`.
macro_rules! state_views {
    ($view:ident, $p:expr, $d:ident) => {{
        let (p, n) = ($p, $p.n);
        (
            $view(p.x as *mut [f64; $d], n, "x")?,
            $view(p.v as *mut [f64; $d], n, "v")?,
            $view(p.rho, n, "rho")?,
            $view(p.e, n, "e")?,
            $view(p.h, n, "h")?,
            $view(p.p, n, "p")?,
            $view(p.c, n, "c")?,
        )
    }};
}

/// The constant arrays (m, mat, kind, t_light, normal; the last two may be NULL).
///
/// # Safety
/// Every non-NULL pointer of `p` must point to arrays of the documented lengths.
unsafe fn constants<'a, const D: usize>(p: &SphParticles) -> Result<Constants<'a, D>> {
    let n = p.n;
    // SAFETY: caller contract.
    unsafe {
        Ok((
            slice_ref(p.m, n, "m")?,
            slice_ref(p.mat, n, "mat")?,
            slice_ref(p.kind, n, "kind")?,
            opt_ref(p.t_light, n, "t_light")?,
            opt_ref(p.normal as *const [f64; D], n, "normal")?,
        ))
    }
}

/// Borrowed views of the C particle arrays as a core [`Particles`].
///
/// # Safety
/// Every non-NULL pointer of `p` must point to arrays of the documented lengths.
unsafe fn particles<'a, const D: usize>(p: &SphParticles) -> Result<Particles<'a, D>> {
    // SAFETY (all below): lengths from the caller's contract.
    let (x, v, rho, e, h, pp, c) = unsafe { state_views!(slice_mut, p, D) };
    let (m, mat, kind, t_light, normal) = unsafe { constants::<D>(p)? };
    #[rustfmt::skip]
    let parts = Particles { x, v, rho, e, h, p: pp, c, m, mat, kind, t_light, normal };
    Ok(parts)
}

/// Read-only views of the C particle arrays (no `&mut` is formed, so several host threads may pass
/// the same arrays at once).
///
/// # Safety
/// Every non-NULL pointer of `p` must point to arrays of the documented lengths.
unsafe fn particles_ref<'a, const D: usize>(p: &SphParticles) -> Result<ParticlesRef<'a, D>> {
    // SAFETY (all below): lengths from the caller's contract.
    let (x, v, rho, e, h, pp, c) = unsafe { state_views!(slice_ref, p, D) };
    let (m, mat, kind, t_light, normal) = unsafe { constants::<D>(p)? };
    #[rustfmt::skip]
    let parts = ParticlesRef { x, v, rho, e, h, p: pp, c, m, mat, kind, t_light, normal };
    Ok(parts)
}

/// A NULL array is empty, any other has `n` elements.
///
/// # Safety
/// As [`slice_ref`].
unsafe fn opt_ref<'a, T>(ptr: *const T, n: usize, what: &'static str) -> Result<&'a [T]> {
    if ptr.is_null() {
        Ok(&[])
    } else {
        // SAFETY: caller contract.
        unsafe { slice_ref(ptr, n, what) }
    }
}

/// Default solver parameters for a geometry (0 Cartesian, 1 axisymmetric) and domain box
/// `lo`, `hi` (3 doubles each; only the first `dim` are used) [m]. The box is not validated here
/// (it may be adjusted before use); every function that takes the parameters validates it.
///
/// # Safety
/// `lo` and `hi` point to 3 doubles; `out` is writable.
#[no_mangle]
pub unsafe extern "C" fn undex_sph_params_default(
    geometry: u32,
    lo: *const f64,
    hi: *const f64,
    out: *mut SphConfig,
) -> Status {
    guard(|| {
        let g = Geometry::from_u32(geometry).ok_or(Error::OutOfRange {
            what: "geometry",
            value: geometry as f64,
            min: 0.0,
            max: 1.0,
        })?;
        // SAFETY: caller contract.
        let (lo, hi, out) = unsafe { (slice_ref(lo, 3, "lo")?, slice_ref(hi, 3, "hi")?, out_mut(out, "out")?) };
        *out = SphConfig::from_params(&SphParams::new(g, [lo[0], lo[1], lo[2]], [hi[0], hi[1], hi[2]]));
        Ok(())
    })
}

/// Number of grid cells the solver needs for smoothing lengths `h` [m] (n of them, each finite and
/// positive) and the domain box of `params` (validated); pass at least this as `cells` to the
/// workspace query.
///
/// # Safety
/// `params` readable, `h` has `n` doubles, `cells` writable.
#[no_mangle]
pub unsafe extern "C" fn undex_sph_cells_needed(
    params: *const SphConfig,
    dim: u32,
    n: usize,
    h: *const f64,
    cells: *mut usize,
) -> Status {
    fn go<const D: usize>(params: &SphParams, h: &[f64]) -> Result<usize> {
        params.validate::<D>()?;
        Ok(grid_for::<D>(params, h, usize::MAX)?.len())
    }
    guard(|| {
        let params = &config(params)?;
        check_count(n)?;
        // SAFETY: caller contract.
        let (h, cells) = unsafe { (slice_ref(h, n, "h")?, out_mut(cells, "cells")?) };
        if let Some(&bad) = h.iter().find(|&&x| !(x.is_finite() && x > 0.0)) {
            return Err(Error::NonPositive {
                what: "smoothing length",
                value: bad,
            });
        }
        let k = by_dim!(dim, go(params, h))?;
        if k == 0 {
            return Err(Error::CellOverflow { needed: 0, capacity: 0 });
        }
        *cells = k;
        Ok(())
    })
}

/// Workspace lengths for `n` particles, neighbour capacity `cap` and `cells` grid cells (a grid
/// needing more cells is coarsened to fit, never truncated). A size whose product overflows is
/// `UNDEX_STATUS_OUT_OF_RANGE`, never a short length. The doubles include the step's working copy
/// of the state (x, v, ρ, e, h, p, c), into which a step computes before it commits.
///
/// # Safety
/// `out` writable.
#[no_mangle]
pub unsafe extern "C" fn undex_sph_workspace_len(
    dim: u32,
    n: usize,
    cap: usize,
    cells: usize,
    out: *mut SphWorkspaceLen,
) -> Status {
    guard(|| {
        let len = by_dim!(dim, ws_len(n, cap, cells))?;
        // SAFETY: caller contract.
        *unsafe { out_mut(out, "out")? } = len;
        Ok(())
    })
}

/// The counting pass of [`undex_sph_neighbours`]: bins the particles (into the caller's workspace)
/// and counts every particle's neighbours without writing an output, so that an overflow is
/// reported before `nbr` or `count` is touched (all or nothing, at the price of a second search).
/// The error names the lowest overflowing particle and the largest count of all.
fn lists_fit<const D: usize>(
    grid: &Grid<D>,
    x: &[[f64; D]],
    h: &[f64],
    kind: &[u32],
    params: &SphParams,
    cap: usize,
    c: &mut Cells<'_>,
) -> Result<()> {
    if kind.len() != x.len() {
        return Err(Error::LengthMismatch {
            what: "kind",
            expected: x.len(),
            got: kind.len(),
        });
    }
    bin(grid, x, h, c)?;
    let cref = CellsRef {
        grid,
        start: c.start,
        hmax: c.hmax,
        sorted: c.sorted,
        h_all: h_max(h),
    };
    let (mut first, mut needed) = (None, 0usize);
    for i in 0..x.len() {
        let k = visit_neighbours(i, x, h, kind, &cref, params.skin, params.geometry.axi(), |_| {});
        if k > cap {
            first.get_or_insert(i);
            needed = needed.max(k);
        }
    }
    match first {
        None => Ok(()),
        Some(particle) => Err(Error::NeighbourOverflow {
            particle,
            needed,
            capacity: cap,
        }),
    }
}

/// Builds the neighbour lists of `n` particles (positions `x`, n × dim, finite; smoothing lengths
/// `h`, finite and > 0; kinds `kind`) into `nbr` (n × cap entries, axis ghosts flagged with bit
/// 31) and `count` (n). `iwork` needs `cells + 1 + n` entries and `dwork` `cells` doubles. Overflow
/// of a list is `UNDEX_STATUS_NEIGHBOUR_OVERFLOW` (`undex_last_error` gives the lowest overflowing
/// particle and the largest count of any particle, the capacity a retry needs; `nbr` and `count` are then untouched: a
/// counting pass runs first, so the search is done twice), a cell buffer too short `UNDEX_STATUS_CELL_OVERFLOW`; outputs that overlap
/// each other or the inputs are `UNDEX_STATUS_OVERLAP`.
///
/// # Safety
/// All pointers point to arrays of the stated lengths.
#[no_mangle]
pub unsafe extern "C" fn undex_sph_neighbours(
    params: *const SphConfig,
    dim: u32,
    n: usize,
    x: *const f64,
    h: *const f64,
    kind: *const u32,
    cap: usize,
    nbr: *mut u32,
    count: *mut u32,
    cells: usize,
    iwork: *mut u32,
    liwork: usize,
    dwork: *mut f64,
    ldwork: usize,
) -> Status {
    #[allow(clippy::too_many_arguments)]
    unsafe fn go<const D: usize>(
        params: &SphParams,
        n: usize,
        x: *const f64,
        h: &[f64],
        kind: &[u32],
        lists: &mut NeighbourLists<'_>,
        cells: usize,
        iw: &mut [u32],
        dw: &mut [f64],
    ) -> Result<()> {
        params.validate::<D>()?;
        // SAFETY: caller contract.
        let x = unsafe { slice_ref(x as *const [f64; D], n, "x")? };
        check_geometry(x, h)?;
        let grid = grid_for::<D>(params, h, cells)?;
        let (start, sorted) = iw.split_at_mut(cells + 1);
        let mut c = Cells {
            start,
            hmax: &mut dw[..cells],
            sorted,
        };
        lists_fit(&grid, x, h, kind, params, lists.cap, &mut c)?;
        build(
            &Serial,
            &grid,
            x,
            h,
            kind,
            params.skin,
            params.geometry.axi(),
            &mut c,
            lists,
        )?;
        Ok(())
    }
    guard(|| {
        let params = &config(params)?;
        check_dim(dim)?;
        check_count(n)?;
        let nd = mul(n, dim as usize, "n * dim")?;
        let ncap = mul(n, cap, "n * cap")?;
        let need_i = add(add(cells, 1, "cells + 1 + n")?, n, "cells + 1 + n")?;
        if liwork < need_i {
            return Err(Error::WorkspaceTooSmall {
                needed: need_i,
                got: liwork,
            });
        }
        if ldwork < cells {
            return Err(Error::WorkspaceTooSmall {
                needed: cells,
                got: ldwork,
            });
        }
        disjoint(
            &[&[Buf::of("x", x, nd), Buf::of("h", h, n), Buf::of("kind", kind, n)]],
            &[&[
                Buf::of("nbr", nbr, ncap),
                Buf::of("count", count, n),
                Buf::of("iwork", iwork, liwork),
                Buf::of("dwork", dwork, ldwork),
            ]],
        )?;
        // SAFETY: caller contract for every view below.
        let (h, kind) = unsafe { (slice_ref(h, n, "h")?, slice_ref(kind, n, "kind")?) };
        let (nbr, count, iw, dw) = unsafe {
            (
                slice_mut(nbr, ncap, "nbr")?,
                slice_mut(count, n, "count")?,
                slice_mut(iwork, liwork, "iwork")?,
                slice_mut(dwork, ldwork, "dwork")?,
            )
        };
        let mut lists = NeighbourLists { idx: nbr, count, cap };
        unsafe { by_dim!(dim, go(params, n, x, h, kind, &mut lists, cells, iw, dw)) }
    })
}

/// What [`undex_sph_step`] reports.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SphStepInfo {
    /// Time step taken [s].
    pub dt: f64,
    /// Largest smoothing length [m].
    pub h_max: f64,
    /// Largest neighbour count.
    pub neighbours_max: usize,
}

fn workspace<'a, const D: usize>(
    n: usize,
    cap: usize,
    cells: usize,
    mut dw: &'a mut [f64],
    mut iw: &'a mut [u32],
) -> Result<Workspace<'a, D>> {
    let need = ws_len::<D>(n, cap, cells)?;
    if dw.len() < need.doubles {
        return Err(Error::WorkspaceTooSmall {
            needed: need.doubles,
            got: dw.len(),
        });
    }
    if iw.len() < need.indices {
        return Err(Error::WorkspaceTooSmall {
            needed: need.indices,
            got: iw.len(),
        });
    }
    Ok(Workspace {
        packed: carve::<Packed<D>>(&mut dw, n),
        rate: carve::<Rate<D>>(&mut dw, n),
        aux: carve::<WallAux<D>>(&mut dw, n),
        x0: carve::<[f64; D]>(&mut dw, n),
        v0: carve::<[f64; D]>(&mut dw, n),
        rho0: carve::<f64>(&mut dw, n),
        e0: carve::<f64>(&mut dw, n),
        h0: carve::<f64>(&mut dw, n),
        p0: carve::<f64>(&mut dw, n),
        c0: carve::<f64>(&mut dw, n),
        cell_hmax: carve::<f64>(&mut dw, cells),
        grad: carve::<[[f64; D]; D]>(&mut dw, n),
        corr: carve::<Correction<D>>(&mut dw, n),
        cell_start: carve_u32(&mut iw, cells + 1),
        sorted: carve_u32(&mut iw, n),
        nbr: carve_u32(&mut iw, n * cap),
        nbr_count: carve_u32(&mut iw, n),
        cap,
    })
}

/// What every SPH entry point with materials and particles checks first: the materials, the
/// parameters, the particle struct, the time, and the workspace lengths.
struct Setup {
    params: SphParams,
    mats: [Material; MAX_MATERIALS],
    n_mats: usize,
    parts: SphParticles,
}

impl Setup {
    /// # Safety
    /// `params`, `mats` (`n_mats` of them) and `parts` readable (or NULL, refused).
    unsafe fn new(
        params: *const SphConfig,
        mats: *const SphMaterial,
        n_mats: usize,
        parts: *const SphParticles,
        t: f64,
    ) -> Result<Setup> {
        let mut mb = [Material::IdealGas(IdealGas::new(IdealGasParams { gamma: 1.4 })?); MAX_MATERIALS];
        let k = materials(mats, n_mats, &mut mb)?;
        let params = config(params)?;
        // SAFETY: caller contract.
        let p = *unsafe { in_ref(parts, "parts")? };
        check_count(p.n)?;
        crate::error::finite(t, "time")?;
        Ok(Setup {
            params,
            mats: mb,
            n_mats: k,
            parts: p,
        })
    }

    fn materials(&self) -> &[Material] {
        &self.mats[..self.n_mats]
    }

    /// The byte ranges of the call's read-only arguments (the particle struct, the parameters, the
    /// materials, the particles' constant arrays) and of the particle state arrays.
    fn bufs(
        &self,
        dim: u32,
        ptrs: (*const SphParticles, *const SphConfig, *const SphMaterial),
    ) -> ([Buf; 8], [Buf; 7]) {
        let (consts, state) = particle_bufs(&self.parts, dim as usize);
        let mut ins = [Buf::of("parts", ptrs.0, 1); 8];
        ins[1] = Buf::of("params", ptrs.1, 1);
        ins[2] = Buf::of("materials", ptrs.2, self.n_mats);
        ins[3..].copy_from_slice(&consts);
        (ins, state)
    }
}

/// Advances the particles by one step from time `t` [s] (finite; at most `dt_max` [s], > 0);
/// `dwork`/`iwork` have the lengths [`undex_sph_workspace_len`] reports for (dim, n, cap, cells).
///
/// The step is atomic: it computes the new state in the workspace, checks it (finite, density > 0,
/// inside the box, p and c of the new state finite) and only then writes x, v, rho, e, h, p, c and
/// `info`; on any error every particle array and `info` are exactly as they were (the workspaces
/// are scratch). The p and c written are those of the returned state. Arrays that are written must
/// not overlap any other array of the call (`UNDEX_STATUS_OVERLAP`).
///
/// # Safety
/// All pointers point to arrays of the documented lengths.
#[no_mangle]
pub unsafe extern "C" fn undex_sph_step(
    params: *const SphConfig,
    mats: *const SphMaterial,
    n_mats: usize,
    dim: u32,
    parts: *const SphParticles,
    t: f64,
    dt_max: f64,
    cap: usize,
    cells: usize,
    dwork: *mut f64,
    ldwork: usize,
    iwork: *mut u32,
    liwork: usize,
    info: *mut SphStepInfo,
) -> Status {
    #[allow(clippy::too_many_arguments)]
    unsafe fn go<const D: usize>(
        s: &Setup,
        t: f64,
        dt_max: f64,
        cap: usize,
        cells: usize,
        dw: &mut [f64],
        iw: &mut [u32],
    ) -> Result<SphStepInfo> {
        let (params, m) = (&s.params, s.materials());
        params.validate::<D>()?;
        // SAFETY: caller contract.
        let mut parts = unsafe { particles::<D>(&s.parts)? };
        parts.validate(m, params)?;
        check_geometry(parts.x, parts.h)?;
        check_t_light(parts.t_light)?;
        let mut ws = workspace::<D>(parts.len(), cap, cells, dw, iw)?;
        let r = step(&Serial, params, m, &mut parts, &mut ws, t, dt_max, &[], &mut [])?;
        Ok(SphStepInfo {
            dt: r.dt,
            h_max: r.h_max,
            neighbours_max: r.neighbours_max,
        })
    }
    guard(|| {
        check_dim(dim)?;
        // SAFETY: caller contract for every view below.
        let s = unsafe { Setup::new(params, mats, n_mats, parts, t)? };
        if dt_max.is_nan() || dt_max <= 0.0 {
            return Err(Error::NonPositive {
                what: "dt_max",
                value: dt_max,
            });
        }
        let (ins, state) = s.bufs(dim, (parts, params, mats));
        let work = [
            Buf::of("dwork", dwork, ldwork),
            Buf::of("iwork", iwork, liwork),
            Buf::of("info", info, 1),
        ];
        disjoint(&[&ins], &[&state, &work])?;
        let info = unsafe { out_mut(info, "info")? };
        let (dw, iw) = unsafe { (slice_mut(dwork, ldwork, "dwork")?, slice_mut(iwork, liwork, "iwork")?) };
        *info = unsafe { by_dim!(dim, go(&s, t, dt_max, cap, cells, dw, iw))? };
        Ok(())
    })
}

/// The rates of particles `i0 .. i1` at time `t` into caller arrays that start at particle `i0`:
/// `drho`, `de` (i1 − i0 doubles), `dv` ((i1 − i0) × dim). Runs [`evaluate_detached`] and checks
/// every output (a non-finite rate, p or c is `UNDEX_STATUS_PARTICLE_LOST` with the particle in
/// `undex_last_error`). Returns the workspace for the caller to read p, c, ρ from.
#[allow(clippy::too_many_arguments)]
fn rates_into<'w, const D: usize>(
    s: &Setup,
    parts: &ParticlesRef<'_, D>,
    t: f64,
    range: core::ops::Range<usize>,
    cap: usize,
    cells: usize,
    dw: &'w mut [f64],
    iw: &'w mut [u32],
    out: (&mut [f64], &mut [[f64; D]], &mut [f64]),
) -> Result<Workspace<'w, D>> {
    let (params, m) = (&s.params, s.materials());
    params.validate::<D>()?;
    check_geometry(parts.x, parts.h)?;
    check_t_light(parts.t_light)?;
    let n = parts.m.len();
    let mut ws = workspace::<D>(n, cap, cells, dw, iw)?;
    evaluate_detached(&Serial, params, m, parts, &mut ws, t, range.clone())?;
    for i in 0..n {
        if !(ws.p0[i].is_finite() && ws.c0[i].is_finite() && ws.rho0[i].is_finite()) {
            return Err(Error::ParticleLost { particle: i });
        }
    }
    for i in range.clone() {
        let r = &ws.rate[i];
        if !(r.drho.is_finite() && r.de.is_finite() && r.dv.iter().all(|x| x.is_finite())) {
            return Err(Error::ParticleLost { particle: i });
        }
    }
    let (drho, dv, de) = out;
    for (j, i) in range.enumerate() {
        let r = &ws.rate[i];
        drho[j] = r.drho;
        dv[j] = r.dv;
        de[j] = r.de;
    }
    Ok(ws)
}

/// The caller's rate arrays and workspaces of an evaluation.
struct RateCall {
    cap: usize,
    cells: usize,
    dwork: *mut f64,
    ldwork: usize,
    iwork: *mut u32,
    liwork: usize,
    drho: *mut f64,
    dv: *mut f64,
    de: *mut f64,
}

/// [`undex_sph_evaluate`] (`range` None: all particles, p, c and the wall densities written back)
/// and [`undex_sph_evaluate_range`] (`Some((i0, i1))`: the rates of the range only, `parts` read
/// only).
///
/// # Safety
/// As the two entry points.
unsafe fn evaluate_call(
    setup: (*const SphConfig, *const SphMaterial, usize),
    dim: u32,
    parts: *const SphParticles,
    t: f64,
    range: Option<(usize, usize)>,
    c: &RateCall,
) -> Result<()> {
    unsafe fn go<const D: usize>(
        s: &Setup,
        t: f64,
        range: core::ops::Range<usize>,
        full: bool,
        c: &RateCall,
    ) -> Result<()> {
        let (p, k) = (&s.parts, range.len());
        // SAFETY: caller contract; every array was checked disjoint from the others.
        let (dw, iw) = unsafe {
            (
                slice_mut(c.dwork, c.ldwork, "dwork")?,
                slice_mut(c.iwork, c.liwork, "iwork")?,
            )
        };
        let out = unsafe {
            (
                slice_mut(c.drho, k, "drho")?,
                slice_mut(c.dv as *mut [f64; D], k, "dv")?,
                slice_mut(c.de, k, "de")?,
            )
        };
        let ws = {
            let view = unsafe { particles_ref::<D>(p)? };
            rates_into(s, &view, t, range, c.cap, c.cells, dw, iw, out)?
        };
        if full {
            // Commit the EoS and wall outputs (checked finite by `rates_into`); the shared views of
            // these arrays have ended.
            let n = p.n;
            let kind = unsafe { slice_ref(p.kind, n, "kind")? };
            let (rho, pp, cc) = unsafe {
                (
                    slice_mut(p.rho, n, "rho")?,
                    slice_mut(p.p, n, "p")?,
                    slice_mut(p.c, n, "c")?,
                )
            };
            pp.copy_from_slice(ws.p0);
            cc.copy_from_slice(ws.c0);
            for i in 0..n {
                if kind[i] == crate::sph::WALL {
                    rho[i] = ws.rho0[i];
                }
            }
        }
        Ok(())
    }
    check_dim(dim)?;
    // SAFETY: caller contract.
    let s = unsafe { Setup::new(setup.0, setup.1, setup.2, parts, t)? };
    let n = s.parts.n;
    let (i0, i1) = range.unwrap_or((0, n));
    if i0 > i1 || i1 > n {
        return Err(Error::OutOfRange {
            what: "particle range i1",
            value: i1 as f64,
            min: i0 as f64,
            max: n as f64,
        });
    }
    let k = i1 - i0;
    let kd = mul(k, dim as usize, "(i1 - i0) * dim")?;
    let (ins, state) = s.bufs(dim, (parts, setup.0, setup.1));
    let outs = [
        Buf::of("drho", c.drho, k),
        Buf::of("dv", c.dv, kd),
        Buf::of("de", c.de, k),
        Buf::of("dwork", c.dwork, c.ldwork),
        Buf::of("iwork", c.iwork, c.liwork),
    ];
    let full = range.is_none();
    if full {
        // rho, p and c are written too.
        let (read, written) = ([state[0], state[1], state[3], state[4]], [state[2], state[5], state[6]]);
        disjoint(&[&ins, &read], &[&written, &outs])?;
    } else {
        disjoint(&[&ins, &state], &[&outs])?;
    }
    unsafe { by_dim!(dim, go(&s, t, i0..i1, full, c)) }
}

/// Evaluates at time `t` [s]: neighbour lists, EoS (writes `p`, `c`), wall dummies (writes their
/// `p`, `rho`: seed eqs. 8–9) and the rates, written to `drho` (n), `dv` (n × dim; for walls the
/// load per unit dummy mass) and `de` (n). Every output is checked finite before any is written
/// (a non-finite rate, p or c is `UNDEX_STATUS_PARTICLE_LOST`); on error nothing is written.
/// Outputs must not overlap each other or the inputs (`UNDEX_STATUS_OVERLAP`).
///
/// # Safety
/// All pointers point to arrays of the documented lengths.
#[no_mangle]
pub unsafe extern "C" fn undex_sph_evaluate(
    params: *const SphConfig,
    mats: *const SphMaterial,
    n_mats: usize,
    dim: u32,
    parts: *const SphParticles,
    t: f64,
    cap: usize,
    cells: usize,
    dwork: *mut f64,
    ldwork: usize,
    iwork: *mut u32,
    liwork: usize,
    drho: *mut f64,
    dv: *mut f64,
    de: *mut f64,
) -> Status {
    #[rustfmt::skip]
    let c = RateCall { cap, cells, dwork, ldwork, iwork, liwork, drho, dv, de };
    // SAFETY: caller contract.
    guard(|| unsafe { evaluate_call((params, mats, n_mats), dim, parts, t, None, &c) })
}

/// The rates of the particles `i0 .. i1` only (0 ≤ i0 ≤ i1 ≤ n), for hosts that split the rate
/// evaluation over their threads or ranks: `drho`, `de` point to i1 − i0 doubles and `dv` to
/// (i1 − i0) × dim, receiving the rates of particles i0, i0 + 1, … (pass `drho + i0`,
/// `dv + i0 * dim`, `de + i0` to fill shared full-length arrays). Each rate is bit-identical to the
/// one [`undex_sph_evaluate`] writes for the same particle.
///
/// Nothing of `parts` is written (p, c and the wall densities stay as they are; call
/// [`undex_sph_evaluate`] for those), so any number of threads may pass the same `parts` at once,
/// each with its **own** `dwork`/`iwork` (as [`undex_sph_workspace_len`] reports for all n
/// particles) and its own disjoint output ranges. Every call still builds the neighbour lists and
/// runs the EoS and wall passes for all n particles (the rates of its range read every
/// neighbour's state); only the pair-rate pass, the bulk of the work, is split.
///
/// # Safety
/// All pointers point to arrays of the documented lengths.
#[no_mangle]
pub unsafe extern "C" fn undex_sph_evaluate_range(
    params: *const SphConfig,
    mats: *const SphMaterial,
    n_mats: usize,
    dim: u32,
    parts: *const SphParticles,
    t: f64,
    i0: usize,
    i1: usize,
    cap: usize,
    cells: usize,
    dwork: *mut f64,
    ldwork: usize,
    iwork: *mut u32,
    liwork: usize,
    drho: *mut f64,
    dv: *mut f64,
    de: *mut f64,
) -> Status {
    #[rustfmt::skip]
    let c = RateCall { cap, cells, dwork, ldwork, iwork, liwork, drho, dv, de };
    // SAFETY: caller contract.
    guard(|| unsafe { evaluate_call((params, mats, n_mats), dim, parts, t, Some((i0, i1)), &c) })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exported_struct_sizes_match_the_c_static_asserts() {
        // ffi-tests/test_sph.c asserts the same numbers on the C side.
        assert_eq!(core::mem::size_of::<SphConfig>(), 328);
        assert_eq!(core::mem::size_of::<SphMaterial>(), 184);
        assert_eq!(core::mem::size_of::<SphParticles>(), 13 * core::mem::size_of::<usize>());
        assert_eq!(
            core::mem::size_of::<SphWorkspaceLen>(),
            2 * core::mem::size_of::<usize>()
        );
        assert_eq!(core::mem::size_of::<SphStepInfo>(), 24);
    }
}
