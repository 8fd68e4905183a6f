//! Time integration: the midpoint predictor–corrector (second order; Monaghan 1989, JCP 82:1, in
//! its midpoint form):
//!
//! 1. rebuild the neighbour lists (with a skin so they hold over the step), evaluate the EoS, the
//!    wall dummies and the rates at t_n, read the gauges at t_n, and choose
//!    dt = min_i C h_i/(c_i + |v_i| + 1.2(α c_i + β μ_max,i)) (Monaghan 1992 with the viscous term;
//!    docs/physics.md §5) and C_f √(h_i/|a_i|) (force limit), capped by `dt_max`;
//! 2. predictor: y_{n+½} = y_n + ½ dt ẏ_n for y = x, v, ρ, e;
//! 3. re-evaluate at t_n + ½dt; corrector: y_{n+1} = y_n + dt ẏ_{n+½} (x with v_{n+½}).
//!
//! The step is atomic: it computes y_{n+½} and y_{n+1} in the workspace's working copy of the
//! state (the caller's arrays keep y_n throughout), validates the new state (finite, positive
//! density, inside the box, EoS defined: its p and c are evaluated at y_{n+1}), and only then
//! commits x, v, ρ, e, h, p, c to the caller's arrays. A step that fails leaves them untouched.
//!
//! Wall dummies move with their prescribed velocity and acceleration. With `h_factor` κ > 0 the
//! smoothing lengths follow the density, h = κ V^{1/D} ([`super::geometry::smoothing_length`]).
//! In the axisymmetric mode a particle that crosses the axis is reflected (r → −r, v_r → −v_r).
//! A non-finite or non-positive state, or a particle leaving the domain box, is
//! [`Error::ParticleLost`]; EoS errors propagate.

use super::correction::Correction;
use super::exec::Exec;
use super::gauges::gauge_pressure;
use super::geometry::{ring, smoothing_length};
use super::neighbours::{
    bin, build, grid_for, h_max, lists_hold, Cells, CellsRef, Grid, ListsRef, NeighbourLists, Neighbours, Verlet,
};
use super::rates::{
    correction_with, finish_rate, gradient_and_correction_with, hoop_corrected, pack_one, pair_sums_symmetric_with,
    particle_rate_with, symmetric_block, velocity_gradient_with, Packed, Rate,
};
use super::viscosity::VelocityGradient;
use super::walls::{apply, wall_one, WallAux};
use super::{Particles, SphParams, WALL};
use crate::eos::Material;
use crate::error::{Error, Result};
use crate::kernel::{CubicSpline, Kernel, KernelKind, WendlandC2};

/// Caller-owned scratch memory of the solver, for `n` particles, neighbour capacity `cap` and a cell
/// grid of at most `cells` cells. Lengths: `packed`, `rate`, `aux`, `x0`, `v0`, `rho0`, `e0`, `h0`,
/// `p0`, `c0`, `sorted`, `nbr_count`: n; `nbr`: n·cap; `cell_start`: cells + 1; `cell_hmax`: cells;
/// `grad`: n with [`SphParams::visc_reconstruct`], otherwise any length (unused); `corr`: n with
/// [`SphParams::gradient_correction`], otherwise any length (unused).
///
/// `x0` … `c0` are the working copy of the state during a [`step`] (y_{n+½}, then y_{n+1}); the
/// caller's arrays are written from them only when the step succeeds.
pub struct Workspace<'a, const D: usize> {
    /// Packed pair data.
    pub packed: &'a mut [Packed<D>],
    /// Rates.
    pub rate: &'a mut [Rate<D>],
    /// Wall dummy states.
    pub aux: &'a mut [WallAux<D>],
    /// Working positions of a step [m].
    pub x0: &'a mut [[f64; D]],
    /// Working velocities of a step [m/s].
    pub v0: &'a mut [[f64; D]],
    /// Working densities of a step [kg/m³].
    pub rho0: &'a mut [f64],
    /// Working specific energies of a step [J/kg].
    pub e0: &'a mut [f64],
    /// Working smoothing lengths of a step [m].
    pub h0: &'a mut [f64],
    /// Working pressures of a step [Pa].
    pub p0: &'a mut [f64],
    /// Working sound speeds of a step [m/s].
    pub c0: &'a mut [f64],
    /// Cell starts (cells + 1).
    pub cell_start: &'a mut [u32],
    /// Cell largest h (cells).
    pub cell_hmax: &'a mut [f64],
    /// Cell-sorted particle indices (n).
    pub sorted: &'a mut [u32],
    /// Flat neighbour lists (n · cap).
    pub nbr: &'a mut [u32],
    /// Neighbour counts (n).
    pub nbr_count: &'a mut [u32],
    /// Velocity gradients for the reconstructed viscosity (n, or empty without it).
    pub grad: &'a mut [VelocityGradient<D>],
    /// Kernel-gradient corrections ([`super::correction`]; n, or empty without them).
    pub corr: &'a mut [Correction<D>],
    /// Neighbour capacity per particle.
    pub cap: usize,
}

/// What a step did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInfo {
    /// Time step taken [s].
    pub dt: f64,
    /// Largest smoothing length at t_n [m].
    pub h_max: f64,
    /// Largest neighbour count at t_n.
    pub neighbours_max: usize,
    /// Mean neighbour count at t_n (self excluded).
    pub neighbours_mean: f64,
    /// The criterion that set `dt`, and the particle whose criterion it was ([`time_step`]).
    pub limit: DtChoice,
}

