//! Stage 1 of the pipeline: detonation of the column charge and the shock in the water (seed §2.1,
//! §3.2), by the axisymmetric SPH solver, until the SPH → BEM hand-off.
//!
//! Set-up (all from [`CaseConfig`]): a lattice of spacing about `sph1_dx` (snapped so that the charge
//! radius is a whole number of spacings and the lattice charge has the charge's mass) in the
//! meridian plane (r, z),
//! z up with the origin at the charge centre; the charge (JWL products, material [`PRODUCTS`]) is the
//! column r ≤ d/2, |z| ≤ L/2, lit at its centre at t = 0 (programmed burn at the explosive's D, ramp
//! of two spacings); the water (Mie–Grüneisen, material [`WATER`]) fills r < R, −R < z < R with
//! R = `sph1_extent` and starts at the hydrostatic pressure of the charge depth P∞ (energy offset
//! e = P∞/(γ0 ρ0), docs/physics.md §2) — gravity is left out of this sub-millisecond stage. In the
//! near-wall case the water ends at the plate z = −standoff, below which lie four layers of Adami
//! dummy particles (seed §2.1). The outer water surface is free: the run must end before the wave
//! reflected there comes back to the bubble (R/c ≈ 0.17 ms out, as long back, at R = 0.25 m).
//! Monaghan viscosity α = 1, β = 10 (docs/physics.md §5) between particles of one material, on the
//! limited reconstruction of each pair's velocity jump ([`crate::sph::SphParams::visc_reconstruct`];
//! Frontiere, Raskin & Owen 2017; Rosswog 2020), so that it acts in the shock front rather than over
//! the whole compression (with the raw form the shock pressure 30 charge radii out is half of
//! Cole's, `examples/shock_similitude.rs`, and the bubble of the near-wall case reaches R_max =
//! 0.207 m instead of 0.214 m); pairs of
//! products and water interact through the acoustic Riemann problem at their contact instead
//! (Parshikov & Medin 2002, JCP 180:358; [`crate::sph::SphParams::contact_riemann`]), without which
//! the first water row next to the products cavitates and the products' particle volume is a tenth
//! of the bubble they bound.

use std::prelude::rust_2021::*;

use crate::driver::cases::CaseConfig;
use crate::driver::error::{InStage, RunResult};
use crate::driver::output::vtk::to_xyz;
use crate::driver::output::{CaseDir, CsvWriter, FrameSeries, RunLog, StageProgress, VtuWriter};
use crate::driver::sph_par::SphSystem;
use crate::driver::wall_load::{PlateGauges, Transducer};
use crate::eos::{Eos, Jwl, Material, MieGruneisen};
use crate::sph::lattice::{GradedAxis, MeridianLattice, GRADING_RATIO};
use crate::sph::walls::WallPlane;
use crate::sph::{Geometry, GradientCorrection, SphParams, WallDensity, FLUID};

/// Material id of the explosive / detonation products in the stage-1 and stage-3 particle sets.
pub const PRODUCTS: u32 = 0;
/// Material id of the water.
pub const WATER: u32 = 1;

const STAGE: &str = "stage 1 (SPH detonation)";

/// A pressure gauge of a stage and what it recorded.
#[derive(Debug, Clone, PartialEq)]
pub struct Gauge {
    /// Name (CSV column).
    pub name: String,
    /// Position (r, z) [m].
    pub pos: [f64; 2],
    /// Peak pressure [Pa].
    pub peak: f64,
    /// Time of the peak [s].
    pub t_peak: f64,
}

/// What stage 1 hands on.
pub struct DetonationResult {
    /// The particle set at the hand-off time.
    pub sys: SphSystem<2>,
    /// Gauges and their peaks.
    pub gauges: Vec<Gauge>,
    /// The plate stations among the gauges ([`crate::driver::wall_load`]).
    pub plate: PlateGauges,
    /// Mass of the charge at t = 0 [kg] (lattice mass of the products particles).
    pub products_mass: f64,
    /// Steps taken.
    pub steps: usize,
    /// Wall-clock time [s].
    pub wall_time: f64,
}

/// The stage-1 lattice spacings: fine (in and near the charge) and coarse (far out) [m], equal for
/// the uniform lattice, and the graded axis when graded.
struct Spacing {
    fine: f64,
    coarse: f64,
    graded: Option<GradedAxis>,
}

