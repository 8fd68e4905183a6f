//! Coarse end-to-end runs of both seed cases (issue 5): every stage and both hand-offs, checking what
//! the hand-offs must conserve and the jet direction, against references independent of the code
//! that does the hand-off:
//!
//! * products mass: the charge mass 4 g (the case parameter);
//! * SPH → BEM: the BEM's start volume (after resampling to its node count) against the volume
//!   inside the extracted interface, and the BEM's gas energy p V/(λ − 1) at its start against the
//!   SPH products' internal energy Σ m e;
//! * BEM → SPH: gas mass on the lattice against W, gas-particle volume against the BEM volume,
//!   water-particle volume against the exact volume of the box minus the bubble, and the water
//!   particles' axial momentum Σ m u_z against ρ ∮ φ n_z dS over the water's boundary (divergence
//!   theorem, from the BEM potential);
//! * the plate holds: stage 3 reaches its end with the no-leak check on and nothing behind the plate;
//! * restart: stage 2 rerun alone from `sph_handoff.txt` and stage 3 from `bem_handoff.txt` reproduce
//!   the pipeline's stages 2 and 3 bit for bit;
//! * jet direction: toward the plate near the wall (γδ ≈ 0.1 < 0.442, Blake et al. 1986), upward in
//!   free field (buoyancy).

use undex::driver::cases::{CaseConfig, Resolution};
use undex::driver::pipeline::{run_case, run_stage2_only, run_stage3_only, LAMBDA};

