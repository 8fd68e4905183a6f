//! A rigid wall that holds (issue 10 item 2): at the stage-3 resolution and with the stage-3 solver
//! settings (4 mm spacing, h = 1.3 dx, axisymmetric, Mie–Grüneisen water, the seed-eq.-15 bubble
//! gas as an ideal gas with γ = 1.25, α = 0.1, β = 1, the Riemann contact between gas and water,
//! the far-field background pressure, four layers of Adami dummies with the seed-eq.-9 density),
//!
//! * a water jet at 100 m/s onto a plate, and
//! * a light-gas column (ρ = 1 kg/m³) under water, both driven onto the plate at 100 m/s,
//!
//! keep every fluid particle in front of the wall surface for the whole run (oracle: the geometry:
//! a rigid wall is impermeable), the water at least 0.5 dx from it by the pressure wall alone (the
//! wall constraint `walls::hold_off` never acts on it), and a particle put behind the wall is
//! reported as `Error::WallPenetrated` with its index and position, never carried on silently.

use undex::driver::sph_par::SphSystem;
use undex::eos::{Eos, IdealGas, IdealGasParams, Material, MieGruneisen, Tait};
use undex::sph::walls::{WallPlane, HOLD_FRACTION};
use undex::sph::{DensityDiffusion, Geometry, SphParams, WallDensity, FLUID};
use undex::Error;

const DX: f64 = 4.0e-3;
const GAS: u32 = 0;
const WATER: u32 = 1;
/// Far-field pressure at 1 m depth [Pa].
const P_INF: f64 = 101_325.0 + 1000.0 * 9.81;
/// Seed eq. (15) gas at ρ = 1 kg/m³: 1.39e5 × 1^1.25 Pa.
const P_GAS: f64 = 1.39e5;

/// Stage-3 solver settings (`driver::jet_stage::build_jet`) with the plate surface at z = 0.
fn params(dd: DensityDiffusion) -> SphParams {
    let mut p = SphParams::new(Geometry::Axisymmetric, [0.0, -0.1, 0.0], [1.0, 1.0, 0.0]);
    p.alpha = 0.1;
    p.beta = 1.0;
    p.h_factor = 1.3;
    p.cfl = 0.3;
    p.gravity = [0.0, -9.81, 0.0];
    p.p_background = P_INF;
    p.wall_density = WallDensity::Tait;
    p.wall_p_default = P_INF;
    p.contact_riemann = true;
    p.density_diffusion = dd;
    p.wall_riemann = true;
    p
}

/// A column r < `radius` of `n_gas` gas rows on the plate (z > 0) under `n_water` water rows, all
/// moving down at `speed` [m/s], over a plate of radius 0.12 m.
fn column(radius: f64, n_gas: usize, n_water: usize, speed: f64, dd: DensityDiffusion) -> SphSystem<2> {
    let gas = IdealGas::new(IdealGasParams { gamma: 1.25 }).unwrap();
    let water = MieGruneisen::water();
    let mut sys = SphSystem::<2>::new(params(dd), vec![Material::IdealGas(gas), Material::MieGruneisen(water)]);
    let tait = Tait::water();
    let ni = (radius / DX).round() as usize;
    let h = 1.3 * DX;
    let e_g = gas.energy_from_density_pressure(1.0, P_GAS).unwrap();
    let rho_w = tait.density_from_pressure(P_INF).unwrap();
    let e_w = water.energy_from_density_pressure(rho_w, P_INF).unwrap();
    for j in 0..n_gas + n_water {
        for i in 0..ni {
            let x = [(i as f64 + 0.5) * DX, (j as f64 + 0.5) * DX];
            let v = [0.0, -speed];
            if j < n_gas {
                let m = sys.lattice_mass(&x, 1.0, DX);
                sys.add_fluid(x, v, 1.0, e_g, m, h, GAS);
            } else {
                let m = sys.lattice_mass(&x, rho_w, DX);
                sys.add_fluid(x, v, rho_w, e_w, m, h, WATER);
            }
        }
    }
    let plane = WallPlane::<2> {
        axis: 1,
        side: 1.0,
        position: 0.0,
        lo: [0.0, 0.0],
        hi: [0.12, 0.0],
        dx: DX,
        layers: 4,
    };
    sys.add_wall_plane(&plane, tait.params().rho0, 0.0, h, WATER).unwrap();
    sys.params.wall_surface = Some(plane.surface());
    sys
}

/// The least distances over a run, per material (gas, water).
struct Least {
    /// In units of DX.
    dx: [f64; 2],
    /// In units of the particle's own spacing V^{1/2} = h/κ (meridian area V).
    own: [f64; 2],
    /// Steps taken.
    steps: usize,
    /// Step ends at which a particle of the material stood inside the hold zone of the wall
    /// constraint (closer than `HOLD_FRACTION` of its own spacing: `walls::hold_off` acted or may have).
    held: [usize; 2],
}

