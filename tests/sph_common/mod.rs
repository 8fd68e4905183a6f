//! Test problems shared by several SPH validation tests (each test sets its own solver options
//! through the `configure` closure and asserts against its own oracle).

#![allow(dead_code)]

use undex::driver::sph_par::SphSystem;
use undex::eos::{Eos, IdealGas, IdealGasParams, Material, MieGruneisen, Tait, TaitParams};
use undex::sph::walls::WallPlane;
use undex::sph::{Geometry, SphParams, WallDensity, WallSlip};

/// Depth H [m], width [m] and gravity g [m/s²] of [`hydrostatic_tank`].
pub const TANK: (f64, f64, f64) = (0.1, 0.1, 9.81);

/// The hydrostatic tank of Adami, Hu & Adams 2012 (JCP 231:7057, §6): 20 × 20 particles of weakly
/// compressible Tait water (c0 = 10 √(gH)) at rest in exact hydrostatic equilibrium, dummy walls
/// (four layers, no slip, seed-eq.-9 density) below and on both sides, α = 0.5, β = 0, fixed h.
/// `configure` adjusts the parameters before the particles are added. Returns the system and the
/// reference time √(H/g) [s].
pub fn hydrostatic_tank(configure: impl FnOnce(&mut SphParams)) -> (SphSystem<2>, f64) {
    let (h_w, w, g) = TANK;
    let n = 20;
    let dx = h_w / n as f64;
    let c0 = 10.0 * (g * h_w).sqrt();
    let tait = TaitParams {
        rho0: 1000.0,
        b0: 1000.0 * c0 * c0 / 7.0,
        gamma: 7.0,
        p_background: 0.0,
    };
    let water = Tait::new(tait).unwrap();
    let mut p = SphParams::new(Geometry::Cartesian, [-0.03, -0.03, 0.0], [w + 0.03, 0.2, 0.0]);
    p.gravity = [0.0, -g, 0.0];
    // α = 0.5 damps the start-up acoustic transient (the static answer does not depend on it; with
    // α = 0.1 the residual acoustic noise after 8 t_ref gave 3.7 %).
    p.alpha = 0.5;
    p.beta = 0.0;
    p.h_factor = 0.0; // constant h
    p.wall_density = WallDensity::Tait;
    p.wall_tait = [1000.0, tait.b0, 7.0];
    p.wall_slip = WallSlip::NoSlip;
    configure(&mut p);
    let mut sys = SphSystem::<2>::new(p, vec![Material::Tait(water)]);
    let h = 1.3 * dx;
    for i in 0..n {
        for j in 0..n {
            let x = [(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx];
            let rho = water.density_from_pressure(1000.0 * g * (h_w - x[1])).unwrap();
            sys.add_fluid(x, [0.0, 0.0], rho, 0.0, 1000.0 * dx * dx, h, 0);
        }
    }
    for (axis, side, position, lo, hi) in [
        (1, 1.0, 0.0, [-4.0 * dx, 0.0], [w + 4.0 * dx, 0.0]),
        (0, 1.0, 0.0, [0.0, 0.0], [0.0, 0.15]),
        (0, -1.0, w, [0.0, 0.0], [0.0, 0.15]),
    ] {
        let pl = WallPlane {
            axis,
            side,
            position,
            lo,
            hi,
            dx,
            layers: 4,
        };
        sys.add_wall_plane(&pl, 1000.0, 0.0, h, 0).unwrap();
    }
    (sys, (h_w / g).sqrt())
}

/// How far the tank of [`hydrostatic_tank`] is from hydrostatics (after `rebuild` + `evaluate`).
pub struct TankError {
    /// max over the fluid of |p − ρ g (H − y)|/(ρ g H) [-].
    pub worst: f64,
    /// Height of that particle [m].
    pub worst_y: f64,
    /// Fluid particles through a wall (y ≤ 0, x ≤ 0 or x ≥ width).
    pub through: usize,
    /// Largest fluid speed [m/s].
    pub vmax: f64,
}

/// The hydrostatic error of the tank `sys` (oracle p = ρ g (H − y), ρ = 1000 kg/m³).
pub fn tank_error(sys: &SphSystem<2>) -> TankError {
    let (h_w, w, g) = TANK;
    let rgh = 1000.0 * g * h_w;
    let mut e = TankError {
        worst: 0.0,
        worst_y: 0.0,
        through: 0,
        vmax: 0.0,
    };
    for i in 0..sys.len() {
        if sys.kind[i] != undex::sph::FLUID {
            continue;
        }
        let [x, y] = sys.x[i];
        if y <= 0.0 || x <= 0.0 || x >= w {
            e.through += 1;
        }
        let err = (sys.p[i] - 1000.0 * g * (h_w - y)).abs() / rgh;
        if err > e.worst {
            e.worst = err;
            e.worst_y = y;
        }
        e.vmax = e.vmax.max((sys.v[i][0].powi(2) + sys.v[i][1].powi(2)).sqrt());
    }
    e
}

/// What [`acoustic_pulse`] measured.
pub struct Pulse {
    /// Peak p' after / peak p' before [-].
    pub ratio: f64,
    /// Relative drift of the total energy [-].
    pub energy_drift: f64,
    /// Sound speed [m/s] and smoothing length [m] of the background state.
    pub c: f64,
    /// Smoothing length of the background [m].
    pub h: f64,
    /// Time run [s].
    pub t: f64,
}

/// A weak planar acoustic pulse (simple wave: u = p'/(ρ0 c0)) in Mie–Grüneisen water at 1 MPa,
/// 1-D, 400 particles per metre on a 2 m column with open ends at the background pressure, Gaussian
/// p' = 0.1 MPa exp(−((x − 0.5)/σ)²), σ = 0.05 m (20 particles), travelling to +x; α = 1, β = 10,
/// κ = 1.3, C = 0.3 unless `configure` changes them; run until it has travelled `travel` metres.
pub fn acoustic_pulse(travel: f64, configure: impl FnOnce(&mut SphParams)) -> Pulse {
    let water = MieGruneisen::water();
    let wp = *water.params();
    let (rho0, c0) = (wp.rho0, wp.c0);
    let n_per_m = 400.0;
    let dx = 1.0 / n_per_m;
    let len = 2.0;
    let mut p = SphParams::new(Geometry::Cartesian, [-0.5, 0.0, 0.0], [len + 0.5, 0.0, 0.0]);
    p.alpha = 1.0;
    p.beta = 10.0;
    p.h_factor = 1.3;
    p.cfl = 0.3;
    // The column's free ends stand at the background pressure (open boundaries).
    p.p_background = 1.0e6;
    configure(&mut p);
    let mut sys = SphSystem::<1>::new(p, vec![Material::MieGruneisen(water)]);
    let p_bg = 1.0e6;
    let e_bg = p_bg / (wp.gamma0 * rho0);
    let (amp, sig) = (1.0e5, 0.05);
    let n = (len * n_per_m) as usize;
    for i in 0..n {
        let x = (i as f64 + 0.5) * dx;
        let pp = amp * (-((x - 0.5) / sig).powi(2)).exp();
        // Simple wave: ρ' = p'/c0², u = p'/(ρ0 c0), isentropic (e from de = p/ρ² dρ ≈ p_bg ρ'/ρ0²).
        let rho = rho0 + pp / (c0 * c0);
        let e = e_bg + p_bg * (rho - rho0) / (rho0 * rho0);
        sys.add_fluid([x], [pp / (rho0 * c0)], rho, e, rho * dx, 1.3 * dx, 0);
    }
    sys.rebuild().unwrap();
    sys.evaluate().unwrap();
    let peak = |s: &SphSystem<1>| {
        s.p.iter()
            .zip(&s.x)
            .filter(|(_, x)| x[0] > 0.1 && x[0] < len - 0.1)
            .map(|(p, _)| p - p_bg)
            .fold(f64::MIN, f64::max)
    };
    let p_start = peak(&sys);
    let e0 = sys.totals().energy;
    let (c, h) = (sys.c[n - 1], sys.h[n - 1]);
    let t0 = sys.t;
    sys.run_until(travel / c0, f64::INFINITY).unwrap();
    sys.rebuild().unwrap();
    sys.evaluate().unwrap();
    Pulse {
        ratio: peak(&sys) / p_start,
        energy_drift: (sys.totals().energy - e0).abs() / e0,
        c,
        h,
        t: sys.t - t0,
    }
}

/// A 10 cm Mie–Grüneisen water slab of `n` particles on x > 0 moving at `v_fluid` [m/s], against a
/// four-layer dummy wall at x = 0 moving at `v_wall` [m/s] (1-D, α = 1, β = 10, wall density by the
/// EoS inverse); `configure` sets the rest (slip condition, options).
pub fn slab_at_wall(n: usize, v_fluid: f64, v_wall: f64, configure: impl FnOnce(&mut SphParams)) -> SphSystem<1> {
    let water = MieGruneisen::water();
    let dx = 0.1 / n as f64;
    let mut p = SphParams::new(Geometry::Cartesian, [-0.05, 0.0, 0.0], [0.2, 0.0, 0.0]);
    p.alpha = 1.0;
    p.beta = 10.0;
    p.wall_density = WallDensity::MaterialInverse;
    configure(&mut p);
    let mut sys = SphSystem::<1>::new(p, vec![Material::MieGruneisen(water)]);
    for i in 0..n {
        sys.add_fluid(
            [(i as f64 + 0.5) * dx],
            [v_fluid],
            1000.0,
            0.0,
            1000.0 * dx,
            1.3 * dx,
            0,
        );
    }
    let plane = WallPlane {
        axis: 0,
        side: 1.0,
        position: 0.0,
        lo: [0.0],
        hi: [0.0],
        dx,
        layers: 4,
    };
    let walls = sys.add_wall_plane(&plane, 1000.0, 0.0, 1.3 * dx, 0).unwrap();
    for w in walls {
        sys.v[w] = [v_wall];
    }
    sys
}

/// A gas sphere in a ball of water, axisymmetric (`tests/sph_interface.rs`,
/// `tests/sph_contact_bubble.rs`): ideal gas γ = 1.4 of density `rho_g` [kg/m³] and specific energy
/// `e_g` [J/kg] inside r < `r_gas` (material 0), Steinberg water at rest at 1000 kg/m³ and
/// 101 325 Pa out to `r_out` (material 1, free surface beyond), on one uniform lattice of spacing
/// `dx` [m] (cell centres, ring masses of the lattice, h = 1.3 dx), α = 1, β = 10, κ = 1.3, in the
/// box 0 ≤ r, |z| ≤ `r_out` + 10 dx. `configure` adjusts the parameters before the particles are
/// added.
pub fn gas_sphere_in_water(
    dx: f64,
    r_gas: f64,
    r_out: f64,
    rho_g: f64,
    e_g: f64,
    configure: impl FnOnce(&mut SphParams),
) -> SphSystem<2> {
    let gas = IdealGas::new(IdealGasParams { gamma: 1.4 }).unwrap();
    let water = MieGruneisen::water();
    let e_w = water.energy_from_density_pressure(1000.0, 101_325.0).unwrap();
    let l = r_out + 10.0 * dx;
    let mut p = SphParams::new(Geometry::Axisymmetric, [0.0, -l, 0.0], [l, l, 0.0]);
    p.alpha = 1.0;
    p.beta = 10.0;
    p.h_factor = 1.3;
    configure(&mut p);
    let mut sys = SphSystem::<2>::new(p, vec![Material::IdealGas(gas), Material::MieGruneisen(water)]);
    let n = (r_out / dx).ceil() as i64;
    for i in 0..n {
        for j in -n..n {
            let x = [(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx];
            let r = (x[0] * x[0] + x[1] * x[1]).sqrt();
            if r > r_out {
                continue;
            }
            let (rho, e, mat) = if r < r_gas { (rho_g, e_g, 0) } else { (1000.0, e_w, 1) };
            let m = sys.lattice_mass(&x, rho, dx);
            sys.add_fluid(x, [0.0, 0.0], rho, e, m, 1.3 * dx, mat);
        }
    }
    sys
}
