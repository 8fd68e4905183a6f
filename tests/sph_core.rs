//! Neighbour search against brute force, pair symmetry and kernel signs, conservation to
//! round-off, wall action–reaction, and bit-identical results across thread counts.

#![allow(clippy::needless_range_loop)]

use undex::driver::sph_par::{Rayon, SphSystem};
use undex::eos::{IdealGas, IdealGasParams, Material};
use undex::kernel::CubicSpline;
use undex::sph::neighbours::{brute_force, build, build_heapless, grid_for, Cells, NeighbourLists};
use undex::sph::rates::{pair_one_sided, pair_symmetric, Packed, Rate};
use undex::sph::walls::WallPlane;
use undex::sph::{Geometry, Serial, SphParams, WallDensity, FLUID, GHOST, WALL};
use undex::Error;

/// Small deterministic generator (xorshift64*).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545F4914F6CDD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn check_lists<const D: usize>(x: &[[f64; D]], h: &[f64], kind: &[u32], geo: Geometry, label: &str) {
    let n = x.len();
    let mut p = SphParams::new(geo, [0.0; 3], [1.0; 3]);
    if geo == Geometry::Cartesian {
        p.lo = [-0.1; 3];
    }
    p.hi = [1.1; 3];
    let axi = geo.axi();
    let grid = grid_for::<D>(&p, h, 100_000).unwrap();
    let nc = grid.len();
    let (mut start, mut hmax, mut sorted) = (vec![0u32; nc + 1], vec![0.0; nc], vec![0u32; n]);
    let cap = 400;
    let (mut idx, mut count) = (vec![0u32; n * cap], vec![0u32; n]);
    let mut cells = Cells {
        start: &mut start,
        hmax: &mut hmax,
        sorted: &mut sorted,
    };
    let mut lists = NeighbourLists {
        idx: &mut idx,
        count: &mut count,
        cap,
    };
    build(&Serial, &grid, x, h, kind, p.skin, axi, &mut cells, &mut lists).unwrap();
    let mut bf = vec![0u32; n];
    let mut total = 0;
    let mut ghosts = 0;
    for i in 0..n {
        let c = brute_force(i, x, h, kind, p.skin, axi, &mut bf);
        let mut mine: Vec<u32> = lists.view_of(i).to_vec();
        let mut theirs = bf[..c].to_vec();
        mine.sort_unstable();
        theirs.sort_unstable();
        assert_eq!(mine, theirs, "{label}: particle {i}");
        total += c;
        ghosts += theirs.iter().filter(|&&e| e & GHOST != 0).count();
    }
    println!("{label}: {n} particles, {total} neighbour entries ({ghosts} axis ghosts) identical to brute force");
    // Overflow reports the needed capacity.
    let maxc = (0..n).map(|i| lists.count[i]).max().unwrap() as usize;
    let small = maxc - 1;
    let mut idx2 = vec![0u32; n * small];
    let mut count2 = vec![0u32; n];
    let mut l2 = NeighbourLists {
        idx: &mut idx2,
        count: &mut count2,
        cap: small,
    };
    let mut cells = Cells {
        start: &mut start,
        hmax: &mut hmax,
        sorted: &mut sorted,
    };
    match build(&Serial, &grid, x, h, kind, p.skin, axi, &mut cells, &mut l2) {
        Err(Error::NeighbourOverflow { needed, capacity, .. }) => {
            assert_eq!(capacity, small);
            assert!(needed > small);
        }
        r => panic!("expected overflow, got {r:?}"),
    }
}

trait ViewOf {
    fn view_of(&self, i: usize) -> &[u32];
}
impl ViewOf for NeighbourLists<'_> {
    fn view_of(&self, i: usize) -> &[u32] {
        &self.idx[i * self.cap..i * self.cap + self.count[i] as usize]
    }
}

