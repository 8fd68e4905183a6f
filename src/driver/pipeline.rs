//! The whole explosion (seed §2.3): SPH detonation → BEM pulsation → SPH jet, with the two
//! hand-offs, for one of the seed's cases.
//!
//! Output in `output/<case>/`: `log.txt` (what each stage did and what was handed over), the VTK
//! collections of each stage (`1_sph_detonation.pvd`, `2_bem_pulsation_*.pvd`, `3_sph_jet.pvd`), CSV
//! histories (`sph1_gauges.csv`, `bem_history.csv`, `sph3_gauges.csv`), the wall-pressure history
//! of the three stages on one time axis (`wall_pressure.csv`, `wall_pressure.png`: the plate stations
//! at r = 0, 2, 5, 10 cm, or in free field the plane where the near-wall plate is; see
//! [`crate::driver::wall_load`]), PNG plots, and `summary.json` beside the experiment's and the
//! seed's numbers (`wall_centre`: raw, face-averaged and filtered peaks, impulse, stage-2 load;
//! `wall_centre_noise`).
//!
//! **SPH → BEM gas state.** The hand-off keeps the products' internal energy: the BEM gas
//! pressure is P0 = (λ − 1) Σ m e / V0 with V0 the volume inside the extracted interface, so that
//! the BEM gas energy P0 V0/(λ − 1) equals the SPH products' energy (with the PETN 1.77 set ω = λ =
//! 0.25, and at the hand-off the JWL exponential terms are negligible, so p = ω ρ e and this is also
//! the volume-averaged products pressure). The mass-weighted products pressure that issue 5 names
//! is logged beside it: when the SPH products densities are not consistent with the geometric
//! volume (see the log), the two differ, and only the energy-consistent one conserves the gas
//! energy across the hand-off.

use std::prelude::rust_2021::*;

use crate::driver::bem_handoff;
use crate::driver::bem_stage::{
    potential_from_normal_velocity_in, run_bem_stage, BemStageConfig, BemStageResult, BemStart,
};
use crate::driver::cases::CaseConfig;
use crate::driver::error::RunResult;
use crate::driver::handoff::{afterflow_kinetic_energy, sph_to_bem, SphToBem};
use crate::driver::jet_stage::{run_jet_stage, JetResult};
use crate::driver::output::json::{Handoff, JsonObject, PipelineSummary};
use crate::driver::output::{CaseDir, CsvWriter};
use crate::driver::sph_handoff::{self, SphHandoffFile};
use crate::driver::sph_stage::{run_detonation, DetonationResult, PRODUCTS};
use crate::driver::wall_load::{
    bem_points, plate_plane, record_load, transducer_signal, wall_centre_load, write_wall_pressure, WallCentreLoad,
    WallRecord, NOISE_WINDOW,
};

/// Everything a pipeline run produced.
pub struct PipelineReport {
    /// The summary as written to `summary.json`.
    pub summary: PipelineSummary,
    /// Stage 1.
    pub detonation: DetonationResult,
    /// The SPH → BEM hand-off.
    pub sph_to_bem: SphToBem,
    /// The BEM gas pressure handed over (energy-consistent, see the module docs) [Pa].
    pub p0_bem: f64,
    /// Stage 2.
    pub bem: BemStageResult,
    /// Stage 3 (with the BEM → SPH hand-off).
    pub jet: JetResult,
    /// The plate stations through the three stages (`wall_pressure.csv`).
    pub wall: WallRecord,
    /// The wall-centre load (stage-3 transducer, impulse, noise; stage-2 extremes).
    pub wall_centre: WallCentreLoad,
}

/// Polytropic exponent of the explosion gas in the BEM stage (seed eq. 15, γ = 1.25).
pub const LAMBDA: f64 = 1.25;