impl Spacing {
    /// Uniform: `sph1_dx` snapped so that the charge radius is a whole number of spacings (the
    /// lattice charge then has exactly the charge's volume and mass; a staircase would add up to
    /// 40 % at 4 particles per radius). Graded: (d/2)/N in the box max(r, |z|) < d, the geometric
    /// grading of [`GRADING_RATIO`], then `sph1_dx`, snapped to the standoff in the near-wall case
    /// so that the plate lies on the coarse lattice ([`MeridianLattice`]).
    fn of(case: &CaseConfig) -> RunResult<Spacing> {
        let res = &case.resolution;
        let half_d = 0.5 * case.charge.diameter();
        match res.sph1_fine_per_radius {
            None => {
                let dx = half_d / (half_d / res.sph1_dx).round().max(1.0);
                Ok(Spacing {
                    fine: dx,
                    coarse: dx,
                    graded: None,
                })
            }
            Some(n) => {
                let fine = half_d / n.max(1) as f64;
                let coarse = match case.wall_standoff {
                    Some(s) => s / (s / res.sph1_dx).round().max(1.0),
                    None => res.sph1_dx,
                }
                .max(fine);
                let axis = GradedAxis::new(fine, 2.0 * half_d, coarse, GRADING_RATIO).in_stage(STAGE)?;
                Ok(Spacing {
                    fine,
                    coarse,
                    graded: Some(axis),
                })
            }
        }
    }
}

/// The stage-1 solver parameters for the lattice `sp` (module docs).
fn stage_params(case: &CaseConfig, sp: &Spacing, z_lo: f64) -> SphParams {
    let big_r = case.resolution.sph1_extent;
    let margin = 0.3 * big_r;
    let mut params = SphParams::new(
        Geometry::Axisymmetric,
        [
            0.0,
            z_lo - 8.0 * sp.coarse - margin * (case.wall_standoff.is_none() as u8 as f64),
            0.0,
        ],
        [big_r + margin, big_r + margin, 0.0],
    );
    params.alpha = 1.0;
    params.beta = 10.0;
    params.h_factor = 1.3;
    params.cfl = 0.3;
    params.burn_width = 2.0 * sp.fine;
    params.wall_density = WallDensity::MaterialInverse;
    params.wall_p_default = case.ambient.p_inf();
    // Products–water contact by the acoustic Riemann problem (Parshikov & Medin 2002): without it the
    // first water row next to the products cavitates and the products do not fill the bubble.
    params.contact_riemann = true;
    // Viscosity on the reconstructed velocity jumps: shock fronts about two particles wide, smooth
    // compression undamped (`tests/sph_reconstruct.rs`, `examples/shock_similitude.rs`).
    params.visc_reconstruct = true;
    // Consistent continuity (kernel-gradient correction, also of the contact pairs): without it the
    // products' particle volumes run away from the bubble they fill (the divergence estimate scales
    // with the neighbours' volumes; `tests/sph_contact_bubble.rs`, docs/sph_contact.md).
    params.gradient_correction = GradientCorrection::Continuity;
    params
}

/// The initial state of a particle at `x`: charge (products at ρ0, e0) or water (ρ_w, e_w).
struct Fill {
    half_d: f64,
    half_l: f64,
    jwl: Jwl,
    rho_w: f64,
    e_w: f64,
}

impl Fill {
    /// Adds the particle of centre `x`, ring volume `vol` [m³] and spacing `dx` [m].
    fn add(&self, sys: &mut SphSystem<2>, x: [f64; 2], vol: f64, dx: f64) {
        let charge = x[0] < self.half_d && x[1].abs() < self.half_l;
        let (rho, e, mat) = if charge {
            (self.jwl.params().rho0, self.jwl.params().e0, PRODUCTS)
        } else {
            (self.rho_w, self.e_w, WATER)
        };
        sys.add_fluid(x, [0.0, 0.0], rho, e, rho * vol, 1.3 * dx, mat);
    }
}