impl<const D: usize> Workspace<'_, D> {
    fn check(&self, n: usize) -> Result<()> {
        let lens: [(&'static str, usize); 12] = [
            ("packed", self.packed.len()),
            ("rate", self.rate.len()),
            ("aux", self.aux.len()),
            ("x0", self.x0.len()),
            ("v0", self.v0.len()),
            ("rho0", self.rho0.len()),
            ("e0", self.e0.len()),
            ("h0", self.h0.len()),
            ("p0", self.p0.len()),
            ("c0", self.c0.len()),
            ("sorted", self.sorted.len()),
            ("nbr_count", self.nbr_count.len()),
        ];
        for (what, got) in lens {
            if got != n {
                return Err(Error::LengthMismatch { what, expected: n, got });
            }
        }
        let ncap = n.checked_mul(self.cap).ok_or(Error::InvalidParameter {
            what: "n * cap overflows usize",
        })?;
        if self.nbr.len() < ncap {
            return Err(Error::WorkspaceTooSmall {
                needed: ncap,
                got: self.nbr.len(),
            });
        }
        if self.cell_start.len() != self.cell_hmax.len() + 1 {
            return Err(Error::LengthMismatch {
                what: "cell_start (cells + 1)",
                expected: self.cell_hmax.len() + 1,
                got: self.cell_start.len(),
            });
        }
        Ok(())
    }
}

/// Rebuilds grid, cell list and neighbour lists for the current positions; returns the grid and
/// the largest h.
pub fn rebuild<E: Exec, const D: usize>(
    exec: &E,
    params: &SphParams,
    parts: &Particles<'_, D>,
    ws: &mut Workspace<'_, D>,
) -> Result<(Grid<D>, f64)> {
    let grid = grid_for::<D>(params, parts.h, ws.cell_hmax.len())?;
    let mut cells = Cells {
        start: ws.cell_start,
        hmax: ws.cell_hmax,
        sorted: ws.sorted,
    };
    let mut lists = NeighbourLists {
        idx: ws.nbr,
        count: ws.nbr_count,
        cap: ws.cap,
    };
    let hm = build(
        exec,
        &grid,
        parts.x,
        parts.h,
        parts.kind,
        params.skin,
        params.geometry.axi(),
        &mut cells,
        &mut lists,
    )?;
    Ok((grid, hm))
}

/// EoS pass, wall pass and rates at time `t` with the current lists (kernel chosen at run time).
pub fn evaluate<E: Exec, const D: usize>(
    exec: &E,
    params: &SphParams,
    materials: &[Material],
    parts: &mut Particles<'_, D>,
    ws: &mut Workspace<'_, D>,
    t: f64,
) -> Result<()> {
    let n = parts.len();
    evaluate_range(exec, params, materials, parts, ws, t, 0..n)
}

/// [`evaluate`] with the rates computed only for the particles in `range` (into `ws.rate[range]`;
/// with the reconstructed viscosity's symmetric pass, entries of the blocks next to `range` are
/// overwritten with partial sums, the others are left as they were). The EoS and wall passes still
/// cover every particle, since the rates of `range` read the state of every neighbour; each rate is
/// computed by the same code from the same inputs, in the same order, as in a full evaluation, so
/// it is bit-identical to it. An empty range runs the EoS and wall passes alone.
pub fn evaluate_range<E: Exec, const D: usize>(
    exec: &E,
    params: &SphParams,
    materials: &[Material],
    parts: &mut Particles<'_, D>,
    ws: &mut Workspace<'_, D>,
    t: f64,
    range: core::ops::Range<usize>,
) -> Result<()> {
    match params.kernel {
        KernelKind::CubicSpline => evaluate_with(exec, &CubicSpline, params, materials, parts, ws, t, range),
        KernelKind::WendlandC2 => evaluate_with(exec, &WendlandC2, params, materials, parts, ws, t, range),
    }
}

/// The EoS and wall passes (writes `p`, `c` of every particle and `ρ` of the wall dummies, seed
/// eqs. 8–9, and the packed pair data).
fn state_with<E: Exec, K: Kernel, const D: usize>(
    exec: &E,
    k: &K,
    params: &SphParams,
    materials: &[Material],
    parts: &mut Particles<'_, D>,
    ws: &mut Workspace<'_, D>,
    t: f64,
) -> Result<()> {
    {
        let pr: &Particles<'_, D> = parts;
        exec.run(ws.packed, 1, |i, out| {
            out[0] = pack_one(i, pr, materials, params, t)?;
            Ok(())
        })?;
    }
    {
        // The EoS outputs back into the state, through the executor (in parallel, not a serial loop).
        let packed: &[Packed<D>] = ws.packed;
        exec.run2(parts.p, 1, parts.c, |i, p, c| {
            p[0] = packed[i].p;
            *c = packed[i].c;
            Ok(())
        })?;
    }
    if parts.kind.contains(&WALL) {
        let lists = ListsRef {
            idx: ws.nbr,
            count: ws.nbr_count,
            cap: ws.cap,
        };
        let packed: &[Packed<D>] = ws.packed;
        let (kind, mat, e, normal) = (parts.kind, parts.mat, &*parts.e, parts.normal);
        exec.run(ws.aux, 1, |i, out| {
            if kind[i] == WALL {
                out[0] = wall_one(k, params, materials, packed, &lists, i, mat[i], e[i], normal.get(i))?;
            }
            Ok(())
        })?;
        apply(
            params, parts.kind, ws.aux, parts.m, ws.packed, parts.rho, parts.p, parts.c,
        );
    }
    Ok(())
}