/// Runs the pipeline for `case`, writing into `output_base/<case.name>/`.
pub fn run_case(case: &CaseConfig, output_base: &str) -> RunResult<PipelineReport> {
    let wall = std::time::Instant::now();
    let dir = CaseDir::create(output_base, case.name)?;
    let log = dir.log()?;
    log_case(case, &log)?;

    // Stage 1.
    let det = run_detonation(case, Some((&dir, &log)))?;

    // Hand-off 1.
    let h1 = sph_to_bem(&det.sys, PRODUCTS, case.resolution.bem_nodes)?;
    let p0 = (LAMBDA - 1.0) * h1.products_internal_energy / h1.state.v0;
    log_sph_to_bem(&log, &h1, p0, det.products_mass)?;
    let saved = SphHandoffFile {
        case: case.name.to_string(),
        t: h1.t,
        volume: h1.state.v0,
        p_gas: p0,
        products_energy: h1.products_internal_energy,
        r: h1.r.clone(),
        z: h1.z.clone(),
        un_outward: h1.un_outward.clone(),
    };
    // kept so that stage 2 can be rerun alone ([`run_stage2_only`])
    sph_handoff::write(&dir.file(sph_handoff::FILE_NAME), &saved)?;
    let mut bem_cfg = BemStageConfig::for_case(case);
    let start = stage2_start(&bem_cfg, &saved)?;

    // Stage 2.
    bem_cfg.field_points = bem_points(case);
    let bem = run_bem_stage(&bem_cfg, &start, Some((&dir, &log)))?;
    log_bem(&log, &bem)?;

    // Stage 3, from the BEM state at the jet (or wherever stage 2 ended, as its log says); the state
    // is kept in `bem_handoff.txt` so that stage 3 can be rerun alone ([`run_stage3_only`]).
    bem_handoff::write(
        &dir.file(bem_handoff::FILE_NAME),
        case.name,
        bem.t_r_max,
        &bem.final_state,
    )?;
    let jet = run_jet_stage(case, &bem.final_state, Some((&dir, &log)))?;

    let refs = case.references;
    let mut summary = PipelineSummary::new(case.name);
    summary.r_max_m = bem.r_max;
    summary.t_r_max_ms = bem.t_r_max * 1e3;
    summary.t_jet_ms = bem.t_jet.map_or(f64::NAN, |t| t * 1e3);
    summary.peak_pole_speed_mps = bem.peak_pole_speed;
    summary.jet_speed_mps = bem.jet_speed.unwrap_or(f64::NAN);
    summary.handoff_sph_to_bem = Handoff {
        t_ms: h1.t * 1e3,
        volume_m3: h1.state.v0,
        pressure_pa: p0,
    };
    let h2 = &jet.handoff;
    summary.handoff_bem_to_sph = Handoff {
        t_ms: h2.t * 1e3,
        volume_m3: h2.vg,
        pressure_pa: h2.pg,
    };
    if case.wall_standoff.is_some() {
        summary.peak_wall_pressure_mpa = jet.gauges[0].peak / 1e6;
        // The SPH gauge is noisy (particle-scale pressure oscillations): also report the peak of its
        // 0.05 ms running mean, the time resolution of a typical piezo-electric pressure gauge.
        summary.extra.insert(
            "peak_wall_pressure_mean_0p05ms_mpa",
            running_mean_peak(&jet.sys.gauge_history, 0, 0.05e-3) / 1e6,
        );
    }
    summary.wall_time_s = wall.elapsed().as_secs_f64();
    summary.extra.insert("comparison", comparison_json(case, &bem));
    let (wall_rec, wall_centre) = wall_load_outputs(case, &dir, &det, &bem, &jet)?;
    summary
        .extra
        .insert("wall_centre", wall_centre_json(case, &jet, &wall_centre));
    summary.extra.insert("wall_centre_noise", wall_centre.noise);
    summary
        .extra
        .insert("handoff_sph_to_bem_detail", sph_to_bem_json(&h1, det.products_mass));
    if refs.wall_pressure_exp.is_finite() && summary.peak_wall_pressure_mpa.is_finite() {
        summary.extra.insert(
            "wall_pressure_within_25pct_of_experiment",
            within(summary.peak_wall_pressure_mpa * 1e6, refs.wall_pressure_exp, 0.25),
        );
    }
    let jet_peak = jet.gauges.iter().map(|g| g.peak).fold(f64::NEG_INFINITY, f64::max);
    summary.extra.insert("peak_stage3_gauge_pressure_mpa", jet_peak / 1e6);
    summary.extra.insert("bem_end", bem.end_reason.as_str());
    summary.extra.insert("boundaries", case.boundaries());
    if let Some(fs) = &bem.free_surface {
        summary.extra.insert("free_surface_nonlinear", fs.summary_json());
    }
    summary.extra.insert("handoff_bem_to_sph_detail", bem_to_sph_json(h2));
    summary.extra.insert("stage3", stage3_json(&jet));
    summary.wall_time_s = wall.elapsed().as_secs_f64();
    summary.write(dir.file("summary.json"))?;
    Ok(PipelineReport {
        summary,
        detonation: det,
        sph_to_bem: h1,
        p0_bem: p0,
        bem,
        jet,
        wall: wall_rec,
        wall_centre,
    })
}

/// Stage 2's start from the SPH hand-off: the potential of the wall's normal speed (with the
/// case's wall and its image) and the energy-consistent gas pressure.
fn stage2_start(cfg: &BemStageConfig, h: &SphHandoffFile) -> RunResult<BemStart> {
    let phi = potential_from_normal_velocity_in(&h.r, &h.z, cfg.wall_si(), &h.un_outward)?;
    Ok(BemStart {
        t0: h.t,
        r: h.r.clone(),
        z: h.z.clone(),
        phi,
        p_gas: h.p_gas,
    })
}

