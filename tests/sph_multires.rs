//! Multi-resolution SPH on graded lattices (`undex::sph::lattice`): a planar water shock crossing a
//! 2:1 and a 4:1 change of particle spacing, in 1-D and in a 2-D strip between free-slip dummy
//! walls, and the conservation of the pair terms with unequal smoothing lengths.
//!
//! Oracles: Rankine–Hugoniot with the Us–up fit of the water (the shocked pressure ρ0 Us u_p and the
//! shock speed, `MieGruneisen::shock_velocity`, not the SPH solver); the exact solution of a shock
//! crossing a change of particle spacing in one material, which has no reflected wave (so any
//! change of the plateau behind the shock after it crossed the graded zone is the numerical
//! reflection); Newton's third law and the semi-discrete energy balance, exact for any h_i ≠ h_j.

use undex::driver::sph_par::SphSystem;
use undex::eos::{Eos, Material, MieGruneisen};
use undex::sph::lattice::{strip_cells, GradedAxis, GRADING_RATIO};
use undex::sph::walls::WallPlane;
use undex::sph::{Geometry, SphParams, WallDensity, WALL};

/// Fine spacing [m].
const DX: f64 = 1.0e-3;
/// Particle speed of the shocks [m/s].
const UP: f64 = 200.0;

/// (Us [m/s], p_H [Pa]) of the Steinberg water at `UP` (Rankine–Hugoniot, p_H = ρ0 Us u_p).
fn hugoniot() -> (f64, f64) {
    let w = MieGruneisen::water();
    let us = w.shock_velocity(UP).unwrap();
    (us, w.params().rho0 * us * UP)
}

/// The stage-1 solver options (`driver::sph_stage`): α = 1, β = 10, κ = 1.3, CFL 0.3,
/// reconstructed viscosity, wall density from the water's EoS.
fn params(geo: Geometry, half: f64, height: f64) -> SphParams {
    let mut p = SphParams::new(geo, [-half, -0.02 - height, 0.0], [half, 2.0 * height + 0.02, 0.0]);
    p.alpha = 1.0;
    p.beta = 10.0;
    p.h_factor = 1.3;
    p.cfl = 0.3;
    p.visc_reconstruct = true;
    p.wall_density = WallDensity::MaterialInverse;
    // The strip walls of the 2-D runs: the fluid meets its mirror state through the acoustic
    // Riemann problem (Zhang, Hu & Adams 2017); with p_i + p_w the rows next to them lag by 10 %.
    p.wall_riemann = true;
    p
}

/// The graded axis: `fine` spacings of DX, grading to `ratio` DX.
fn axis(ratio: f64) -> GradedAxis {
    GradedAxis::new(DX, 30.0 * DX, ratio * DX, GRADING_RATIO).unwrap()
}

/// Velocity of water at x: +UP left of the collision plane `x_c`, −UP right of it.
fn vel(x: f64, x_c: f64) -> f64 {
    if x < x_c {
        UP
    } else {
        -UP
    }
}

/// 1-D: the graded axis mirrored about x = 0 out to `half` [m]; slabs colliding at `x_c`
/// (`x_c` = None: a fixed four-layer dummy wall at x = `half` instead, hit by water at +UP).
fn system_1d(ax: &GradedAxis, half: f64, x_c: Option<f64>) -> SphSystem<1> {
    let water = MieGruneisen::water();
    let mut sys = SphSystem::<1>::new(
        params(Geometry::Cartesian, half + 0.05, 0.0),
        vec![Material::MieGruneisen(water)],
    );
    let layers = ax.layers_below(half);
    for k in 0..layers {
        let (lo, hi) = ax.layer(k);
        for (a, b) in [(lo, hi), (-hi, -lo)] {
            let x = 0.5 * (a + b);
            let v = x_c.map_or(UP, |c| vel(x, c));
            sys.add_fluid([x], [v], 1000.0, 0.0, 1000.0 * (b - a), 1.3 * (b - a), 0);
        }
    }
    if x_c.is_none() {
        let end = ax.layer(layers - 1).1;
        let plane = WallPlane::<1> {
            axis: 0,
            side: -1.0,
            position: end,
            lo: [0.0],
            hi: [0.0],
            dx: ax.dx_coarse(),
            layers: 4,
        };
        sys.add_wall_plane(&plane, 1000.0, 0.0, 1.3 * ax.dx_coarse(), 0)
            .unwrap();
    }
    sys
}