#[test]
fn neighbour_lists_match_brute_force_random_and_lattice() {
    let mut rng = Rng(0x9E3779B97F4A7C15);
    // Random 2-D set with smoothing lengths varying by 4x, some walls.
    let n = 1500;
    let x2: Vec<[f64; 2]> = (0..n).map(|_| [rng.next(), rng.next()]).collect();
    let h2: Vec<f64> = (0..n).map(|_| 0.01 + 0.03 * rng.next()).collect();
    let k2: Vec<u32> = (0..n).map(|i| if i % 7 == 0 { WALL } else { FLUID }).collect();
    check_lists(&x2, &h2, &k2, Geometry::Cartesian, "random 2-D");
    check_lists(&x2, &h2, &k2, Geometry::Axisymmetric, "random axisymmetric");
    // Random 1-D and 3-D.
    let x1: Vec<[f64; 1]> = (0..400).map(|_| [rng.next()]).collect();
    let h1: Vec<f64> = (0..400).map(|_| 0.002 + 0.004 * rng.next()).collect();
    check_lists(&x1, &h1, &vec![FLUID; 400], Geometry::Cartesian, "random 1-D");
    let x3: Vec<[f64; 3]> = (0..2000).map(|_| [rng.next(), rng.next(), rng.next()]).collect();
    let h3: Vec<f64> = (0..2000).map(|_| 0.03 + 0.03 * rng.next()).collect();
    check_lists(&x3, &h3, &vec![FLUID; 2000], Geometry::Cartesian, "random 3-D");
    // Lattices (ties at exact lattice distances are the hard case for cell bounds).
    let m = 12;
    let mut xl = Vec::new();
    for i in 0..m {
        for j in 0..m {
            for k in 0..m {
                xl.push([i as f64 / m as f64, j as f64 / m as f64, k as f64 / m as f64]);
            }
        }
    }
    let hl = vec![1.3 / m as f64; xl.len()];
    check_lists(&xl, &hl, &vec![FLUID; xl.len()], Geometry::Cartesian, "3-D lattice");
    let xl2: Vec<[f64; 2]> = (0..900)
        .map(|i| [((i % 30) as f64 + 0.5) / 30.0, ((i / 30) as f64 + 0.5) / 30.0])
        .collect();
    let hl2 = vec![1.3 / 30.0; 900];
    check_lists(
        &xl2,
        &hl2,
        &vec![FLUID; 900],
        Geometry::Axisymmetric,
        "2-D lattice, axisymmetric",
    );
}

#[test]
fn heapless_lists_equal_flat_lists() {
    let mut rng = Rng(7);
    let n = 500;
    let x: Vec<[f64; 2]> = (0..n).map(|_| [rng.next(), rng.next()]).collect();
    let h = vec![0.03; n];
    let kind = vec![FLUID; n];
    let p = SphParams::new(Geometry::Cartesian, [0.0; 3], [1.0; 3]);
    let grid = grid_for::<2>(&p, &h, 10_000).unwrap();
    let nc = grid.len();
    let (mut start, mut hmax, mut sorted) = (vec![0u32; nc + 1], vec![0.0; nc], vec![0u32; n]);
    let mut cells = Cells {
        start: &mut start,
        hmax: &mut hmax,
        sorted: &mut sorted,
    };
    let mut hl: Vec<heapless::Vec<u32, 64>> = vec![heapless::Vec::new(); n];
    build_heapless(&Serial, &grid, &x, &h, &kind, p.skin, false, &mut cells, &mut hl).unwrap();
    let cap = 64;
    let (mut idx, mut count) = (vec![0u32; n * cap], vec![0u32; n]);
    let mut lists = NeighbourLists {
        idx: &mut idx,
        count: &mut count,
        cap,
    };
    build(&Rayon, &grid, &x, &h, &kind, p.skin, false, &mut cells, &mut lists).unwrap();
    for i in 0..n {
        assert_eq!(&hl[i][..], lists.view_of(i));
    }
    // Overflow of a heapless list reports the needed count.
    let mut tiny: Vec<heapless::Vec<u32, 2>> = vec![heapless::Vec::new(); n];
    let r = build_heapless(&Serial, &grid, &x, &h, &kind, p.skin, false, &mut cells, &mut tiny);
    assert!(matches!(r, Err(Error::NeighbourOverflow { capacity: 2, .. })), "{r:?}");
    // Cell overflow: binning into a cell buffer shorter than the grid.
    let (mut s2, mut h2, mut o2) = (vec![0u32; 10], vec![0.0; 9], vec![0u32; n]);
    let mut small = Cells {
        start: &mut s2,
        hmax: &mut h2,
        sorted: &mut o2,
    };
    let r = undex::sph::neighbours::bin(&grid, &x, &h, &mut small);
    println!("cell overflow: {r:?} (grid has {nc} cells)");
    assert_eq!(
        r,
        Err(Error::CellOverflow {
            needed: nc + 1,
            capacity: 10
        })
    );
}