/// Stage 2 alone, restarted from the SPH hand-off `output_base/<case>/sph_handoff.txt` that a full
/// run wrote ([`sph_handoff`]; for a tank variant without its own, the unbounded case's, since stage
/// 1 does not see the tank), with the case's liquid (unbounded, `--tank`, `--tank-walls`,
/// `--nonlinear-surface`) and BEM nodes: for studies of the bubble stage without rerunning
/// stage 1. Writes into `output_base/<case>/stage2_<boundaries>/` (log, VTK, `bem_history.csv`, the
/// plots, and `summary.json` with R_max, t(R_max), the jet, the boundaries and the stage's end).
pub fn run_stage2_only(case: &CaseConfig, output_base: &str) -> RunResult<BemStageResult> {
    // the case's own hand-off, else (a tank variant) the unbounded run's: stage 1 is the same
    let own = std::path::Path::new(output_base)
        .join(case.name)
        .join(sph_handoff::FILE_NAME);
    let path = if own.exists() {
        own
    } else {
        std::path::Path::new(output_base)
            .join(case.unbounded_name())
            .join(sph_handoff::FILE_NAME)
    };
    let file = sph_handoff::read(&path)?;
    if file.case != case.name && file.case != case.unbounded_name() {
        return Err(crate::driver::output::OutputError::invalid(
            format!("{} of case {:?}", sph_handoff::FILE_NAME, file.case),
            format!("is not case {:?}", case.name),
        )
        .into());
    }
    let boundaries = case.boundaries();
    let tag = if boundaries.is_empty() {
        "unbounded".to_string()
    } else {
        boundaries.join("+")
    };
    let dir = CaseDir::create(output_base, &format!("{}/stage2_{tag}", case.name))?;
    let log = dir.log()?;
    log.log(
        "pipeline",
        format_args!(
            "case {}: stage 2 only, from {} (t = {:.3} ms, V0 = {:.4e} m³, p_gas = {:.4e} Pa), boundaries [{}]",
            case.name,
            sph_handoff::FILE_NAME,
            file.t * 1e3,
            file.volume,
            file.p_gas,
            boundaries.join(", ")
        ),
    )?;
    let mut cfg = BemStageConfig::for_case(case);
    cfg.field_points = bem_points(case);
    let bem = run_bem_stage(&cfg, &stage2_start(&cfg, &file)?, Some((&dir, &log)))?;
    log_bem(&log, &bem)?;
    let mut json = JsonObject::new()
        .with("case", case.name)
        .with("handoff_t_ms", file.t * 1e3)
        .with("bem_nodes", cfg.n_nodes as f64)
        .with("boundaries", boundaries)
        .with("r_max_m", bem.r_max)
        .with("t_r_max_ms", bem.t_r_max * 1e3)
        .with("t_jet_ms", bem.t_jet.map_or(f64::NAN, |t| t * 1e3))
        .with("jet_speed_mps", bem.jet_speed.unwrap_or(f64::NAN))
        .with("bem_end", bem.end_reason.as_str())
        .with("steps", bem.steps as f64)
        .with("comparison", comparison_json(case, &bem));
    if let Some(fs) = &bem.free_surface {
        json = json.with("free_surface_nonlinear", fs.summary_json());
    }
    json.write(dir.file("summary.json"))?;
    Ok(bem)
}

/// Whether `x` is within the relative tolerance `tol` of `target`.
fn within(x: f64, target: f64, tol: f64) -> bool {
    (x / target - 1.0).abs() <= tol
}

/// The run log's first line: the case, its ambient, its wall and its resolution.
fn log_case(case: &CaseConfig, log: &crate::driver::output::RunLog) -> RunResult<()> {
    log.log(
        "pipeline",
        format_args!(
            "case {}: {}, depth {} m, p_atm {} Pa (P_inf = {:.0} Pa), {}, resolution '{}'",
            case.name,
            case.charge.name,
            case.ambient.depth,
            case.ambient.p_atm,
            case.ambient.p_inf(),
            case.wall_standoff.map_or("free field".to_string(), |s| format!(
                "rigid plate {s} m below the charge"
            )),
            case.resolution.name
        ),
    )?;
    Ok(())
}

/// The SPH → BEM hand-off in the run log.
fn log_sph_to_bem(log: &crate::driver::output::RunLog, h1: &SphToBem, p0: f64, charge_mass: f64) -> RunResult<()> {
    log.log(
        "hand-off SPH->BEM",
        format_args!(
            "t = {:.4} ms: V0 = {:.4e} m³ inside the interface (R_eq {:.2} mm), products particle volume {:.4e} m³; \
             P0 = {:.4e} Pa (energy-consistent; mass-weighted products pressure {:.4e} Pa); products mass {:.5} g \
             (charge {:.5} g); mean outward speed {:.2} m/s; energies: products internal {:.1} J, products kinetic \
             {:.1} J, water kinetic {:.1} J",
            h1.t * 1e3,
            h1.state.v0,
            1e3 * crate::coupling::meridian::equivalent_radius(h1.state.v0),
            h1.state.v_particles,
            p0,
            h1.state.p0,
            h1.state.gas_mass * 1e3,
            charge_mass * 1e3,
            h1.state.mean_normal_speed,
            h1.products_internal_energy,
            h1.products_kinetic_energy,
            h1.water_kinetic_energy
        ),
    )?;
    Ok(())
}

