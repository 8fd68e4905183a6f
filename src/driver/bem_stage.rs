//! Stage 2 of the pipeline: the bubble pulsation by the axisymmetric BEM (seed §2.2, §3.3), in SI
//! units, from a start surface (the SPH → BEM hand-off, or a gas sphere) until the jet detector
//! fires or a time limit.
//!
//! * [`run_bem_stage`] takes a [`BemStart`] (meridian, surface potential, gas pressure, in SI) and a
//!   [`BemStageConfig`], resamples the start surface to the configured node count (cubic splines in
//!   arclength, [`resample_meridian`]), makes the nondimensional problem through
//!   [`crate::bem::setup_si`] (the one SI ↔ nondimensional conversion, with the start volume's
//!   equivalent radius and the given gas pressure, so V_ref = the start volume and ε = p_gas/Δp), runs
//!   [`crate::bem::step`] and returns the [`BemStageResult`]: the SI history, R_max, the jet, and
//!   the [`BemFinal`] state that the BEM → SPH hand-off reads (surface, φ, ∂φ/∂n, φ_t, ∂φ_t/∂n and
//!   [`BemFinal::water_state`] for velocity and pressure anywhere in the water).
//! * [`potential_from_normal_velocity`]: the surface potential of a bubble whose wall moves with a
//!   given outward normal velocity (the Neumann problem; the SPH → BEM hand-off of the surface
//!   velocity, seed §2.3.1).
//!
//! Coordinates: meridian (r, z) [m], z up, origin at the charge centre (where the undisturbed
//! pressure is p∞ = p_atm + ρ g H), nodes from the top pole to the bottom pole, a rigid plate at
//! z = −`wall_standoff`.
//!
//! Output (when given a [`CaseDir`] and [`RunLog`]): a [`StageProgress`] bar over simulated time; the
//! surface every (t_max − t0)/frames as `.vtp` frames in `2_bem_pulsation/` — the meridian polyline
//! (`2_bem_pulsation_meridian.pvd`) and its surface of revolution (`2_bem_pulsation_surface.pvd`),
//! with point arrays `phi` [m²/s], `normal_velocity` (outward) [m/s] and `velocity` [m/s]; the history
//! `bem_history.csv` (t_ms, r_eq_m, z_top_m, z_bottom_m, w_top_mps, w_bottom_mps, z_centroid_m,
//! p_gas_pa, wall_gap_m, e_total_j); the plots `bem_radius.png` (R_eq(t)) and `bem_poles.png` (top and
//! bottom pole and centroid heights, the plate) with the reference lines of
//! [`BemStageConfig::references`]; log lines for the start, the scales and the end.

use std::prelude::rust_2021::*;

use rayon::prelude::*;

use crate::bem::spline::{spline_eval, spline_second_derivatives, spline_segment, End};
use crate::bem::surface::{build_surface, surface_scratch_len, Surface};
use crate::bem::{
    cylinder_boundary, field_workspace_len_for, flow_workspace_len_for, node_normal_derivative, node_velocities,
    phi_t_boundary, pressure_nd, refresh, setup_si, solve_neumann, solve_workspace_len_for, step, workspace_len_for,
    BemParams, BemScaling, BubbleState, Cylinder, FieldEvaluator, SiBubbleParams, Wall, WaterFlow,
};
use crate::coupling::handoff::{handoff_lattice, handoff_workspace_len_for, HandoffPoint};
use crate::coupling::lattice::{lattice_dims, MeridianBox};
use crate::driver::bem_free_surface::{check_config, run_companion, FreeSurfaceRun};
use crate::driver::cases::{Ambient, CaseConfig};
use crate::driver::error::{InStage, RunError, RunResult};
use crate::driver::output::vtk::to_xyz;
use crate::driver::output::{
    CaseDir, FrameSeries, History, LinePlot, RunLog, StageProgress, SurfaceOfRevolution, VtpWriter,
};
use crate::error::Error;
use crate::math::PI;

const STAGE: &str = "stage 2 (BEM pulsation)";
const HANDOFF_LATTICE: &str = "hand-off BEM -> SPH";

/// The start of stage 2, in SI.
#[derive(Debug, Clone, PartialEq)]
pub struct BemStart {
    /// Time [s] (the hand-off time; 0 for a bubble started by hand).
    pub t0: f64,
    /// Meridian radii r [m], top pole → bottom pole (r = 0 at both ends).
    pub r: Vec<f64>,
    /// Meridian heights z [m], z up, origin at the charge centre.
    pub z: Vec<f64>,
    /// Velocity potential on the surface [m²/s] (0 for a bubble at rest; see
    /// [`potential_from_normal_velocity`]).
    pub phi: Vec<f64>,
    /// Gas pressure at this volume [Pa].
    pub p_gas: f64,
}

impl BemStart {
    /// A sphere of radius `radius` [m] centred at the charge centre with `n` nodes, gas pressure
    /// `p_gas` [Pa] and uniform outward wall speed `r_dot` [m/s] (φ = −R Ṙ, the potential of a
    /// pulsating sphere in free field).
    pub fn sphere(radius: f64, p_gas: f64, r_dot: f64, n: usize) -> Self {
        let m = n.max(2) - 1;
        let th = |i: usize| PI * i as f64 / m as f64;
        let mut r: Vec<f64> = (0..=m).map(|i| radius * th(i).sin()).collect();
        r[0] = 0.0;
        r[m] = 0.0;
        BemStart {
            t0: 0.0,
            r,
            z: (0..=m).map(|i| radius * th(i).cos()).collect(),
            phi: vec![-radius * r_dot; m + 1],
            p_gas,
        }
    }

    /// The seed's bubble started by hand ([`SeedGasSphere`]) with `n` nodes, at rest; expand it with
    /// λ = γ = 1.25 ([`BemStageConfig::lambda`]).
    pub fn seed_gas_sphere(n: usize) -> Self {
        let s = SeedGasSphere::new();
        Self::sphere(s.radius, s.p_gas, 0.0, n)
    }
}

/// The seed's hand-started bubble (`examples/bubble.rs`, docs/physics.md §0): a gas sphere at rest
/// with the volume of the 15 mm × 15 mm charge column (2.651 cm³) and the seed eq. 15 pressure of its
/// 4 g, P_g = k (W/V)^γ (`AdiabaticGasParams::SEED_BUBBLE`, W/V = 1509 kg/m³). One source for the
/// stage-2 runs, the nondimensional BEM tests (ε = P_g / Δp) and the 3-D bubble.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeedGasSphere {
    /// Volume of the charge column [m³].
    pub volume: f64,
    /// Radius of the sphere of that volume [m].
    pub radius: f64,
    /// Gas pressure at that volume [Pa].
    pub p_gas: f64,
}