fn check_case(case: CaseConfig, expect_jet_down: bool) {
    let base = std::env::temp_dir().join(format!("undex_pipeline_{}_{}", case.name, std::process::id()));
    let rep = run_case(&case, base.to_str().unwrap()).expect("pipeline runs");
    let h1 = &rep.sph_to_bem;
    let det = &rep.detonation;
    let bem = &rep.bem;
    let h2 = &rep.jet.handoff;
    println!(
        "[{}] products mass {:.6} g at hand-off, charge {:.6} g",
        case.name,
        h1.state.gas_mass * 1e3,
        case.charge.mass * 1e3
    );
    assert!(
        (det.products_mass / case.charge.mass - 1.0).abs() < 1e-9,
        "lattice charge mass"
    );
    assert!(
        (h1.state.gas_mass / case.charge.mass - 1.0).abs() < 1e-12,
        "products mass conserved in stage 1"
    );

    let start = &bem.history[0];
    let e_gas_bem = start.p_gas * start.volume / (LAMBDA - 1.0);
    println!(
        "[{}] SPH->BEM: V0 interface {:.4e} m³, BEM start {:.4e} m³; gas energy SPH {:.1} J, BEM {:.1} J",
        case.name, h1.state.v0, start.volume, h1.products_internal_energy, e_gas_bem
    );
    assert!(
        (start.volume / h1.state.v0 - 1.0).abs() < 0.01,
        "volume across SPH -> BEM"
    );
    assert!(
        (e_gas_bem / h1.products_internal_energy - 1.0).abs() < 0.01,
        "gas energy across SPH -> BEM"
    );

    println!(
        "[{}] BEM->SPH at {:.3} ms: gas mass {:.4} g (W {:.4} g), gas volume {:.4e} + film {:.4e} (BEM {:.4e}), water volume {:.4e} (exact {:.4e}), \
         water momentum {:.4e} (potential {:.4e}) kg m/s",
        case.name,
        h2.t * 1e3,
        h2.gas_mass * 1e3,
        case.charge.mass * 1e3,
        h2.vg_particles,
        h2.film_volume,
        h2.vg,
        h2.water_volume_particles,
        h2.water_volume_exact,
        h2.water_momentum_particles,
        h2.water_momentum_potential
    );
    // Lattice quadrature of the bubble at a coarse spacing: a few per cent.
    assert!(
        ((h2.gas_mass + h2.rho_g * h2.film_volume) / case.charge.mass - 1.0).abs() < 0.1,
        "gas mass across BEM -> SPH"
    );
    // The unresolved film next to the plate (within 1.5 dx) goes to the water: gas + film = V_g.
    assert!(
        ((h2.vg_particles + h2.film_volume) / h2.vg - 1.0).abs() < 0.1,
        "gas volume across BEM -> SPH"
    );
    assert!(
        (h2.water_volume_particles / (h2.water_volume_exact + h2.film_volume) - 1.0).abs() < 0.01,
        "water volume across BEM -> SPH"
    );
    let scale = h2.water_momentum_potential.abs().max(1e-3);
    assert!(
        (h2.water_momentum_particles - h2.water_momentum_potential).abs() < 0.15 * scale,
        "water momentum across BEM -> SPH"
    );

    println!(
        "[{}] BEM: {} (jet direction {})",
        case.name, bem.end_reason, bem.jet_direction
    );
    assert!(bem.t_jet.is_some(), "the jet forms: {}", bem.end_reason);
    assert_eq!(bem.jet_direction < 0, expect_jet_down, "jet direction");
    assert!(rep.jet.steps > 0);
    // The plate holds (issue 10 item 2): near the wall stage 3 runs with the plate's no-leak
    // check on, so reaching its end means no fluid particle ever crossed it.
    if case.wall_standoff.is_some() {
        assert!(
            rep.jet.end_reason.starts_with("reached"),
            "stage 3: {}",
            rep.jet.end_reason
        );
        assert_eq!(rep.jet.plate_leak.map(|l| l.max_count), Some(0));
    }
    check_wall_pressure(&base.join(case.name), &case, &rep);
    // Frame 0 of each SPH stage carries the pressures of its initial state (issue 10 item 8): the
    // stage-1 water starts at the hydrostatic pressure of the charge depth, P∞ = p_atm + ρ g H (the
    // case's numbers), the stage-3 gas at seed eq. (15), P_g = 1.39e5 (W/V_g)^1.25 Pa (W in kg, V_g
    // the BEM volume in m³).
    let amb = &case.ambient;
    let p_inf = amb.p_atm + amb.rho * amb.g * amb.depth;
    let p_g = 1.39e5 * (case.charge.mass / h2.vg).powf(1.25);
    read_back_vtk(
        &base.join(case.name),
        rep.detonation.sys.len(),
        rep.jet.sys.len(),
        case.resolution.bem_nodes,
        (p_inf, p_g),
    );
    check_summary_json(&base.join(case.name).join("summary.json"), case.name);
    // Stage 3 rerun alone from the hand-off file the pipeline wrote (`bem_handoff.txt`, issue 10
    // item 5): the same stage 3, bit for bit (the file carries the BEM state exactly, the SPH is
    // deterministic), so a resolution study from it studies the pipeline's own stage 3.
    let (jet2, _) = run_stage3_only(&case, base.to_str().unwrap()).expect("stage 3 reruns from the hand-off file");
    assert_eq!(jet2.end_reason, rep.jet.end_reason);
    assert_eq!(jet2.steps, rep.jet.steps);
    // Bit patterns, so that a gauge without fluid around it (NaN) compares equal to itself.
    let bits = |h: &[(f64, Vec<f64>)]| -> Vec<u64> {
        h.iter()
            .flat_map(|(t, p)| std::iter::once(t.to_bits()).chain(p.iter().map(|x| x.to_bits())))
            .collect()
    };
    assert!(
        bits(&jet2.sys.gauge_history) == bits(&rep.jet.sys.gauge_history),
        "stage 3 rerun differs"
    );
    // Stage 2 rerun alone from `sph_handoff.txt`: the same BEM run, bit for bit (the file carries
    // the stage-2 start in round-trip form and the BEM is deterministic).
    let bem2 = run_stage2_only(&case, base.to_str().unwrap()).expect("stage 2 reruns from the hand-off file");
    assert_eq!((bem2.steps, &bem2.end_reason), (bem.steps, &bem.end_reason));
    let radius_bits = |b: &undex::driver::bem_stage::BemStageResult| -> Vec<u64> {
        b.history
            .iter()
            .flat_map(|s| [s.t.to_bits(), s.r_eq.to_bits(), s.p_gas.to_bits()])
            .collect()
    };
    assert!(radius_bits(&bem2) == radius_bits(bem), "stage 2 rerun differs");
    let _ = std::fs::remove_dir_all(&base);
}