/// 2-D: the same layers as strips of height `height` [m] between free-slip dummy walls (four
/// layers of each column's spacing) at y = 0 and y = height.
fn system_2d(ax: &GradedAxis, half: f64, height: f64, x_c: Option<f64>) -> SphSystem<2> {
    let water = MieGruneisen::water();
    let mut sys = SphSystem::<2>::new(
        params(Geometry::Cartesian, half + 0.05, height),
        vec![Material::MieGruneisen(water)],
    );
    let layers = ax.layers_below(half);
    strip_cells(ax, layers, height, true, &mut |c| {
        let x = c.centre();
        let (dx, dy) = (c.hi[0] - c.lo[0], c.hi[1] - c.lo[1]);
        let v = x_c.map_or(UP, |xc| vel(x[0], xc));
        let h = 1.3 * c.spacing();
        sys.add_fluid(x, [v, 0.0], 1000.0, 0.0, 1000.0 * c.area(), h, 0);
        // Dummies below the bottom and above the top row of the column.
        let (bottom, top) = (c.lo[1] == 0.0, (c.hi[1] - height).abs() < 1e-12 * height);
        for l in 0..4 {
            let off = (l as f64 + 0.5) * dy;
            for (on, y, n) in [(bottom, -off, 1.0), (top, height + off, -1.0)] {
                if on {
                    let i = sys.add_fluid([x[0], y], [0.0; 2], 1000.0, 0.0, dx * dy, h, 0);
                    sys.kind[i] = WALL;
                    sys.normal[i] = [0.0, n];
                }
            }
        }
    });
    if x_c.is_none() {
        let end = ax.layer(layers - 1).1;
        let dc = ax.dx_coarse();
        let plane = WallPlane::<2> {
            axis: 0,
            side: -1.0,
            position: end,
            lo: [0.0, -4.0 * dc],
            hi: [0.0, height + 4.0 * dc],
            dx: dc,
            layers: 4,
        };
        sys.add_wall_plane(&plane, 1000.0, 0.0, 1.3 * dc, 0).unwrap();
    }
    sys
}

/// Mean pressure of the fluid particles with x in [lo, hi] (after a fresh evaluation).
fn plateau<const D: usize>(sys: &mut SphSystem<D>, lo: f64, hi: f64) -> f64 {
    sys.rebuild().unwrap();
    sys.evaluate().unwrap();
    let (mut s, mut n) = (0.0, 0);
    for i in 0..sys.len() {
        if sys.kind[i] != WALL && sys.x[i][0] >= lo && sys.x[i][0] <= hi {
            s += sys.p[i];
            n += 1;
        }
    }
    assert!(n > 3, "plateau [{lo}, {hi}] has {n} particles");
    s / n as f64
}

/// Result of one crossing: (transmitted plateau / p_H − 1, change of the plateau on the incident
/// side after the crossing / p_H, plateau on the incident side before it / p_H − 1).
type Crossing = (f64, f64, f64);

/// Sound speed of the shocked water at rest [m/s] (ρ_H from Rankine–Hugoniot, e_H = ½ u_p²), the
/// speed at which a reflected wave runs back through the plateau.
fn shocked_sound_speed() -> f64 {
    let w = MieGruneisen::water();
    let (us, _) = hugoniot();
    let rho_h = w.params().rho0 * us / (us - UP);
    Material::MieGruneisen(w)
        .pressure_sound_speed(rho_h, 0.5 * UP * UP)
        .unwrap()
        .1
}

/// Runs `sys` through the sample times `times` (ascending after sorting), taking at each the
/// plateau over its range; returns the plateaus in the order given.
fn sample<const D: usize>(sys: &mut SphSystem<D>, times: &[(f64, f64, f64)]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..times.len()).collect();
    order.sort_by(|&a, &b| times[a].0.partial_cmp(&times[b].0).unwrap());
    let mut out = vec![0.0; times.len()];
    for k in order {
        let (t, lo, hi) = times[k];
        sys.run_until(t, f64::INFINITY).unwrap();
        out[k] = plateau(sys, lo, hi);
    }
    out
}