/// The end of stage 2 in the run log.
fn log_bem(log: &crate::driver::output::RunLog, bem: &BemStageResult) -> RunResult<()> {
    log.log(
        "stage 2",
        format_args!(
            "{}: R_max = {:.4} m at {:.3} ms, jet {} , peak pole speed {:.1} m/s",
            bem.end_reason,
            bem.r_max,
            bem.t_r_max * 1e3,
            match (bem.t_jet, bem.jet_speed) {
                (Some(t), Some(u)) => format!(
                    "at {:.3} ms, {:.1} m/s, {}",
                    t * 1e3,
                    u,
                    if bem.jet_direction < 0 { "downwards" } else { "upwards" }
                ),
                _ => "not formed".to_string(),
            },
            bem.peak_pole_speed
        ),
    )?;
    Ok(())
}

/// `comparison` of the summary: R_max and the jet against the experiment and the seed.
fn comparison_json(case: &CaseConfig, bem: &BemStageResult) -> JsonObject {
    let refs = case.references;
    let mut cmp = JsonObject::new()
        .with("r_max_experiment_m", refs.r_max_exp)
        .with("r_max_seed_m", refs.r_max_seed)
        .with(
            "r_max_within_5pct_of_experiment",
            within(bem.r_max, refs.r_max_exp, 0.05),
        )
        .with("t_jet_seed_ms", vec![refs.t_jet_seed.0 * 1e3, refs.t_jet_seed.1 * 1e3]);
    if let Some(t) = bem.t_jet {
        let (lo, hi) = refs.t_jet_seed;
        cmp.insert("t_jet_within_5pct_of_seed", t >= 0.95 * lo && t <= 1.05 * hi);
        let expect_down = case.expects_jet_down();
        cmp.insert("jet_direction", if bem.jet_direction < 0 { "down" } else { "up" });
        cmp.insert("jet_direction_as_expected", (bem.jet_direction < 0) == expect_down);
    }
    cmp
}

/// `handoff_sph_to_bem_detail` of the summary.
fn sph_to_bem_json(h1: &SphToBem, charge_mass: f64) -> JsonObject {
    JsonObject::new()
        .with("p0_mass_weighted_pa", h1.state.p0)
        .with("products_particle_volume_m3", h1.state.v_particles)
        .with("products_mass_kg", h1.state.gas_mass)
        .with("charge_mass_kg", charge_mass)
        .with("products_internal_energy_j", h1.products_internal_energy)
        .with("mean_outward_speed_mps", h1.state.mean_normal_speed)
        .with("water_kinetic_energy_j", h1.water_kinetic_energy)
        .with(
            "afterflow_kinetic_energy_j",
            afterflow_kinetic_energy(h1.state.v0, h1.state.mean_normal_speed, 1000.0),
        )
}

/// `handoff_bem_to_sph_detail` of the summary.
fn bem_to_sph_json(h2: &crate::driver::jet_stage::BemToSph) -> JsonObject {
    JsonObject::new()
        .with("gas_particle_volume_m3", h2.vg_particles)
        .with("rho_g_kg_m3", h2.rho_g)
        .with("gas_mass_kg", h2.gas_mass)
        .with("n_gas", h2.n_gas as f64)
        .with("n_water", h2.n_water as f64)
        .with("water_volume_particles_m3", h2.water_volume_particles)
        .with("water_volume_exact_m3", h2.water_volume_exact)
        .with("water_momentum_particles_kg_m_s", h2.water_momentum_particles)
        .with("water_momentum_potential_kg_m_s", h2.water_momentum_potential)
}

/// `stage3` of the summary: how stage 3 ended, its leak record and its gauges' peaks.
fn stage3_json(jet: &JetResult) -> JsonObject {
    JsonObject::new()
        .with("end", jet.end_reason.as_str())
        .with("max_axis_speed_mps", jet.max_axis_speed)
        .with("steps", jet.steps as f64)
        .with("plate_leak", plate_leak_json(jet.plate_leak))
        .with(
            "gauges",
            jet.gauges
                .iter()
                .map(|g| {
                    JsonObject::new()
                        .with("name", g.name.as_str())
                        .with("peak_mpa", g.peak / 1e6)
                        .with("t_ms", g.t_peak * 1e3)
                })
                .collect::<Vec<_>>(),
        )
}

/// `stage3.plate_leak` of the summary: what crossed the plate (empty in free field).
fn plate_leak_json(leak: Option<crate::driver::jet_stage::PlateLeak>) -> JsonObject {
    match leak {
        Some(l) => JsonObject::new()
            .with("gas_end", l.gas_end as f64)
            .with("water_end", l.water_end as f64)
            .with("max_count", l.max_count as f64)
            .with("deepest_mm", l.deepest * 1e3)
            .with("t_first_ms", l.t_first * 1e3)
            .with("held_gas_max", l.held_gas_max as f64)
            .with("held_water_max", l.held_water_max as f64)
            .with("held_steps", l.held_steps as f64),
        None => JsonObject::new(),
    }
}