/// `wall_pressure.csv`: the columns of issue 10, all three stages in order on one time axis, the
/// first row at the undisturbed hydrostatic pressure p∞ = p_atm + ρ g H of the stage-1 water (the
/// case's set-up), the BEM rows at the hand-off times; the plot and the summary's wall-centre keys.
fn check_wall_pressure(dir: &std::path::Path, case: &CaseConfig, rep: &undex::driver::pipeline::PipelineReport) {
    use undex::driver::output::csv::read_csv;
    let (cols, rows) = read_csv(dir.join("wall_pressure.csv")).expect("wall_pressure.csv reads");
    assert_eq!(
        cols,
        ["t_ms", "stage", "p_r0cm_pa", "p_r2cm_pa", "p_r5cm_pa", "p_r10cm_pa"]
    );
    let stages: Vec<f64> = rows.iter().map(|r| r[1]).collect();
    for s in [1.0, 2.0, 3.0] {
        assert!(stages.contains(&s), "stage {s} rows");
    }
    assert!(stages.windows(2).all(|w| w[1] >= w[0]), "stages in order");
    assert!(rows.windows(2).all(|w| w[1][0] >= w[0][0]), "one increasing time axis");
    let p_inf = case.ambient.p_inf();
    let first = &rows[0];
    println!(
        "[{}] wall_pressure.csv: {} rows, first {:?} (p_inf {p_inf})",
        case.name,
        rows.len(),
        first
    );
    if case.wall_standoff.is_some() {
        for p in &first[2..] {
            assert!((p / p_inf - 1.0).abs() < 1e-6, "stage-1 start at p_inf: {p}");
        }
    }
    let first_bem = rows.iter().find(|r| r[1] == 2.0).unwrap();
    let last_bem = rows.iter().rev().find(|r| r[1] == 2.0).unwrap();
    assert!((first_bem[0] - rep.sph_to_bem.t * 1e3).abs() < 1e-9);
    assert!((last_bem[0] - rep.bem.final_state.t * 1e3).abs() < 1e-9);
    assert!(rows
        .iter()
        .filter(|r| r[1] == 2.0)
        .all(|r| r[2..].iter().all(|p| p.is_finite())));
    assert!(dir.join("wall_pressure.png").is_file());
    let w = &rep.wall_centre;
    println!(
        "[{}] wall centre: raw peak {:.3} MPa, filtered {:.3} MPa at {:.3} ms, impulse {:.1} Pa s, noise {:.3}, \
         stage 2 max {:.3} MPa (after R_max {:.3} MPa)",
        case.name,
        w.raw_peak.0 / 1e6,
        w.filtered_peak.0 / 1e6,
        w.filtered_peak.1 * 1e3,
        w.impulse,
        w.noise,
        w.stage2_max.0 / 1e6,
        w.stage2_collapse_max.0 / 1e6
    );
    let js = rep.summary.extra.get("wall_centre").expect("summary wall_centre");
    assert!(matches!(js, undex::driver::output::Json::Object(_)));
    assert!(rep.summary.extra.get("wall_centre_noise").is_some());
}