/// Fills the uniform lattice of spacing `dx` (the water a ball of radius R in the free field, the
/// box r < R, z_lo < z < R near the wall); returns its outer radius [m].
fn fill_uniform(sys: &mut SphSystem<2>, f: &Fill, dx: f64, big_r: f64, z_lo: f64, ball: bool) -> f64 {
    let ni = (big_r / dx).round() as i64;
    let nj_lo = (z_lo / dx).round() as i64;
    let nj_hi = (big_r / dx).round() as i64;
    for i in 0..ni {
        for j in nj_lo..nj_hi {
            let x = [(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx];
            if ball && x[0] * x[0] + x[1] * x[1] > big_r * big_r {
                continue;
            }
            let vol = sys.lattice_mass(&x, 1.0, dx);
            f.add(sys, x, vol, dx);
        }
    }
    ni as f64 * dx
}

/// Fills the graded lattice of `axis` over the same region ([`MeridianLattice`], masses from the
/// cells' ring volumes); returns its outer radius [m].
fn fill_graded(
    sys: &mut SphSystem<2>,
    f: &Fill,
    axis: GradedAxis,
    big_r: f64,
    z_lo: f64,
    ball: bool,
) -> RunResult<f64> {
    let dxc = axis.dx_coarse();
    let r_max = (big_r / dxc).round() * dxc;
    let lat = MeridianLattice {
        axis,
        r_max,
        z_min: (z_lo / dxc).round() * dxc,
        z_max: (big_r / dxc).round() * dxc,
        ball: ball.then_some(big_r),
    };
    lat.for_each(&mut |c| f.add(sys, c.centre(), c.ring_volume(), c.spacing()))
        .in_stage(STAGE)?;
    Ok(r_max)
}

/// Builds the stage-1 particle set (no stepping); returns it with the gauge names and the particle
/// spacing in the charge [m].
pub fn build_detonation(case: &CaseConfig) -> RunResult<(SphSystem<2>, Vec<String>, f64, PlateGauges)> {
    let res = &case.resolution;
    let sp = Spacing::of(case)?;
    let big_r = res.sph1_extent;
    let jwl = Jwl::new(case.charge.explosive).in_stage(STAGE)?;
    let water = MieGruneisen::water();
    let p_inf = case.ambient.p_inf();
    let e_w = water
        .energy_from_density_pressure(water.params().rho0, p_inf)
        .in_stage(STAGE)?;
    let rho_w = water.params().rho0;
    let z_lo = case.wall_standoff.map_or(-big_r, |s| -s);
    let params = stage_params(case, &sp, z_lo);
    let mut sys = SphSystem::<2>::new(params, std::vec![Material::Jwl(jwl), Material::MieGruneisen(water)]);
    let fill = Fill {
        half_d: 0.5 * case.charge.diameter(),
        half_l: 0.5 * case.charge.length(),
        jwl,
        rho_w,
        e_w,
    };
    let ball = case.wall_standoff.is_none();
    let r_end = match sp.graded {
        None => fill_uniform(&mut sys, &fill, sp.fine, big_r, z_lo, ball),
        Some(axis) => fill_graded(&mut sys, &fill, axis, big_r, z_lo, ball)?,
    };
    let dx = sp.coarse;
    if case.wall_standoff.is_some() {
        let plane = WallPlane::<2> {
            axis: 1,
            side: 1.0,
            position: z_lo,
            lo: [0.0, 0.0],
            hi: [r_end, 0.0],
            dx,
            layers: 4,
        };
        sys.add_wall_plane(&plane, rho_w, e_w, 1.3 * dx, WATER)
            .in_stage(STAGE)?;
    }
    sys.ignite(&[[0.0, 0.0]], &[0.0]).in_stage(STAGE)?;
    // Gauges: on the equator at 5, 10, 15 and 20 cm (shock vs Cole's law), and the plate stations.
    let mut names = Vec::new();
    for d in [0.05, 0.10, 0.15, 0.20] {
        if d < big_r - 3.0 * dx {
            sys.gauges.push([d, 0.0]);
            names.push(std::format!("p_r{:.0}cm_pa", d * 100.0));
        }
    }
    let plate = PlateGauges::install(&mut sys, &mut names, case, dx, Transducer::default())?;
    Ok((sys, names, sp.fine, plate))
}

/// One VTK frame of an axisymmetric particle set: (r, z) → (x, y), arrays pressure [Pa], density
/// [kg/m³], specific energy [J/kg], velocity [m/s], material id and kind (0 fluid, 1 wall).
pub fn particle_frame(sys: &SphSystem<2>) -> VtuWriter<'static> {
    let mat: Vec<i32> = sys.mat.iter().map(|&m| m as i32).collect();
    let kind: Vec<i32> = sys.kind.iter().map(|&k| k as i32).collect();
    VtuWriter::new(to_xyz(&sys.x))
        .scalar("pressure", sys.p.clone())
        .scalar("density", sys.rho.clone())
        .scalar("energy", sys.e.clone())
        .vector("velocity", to_xyz(&sys.v))
        .int("material", mat)
        .int("kind", kind)
        .time(sys.t)
}

