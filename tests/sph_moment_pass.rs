//! The moment pass before the rates (issue 15): with the reconstructed viscosity and the
//! kernel-gradient correction both on (stage 1's configuration) the velocity gradients and the
//! corrections are summed in one neighbour sweep (`rates::gradient_and_correction_with`). Checked:
//! both results bit for bit those of the separate passes (the gradient of a run without the
//! correction, the correction of a run without the reconstruction), with wall dummies and axis
//! ghosts; the correction against a brute-force oracle (every particle pair and every mirror image
//! enumerated directly, not from the lists, the kernel gradient from `Kernel::w_grad`, L = M⁻¹ by
//! the 2 × 2 formula) to 1e-12; bit-identical on 1 and 2 threads and the serial executor.

#![allow(clippy::needless_range_loop)] // arrays indexed by particle side by side

use undex::driver::sph_par::SphSystem;
use undex::eos::{Eos, IdealGas, IdealGasParams, Material};
use undex::kernel::{CubicSpline, Kernel};
use undex::sph::rates::Packed;
use undex::sph::viscosity::VelocityGradient;
use undex::sph::walls::WallPlane;
use undex::sph::{Correction, Geometry, GradientCorrection, SphParams, FLUID};

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A perturbed 2-D lattice of `side`² gas particles from x = 0 (the axis in the axisymmetric mode)
/// with random velocities, densities and a graded h, optionally above a wall plane (4 layers of
/// dummies), with the reconstructed viscosity and the correction as given.
fn lattice(side: usize, geo: Geometry, wall: bool, reconstruct: bool, mode: GradientCorrection) -> SphSystem<2> {
    let mut rng = Rng(11);
    let mut p = SphParams::new(geo, [0.0, -0.5, 0.0], [1.5, 1.5, 0.0]);
    p.visc_reconstruct = reconstruct;
    p.gradient_correction = mode;
    p.h_factor = 1.3;
    let gas = Material::IdealGas(IdealGas::new(IdealGasParams { gamma: 1.4 }).unwrap());
    let mut sys = SphSystem::<2>::new(p, vec![gas]);
    let dx = 1.0 / side as f64;
    if wall {
        let plane = WallPlane {
            axis: 1,
            side: 1.0,
            position: 0.0,
            lo: [0.0, 0.0],
            hi: [1.0, 0.0],
            dx,
            layers: 4,
        };
        sys.add_wall_plane(&plane, 1.0, 1.5, 1.3 * dx, 0).unwrap();
    }
    for l in 0..side * side {
        let x = [
            ((l % side) as f64 + 0.5 + 0.3 * (rng.next() - 0.5)) * dx,
            ((l / side) as f64 + 0.5 + 0.3 * (rng.next() - 0.5)) * dx,
        ];
        let v = [-x[0] + 0.3 * (rng.next() - 0.5), x[1] * x[1] + 0.3 * (rng.next() - 0.5)];
        let rho = 1.0 + 0.3 * rng.next();
        let m = sys.lattice_mass(&x, rho, dx);
        let h = (1.0 + 0.2 * x[0]) * 1.3 * dx;
        sys.add_fluid(x, v, rho, 1.0 + rng.next(), m, h, 0);
    }
    sys
}

/// The velocity gradients and corrections of one evaluation of `sys` on `threads` threads
/// (`parallel` false: the serial executor).
fn moments(sys: &mut SphSystem<2>, threads: usize, parallel: bool) -> (Vec<VelocityGradient<2>>, Vec<Correction<2>>) {
    sys.parallel = parallel;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| {
        sys.rebuild().unwrap();
        sys.evaluate().unwrap();
    });
    (sys.velocity_gradients().to_vec(), sys.corrections().to_vec())
}

fn bits_g(g: &[VelocityGradient<2>]) -> Vec<u64> {
    g.iter().flatten().flatten().map(|x| x.to_bits()).collect()
}

fn bits_c(c: &[Correction<2>]) -> Vec<u64> {
    c.iter()
        .flat_map(|c| c.l.iter().flatten().copied().chain([c.active]))
        .map(|x| x.to_bits())
        .collect()
}