fn packed<const D: usize>(rng: &mut Rng, x: [f64; D], h: f64) -> Packed<D> {
    let p = SphParams::new(Geometry::Cartesian, [0.0; 3], [1.0; 3]);
    let mut v = [0.0; D];
    for a in v.iter_mut() {
        *a = rng.next() - 0.5;
    }
    let mut pk = Packed {
        x,
        v,
        vv: v,
        h,
        m: 0.5 + rng.next(),
        ..Packed::default()
    };
    pk.set_thermo(&p, 1.0 + rng.next(), 1.0 + rng.next(), 1.0 + rng.next(), pk.m);
    pk
}

#[test]
fn symmetric_pair_update_equals_two_one_sided_and_pressure_repels() {
    let mut rng = Rng(42);
    let mut p = SphParams::new(Geometry::Cartesian, [0.0; 3], [1.0; 3]);
    p.alpha = 1.0;
    p.beta = 10.0;
    let k = CubicSpline;
    for _ in 0..200 {
        let xi = [rng.next() * 0.1, rng.next() * 0.1, rng.next() * 0.1];
        let xj = [rng.next() * 0.1, rng.next() * 0.1, rng.next() * 0.1];
        let pi = packed::<3>(&mut rng, xi, 0.06);
        let pj = packed::<3>(&mut rng, xj, 0.05);
        let (mut a, mut b) = (Rate::default(), Rate::default());
        pair_one_sided(&k, &p, &pi, &pj, &[[0.0; 3]; 3], &[[0.0; 3]; 3], &mut a);
        pair_one_sided(&k, &p, &pj, &pi, &[[0.0; 3]; 3], &[[0.0; 3]; 3], &mut b);
        let (mut c, mut d) = (Rate::default(), Rate::default());
        pair_symmetric(&k, &p, &pi, &pj, &[[0.0; 3]; 3], &[[0.0; 3]; 3], &mut c, &mut d);
        assert_eq!(a, c, "bit-identical i side");
        assert_eq!(b, d, "bit-identical j side");
        // Momentum antisymmetry: m_i a_i = −m_j a_j (to round-off).
        for q in 0..3 {
            let s = pi.m * a.dv[q] + pj.m * b.dv[q];
            assert!(s.abs() <= 1e-12 * (pi.m * a.dv[q]).abs().max(1e-300), "{s}");
        }
        // Energy: m_i de_i + m_j de_j + m_i v_i·a_i + m_j v_j·a_j = 0.
        let mut pw = pi.m * a.de + pj.m * b.de;
        for q in 0..3 {
            pw += pi.m * pi.v[q] * a.dv[q] + pj.m * pj.v[q] * b.dv[q];
        }
        assert!(pw.abs() < 1e-10 * (pi.m * a.de).abs().max(1e-12), "power {pw}");
    }
    // The same with the reconstructed viscosity (SphParams::visc_reconstruct) and random velocity
    // gradients: the pair update must still be the two one-sided updates bit for bit, and conserve.
    p.visc_reconstruct = true;
    let grad = |rng: &mut Rng| {
        let mut g = [[0.0; 3]; 3];
        for row in g.iter_mut() {
            for v in row.iter_mut() {
                *v = 20.0 * (rng.next() - 0.5);
            }
        }
        g
    };
    let mut reduced = 0;
    for _ in 0..200 {
        let xi = [rng.next() * 0.1, rng.next() * 0.1, rng.next() * 0.1];
        let xj = [rng.next() * 0.1, rng.next() * 0.1, rng.next() * 0.1];
        let pi = packed::<3>(&mut rng, xi, 0.06);
        let pj = packed::<3>(&mut rng, xj, 0.05);
        let (gi, gj) = (grad(&mut rng), grad(&mut rng));
        let (mut a, mut b) = (Rate::default(), Rate::default());
        pair_one_sided(&k, &p, &pi, &pj, &gi, &gj, &mut a);
        pair_one_sided(&k, &p, &pj, &pi, &gj, &gi, &mut b);
        let (mut c, mut d) = (Rate::default(), Rate::default());
        pair_symmetric(&k, &p, &pi, &pj, &gi, &gj, &mut c, &mut d);
        assert_eq!(a, c, "bit-identical i side (reconstructed)");
        assert_eq!(b, d, "bit-identical j side (reconstructed)");
        let mut pw = pi.m * a.de + pj.m * b.de;
        for q in 0..3 {
            pw += pi.m * pi.v[q] * a.dv[q] + pj.m * pj.v[q] * b.dv[q];
        }
        assert!(pw.abs() < 1e-10 * (pi.m * a.de).abs().max(1e-12), "power {pw}");
        // The reconstruction only weakens the viscosity: heating ≥ 0, and ≤ the raw form's.
        let mut raw = Rate::default();
        let praw = SphParams {
            visc_reconstruct: false,
            ..p
        };
        pair_one_sided(&k, &praw, &pi, &pj, &gi, &gj, &mut raw);
        assert!(
            a.heat >= 0.0 && a.heat <= raw.heat * (1.0 + 1e-12),
            "{} vs raw {}",
            a.heat,
            raw.heat
        );
        if a.heat < raw.heat * (1.0 - 1e-9) {
            reduced += 1;
        }
    }
    println!("reconstructed viscosity: {reduced} of 200 random pairs heated less than with the raw jump");
    assert!(
        reduced > 0,
        "the random gradients never changed the viscosity: the test exercises nothing"
    );
    p.visc_reconstruct = false;
    // Sign: two particles at rest with positive pressure repel along their separation.
    let mut pi = packed::<2>(&mut rng, [0.0, 0.0], 0.05);
    let mut pj = packed::<2>(&mut rng, [0.04, 0.03], 0.05);
    pi.v = [0.0; 2];
    pj.v = [0.0; 2];
    pi.vv = [0.0; 2];
    pj.vv = [0.0; 2];
    let mut a = Rate::default();
    pair_one_sided(&k, &p, &pi, &pj, &[[0.0; 2]; 2], &[[0.0; 2]; 2], &mut a);
    println!("repulsion: a_i = {:?} for x_j - x_i = (0.04, 0.03)", a.dv);
    assert!(a.dv[0] < 0.0 && a.dv[1] < 0.0 && (a.dv[0] / a.dv[1] - 4.0 / 3.0).abs() < 1e-12);
    // Approaching pair: density grows, viscosity heats.
    pi.v = [0.1, 0.0];
    pi.vv = pi.v;
    let mut a = Rate::default();
    pair_one_sided(&k, &p, &pi, &pj, &[[0.0; 2]; 2], &[[0.0; 2]; 2], &mut a);
    assert!(a.drho > 0.0 && a.mu_max > 0.0);
}

