//! The seed's 4 g PETN bubble beside a **vertical** rigid wall (gravity parallel to the wall) with the
//! 3-D BEM (`undex::bem3d::bubble`, issue 14 item 4), from an initial gas sphere until the jet
//! detector fires, the energy guard or the film check stops the run, or t_max.
//!
//! Set-up: the charge and stand-off of the seed's near-wall case (`CaseConfig::near_wall`: 0.19 m
//! from the charge centre to the wall, 1 m deep, `Ambient::seed()`), here with the wall vertical;
//! the initial state of `examples/bubble.rs` (the BEM stage alone, no SPH hand-off): a gas sphere of
//! the charge's volume (2.651 cm³) at rest with the seed's eq. (15) pressure at W/V = 1509 kg/m³ and
//! λ = 1.25. Nondimensional as the axisymmetric BEM (`bem::scaling::setup_si`: R_max from the
//! Rayleigh–Plesset energy balance, Δp = p∞, time R_max √(ρ/Δp)).
//!
//! Frame: z up (gravity along −z), the wall the plane y = −0.19 m (normal +y into the water), the
//! charge centre at the origin. The icosphere is turned so that one of its vertices points at the
//! wall and the mesh is mirror-symmetric about the plane x = 0 of the wall normal and gravity
//! (`bem3d::oriented_icosphere`; the run is `driver::bubble3d::Bubble3dRun`, the set-up the tests
//! in `tests/bem3d_bubble.rs` use).
//!
//! Run: `cargo run --release --example bubble3d [k] [standoff_m] [--wall-below] [--h-min h]
//! [--alpha a] [--fair λ] [--fair-band b] [--jet-h-min h] [--smooth-every n] [--jet-distance d]` (icosphere divisions k, 20 k²
//! triangles at the start, default 4 = 320 triangles; the stand-off default is the seed's 0.19 m;
//! `--wall-below`: the wall under the charge, the axisymmetric BEM's geometry, for the comparison
//! with `examples/bubble.rs`; local refinement next to the wall `bem3d::WallRefine` with
//! h_min = 0.2 R_max and α = 3 by default, `--h-min 0` for none; the surface fairing
//! `Bubble3dParams::fair_weight` 0.33 by default over the whole surface (`--fair-band b`: only
//! within the wall gap b, tapering to 0 at 2b), the volume restored after it; `--jet-h-min h`:
//! also refine at the jet (`driver::bubble3d::JetRefine`) down to h; non-default choices write to sub-folders of
//! `output/bubble3d/`, e.g. `standoff_<m>/`, `wall_below/`, `k5/`). Writes `output/bubble3d/`: `bubble3d_surface.pvd` + `bubble3d/
//! surface_NNNNN.vtp` (points in m; point data `phi` [m²/s], `velocity` [m/s], `un` outward normal
//! velocity [m/s], `pressure` [Pa]: the liquid-side pressure on the surface from the unsteady
//! Bernoulli equation with the node rates, p = p∞ − ρ(∂φ/∂t + ½|u|²) − ρ g z, which by the dynamic
//! boundary condition equals the gas pressure; `summary.json` records the largest deviation), `wall.vtp`,
//! `history.csv` (with the wall-pressure gauge: the foot of the charge on the wall and the wall
//! points 0.5 and 1 R_max from it, every 5 steps), `summary.json` (the gauges' raw and median-
//! filtered peaks), `bubble3d.png` (equivalent radius and centroid drift), `wall_gauge.png` and
//! `log.txt`.

use std::f64::consts::PI;
use undex::bem::scaling::{setup_si, BemScaling, SiBubbleParams};
use undex::bem3d::bubble::{node_rates, normal_derivative};
use undex::bem3d::{Bubble3dParams, WallRefine};
use undex::driver::bubble3d::{Bubble3dRun, JetRefine};
use undex::driver::cases::{CaseConfig, Resolution};
use undex::driver::output::plot::write_panels;
use undex::driver::output::{CaseDir, CsvWriter, FrameSeries, JsonObject, LinePlot, StageProgress, VtpWriter};

type Res<T> = Result<T, Box<dyn std::error::Error>>;

