//! Atomic steps: a step that fails leaves every caller buffer byte for byte as it was; a step that
//! succeeds hands back p and c of the state it returns; a split rate evaluation equals the full one.

use undex::bem::{init_sphere, node_normal_derivative, node_velocities, refresh, step as bem_step, workspace_len};
use undex::bem::{BemParams, BubbleState};
use undex::eos::{Eos, IdealGas, IdealGasParams, Material};
use undex::sph::integrate::{evaluate, evaluate_detached, rebuild, ParticlesRef};
use undex::sph::{step, Geometry, Particles, Serial, SphParams, Workspace};
use undex::Error;

/// A 1-D ideal-gas tube with a pressure jump (so that the rates are not zero), owned arrays.
struct Tube {
    x: Vec<[f64; 1]>,
    v: Vec<[f64; 1]>,
    rho: Vec<f64>,
    e: Vec<f64>,
    h: Vec<f64>,
    p: Vec<f64>,
    c: Vec<f64>,
    m: Vec<f64>,
    mat: Vec<u32>,
    kind: Vec<u32>,
}

impl Tube {
    fn new(n: usize) -> Tube {
        let dx = 1.0 / n as f64;
        let mut t = Tube {
            x: vec![],
            v: vec![],
            rho: vec![],
            e: vec![],
            h: vec![],
            p: vec![0.0; n],
            c: vec![0.0; n],
            m: vec![],
            mat: vec![0; n],
            kind: vec![0; n],
        };
        for i in 0..n {
            let xi = (i as f64 + 0.5) * dx;
            let left = xi < 0.5;
            let rho = if left { 1.0 } else { 0.5 };
            t.x.push([xi]);
            t.v.push([0.1 * (7.0 * xi).sin()]);
            t.rho.push(rho);
            t.e.push(if left { 2.5 } else { 2.0 });
            t.m.push(rho * dx);
            t.h.push(1.3 * dx / rho);
        }
        t
    }

    fn parts(&mut self) -> Particles<'_, 1> {
        Particles {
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
            t_light: &[],
            normal: &[],
        }
    }

    /// Every byte of the state.
    fn bytes(&self) -> Vec<u64> {
        let mut b = vec![];
        for i in 0..self.m.len() {
            b.extend(
                [
                    self.x[i][0],
                    self.v[i][0],
                    self.rho[i],
                    self.e[i],
                    self.h[i],
                    self.p[i],
                    self.c[i],
                ]
                .map(f64::to_bits),
            );
        }
        b
    }
}

/// Owned workspace buffers.
#[derive(Default)]
struct Ws {
    packed: Vec<undex::sph::Packed<1>>,
    rate: Vec<undex::sph::Rate<1>>,
    aux: Vec<undex::sph::walls::WallAux<1>>,
    x0: Vec<[f64; 1]>,
    v0: Vec<[f64; 1]>,
    s: [Vec<f64>; 5],
    cell_hmax: Vec<f64>,
    cell_start: Vec<u32>,
    sorted: Vec<u32>,
    nbr: Vec<u32>,
    nbr_count: Vec<u32>,
}

const CAP: usize = 32;

impl Ws {
    fn new(n: usize) -> Ws {
        let cells = 4 * n + 64;
        Ws {
            packed: vec![Default::default(); n],
            rate: vec![Default::default(); n],
            aux: vec![Default::default(); n],
            x0: vec![[0.0]; n],
            v0: vec![[0.0]; n],
            s: std::array::from_fn(|_| vec![0.0; n]),
            cell_hmax: vec![0.0; cells],
            cell_start: vec![0; cells + 1],
            sorted: vec![0; n],
            nbr: vec![0; n * CAP],
            nbr_count: vec![0; n],
        }
    }

    fn view(&mut self) -> Workspace<'_, 1> {
        let [rho0, e0, h0, p0, c0] = &mut self.s;
        Workspace {
            packed: &mut self.packed,
            rate: &mut self.rate,
            aux: &mut self.aux,
            x0: &mut self.x0,
            v0: &mut self.v0,
            rho0,
            e0,
            h0,
            p0,
            c0,
            cell_start: &mut self.cell_start,
            cell_hmax: &mut self.cell_hmax,
            sorted: &mut self.sorted,
            nbr: &mut self.nbr,
            nbr_count: &mut self.nbr_count,
            grad: &mut [],
            corr: &mut [],
            cap: CAP,
        }
    }
}

/// One serial step of the tube with the test's gas and parameters.
fn step1(tube: &mut Tube, ws: &mut Ws, t: f64, dt_max: f64) -> undex::Result<undex::sph::StepInfo> {
    step(
        &Serial,
        &params(),
        &gas(),
        &mut tube.parts(),
        &mut ws.view(),
        t,
        dt_max,
        &[],
        &mut [],
    )
}