fn gas() -> Vec<Material> {
    vec![Material::IdealGas(
        IdealGas::new(IdealGasParams { gamma: 1.4 }).unwrap(),
    )]
}

fn blob<const D: usize>(n_side: usize, seed: u64, geo: Geometry) -> SphSystem<D> {
    let mut rng = Rng(seed);
    let mut p = SphParams::new(geo, [-2.0; 3], [2.0; 3]);
    if geo.axi() {
        p.lo[0] = 0.0;
    }
    p.beta = 10.0;
    let mut sys = SphSystem::<D>::new(p, gas());
    let dx = 1.0 / n_side as f64;
    let total = n_side.pow(D as u32);
    for l in 0..total {
        let mut x = [0.0; D];
        let mut r = l;
        for a in x.iter_mut() {
            *a = ((r % n_side) as f64 + 0.5 + 0.2 * (rng.next() - 0.5)) * dx - if geo.axi() { 0.0 } else { 0.5 };
            r /= n_side;
        }
        let mut v = [0.0; D];
        for a in v.iter_mut() {
            *a = rng.next() - 0.5;
        }
        let rho = 1.0 + 0.3 * rng.next();
        let m = sys.lattice_mass(&x, rho, dx);
        sys.add_fluid(x, v, rho, 1.0 + rng.next(), m, 1.3 * dx, 0);
    }
    sys
}

