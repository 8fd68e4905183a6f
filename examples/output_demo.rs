//! A tour of the output layer with made-up data (no physics): writes `output/demo/` the way the
//! pipeline does — particle frames, BEM surface frames, `.pvd` collections, a CSV history, a PNG
//! plot, `summary.json` and `log.txt` — with a progress bar per stage.
//!
//! ```text
//! cargo run --example output_demo
//! paraview output/demo/1_sph_detonation.pvd output/demo/2_bem_pulsation_surface.pvd
//! ```

use std::f64::consts::PI;
use undex::driver::output::vtk::to_xyz;
use undex::driver::output::{
    CaseDir, CsvWriter, FrameSeries, Handoff, LinePlot, OutputResult, PipelineSummary, StageProgress,
    SurfaceOfRevolution, VtpWriter, VtuWriter,
};

fn main() -> OutputResult<()> {
    let wall = std::time::Instant::now();
    let case = CaseDir::create("output", "demo")?;
    let log = case.log()?;

    // Stage 1: "particles" of an expanding gas ball in the (r, z) meridian plane.
    let t_end1 = 2.67e-4;
    let mut frames = case.series("1_sph_detonation")?;
    let mut progress = StageProgress::new("SPH detonation", t_end1);
    let lattice: Vec<[f64; 2]> = (0..40)
        .flat_map(|i| (0..80).map(move |j| [0.0025 * (i as f64 + 0.5), -0.1 + 0.0025 * j as f64]))
        .collect();
    for k in 0..=10 {
        let t = t_end1 * k as f64 / 10.0;
        let front = 0.01 + 200.0 * t; // [m]
        let dist: Vec<f64> = lattice.iter().map(|p| p[0].hypot(p[1])).collect();
        let pressure: Vec<f64> = dist
            .iter()
            .map(|&d| 101325.0 + 1e9 * (-(d - front).powi(2) / 1e-4).exp())
            .collect();
        let material: Vec<i32> = dist.iter().map(|&d| i32::from(d > front)).collect();
        let u: Vec<[f64; 2]> = lattice
            .iter()
            .zip(&dist)
            .map(|(p, &d)| [p[0] / d * 100.0, p[1] / d * 100.0])
            .collect();
        frames.write_vtu(
            t,
            VtuWriter::new(to_xyz(&lattice))
                .scalar("pressure", pressure)
                .vector("velocity", to_xyz(&u))
                .int("material", material),
        )?;
        progress.update(t, format_args!("front at {front:.3} m"));
        std::thread::sleep(std::time::Duration::from_millis(30));
    }
    progress.finish("bubble formed");
    log.log(
        "SPH → BEM",
        format_args!(
            "t = {:.3} ms, V0 = {:.3e} m³",
            t_end1 * 1e3,
            4.0 / 3.0 * PI * 0.0633f64.powi(3)
        ),
    )?;

    // Stage 2: a "bubble" that grows and shrinks, as meridian and surface frames, with a CSV history.
    let t_end2 = 0.0434;
    let mut meridians = FrameSeries::with_prefix(case.path(), "2_bem_pulsation", "meridian")?;
    let mut surfaces = FrameSeries::with_prefix(case.path(), "2_bem_pulsation", "surface")?;
    let mut csv = CsvWriter::create(
        case.file("bem_history.csv"),
        &["t_ms", "r_eq_m", "z_top_m", "z_bottom_m"],
    )?;
    let mut progress = StageProgress::new("BEM pulsation", t_end2);
    let (mut t_ms, mut r_eq) = (vec![], vec![]);
    for k in 0..=200 {
        let t = t_end2 * k as f64 / 200.0;
        let r = 0.03 + 0.24 * (PI * t / 0.044).sin();
        let rz: Vec<[f64; 2]> = (0..41)
            .map(|i| {
                let a = PI * i as f64 / 40.0;
                [if i == 0 || i == 40 { 0.0 } else { r * a.sin() }, 0.19 + r * a.cos()]
            })
            .collect();
        let phi = vec![-r * 10.0; rz.len()];
        csv.row(&[t * 1e3, r, rz[0][1], rz[40][1]])?;
        t_ms.push(t * 1e3);
        r_eq.push(r);
        if k % 20 == 0 {
            meridians.write_vtp(t, VtpWriter::polyline(to_xyz(&rz)).scalar("phi", &phi))?;
            let s = SurfaceOfRevolution::new(&rz, 48)?;
            surfaces.write_vtp(t, s.writer().scalar("phi", s.scalar(&phi)?))?;
        }
        progress.update(t, format_args!("R = {r:.3} m"));
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    progress.finish("jet detected");
    csv.flush()?;
    log.log("BEM → SPH", format_args!("t = {:.2} ms", t_end2 * 1e3))?;

    LinePlot::new("demo: equivalent radius")
        .x_label("t [ms]")
        .y_label("R_eq [m]")
        .line("R_eq (made up)", &t_ms, &r_eq)
        .hline(0.2710, "experiment R_max = 0.2710 m")
        .vline(43.4, "seed jet time 43.4 ms")
        .write(case.file("r_eq.png"))?;

    let mut summary = PipelineSummary::new("demo");
    summary.r_max_m = r_eq.iter().cloned().fold(f64::NAN, f64::max);
    summary.t_jet_ms = t_end2 * 1e3;
    summary.handoff_sph_to_bem = Handoff {
        t_ms: t_end1 * 1e3,
        volume_m3: 1.06e-3,
        pressure_pa: 1.2e8,
    };
    summary.wall_time_s = wall.elapsed().as_secs_f64();
    summary.extra.insert("note", "made-up data: a tour of the output layer");
    summary.write(case.file("summary.json"))?;
    log.log("done", format_args!("output in {}", case.path().display()))?;
    Ok(())
}