/// Runs `sys` for `duration` [s], tracking after every step the least distance of the fluid
/// particles over the plate from its surface z = 0.
fn least_distance(sys: &mut SphSystem<2>, duration: f64) -> Result<Least, Error> {
    let t_end = sys.t + duration;
    let mut l = Least {
        dx: [f64::INFINITY; 2],
        own: [f64::INFINITY; 2],
        steps: 0,
        held: [0; 2],
    };
    while sys.t < t_end * (1.0 - 1e-12) {
        sys.step(t_end - sys.t)?;
        l.steps += 1;
        let mut in_zone = [false; 2];
        for i in 0..sys.len() {
            if sys.kind[i] == FLUID && sys.x[i][0] < 0.12 {
                let m = sys.mat[i] as usize;
                l.dx[m] = l.dx[m].min(sys.x[i][1] / DX);
                l.own[m] = l.own[m].min(sys.x[i][1] / (sys.h[i] / 1.3));
                if sys.x[i][1] < HOLD_FRACTION * sys.h[i] / 1.3 * (1.0 + 1e-9) {
                    in_zone[m] = true;
                }
            }
        }
        for (held, z) in l.held.iter_mut().zip(in_zone) {
            *held += z as usize;
        }
    }
    Ok(l)
}

#[test]
fn water_jet_at_100_m_s_stays_off_the_plate() {
    // A water jet of radius 2 cm, 6 cm long, 1.5 dx above the plate, at 100 m/s (water hammer
    // ρ c u ≈ 150 MPa on impact), for 0.4 ms (the jet flattens into a radial sheet).
    let mut sys = column(0.02, 0, 15, 100.0, DensityDiffusion::Fourtakas { delta: 0.1 });
    for i in 0..sys.len() {
        if sys.kind[i] == FLUID {
            sys.x[i][1] += 1.0 * DX;
        }
    }
    let l = least_distance(&mut sys, 0.4e-3).unwrap_or_else(|e| panic!("{e}"));
    let water = l.dx[WATER as usize];
    println!(
        "water jet 100 m/s: least distance of a water particle to the plate {water:.3} dx ({} steps, {} with water in the hold zone)",
        l.steps, l.held[1]
    );
    assert!(water >= 0.5, "water at {water} dx from the plate");
    assert_eq!(
        l.held[WATER as usize], 0,
        "the wall constraint held water: the pressure wall did not"
    );
}

#[test]
fn light_gas_under_water_driven_onto_the_plate_stays_off_it() {
    // Without the wall constraint (`walls::hold_off`; before it, with the Riemann wall and δ-SPH)
    // a gas particle crossed the surface after 0.14 ms: the gas on the axis, squeezed to ρ ≈ 41
    // kg/m³ (its spacing 1.45 mm against the dummies' 4 mm) at p = 1.4e7 Pa, was pressed by the
    // water above (−1.3e8 m/s² from the water pairs, −0.6e8 from the gas pairs) slightly harder
    // than the dummies pushed back (+1.9e8 m/s²): close to a dummy, whose kernel gradient vanishes
    // at zero distance, the pressure wall cannot hold a particle much smaller than its dummies.
    // Three rows of gas at ρ = 1 kg/m³ (seed eq. 15 pressure) under a 2 cm water column, radius
    // 4 cm, all at 100 m/s onto the plate, for 0.4 ms: the gas is squeezed into a film between
    // the water and the plate (the stage-3 situation at jet impact).
    let mut sys = column(0.04, 3, 5, 100.0, DensityDiffusion::Fourtakas { delta: 0.1 });
    let l = least_distance(&mut sys, 0.4e-3).unwrap_or_else(|e| panic!("{e}"));
    let [gas, water] = l.dx;
    let gas_own = l.own[GAS as usize];
    println!(
        "gas column under water at 100 m/s: least distance to the plate {gas:.3} dx (gas; {gas_own:.3} of its own \
         spacing), {water:.3} dx (water), {} steps, held: gas {} water {}",
        l.steps, l.held[0], l.held[1]
    );
    // Impermeability (the oracle is the geometry): no gas or water particle ever behind the
    // surface (a crossing would also have stopped the run with `Error::WallPenetrated`). The gas
    // is squeezed into a film tens of times denser than it started, far thinner than dx, so its
    // distance counts in its own spacing; there the constraint keeps its cell off the plate by
    // definition (≥ HOLD_FRACTION of its spacing), so that number is printed, not asserted.
    assert!(gas > 0.0 && gas_own > 0.0, "gas behind the plate: {gas} dx");
    // The water is held by the pressure wall alone: ≥ 0.5 dx and never inside the hold zone.
    assert!(water >= 0.5, "water at {water} dx from the plate");
    assert_eq!(l.held[WATER as usize], 0, "the constraint held water");
    assert!(
        l.held[GAS as usize] > 0,
        "the gas never reached the hold zone: the case does not test the constraint"
    );
}

#[test]
fn a_particle_behind_the_wall_is_an_error_with_its_index_and_position() {
    let mut sys = column(0.02, 0, 3, 0.0, DensityDiffusion::Off);
    let k = 4;
    sys.x[k][1] = -0.3 * DX;
    match sys.step(1e-7) {
        Err(Error::WallPenetrated {
            particle,
            position,
            depth,
        }) => {
            println!("leak reported: particle {particle} at {position:?}, {depth:.3e} m behind the surface");
            assert_eq!(particle, k);
            assert!((position[1] + 0.3 * DX).abs() < 1e-2 * DX && (depth - 0.3 * DX).abs() < 1e-2 * DX);
        }
        other => panic!("expected WallPenetrated, got {other:?}"),
    }
}