/// [`evaluate_range`] for a given kernel type. Where the executor reports AVX2 ([`Exec::avx2`]),
/// the velocity-gradient and rate passes run their AVX2 copies (same source, bit-identical results).
#[allow(clippy::too_many_arguments)]
pub fn evaluate_with<E: Exec, K: Kernel, const D: usize>(
    exec: &E,
    k: &K,
    params: &SphParams,
    materials: &[Material],
    parts: &mut Particles<'_, D>,
    ws: &mut Workspace<'_, D>,
    t: f64,
    range: core::ops::Range<usize>,
) -> Result<()> {
    let n = parts.len();
    if range.start > range.end || range.end > n || ws.rate.len() < n {
        return Err(Error::OutOfRange {
            what: "particle range end",
            value: range.end as f64,
            min: range.start as f64,
            max: n as f64,
        });
    }
    state_with(exec, k, params, materials, parts, ws, t)?;
    if range.is_empty() {
        return Ok(());
    }
    let lists = ListsRef {
        idx: ws.nbr,
        count: ws.nbr_count,
        cap: ws.cap,
    };
    let packed: &[Packed<D>] = ws.packed;
    let avx2 = exec.avx2();
    let (grad, corr) = moments(exec, k, params, packed, &lists, ws.grad, ws.corr)?;
    // Every pair once where the lists allow it, with or without the kernel-gradient correction:
    // the reconstructed viscosity pair by pair (measured 1.5–2× faster than its one-sided pass in
    // 3-D), the raw one in lane groups (docs/sph_performance.md).
    if let Some(b) = symmetric_block(&lists, n) {
        return symmetric_rates(exec, k, params, packed, grad, corr, &lists, ws.rate, b, range);
    }
    let i0 = range.start;
    exec.run(&mut ws.rate[range], 1, |j, out| {
        out[0] = particle_rate_with(avx2, k, params, packed, grad, corr, &lists, i0 + j);
        Ok(())
    })?;
    Ok(())
}

/// The moment passes before the rates: the velocity gradients ([`velocity_gradient_with`]) into
/// `grad` where [`SphParams::visc_reconstruct`] asks for them, the kernel-gradient corrections
/// ([`super::correction::correction`]) into `corr` where [`SphParams::gradient_correction`] does;
/// both in one neighbour pass when both are asked for ([`gradient_and_correction_with`], the
/// same results bit for bit). Returns the filled slices (empty where not asked for).
#[allow(clippy::type_complexity)]
fn moments<'c, E: Exec, K: Kernel, const D: usize>(
    exec: &E,
    k: &K,
    params: &SphParams,
    packed: &[Packed<D>],
    lists: &ListsRef<'_>,
    grad: &'c mut [VelocityGradient<D>],
    corr: &'c mut [Correction<D>],
) -> Result<(&'c [VelocityGradient<D>], &'c [Correction<D>])> {
    let n = packed.len();
    let (want_g, want_c) = (params.visc_reconstruct, params.gradient_correction.on());
    if want_g && grad.len() != n {
        return Err(Error::LengthMismatch {
            what: "grad (visc_reconstruct)",
            expected: n,
            got: grad.len(),
        });
    }
    if want_c && corr.len() != n {
        return Err(Error::LengthMismatch {
            what: "corr (gradient_correction)",
            expected: n,
            got: corr.len(),
        });
    }
    let avx2 = exec.avx2();
    match (want_g, want_c) {
        (true, true) => exec.run2(grad, 1, corr, |i, g, c| {
            (g[0], *c) = gradient_and_correction_with(avx2, k, packed, lists, i);
            Ok(())
        })?,
        (true, false) => exec.run(grad, 1, |i, g| {
            g[0] = velocity_gradient_with(avx2, k, packed, lists, i);
            Ok(())
        })?,
        (false, true) => exec.run(corr, 1, |i, c| {
            c[0] = correction_with(avx2, k, packed, lists, i);
            Ok(())
        })?,
        (false, false) => {}
    }
    let grad: &[VelocityGradient<D>] = if want_g { grad } else { &[] };
    let corr: &[Correction<D>] = if want_c { corr } else { &[] };
    Ok((grad, corr))
}

/// The rates of `range` by the symmetric pair pass ([`pair_sums_symmetric_with`], block `b`): the
/// tasks of the even blocks whose chunks (2 `b` particles from 0) overlap `range`, then those of the
/// odd blocks (chunks from `b`), then [`finish_rate`] on `range`. Each particle of `range` receives
/// the same pair terms in the same order as in a full evaluation, so its rate is bit-identical to
/// it; entries of `rate` outside `range` inside the chunks run are overwritten with partial sums.
#[allow(clippy::too_many_arguments)]
fn symmetric_rates<E: Exec, K: Kernel, N: Neighbours + ?Sized, const D: usize>(
    exec: &E,
    k: &K,
    params: &SphParams,
    packed: &[Packed<D>],
    grad: &[VelocityGradient<D>],
    corr: &[Correction<D>],
    lists: &N,
    rate: &mut [Rate<D>],
    b: usize,
    range: core::ops::Range<usize>,
) -> Result<()> {
    let n = packed.len();
    let avx2 = exec.avx2();
    // The chunks of 2b particles from `first` that overlap `range` (non-empty, `first` ≤ end).
    let span = |first: usize| {
        let s = if range.start > first { range.start } else { first };
        let lo = first + (s - first) / (2 * b) * (2 * b);
        let hi = first + ((range.end - 1 - first) / (2 * b) + 1) * (2 * b);
        (lo, if hi < n { hi } else { n })
    };
    let (lo, hi) = span(0);
    exec.run(&mut rate[lo..hi], 2 * b, |c, out| {
        out.fill(Rate::default());
        pair_sums_symmetric_with(avx2, k, params, packed, grad, corr, lists, lo + 2 * b * c, b, out);
        Ok(())
    })?;
    if range.end > b {
        let (lo, hi) = span(b);
        exec.run(&mut rate[lo..hi], 2 * b, |c, out| {
            pair_sums_symmetric_with(avx2, k, params, packed, grad, corr, lists, lo + 2 * b * c, b, out);
            Ok(())
        })?;
    }
    let i0 = range.start;
    exec.run(&mut rate[range], 1, |j, out| {
        out[0] = finish_rate(params, &packed[i0 + j], hoop_corrected(params, corr, i0 + j), out[0]);
        Ok(())
    })
}