/// "Up" of the run's frame (gravity along −z).
const UP: [f64; 3] = [0.0, 0.0, 1.0];
/// Wall normal (into the water) of the vertical wall (the plane y = −standoff) and of the wall
/// below the charge (`--wall-below`: the plane z = −standoff, the axisymmetric BEM's geometry).
const WALL_VERTICAL: [f64; 3] = [0.0, 1.0, 0.0];
const WALL_BELOW: [f64; 3] = [0.0, 0.0, 1.0];
/// Default local refinement next to the wall (`bem3d::WallRefine`): longest edge down to
/// `H_MIN` R_max where the wall gap is small, at most `ALPHA` × the gap elsewhere.
const H_MIN: f64 = 0.2;
const ALPHA: f64 = 3.0;
/// Default surface fairing (`Bubble3dParams::fair_weight`, Taubin's λ).
const FAIR: f64 = 0.33;
/// Refinement at the jet (`--jet-h-min h`, `driver::bubble3d::JetRefine`; off by default): the
/// share of the inward-speed range above the mean that marks a node, the contrast (largest / mean)
/// and the speed (√(Δp/ρ) ≈ 10.5 m/s units) from which a jet stands out, and the soft triangle cap.
const JET_SPEED_FRACTION: f64 = 0.5;
const JET_CONTRAST: f64 = 2.0;
const JET_MIN_SPEED: f64 = 2.0;
const JET_MAX_TRIANGLES: usize = 1500;
/// Default wall band of the fairing (`Bubble3dParams::fair_band`; 0: the whole surface).
const FAIR_BAND: f64 = 0.0;

/// Command line: `[k] [standoff_m] [--wall-below] [--h-min <R_max>] [--alpha <a>] [--jet-distance <R_max>]
/// [--smooth-every <steps>]` (`--h-min 0`: no refinement; `--smooth-every 0`: no smoothing).
#[derive(Debug, Clone, Copy)]
struct Opts {
    k: usize,
    standoff: f64,
    wall_below: bool,
    h_min: f64,
    alpha: f64,
    jet_distance: f64,
    smooth_every: Option<u32>,
    fair: f64,
    fair_band: f64,
    jet_h_min: f64,
}

impl Opts {
    fn parse(seed: f64) -> Res<Opts> {
        let args: Vec<String> = std::env::args().skip(1).collect();
        let flag = |name: &str| -> Res<Option<f64>> {
            match args.iter().position(|a| a == name) {
                Some(i) => Ok(Some(args.get(i + 1).ok_or(format!("{name} needs a value"))?.parse()?)),
                None => Ok(None),
            }
        };
        let wall_below = args.iter().any(|a| a == "--wall-below");
        let mut pos = vec![];
        let mut i = 0;
        while i < args.len() {
            if args[i] == "--wall-below" {
                i += 1;
            } else if args[i].starts_with("--") {
                i += 2;
            } else {
                pos.push(args[i].clone());
                i += 1;
            }
        }
        Ok(Opts {
            k: pos.first().map(|a| a.parse()).transpose()?.unwrap_or(4),
            standoff: pos.get(1).map(|a| a.parse()).transpose()?.unwrap_or(seed),
            wall_below,
            h_min: flag("--h-min")?.unwrap_or(H_MIN),
            alpha: flag("--alpha")?.unwrap_or(ALPHA),
            // the axisymmetric BEM's 0.05 on the axis; 0.15 beside the vertical wall, where a
            // 320-triangle mesh's off-axis jet tip loses its shape below a gap of ≈ 0.13 R_max
            jet_distance: flag("--jet-distance")?.unwrap_or(if wall_below { 0.05 } else { 0.15 }),
            smooth_every: flag("--smooth-every")?.map(|v| v as u32),
            fair: flag("--fair")?.unwrap_or(FAIR),
            fair_band: flag("--fair-band")?.unwrap_or(FAIR_BAND),
            jet_h_min: flag("--jet-h-min")?.unwrap_or(0.0),
        })
    }

    fn wall_normal(&self) -> [f64; 3] {
        if self.wall_below {
            WALL_BELOW
        } else {
            WALL_VERTICAL
        }
    }

    /// Output folder under `output/`.
    fn case(&self, seed: f64) -> String {
        let mut c = "bubble3d".to_string();
        if self.standoff != seed {
            c += &format!("/standoff_{}", self.standoff);
        }
        if self.wall_below {
            c += "/wall_below";
        }
        if self.k != 4 {
            c += &format!("/k{}", self.k);
        }
        if self.h_min != H_MIN || self.alpha != ALPHA {
            c += &format!("/h_min_{}_alpha_{}", self.h_min, self.alpha);
        }
        if self.fair != FAIR {
            c += &format!("/fair_{}", self.fair);
        }
        if self.fair_band != FAIR_BAND {
            c += &format!("/fair_band_{}", self.fair_band);
        }
        if self.jet_h_min > 0.0 {
            c += &format!("/jet_h_min_{}", self.jet_h_min);
        }
        if let Some(s) = self.smooth_every {
            c += &format!("/smooth_every_{s}");
        }
        c
    }
}
/// Wall-gauge sampling interval [steps] and the gauges' distances from the foot of the charge [R_max].
const GAUGE_EVERY: u64 = 5;
const GAUGE_OFFSETS: [f64; 2] = [0.5, 1.0];
/// Frame interval [-] and the end time [-] (a cycle of the free bubble is ≈ 1.9).
const FRAME_DT: f64 = 0.04;
const T_MAX: f64 = 3.0;