/// The plate stations of the three stages on one time axis, the wall-centre load, and
/// `wall_pressure.csv` / `.png` ([`crate::driver::wall_load`]).
fn wall_load_outputs(
    case: &CaseConfig,
    dir: &CaseDir,
    det: &DetonationResult,
    bem: &BemStageResult,
    jet: &JetResult,
) -> RunResult<(WallRecord, WallCentreLoad)> {
    let mut rec = WallRecord::default();
    let (t1, p1) = det.plate.point_history(&det.sys);
    rec.push_stage(1, &t1, &p1);
    let t2: Vec<f64> = bem.history.iter().map(|s| s.t).collect();
    let p2: Vec<[f64; 4]> = bem
        .field_pressure
        .iter()
        .map(|v| [0, 1, 2, 3].map(|k| v.get(k).copied().unwrap_or(f64::NAN)))
        .collect();
    rec.push_stage(2, &t2, &p2);
    let (t3, p3) = jet.plate.point_history(&jet.sys);
    rec.push_stage(3, &t3, &p3);
    let load = wall_centre_load(&jet.sys, &jet.plate, &rec, case.ambient.p_inf(), bem.t_r_max);
    let face = jet.plate.face_history(&jet.sys, 0);
    let (tu, filt) = transducer_signal(&t3, &face, jet.plate.transducer.cutoff_hz);
    let refs = case.references;
    let exp = refs
        .wall_pressure_exp
        .is_finite()
        .then_some((refs.wall_pressure_exp, EXPERIMENT_PEAK_TIME));
    write_wall_pressure(dir, case, &rec, (&tu, &filt), exp)?;
    Ok((rec, load))
}

/// Time of the experiment's wall-centre pressure peak (13 MPa) [s] (seed §3.4).
pub const EXPERIMENT_PEAK_TIME: f64 = 43.55e-3;

/// The `wall_centre` object of `summary.json`.
fn wall_centre_json(case: &CaseConfig, jet: &JetResult, w: &WallCentreLoad) -> JsonObject {
    let refs = case.references;
    let (z, on_plate) = plate_plane(case);
    let tr = jet.plate.transducer;
    let mut o = JsonObject::new()
        .with(
            "where",
            if on_plate {
                format!("wall centre, plate z = {z:.3} m")
            } else {
                format!("free field: the axis point of the plane z = {z:.3} m where the near-wall plate is")
            },
        )
        .with("stage3_raw_peak_mpa", w.raw_peak.0 / 1e6)
        .with("stage3_raw_peak_t_ms", w.raw_peak.1 * 1e3)
        .with("stage3_face_mean_peak_mpa", w.face_peak.0 / 1e6)
        .with("stage3_filtered_peak_mpa", w.filtered_peak.0 / 1e6)
        .with("stage3_filtered_peak_t_ms", w.filtered_peak.1 * 1e3)
        .with("transducer_face_diameter_mm", tr.face_diameter * 1e3)
        .with("transducer_low_pass_khz", tr.cutoff_hz / 1e3)
        .with("transducer", tr.describe())
        .with("stage3_impulse_pa_s", w.impulse)
        .with(
            "stage3_impulse_window_ms",
            vec![w.impulse_window.0 * 1e3, w.impulse_window.1 * 1e3],
        )
        .with(
            "stage3_impulse_definition",
            "integral of (p - p_inf) dt of the face-averaged gauge (before the low-pass) over the whole stage-3 record",
        )
        .with("stage2_max_mpa", w.stage2_max.0 / 1e6)
        .with("stage2_max_t_ms", w.stage2_max.1 * 1e3)
        .with("stage2_collapse_max_mpa", w.stage2_collapse_max.0 / 1e6)
        .with("stage2_collapse_max_t_ms", w.stage2_collapse_max.1 * 1e3)
        .with(
            "stage2_definition",
            "BEM p = p_inf - rho (phi_t + |grad phi|^2/2 + g z) at the station every BEM step; max over the stage \
             (at its start the hand-off gas pressure acts at once on the incompressible water) and after R_max",
        )
        .with("stage2_min_mpa", w.stage2_min.0 / 1e6)
        .with("stage2_min_t_ms", w.stage2_min.1 * 1e3)
        .with(
            "noise_definition",
            format!(
                "RMS over the stage-3 record of (raw point gauge - its centred {:.2} ms running mean) / stage3_filtered_peak",
                NOISE_WINDOW * 1e3
            ),
        );
    if refs.wall_pressure_exp.is_finite() {
        o.insert("experiment_peak_mpa", refs.wall_pressure_exp / 1e6);
        o.insert("experiment_peak_t_ms", EXPERIMENT_PEAK_TIME * 1e3);
        o.insert(
            "filtered_peak_vs_experiment",
            w.filtered_peak.0 / refs.wall_pressure_exp - 1.0,
        );
        o.insert("raw_peak_vs_experiment", w.raw_peak.0 / refs.wall_pressure_exp - 1.0);
        o.insert(
            "filtered_peak_t_minus_experiment_ms",
            (w.filtered_peak.1 - EXPERIMENT_PEAK_TIME) * 1e3,
        );
    }
    o
}

