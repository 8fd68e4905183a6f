//! Parallel SPH (rayon) and [`SphSystem`], a `Vec`-owning convenience wrapper around the `no_std`
//! core of [`crate::sph`] for examples and the pipeline.
//!
//! [`Rayon`] implements [`Exec`] with one task per particle: every particle's sums are formed by one
//! closure call in the fixed order of its neighbour list, so results are bit-identical to the serial
//! executor whatever the number of threads (tested).
//!
//! Typical use (the jet stage builds its set from a BEM state the same way):
//!
//! ```no_run
//! use undex::driver::sph_par::SphSystem;
//! use undex::eos::{Material, MieGruneisen};
//! use undex::sph::{Geometry, SphParams};
//! let params = SphParams::new(Geometry::Axisymmetric, [0.0, -1.0, 0.0], [1.0, 1.0, 0.0]);
//! let mut sys = SphSystem::<2>::new(params, vec![Material::MieGruneisen(MieGruneisen::water())]);
//! let dx = 0.01;
//! for i in 0..50 {
//!     for j in 0..100 {
//!         let x = [(i as f64 + 0.5) * dx, -0.5 + (j as f64 + 0.5) * dx];
//!         sys.add_fluid(x, [0.0, 0.0], 1000.0, 0.0, sys.lattice_mass(&x, 1000.0, dx), 1.3 * dx, 0);
//!     }
//! }
//! sys.gauges.push([0.0, 0.0]);
//! sys.run_until(1e-4, f64::INFINITY).unwrap();
//! ```

#![allow(clippy::needless_range_loop)]

use rayon::prelude::*;
use std::vec;
use std::vec::Vec;

use crate::eos::{Eos, Material};
use crate::error::{Error, Result};
use crate::sph::burn::lighting_times;
use crate::sph::exec::Avx2;
use crate::sph::integrate::{evaluate, rebuild, step_reusing, StepInfo, Workspace};
use crate::sph::neighbours::{reach_factor, Neighbours, Verlet, VerletState, GHOST};
use crate::sph::rates::{symmetric_plan, Packed, Rate, SymmetricPlan};
use crate::sph::viscosity::VelocityGradient;
use crate::sph::walls::{WallAux, WallPlane};
use crate::sph::{totals, Exec, Particles, Serial, SphParams, Totals, FLUID, WALL};

/// The rayon executor: one task per particle (or chunk), lowest-index error reporting. On x86-64
/// CPUs with AVX2 it reports so ([`Exec::avx2`]), and the pair passes run their AVX2 copy.
#[derive(Debug, Clone, Copy, Default)]
pub struct Rayon;

impl Exec for Rayon {
    fn run<T, F>(&self, out: &mut [T], chunk: usize, f: F) -> Result<()>
    where
        T: Send,
        F: Fn(usize, &mut [T]) -> Result<()> + Sync,
    {
        let c = chunk.max(1);
        let r = out
            .par_chunks_mut(c)
            .with_min_len(64 / c + 1)
            .enumerate()
            .try_for_each(|(i, o)| f(i, o));
        if r.is_err() {
            // Deterministic report: the error of the lowest index.
            return Serial.run(out, chunk, f);
        }
        Ok(())
    }

    fn run2<A, B, F>(&self, a: &mut [A], ca: usize, b: &mut [B], f: F) -> Result<()>
    where
        A: Send,
        B: Send,
        F: Fn(usize, &mut [A], &mut B) -> Result<()> + Sync,
    {
        let c = ca.max(1);
        let r = a
            .par_chunks_mut(c)
            .zip(b.par_iter_mut())
            .with_min_len(64)
            .enumerate()
            .try_for_each(|(i, (x, y))| f(i, x, y));
        if r.is_err() {
            return Serial.run2(a, ca, b, f);
        }
        Ok(())
    }

    fn avx2(&self) -> Option<Avx2> {
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") {
            // SAFETY: detected just now.
            return Some(unsafe { Avx2::assume() });
        }
        None
    }
}