impl SeedGasSphere {
    /// The seed's values (see the type).
    pub fn new() -> Self {
        let volume = PI * 0.0075 * 0.0075 * 0.015;
        let gas = crate::eos::AdiabaticGasParams::SEED_BUBBLE;
        SeedGasSphere {
            volume,
            radius: (3.0 * volume / (4.0 * PI)).cbrt(),
            p_gas: gas.k * (0.004 / volume).powf(gas.gamma),
        }
    }
}

impl Default for SeedGasSphere {
    fn default() -> Self {
        Self::new()
    }
}

/// Reference values drawn on the plots (they do not change the run).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BemReferences {
    /// Horizontal lines on the radius plot [m] with their labels (e.g. the experimental R_max).
    pub radius: Vec<(f64, String)>,
    /// Vertical lines on both plots [s] with their labels (e.g. the seed's jet time).
    pub times: Vec<(f64, String)>,
}

/// Configuration of stage 2.
#[derive(Debug, Clone, PartialEq)]
pub struct BemStageConfig {
    /// Ambient water (density, p_atm, depth of the charge centre, g, vapour pressure).
    pub ambient: Ambient,
    /// Distance from the charge centre down to a rigid plate [m] (None: free field).
    pub wall_standoff: Option<f64>,
    /// Height of the (linearised) free surface above the charge centre [m] (None: none;
    /// [`crate::bem::Wall::Tank`]).
    pub free_surface_height: Option<f64>,
    /// Distance from the charge centre down to a rigid tank floor [m] (None: none; behind a
    /// nearer plate it has no effect and is dropped).
    pub floor_depth: Option<f64>,
    /// Radius of the tank's side wall, a rigid cylinder around the axis from the rigid plane (floor
    /// or plate) up to the free surface [m] (None: none; needs both planes;
    /// [`crate::bem::cylinder`]).
    pub side_wall_radius: Option<f64>,
    /// Nodes on the side wall's generator ([`BemParams::cylinder_nodes`]).
    pub side_wall_nodes: usize,
    /// Polytropic exponent λ of the bubble gas [-] (seed eq. 15: 1.25).
    pub lambda: f64,
    /// Number of BEM nodes on the meridian (the start surface is resampled to it).
    pub n_nodes: usize,
    /// Stop at this time even without a jet [s] (same clock as [`BemStart::t0`]).
    pub t_max: f64,
    /// Number of VTK frames over [t0, t_max] (0: none; the last state is always written).
    pub frames: usize,
    /// Segments around the axis of the VTK surface of revolution.
    pub n_theta: usize,
    /// Potential increment Δφ of the time-step rule [-] (nondimensional, see [`BemParams::dphi`]).
    pub dphi: f64,
    /// Largest time step [-] (nondimensional).
    pub dt_max: f64,
    /// Smoothing every this many steps (0: never).
    pub smooth_every: u32,
    /// Redistribution to equal arclength every this many steps (0: never).
    pub redistribute_every: u32,
    /// Jet detector distance between the poles [-] (in units of the length scale R_max).
    pub jet_distance: f64,
    /// Smallest admissible node–wall gap [-] (in units of R_max; below it the run stops).
    pub film_gap: f64,
    /// Largest admissible relative energy error of the run [-] ([`BemParams::energy_tol`]; 0: no
    /// check); beyond it the run stops with [`Error::BemUnresolved`].
    pub energy_tol: f64,
    /// Smallest admissible time step [-] (nondimensional, [`BemParams::dt_min`]; 0: no check).
    pub dt_min: f64,
    /// Lines drawn on the plots.
    pub references: BemReferences,
    /// Meridian points (r, z) [m] where the water pressure p = p∞ − ρ (φ_t + ½|∇φ|² + g z) is
    /// recorded at every sample of the history ([`BemStageResult::field_pressure`]); a point inside
    /// the bubble records the gas pressure, one beyond the plate NaN. Empty: none.
    pub field_points: Vec<[f64; 2]>,
    /// Also run the start below the fully nonlinear free surface, side by side
    /// ([`crate::driver::bem_free_surface`]; needs [`free_surface_height`](Self::free_surface_height),
    /// refused with the side walls): its results in [`BemStageResult::free_surface`], the surface
    /// in `2_bem_free_surface.pvd`, its spike on `bem_poles.png`. The hand-off keeps the main run's
    /// linearised surface.
    pub nonlinear_surface: bool,
    /// Free-surface nodes of that run (from its truncation radius to the axis).
    pub free_surface_nodes: usize,
}

impl BemStageConfig {
    /// Defaults for the seed's bubble: λ = 1.25, t_max = 0.1 s, 40 frames, 48 segments, Δφ = 0.01,
    /// Δt ≤ 0.005, smoothing every 2 and redistribution every 4 steps, jet distance 0.05, film gap
    /// 10⁻⁴, energy tolerance 0.1 and time-step floor 10⁻⁷ (a resolved seed bubble keeps its energy
    /// error near 10⁻² and its step above 10⁻⁵ after the first steps; tests/bem_unresolved.rs) (the numerics of `examples/bubble.rs`, with which the seed's near-wall bubble reaches
    /// the jet at 65 and 97 nodes).
    pub fn new(ambient: Ambient, wall_standoff: Option<f64>, n_nodes: usize) -> Self {
        BemStageConfig {
            ambient,
            wall_standoff,
            free_surface_height: None,
            floor_depth: None,
            side_wall_radius: None,
            side_wall_nodes: 25,
            lambda: 1.25,
            n_nodes,
            t_max: 0.1,
            frames: 40,
            n_theta: 48,
            dphi: 0.01,
            dt_max: 0.005,
            smooth_every: 2,
            redistribute_every: 4,
            jet_distance: 0.05,
            film_gap: 1e-4,
            energy_tol: 0.1,
            dt_min: 1e-7,
            references: BemReferences::default(),
            field_points: Vec::new(),
            nonlinear_surface: false,
            free_surface_nodes: 41,
        }
    }

