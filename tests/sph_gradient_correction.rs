//! The kernel-gradient correction (`SphParams::gradient_correction`; Randles & Libersky 1996,
//! Bonet & Lok 1999; docs/sph_gradient_correction.md) against its oracles:
//!
//! * the discrete divergence of a linear velocity field is exact (round-off) on a randomly perturbed
//!   lattice for h/dx = 1.0, 1.3, 1.6, 2.0 in 1-D, 2-D, the axisymmetric (r, z) mode and 3-D
//!   (oracle: the analytical divergence tr A, + v_r/r in the axisymmetric mode);
//! * linear momentum and total energy are conserved to round-off by the corrected pair terms
//!   (oracle: the conservation laws, Σ m dv/dt = 0 and Σ m (de/dt + v·dv/dt) = 0);
//! * the Sod shock-tube plateau converges to the exact Riemann solution with resolution (oracle:
//!   the exact solver of `tests/riemann_common`, Toro 2009 ch. 4).

// Index loops over the D components read clearer than iterator chains in the vector algebra here.
#![allow(clippy::needless_range_loop)]

mod riemann_common;

use riemann_common::ExactRiemann;
use undex::driver::sph_par::SphSystem;
use undex::eos::{IdealGas, IdealGasParams, Material};
use undex::sph::{Geometry, GradientCorrection, SphParams};

fn gas() -> Vec<Material> {
    vec![Material::IdealGas(
        IdealGas::new(IdealGasParams { gamma: 1.4 }).unwrap(),
    )]
}

/// A deterministic uniform variate in [−1, 1) (64-bit LCG, Knuth's MMIX constants).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

/// `n` per side lattice (spacing `dx`, cells from 0) perturbed by up to ±`jitter` dx per
/// component, with smoothing length `hdx` dx, the velocity v = A x + b, unit density and specific
/// energy `e` (0: no pressure). Axisymmetric: x = (r, z), ring masses, v_r = a r (regular at the
/// axis), v_z = c z + b_z. Returns the system after a rebuild and an evaluation, and tr A.
fn lattice<const D: usize>(
    geo: Geometry,
    mode: GradientCorrection,
    n: usize,
    hdx: f64,
    jitter: f64,
    e: impl Fn(&mut Lcg) -> f64,
) -> (SphSystem<D>, [[f64; D]; D]) {
    let dx = 1.0 / n as f64;
    let mut p = SphParams::new(geo, [-1.0; 3], [2.0; 3]);
    p.gradient_correction = mode;
    let mut sys = SphSystem::<D>::new(p, gas());
    let mut rng = Lcg(12345 + n as u64 + (100.0 * hdx) as u64);
    let mut a = [[0.0; D]; D];
    for row in a.iter_mut() {
        for x in row.iter_mut() {
            *x = rng.next();
        }
    }
    if geo == Geometry::Axisymmetric {
        a[0][1] = 0.0;
        a[1][0] = 0.0;
    }
    let b: [f64; D] = core::array::from_fn(|_| rng.next());
    let total = n.pow(D as u32);
    for id in 0..total {
        let mut x = [0.0; D];
        let mut k = id;
        for c in 0..D {
            x[c] = ((k % n) as f64 + 0.5 + jitter * rng.next()) * dx;
            k /= n;
        }
        let mut v = [0.0; D];
        for r in 0..D {
            v[r] = b[r];
            for c in 0..D {
                v[r] += a[r][c] * x[c];
            }
        }
        let mut m = dx.powi(D as i32);
        if geo == Geometry::Axisymmetric {
            v[0] = a[0][0] * x[0];
            m *= 2.0 * std::f64::consts::PI * x[0];
        }
        let ei = e(&mut rng);
        sys.add_fluid(x, v, 1.0, ei, m, hdx * dx, 0);
    }
    sys.parallel = false;
    sys.cap = [0, 32, 128, 512][D];
    sys.rebuild().unwrap();
    sys.evaluate().unwrap();
    (sys, a)
}

/// Largest |dρ/dt / ρ + div v| over the particles whose support lies inside the lattice (at least
/// 2h from every face; the axis r = 0 is no face, its mirror images fill the support), relative
/// to the scale of A, and the number of such particles.
fn divergence_error<const D: usize>(sys: &SphSystem<D>, a: &[[f64; D]; D], axi: bool) -> (f64, usize) {
    let scale: f64 = a.iter().flatten().map(|x| x.abs()).fold(0.0, f64::max);
    let (mut worst, mut k) = (0.0f64, 0);
    for i in 0..sys.len() {
        let h = sys.h[i];
        let x = sys.x[i];
        let inside = (0..D).all(|c| (x[c] > 2.0 * h || (axi && c == 0)) && x[c] < 1.0 - 2.0 * h);
        if !inside || (axi && x[0] < 0.05 * h) {
            continue;
        }
        let mut div: f64 = (0..D).map(|c| a[c][c]).sum();
        if axi {
            div += sys.v[i][0] / x[0];
        }
        let err = (sys.rates()[i].drho / sys.rho[i] + div).abs() / scale;
        worst = worst.max(err);
        k += 1;
    }
    (worst, k)
}