/// A particle system that owns its arrays and workspace. All fields are public so that a caller can
/// fill or read them directly; keep the per-particle `Vec`s the same length (use the `add_*`
/// methods).
pub struct SphSystem<const D: usize> {
    /// Solver parameters.
    pub params: SphParams,
    /// Materials indexed by `mat`.
    pub materials: Vec<Material>,
    /// Positions [m].
    pub x: Vec<[f64; D]>,
    /// Velocities [m/s].
    pub v: Vec<[f64; D]>,
    /// Densities [kg/m³].
    pub rho: Vec<f64>,
    /// Specific internal energies [J/kg].
    pub e: Vec<f64>,
    /// Smoothing lengths [m].
    pub h: Vec<f64>,
    /// Pressures [Pa] (from the last evaluation).
    pub p: Vec<f64>,
    /// Sound speeds [m/s] (from the last evaluation).
    pub c: Vec<f64>,
    /// Masses [kg] (axisymmetric: ring masses).
    pub m: Vec<f64>,
    /// Material ids.
    pub mat: Vec<u32>,
    /// Kinds ([`FLUID`], [`WALL`]).
    pub kind: Vec<u32>,
    /// Lighting times [s].
    pub t_light: Vec<f64>,
    /// Wall normals [-].
    pub normal: Vec<[f64; D]>,
    /// Current time [s].
    pub t: f64,
    /// Gauge points [m].
    pub gauges: Vec<[f64; D]>,
    /// Gauge history: (time [s], pressure at each gauge [Pa]) per step.
    pub gauge_history: Vec<(f64, Vec<f64>)>,
    /// Neighbour capacity per particle.
    pub cap: usize,
    /// Use the rayon executor (default) or the serial one.
    pub parallel: bool,
    /// Grow `cap` automatically when a rebuild overflows (default true).
    pub auto_grow: bool,
    packed: Vec<Packed<D>>,
    rate: Vec<Rate<D>>,
    aux: Vec<WallAux<D>>,
    x0: Vec<[f64; D]>,
    v0: Vec<[f64; D]>,
    rho0: Vec<f64>,
    e0: Vec<f64>,
    h0: Vec<f64>,
    p0: Vec<f64>,
    c0: Vec<f64>,
    cell_start: Vec<u32>,
    cell_hmax: Vec<f64>,
    sorted: Vec<u32>,
    nbr: Vec<u32>,
    nbr_count: Vec<u32>,
    grad: Vec<VelocityGradient<D>>,
    corr: Vec<crate::sph::Correction<D>>,
    /// Keep the neighbour lists across steps while the Verlet criterion allows
    /// ([`crate::sph::neighbours::lists_hold`], checked every step; default true). Set it false to
    /// build them every step. Changing `kind` of particles in place requires
    /// [`Self::invalidate_lists`].
    pub reuse_lists: bool,
    x_ref: Vec<[f64; D]>,
    h_ref: Vec<f64>,
    verlet: VerletState,
    /// What the last successful [`Self::step`] did (its time step and what set it).
    pub last_step: Option<StepInfo>,
    /// Keep the particles in cell order ([`Self::sort_by_cells`]) during [`Self::step`]: after a
    /// step that built its lists, if more than 1/16 of the list entries are far pairs of the
    /// symmetric pass ([`SymmetricPlan`]), the particles are sorted again (default false: the
    /// indices of the particles never change unless asked; the stages set it).
    pub reorder: bool,
    reorders: u64,
    plan: Option<SymmetricPlan>,
}

impl<const D: usize> SphSystem<D> {
    /// An empty system.
    pub fn new(params: SphParams, materials: Vec<Material>) -> Self {
        SphSystem {
            params,
            materials,
            x: Vec::new(),
            v: Vec::new(),
            rho: Vec::new(),
            e: Vec::new(),
            h: Vec::new(),
            p: Vec::new(),
            c: Vec::new(),
            m: Vec::new(),
            mat: Vec::new(),
            kind: Vec::new(),
            t_light: Vec::new(),
            normal: Vec::new(),
            t: 0.0,
            gauges: Vec::new(),
            gauge_history: Vec::new(),
            cap: if D == 3 { 144 } else { 64 },
            parallel: true,
            auto_grow: true,
            packed: Vec::new(),
            rate: Vec::new(),
            aux: Vec::new(),
            x0: Vec::new(),
            v0: Vec::new(),
            rho0: Vec::new(),
            e0: Vec::new(),
            h0: Vec::new(),
            p0: Vec::new(),
            c0: Vec::new(),
            cell_start: Vec::new(),
            cell_hmax: Vec::new(),
            sorted: Vec::new(),
            nbr: Vec::new(),
            nbr_count: Vec::new(),
            grad: Vec::new(),
            corr: Vec::new(),
            reuse_lists: true,
            x_ref: Vec::new(),
            h_ref: Vec::new(),
            verlet: VerletState::default(),
            last_step: None,
            reorder: false,
            reorders: 0,
            plan: None,
        }
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.m.len()
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.m.is_empty()
    }