    /// Distance from the charge centre down to the rigid plane the BEM images: the plate, or the
    /// tank floor where there is no nearer plate [m] (None: none).
    pub fn rigid_depth(&self) -> Option<f64> {
        match (self.wall_standoff, self.floor_depth) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    /// The planes of the run in SI (heights in m from the charge centre), for the hand-off's
    /// Neumann problem ([`potential_from_normal_velocity_in`]).
    pub fn wall_si(&self) -> Wall {
        let rigid = self.rigid_depth().map(|d| -d);
        match (self.free_surface_height, rigid) {
            (Some(h), rigid) => Wall::Tank {
                rigid,
                surface: h,
                cylinder: self.side_wall_radius.map(|radius| Cylinder {
                    radius,
                    nodes: self.side_wall_nodes,
                }),
            },
            (None, Some(w)) => Wall::Plane(w),
            (None, None) => Wall::None,
        }
    }

    /// The configuration for one of the seed's cases (with its tank, [`CaseConfig::tank`]): its ambient, plate, node count
    /// (`resolution.bem_nodes`) and frame count, and as plot references the experimental and the
    /// seed's R_max and the seed's jet window ([`CaseConfig::references`]); numerics as
    /// [`BemStageConfig::new`].
    pub fn for_case(case: &CaseConfig) -> Self {
        let refs = case.references;
        let mut cfg = Self::new(case.ambient, case.wall_standoff, case.resolution.bem_nodes);
        cfg.frames = case.resolution.frames;
        if let Some(t) = case.tank {
            cfg.free_surface_height = t.free_surface.then_some(case.ambient.depth);
            cfg.floor_depth = t.floor_depth;
            cfg.side_wall_radius = t.side_wall_radius;
            cfg.nonlinear_surface = t.nonlinear_surface;
        }
        cfg.references.radius = vec![
            (refs.r_max_exp, format!("experiment R_max = {} m", refs.r_max_exp)),
            (refs.r_max_seed, format!("seed BEM R_max = {} m", refs.r_max_seed)),
        ];
        cfg.references.times = vec![
            (refs.t_jet_seed.0, format!("seed jet {:.2} ms", refs.t_jet_seed.0 * 1e3)),
            (refs.t_jet_seed.1, format!("seed jet {:.2} ms", refs.t_jet_seed.1 * 1e3)),
        ];
        cfg
    }
}

/// One sample of the stage-2 history, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BemSample {
    /// Time [s].
    pub t: f64,
    /// Equivalent radius (3V/4π)^{1/3} [m].
    pub r_eq: f64,
    /// Bubble volume [m³].
    pub volume: f64,
    /// Height of the top pole [m].
    pub z_top: f64,
    /// Height of the bottom pole [m].
    pub z_bottom: f64,
    /// Vertical velocity of the top pole [m/s].
    pub w_top: f64,
    /// Vertical velocity of the bottom pole [m/s].
    pub w_bottom: f64,
    /// Height of the centroid [m].
    pub z_centroid: f64,
    /// Gas pressure [Pa].
    pub p_gas: f64,
    /// Smallest node–plate gap [m] (NaN in free field).
    pub wall_gap: f64,
    /// Kinetic energy of the water + potential energy (work against p∞ and gravity) + gas internal
    /// energy [J] (constant in exact potential flow).
    pub e_total: f64,
}

/// What stage 2 hands on.
#[derive(Debug, Clone)]
pub struct BemStageResult {
    /// One sample per step (and the start).
    pub history: Vec<BemSample>,
    /// Largest equivalent radius [m].
    pub r_max: f64,
    /// Time of the largest equivalent radius [s].
    pub t_r_max: f64,
    /// Time at which the jet detector fired [s].
    pub t_jet: Option<f64>,
    /// Speed of the jet tip when it fired [m/s].
    pub jet_speed: Option<f64>,
    /// Jet direction: −1 downward (from the top pole, toward a plate below), +1 upward, 0 no jet.
    pub jet_direction: i32,
    /// Largest pole speed seen [m/s].
    pub peak_pole_speed: f64,
    /// Smallest node–plate gap over the run [m] (NaN in free field).
    pub min_wall_gap: f64,
    /// Why the run ended ("jet detector fired", "time limit", or "stopped: " and the error).
    pub end_reason: String,
    /// The error that stopped the run early (the final state is then the last good one).
    pub error: Option<Error>,
    /// Steps taken.
    pub steps: u64,
    /// Wall-clock time [s].
    pub wall_time: f64,
    /// The last state.
    pub final_state: BemFinal,
    /// Pressure [Pa] at each of [`BemStageConfig::field_points`], one row per sample of
    /// [`history`](Self::history) (the same times).
    pub field_pressure: Vec<Vec<f64>>,
    /// The side-by-side run below the nonlinear free surface ([`BemStageConfig::nonlinear_surface`]).
    pub free_surface: Option<FreeSurfaceRun>,
}

/// The last state of stage 2: the surface and both boundary problems (φ and φ_t), in SI, with the
/// nondimensional data and scales that [`BemFinal::water_state`] evaluates.
#[derive(Debug, Clone)]
pub struct BemFinal {
    /// Time [s].
    pub t: f64,
    /// Meridian radii [m], top → bottom.
    pub r: Vec<f64>,
    /// Meridian heights [m].
    pub z: Vec<f64>,
    /// Surface potential φ [m²/s].
    pub phi: Vec<f64>,
    /// ∂φ/∂n with n into the bubble [m/s] (minus the outward normal velocity of the wall).
    pub dphi_dn: Vec<f64>,
    /// φ_t = ∂φ/∂t on the surface [m²/s²] (Bernoulli: 1 − ½|∇φ|² − p_g − δ²z in scaled units).
    pub phi_t: Vec<f64>,
    /// ∂φ_t/∂n, n into the bubble [m/s²] (the second boundary problem, docs/physics.md §7).
    pub dphi_t_dn: Vec<f64>,
    /// Node velocity (u_r, u_z) [m/s].
    pub velocity: Vec<[f64; 2]>,
    /// Bubble volume [m³].
    pub volume: f64,
    /// Gas pressure [Pa].
    pub p_gas: f64,
    /// Nondimensional parameters of the run.
    pub params: BemParams,
    /// The scales.
    pub scaling: BemScaling,
    pub(crate) nd: NdState,
}

/// The nondimensional surface state (r, z, φ, ∂φ/∂n, φ_t, ∂φ_t/∂n) that the field evaluator reads
/// (crate-visible for the hand-off file, [`crate::driver::bem_handoff`]).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct NdState {
    pub(crate) r: Vec<f64>,
    pub(crate) z: Vec<f64>,
    pub(crate) phi: Vec<f64>,
    pub(crate) q: Vec<f64>,
    pub(crate) phit: Vec<f64>,
    pub(crate) qt: Vec<f64>,
    /// φ and φ_t on the tank's cylinder (empty without one).
    pub(crate) phic: Vec<f64>,
    pub(crate) phitc: Vec<f64>,
}

/// Water state at one point, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaterSample {
    /// Velocity potential φ [m²/s].
    pub phi: f64,
    /// ∂φ/∂t [m²/s²].
    pub phi_t: f64,
    /// Velocity ∇φ = (u_r, u_z) [m/s].
    pub velocity: [f64; 2],
    /// Pressure p = p∞ − ρ (φ_t + ½|∇φ|² + g z) [Pa].
    pub pressure: f64,
}