#[test]
fn closed_system_conserves_mass_momentum_energy() {
    fn run<const D: usize>(n_side: usize, steps: usize, geo: Geometry) {
        let mut sys = blob::<D>(n_side, 11, geo);
        let t0 = sys.totals();
        let pscale: f64 = (0..sys.len())
            .map(|i| sys.m[i] * sys.v[i].iter().map(|x| x.abs()).sum::<f64>())
            .sum();
        for _ in 0..steps {
            sys.step(f64::INFINITY).unwrap();
        }
        let t1 = sys.totals();
        let dp: f64 = (0..D)
            .filter(|&a| !(geo.axi() && a == 0))
            .map(|a| (t1.momentum[a] - t0.momentum[a]).abs())
            .fold(0.0, f64::max);
        let de = (t1.energy - t0.energy).abs() / t0.energy;
        println!(
            "D={D} {geo:?}: N = {}, t = {:.3e}: mass {:.15e} -> {:.15e}, |dP|/sum m|v| = {:.2e}, dE/E = {:.2e}",
            sys.len(),
            sys.t,
            t0.mass,
            t1.mass,
            dp / pscale,
            de
        );
        assert_eq!(t0.mass, t1.mass);
        // Cartesian: round-off. Axisymmetric: the axis images carry Q = 2π r p with odd parity (needed
        // for a consistent ∇Q at the axis), so their pair forces balance only to O(h²): the axial
        // momentum is conserved to truncation error, not round-off (bound 1e-4 of Σ m|v|).
        let bound = if geo.axi() { 1e-4 } else { 1e-13 };
        assert!(dp / pscale < bound, "momentum drift {}", dp / pscale);
        assert!(de < 1e-3, "energy drift {de}");
    }
    run::<1>(200, 100, Geometry::Cartesian);
    run::<2>(30, 60, Geometry::Cartesian);
    run::<3>(10, 30, Geometry::Cartesian);
    run::<2>(30, 60, Geometry::Axisymmetric);
}

#[test]
fn fluid_wall_forces_balance_and_threads_are_bit_identical() {
    // A 2-D gas blob resting on a no-slip dummy wall with gravity.
    let mut p = SphParams::new(Geometry::Cartesian, [-1.0, -1.0, 0.0], [1.0, 1.0, 0.0]);
    p.gravity = [0.0, -1.0, 0.0];
    p.wall_density = WallDensity::MaterialInverse;
    p.wall_slip = undex::sph::WallSlip::NoSlip;
    let build = || {
        let mut sys = blob::<2>(24, 5, Geometry::Cartesian);
        sys.params = p;
        let plane = WallPlane {
            axis: 1,
            side: 1.0,
            position: -0.5,
            lo: [-0.7, 0.0],
            hi: [0.7, 0.0],
            dx: 1.0 / 24.0,
            layers: 4,
        };
        sys.add_wall_plane(&plane, 1.0, 1.5, 1.3 / 24.0, 0).unwrap();
        sys
    };
    let mut a = build();
    a.rebuild().unwrap();
    a.evaluate().unwrap();
    // Σ_f m_f (a_f − g) (wall part + fluid part) + Σ_w load_w = 0: fluid–fluid forces cancel, the
    // fluid–wall ones are equal and opposite.
    let mut s = [0.0; 2];
    let mut scale = 0.0;
    for i in 0..a.len() {
        if a.kind[i] == FLUID {
            for q in 0..2 {
                let f = a.m[i] * (a.rates()[i].dv[q] - p.gravity[q]);
                s[q] += f;
                scale += f.abs();
            }
        }
    }
    let wf = a.wall_force();
    println!("sum of fluid forces {:?}, wall load {:?} (scale {scale:.3e})", s, wf);
    for q in 0..2 {
        assert!((s[q] + wf[q]).abs() < 1e-12 * scale);
    }
    // Serial vs rayon with 1 and 2 threads: identical states after 20 steps.
    let run = |threads: usize, parallel: bool| {
        let mut sys = build();
        sys.parallel = parallel;
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            for _ in 0..20 {
                sys.step(f64::INFINITY).unwrap();
            }
        });
        (sys.x.clone(), sys.v.clone(), sys.rho.clone(), sys.e.clone())
    };
    let s0 = run(1, false);
    let s1 = run(1, true);
    let s2 = run(2, true);
    let s4 = run(4, true);
    assert!(s0 == s1 && s1 == s2 && s2 == s4, "results differ across thread counts");
    println!("serial, 1, 2 and 4 threads: bit-identical after 20 steps");
}