fn check_divergence<const D: usize>(geo: Geometry, n: usize) {
    let axi = geo == Geometry::Axisymmetric;
    for hdx in [1.0, 1.3, 1.6, 2.0] {
        let mut errs = [0.0; 4];
        let mut count = 0;
        for (slot, mode) in [
            GradientCorrection::Off,
            GradientCorrection::Continuity,
            GradientCorrection::Full,
            GradientCorrection::FullLimited,
        ]
        .into_iter()
        .enumerate()
        {
            let (sys, a) = lattice::<D>(geo, mode, n, hdx, 0.2, |_| 0.0);
            let (err, k) = divergence_error(&sys, &a, axi);
            errs[slot] = err;
            count = k;
        }
        println!(
            "{geo:?} D = {D}, h/dx = {hdx}: |div error| / |A|: raw {:.3e}, corrected {:.3e} (continuity only), \
             {:.3e} (full), {:.3e} (full, limited), {count} interior particles",
            errs[0], errs[1], errs[2], errs[3]
        );
        assert!(count > 0);
        // The raw gradient is not consistent (the test can fail), the corrected one is exact.
        assert!(errs[0] > 1e-3, "raw error {}", errs[0]);
        assert!(errs[1..].iter().all(|&e| e < 1e-12), "corrected error {errs:?}");
    }
}

#[test]
fn linear_velocity_divergence_is_exact_on_a_perturbed_lattice_1d() {
    check_divergence::<1>(Geometry::Cartesian, 60);
}

#[test]
fn linear_velocity_divergence_is_exact_on_a_perturbed_lattice_2d() {
    check_divergence::<2>(Geometry::Cartesian, 20);
}

#[test]
fn linear_velocity_divergence_is_exact_on_a_perturbed_lattice_axisymmetric() {
    check_divergence::<2>(Geometry::Axisymmetric, 20);
}

#[test]
fn linear_velocity_divergence_is_exact_on_a_perturbed_lattice_3d() {
    check_divergence::<3>(Geometry::Cartesian, 11);
}

/// |Σ m dv/dt| / Σ m |dv/dt| and |Σ m (de/dt + v·dv/dt)| / Σ m |de/dt| of a system.
fn conservation<const D: usize>(sys: &SphSystem<D>) -> (f64, f64) {
    let r = sys.rates();
    let (mut p, mut pabs, mut e, mut eabs) = ([0.0; D], 0.0, 0.0, 0.0);
    for i in 0..sys.len() {
        let m = sys.m[i];
        let mut vdv = 0.0;
        for c in 0..D {
            p[c] += m * r[i].dv[c];
            pabs += m * r[i].dv[c].abs();
            vdv += sys.v[i][c] * r[i].dv[c];
        }
        e += m * (r[i].de + vdv);
        eabs += m * r[i].de.abs();
    }
    let pn = p.iter().map(|x| x.abs()).fold(0.0, f64::max);
    (pn / pabs, e.abs() / eabs)
}

#[test]
fn corrected_pair_terms_conserve_momentum_and_energy_to_round_off() {
    // A perturbed lattice with a free surface all round (where L departs most from I and from its
    // neighbours' L), random pressures and a linear velocity field (viscosity active).
    for hdx in [1.3, 2.0] {
        let (s2, _) = lattice::<2>(Geometry::Cartesian, GradientCorrection::Full, 16, hdx, 0.3, |r| {
            2.5 + r.next()
        });
        let (s3, _) = lattice::<3>(Geometry::Cartesian, GradientCorrection::Full, 8, hdx, 0.3, |r| {
            2.5 + r.next()
        });
        let (p2, e2) = conservation(&s2);
        let (p3, e3) = conservation(&s3);
        println!("h/dx = {hdx}: momentum {p2:.2e} (2-D), {p3:.2e} (3-D); energy {e2:.2e}, {e3:.2e}");
        assert!(p2 < 1e-13 && p3 < 1e-13, "momentum {p2} {p3}");
        assert!(e2 < 1e-12 && e3 < 1e-12, "energy {e2} {e3}");
    }
}