impl BemFinal {
    /// Water state at meridian points (r, z) [m] (r ≥ 0): velocity ∇φ [m/s], pressure
    /// p = p∞ − ρ (φ_t + ½|∇φ|² + g z) [Pa], φ and φ_t, by Green's representation formula of both
    /// boundary problems (see [`FieldEvaluator::evaluate`]). An error for a point inside the bubble
    /// or beyond the plate. Parallel over the points (rayon), deterministic: each point's value does
    /// not depend on the others or on the thread count.
    pub fn water_state(&self, points: &[[f64; 2]]) -> RunResult<Vec<WaterSample>> {
        self.water_state_or_inside(points)?
            .into_iter()
            .map(|s| {
                s.ok_or(RunError::Physics {
                    stage: STAGE,
                    source: Error::OutOfRange {
                        what: "field point inside the bubble (solid angle / 4 pi)",
                        value: 1.0,
                        min: 0.0,
                        max: 0.5,
                    },
                })
            })
            .collect()
    }

    /// Like [`water_state`](Self::water_state), but a point that the representation formula finds
    /// inside the bubble (solid angle of the bubble seen from it ≈ 4π: the spline surface, not the
    /// polygon of the nodes, decides) gives `None` instead of an error. The BEM → SPH lattice uses
    /// it to classify the points next to the surface consistently with the BEM.
    pub fn water_state_or_inside(&self, points: &[[f64; 2]]) -> RunResult<Vec<Option<WaterSample>>> {
        let nd = &self.nd;
        let n = nd.r.len();
        let wall = self.params.wall();
        let mut ws = vec![0.0; field_workspace_len_for(n, wall)];
        let fe = FieldEvaluator::new(&nd.r, &nd.z, wall, &mut ws).in_stage(STAGE)?;
        // the φ data of the representation formula: the bubble's nodes, then the cylinder's
        let phi: Vec<f64> = nd.phi.iter().chain(&nd.phic).copied().collect();
        let phit: Vec<f64> = nd.phit.iter().chain(&nd.phitc).copied().collect();
        let sc = self.scaling;
        let p = self.params;
        points
            .par_iter()
            .map(|pt| {
                let (r0, z0) = (pt[0] / sc.length, pt[1] / sc.length);
                match fe.evaluate(&phi, &nd.q, &phit, &nd.qt, r0, z0) {
                    Ok(v) => {
                        let pn = pressure_nd(&p, v.phi_t, v.u_r * v.u_r + v.u_z * v.u_z, z0);
                        Ok(Some(WaterSample {
                            phi: v.phi * sc.potential(),
                            phi_t: v.phi_t * sc.velocity * sc.velocity,
                            velocity: [v.u_r * sc.velocity, v.u_z * sc.velocity],
                            pressure: sc.pressure_si(pn),
                        }))
                    }
                    Err(Error::OutOfRange { what, .. }) if what.starts_with("field point inside the bubble") => {
                        Ok(None)
                    }
                    Err(e) => Err(e).in_stage(STAGE),
                }
            })
            .collect()
    }

    /// The BEM → SPH hand-off lattice of box `b` [m] and spacing `dx` [m] (row-major in z then r)
    /// and its number of gas points, from this state by the core's
    /// [`crate::coupling::handoff::handoff_lattice`].
    pub fn handoff_lattice(&self, b: &MeridianBox, dx: f64) -> RunResult<(Vec<HandoffPoint>, usize)> {
        let nd = &self.nd;
        let (ni, nj) = lattice_dims(b, dx).in_stage(HANDOFF_LATTICE)?;
        let mut out = vec![HandoffPoint::default(); ni * nj];
        let mut ws = vec![0.0; handoff_workspace_len_for(&self.params, nd.r.len(), ni * nj)];
        let n_gas = handoff_lattice(
            &self.params,
            &self.scaling,
            &nd.r,
            &nd.z,
            &nd.phi,
            &self.velocity,
            b,
            dx,
            &mut out,
            &mut ws,
        )
        .in_stage(HANDOFF_LATTICE)?;
        Ok((out, n_gas))
    }

    /// Surface nodes (r, z) [m].
    pub fn nodes(&self) -> Vec<[f64; 2]> {
        self.r.iter().zip(&self.z).map(|(&r, &z)| [r, z]).collect()
    }

    /// Outward normal velocity of the bubble wall at the nodes [m/s].
    pub fn normal_velocity(&self) -> Vec<f64> {
        self.dphi_dn.iter().map(|q| -q).collect()
    }
}

/// Resamples a meridian (r, z) with values `phi` to `n` nodes equally spaced in arclength, along
/// cubic splines in arclength (r odd, z and φ even about the poles, as in the BEM surface).
pub fn resample_meridian(r: &[f64], z: &[f64], phi: &[f64], n: usize) -> crate::Result<(Vec<f64>, Vec<f64>, Vec<f64>)> {
    let m = r.len();
    if z.len() != m || phi.len() != m {
        return Err(Error::LengthMismatch {
            what: "start surface arrays r, z, phi",
            expected: m,
            got: z.len().min(phi.len()),
        });
    }
    if n < 5 {
        return Err(Error::OutOfRange {
            what: "number of BEM nodes",
            value: n as f64,
            min: 5.0,
            max: f64::INFINITY,
        });
    }
    let (mut s, mut mr, mut mz, mut mp) = (vec![0.0; m], vec![0.0; m], vec![0.0; m], vec![0.0; m]);
    let mut scratch = vec![0.0; surface_scratch_len(m).max(2 * m)];
    build_surface(r, z, &mut s, &mut mr, &mut mz, &mut scratch)?;
    spline_second_derivatives(&s, phi, End::Clamped(0.0), End::Clamped(0.0), &mut mp, &mut scratch)?;
    let total = s[m - 1];
    let (mut nr, mut nz, mut np) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for k in 0..n {
        let x = total * k as f64 / (n - 1) as f64;
        let j = spline_segment(&s, x);
        let u = x - s[j];
        nr[k] = spline_eval(&s, r, &mr, j, u).0;
        nz[k] = spline_eval(&s, z, &mz, j, u).0;
        np[k] = spline_eval(&s, phi, &mp, j, u).0;
    }
    nr[0] = 0.0;
    nr[n - 1] = 0.0;
    (nz[0], np[0], nz[n - 1], np[n - 1]) = (z[0], phi[0], z[m - 1], phi[m - 1]);
    Ok((nr, nz, np))
}