/// A 3-D run ([`Bubble3dRun`], the set-up shared with `tests/bem3d_bubble.rs`) and its SI scales.
struct Run {
    b: Bubble3dRun,
    sc: BemScaling,
}

/// The seed case's stand-off [m] (`CaseConfig::near_wall`).
fn seed_standoff() -> Res<f64> {
    Ok(CaseConfig::near_wall(Resolution::default_run())
        .wall_standoff
        .ok_or("near_wall case without a wall")?)
}

/// The seed charge in 3-D at the stand-off [m] from the wall on an icosphere of `k` divisions (SI
/// set-up → nondimensional parameters), with the refinement of the options.
fn setup(o: &Opts) -> Res<Run> {
    let (k, standoff, wall_normal) = (o.k, o.standoff, o.wall_normal());
    let amb = CaseConfig::near_wall(Resolution::default_run()).ambient;
    let v_charge = PI * 0.0075 * 0.0075 * 0.015; // m³, 15 mm × 15 mm cylinder
    let gas = undex::eos::AdiabaticGasParams::SEED_BUBBLE;
    let si = SiBubbleParams {
        rho: amb.rho,
        p_atm: amb.p_atm,
        gravity: amb.g,
        depth: amb.depth,
        p_vapour: amb.p_vapour,
        r_init: (3.0 * v_charge / (4.0 * PI)).cbrt(),
        p_gas_init: gas.k * (0.004 / v_charge).powf(gas.gamma),
        lambda: gas.gamma,
        wall_distance: standoff,
        has_wall: 1,
        reserved: 0,
    };
    let s = setup_si(&si)?;
    let r0 = s.r_init;
    let mut p = Bubble3dParams::near_wall(
        s.params.epsilon,
        s.params.lambda,
        r0,
        standoff / s.scaling.length,
        s.params.delta,
        wall_normal,
        UP,
    );
    // the energy guard of the inclined-wall test (tests/bem3d_bubble.rs)
    p.energy_tol = 0.05;
    p.jet_distance = o.jet_distance;
    if let Some(s) = o.smooth_every {
        p.smooth_every = s;
    }
    p.fair_weight = o.fair;
    p.fair_band = o.fair_band;
    // an icosphere vertex pointing at the wall, the mesh mirror-symmetric about x = 0, the plane of
    // the wall normal and gravity (for the wall below, any plane through the axis)
    let in_plane = if o.wall_below { [0.0, 1.0, 0.0] } else { UP.map(|a| -a) };
    let mut b = Bubble3dRun::icosphere(p, k, r0, wall_normal.map(|a| -a), in_plane)?;
    if o.h_min > 0.0 {
        b.refine = Some(WallRefine {
            h_min: o.h_min,
            alpha: o.alpha,
        });
    }
    if o.jet_h_min > 0.0 {
        b.jet_refine = Some(JetRefine {
            h_min: o.jet_h_min,
            speed_fraction: JET_SPEED_FRACTION,
            contrast: JET_CONTRAST,
            min_speed: JET_MIN_SPEED,
        });
        b.max_triangles = JET_MAX_TRIANGLES;
    }
    Ok(Run { b, sc: s.scaling })
}