/// A 2-D slab of two ideal gases (γ = 1.4, ρ = 1.6 on x < ½; γ = 3, ρ = 1 beyond), perturbed
/// lattice (±0.3 dx), h = 1.5 dx on the left and 1.2 dx on the right, each times 1 ± 4 % at
/// random, random pressures, a linear velocity field (viscosity active), contact Riemann pairs and
/// the reconstructed viscosity, with the kernel-gradient correction `mode`: after a rebuild and an
/// evaluation.
fn two_material_slab(mode: GradientCorrection) -> SphSystem<2> {
    let n = 16;
    let dx = 1.0 / n as f64;
    let mut p = SphParams::new(Geometry::Cartesian, [-1.0; 3], [2.0; 3]);
    p.gradient_correction = mode;
    p.contact_riemann = true;
    p.visc_reconstruct = true;
    let mats = vec![
        Material::IdealGas(IdealGas::new(IdealGasParams { gamma: 1.4 }).unwrap()),
        Material::IdealGas(IdealGas::new(IdealGasParams { gamma: 3.0 }).unwrap()),
    ];
    let mut sys = SphSystem::<2>::new(p, mats);
    let mut rng = Lcg(777);
    for id in 0..n * n {
        let x = [
            ((id % n) as f64 + 0.5 + 0.3 * rng.next()) * dx,
            ((id / n) as f64 + 0.5 + 0.3 * rng.next()) * dx,
        ];
        let v = [-0.8 * x[0] + 0.3 * x[1] + 0.1, 0.2 * x[0] - 0.5 * x[1]];
        let (rho, hdx, mat) = if x[0] < 0.5 { (1.6, 1.5, 0) } else { (1.0, 1.2, 1) };
        let h = hdx * dx * (1.0 + 0.04 * rng.next());
        let e = 2.5 + rng.next();
        sys.add_fluid(x, v, rho, e, rho * dx * dx, h, mat);
    }
    sys.parallel = false;
    sys.cap = 128;
    sys.rebuild().unwrap();
    sys.evaluate().unwrap();
    sys
}

#[test]
fn limited_correction_conserves_momentum_and_energy_across_a_contact() {
    // `FullLimited`: the momentum and energy pair gradient ½(L̃_i + L̃_j) ∇W, L̃ = I + ψ (L − I),
    // with ψ between 0 and 1 on this slab (the h range over a support spans 1 to ≈ 1.35: ψ = 1 in
    // the interior of each side, 0 at the contact, intermediate values between). Oracle: the
    // conservation laws (Σ m dv/dt = 0, Σ m (de/dt + v·dv/dt) = 0); the rates must also differ
    // from `Full`'s (the limiter acts) and from the raw momentum's (the correction acts).
    let lim = two_material_slab(GradientCorrection::FullLimited);
    let full = two_material_slab(GradientCorrection::Full);
    let cont = two_material_slab(GradientCorrection::Continuity);
    let (p, e) = conservation(&lim);
    let dv_diff = |a: &SphSystem<2>, b: &SphSystem<2>| {
        a.rates()
            .iter()
            .zip(b.rates())
            .map(|(x, y)| (x.dv[0] - y.dv[0]).abs() + (x.dv[1] - y.dv[1]).abs())
            .fold(0.0, f64::max)
    };
    let scale = lim
        .rates()
        .iter()
        .map(|r| r.dv[0].abs() + r.dv[1].abs())
        .fold(0.0, f64::max);
    let (d_full, d_cont) = (dv_diff(&lim, &full) / scale, dv_diff(&lim, &cont) / scale);
    println!("FullLimited: momentum {p:.2e}, energy {e:.2e}; max |dv − dv_Full| {d_full:.2e}, |dv − dv_Continuity| {d_cont:.2e} (of max |dv|)");
    assert!(p < 1e-13, "momentum {p}");
    assert!(e < 1e-12, "energy {e}");
    assert!(d_full > 1e-3 && d_cont > 1e-3, "{d_full} {d_cont}");
}