fn check_meridian(r: &[f64], z: &[f64]) -> crate::Result<()> {
    let m = r.len();
    if m < 5 || z.len() != m {
        return Err(Error::LengthMismatch {
            what: "meridian r, z (at least 5 nodes, equal lengths)",
            expected: m.max(5),
            got: z.len().min(m),
        });
    }
    let size = r.iter().chain(z.iter()).fold(0.0f64, |a, v| a.max(v.abs()));
    for i in 0..m {
        if !(r[i].is_finite() && z[i].is_finite()) {
            return Err(Error::NonFinite { what: "meridian node" });
        }
        if r[i] < 0.0 {
            return Err(Error::NonPositive {
                what: "meridian radius",
                value: r[i],
            });
        }
    }
    if r[0] > 1e-9 * size || r[m - 1] > 1e-9 * size {
        return Err(Error::InvalidParameter {
            what: "the meridian must start and end on the axis (r = 0)",
        });
    }
    if z[0] <= z[m - 1] {
        return Err(Error::InvalidParameter {
            what: "the meridian must run from the top pole down to the bottom pole",
        });
    }
    Ok(())
}

/// φ on the surface [m²/s] from the outward normal velocity of the bubble wall `un_outward` [m/s] at
/// the nodes (r, z) [m] (top → bottom, origin at the charge centre), with a rigid plate
/// `wall_standoff` [m] below the origin: the Neumann problem (ζ + H) φ = G ∂φ/∂n with ∂φ/∂n =
/// −`un_outward` (normal into the bubble) by [`solve_neumann`]. The equation is homogeneous in the
/// length scale, so it is solved directly in SI.
pub fn potential_from_normal_velocity(
    r: &[f64],
    z: &[f64],
    wall_standoff: Option<f64>,
    un_outward: &[f64],
) -> RunResult<Vec<f64>> {
    let wall = match wall_standoff {
        Some(d) => Wall::Plane(-d),
        None => Wall::None,
    };
    potential_from_normal_velocity_in(r, z, wall, un_outward)
}

/// [`potential_from_normal_velocity`] with any planes `wall` in SI (e.g. the tank's,
/// [`BemStageConfig::wall_si`]).
pub fn potential_from_normal_velocity_in(r: &[f64], z: &[f64], wall: Wall, un_outward: &[f64]) -> RunResult<Vec<f64>> {
    const HANDOFF: &str = "potential from normal velocity";
    check_meridian(r, z).in_stage(HANDOFF)?;
    let n = r.len();
    if un_outward.len() != n {
        return Err(RunError::Physics {
            stage: HANDOFF,
            source: Error::LengthMismatch {
                what: "un_outward",
                expected: n,
                got: un_outward.len(),
            },
        });
    }
    let q: Vec<f64> = un_outward.iter().map(|u| -u).collect();
    let mut r0 = r.to_vec();
    r0[0] = 0.0;
    r0[n - 1] = 0.0;
    let mut phi = vec![0.0; n];
    let mut ws = vec![0.0; solve_workspace_len_for(n, wall)];
    solve_neumann(&r0, z, wall, &q, &mut phi, &mut ws).in_stage(HANDOFF)?;
    Ok(phi)
}

/// Volume of the meridian's surface of revolution [same unit³].
fn meridian_volume(r: &[f64], z: &[f64]) -> crate::Result<f64> {
    let n = r.len();
    let (mut s, mut mr, mut mz) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut scratch = vec![0.0; surface_scratch_len(n)];
    build_surface(r, z, &mut s, &mut mr, &mut mz, &mut scratch)?;
    let surf = Surface {
        r,
        z,
        s: &s,
        mr: &mr,
        mz: &mz,
    };
    Ok(surf.volume_moment().0)
}

struct Outputs<'a> {
    log: &'a RunLog,
    meridian: FrameSeries,
    surface: FrameSeries,
    history: History,
    progress: StageProgress,
    n_theta: usize,
}

/// The SI state of the nodes: (r, z, φ) [m, m, m²/s], outward normal velocity [m/s], node
/// velocity [m/s].
type SiNodes = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<[f64; 2]>);

impl Outputs<'_> {
    fn frame(&mut self, t: f64, nodes: &SiNodes) -> RunResult<()> {
        let (r, z, phi, un, vel) = (&nodes.0, &nodes.1, &nodes.2, &nodes.3, &nodes.4);
        let rz: Vec<[f64; 2]> = r.iter().zip(z).map(|(&a, &b)| [a, b]).collect();
        self.meridian.write_vtp(
            t,
            VtpWriter::polyline(to_xyz(&rz))
                .scalar("phi", phi.to_vec())
                .scalar("normal_velocity", un.to_vec())
                .vector("velocity", to_xyz(vel))
                .time(t),
        )?;
        let s = SurfaceOfRevolution::new(&rz, self.n_theta)?;
        let w = s
            .writer()
            .scalar("phi", s.scalar(phi)?)
            .scalar("normal_velocity", s.scalar(un)?)
            .vector("velocity", s.vector(vel)?)
            .time(t);
        self.surface.write_vtp(t, w)?;
        Ok(())
    }
}

/// The SI state of the current nodes: (r, z, φ) [m, m, m²/s], outward normal velocity [m/s] and
/// node velocity [m/s].
fn si_nodes(sc: &BemScaling, st: &BubbleState, ws: &[f64], r: &[f64], z: &[f64], phi: &[f64]) -> RunResult<SiNodes> {
    let n = r.len();
    let mut q = vec![0.0; n];
    node_normal_derivative(st, ws, &mut q).in_stage(STAGE)?;
    let (mut ur, mut uz, mut dp) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    node_velocities(st, ws, &mut ur, &mut uz, &mut dp).in_stage(STAGE)?;
    let l = sc.length;
    Ok((
        r.iter().map(|v| v * l).collect(),
        z.iter().map(|v| v * l).collect(),
        phi.iter().map(|v| v * sc.potential()).collect(),
        q.iter().map(|v| -v * sc.velocity).collect(),
        ur.iter()
            .zip(&uz)
            .map(|(a, b)| [a * sc.velocity, b * sc.velocity])
            .collect(),
    ))
}

/// Water pressure [Pa] of the state (r, z, φ) at the SI points `pts` through the core's
/// [`WaterFlow`]: the gas pressure for a point inside the bubble, NaN for one beyond the plate or
/// where the evaluation fails (the stage goes on; the record says so by the NaN).
fn pressures_at(
    p: &BemParams,
    sc: &BemScaling,
    r: &[f64],
    z: &[f64],
    phi: &[f64],
    pts: &[[f64; 2]],
    ws: &mut [f64],
) -> Vec<f64> {
    let Ok(flow) = WaterFlow::new(p, sc, r, z, phi, ws) else {
        return vec![f64::NAN; pts.len()];
    };
    pts.iter()
        .map(|x| match flow.at(x[0], x[1]) {
            Ok(v) => v.pressure,
            Err(Error::OutOfRange { what, .. }) if what.starts_with("field point inside the bubble") => {
                flow.gas_pressure()
            }
            Err(_) => f64::NAN,
        })
        .collect()
}