/// Writes the current surface as the next VTK frame (SI); returns the largest relative deviation of
/// the Bernoulli pressure from the gas pressure on it.
fn write_frame(run: &Run, series: &mut FrameSeries) -> Res<f64> {
    let (n, sc, p) = (run.b.phi.len(), run.sc, &run.b.p);
    let (mut q, mut vel, mut dpdt) = (vec![0.0; n], vec![0.0; 3 * n], vec![0.0; n]);
    normal_derivative(&run.b.st, &run.b.ws, &mut q)?;
    node_rates(&run.b.st, &run.b.ws, &mut vel, &mut dpdt)?;
    let pts: Vec<[f64; 3]> = run
        .b
        .x
        .chunks(3)
        .map(|v| [v[0], v[1], v[2]].map(|c| c * sc.length))
        .collect();
    let u: Vec<[f64; 3]> = vel.chunks(3).map(|v| [v[0], v[1], v[2]]).collect();
    let mut dev = 0.0f64;
    let pressure: Vec<f64> = (0..n)
        .map(|i| {
            let u2: f64 = u[i].iter().map(|c| c * c).sum();
            let h: f64 = (0..3).map(|c| (run.b.x[3 * i + c] - p.x_ref[c]) * p.up[c]).sum();
            let pnd = 1.0 - dpdt[i] + 0.5 * u2 - p.delta * p.delta * h;
            dev = dev.max((pnd / run.b.st.diag.p_gas - 1.0).abs());
            sc.pressure_si(pnd)
        })
        .collect();
    let mut w = VtpWriter::new(pts)
        .scalar("phi", run.b.phi.iter().map(|f| f * sc.potential()).collect::<Vec<_>>())
        .vector(
            "velocity",
            u.iter().map(|v| v.map(|c| c * sc.velocity)).collect::<Vec<_>>(),
        )
        .scalar("un", q.iter().map(|f| f * sc.velocity).collect::<Vec<_>>())
        .scalar("pressure", pressure);
    for t in run.b.tri.chunks(3) {
        w = w.polygon(t.iter().map(|&i| i as usize));
    }
    series.write_vtp(run.b.st.t * sc.time, w)?;
    Ok(dev)
}

/// The wall as one square of side 4 R_max (for ParaView).
fn write_wall(run: &Run, dir: &CaseDir) -> Res<()> {
    let l = run.sc.length;
    let (w, n) = (run.b.p.wall_point, run.b.p.wall_normal);
    // two unit vectors in the wall plane: x (⟂ both walls' normals) and n × x
    let t1 = [1.0, 0.0, 0.0];
    let t2 = [
        n[1] * t1[2] - n[2] * t1[1],
        n[2] * t1[0] - n[0] * t1[2],
        n[0] * t1[1] - n[1] * t1[0],
    ];
    let corner = |a: f64, b: f64| -> [f64; 3] { std::array::from_fn(|i| (w[i] + a * t1[i] + b * t2[i]) * l) };
    let pts = vec![
        corner(-2.0, -2.0),
        corner(2.0, -2.0),
        corner(2.0, 2.0),
        corner(-2.0, 2.0),
    ];
    VtpWriter::new(pts).polygon([0, 3, 2, 1]).write(dir.file("wall.vtp"))?;
    Ok(())
}

/// A gap in metres; `nan` in the history where there is none (`bem3d::bubble::NO_GAP`).
fn gap_si(g: f64, l: f64) -> f64 {
    if g == undex::bem3d::bubble::NO_GAP {
        f64::NAN
    } else {
        g * l
    }
}

/// One history row (SI): t, V, centroid, energy, Kelvin impulse, gas pressure, wall gap, jet gap,
/// largest speed, triangles, then the wall gauges `gauge` (NaN between their samples).
fn history_row(run: &Run, gauge: &[f64]) -> Vec<f64> {
    let (d, sc) = (run.b.st.diag, run.sc);
    let l = sc.length;
    let ki = l * l * l * (sc.density * sc.pressure).sqrt();
    let mut row = vec![d.t * sc.time * 1e3, d.volume * l * l * l, d.r_eq * l];
    row.extend(d.centroid.map(|c| c * l));
    row.push(d.e_total * sc.energy());
    row.extend(d.kelvin.map(|c| c * ki));
    row.extend([
        sc.pressure_si(d.p_gas),
        gap_si(d.wall_gap, l),
        gap_si(d.jet_gap, l),
        d.max_speed * sc.velocity,
        (run.b.tri.len() / 3) as f64,
    ]);
    row.extend_from_slice(gauge);
    row
}

/// What the run gives: the history columns (ms, m) for the plot, R_max, t(R_max), the end reason
/// and the largest energy error and pressure deviation.
struct Outcome {
    t_ms: Vec<f64>,
    r_eq: Vec<f64>,
    drift_wall: Vec<f64>,
    drift_up: Vec<f64>,
    r_max: f64,
    t_r_max: f64,
    end: String,
    drift_e: f64,
    p_dev: f64,
    gauge: Gauge,
    /// p∞ at the charge [Pa] and the time scale [ms] (for the gauge plot).
    p_inf: f64,
    t_scale_ms: f64,
}

/// The wall-pressure gauge: the pressure on the wall at the foot of the charge and at
/// [`GAUGE_OFFSETS`] R_max from it (along "up" beside the vertical wall, along +y for the wall
/// below), every [`GAUGE_EVERY`] steps, from the field of the state (`bem3d::field`).
struct Gauge {
    /// Gauge points [m].
    points_m: Vec<[f64; 3]>,
    /// Sample times [ms].
    t_ms: Vec<f64>,
    /// Pressure [Pa] per gauge (NaN where the field call failed).
    p: Vec<Vec<f64>>,
}