/// Which criterion set a step's length ([`StepInfo::limit`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DtLimit {
    /// The Courant condition C h/(c + |v| + 1.2(α c + β μ_max)) of a particle.
    Courant,
    /// The force condition C_f √(h/|a|) of a particle.
    Force,
    /// The caller's cap `dt_max` (e.g. the last step shortened to land on the end time).
    Cap,
}

/// The stable time step from the rates at t_n (module docs), the criterion that set it and the
/// particle whose condition it is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DtChoice {
    /// The step [s] (infinite when no fluid particle constrains it).
    pub dt: f64,
    /// The criterion that set it.
    pub limit: DtLimit,
    /// The particle whose criterion it is (its index; `usize::MAX` when none).
    pub particle: usize,
    /// That particle's smoothing length [m], sound speed [m/s], speed |v| [m/s], acceleration |a|
    /// [m/s²] and largest viscous μ [m/s] at t_n (NaN when none).
    pub h: f64,
    /// See `h`.
    pub c: f64,
    /// See `h`.
    pub speed: f64,
    /// See `h`.
    pub accel: f64,
    /// See `h`.
    pub mu_max: f64,
}

/// Stable time step from the rates at t_n (module docs), with the criterion and particle that set it.
pub fn time_step<const D: usize>(params: &SphParams, packed: &[Packed<D>], rate: &[Rate<D>], kind: &[u32]) -> DtChoice {
    let mut best = DtChoice {
        dt: f64::INFINITY,
        limit: DtLimit::Courant,
        particle: usize::MAX,
        h: f64::NAN,
        c: f64::NAN,
        speed: f64::NAN,
        accel: f64::NAN,
        mu_max: f64::NAN,
    };
    let (alpha, beta) = params.viscosity_coefficients();
    for i in 0..packed.len() {
        if kind[i] == WALL {
            continue;
        }
        let p = &packed[i];
        let mut v2 = 0.0;
        let mut a2 = 0.0;
        for a in 0..D {
            v2 += p.v[a] * p.v[a];
            a2 += rate[i].dv[a] * rate[i].dv[a];
        }
        let sig = p.c + crate::math::sqrt(v2) + 1.2 * (alpha * p.c + beta * rate[i].mu_max);
        let courant = if sig > 0.0 {
            params.cfl * p.h / sig
        } else {
            f64::INFINITY
        };
        let force = if a2 > 0.0 {
            params.cfl_force * crate::math::sqrt(p.h / crate::math::sqrt(a2))
        } else {
            f64::INFINITY
        };
        let (d, limit) = if force < courant {
            (force, DtLimit::Force)
        } else {
            (courant, DtLimit::Courant)
        };
        if d < best.dt {
            best = DtChoice {
                dt: d,
                limit,
                particle: i,
                h: p.h,
                c: p.c,
                speed: crate::math::sqrt(v2),
                accel: crate::math::sqrt(a2),
                mu_max: rate[i].mu_max,
            };
        }
    }
    best
}

/// Records Shepard-normalised gauge pressures from the current packed state.
pub fn read_gauges<const D: usize>(
    params: &SphParams,
    parts: &Particles<'_, D>,
    ws: &Workspace<'_, D>,
    grid: &Grid<D>,
    h_all: f64,
    points: &[[f64; D]],
    out: &mut [f64],
) -> Result<()> {
    if out.len() != points.len() {
        return Err(Error::LengthMismatch {
            what: "gauge output",
            expected: points.len(),
            got: out.len(),
        });
    }
    let cref = CellsRef {
        grid,
        start: ws.cell_start,
        hmax: ws.cell_hmax,
        sorted: ws.sorted,
        h_all,
    };
    for (o, x) in out.iter_mut().zip(points) {
        let v = match params.kernel {
            KernelKind::CubicSpline => {
                gauge_pressure(&CubicSpline, params.geometry, ws.packed, parts.kind, &cref, x, false)
            }
            KernelKind::WendlandC2 => {
                gauge_pressure(&WendlandC2, params.geometry, ws.packed, parts.kind, &cref, x, false)
            }
        };
        *o = v.unwrap_or(f64::NAN);
    }
    Ok(())
}

/// Reflects axis crossers (axisymmetric), checks every particle (finite, ρ > 0, inside the box:
/// else [`Error::ParticleLost`] of the lowest such index) and lets h follow the density; through
/// the executor (two sweeps in parallel, not one serial sweep: ≈ 2 % of a raw step on one thread).
fn finish_positions<E: Exec, const D: usize>(exec: &E, params: &SphParams, parts: &mut Particles<'_, D>) -> Result<()> {
    let axi = params.geometry.axi();
    {
        let (rho, e) = (&*parts.rho, &*parts.e);
        exec.run2(parts.x, 1, parts.v, |i, x, v| {
            let x = &mut x[0];
            if axi && x[0] < 0.0 {
                x[0] = -x[0];
                v[0] = -v[0];
            }
            let ok = rho[i].is_finite()
                && rho[i] > 0.0
                && e[i].is_finite()
                && (0..D).all(|k| x[k].is_finite() && v[k].is_finite() && x[k] >= params.lo[k] && x[k] <= params.hi[k]);
            if ok {
                Ok(())
            } else {
                Err(Error::ParticleLost { particle: i })
            }
        })?;
    }
    if params.h_factor > 0.0 {
        let (x, rho, m, kind) = (&*parts.x, &*parts.rho, parts.m, parts.kind);
        exec.run(parts.h, 1, |i, h| {
            if kind[i] != WALL {
                h[0] = h_following(params, &x[i], m[i], rho[i], h[0]);
            }
            Ok(())
        })?;
    }
    Ok(())
}