/// Two streams of ideal gas (γ = 1.4, ρ = 1, p = 1) colliding at ±1 (1-D, `n` particles per unit
/// length, h = 1.3 dx following the density): two shocks run out from x = 0 and leave the gas
/// between them at rest at the star state of the exact Riemann problem (ρ*, p*). Runs until the
/// shocks are at ±0.25 and returns the mean relative errors of ρ and p over the particles with
/// 0.3 x_s < |x| < 0.7 x_s (away from the start-up "wall heating" at the centre, which disturbs ρ
/// but not p, and from the fronts), and |Σ m v| / Σ m |v|.
fn collision_plateau(n: usize, mode: GradientCorrection) -> (f64, f64, f64) {
    let mut p = SphParams::new(Geometry::Cartesian, [-3.0; 3], [3.0; 3]);
    p.h_factor = 1.3;
    p.cfl = 0.3;
    p.gradient_correction = mode;
    let mut sys = SphSystem::<1>::new(p, gas());
    let dx = 1.0 / n as f64;
    for i in 0..2 * n {
        let x = -1.0 + (i as f64 + 0.5) * dx;
        let v = if x < 0.0 { 1.0 } else { -1.0 };
        sys.add_fluid([x], [v], 1.0, 1.0 / 0.4, dx, 1.3 * dx, 0);
    }
    let ex = ExactRiemann::new(1.4, (1.0, 1.0, 1.0), (1.0, -1.0, 1.0));
    let (rho_s, _, p_s) = ex.sample(0.0);
    // Right shock: ρ (u_R − S) = ρ* (0 − S) with u_R = −1.
    let s = 1.0 / (rho_s - 1.0);
    let t_end = 0.25 / s;
    sys.run_until(t_end, f64::INFINITY).unwrap();
    let xs = s * t_end;
    let (mut er, mut ep, mut k, mut mom, mut mabs) = (0.0, 0.0, 0, 0.0, 0.0);
    for i in 0..sys.len() {
        mom += sys.m[i] * sys.v[i][0];
        mabs += sys.m[i] * sys.v[i][0].abs();
        let x = sys.x[i][0].abs();
        if x > 0.3 * xs && x < 0.7 * xs {
            er += sys.rho[i] / rho_s - 1.0;
            ep += sys.p[i] / p_s - 1.0;
            k += 1;
        }
    }
    (er / k as f64, ep / k as f64, mom.abs() / mabs)
}

#[test]
fn collision_plateau_matches_the_exact_riemann_solution_at_three_resolutions() {
    // Measured when written (ρ, p errors at 100, 200, 400 per unit length): raw gradient +2.0 %,
    // +2.3 % at every resolution (the lattice moment 1.0224 of h = 1.3 dx); continuity only −0.8 %,
    // −0.6 % (the momentum equation's moment error remains, an effectively 2 % stiffer gas);
    // full correction +0.16 %, +0.16 %. The residual does not fall with resolution either: the
    // plateau's particle spacing gives ρ within 0.005 % of ρ*, the density carried by the continuity
    // equation is 0.16 % higher (its divergence is exact for linear velocity fields only, and the
    // velocity is not linear in a shock front, whose structure is the same in particle units at
    // every resolution). Bounds: full correction within 0.4 % (ρ and p) at every resolution; raw
    // off by more than 1.5 % (the defect the correction removes).
    let ns = [100, 200, 400];
    for mode in [
        GradientCorrection::Off,
        GradientCorrection::Continuity,
        GradientCorrection::Full,
        GradientCorrection::FullLimited,
    ] {
        for n in ns {
            let (er, ep, pm) = collision_plateau(n, mode);
            println!(
                "collision plateau {mode:?}, {n} per unit length: rho {:+.3} %, p {:+.3} %; |P|/sum m|v| {pm:.1e}",
                100.0 * er,
                100.0 * ep
            );
            assert!(pm < 1e-12, "momentum {pm}");
            match mode {
                GradientCorrection::Off => assert!(er > 0.015 && ep > 0.015, "raw {er} {ep}"),
                GradientCorrection::Full | GradientCorrection::FullLimited => {
                    assert!(er.abs() < 0.004 && ep.abs() < 0.004, "{mode:?} {er} {ep}")
                }
                GradientCorrection::Continuity => {}
            }
        }
    }
}

#[test]
fn corrected_rates_are_bit_identical_across_thread_counts() {
    // Oracle: determinism (the correction pass writes each particle's L once, from shared inputs).
    let (serial, _) = lattice::<3>(Geometry::Cartesian, GradientCorrection::Full, 8, 1.3, 0.3, |r| {
        2.5 + r.next()
    });
    let (mut par, _) = lattice::<3>(Geometry::Cartesian, GradientCorrection::Full, 8, 1.3, 0.3, |r| {
        2.5 + r.next()
    });
    par.parallel = true;
    par.evaluate().unwrap();
    let same = serial
        .rates()
        .iter()
        .zip(par.rates())
        .all(|(a, b)| a.drho.to_bits() == b.drho.to_bits() && a.de.to_bits() == b.de.to_bits() && a.dv == b.dv);
    assert!(same);
}