impl Gauge {
    fn new(run: &Run, wall_below: bool) -> Res<Gauge> {
        let along = if wall_below { [0.0, 1.0, 0.0] } else { UP };
        let pts = run
            .b
            .wall_gauge_points([0.0; 3], along, &GAUGE_OFFSETS)
            .ok_or("wall gauge without a wall")?;
        let points_m: Vec<[f64; 3]> = pts.iter().map(|q| q.map(|c| c * run.sc.length)).collect();
        let p = vec![vec![]; points_m.len()];
        Ok(Gauge {
            points_m,
            t_ms: vec![],
            p,
        })
    }

    /// Samples the gauge at the current state; returns the pressures (NaN on a failed call, e.g. a
    /// point inside the bubble).
    fn sample(&mut self, run: &Run) -> Vec<f64> {
        let mut out = vec![undex::bem3d::field::Field3dSample::default(); self.points_m.len()];
        let vals: Vec<f64> = match run.b.field_at_si(&run.sc, &self.points_m, &mut out) {
            Ok(()) => out.iter().map(|s| s.pressure).collect(),
            Err(_) => vec![f64::NAN; self.points_m.len()],
        };
        self.t_ms.push(run.b.st.t * run.sc.time * 1e3);
        for (series, v) in self.p.iter_mut().zip(&vals) {
            series.push(*v);
        }
        vals
    }

    /// Raw peak (Pa, ms) of gauge `g` over the samples from `t_from` [ms] on, and the peak of its
    /// 5-sample centred running median (which removes isolated spikes of a few samples, e.g. from
    /// a film thinner than a panel, and keeps a pulse at least three samples wide).
    fn peaks(&self, g: usize, t_from: f64) -> ((f64, f64), (f64, f64)) {
        let v = &self.p[g];
        let best = |w: &[f64]| {
            w.iter()
                .enumerate()
                .filter(|(i, x)| x.is_finite() && self.t_ms[*i] >= t_from)
                .fold((f64::NAN, f64::NAN), |b, (i, &x)| {
                    if b.0.is_nan() || x > b.0 {
                        (x, self.t_ms[i])
                    } else {
                        b
                    }
                })
        };
        let med: Vec<f64> = (0..v.len())
            .map(|i| {
                let mut w: Vec<f64> = v[i.saturating_sub(2)..(i + 3).min(v.len())]
                    .iter()
                    .copied()
                    .filter(|x| x.is_finite())
                    .collect();
                w.sort_by(f64::total_cmp);
                w.get(w.len() / 2).copied().unwrap_or(f64::NAN)
            })
            .collect();
        (best(v), best(&med))
    }

    /// The gauges for `summary.json`: per gauge the point and the peaks over the whole run (the
    /// incompressible start's transient: the gas sphere released at rest) and over the collapse,
    /// from `t_collapse` [ms] (t(R_max)) on.
    fn summary(&self, t_collapse: f64) -> JsonObject {
        let mut o = JsonObject::new()
            .with("every_steps", GAUGE_EVERY as usize)
            .with("offsets_r_max", GAUGE_OFFSETS.to_vec())
            .with("filter", "5-sample centred running median")
            .with("samples", self.t_ms.len())
            .with("collapse_from_ms", t_collapse);
        for (g, pt) in self.points_m.iter().enumerate() {
            let ((raw, t_raw), (filt, t_filt)) = self.peaks(g, f64::NEG_INFINITY);
            let ((craw, tc_raw), (cfilt, tc_filt)) = self.peaks(g, t_collapse);
            let name = if g == 0 {
                "foot".to_string()
            } else {
                format!("at_{}_r_max", GAUGE_OFFSETS[g - 1])
            };
            o = o.with(
                &name,
                JsonObject::new()
                    .with("point_m", pt.to_vec())
                    .with("peak_pa", raw)
                    .with("t_peak_ms", t_raw)
                    .with("peak_filtered_pa", filt)
                    .with("t_peak_filtered_ms", t_filt)
                    .with("collapse_peak_pa", craw)
                    .with("t_collapse_peak_ms", tc_raw)
                    .with("collapse_peak_filtered_pa", cfilt)
                    .with("t_collapse_peak_filtered_ms", tc_filt),
            );
        }
        o
    }
}