/// Evaluates the EoS, the wall dummies and the rates of the current state (growing the neighbour
/// capacity on overflow, as a step does), so that `p`, `c` and the dummies' `rho` belong to it: a
/// frame written before the first step then carries the initial pressures instead of zeros.
pub(crate) fn evaluate_state(sys: &mut SphSystem<2>) -> crate::Result<()> {
    sys.rebuild()?;
    sys.evaluate()
}

/// Runs a prepared particle set to `t_end` [s], writing `frames` VTK frames into `series`, showing a
/// progress bar and calling `after_step` after every step; returns the number of steps. The state
/// is evaluated first ([`evaluate_state`]), so that frame 0 carries the pressures of the initial
/// state.
pub(crate) fn run_with_frames(
    sys: &mut SphSystem<2>,
    t_end: f64,
    frames: usize,
    series: Option<&mut FrameSeries>,
    stage: &'static str,
    after_step: &mut dyn FnMut(&SphSystem<2>),
) -> RunResult<usize> {
    sys.validate().in_stage(stage)?;
    // Cell order (kept during the run): neighbours close in index, so that the symmetric pair
    // pass takes nearly every pair once (`SphSystem::sort_by_cells`).
    sys.reorder = true;
    sys.sort_by_cells().in_stage(stage)?;
    evaluate_state(sys).in_stage(stage)?;
    let mut bar = StageProgress::new(stage, t_end - sys.t);
    let t_start = sys.t;
    let frame_dt = (t_end - sys.t) / frames.max(1) as f64;
    let mut next_frame = sys.t;
    let mut series = series;
    let mut steps = 0;
    let builds0 = sys.rebuild_count();
    while sys.t < t_end * (1.0 - 1e-12) {
        if sys.t >= next_frame {
            if let Some(s) = series.as_deref_mut() {
                s.write_vtu(sys.t, particle_frame(sys))?;
            }
            next_frame += frame_dt;
        }
        let info = match sys.step(t_end - sys.t) {
            Ok(info) => info,
            Err(e) => {
                if let crate::Error::ParticleLost { particle } = e {
                    if particle < sys.len() {
                        bar.update(
                            sys.t - t_start,
                            std::format_args!(
                                "particle {particle} lost at t = {:.4e} s: x = {:?} m, v = {:?} m/s, rho = {:.4e}, p = {:.4e}, \
                                 material {}, kind {}, h = {:.3e}",
                                sys.t, sys.x[particle], sys.v[particle], sys.rho[particle], sys.p[particle],
                                sys.mat[particle], sys.kind[particle], sys.h[particle]
                            ),
                        );
                        std::eprintln!(
                            "{stage}: particle {particle} lost at t = {:.6e} s: x = {:?} m, v = {:?} m/s, rho = {:.4e} kg/m³, \
                             p = {:.4e} Pa, e = {:.4e} J/kg, material {}, kind {}, h = {:.3e} m",
                            sys.t, sys.x[particle], sys.v[particle], sys.rho[particle], sys.p[particle], sys.e[particle],
                            sys.mat[particle], sys.kind[particle], sys.h[particle]
                        );
                    }
                }
                return Err(e).in_stage(stage);
            }
        };
        steps += 1;
        after_step(sys);
        bar.update(
            sys.t - t_start,
            std::format_args!("dt {:.2e} s, h_max {:.2} mm", info.dt, info.h_max * 1e3),
        );
    }
    if let Some(s) = series {
        s.write_vtu(sys.t, particle_frame(sys))?;
    }
    // The block the rate evaluations use (`rates::symmetric_block`, what `evaluate` runs: the
    // one-sided pass where there is none) and the far entries of the exact plan.
    let plan = sys.symmetric_plan();
    let block = crate::sph::rates::symmetric_block(&*sys, sys.len());
    bar.finish(std::format_args!(
        "{steps} steps, {} neighbour-list builds, {} reorders; {}, {:.2} % far entries",
        sys.rebuild_count() - builds0,
        sys.reorders(),
        block.map_or("one-sided pair pass (no symmetric block)".to_string(), |b| format!(
            "symmetric pair pass: block {b}"
        )),
        100.0 * plan.far_entries as f64 / plan.entries.max(1) as f64
    ));
    Ok(steps)
}

/// The gauges of a stage with their names, peaks and peak times.
pub(crate) fn gauge_peaks(sys: &SphSystem<2>, names: &[String]) -> Vec<Gauge> {
    names
        .iter()
        .zip(&sys.gauges)
        .zip(&sys.gauge_peaks())
        .map(|((n, &pos), &(peak, t_peak))| Gauge {
            name: n.clone(),
            pos,
            peak,
            t_peak,
        })
        .collect()
}