fn gas() -> [Material; 1] {
    [Material::IdealGas(
        IdealGas::new(IdealGasParams { gamma: 1.4 }).unwrap(),
    )]
}

fn params() -> SphParams {
    let mut p = SphParams::new(Geometry::Cartesian, [-0.5, 0.0, 0.0], [1.5, 0.0, 0.0]);
    p.h_factor = 0.0;
    p
}

#[test]
fn sph_step_returns_p_and_c_of_the_new_state() {
    let mats = gas();
    let mut tube = Tube::new(60);
    let mut ws = Ws::new(60);
    let rho_before = tube.rho.clone();
    for k in 0..3 {
        step1(&mut tube, &mut ws, k as f64 * 1e-3, 1e-3).unwrap();
    }
    assert_ne!(tube.rho, rho_before, "the state moved");
    // Oracle: the EoS called directly on the returned (rho, e), p = (γ − 1) ρ e, c = √(γ p/ρ).
    for i in 0..60 {
        let (p, c) = mats[0].pressure_sound_speed(tube.rho[i], tube.e[i]).unwrap();
        assert_eq!(tube.p[i].to_bits(), p.to_bits(), "p of particle {i}");
        assert_eq!(tube.c[i].to_bits(), c.to_bits(), "c of particle {i}");
        assert!((p - 0.4 * tube.rho[i] * tube.e[i]).abs() <= 1e-12 * p);
    }
}

#[test]
fn failing_sph_step_leaves_the_state_as_it_was() {
    let params = params();
    let mut tube = Tube::new(60);
    let mut ws = Ws::new(60);
    step1(&mut tube, &mut ws, 0.0, 1e-3).unwrap();
    // Particle 59 sits just inside the box and flies out of it within the step.
    tube.x[59][0] = params.hi[0] - 1e-9;
    tube.v[59][0] = 50.0;
    let before = tube.bytes();
    let r = step1(&mut tube, &mut ws, 1e-3, 1e-3);
    assert_eq!(r, Err(Error::ParticleLost { particle: 59 }));
    assert_eq!(tube.bytes(), before, "a failed step changed the caller's arrays");
    // With a gauge: a failed step leaves its output alone too; a successful one reads the state at
    // t (oracle: the uniform left state, p = (γ − 1) ρ e = 0.4 · 1 · 2.5 = 1 Pa, Shepard-normalised).
    let gauge = [[0.25]];
    let mut out = [-7.0];
    let r = step(
        &Serial,
        &params,
        &gas(),
        &mut tube.parts(),
        &mut ws.view(),
        1e-3,
        1e-3,
        &gauge,
        &mut out,
    );
    assert!(r.is_err());
    assert_eq!((tube.bytes(), out[0]), (before, -7.0));
    let mut fresh = Tube::new(60);
    step(
        &Serial,
        &params,
        &gas(),
        &mut fresh.parts(),
        &mut ws.view(),
        0.0,
        1e-4,
        &gauge,
        &mut out,
    )
    .unwrap();
    assert!((out[0] - 1.0).abs() < 1e-12, "gauge at t: {}", out[0]);
    // An EoS failure in a later stage (energy driven negative) is refused as well, unchanged.
    let mut tube = Tube::new(60);
    tube.e[30] = 1e-12;
    tube.v[29][0] = -30.0;
    tube.v[31][0] = 30.0;
    let before = tube.bytes();
    let r = step1(&mut tube, &mut ws, 0.0, 1.0);
    // (the energy of particle 30 goes negative: c² < 0 in the EoS of a later stage)
    assert!(matches!(r, Err(Error::OutOfRange { .. })), "{r:?}");
    assert_eq!(tube.bytes(), before);
    // Invalid arguments: nothing read, nothing written.
    let r = step1(&mut tube, &mut ws, f64::NAN, 1.0);
    assert_eq!(r, Err(Error::NonFinite { what: "time" }));
    assert_eq!(tube.bytes(), before);
}