/// Steps until the jet, the guard, the film check or T_MAX; writes frames, history and progress.
fn integrate(run: &mut Run, dir: &CaseDir, gauge: Gauge) -> Res<Outcome> {
    let mut series = FrameSeries::with_prefix(dir.path(), "bubble3d", "surface")?;
    let cols = [
        "t_ms",
        "volume_m3",
        "r_eq_m",
        "xc_m",
        "yc_m",
        "zc_m",
        "energy_j",
        "kelvin_x_ns",
        "kelvin_y_ns",
        "kelvin_z_ns",
        "p_gas_pa",
        "wall_gap_m",
        "jet_gap_m",
        "max_speed_mps",
        "triangles",
        "p_wall_foot_pa",
        "p_wall_0.5r_pa",
        "p_wall_1r_pa",
    ];
    let mut csv = CsvWriter::create_commented(
        dir.file("history.csv"),
        &["3-D BEM, seed charge beside a vertical wall (the plane y = -standoff), z up; examples/bubble3d.rs"],
        &cols,
    )?;
    let log = dir.log()?;
    let mut prog = StageProgress::new("bubble3d", T_MAX * run.sc.time);
    let c0 = run.b.st.diag.centroid;
    let e0 = run.b.st.diag.e_total;
    let mut o = Outcome {
        t_ms: vec![],
        r_eq: vec![],
        drift_wall: vec![],
        drift_up: vec![],
        r_max: 0.0,
        t_r_max: 0.0,
        end: String::new(),
        drift_e: 0.0,
        p_dev: 0.0,
        gauge,
        p_inf: run.sc.pressure_si(1.0),
        t_scale_ms: run.sc.time * 1e3,
    };
    let (mut next_frame, mut last_frame) = (0.0, None);
    loop {
        let d = run.b.st.diag;
        let g = if run.b.st.steps % GAUGE_EVERY == 0 || run.b.st.jet_fired == 1 {
            o.gauge.sample(run)
        } else {
            vec![f64::NAN; o.gauge.points_m.len()]
        };
        csv.row(&history_row(run, &g))?;
        o.t_ms.push(d.t * run.sc.time * 1e3);
        o.r_eq.push(d.r_eq * run.sc.length);
        let n = run.b.p.wall_normal;
        o.drift_wall
            .push(-(0..3).map(|i| (d.centroid[i] - c0[i]) * n[i]).sum::<f64>() * run.sc.length * 1e3);
        o.drift_up.push((d.centroid[2] - c0[2]) * run.sc.length * 1e3);
        o.drift_e = o.drift_e.max((d.e_total / e0 - 1.0).abs());
        if d.r_eq > o.r_max {
            (o.r_max, o.t_r_max) = (d.r_eq, d.t);
        }
        if d.t >= next_frame || run.b.st.jet_fired == 1 {
            o.p_dev = o.p_dev.max(write_frame(run, &mut series)?);
            next_frame += FRAME_DT;
            last_frame = Some(d.t);
        }
        prog.update(
            d.t * run.sc.time,
            format!(
                "R = {:.4} m, wall gap {:.2e} m, {} triangles",
                d.r_eq * run.sc.length,
                d.wall_gap * run.sc.length,
                run.b.tri.len() / 3
            ),
        );
        if run.b.st.jet_fired == 1 {
            o.end = "jet detector fired".into();
            break;
        }
        if d.t >= T_MAX {
            o.end = "t_max reached".into();
            break;
        }
        if let Err(e) = run.b.step() {
            // the step is atomic: the state is the last good one
            o.end = format!("stopped: {e}");
            break;
        }
    }
    if last_frame != Some(run.b.st.t) {
        o.p_dev = o.p_dev.max(write_frame(run, &mut series)?);
    }
    csv.flush()?;
    prog.finish(&o.end);
    log.log(
        "bubble3d",
        format!(
            "{} after {} steps at t = {:.3} ms",
            o.end,
            run.b.st.steps,
            run.b.st.t * run.sc.time * 1e3
        ),
    )?;
    Ok(o)
}

/// Stand-off γ: distance from the charge centre (the origin) to the wall plane [-].
fn gamma(p: &Bubble3dParams) -> f64 {
    -(0..3).map(|i| p.wall_point[i] * p.wall_normal[i]).sum::<f64>()
}

/// Angle [deg] between unit vectors.
fn angle(a: [f64; 3], b: [f64; 3]) -> f64 {
    let d: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
    d.clamp(-1.0, 1.0).acos().to_degrees()
}