#[test]
fn the_fused_moment_pass_gives_the_separate_passes_bit_for_bit() {
    use GradientCorrection::{Continuity, Full, Off};
    for geo in [Geometry::Cartesian, Geometry::Axisymmetric] {
        for mode in [Continuity, Full] {
            let (g, c) = moments(&mut lattice(64, geo, true, true, mode), 2, true);
            let n = g.len();
            assert_eq!(c.len(), n);
            let (g_alone, _) = moments(&mut lattice(64, geo, true, true, Off), 2, true);
            let (_, c_alone) = moments(&mut lattice(64, geo, true, false, mode), 2, true);
            assert!(bits_g(&g) == bits_g(&g_alone), "{geo:?} {mode:?}: gradients differ");
            assert!(bits_c(&c) == bits_c(&c_alone), "{geo:?} {mode:?}: corrections differ");
            // The case exercises both: non-zero gradients and applied, non-trivial corrections.
            let active = c.iter().filter(|c| c.active == 1.0).count();
            assert!(active > n / 2, "{geo:?}: {active} of {n} corrected");
            assert!(c.iter().any(|c| (c.l[0][0] - 1.0).abs() > 0.05));
            assert!(g.iter().any(|g| g[0][0].abs() > 0.5));
            for (threads, parallel) in [(1, true), (1, false), (3, true)] {
                let (g2, c2) = moments(&mut lattice(64, geo, true, true, mode), threads, parallel);
                assert!(
                    bits_g(&g2) == bits_g(&g) && bits_c(&c2) == bits_c(&c),
                    "{threads} threads"
                );
            }
        }
    }
}

/// The packed pair data of the fluid particles of `sys` (no walls), as the EoS pass builds them.
fn packed(sys: &SphSystem<2>) -> Vec<Packed<2>> {
    (0..sys.len())
        .map(|i| {
            let mut pk = Packed {
                x: sys.x[i],
                v: sys.v[i],
                vv: sys.v[i],
                h: sys.h[i],
                m: sys.m[i],
                ..Packed::default()
            };
            let (p, c) = sys.materials[0].pressure_sound_speed(sys.rho[i], sys.e[i]).unwrap();
            pk.set_thermo(&sys.params, sys.rho[i], p, c, sys.m[i]);
            pk
        })
        .collect()
}

/// M_i by brute force over every particle and (axisymmetric) every mirror image r → −r inside the
/// support of h̄_ij, with the kernel gradient of `Kernel::w_grad`.
fn moment_brute(sys: &SphSystem<2>, pk: &[Packed<2>], i: usize) -> [[f64; 2]; 2] {
    let axis = sys.params.geometry == Geometry::Axisymmetric;
    let mut m = [[0.0; 2]; 2];
    for j in 0..pk.len() {
        let images: &[f64] = if axis { &[1.0, -1.0] } else { &[1.0] };
        for &s in images {
            let xj = [s * pk[j].x[0], pk[j].x[1]];
            let d = [pk[i].x[0] - xj[0], pk[i].x[1] - xj[1]];
            let hbar = 0.5 * (pk[i].h + pk[j].h);
            let r = (d[0] * d[0] + d[1] * d[1]).sqrt();
            if r == 0.0 || r >= 2.0 * hbar {
                continue;
            }
            let (_, g) = CubicSpline.w_grad::<2>(&d, hbar);
            for a in 0..2 {
                for b in 0..2 {
                    m[a][b] -= pk[j].vol * d[a] * g[b];
                }
            }
        }
    }
    m
}

#[test]
fn the_fused_pass_correction_matches_a_brute_force_moment_matrix() {
    for geo in [Geometry::Cartesian, Geometry::Axisymmetric] {
        let mut sys = lattice(24, geo, false, true, GradientCorrection::Continuity);
        let (_, c) = moments(&mut sys, 2, true);
        assert!(sys.kind.iter().all(|&k| k == FLUID));
        let pk = packed(&sys);
        let mut checked = 0;
        for i in 0..sys.len() {
            let m = moment_brute(&sys, &pk, i);
            let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
            let l = [[m[1][1] / det, -m[0][1] / det], [-m[1][0] / det, m[0][0] / det]];
            let lmax = l.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
            if (lmax - 3.0).abs() < 1e-6 {
                continue; // at the acceptance limit: either outcome is right
            }
            if lmax > 3.0 {
                assert_eq!(c[i].active, 0.0, "{geo:?} particle {i}: L beyond L_MAX applied");
                continue;
            }
            assert_eq!(c[i].active, 1.0, "{geo:?} particle {i}: not corrected");
            for a in 0..2 {
                for b in 0..2 {
                    let e = (c[i].l[a][b] - l[a][b]).abs();
                    assert!(
                        e <= 1e-12 * lmax,
                        "{geo:?} particle {i}: L[{a}][{b}] {} vs {}",
                        c[i].l[a][b],
                        l[a][b]
                    );
                }
            }
            checked += 1;
        }
        assert!(checked > sys.len() / 2, "{geo:?}: {checked} checked");
    }
}