    /// Mass [kg] of a lattice particle of spacing `dx` [m] and density `rho` [kg/m³] at `x`
    /// (ρ dx^D, or the ring mass 2π r ρ dx² in the axisymmetric mode).
    pub fn lattice_mass(&self, x: &[f64; D], rho: f64, dx: f64) -> f64 {
        let mut vol = 1.0;
        for _ in 0..D {
            vol *= dx;
        }
        if self.params.geometry.axi() {
            vol *= 2.0 * crate::math::PI * x[0];
        }
        rho * vol
    }

    /// Adds a fluid particle; returns its index.
    #[allow(clippy::too_many_arguments)]
    pub fn add_fluid(&mut self, x: [f64; D], v: [f64; D], rho: f64, e: f64, m: f64, h: f64, mat: u32) -> usize {
        self.push(x, v, rho, e, m, h, mat, FLUID, [0.0; D])
    }

    /// Adds a fluid particle given its pressure `p` [Pa] instead of its energy: e is found from the
    /// material's EoS inverse at density `rho` (for the hand-off from a BEM state, where pressure
    /// and density are known). Returns its index.
    #[allow(clippy::too_many_arguments)]
    pub fn add_fluid_with_pressure(
        &mut self,
        x: [f64; D],
        v: [f64; D],
        rho: f64,
        p: f64,
        m: f64,
        h: f64,
        mat: u32,
    ) -> Result<usize> {
        let material = self.materials.get(mat as usize).ok_or(Error::OutOfRange {
            what: "material id",
            value: mat as f64,
            min: 0.0,
            max: self.materials.len() as f64 - 1.0,
        })?;
        let e = material.energy_from_density_pressure(rho, p)?;
        Ok(self.add_fluid(x, v, rho, e, m, h, mat))
    }

    /// Adds many fluid particles from arrays of equal length (positions, velocities, densities,
    /// specific energies, masses, material ids); smoothing lengths from the density,
    /// h = κ V^{1/D} with κ = `params.h_factor` (or `h_fixed` [m] when κ = 0). Returns the range.
    #[allow(clippy::too_many_arguments)]
    pub fn add_fluid_arrays(
        &mut self,
        x: &[[f64; D]],
        v: &[[f64; D]],
        rho: &[f64],
        e: &[f64],
        m: &[f64],
        mat: &[u32],
        h_fixed: f64,
    ) -> Result<core::ops::Range<usize>> {
        let n = x.len();
        for (what, l) in [
            ("v", v.len()),
            ("rho", rho.len()),
            ("e", e.len()),
            ("m", m.len()),
            ("mat", mat.len()),
        ] {
            if l != n {
                return Err(Error::LengthMismatch {
                    what,
                    expected: n,
                    got: l,
                });
            }
        }
        let start = self.len();
        for i in 0..n {
            let h = self.smoothing_length_for(&x[i], m[i], rho[i], h_fixed);
            self.add_fluid(x[i], v[i], rho[i], e[i], m[i], h, mat[i]);
        }
        Ok(start..self.len())
    }