/// Peak of the running mean over `window` [s] of gauge `k` in a gauge history (t, pressures) [Pa].
pub fn running_mean_peak(history: &[(f64, Vec<f64>)], k: usize, window: f64) -> f64 {
    let mut peak = f64::NEG_INFINITY;
    let mut lo = 0;
    let mut sum = 0.0;
    let mut w = 0.0;
    // Time-weighted mean over [t − window, t] with the samples' step lengths as weights.
    for hi in 1..history.len() {
        let dt = history[hi].0 - history[hi - 1].0;
        sum += history[hi].1[k] * dt;
        w += dt;
        while lo + 1 < hi && history[hi].0 - history[lo + 1].0 > window {
            let dtl = history[lo + 1].0 - history[lo].0;
            sum -= history[lo + 1].1[k] * dtl;
            w -= dtl;
            lo += 1;
        }
        if w > 0.0 && history[hi].0 - history[0].0 >= window {
            peak = peak.max(sum / w);
        }
    }
    peak
}

/// Stage 3 alone, restarted from the BEM hand-off state `output_base/<case>/bem_handoff.txt` that a
/// full run wrote ([`bem_handoff`]), at the case's `sph3_dx`: for resolution studies of the jet
/// stage without rerunning stages 1–2. Writes into `output_base/<case>/stage3_dx<mm>mm_<ms>ms/` (log, frames,
/// `sph3_gauges.csv`, and `summary.json` with the wall-centre load, particles and wall time).
pub fn run_stage3_only(case: &CaseConfig, output_base: &str) -> RunResult<(JetResult, WallCentreLoad)> {
    let src = CaseDir::create(output_base, case.name)?;
    let file = bem_handoff::read(&src.file(bem_handoff::FILE_NAME))?;
    if file.case != case.name {
        return Err(crate::driver::output::OutputError::invalid(
            format!("bem_handoff.txt of case {:?}", file.case),
            format!("is not case {:?}", case.name),
        )
        .into());
    }
    let sub = format!(
        "{}/stage3_dx{:.2}mm_{:.2}ms",
        case.name,
        case.resolution.sph3_dx * 1e3,
        case.resolution.sph3_duration * 1e3
    );
    let dir = CaseDir::create(output_base, &sub)?;
    let log = dir.log()?;
    log.log(
        "pipeline",
        format_args!(
            "case {}: stage 3 only, from {} (t = {:.3} ms), sph3_dx = {} mm",
            case.name,
            bem_handoff::FILE_NAME,
            file.state.t * 1e3,
            case.resolution.sph3_dx * 1e3
        ),
    )?;
    let jet = run_jet_stage(case, &file.state, Some((&dir, &log)))?;
    let mut rec = WallRecord::default();
    let (t3, p3) = jet.plate.point_history(&jet.sys);
    rec.push_stage(3, &t3, &p3);
    let load = wall_centre_load(&jet.sys, &jet.plate, &rec, case.ambient.p_inf(), file.t_r_max);
    let early = stage3_window(&dir, &jet, case.ambient.p_inf(), file.state.t + STAGE3_EARLY_WINDOW)?;
    let n_fluid = jet.sys.kind.iter().filter(|&&k| k == crate::sph::FLUID).count();
    let w = &load;
    JsonObject::new()
        .with("case", case.name)
        .with("sph3_dx_m", case.resolution.sph3_dx)
        .with("sph3_duration_ms", case.resolution.sph3_duration * 1e3)
        .with("handoff_t_ms", file.state.t * 1e3)
        .with("end", jet.end_reason.as_str())
        .with("steps", jet.steps as f64)
        .with("fluid_particles", n_fluid as f64)
        .with("particles", jet.sys.len() as f64)
        .with("wall_time_s", jet.wall_time)
        .with("stage3_raw_peak_mpa", w.raw_peak.0 / 1e6)
        .with("stage3_raw_peak_t_ms", w.raw_peak.1 * 1e3)
        .with("stage3_filtered_peak_mpa", w.filtered_peak.0 / 1e6)
        .with("stage3_filtered_peak_t_ms", w.filtered_peak.1 * 1e3)
        .with("stage3_impulse_pa_s", w.impulse)
        .with("wall_centre_noise", w.noise)
        .with("max_axis_speed_mps", jet.max_axis_speed)
        .with("plate_leak", plate_leak_json(jet.plate_leak))
        .with("first_0p7ms", early)
        .with("dt_limits", step_limits_json(&jet))
        .write(dir.file("summary.json"))?;
    Ok((jet, load))
}

/// The early window of a stage-3 rerun's summary [s]: it holds both wall-centre load events.
const STAGE3_EARLY_WINDOW: f64 = 0.7e-3;