fn sample(sc: &BemScaling, t0: f64, st: &BubbleState) -> BemSample {
    let d = &st.diag;
    let l = sc.length;
    BemSample {
        t: t0 + d.t * sc.time,
        r_eq: d.r_eq * l,
        volume: d.volume * l * l * l,
        z_top: d.z_top * l,
        z_bottom: d.z_bottom * l,
        w_top: d.w_top * sc.velocity,
        w_bottom: d.w_bottom * sc.velocity,
        z_centroid: d.z_centroid * l,
        p_gas: d.p_gas * sc.pressure,
        wall_gap: if d.wall_gap.is_finite() {
            d.wall_gap * l
        } else {
            f64::NAN
        },
        e_total: d.e_total * sc.energy(),
    }
}

/// The nondimensional problem of a stage-2 run: parameters, scales, start nodes.
pub(crate) struct NdStart {
    pub(crate) p: BemParams,
    pub(crate) sc: BemScaling,
    pub(crate) r: Vec<f64>,
    pub(crate) z: Vec<f64>,
    pub(crate) phi: Vec<f64>,
    v0: f64,
    r_init: f64,
}

fn check_start(cfg: &BemStageConfig, start: &BemStart) -> RunResult<()> {
    check_meridian(&start.r, &start.z).in_stage(STAGE)?;
    if start.phi.len() != start.r.len() {
        return Err(RunError::Physics {
            stage: STAGE,
            source: Error::LengthMismatch {
                what: "start phi",
                expected: start.r.len(),
                got: start.phi.len(),
            },
        });
    }
    crate::error::finite(start.t0, "t0").in_stage(STAGE)?;
    crate::error::finite(cfg.t_max, "t_max").in_stage(STAGE)?;
    if start.phi.iter().any(|v| !v.is_finite()) {
        return Err(RunError::Physics {
            stage: STAGE,
            source: Error::NonFinite { what: "start phi" },
        });
    }
    Ok(())
}

/// Resamples the start surface, makes the nondimensional problem ([`setup_si`]) and applies the
/// numerics of `cfg`.
fn nd_start(cfg: &BemStageConfig, start: &BemStart) -> RunResult<NdStart> {
    check_start(cfg, start)?;
    let (r_si, z_si, phi_si) = resample_meridian(&start.r, &start.z, &start.phi, cfg.n_nodes).in_stage(STAGE)?;
    let v0 = meridian_volume(&r_si, &z_si).in_stage(STAGE)?;
    crate::error::positive(v0, "start volume").in_stage(STAGE)?;
    let r_init = (3.0 * v0 / (4.0 * PI)).cbrt();
    let amb = &cfg.ambient;
    let si = SiBubbleParams {
        rho: amb.rho,
        p_atm: amb.p_atm,
        gravity: amb.g,
        depth: amb.depth,
        p_vapour: amb.p_vapour,
        r_init,
        p_gas_init: start.p_gas,
        lambda: cfg.lambda,
        wall_distance: cfg.rigid_depth().unwrap_or(0.0),
        has_wall: cfg.rigid_depth().is_some() as u32,
        reserved: 0,
    };
    let setup = setup_si(&si).in_stage(STAGE)?;
    let sc = setup.scaling;
    let mut p = setup.params;
    if let Some(h) = cfg.free_surface_height {
        p.has_surface = 1;
        p.surface_z = h / sc.length;
    }
    if let Some(a) = cfg.side_wall_radius {
        p.cylinder_radius = a / sc.length;
        p.cylinder_nodes = u32::try_from(cfg.side_wall_nodes).unwrap_or(u32::MAX);
    }
    // V_ref = the resampled start volume exactly (setup_si's sphere of radius r_init has it)
    p.v_ref = v0 / (sc.length * sc.length * sc.length);
    p.dphi = cfg.dphi;
    p.dt_max = cfg.dt_max;
    p.smooth_every = cfg.smooth_every;
    p.redistribute_every = cfg.redistribute_every;
    p.jet_distance = cfg.jet_distance;
    p.film_gap = cfg.film_gap;
    p.energy_tol = cfg.energy_tol;
    p.dt_min = cfg.dt_min;
    p.validate().in_stage(STAGE)?;
    let l = sc.length;
    Ok(NdStart {
        p,
        sc,
        r: r_si.iter().map(|v| v / l).collect(),
        z: z_si.iter().map(|v| v / l).collect(),
        phi: phi_si.iter().map(|v| v / sc.potential()).collect(),
        v0,
        r_init,
    })
}

impl<'a> Outputs<'a> {
    /// Logs the start and opens the frame series and the history of a run.
    fn open(cfg: &BemStageConfig, start: &BemStart, nd: &NdStart, case: &CaseDir, log: &'a RunLog) -> RunResult<Self> {
        let (p, sc) = (&nd.p, &nd.sc);
        log.log(
            STAGE,
            format_args!(
                "start t = {:.4} ms: {} nodes (from {}), V0 = {:.4e} m³ (R_eq {:.4} m), p_gas = {:.4e} Pa, \
                 scales R_max = {:.4} m, T = {:.4} ms, eps = {:.2}, lambda = {}, delta = {:.4}, gamma = {}, \
                 planes {:?} (nondimensional)",
                start.t0 * 1e3,
                cfg.n_nodes,
                start.r.len(),
                nd.v0,
                nd.r_init,
                start.p_gas,
                sc.length,
                sc.time * 1e3,
                p.epsilon,
                p.lambda,
                p.delta,
                cfg.wall_standoff
                    .map_or("free field".to_string(), |d| format!("{:.4}", d / sc.length)),
                p.wall(),
            ),
        )?;
        Ok(Outputs {
            log,
            meridian: FrameSeries::with_prefix(case.path(), "2_bem_pulsation", "meridian")?,
            surface: FrameSeries::with_prefix(case.path(), "2_bem_pulsation", "surface")?,
            history: History::create(
                case.file("bem_history.csv"),
                &[
                    "t_ms",
                    "r_eq_m",
                    "z_top_m",
                    "z_bottom_m",
                    "w_top_mps",
                    "w_bottom_mps",
                    "z_centroid_m",
                    "p_gas_pa",
                    "wall_gap_m",
                    "e_total_j",
                ],
            )?,
            progress: StageProgress::new("BEM pulsation", cfg.t_max),
            n_theta: cfg.n_theta.max(3),
        })
    }