fn main() -> Res<()> {
    let seed = seed_standoff()?;
    let opts = Opts::parse(seed)?;
    let k = opts.k;
    let wall0 = std::time::Instant::now();
    let mut run = setup(&opts)?;
    let tri0 = run.b.tri.len() / 3;
    let dir = CaseDir::create("output", &opts.case(seed))?;
    write_wall(&run, &dir)?;
    let (sc, p) = (run.sc, run.b.p);
    println!(
        "[bubble3d] {} triangles, {} nodes; R_max scale {:.4} m, time scale {:.3} ms, ε = {:.4e}, λ = {}, δ = {:.4}, \
         wall at γ = {:.4}",
        run.b.tri.len() / 3,
        run.b.phi.len(),
        sc.length,
        sc.time * 1e3,
        p.epsilon,
        p.lambda,
        p.delta,
        gamma(&p)
    );
    let gauge = Gauge::new(&run, opts.wall_below)?;
    let o = integrate(&mut run, &dir, gauge)?;
    let st = run.b.st;
    let toward_wall = p.wall_normal.map(|a| -a);
    let fired = st.jet_fired == 1;
    let jet_angle = fired.then(|| angle(st.jet_direction, toward_wall));
    // the problem is symmetric about the plane x = 0 of the wall normal and gravity: the tilt in
    // that plane (+: toward e_b, upward beside the vertical wall, +y for the wall below) and the
    // angle out of it along e_c = e_b × (toward the wall) = +x (a mesh effect: the tip node's
    // mirror twin)
    let e_b = if opts.wall_below { [0.0, 1.0, 0.0] } else { UP };
    let dot = |a: [f64; 3], b: [f64; 3]| a.iter().zip(&b).map(|(x, y)| x * y).sum::<f64>();
    let in_plane = |v: [f64; 3]| dot(v, e_b).atan2(dot(v, toward_wall)).to_degrees();
    let out_plane = |v: [f64; 3]| {
        let l = dot(v, v).sqrt();
        (v[0] / l).clamp(-1.0, 1.0).asin().to_degrees()
    };
    let jet_tilt = fired.then(|| in_plane(st.jet_direction));
    let jet_off = fired.then(|| out_plane(st.jet_direction));
    let ki = st.diag.kelvin;
    // Blake, Taib & Doherty 1986 (J. Fluid Mech. 170): Rayleigh-bubble Kelvin impulse with the wall
    // and buoyancy, |I_wall|/|I_buoy| = (0.442/γδ)², i.e. a tilt atan((γδ/0.442)²) from the normal
    let gd = gamma(&p) * p.delta;
    let ki_closed = (gd / 0.442).powi(2).atan().to_degrees();
    let wall_s = wall0.elapsed().as_secs_f64();
    JsonObject::new()
        .with("case", "bubble3d")
        .with(
            "model",
            if opts.wall_below {
                "3-D BEM (undex::bem3d::bubble), seed charge as examples/bubble.rs, wall below the charge at the near_wall stand-off (gravity along the wall normal: the axisymmetric BEM's geometry)"
            } else {
                "3-D BEM (undex::bem3d::bubble), seed charge as examples/bubble.rs, vertical wall at the near_wall stand-off, gravity -z parallel to the wall"
            },
        )
        .with("wall", if opts.wall_below { "below (z = -standoff)" } else { "vertical (y = -standoff)" })
        .with("triangles_start", tri0)
        .with("triangles", run.b.tri.len() / 3)
        .with("refine_h_min", run.b.refine.map(|r| r.h_min))
        .with("refine_alpha", run.b.refine.map(|r| r.alpha))
        .with("refinement_passes", run.b.refinements)
        .with("jet_distance", p.jet_distance)
        .with("fair_weight", p.fair_weight)
        .with("fair_band", p.fair_band)
        .with("jet_refine_h_min", run.b.jet_refine.map(|j| j.h_min))
        .with("nodes", run.b.phi.len())
        .with("icosphere_divisions", k)
        .with("standoff_m", gamma(&p) * sc.length)
        .with("epsilon", p.epsilon)
        .with("lambda", p.lambda)
        .with("delta", p.delta)
        .with("scale_r_max_m", sc.length)
        .with("scale_time_ms", sc.time * 1e3)
        .with("r_max_m", o.r_max * sc.length)
        .with("t_r_max_ms", o.t_r_max * sc.time * 1e3)
        .with("t_jet_ms", fired.then_some(st.t_jet * sc.time * 1e3))
        .with("jet_speed_mps", fired.then_some(st.jet_speed * sc.velocity))
        .with("jet_direction", fired.then(|| st.jet_direction.to_vec()))
        .with("jet_angle_from_wall_normal_deg", jet_angle)
        .with("jet_tilt_up_in_symmetry_plane_deg", jet_tilt)
        .with("jet_out_of_symmetry_plane_deg", jet_off)
        .with("kelvin_impulse_final_nondim", ki.to_vec())
        .with("kelvin_impulse_tilt_up_deg", in_plane(ki))
        .with("kelvin_impulse_tilt_closed_form_deg", ki_closed)
        .with("min_wall_gap_m", st.diag.wall_gap * sc.length)
        .with("centroid_drift_toward_wall_mm", o.drift_wall.last().copied())
        .with("centroid_drift_up_mm", o.drift_up.last().copied())
        .with("energy_drift_max", o.drift_e)
        .with("bernoulli_vs_gas_pressure_max_rel", o.p_dev)
        .with("steps", st.steps)
        .with("t_end_ms", st.t * sc.time * 1e3)
        .with("end", o.end.as_str())
        .with("wall_time_s", wall_s)
        .with("wall_gauge", o.gauge.summary(o.t_r_max * sc.time * 1e3))
        .write(dir.file("summary.json"))?;
    plot(&o, &dir)?;
    println!(
        "[bubble3d] {}: {} steps, t = {:.3} ms, {} triangles; R_max = {:.4} m at {:.2} ms; jet {}; centroid drift {:.2} mm toward \
         the wall, {:.2} mm up; max |E/E0 - 1| = {:.3} %; {:.1} s wall",
        o.end,
        st.steps,
        st.t * sc.time * 1e3,
        run.b.tri.len() / 3,
        o.r_max * sc.length,
        o.t_r_max * sc.time * 1e3,
        match jet_angle {
            Some(a) => format!(
                "at {:.3} ms, {:.1} m/s, {a:.1}° from the wall normal (tilt {:.1}° up in the symmetry plane, \
                 {:.1}° out of it; Kelvin impulse −∮φn tilt {:.1}°, Rayleigh closed form {ki_closed:.1}°)",
                st.t_jet * sc.time * 1e3,
                st.jet_speed * sc.velocity,
                jet_tilt.unwrap_or(f64::NAN),
                jet_off.unwrap_or(f64::NAN),
                in_plane(ki)
            ),
            None => "not detected".into(),
        },
        o.drift_wall.last().unwrap_or(&0.0),
        o.drift_up.last().unwrap_or(&0.0),
        100.0 * o.drift_e,
        wall_s
    );
    Ok(())
}