/// The wall-centre load of stage 3 up to `t_end` [s] as a JSON object; writes the wall centre's
/// record (t_ms, raw point gauge, face average [Pa]) to `wall_centre.csv` in `dir`.
fn stage3_window(dir: &CaseDir, jet: &JetResult, p_inf: f64, t_end: f64) -> RunResult<JsonObject> {
    let (t, p) = jet.plate.point_history(&jet.sys);
    let raw: Vec<f64> = p.iter().map(|v| v[0]).collect();
    let face = jet.plate.face_history(&jet.sys, 0);
    let mut csv = CsvWriter::create(dir.file("wall_centre.csv"), &["t_ms", "raw_pa", "face_pa"])?;
    for k in 0..t.len() {
        csv.row(&[t[k] * 1e3, raw[k], face[k]])?;
    }
    csv.flush()?;
    let r = record_load(&t, &raw, &face, jet.plate.transducer.cutoff_hz, p_inf, t_end);
    Ok(JsonObject::new()
        .with("t_end_ms", r.window.1 * 1e3)
        .with("raw_peak_mpa", r.raw_peak.0 / 1e6)
        .with("raw_peak_t_ms", r.raw_peak.1 * 1e3)
        .with("filtered_peak_mpa", r.filtered_peak.0 / 1e6)
        .with("filtered_peak_t_ms", r.filtered_peak.1 * 1e3)
        .with("impulse_pa_s", r.impulse)
        .with("noise", r.noise))
}

/// What set stage 3's time step ([`crate::driver::step_limits`]): one object per (criterion,
/// material).
fn step_limits_json(jet: &JetResult) -> Vec<JsonObject> {
    jet.step_limits
        .tally()
        .iter()
        .map(|s| {
            JsonObject::new()
                .with("limit", format!("{:?}", s.limit))
                .with("material", if s.mat == u32::MAX { -1.0 } else { s.mat as f64 })
                .with("steps", s.steps as f64)
                .with("time_ms", s.time * 1e3)
                .with("dt_min_s", s.dt_min)
        })
        .collect()
}

/// The value after `--flag` on the command line as a number, if given.
fn arg_value(args: &[String], flag: &str) -> Result<Option<f64>, Box<dyn std::error::Error>> {
    match args.iter().position(|a| a == flag) {
        None => Ok(None),
        Some(k) => {
            let v = args.get(k + 1).ok_or_else(|| format!("{flag} needs a value"))?;
            let x: f64 = v.parse().map_err(|_| format!("{flag} {v}: not a number"))?;
            if x.is_finite() && x > 0.0 {
                Ok(Some(x))
            } else {
                Err(format!("{flag} {v}: must be positive").into())
            }
        }
    }
}

/// The examples' entry point: parses `--fine` / `--coarse` (and `--tank`: stage 2 in the
/// experiment's tank, [`CaseConfig::in_tank`]; `--tank-walls` with its side walls;
/// `--nonlinear-surface` with `--tank`: stage 2 also below the nonlinear free surface,
/// [`crate::driver::bem_free_surface`]) from the command line, and
/// `--sph3-dx <m>` (the stage-3 spacing) and `--sph3-duration <s>` (its length after the hand-off), runs the case made by `make` at that resolution into
/// `output/`, and prints the comparison table. With `--stage2-only` it reruns stage 2 alone from the
/// SPH hand-off of an earlier full run ([`run_stage2_only`]); with `--stage3-only` stage 3 alone from
/// the BEM hand-off state of an earlier full run ([`run_stage3_only`]) and prints its wall-centre
/// load.
pub fn main_for(make: fn(crate::driver::cases::Resolution) -> CaseConfig) -> Result<(), Box<dyn std::error::Error>> {
    use crate::driver::cases::Resolution;
    let args: Vec<String> = std::env::args().collect();
    let mut res = if args.iter().any(|a| a == "--fine") {
        Resolution::fine()
    } else if args.iter().any(|a| a == "--coarse") {
        Resolution::coarse_test()
    } else {
        Resolution::default_run()
    };
    if let Some(dx) = arg_value(&args, "--sph3-dx")? {
        res.sph3_dx = dx;
    }
    if let Some(t) = arg_value(&args, "--sph3-duration")? {
        res.sph3_duration = t;
    }
    let mut case = make(res);
    if args.iter().any(|a| a == "--tank") {
        case = case.in_tank();
    }
    if args.iter().any(|a| a == "--tank-walls") {
        case = case.in_tank_with_walls();
    }
    if args.iter().any(|a| a == "--nonlinear-surface") {
        let t = case
            .tank
            .as_mut()
            .ok_or("--nonlinear-surface needs the tank's free surface: add --tank")?;
        t.nonlinear_surface = true;
    }
    if args.iter().any(|a| a == "--stage2-only") {
        let bem = run_stage2_only(&case, "output")?;
        println!(
            "stage 2 only, {} nodes, boundaries [{}]: {}; R_max {:.4} m at {:.2} ms, jet {} ms, {} steps",
            case.resolution.bem_nodes,
            case.boundaries().join(", "),
            bem.end_reason,
            bem.r_max,
            bem.t_r_max * 1e3,
            cell(bem.t_jet.map_or(f64::NAN, |t| t * 1e3), 2),
            bem.steps
        );
        return Ok(());
    }
    if args.iter().any(|a| a == "--stage3-only") {
        let (jet, w) = run_stage3_only(&case, "output")?;
        println!(
            "stage 3 only, dx = {} mm: {}; wall centre raw {:.3} MPa, filtered {:.3} MPa at {:.3} ms, impulse {:.4e} Pa s, \
             noise {:.3}; {} particles, {} steps, {:.1} s",
            case.resolution.sph3_dx * 1e3,
            jet.end_reason,
            w.raw_peak.0 / 1e6,
            w.filtered_peak.0 / 1e6,
            w.filtered_peak.1 * 1e3,
            w.impulse,
            w.noise,
            jet.sys.len(),
            jet.steps,
            jet.wall_time
        );
        return Ok(());
    }
    let report = run_case(&case, "output")?;
    print_comparison(&case, &report);
    Ok(())
}