/// A shock from the fine into the coarse region: slabs colliding at x = 0 (fine), the shock runs out
/// at Us − UP. The fine side [12, 22] DX is sampled when the shock reaches a_0 and again when the
/// waves reflected anywhere in the graded zone [a_0, a_G] have come back over it (at the shocked
/// sound speed); the coarse side [a_G + 4 Δ_c, x_s − 8 Δ_c] when the shock is 25 Δ_c past a_G.
fn fine_to_coarse<const D: usize>(ax: &GradedAxis, mut sys: SphSystem<D>) -> Crossing {
    let (us, p_h) = hugoniot();
    let (a0, ag, dc) = (ax.fine_end(), ax.graded_end(), ax.dx_coarse());
    let fine = (12.0 * DX, 22.0 * DX);
    let u = us - UP;
    let xs = ag + 25.0 * dc;
    let t_back = ag / u + (ag - fine.0) / shocked_sound_speed();
    let p = sample(
        &mut sys,
        &[
            (a0 / u, fine.0, fine.1),
            (t_back, fine.0, fine.1),
            (xs / u, ag + 4.0 * dc, xs - 8.0 * dc),
        ],
    );
    (p[2] / p_h - 1.0, (p[1] - p[0]) / p_h, p[0] / p_h - 1.0)
}

/// A shock from the coarse into the fine region: water at +UP hits a fixed wall at x_w = a_G +
/// 30 Δ_c (coarse); the shock runs back at Us − UP. The coarse side [x_w − 22, x_w − 12] Δ_c is
/// sampled when the shock reaches a_G and when the waves reflected in the graded zone have come
/// back over it; the fine side [x_s + 8 DX, a_0 − 3 DX] when the shock is at −a_0/2.
fn coarse_to_fine<const D: usize>(ax: &GradedAxis, mut sys: SphSystem<D>, x_w: f64) -> Crossing {
    let (us, p_h) = hugoniot();
    let (a0, ag, dc) = (ax.fine_end(), ax.graded_end(), ax.dx_coarse());
    let coarse = (x_w - 22.0 * dc, x_w - 12.0 * dc);
    let u = us - UP;
    let xs = -0.5 * a0;
    let t_back = (x_w - a0) / u + (coarse.1 - a0) / shocked_sound_speed();
    let p = sample(
        &mut sys,
        &[
            ((x_w - ag) / u, coarse.0, coarse.1),
            (t_back, coarse.0, coarse.1),
            ((x_w - xs) / u, xs + 8.0 * DX, a0 - 3.0 * DX),
        ],
    );
    (p[2] / p_h - 1.0, (p[1] - p[0]) / p_h, p[0] / p_h - 1.0)
}

fn check(what: &str, c: Crossing) {
    println!(
        "{what}: transmitted plateau {:+.2} % of p_H, reflected {:+.2} % of p_H (incident plateau {:+.2} %)",
        100.0 * c.0,
        100.0 * c.1,
        100.0 * c.2
    );
    assert!(
        c.0.abs() < 0.02,
        "{what}: transmitted strength off by {:.2} %",
        100.0 * c.0
    );
    assert!(c.1.abs() < 0.01, "{what}: reflection {:.2} %", 100.0 * c.1);
}

#[test]
fn planar_shock_crosses_2_to_1_and_4_to_1_gradings_in_1d() {
    for ratio in [2.0, 4.0] {
        let ax = axis(ratio);
        let half = ax.graded_end() + 40.0 * ax.dx_coarse();
        check(
            &format!("1-D {ratio}:1 fine -> coarse (q = {:.3})", ax.ratio()),
            fine_to_coarse(&ax, system_1d(&ax, half, Some(0.0))),
        );
        let x_w = ax.graded_end() + 30.0 * ax.dx_coarse();
        check(
            &format!("1-D {ratio}:1 coarse -> fine"),
            coarse_to_fine(&ax, system_1d(&ax, x_w, None), x_w),
        );
    }
}

#[test]
fn planar_shock_crosses_2_to_1_and_4_to_1_gradings_in_2d() {
    for ratio in [2.0, 4.0] {
        let ax = axis(ratio);
        // The strip is 24 coarse rows high: the number of rows of a column is the whole number
        // nearest to height/Δ, so it falls in jumps of 1/rows through the grading, and the jumps
        // reflect on their own (2:1: 2 % with 6 coarse rows, 1 % with 12; 4:1: 1.2 % with 16).
        let height = 24.0 * ax.dx_coarse();
        let half = ax.graded_end() + 32.0 * ax.dx_coarse();
        check(
            &format!("2-D {ratio}:1 fine -> coarse"),
            fine_to_coarse(&ax, system_2d(&ax, half, height, Some(0.0))),
        );
        let x_w = ax.graded_end() + 30.0 * ax.dx_coarse();
        check(
            &format!("2-D {ratio}:1 coarse -> fine"),
            coarse_to_fine(&ax, system_2d(&ax, x_w, height, None), x_w),
        );
    }
}