/// The working copy of the state, taken out of a [`Workspace`] for the duration of a [`step`] (so
/// that the workspace's other buffers stay borrowable) and put back at its end.
struct Working<'w, const D: usize> {
    x: &'w mut [[f64; D]],
    v: &'w mut [[f64; D]],
    rho: &'w mut [f64],
    e: &'w mut [f64],
    h: &'w mut [f64],
    p: &'w mut [f64],
    c: &'w mut [f64],
}

impl<'w, const D: usize> Working<'w, D> {
    fn take(ws: &mut Workspace<'w, D>) -> Self {
        use core::mem::take;
        Working {
            x: take(&mut ws.x0),
            v: take(&mut ws.v0),
            rho: take(&mut ws.rho0),
            e: take(&mut ws.e0),
            h: take(&mut ws.h0),
            p: take(&mut ws.p0),
            c: take(&mut ws.c0),
        }
    }

    fn put_back(self, ws: &mut Workspace<'w, D>) {
        ws.x0 = self.x;
        ws.v0 = self.v;
        ws.rho0 = self.rho;
        ws.e0 = self.e;
        ws.h0 = self.h;
        ws.p0 = self.p;
        ws.c0 = self.c;
    }

    /// Copies the state (x, v, ρ, e, h, p, c) of `parts` in (each array must have the workspace's
    /// length n).
    fn copy_in(&mut self, parts: &ParticlesRef<'_, D>) -> Result<()> {
        copy(self.x, parts.x, "x")?;
        copy(self.v, parts.v, "v")?;
        copy(self.rho, parts.rho, "rho")?;
        copy(self.e, parts.e, "e")?;
        copy(self.h, parts.h, "h")?;
        copy(self.p, parts.p, "p")?;
        copy(self.c, parts.c, "c")
    }

    /// The working state as particles with the constant fields of `like` (m, mat, kind, t_light,
    /// normal).
    fn view<'s>(&'s mut self, like: Constants<'s, D>) -> Particles<'s, D> {
        Particles {
            x: self.x,
            v: self.v,
            rho: self.rho,
            e: self.e,
            h: self.h,
            p: self.p,
            c: self.c,
            m: like.0,
            mat: like.1,
            kind: like.2,
            t_light: like.3,
            normal: like.4,
        }
    }
}

/// `dst` ← `src`, of equal lengths.
fn copy<T: Copy>(dst: &mut [T], src: &[T], what: &'static str) -> Result<()> {
    if dst.len() != src.len() {
        return Err(Error::LengthMismatch {
            what,
            expected: dst.len(),
            got: src.len(),
        });
    }
    dst.copy_from_slice(src);
    Ok(())
}

/// The fields a step does not change: m, mat, kind, t_light, normal.
pub type Constants<'a, const D: usize> = (&'a [f64], &'a [u32], &'a [u32], &'a [f64], &'a [[f64; D]]);

/// Writes the state of `work` (x, v, ρ, e, h, p, c) into `parts`.
fn commit<const D: usize>(work: &Particles<'_, D>, parts: &mut Particles<'_, D>) {
    parts.x.copy_from_slice(work.x);
    parts.v.copy_from_slice(work.v);
    parts.rho.copy_from_slice(work.rho);
    parts.e.copy_from_slice(work.e);
    parts.h.copy_from_slice(work.h);
    parts.p.copy_from_slice(work.p);
    parts.c.copy_from_slice(work.c);
}

/// A read-only view of a particle set: the fields of [`Particles`] as shared slices (for callers
/// whose arrays may be read by several threads at once, see [`evaluate_detached`]).
#[derive(Debug, Clone, Copy)]
pub struct ParticlesRef<'a, const D: usize> {
    /// Positions [m].
    pub x: &'a [[f64; D]],
    /// Velocities [m/s].
    pub v: &'a [[f64; D]],
    /// Densities [kg/m³].
    pub rho: &'a [f64],
    /// Specific internal energies [J/kg].
    pub e: &'a [f64],
    /// Smoothing lengths [m].
    pub h: &'a [f64],
    /// Pressures [Pa] (wall dummies: their last extrapolated pressure).
    pub p: &'a [f64],
    /// Sound speeds [m/s].
    pub c: &'a [f64],
    /// Masses [kg] (wall dummies: volume).
    pub m: &'a [f64],
    /// Material ids.
    pub mat: &'a [u32],
    /// Kinds.
    pub kind: &'a [u32],
    /// Lighting times [s] (may be empty).
    pub t_light: &'a [f64],
    /// Wall normals (may be empty without free-slip walls).
    pub normal: &'a [[f64; D]],
}

impl<'a, const D: usize> ParticlesRef<'a, D> {
    /// The read-only view of `p`.
    pub fn of(p: &'a Particles<'_, D>) -> Self {
        ParticlesRef {
            x: p.x,
            v: p.v,
            rho: p.rho,
            e: p.e,
            h: p.h,
            p: p.p,
            c: p.c,
            m: p.m,
            mat: p.mat,
            kind: p.kind,
            t_light: p.t_light,
            normal: p.normal,
        }
    }
}