#[test]
fn bad_input_is_a_clear_error() {
    let mut sys = blob::<2>(10, 3, Geometry::Cartesian);
    sys.v[5] = [f64::NAN, 0.0];
    assert_eq!(sys.step(1.0).unwrap_err(), Error::ParticleLost { particle: 5 });
    let mut sys = blob::<2>(10, 3, Geometry::Cartesian);
    sys.x[7] = [10.0, 0.0];
    assert_eq!(sys.step(1.0).unwrap_err(), Error::ParticleLost { particle: 7 });
    let mut sys = blob::<2>(10, 3, Geometry::Cartesian);
    sys.mat[2] = 9;
    assert!(matches!(sys.run_until(1.0, 1.0).unwrap_err(), Error::OutOfRange { .. }));
    let mut sys = blob::<2>(10, 3, Geometry::Cartesian);
    sys.e[3] = -5.0; // ideal gas with negative energy: the EoS refuses (negative c²).
    let r = sys.step(1.0);
    println!("negative energy -> {r:?}");
    assert!(r.is_err());
    // A particle flying out of the box during the step.
    let mut sys = blob::<2>(10, 3, Geometry::Cartesian);
    let lone = sys.add_fluid([1.8, 1.8], [100.0, 0.0], 1.0, 1.0, 1e-3, 0.1, 0);
    let mut err = None;
    for _ in 0..2000 {
        if let Err(e) = sys.step(1e-2) {
            err = Some(e);
            break;
        }
    }
    assert_eq!(err, Some(Error::ParticleLost { particle: lone }));
}

#[test]
fn system_from_pressures_with_wall_and_gauge() {
    // The jet-stage construction path: particles from (x, v, ρ, p) arrays with the EoS inverse, a
    // wall plane of dummies, a gauge at the wall. Uniform water at 1 MPa at rest over a free-slip
    // wall must read 1 MPa at the wall (to 1 %) and stay at rest.
    use undex::eos::MieGruneisen;
    let mut p = SphParams::new(Geometry::Axisymmetric, [0.0, -0.05, 0.0], [0.2, 0.2, 0.0]);
    p.wall_density = WallDensity::MaterialInverse;
    let water = MieGruneisen::water();
    let mut sys = SphSystem::<2>::new(p, vec![Material::MieGruneisen(water)]);
    let dx = 0.005;
    let rho = 1000.5;
    for i in 0..30 {
        for j in 0..30 {
            let x = [(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx];
            let m = sys.lattice_mass(&x, rho, dx);
            let h = sys.smoothing_length_for(&x, m, rho, 1.3 * dx);
            sys.add_fluid_with_pressure(x, [0.0, 0.0], rho, 1e6, m, h, 0).unwrap();
        }
    }
    let plane = WallPlane {
        axis: 1,
        side: 1.0,
        position: 0.0,
        lo: [0.0, 0.0],
        hi: [0.2, 0.0],
        dx,
        layers: 4,
    };
    let e_w = sys.e[0];
    sys.add_wall_plane(&plane, rho, e_w, 1.3 * dx, 0).unwrap();
    sys.gauges = vec![[0.02, 0.0], [0.0, 0.05]];
    for _ in 0..20 {
        sys.step(f64::INFINITY).unwrap();
    }
    if std::env::var("AXI_DEBUG").is_ok() {
        for i in 0..900 {
            if (i / 30) % 6 == 3 && i % 30 < 4 {
                println!(
                    "  col {} row {}: x = {:?}, p = {:.5e}, v = {:?}",
                    i / 30,
                    i % 30,
                    sys.x[i],
                    sys.p[i],
                    sys.v[i]
                );
            }
        }
    }
    let (pk, _) = sys.gauge_peaks()[0];
    let last = &sys.gauge_history.last().unwrap().1;
    let vmax = sys.v.iter().map(|v| v[0].hypot(v[1])).fold(0.0, f64::max);
    println!(
        "uniform 1 MPa over a wall: gauge at wall {:.4e} Pa (last), axis gauge {:.4e} Pa, max |v| {vmax:.3e} m/s",
        last[0], last[1]
    );
    assert!((last[0] / 1e6 - 1.0).abs() < 0.01 && (pk / 1e6 - 1.0).abs() < 0.02);
    assert!((last[1] / 1e6 - 1.0).abs() < 0.01);
}