/// Logs each gauge's peak.
pub(crate) fn log_gauges(log: &RunLog, stage: &str, gauges: &[Gauge]) -> RunResult<()> {
    for g in gauges {
        log.log(
            stage,
            std::format_args!(
                "gauge {} at (r, z) = ({:.3}, {:.3}) m: peak {:.2} MPa at {:.4} ms",
                g.name,
                g.pos[0],
                g.pos[1],
                g.peak / 1e6,
                g.t_peak * 1e3
            ),
        )?;
    }
    Ok(())
}

/// Writes a stage's gauge history as CSV (t_ms, then one column per gauge in Pa).
pub(crate) fn write_gauge_csv(sys: &SphSystem<2>, names: &[String], path: &std::path::Path) -> RunResult<()> {
    let mut cols: Vec<&str> = std::vec!["t_ms"];
    cols.extend(names.iter().map(|s| s.as_str()));
    let mut csv = CsvWriter::create(path, &cols)?;
    for (t, ps) in &sys.gauge_history {
        let mut row = std::vec![t * 1e3];
        // the named gauges come first; unnamed ones (transducer faces) stay out of the CSV
        row.extend_from_slice(&ps[..names.len().min(ps.len())]);
        csv.row(&row)?;
    }
    csv.flush()?;
    Ok(())
}

/// Plots a stage's gauge pressures [MPa] against time [ms] as a PNG, with optional horizontal
/// reference lines (value [MPa], label).
pub(crate) fn plot_gauges(
    sys: &SphSystem<2>,
    names: &[String],
    title: &str,
    refs: &[(f64, String)],
    path: &std::path::Path,
) -> RunResult<()> {
    let t: Vec<f64> = sys.gauge_history.iter().map(|(t, _)| t * 1e3).collect();
    let mut plot = crate::driver::output::LinePlot::new(title)
        .x_label("t [ms]")
        .y_label("pressure [MPa]");
    for (k, n) in names.iter().enumerate() {
        let p: Vec<f64> = sys.gauge_history.iter().map(|(_, ps)| ps[k] / 1e6).collect();
        plot = plot.line(n.trim_end_matches("_pa"), t.clone(), p);
    }
    for (y, label) in refs {
        plot = plot.hline(*y, label);
    }
    plot.write(path)?;
    Ok(())
}

/// Runs stage 1 to the hand-off time; with `out`, writes the particle frames (`1_sph_detonation`),
/// the gauge history (`sph1_gauges.csv`) and log lines.
pub fn run_detonation(case: &CaseConfig, out: Option<(&CaseDir, &RunLog)>) -> RunResult<DetonationResult> {
    let start = std::time::Instant::now();
    let (mut sys, names, dx, plate) = build_detonation(case)?;
    let products_mass: f64 = (0..sys.len())
        .filter(|&i| sys.kind[i] == FLUID && sys.mat[i] == PRODUCTS)
        .map(|i| sys.m[i])
        .sum();
    let res = &case.resolution;
    if let Some((_, log)) = out {
        log.log(
            "stage 1",
            std::format_args!(
                "{}: {} particles at dx = {:.1} mm ({} products, {:.3} g lattice charge mass), to t = {:.3} ms",
                case.charge.name,
                sys.len(),
                dx * 1e3,
                sys.mat
                    .iter()
                    .zip(&sys.kind)
                    .filter(|(&m, &k)| m == PRODUCTS && k == FLUID)
                    .count(),
                products_mass * 1e3,
                res.t_handoff * 1e3
            ),
        )?;
    }
    let mut series = match out {
        Some((dir, _)) => Some(dir.series("1_sph_detonation")?),
        None => None,
    };
    let steps = run_with_frames(&mut sys, res.t_handoff, res.frames, series.as_mut(), STAGE, &mut |_| {})?;
    let gauges = gauge_peaks(&sys, &names);
    if let Some((dir, log)) = out {
        write_gauge_csv(&sys, &names, &dir.file("sph1_gauges.csv"))?;
        plot_gauges(
            &sys,
            &names,
            "Stage 1: shock pressure at the gauges",
            &[],
            &dir.file("sph1_gauges.png"),
        )?;
        log_gauges(log, "stage 1", &gauges)?;
    }
    Ok(DetonationResult {
        sys,
        gauges,
        plate,
        products_mass,
        steps,
        wall_time: start.elapsed().as_secs_f64(),
    })
}