/// Validates `parts` (as [`Particles::validate`]) and evaluates, at time `t` [s], the rates of the
/// particles in `range` without writing `parts`: the state is copied into the workspace's working
/// copy, the lists are rebuilt and [`evaluate_range`] runs on the copy. Afterwards `ws.rate[range]`
/// holds the rates, and `ws.p0`, `ws.c0`, `ws.rho0` the pressures, sound speeds and densities
/// (wall dummies: seed eqs. 8–9) that [`evaluate`] would have written into the state. The rates
/// are bit-identical to those of a full [`evaluate`] after [`rebuild`], whatever the range.
pub fn evaluate_detached<E: Exec, const D: usize>(
    exec: &E,
    params: &SphParams,
    materials: &[Material],
    parts: &ParticlesRef<'_, D>,
    ws: &mut Workspace<'_, D>,
    t: f64,
    range: core::ops::Range<usize>,
) -> Result<()> {
    params.validate::<D>()?;
    ws.check(parts.m.len())?;
    crate::error::finite(t, "time")?;
    let mut working = Working::take(ws);
    let r = working.copy_in(parts).and_then(|_| {
        let mut work = working.view((parts.m, parts.mat, parts.kind, parts.t_light, parts.normal));
        work.validate(materials, params)
            .and_then(|_| rebuild(exec, params, &work, ws))
            .and_then(|_| evaluate_range(exec, params, materials, &mut work, ws, t, range))
    });
    working.put_back(ws);
    r
}

/// Advances the particles from `t` [s] by one step of at most `dt_max` [s] (module docs); records
/// the gauge pressures at `t` into `gauge_out` (NaN for a gauge with no particle in reach).
///
/// Compute → validate → commit: the step works on the workspace's copy of the state; the new state
/// is checked (finite, ρ > 0, inside the box, its EoS p and c finite) before x, v, ρ, e, h, p and c
/// and the gauge pressures are written. On error the particle arrays and `gauge_out` are exactly
/// as they were.
///
/// Builds the neighbour lists anew (see [`step_reusing`] for lists kept across steps).
#[allow(clippy::too_many_arguments)]
pub fn step<E: Exec, const D: usize>(
    exec: &E,
    params: &SphParams,
    materials: &[Material],
    parts: &mut Particles<'_, D>,
    ws: &mut Workspace<'_, D>,
    t: f64,
    dt_max: f64,
    gauges: &[[f64; D]],
    gauge_out: &mut [f64],
) -> Result<StepInfo> {
    step_reusing(exec, params, materials, parts, ws, None, t, dt_max, gauges, gauge_out)
}

/// [`step`], keeping the neighbour lists of an earlier step where `verlet` is given and the
/// Verlet criterion ([`lists_hold`]) says they hold at t_n and at the midpoint t_n + ½dt (checked
/// every step, before anything changes; [`lists_for_step`], `lists_for_midpoint`).
#[allow(clippy::too_many_arguments)]
pub fn step_reusing<E: Exec, const D: usize>(
    exec: &E,
    params: &SphParams,
    materials: &[Material],
    parts: &mut Particles<'_, D>,
    ws: &mut Workspace<'_, D>,
    mut verlet: Option<Verlet<'_, D>>,
    t: f64,
    dt_max: f64,
    gauges: &[[f64; D]],
    gauge_out: &mut [f64],
) -> Result<StepInfo> {
    params.validate::<D>()?;
    parts.validate(materials, params)?;
    ws.check(parts.len())?;
    crate::error::finite(t, "time")?;
    if dt_max.is_nan() || dt_max <= 0.0 {
        return Err(Error::NonPositive {
            what: "dt_max",
            value: dt_max,
        });
    }
    let mut working = Working::take(ws);
    let r = working.copy_in(&ParticlesRef::of(parts)).and_then(|_| {
        let mut work = working.view((parts.m, parts.mat, parts.kind, parts.t_light, parts.normal));
        let r = advance(
            exec,
            params,
            materials,
            parts,
            &mut work,
            ws,
            verlet.as_mut(),
            t,
            dt_max,
            gauges,
            gauge_out,
        );
        if r.is_ok() {
            commit(&work, parts);
        }
        r
    });
    working.put_back(ws);
    r
}