#[test]
fn split_rates_are_bit_identical_to_the_full_evaluation() {
    let (mats, params) = (gas(), params());
    let n = 60;
    let mut tube = Tube::new(n);
    let mut ws = Ws::new(n);
    // Full evaluation (writes p, c into the state).
    let full: Vec<_> = {
        let mut parts = tube.parts();
        let mut w = ws.view();
        rebuild(&Serial, &params, &parts, &mut w).unwrap();
        evaluate(&Serial, &params, &mats, &mut parts, &mut w, 0.0).unwrap();
        w.rate.to_vec()
    };
    let mut tube2 = Tube::new(n);
    let before = tube2.bytes();
    for split in [1, 17, 59] {
        let mut got = Vec::new();
        for range in [0..split, split..n] {
            let parts = tube2.parts();
            let mut w = ws.view();
            evaluate_detached(
                &Serial,
                &params,
                &mats,
                &ParticlesRef::of(&parts),
                &mut w,
                0.0,
                range.clone(),
            )
            .unwrap();
            got.extend_from_slice(&w.rate[range]);
            // The detached call's p, c are those the full call wrote.
            assert_eq!(w.p0, &tube.p[..]);
            assert_eq!(w.c0, &tube.c[..]);
        }
        for i in 0..n {
            let (a, b) = (&full[i], &got[i]);
            assert_eq!(a.drho.to_bits(), b.drho.to_bits());
            assert_eq!(a.de.to_bits(), b.de.to_bits());
            assert_eq!(a.dv[0].to_bits(), b.dv[0].to_bits());
        }
    }
    assert_eq!(tube2.bytes(), before, "the detached evaluation wrote the state");
    assert!(full.iter().any(|r| r.drho != 0.0), "a test that cannot fail");
}

/// A bubble growing toward a wall, stepped a few times.
fn bubble(n: usize) -> (BemParams, BubbleState, [Vec<f64>; 3], Vec<f64>) {
    let p = BemParams::near_wall(100.0, 1.4, 0.1651, 1.0, 0.0);
    let (mut r, mut z, mut phi) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut ws = vec![0.0; workspace_len(n)];
    init_sphere(0.1651, 0.0, 0.0, &mut r, &mut z, &mut phi).unwrap();
    let mut st = BubbleState::new(n);
    refresh(&p, &mut st, &r, &z, &phi, &mut ws).unwrap();
    for _ in 0..5 {
        bem_step(&p, &mut st, &mut r, &mut z, &mut phi, &mut ws).unwrap();
    }
    (p, st, [r, z, phi], ws)
}

fn node_bytes(st: &BubbleState, nodes: &[Vec<f64>; 3], ws: &[f64]) -> (Vec<u64>, BubbleState) {
    let n = st.n_nodes;
    let (mut ur, mut uz, mut dp, mut q) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    node_velocities(st, ws, &mut ur, &mut uz, &mut dp).unwrap();
    node_normal_derivative(st, ws, &mut q).unwrap();
    let all = nodes
        .iter()
        .chain([&ur, &uz, &dp, &q])
        .flatten()
        .map(|x| x.to_bits())
        .collect();
    (all, *st)
}

#[test]
fn failing_bem_step_leaves_nodes_state_and_velocity_as_they_were() {
    let n = 33;
    let (mut p, mut st, mut nodes, mut ws) = bubble(n);
    // The film closes during the next step: the gap limit lies just below the current gap of the
    // growing bubble.
    p.film_gap = st.diag.wall_gap * (1.0 - 1e-9);
    assert!(st.diag.wall_gap.is_finite() && st.diag.wall_gap > 0.0);
    let before = node_bytes(&st, &nodes, &ws);
    let [r, z, phi] = &mut nodes;
    let e = bem_step(&p, &mut st, r, z, phi, &mut ws);
    assert!(matches!(e, Err(Error::FilmClosed { .. })), "{e:?}");
    assert_eq!(node_bytes(&st, &nodes, &ws), before);
    // A Δφ so small that Δt vanishes is refused (not OK with Δt = 0 forever), nothing moved.
    p.film_gap = 0.0;
    p.dphi = 4.9e-324;
    let [r, z, phi] = &mut nodes;
    let e = bem_step(&p, &mut st, r, z, phi, &mut ws);
    assert!(matches!(e, Err(Error::NonPositive { .. })), "{e:?}");
    assert_eq!(node_bytes(&st, &nodes, &ws), before);
}

#[test]
fn bem_step_is_unchanged_by_the_restructuring_in_substance() {
    // Oracle: the Rayleigh–Plesset-like free-field growth is symmetric, so the nodes stay on a
    // sphere; and the step advances t by the dt it reports.
    let n = 33;
    let p = BemParams::benchmark(100.0, 1.4, 0.1651);
    let (mut r, mut z, mut phi) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut ws = vec![0.0; workspace_len(n)];
    init_sphere(0.1651, 0.0, 0.0, &mut r, &mut z, &mut phi).unwrap();
    let mut st = BubbleState::new(n);
    let mut t = 0.0;
    for _ in 0..10 {
        bem_step(&p, &mut st, &mut r, &mut z, &mut phi, &mut ws).unwrap();
        t += st.dt;
        assert_eq!(st.t, t);
    }
    let radii: Vec<f64> = (0..n).map(|i| (r[i] * r[i] + z[i] * z[i]).sqrt()).collect();
    let (lo, hi) = radii
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(hi > 0.1651 * (1.0 + 1e-3), "the bubble grew: {hi}");
    assert!((hi - lo) / hi < 1e-3, "spherical to 1e-3: {lo} {hi}");
}