/// A number for the comparison table, or "-" where there is none.
fn cell(x: f64, decimals: usize) -> String {
    if x.is_finite() {
        format!("{x:.decimals$}")
    } else {
        "-".to_string()
    }
}

/// Prints the case's results beside the experiment and the seed.
pub fn print_comparison(case: &CaseConfig, rep: &PipelineReport) {
    let s = &rep.summary;
    let r = case.references;
    let pct = |x: f64, y: f64| {
        if x.is_finite() && y.is_finite() {
            format!("{:+.1} %", 100.0 * (x / y - 1.0))
        } else {
            "-".into()
        }
    };
    let row = |q: &str, x: f64, exp: f64, seed: String, vs: String, d: usize| {
        println!(
            "{:<34} {:>12} {:>12} {:>12} {:>10}",
            q,
            cell(x, d),
            cell(exp, d),
            seed,
            vs
        );
    };
    println!(
        "\n{} — {} ({} resolution)",
        case.name, case.charge.name, case.resolution.name
    );
    println!(
        "{:<34} {:>12} {:>12} {:>12} {:>10}",
        "quantity", "undex", "experiment", "seed", "vs exp"
    );
    row(
        "R_max [m]",
        s.r_max_m,
        r.r_max_exp,
        cell(r.r_max_seed, 4),
        pct(s.r_max_m, r.r_max_exp),
        4,
    );
    let seed_t = if case.wall_standoff.is_none() {
        "22.25".to_string()
    } else {
        "-".to_string()
    };
    row("t(R_max) [ms]", s.t_r_max_ms, f64::NAN, seed_t, "-".into(), 2);
    let jet_seed = format!("{:.2}-{:.2}", r.t_jet_seed.0 * 1e3, r.t_jet_seed.1 * 1e3);
    let vs_seed = pct(s.t_jet_ms, 0.5e3 * (r.t_jet_seed.0 + r.t_jet_seed.1)) + " (seed)";
    row("jet time [ms]", s.t_jet_ms, f64::NAN, jet_seed, vs_seed, 2);
    row(
        "peak pole speed [m/s]",
        s.peak_pole_speed_mps,
        f64::NAN,
        cell(r.peak_pole_speed_seed, 1),
        "-".into(),
        1,
    );
    row("jet speed [m/s]", s.jet_speed_mps, f64::NAN, "-".into(), "-".into(), 1);
    row(
        "peak wall-centre pressure [MPa]",
        s.peak_wall_pressure_mpa,
        r.wall_pressure_exp / 1e6,
        cell(r.wall_pressure_seed / 1e6, 1),
        pct(s.peak_wall_pressure_mpa, r.wall_pressure_exp / 1e6),
        2,
    );
    let jet_peak = rep.jet.gauges.iter().map(|g| g.peak).fold(f64::NEG_INFINITY, f64::max) / 1e6;
    row(
        "peak stage-3 gauge pressure [MPa]",
        jet_peak,
        f64::NAN,
        cell(r.jet_pressure_seed / 1e6, 1),
        "-".into(),
        2,
    );
    println!(
        "hand-off SPH->BEM at {:.3} ms: V0 = {:.3e} m³, P0 = {:.3e} Pa; BEM->SPH at {:.3} ms: V_g = {:.3e} m³, \
         P_g = {:.3e} Pa; stage 3: {}; wall time {:.1} s; output in output/{}/",
        s.handoff_sph_to_bem.t_ms,
        s.handoff_sph_to_bem.volume_m3,
        s.handoff_sph_to_bem.pressure_pa,
        s.handoff_bem_to_sph.t_ms,
        s.handoff_bem_to_sph.volume_m3,
        s.handoff_bem_to_sph.pressure_pa,
        rep.jet.end_reason,
        s.wall_time_s,
        case.name
    );
}

#[cfg(test)]
mod tests {
    use super::running_mean_peak;
    use std::prelude::rust_2021::*;
    use std::vec;

    #[test]
    fn running_mean_of_a_square_pulse() {
        // A 0.1 ms pulse of 10 MPa sampled every 1 µs: a 0.05 ms mean peaks at 10 MPa; a 0.2 ms mean
        // at 5 MPa (half the window covered).
        let hist: Vec<(f64, Vec<f64>)> = (0..1000)
            .map(|i| {
                let t = i as f64 * 1e-6;
                (t, vec![if (0.3e-3..0.4e-3).contains(&t) { 10e6 } else { 0.0 }])
            })
            .collect();
        assert!((running_mean_peak(&hist, 0, 0.05e-3) / 10e6 - 1.0).abs() < 0.03);
        assert!((running_mean_peak(&hist, 0, 0.2e-3) / 5e6 - 1.0).abs() < 0.03);
    }
}