/// The compute and validate phases of [`step`]: `y0` is the state at `t`, `work` starts as a copy
/// of it and ends as the state at t + dt.
#[allow(clippy::too_many_arguments)]
fn advance<E: Exec, const D: usize>(
    exec: &E,
    params: &SphParams,
    materials: &[Material],
    y0: &Particles<'_, D>,
    work: &mut Particles<'_, D>,
    ws: &mut Workspace<'_, D>,
    mut verlet: Option<&mut Verlet<'_, D>>,
    t: f64,
    dt_max: f64,
    gauges: &[[f64; D]],
    gauge_out: &mut [f64],
) -> Result<StepInfo> {
    let n = work.len();
    if gauge_out.len() != gauges.len() {
        return Err(Error::LengthMismatch {
            what: "gauge output",
            expected: gauges.len(),
            got: gauge_out.len(),
        });
    }
    let (grid, h_all) = lists_for_step(exec, params, work, ws, verlet.as_deref_mut(), !gauges.is_empty())?;
    evaluate(exec, params, materials, work, ws, t)?;
    let mut choice = time_step(params, ws.packed, ws.rate, work.kind);
    if dt_max < choice.dt {
        choice.dt = dt_max;
        choice.limit = DtLimit::Cap;
    }
    let dt = choice.dt;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(Error::NonFinite { what: "time step" });
    }
    if t + dt <= t {
        return Err(Error::OutOfRange {
            what: "time step below the resolution of t",
            value: dt,
            min: 0.0,
            max: dt_max,
        });
    }
    if let Some(v) = verlet {
        lists_for_midpoint(exec, params, work, ws, v, dt)?;
    }
    let (mut cmax, mut csum) = (0usize, 0usize);
    for &c in ws.nbr_count.iter() {
        cmax = cmax.max(c as usize);
        csum += c as usize;
    }
    let info = StepInfo {
        dt,
        h_max: h_all,
        neighbours_max: cmax,
        neighbours_mean: csum as f64 / n.max(1) as f64,
        limit: choice,
    };
    // Predictor y_{n+½} = y_n + ½dt ẏ_n, then the rates there; corrector y_{n+1} = y_n + dt ẏ_{n+½}.
    let half = 0.5 * dt;
    kick(exec, params, y0, work, ws.rate, half, false)?;
    finish_positions(exec, params, work)?;
    evaluate(exec, params, materials, work, ws, t + half)?;
    kick(exec, params, y0, work, ws.rate, dt, true)?;
    // Validate: the new state (inside the box, behind no rigid wall), and its own p and c.
    finish_positions(exec, params, work)?;
    super::walls::hold_off(params, y0.x, work.x, work.v, work.e, work.h, work.kind);
    super::walls::check_penetration(params, work.x, work.kind)?;
    evaluate_range(exec, params, materials, work, ws, t + dt, 0..0)?;
    for i in 0..n {
        if !(work.p[i].is_finite() && work.c[i].is_finite()) {
            return Err(Error::ParticleLost { particle: i });
        }
    }
    if !gauges.is_empty() {
        // The gauges read the state at t, now that the step is known to succeed: the fluid's pair
        // data at t are packed again from y0 (read only; the same values as in the first stage,
        // and the cells are still those of t; the gauges skip the wall dummies).
        exec.run(ws.packed, 1, |i, out| {
            out[0] = pack_one(i, y0, materials, params, t)?;
            Ok(())
        })?;
        read_gauges(params, y0, ws, &grid, h_all, gauges, gauge_out)?;
    }
    Ok(info)
}

/// `work` ← y0 + `dt` ẏ for x, v, ρ, e of the fluid (walls: x and v with the prescribed wall
/// acceleration). The positions move with the velocity in `work` when `corrector` (v_{n+½}),
/// with y0's otherwise. Through the executor (x, v in one sweep, ρ, e in another).
fn kick<E: Exec, const D: usize>(
    exec: &E,
    params: &SphParams,
    y0: &Particles<'_, D>,
    work: &mut Particles<'_, D>,
    rate: &[Rate<D>],
    dt: f64,
    corrector: bool,
) -> Result<()> {
    let aw = SphParams::vec::<D>(&params.wall_accel);
    let kind = work.kind;
    exec.run2(work.x, 1, work.v, |i, x, v| {
        let wall = kind[i] == WALL;
        for a in 0..D {
            let vx = if corrector { v[a] } else { y0.v[i][a] };
            x[0][a] = y0.x[i][a] + dt * vx;
            v[a] = y0.v[i][a] + dt * if wall { aw[a] } else { rate[i].dv[a] };
        }
        Ok(())
    })?;
    exec.run2(work.rho, 1, work.e, |i, rho, e| {
        if kind[i] != WALL {
            rho[0] = y0.rho[i] + dt * rate[i].drho;
            *e = y0.e[i] + dt * rate[i].de;
        }
        Ok(())
    })
}

/// The smoothing length h = κ V^{1/D} of a fluid particle at `x` [m] with mass `m` [kg] and
/// density `rho` [kg/m³], its ring factor from its previous smoothing length `h_prev` [m]
/// ([`smoothing_length`]; `params.h_factor` = κ > 0).
#[inline]
fn h_following<const D: usize>(params: &SphParams, x: &[f64; D], m: f64, rho: f64, h_prev: f64) -> f64 {
    let f = ring(params.geometry, x[0], h_prev);
    smoothing_length::<D>(params.h_factor, m, rho, f)
}

/// Builds the lists and records the build in `v`.
fn rebuild_recorded<E: Exec, const D: usize>(
    exec: &E,
    params: &SphParams,
    parts: &Particles<'_, D>,
    ws: &mut Workspace<'_, D>,
    v: &mut Verlet<'_, D>,
) -> Result<(Grid<D>, f64)> {
    let n = parts.len();
    if v.x_ref.len() != n || v.h_ref.len() != n {
        return Err(Error::LengthMismatch {
            what: "Verlet reference positions",
            expected: n,
            got: v.x_ref.len().min(v.h_ref.len()),
        });
    }
    v.state.valid = false;
    let r = rebuild(exec, params, parts, ws)?;
    v.record(parts.x, parts.h, params.skin, params.geometry.axi());
    Ok(r)
}