/// `summary.json` parses (Python's json) and has the keys issue 5 names, with numbers where the
/// stages reached them.
fn check_summary_json(path: &std::path::Path, case: &str) {
    let script = format!(
        r#"
import json, sys
s = json.load(open({path:?}))
keys = ['case', 'r_max_m', 't_r_max_ms', 't_jet_ms', 'peak_wall_pressure_mpa', 'peak_pole_speed_mps',
        'jet_speed_mps', 'handoff_sph_to_bem', 'handoff_bem_to_sph', 'wall_time_s']
missing = [k for k in keys if k not in s]
if missing: sys.exit('missing keys %s' % missing)
if s['case'] != {case:?}: sys.exit('case ' + s['case'])
for k, sub in [('handoff_sph_to_bem', ['t_ms', 'v0_m3', 'p0_pa']), ('handoff_bem_to_sph', ['t_ms', 'vg_m3', 'pg_pa'])]:
    for q in sub:
        if not isinstance(s[k].get(q), float): sys.exit(k + '.' + q + ' not a number')
for k in ['r_max_m', 't_r_max_ms', 't_jet_ms', 'peak_pole_speed_mps', 'jet_speed_mps', 'wall_time_s']:
    if not isinstance(s[k], float): sys.exit(k + ' not a number')
print('SUMMARY OK')
"#
    );
    run_python(&script, "SUMMARY OK", "summary.json check failed");
}