    /// h = κ V^{1/D} for a particle of mass `m` [kg] and density `rho` [kg/m³] at `x` (meridian
    /// area in the axisymmetric mode), or `h_fixed` [m] when `params.h_factor` is 0.
    pub fn smoothing_length_for(&self, x: &[f64; D], m: f64, rho: f64, h_fixed: f64) -> f64 {
        if self.params.h_factor > 0.0 {
            let ring = crate::sph::geometry::ring(self.params.geometry, x[0], h_fixed.max(0.0));
            crate::sph::geometry::smoothing_length::<D>(self.params.h_factor, m, rho, ring)
        } else {
            h_fixed
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn push(
        &mut self,
        x: [f64; D],
        v: [f64; D],
        rho: f64,
        e: f64,
        m: f64,
        h: f64,
        mat: u32,
        kind: u32,
        n: [f64; D],
    ) -> usize {
        self.x.push(x);
        self.v.push(v);
        self.rho.push(rho);
        self.e.push(e);
        self.h.push(h);
        self.p.push(0.0);
        self.c.push(0.0);
        self.m.push(m);
        self.mat.push(mat);
        self.kind.push(kind);
        self.t_light.push(f64::INFINITY);
        self.normal.push(n);
        self.len() - 1
    }

    /// Adds the dummies of an axis-aligned wall plane (density `rho` [kg/m³], energy `e` [J/kg],
    /// material `mat`, smoothing length `h` [m]); returns the index range.
    pub fn add_wall_plane(
        &mut self,
        plane: &WallPlane<D>,
        rho: f64,
        e: f64,
        h: f64,
        mat: u32,
    ) -> Result<core::ops::Range<usize>> {
        let n = plane.len()?;
        let mut xs = vec![[0.0; D]; n];
        let mut ns = vec![[0.0; D]; n];
        plane.fill(&mut xs, &mut ns)?;
        let start = self.len();
        for (x, nn) in xs.into_iter().zip(ns) {
            if self.params.geometry.axi() && x[0] < 0.0 {
                continue;
            }
            // A dummy's `m` entry is its volume (ring volume in the axisymmetric mode).
            let vol = self.lattice_mass(&x, 1.0, plane.dx);
            let i = self.push(x, [0.0; D], rho, e, vol, h, mat, WALL, nn);
            let mat_ = self.materials[mat as usize];
            self.p[i] = mat_.pressure_from_density_energy(rho, e).unwrap_or(0.0);
        }
        Ok(start..self.len())
    }

    /// Lighting times from initiation points (programmed burn), lit at `t0` [s].
    pub fn ignite(&mut self, points: &[[f64; D]], t0: &[f64]) -> Result<()> {
        lighting_times(&self.x, &self.mat, &self.materials, points, t0, &mut self.t_light)
    }

    /// Makes the next step build its neighbour lists anew.
    pub fn invalidate_lists(&mut self) {
        self.verlet.valid = false;
    }

    fn resize(&mut self) {
        let n = self.len();
        if self.x_ref.len() != n || self.nbr.len() != n * self.cap {
            self.verlet.valid = false;
        }
        self.x_ref.resize(n, [0.0; D]);
        self.h_ref.resize(n, 0.0);
        self.packed.resize(n, Packed::default());
        self.rate.resize(n, Rate::default());
        self.aux.resize(n, WallAux::default());
        self.x0.resize(n, [0.0; D]);
        self.v0.resize(n, [0.0; D]);
        self.rho0.resize(n, 0.0);
        self.e0.resize(n, 0.0);
        self.h0.resize(n, 0.0);
        self.p0.resize(n, 0.0);
        self.c0.resize(n, 0.0);
        self.sorted.resize(n, 0);
        self.nbr_count.resize(n, 0);
        self.grad
            .resize(if self.params.visc_reconstruct { n } else { 0 }, [[0.0; D]; D]);
        let nc = if self.params.gradient_correction.on() { n } else { 0 };
        self.corr.resize(nc, crate::sph::Correction::default());
        self.nbr.resize(n * self.cap, 0);
        let cells = 4 * n + 1024;
        self.cell_hmax.resize(cells, 0.0);
        self.cell_start.resize(cells + 1, 0);
    }

    fn split(&mut self) -> (Particles<'_, D>, Workspace<'_, D>, &SphParams, &[Material]) {
        let (parts, ws, params, mats, _) = self.split_verlet();
        (parts, ws, params, mats)
    }

    #[allow(clippy::type_complexity)]
    fn split_verlet(
        &mut self,
    ) -> (
        Particles<'_, D>,
        Workspace<'_, D>,
        &SphParams,
        &[Material],
        Verlet<'_, D>,
    ) {
        let parts = Particles {
            x: &mut self.x,
            v: &mut self.v,
            rho: &mut self.rho,
            e: &mut self.e,
            h: &mut self.h,
            p: &mut self.p,
            c: &mut self.c,
            m: &self.m,
            mat: &self.mat,
            kind: &self.kind,
            t_light: &self.t_light,
            normal: &self.normal,
        };
        let ws = Workspace {
            packed: &mut self.packed,
            rate: &mut self.rate,
            aux: &mut self.aux,
            x0: &mut self.x0,
            v0: &mut self.v0,
            rho0: &mut self.rho0,
            e0: &mut self.e0,
            h0: &mut self.h0,
            p0: &mut self.p0,
            c0: &mut self.c0,
            cell_start: &mut self.cell_start,
            cell_hmax: &mut self.cell_hmax,
            sorted: &mut self.sorted,
            nbr: &mut self.nbr,
            nbr_count: &mut self.nbr_count,
            grad: &mut self.grad,
            corr: &mut self.corr,
            cap: self.cap,
        };
        let verlet = Verlet {
            x_ref: &mut self.x_ref,
            h_ref: &mut self.h_ref,
            state: &mut self.verlet,
        };
        (parts, ws, &self.params, &self.materials, verlet)
    }

    /// Validates the state (lengths, ids, masses).
    pub fn validate(&mut self) -> Result<()> {
        self.params.validate::<D>()?;
        let (parts, _ws, params, mats) = self.split();
        parts.validate(mats, params)
    }

    /// One step (at most `dt_max` [s]); records the gauges at the step's start time.
    pub fn step(&mut self, dt_max: f64) -> Result<StepInfo> {
        self.resize();
        let t = self.t;
        let ng = self.gauges.len();
        let gauges = core::mem::take(&mut self.gauges);
        let mut out = vec![0.0; ng];
        let parallel = self.parallel;
        // Lists are built only at the start of a step, before the state changes: on overflow grow
        // the capacity and retry.
        let r = loop {
            let r = if parallel {
                self.step_on(&Rayon, t, dt_max, &gauges, &mut out)
            } else {
                self.step_on(&Serial, t, dt_max, &gauges, &mut out)
            };
            match r {
                Err(Error::NeighbourOverflow { needed, .. }) if self.auto_grow => {
                    self.cap = needed + needed / 4 + 8;
                    self.resize();
                }
                _ => break r,
            }
        };
        self.gauges = gauges;
        let info = r?;
        self.last_step = Some(info);
        if ng > 0 {
            self.gauge_history.push((t, out));
        }
        self.t += info.dt;
        if self.verlet.fresh {
            let plan = self.symmetric_plan();
            self.plan = Some(plan);
            if self.reorder && (plan.block.is_none() || plan.far_entries * 16 > plan.entries) {
                self.sort_by_cells()?;
            }
        }
        Ok(info)
    }

    /// The plan of the symmetric pair pass ([`symmetric_plan`]) for the current lists: whether the
    /// rates run it (both viscosity forms, with or without the kernel-gradient correction), with
    /// which block, and how many list entries it adds one-sided.
    pub fn symmetric_plan(&self) -> SymmetricPlan {
        let n = self.len();
        if self.nbr_count.len() != n || self.nbr.len() < n * self.cap {
            return SymmetricPlan::default();
        }
        symmetric_plan(self, n)
    }

    /// The plan of the symmetric pair pass at the last step that built its lists (`None` before),
    /// before any reordering after it.
    pub fn last_built_plan(&self) -> Option<SymmetricPlan> {
        self.plan
    }

    /// How many times the particles were sorted ([`Self::sort_by_cells`]).
    pub fn reorders(&self) -> u64 {
        self.reorders
    }

    /// The permutation that puts the particles in cell order: rows of a quarter of the solver's
    /// cell edge across the longest extent of the particle set, cells of the solver's edge
    /// ((1 + skin) · SUPPORT · mean h) across the others (longest first), so that the partners of
    /// a particle lie within about one such row in index (the row is the smallest cross-section
    /// of the set) and the symmetric pair pass applies with small blocks. Ties keep the current
    /// order. `perm[new] = old`. Non-finite positions are [`Error::ParticleLost`].
    pub fn cell_order(&self) -> Result<Vec<usize>> {
        let n = self.len();
        let mut lo = [f64::INFINITY; D];
        let mut hi = [f64::NEG_INFINITY; D];
        for (i, x) in self.x.iter().enumerate() {
            for k in 0..D {
                if !x[k].is_finite() {
                    return Err(Error::ParticleLost { particle: i });
                }
                lo[k] = lo[k].min(x[k]);
                hi[k] = hi[k].max(x[k]);
            }
        }
        let mean_h = self.h.iter().sum::<f64>() / n.max(1) as f64;
        let cell = 2.0 * reach_factor(self.params.skin) * mean_h;
        if n < 2 || !(cell.is_finite() && cell > 0.0) {
            return Ok((0..n).collect());
        }
        // Dimensions by decreasing extent; the first is cut in rows of a quarter cell.
        let mut dims: [usize; D] = core::array::from_fn(|k| k);
        dims.sort_by(|&a, &b| (hi[b] - lo[b]).total_cmp(&(hi[a] - lo[a])));
        let key = |i: usize| -> [u64; D] {
            core::array::from_fn(|q| {
                let k = dims[q];
                let edge = if q == 0 { 0.25 * cell } else { cell };
                // Saturating float → integer conversion: finite, non-negative by construction.
                ((self.x[i][k] - lo[k]) / edge) as u64
            })
        };
        let mut keyed: Vec<([u64; D], usize)> = (0..n).map(|i| (key(i), i)).collect();
        keyed.sort_unstable();
        Ok(keyed.into_iter().map(|(_, i)| i).collect())
    }

    /// Sorts every per-particle array into cell order ([`Self::cell_order`]), so that neighbours
    /// are close in index: the symmetric pair pass of the reconstructed viscosity then takes
    /// nearly all pairs once ([`symmetric_plan`]), and the pair passes read nearby memory. The
    /// state, the rates, velocity gradients and corrections of the last evaluation, the neighbour
    /// lists and their Verlet reference are permuted alike (the lists stay valid: the same pairs
    /// under the new indices), so nothing is rebuilt and the physics is unchanged; indices that
    /// a caller keeps are not (gauges are positions, not indices). Returns `perm` with
    /// `perm[new] = old`.
    pub fn sort_by_cells(&mut self) -> Result<Vec<usize>> {
        let perm = self.cell_order()?;
        self.apply_order(&perm);
        Ok(perm)
    }

    /// Applies `perm` (`perm[new] = old`, a permutation of `0..n`) to every per-particle array.
    fn apply_order(&mut self, perm: &[usize]) {
        fn permute<T: Copy>(v: &mut Vec<T>, perm: &[usize]) {
            if v.len() == perm.len() {
                *v = perm.iter().map(|&o| v[o]).collect();
            }
        }
        let n = self.len();
        permute(&mut self.x, perm);
        permute(&mut self.v, perm);
        permute(&mut self.rho, perm);
        permute(&mut self.e, perm);
        permute(&mut self.h, perm);
        permute(&mut self.p, perm);
        permute(&mut self.c, perm);
        permute(&mut self.m, perm);
        permute(&mut self.mat, perm);
        permute(&mut self.kind, perm);
        permute(&mut self.t_light, perm);
        permute(&mut self.normal, perm);
        permute(&mut self.rate, perm);
        permute(&mut self.grad, perm);
        permute(&mut self.corr, perm);
        permute(&mut self.aux, perm);
        permute(&mut self.x_ref, perm);
        permute(&mut self.h_ref, perm);
        let mut inv = vec![0u32; n];
        for (new, &old) in perm.iter().enumerate() {
            inv[old] = new as u32;
        }
        let map = |e: u32| inv[(e & !GHOST) as usize] | (e & GHOST);
        if self.verlet.valid && self.nbr_count.len() == n && self.nbr.len() == n * self.cap {
            let cap = self.cap;
            let mut nbr = vec![0u32; n * cap];
            for (new, &old) in perm.iter().enumerate() {
                let c = self.nbr_count[old] as usize;
                for (d, &e) in nbr[new * cap..new * cap + c]
                    .iter_mut()
                    .zip(&self.nbr[old * cap..old * cap + c])
                {
                    *d = map(e);
                }
            }
            self.nbr = nbr;
            permute(&mut self.nbr_count, perm);
        } else {
            // No valid lists to carry over: none at all until the next build.
            self.verlet.valid = false;
            self.nbr_count.iter_mut().for_each(|c| *c = 0);
        }
        for s in self.sorted.iter_mut() {
            *s = inv.get(*s as usize).copied().unwrap_or(0);
        }
        self.reorders += 1;
    }

    /// One step on executor `exec`, with the lists kept from earlier steps where
    /// [`Self::reuse_lists`] and the Verlet criterion allow.
    fn step_on<E: Exec>(
        &mut self,
        exec: &E,
        t: f64,
        dt_max: f64,
        gauges: &[[f64; D]],
        out: &mut [f64],
    ) -> Result<StepInfo> {
        let reuse = self.reuse_lists;
        let (mut parts, mut ws, params, mats, verlet) = self.split_verlet();
        if !reuse {
            verlet.state.valid = false;
        }
        step_reusing(
            exec,
            params,
            mats,
            &mut parts,
            &mut ws,
            Some(verlet),
            t,
            dt_max,
            gauges,
            out,
        )
    }

    /// Steps until `t_end` [s] (the last step is shortened to land on it); returns the number of
    /// steps.
    pub fn run_until(&mut self, t_end: f64, dt_max: f64) -> Result<usize> {
        self.validate()?;
        let mut k = 0;
        while self.t < t_end * (1.0 - 1e-12) {
            let cap = (t_end - self.t).min(dt_max);
            self.step(cap)?;
            k += 1;
        }
        Ok(k)
    }

    /// Rebuilds the neighbour lists for the current positions (for timing and diagnostics);
    /// returns the largest h.
    /// On overflow of a list the capacity grows and the build is retried, as in [`Self::step`]
    /// (with [`Self::auto_grow`]).
    pub fn rebuild(&mut self) -> Result<f64> {
        loop {
            match self.rebuild_once() {
                Err(Error::NeighbourOverflow { needed, .. }) if self.auto_grow => {
                    self.cap = needed + needed / 4 + 8;
                }
                r => return r,
            }
        }
    }

    fn rebuild_once(&mut self) -> Result<f64> {
        self.resize();
        let parallel = self.parallel;
        let (parts, mut ws, params, _, mut verlet) = self.split_verlet();
        verlet.state.valid = false;
        let (_, h) = if parallel {
            rebuild(&Rayon, params, &parts, &mut ws)?
        } else {
            rebuild(&Serial, params, &parts, &mut ws)?
        };
        verlet.record(parts.x, parts.h, params.skin, params.geometry.axi());
        Ok(h)
    }

    /// Number of neighbour-list builds so far (in steps and [`Self::rebuild`] calls).
    pub fn rebuild_count(&self) -> u64 {
        self.verlet.builds
    }

    /// Evaluates EoS, walls and rates at the current state with the current lists.
    pub fn evaluate(&mut self) -> Result<()> {
        let t = self.t;
        let parallel = self.parallel;
        let (mut parts, mut ws, params, mats) = self.split();
        if parallel {
            evaluate(&Rayon, params, mats, &mut parts, &mut ws, t)
        } else {
            evaluate(&Serial, params, mats, &mut parts, &mut ws, t)
        }
    }

    /// [`Self::evaluate`] with the rates of the particles in `range` only
    /// ([`crate::sph::integrate::evaluate_range`]; the EoS and wall passes still cover every
    /// particle): each rate is bit-identical to the one a full evaluation computes.
    pub fn evaluate_range(&mut self, range: core::ops::Range<usize>) -> Result<()> {
        let t = self.t;
        let parallel = self.parallel;
        let (mut parts, mut ws, params, mats) = self.split();
        if parallel {
            crate::sph::integrate::evaluate_range(&Rayon, params, mats, &mut parts, &mut ws, t, range)
        } else {
            crate::sph::integrate::evaluate_range(&Serial, params, mats, &mut parts, &mut ws, t, range)
        }
    }

    /// The rates of the last evaluation (walls: load per unit dummy mass).
    pub fn rates(&self) -> &[Rate<D>] {
        &self.rate
    }

    /// The velocity gradients of the last evaluation (∂v_a/∂x_b; empty without
    /// [`SphParams::visc_reconstruct`]).
    pub fn velocity_gradients(&self) -> &[VelocityGradient<D>] {
        &self.grad
    }

    /// The kernel-gradient corrections of the last evaluation (empty without
    /// [`SphParams::gradient_correction`]).
    pub fn corrections(&self) -> &[crate::sph::Correction<D>] {
        &self.corr
    }

    /// Neighbour counts of the last rebuild.
    pub fn neighbour_counts(&self) -> &[u32] {
        &self.nbr_count
    }

    /// Neighbour entries of particle `i` from the last rebuild.
    pub fn neighbours_of(&self, i: usize) -> &[u32] {
        &self.nbr[i * self.cap..i * self.cap + self.nbr_count[i] as usize]
    }

    /// Total load of the fluid on the wall dummies [N] (axisymmetric: axial component meaningful),
    /// from the last evaluation (the step's midpoint).
    pub fn wall_force(&self) -> [f64; D] {
        let mut f = [0.0; D];
        for i in 0..self.len() {
            if self.kind[i] == WALL {
                // Dummy mass = ρ_w × volume (the `m` entry).
                for a in 0..D {
                    f[a] += self.rho[i] * self.m[i] * self.rate[i].dv[a];
                }
            }
        }
        f
    }

    /// Mass, momentum and energy of the fluid.
    pub fn totals(&self) -> Totals<D> {
        totals(
            &self.x,
            &self.v,
            &self.e,
            &self.m,
            &self.kind,
            &SphParams::vec_pub::<D>(&self.params.gravity),
        )
    }

    /// Peak gauge pressures [Pa] over the recorded history, and the time [s] of each peak.
    pub fn gauge_peaks(&self) -> Vec<(f64, f64)> {
        let mut out = vec![(f64::NEG_INFINITY, 0.0); self.gauges.len()];
        for (t, ps) in &self.gauge_history {
            for (o, &p) in out.iter_mut().zip(ps) {
                if p > o.0 {
                    *o = (p, *t);
                }
            }
        }
        out
    }

    /// Bytes of memory per particle held by this system (state + workspace + lists + cells).
    pub fn bytes_per_particle(&self) -> f64 {
        let n = self.len().max(1) as f64;
        let f = core::mem::size_of::<f64>() as f64;
        // State: x, v, normal (3 D doubles); rho, e, h, p, c, m, t_light (7 doubles); mat, kind (2 u32).
        let state = (3 * D + 7) as f64 * f + 8.0;
        // Workspace: packed, rate, wall aux; x0, v0, rho0, e0; the positions and smoothing lengths
        // of the last list build; sorted index and neighbour count; velocity gradients with the
        // reconstructed viscosity, kernel-gradient corrections with the correction.
        let ws = (core::mem::size_of::<Packed<D>>()
            + core::mem::size_of::<Rate<D>>()
            + core::mem::size_of::<WallAux<D>>()) as f64
            + (3 * D + 3) as f64 * f
            + 8.0
            + (self.grad.len() * core::mem::size_of::<VelocityGradient<D>>()) as f64 / n
            + (self.corr.len() * core::mem::size_of::<crate::sph::Correction<D>>()) as f64 / n;
        let lists = (self.cap * 4) as f64;
        let cells = (self.cell_start.len() * 4 + self.cell_hmax.len() * 8) as f64 / n;
        state + ws + lists + cells
    }
}

/// The system's neighbour lists of the last build, as the core's pair passes read them.
impl<const D: usize> Neighbours for SphSystem<D> {
    fn of(&self, i: usize) -> &[u32] {
        self.neighbours_of(i)
    }
    fn n(&self) -> usize {
        self.len()
    }
}

/// Error helper for examples: `Err` unless `ok`.
pub fn ensure(ok: bool, what: &'static str) -> Result<()> {
    if ok {
        Ok(())
    } else {
        Err(Error::InvalidState { what })
    }
}