    /// Records one sample: the history row, a frame when due (or `last`), the progress bar.
    fn record(&mut self, s: &BemSample, frame: Option<&SiNodes>) -> RunResult<()> {
        self.history.push(&[
            s.t * 1e3,
            s.r_eq,
            s.z_top,
            s.z_bottom,
            s.w_top,
            s.w_bottom,
            s.z_centroid,
            s.p_gas,
            s.wall_gap,
            s.e_total,
        ])?;
        if let Some(f) = frame {
            self.frame(s.t, f)?;
        }
        if s.wall_gap.is_finite() {
            self.progress
                .update(s.t, format_args!("R_eq {:.4} m, gap {:.2e} m", s.r_eq, s.wall_gap));
        } else {
            self.progress.update(s.t, format_args!("R_eq {:.4} m", s.r_eq));
        }
        Ok(())
    }
}

/// The nondimensional run: parameters, scales, state, nodes and workspace.
struct Marcher {
    p: BemParams,
    sc: BemScaling,
    st: BubbleState,
    r: Vec<f64>,
    z: Vec<f64>,
    phi: Vec<f64>,
    ws: Vec<f64>,
    t0: f64,
}

impl Marcher {
    fn si_nodes(&self) -> RunResult<SiNodes> {
        si_nodes(&self.sc, &self.st, &self.ws, &self.r, &self.z, &self.phi)
    }

    fn sample(&self) -> BemSample {
        sample(&self.sc, self.t0, &self.st)
    }
}

/// What the time loop of a run gathered.
struct March {
    history: Vec<BemSample>,
    r_max: f64,
    t_r_max: f64,
    min_gap: f64,
    end_reason: String,
    error: Option<Error>,
    field_pressure: Vec<Vec<f64>>,
}

/// When the progress bar expects the stage to end: `t_max` until the bubble is past its maximum,
/// then at the jet, estimated as t0 + 2.2 (t(R_max) − t0) (the collapse takes about as long as the
/// expansion, Rayleigh; the seed's cases jet at 1.96–2.0 t(R_max)), and `t_max` again once that is
/// passed. Only the bar's fraction and time left use it: the run still stops at the jet or `t_max`.
/// Without it the time left, taken at the recent rate over all of [t, t_max], reads hours during
/// the violent collapse, whose steps are short, although the jet is then milliseconds away.
fn expected_end(cfg: &BemStageConfig, t0: f64, res: &March, t: f64) -> f64 {
    let past_max = res.r_max > 0.0 && res.t_r_max > t0 && t > res.t_r_max + 0.05 * (res.t_r_max - t0);
    let jet = t0 + 2.2 * (res.t_r_max - t0);
    if past_max && t < jet && jet < cfg.t_max {
        jet
    } else {
        cfg.t_max
    }
}

/// The time loop: a sample (history, field pressures, frames) per step until the jet, `t_max` or
/// a failed step (whose error ends the run with the last good state, solved again).
fn march(cfg: &BemStageConfig, m: &mut Marcher, outs: &mut Option<Outputs<'_>>) -> RunResult<March> {
    let frame_dt = if cfg.frames > 0 && cfg.t_max > m.t0 {
        (cfg.t_max - m.t0) / cfg.frames as f64
    } else {
        f64::INFINITY
    };
    let mut next_frame = m.t0;
    let mut res = March {
        history: Vec::new(),
        r_max: 0.0,
        t_r_max: m.t0,
        min_gap: f64::NAN,
        end_reason: String::from("time limit"),
        error: None,
        field_pressure: Vec::new(),
    };
    let n = cfg.n_nodes;
    let mut flow_ws = vec![
        0.0;
        if cfg.field_points.is_empty() {
            0
        } else {
            flow_workspace_len_for(&m.p, n)
        }
    ];
    loop {
        let s = m.sample();
        if !cfg.field_points.is_empty() {
            res.field_pressure.push(pressures_at(
                &m.p,
                &m.sc,
                &m.r,
                &m.z,
                &m.phi,
                &cfg.field_points,
                &mut flow_ws,
            ));
        }
        if s.r_eq > res.r_max {
            (res.r_max, res.t_r_max) = (s.r_eq, s.t);
        }
        res.min_gap = res.min_gap.min(s.wall_gap);
        if let Some(o) = outs.as_mut() {
            o.progress.set_end(expected_end(cfg, m.t0, &res, s.t));
            let last = m.st.jet_fired != 0 || s.t >= cfg.t_max;
            let frame = if s.t >= next_frame || last {
                while next_frame <= s.t {
                    next_frame += frame_dt;
                }
                Some(m.si_nodes()?)
            } else {
                None
            };
            o.record(&s, frame.as_ref())?;
        }
        res.history.push(s);
        if m.st.jet_fired != 0 {
            res.end_reason = String::from("jet detector fired");
            break;
        }
        if s.t >= cfg.t_max {
            break;
        }
        if let Err(e) = step(&m.p, &mut m.st, &mut m.r, &mut m.z, &mut m.phi, &mut m.ws) {
            res.end_reason = format!("stopped: {e}");
            res.error = Some(e);
            // the nodes are those before the failed step; solve them again for the final state
            refresh(&m.p, &mut m.st, &m.r, &m.z, &m.phi, &mut m.ws).in_stage(STAGE)?;
            if let Some(o) = outs.as_mut() {
                o.frame(m.sample().t, &m.si_nodes()?)?;
            }
            break;
        }
    }
    Ok(res)
}

/// The last state with both boundary problems (φ and φ_t), in SI and nondimensional.
fn final_state(m: &mut Marcher) -> RunResult<BemFinal> {
    let n = m.r.len();
    let (fr, fz, fp, fun, fv) = m.si_nodes()?;
    let (mut q, mut phit, mut qt) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    phi_t_boundary(&m.p, &m.st, &m.r, &m.z, &m.phi, &mut m.ws, &mut q, &mut phit, &mut qt).in_stage(STAGE)?;
    let mc = m.p.cylinder_nodes as usize;
    let (mut phic, mut phitc) = (vec![0.0; mc], vec![0.0; mc]);
    if mc > 0 {
        cylinder_boundary(&m.p, &m.st, &mut m.ws, &mut phic, &mut phitc).in_stage(STAGE)?;
    }
    let (sc, l) = (m.sc, m.sc.length);
    let vs = sc.velocity;
    Ok(BemFinal {
        t: m.t0 + m.st.t * sc.time,
        r: fr,
        z: fz,
        phi: fp,
        dphi_dn: fun.iter().map(|u| -u).collect(),
        phi_t: phit.iter().map(|v| v * vs * vs).collect(),
        dphi_t_dn: qt.iter().map(|v| v * vs * vs / l).collect(),
        velocity: fv,
        volume: m.st.diag.volume * l * l * l,
        p_gas: m.st.diag.p_gas * sc.pressure,
        params: m.p,
        scaling: sc,
        nd: NdState {
            r: m.r.clone(),
            z: m.z.clone(),
            phi: m.phi.clone(),
            q,
            phit,
            qt,
            phic,
            phitc,
        },
    })
}