/// The lists for the evaluation at t_n: those of `verlet` where they hold at the current state and,
/// looking ahead by the last step's ½dt, probably at the midpoint too (so that
/// `lists_for_midpoint` rarely rebuilds); else built anew. With reused lists the particles are
/// binned again (O(N), for the gauges) when `rebin`. Returns the grid and the largest h.
pub fn lists_for_step<E: Exec, const D: usize>(
    exec: &E,
    params: &SphParams,
    parts: &Particles<'_, D>,
    ws: &mut Workspace<'_, D>,
    verlet: Option<&mut Verlet<'_, D>>,
    rebin: bool,
) -> Result<(Grid<D>, f64)> {
    let Some(v) = verlet else {
        return rebuild(exec, params, parts, ws);
    };
    let n = parts.len();
    let skin = params.skin;
    let reuse = v.usable(n, skin, params.geometry.axi()) && {
        let half = 0.5 * v.state.dt_prev;
        let (x, vel, h) = (&*parts.x, &*parts.v, &*parts.h);
        lists_hold(skin, v.x_ref, v.h_ref, |i| (x[i], h[i]))
            && lists_hold(skin, v.x_ref, v.h_ref, |i| {
                let mut y = x[i];
                for a in 0..D {
                    y[a] += half * vel[i][a];
                }
                (y, h[i])
            })
    };
    if !reuse {
        return rebuild_recorded(exec, params, parts, ws, v);
    }
    v.state.fresh = false;
    let grid = grid_for::<D>(params, parts.h, ws.cell_hmax.len())?;
    if rebin {
        let mut cells = Cells {
            start: ws.cell_start,
            hmax: ws.cell_hmax,
            sorted: ws.sorted,
        };
        bin(&grid, parts.x, parts.h, &mut cells)?;
    }
    Ok((grid, h_max(parts.h)))
}

/// Rebuilds the lists at t_n (before the predictor changes anything) unless they hold at the
/// midpoint state the predictor will make with step `dt` [s]: positions x + ½dt v (reflected at
/// the axis) and smoothing lengths from ρ + ½dt dρ/dt. The rates at t_n stay: the lists held at t_n.
/// Records `dt` for the next step's look-ahead.
fn lists_for_midpoint<E: Exec, const D: usize>(
    exec: &E,
    params: &SphParams,
    parts: &Particles<'_, D>,
    ws: &mut Workspace<'_, D>,
    v: &mut Verlet<'_, D>,
    dt: f64,
) -> Result<()> {
    v.state.dt_prev = dt;
    let half = 0.5 * dt;
    let axi = params.geometry.axi();
    let (x, vel, h, rho, m, kind, rate) = (
        &*parts.x,
        &*parts.v,
        &*parts.h,
        &*parts.rho,
        parts.m,
        parts.kind,
        &*ws.rate,
    );
    let holds = lists_hold(params.skin, v.x_ref, v.h_ref, |i| {
        let mut y = x[i];
        for a in 0..D {
            y[a] += half * vel[i][a];
        }
        if axi && y[0] < 0.0 {
            y[0] = -y[0];
        }
        let hh = if params.h_factor > 0.0 && kind[i] != WALL {
            h_following(params, &y, m[i], rho[i] + half * rate[i].drho, h[i])
        } else {
            h[i]
        };
        (y, hh)
    });
    // Lists built at t_n in this step are used for the midpoint as they are (the skin is sized
    // for a step, as without reuse).
    if !holds && !v.state.fresh {
        rebuild_recorded(exec, params, parts, ws, v)?;
    }
    Ok(())
}

#[cfg(test)]
mod dt_choice_tests {
    use super::*;
    use crate::sph::{Geometry, FLUID};

    fn particle(h: f64, c: f64, v: f64) -> Packed<2> {
        Packed {
            h,
            c,
            v: [v, 0.0],
            ..Packed::default()
        }
    }

    fn rate(a: f64, mu: f64) -> Rate<2> {
        Rate {
            dv: [0.0, a],
            mu_max: mu,
            ..Rate::default()
        }
    }

    /// The step is the smallest of the written-out criteria (module docs), and the choice names
    /// the criterion and the particle: a slow particle with a large h, a small-h gas-like particle
    /// that sets the Courant limit, a particle whose acceleration sets the force limit; a wall
    /// dummy with the smallest h of all is left out.
    #[test]
    fn the_choice_names_the_criterion_and_particle_that_set_the_step() {
        let mut params = SphParams::new(Geometry::Cartesian, [0.0; 3], [1.0; 3]);
        params.alpha = 0.1;
        params.beta = 1.0;
        params.cfl = 0.3;
        params.cfl_force = 0.25;
        let (al, be) = (0.1, 1.0);
        let packed = [
            particle(5e-3, 1500.0, 90.0),
            particle(0.5e-3, 600.0, 20.0),
            particle(5e-3, 1500.0, 0.0),
            particle(1e-5, 1500.0, 0.0),
        ];
        let courant = |h: f64, c: f64, v: f64, mu: f64| 0.3 * h / (c + v + 1.2 * (al * c + be * mu));
        let force = |h: f64, a: f64| 0.25 * (h / a).sqrt();
        let kind = [FLUID, FLUID, FLUID, WALL];
        // particle 1 (the small h) sets the step by its Courant condition
        let rates = [rate(1e4, 5.0), rate(1e5, 3.0), rate(1e6, 0.0), rate(1e12, 0.0)];
        let d = time_step(&params, &packed, &rates, &kind);
        let want = courant(0.5e-3, 600.0, 20.0, 3.0);
        assert_eq!(d.limit, DtLimit::Courant);
        assert_eq!(d.particle, 1);
        assert!((d.dt - want).abs() <= 1e-12 * want, "{} vs {want}", d.dt);
        assert!((d.c - 600.0).abs() < 1e-12 && (d.h - 0.5e-3).abs() < 1e-18 && (d.accel - 1e5).abs() < 1e-6);
        // a large acceleration of particle 2 makes its force condition the limit
        let rates = [rate(1e4, 5.0), rate(1e5, 3.0), rate(1e12, 0.0), rate(1e12, 0.0)];
        let d = time_step(&params, &packed, &rates, &kind);
        let want = force(5e-3, 1e12);
        assert!(want < courant(0.5e-3, 600.0, 20.0, 3.0));
        assert_eq!((d.limit, d.particle), (DtLimit::Force, 2));
        assert!((d.dt - want).abs() <= 1e-12 * want);
    }
}