/// The stages' VTK collections open in VTK's own reader (`/usr/bin/python3` with python3-vtk9):
/// every frame listed in each `.pvd` exists and reads without a VTK error, with the particle counts
/// of the stages, the arrays ParaView users need, and 3-component velocities; frame 0 of stage 1 has
/// the water (material 1) at `p0.0` = P∞, frame 0 of stage 3 the gas (material 0) at `p0.1` = P_g,
/// to 1e-9 relative, and its water at the Mie–Grüneisen pressure of its density and energy.
fn read_back_vtk(dir: &std::path::Path, n_stage1: usize, n_stage3: usize, n_nodes: usize, p0: (f64, f64)) {
    let (p_inf, p_g) = p0;
    let script = format!(
        r#"
import sys, os
import xml.etree.ElementTree as ET
import vtk
ow = vtk.vtkStringOutputWindow(); vtk.vtkOutputWindow.SetInstance(ow)
d = {dir:?}
def frames(pvd):
    root = ET.parse(os.path.join(d, pvd)).getroot()
    return [os.path.join(d, ds.get('file')) for ds in root.iter('DataSet')]
def read(path):
    r = vtk.vtkXMLUnstructuredGridReader() if path.endswith('.vtu') else vtk.vtkXMLPolyDataReader()
    r.SetFileName(path); r.Update()
    if ow.GetOutput().strip(): sys.exit('VTK error reading ' + path + ': ' + ow.GetOutput())
    return r.GetOutput()
def check(pvd, n_points, arrays):
    fs = frames(pvd)
    if len(fs) < 2: sys.exit(pvd + ': fewer than 2 frames')
    for f in fs:
        g = read(f)
        if n_points is not None and g.GetNumberOfPoints() != n_points:
            sys.exit(f + ': %d points, expected %d' % (g.GetNumberOfPoints(), n_points))
        pd = g.GetPointData()
        for name, comps in arrays:
            a = pd.GetArray(name)
            if a is None: sys.exit(f + ': no array ' + name)
            if a.GetNumberOfComponents() != comps: sys.exit(f + ': ' + name + ' has %d components' % a.GetNumberOfComponents())
    print(pvd, len(fs), 'frames ok')
particles = [('pressure', 1), ('density', 1), ('energy', 1), ('velocity', 3), ('material', 1), ('kind', 1)]
check('1_sph_detonation.pvd', {n_stage1}, particles)
check('2_bem_pulsation_meridian.pvd', {n_nodes}, [('phi', 1), ('normal_velocity', 1), ('velocity', 3)])
check('2_bem_pulsation_surface.pvd', None, [('phi', 1)])
check('3_sph_jet.pvd', {n_stage3}, particles)
def frame0(pvd, mat):
    pd = read(frames(pvd)[0]).GetPointData()
    p, m, k = pd.GetArray('pressure'), pd.GetArray('material'), pd.GetArray('kind')
    return sorted(p.GetValue(i) for i in range(p.GetNumberOfTuples()) if k.GetValue(i) == 0 and m.GetValue(i) == mat)
w1 = frame0('1_sph_detonation.pvd', 1)
bad = [x for x in w1 if abs(x / {p_inf:?} - 1.0) > 1e-9]
if bad: sys.exit('stage 1 frame 0: %d water particles not at P_inf = {p_inf:.6e} Pa, e.g. %r' % (len(bad), bad[:3]))
g3 = frame0('3_sph_jet.pvd', 0)
bad = [x for x in g3 if abs(x / {p_g:?} - 1.0) > 1e-9]
if bad: sys.exit('stage 3 frame 0: %d gas particles not at P_g = {p_g:.6e} Pa, e.g. %r' % (len(bad), bad[:3]))
# Stage-3 water: the Mie-Grueneisen EoS (seed eq. 6, Steinberg's water: rho0 = 1000, C0 = 1480,
# S1..S3 = 2.56, -1.986, 0.2268, gamma0 = 0.5, a = 0; cavitation floor p >= 0), written out here,
# of the frame's own density and energy.
def mie_gruneisen(rho, e):
    rho0, c0, s1, s2, s3, g0 = 1000.0, 1480.0, 2.56, -1.986, 0.2268, 0.5
    mu, k = rho / rho0 - 1.0, rho0 * c0 * c0
    if mu <= 0.0:
        pc = k * mu
    else:
        den = 1.0 - (s1 - 1.0) * mu - s2 * mu * mu / (mu + 1.0) - s3 * mu ** 3 / (mu + 1.0) ** 2
        pc = k * mu * (1.0 + (1.0 - 0.5 * g0) * mu) / den ** 2
    return max(pc + g0 * rho0 * e, 0.0)
pd3 = read(frames('3_sph_jet.pvd')[0]).GetPointData()
pa, ra, ea, ma, ka = [pd3.GetArray(q) for q in ('pressure', 'density', 'energy', 'material', 'kind')]
nw, worst = 0, 0.0
for i in range(pa.GetNumberOfTuples()):
    if ka.GetValue(i) == 0 and ma.GetValue(i) == 1:
        nw += 1
        want = mie_gruneisen(ra.GetValue(i), ea.GetValue(i))
        worst = max(worst, abs(pa.GetValue(i) - want) / max(abs(want), {p_inf:?}))
if worst > 1e-9: sys.exit('stage 3 frame 0: water pressure off its EoS by %g (relative)' % worst)
print('frame 0: stage-1 water at P_inf (%d particles), stage-3 gas at P_g (%d), stage-3 water on its EoS (%d, worst %.1e)' % (len(w1), len(g3), nw, worst))
print('READBACK OK')
"#
    );
    run_python(
        &script,
        "READBACK OK",
        "VTK read-back of the pipeline output failed (python3-vtk9 installed?)",
    );
}

/// Runs a Python script with `/usr/bin/python3` (Debian's, which has python3-vtk9) and asserts that
/// it succeeded and printed `ok_marker`.
fn run_python(script: &str, ok_marker: &str, what: &str) {
    let out = std::process::Command::new("/usr/bin/python3")
        .args(["-c", script])
        .output()
        .expect("run /usr/bin/python3 (install python3 and python3-vtk9)");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    println!("{stdout}{stderr}");
    assert!(
        out.status.success() && stdout.contains(ok_marker),
        "{what}:\n{stdout}\n{stderr}"
    );
}

#[test]
fn near_wall_end_to_end_coarse() {
    let case = CaseConfig::near_wall(Resolution::coarse_test());
    assert!(case.expects_jet_down());
    check_case(case, true);
}

#[test]
fn free_field_end_to_end_coarse() {
    // in the unbounded liquid (default) buoyancy wins and the jet goes up, as in the experiment; in
    // the tank (`in_tank`) the free surface and the floor both push it down, just more than buoyancy
    // lifts it (CaseConfig::expects_jet_down)
    let case = CaseConfig::free_field(Resolution::coarse_test());
    assert!(!case.expects_jet_down() && case.in_tank().expects_jet_down());
    check_case(case, false);
}