/// `bubble3d.png`: equivalent radius (top) and centroid drift (bottom) against time;
/// `wall_gauge.png`: the wall gauges' pressure.
fn plot(o: &Outcome, dir: &CaseDir) -> Res<()> {
    let r_mm: Vec<f64> = o.r_eq.iter().map(|r| r * 1e3).collect();
    let top = LinePlot::new("bubble3d: equivalent radius (3V/4π)^(1/3)")
        .x_label("t [ms]")
        .y_label("R_eq [mm]")
        .line("3-D BEM", &o.t_ms[..], r_mm);
    let bottom = LinePlot::new("bubble3d: centroid drift")
        .x_label("t [ms]")
        .y_label("drift [mm]")
        .line("toward the wall", &o.t_ms[..], &o.drift_wall[..])
        .line("up (+z, against gravity)", &o.t_ms[..], &o.drift_up[..]);
    write_panels(&[top, bottom], 1000, 480, dir.file("bubble3d.png"))?;
    let g = &o.gauge;
    let panel = |title: &str, t_from: f64| {
        let mut lp = LinePlot::new(title).x_label("t [ms]").y_label("p [kPa]");
        for (k, series) in g.p.iter().enumerate() {
            let name = if k == 0 {
                "foot of the charge".to_string()
            } else {
                format!("{} R_max from it", GAUGE_OFFSETS[k - 1])
            };
            let (t, v): (Vec<f64>, Vec<f64>) = g
                .t_ms
                .iter()
                .zip(series)
                .filter(|(t, p)| p.is_finite() && **t >= t_from)
                .map(|(t, p)| (*t, p * 1e-3))
                .unzip();
            lp = lp.line(&name, t, v);
        }
        lp
    };
    let all = panel(
        "bubble3d: wall pressure (field of the 3-D BEM state)",
        f64::NEG_INFINITY,
    );
    let late = panel("wall pressure from 2 ms on (after the start's transient)", 2.0)
        .hline(o.p_inf * 1e-3, "p∞")
        .vline(o.t_r_max * o.t_scale_ms, "t(R_max)");
    write_panels(&[all, late], 1000, 480, dir.file("wall_gauge.png"))?;
    Ok(())
}