/// The log line at the end of a run.
fn end_message(res: &BemStageResult) -> String {
    format!(
        "{} at t = {:.3} ms after {} steps: R_max = {:.4} m at {:.2} ms, jet {}, min gap {}",
        res.end_reason,
        res.final_state.t * 1e3,
        res.steps,
        res.r_max,
        res.t_r_max * 1e3,
        match (res.t_jet, res.jet_speed) {
            (Some(t), Some(u)) => format!(
                "at {:.3} ms, {:.1} m/s, {}",
                t * 1e3,
                u,
                if res.jet_direction < 0 { "downward" } else { "upward" }
            ),
            _ => "none".to_string(),
        },
        if res.min_wall_gap.is_finite() {
            format!("{:.3e} m", res.min_wall_gap)
        } else {
            "- (free field)".to_string()
        }
    )
}

/// Runs stage 2 from `start` (see the [module documentation](self) for the set-up and the output).
/// Set-up errors (bad start surface, parameters) are returned as errors; a failure during the run
/// (e.g. the film between bubble and plate closing, or [`Error::BemUnresolved`] when the energy
/// error passes [`BemStageConfig::energy_tol`] or the step falls below [`BemStageConfig::dt_min`])
/// ends it early with the last good state, the reason in [`BemStageResult::end_reason`] and the
/// error in [`BemStageResult::error`]. A `t_max` at or before `t0` takes no step (the result then
/// describes the start state).
pub fn run_bem_stage(
    cfg: &BemStageConfig,
    start: &BemStart,
    out: Option<(&CaseDir, &RunLog)>,
) -> RunResult<BemStageResult> {
    let wall_clock = std::time::Instant::now();
    if cfg.nonlinear_surface {
        check_config(cfg)?;
    }
    let nd = nd_start(cfg, start)?;
    let mut outs = match out {
        Some((case, log)) => Some(Outputs::open(cfg, start, &nd, case, log)?),
        None => None,
    };
    let n = cfg.n_nodes;
    let nd_companion = NdStart {
        r: nd.r.clone(),
        z: nd.z.clone(),
        phi: nd.phi.clone(),
        ..nd
    };
    let mut m = Marcher {
        p: nd.p,
        sc: nd.sc,
        st: BubbleState::new(n),
        r: nd.r,
        z: nd.z,
        phi: nd.phi,
        ws: vec![0.0; workspace_len_for(&nd.p, n)],
        t0: start.t0,
    };
    refresh(&m.p, &mut m.st, &m.r, &m.z, &m.phi, &mut m.ws).in_stage(STAGE)?;
    let run = march(cfg, &mut m, &mut outs)?;
    let final_state = final_state(&mut m)?;
    let free_surface = if cfg.nonlinear_surface {
        Some(run_companion(cfg, &nd_companion, start.t0, out)?)
    } else {
        None
    };
    let (st, vs) = (m.st, m.sc.velocity);
    let jet = st.jet_fired != 0;
    let result = BemStageResult {
        r_max: run.r_max,
        t_r_max: run.t_r_max,
        t_jet: jet.then_some(start.t0 + st.t_jet * m.sc.time),
        jet_speed: jet.then_some(st.jet_speed * vs),
        jet_direction: if jet { st.jet_direction } else { 0 },
        peak_pole_speed: st.peak_pole_speed * vs,
        min_wall_gap: run.min_gap,
        end_reason: run.end_reason,
        error: run.error,
        steps: st.steps,
        wall_time: wall_clock.elapsed().as_secs_f64(),
        final_state,
        history: run.history,
        field_pressure: run.field_pressure,
        free_surface,
    };
    if let (Some(mut o), Some((case, _))) = (outs, out) {
        o.history.flush()?;
        let msg = end_message(&result);
        o.progress.finish(&msg);
        o.log.log(STAGE, &msg)?;
        write_plots(cfg, &result, case)?;
    }
    Ok(result)
}

fn write_plots(cfg: &BemStageConfig, res: &BemStageResult, case: &CaseDir) -> RunResult<()> {
    let h = &res.history;
    let t_ms: Vec<f64> = h.iter().map(|s| s.t * 1e3).collect();
    let col = |f: fn(&BemSample) -> f64| -> Vec<f64> { h.iter().map(f).collect() };
    let mut plot = LinePlot::new("BEM: equivalent bubble radius")
        .x_label("t [ms]")
        .y_label("R_eq [m]")
        .line("R_eq (BEM)", t_ms.clone(), col(|s| s.r_eq))
        .marker(res.t_r_max * 1e3, res.r_max, &format!("R_max = {:.4} m", res.r_max));
    for (v, label) in &cfg.references.radius {
        plot = plot.hline(*v, label);
    }
    for (t, label) in &cfg.references.times {
        plot = plot.vline(t * 1e3, label);
    }
    if let Some(t) = res.t_jet {
        plot = plot.vline(t * 1e3, &format!("jet detector {:.2} ms", t * 1e3));
    }
    plot.write(case.file("bem_radius.png"))?;
    let mut plot = LinePlot::new("BEM: poles and centroid (z from the charge centre)")
        .x_label("t [ms]")
        .y_label("z [m]")
        .line("top pole", t_ms.clone(), col(|s| s.z_top))
        .line("bottom pole", t_ms.clone(), col(|s| s.z_bottom))
        .line("centroid", t_ms, col(|s| s.z_centroid));
    if let Some(d) = cfg.wall_standoff {
        plot = plot.hline(-d, &format!("plate z = {:.3} m", -d));
    }
    if let Some(h) = cfg.free_surface_height {
        plot = plot.hline(h, &format!("free surface (linearised) z = {h:.3} m"));
    }
    if let Some(fs) = &res.free_surface {
        let t: Vec<f64> = fs.history.iter().map(|s| s.t * 1e3).collect();
        let h = cfg.free_surface_height.unwrap_or(0.0);
        plot = plot.line(
            &format!(
                "free surface on the axis (nonlinear run), spike max {:.1} mm",
                fs.spike_max.0 * 1e3
            ),
            t,
            fs.history.iter().map(|s| h + s.spike).collect::<Vec<f64>>(),
        );
    }
    for (t, label) in &cfg.references.times {
        plot = plot.vline(t * 1e3, label);
    }
    if let Some(t) = res.t_jet {
        plot = plot.vline(t * 1e3, &format!("jet detector {:.2} ms", t * 1e3));
    }
    plot.write(case.file("bem_poles.png"))?;
    Ok(())
}