/// A 2-D strip of the 4:1 graded lattice (both sides of x = 0, 8 coarse rows), jittered by 20 % of
/// each cell's spacing, random velocities and densities, fixed unequal h = 1.3 √A (`h_factor` 0).
fn jittered_graded_blob(reconstruct: bool) -> SphSystem<2> {
    let ax = GradedAxis::new(DX, 6.0 * DX, 4.0 * DX, GRADING_RATIO).unwrap();
    let height = 8.0 * ax.dx_coarse();
    let half = ax.graded_end() + 4.0 * ax.dx_coarse();
    let mut p = params(Geometry::Cartesian, 2.0 * half, 2.0 * height);
    p.h_factor = 0.0;
    p.visc_reconstruct = reconstruct;
    let mut sys = SphSystem::<2>::new(p, vec![Material::MieGruneisen(MieGruneisen::water())]);
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    strip_cells(&ax, ax.layers_below(half), height, true, &mut |c| {
        let s = c.spacing();
        let x = c.centre();
        let x = [x[0] + 0.2 * s * rnd(), x[1] + 0.2 * s * rnd()];
        let rho = 1000.0 * (1.0 + 0.02 * rnd());
        let v = [50.0 * rnd(), 50.0 * rnd()];
        sys.add_fluid(x, v, rho, 1.0e3 * (1.0 + rnd()), 1000.0 * c.area(), 1.3 * s, 0);
    });
    sys
}

#[test]
fn unequal_smoothing_lengths_conserve_momentum_and_energy_to_round_off() {
    for reconstruct in [false, true] {
        let mut sys = jittered_graded_blob(reconstruct);
        let hs = sys.h.iter().fold((f64::MAX, 0.0f64), |a, &h| (a.0.min(h), a.1.max(h)));
        sys.rebuild().unwrap();
        sys.evaluate().unwrap();
        // Semi-discrete balances: Σ m a = 0 (pair forces antisymmetric with h̄_ij = (h_i + h_j)/2)
        // and Σ m (v·a + de/dt) = 0 (the pair work terms add up to the pair forces' work).
        let (mut f, mut fs, mut pw, mut pws) = ([0.0f64; 2], 0.0, 0.0, 0.0);
        for i in 0..sys.len() {
            let (m, r) = (sys.m[i], sys.rates()[i]);
            for (a, fa) in f.iter_mut().enumerate() {
                *fa += m * r.dv[a];
                fs += (m * r.dv[a]).abs();
                pw += m * sys.v[i][a] * r.dv[a];
                pws += (m * sys.v[i][a] * r.dv[a]).abs();
            }
            pw += m * r.de;
            pws += (m * r.de).abs();
        }
        println!(
            "h from {:.3} to {:.3} mm, reconstruct {reconstruct}: |Σ m a|/Σ|m a| = {:.1e}, {:.1e}; \
             |Σ m (v·a + ė)|/Σ|…| = {:.1e}",
            hs.0 * 1e3,
            hs.1 * 1e3,
            f[0].abs() / fs,
            f[1].abs() / fs,
            pw.abs() / pws
        );
        assert!(hs.1 / hs.0 > 3.0, "h must vary");
        assert!(f[0].abs() < 1e-13 * fs && f[1].abs() < 1e-13 * fs, "momentum rate");
        assert!(pw.abs() < 1e-13 * pws, "energy rate");
        // Through steps: mass exactly, momentum to round-off.
        let t0 = sys.totals();
        for _ in 0..20 {
            sys.step(f64::INFINITY).unwrap();
        }
        let t1 = sys.totals();
        assert_eq!(t0.mass, t1.mass);
        let ps: f64 = (0..sys.len())
            .map(|i| sys.m[i] * (sys.v[i][0].abs() + sys.v[i][1].abs()))
            .sum();
        for a in 0..2 {
            assert!((t1.momentum[a] - t0.momentum[a]).abs() < 1e-13 * ps, "momentum drift");
        }
    }
}
