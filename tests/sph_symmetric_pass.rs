//! The symmetric pair pass of the reconstructed viscosity (every pair once, both particles updated,
//! `rates::pair_sums_symmetric_with`), which `SphSystem::evaluate` runs for systems of at least
//! 4 × 1024 particles: its rates against the one-sided pass (`rates::particle_rate`, every pair
//! from each side, an independent enumeration and summation order) to round-off, bit-identical for
//! any thread count, and, with a wall, the balance of fluid forces and wall load (Newton's third law);
//! the same with the kernel-gradient correction (corrected continuity, stage 1's configuration, and
//! the full correction), also across a two-material Riemann contact.

#![allow(clippy::needless_range_loop)] // several arrays indexed by particle side by side

use undex::driver::sph_par::SphSystem;
use undex::eos::{Eos, IdealGas, IdealGasParams, Material};
use undex::kernel::CubicSpline;
use undex::sph::correction::correction;
use undex::sph::rates::{particle_rate, symmetric_block, Packed, Rate};
use undex::sph::walls::WallPlane;
use undex::sph::{Correction, DensityDiffusion, Geometry, GradientCorrection, SphParams, FLUID};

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

/// A perturbed 2-D lattice of `side`² gas particles from x = 0 (at the axis in the axisymmetric
/// mode) with random velocities and densities, the reconstructed viscosity with variable h (the
/// close-pair factor active). With `wall`, the dummies of a wall plane below y = 0 (and gravity
/// −1 m/s²) come first, so that the wall–fluid pairs stay close in index.
fn lattice(side: usize, geo: Geometry, wall: bool) -> SphSystem<2> {
    lattice_with(side, geo, wall, false)
}

/// [`lattice`] with the wall dummies added after the fluid (`wall_last`): the wall–fluid pairs then
/// span nearly the whole index range, far pairs of the symmetric pass.
fn lattice_with(side: usize, geo: Geometry, wall: bool, wall_last: bool) -> SphSystem<2> {
    let mut rng = Rng(7);
    let mut p = SphParams::new(geo, [0.0, -0.5, 0.0], [1.5, 1.5, 0.0]);
    p.beta = 10.0;
    p.visc_reconstruct = true;
    p.h_factor = 1.3;
    let gas = Material::IdealGas(IdealGas::new(IdealGasParams { gamma: 1.4 }).unwrap());
    let mut sys = SphSystem::<2>::new(p, vec![gas]);
    let dx = 1.0 / side as f64;
    let add_wall = |sys: &mut SphSystem<2>| {
        sys.params.gravity = [0.0, -1.0, 0.0];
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
    };
    if wall {
        add_wall(&mut sys);
    }
    for l in 0..side * side {
        let x = [
            ((l % side) as f64 + 0.5 + 0.3 * (rng.next() - 0.5)) * dx,
            ((l / side) as f64 + 0.5 + 0.3 * (rng.next() - 0.5)) * dx,
        ];
        // A converging flow with noise: most pairs approach, slopes of one sign and of both.
        let v = [-x[0] + 0.3 * (rng.next() - 0.5), -0.5 * x[1] + 0.3 * (rng.next() - 0.5)];
        let rho = 1.0 + 0.3 * rng.next();
        let m = sys.lattice_mass(&x, rho, dx);
        let h = sys.smoothing_length_for(&x, m, rho, 1.3 * dx);
        sys.add_fluid(x, v, rho, 1.0 + rng.next(), m, h, 0);
    }
    if wall_last {
        add_wall(&mut sys);
    }
    sys
}

/// The rates of `sys` on `threads` threads (after a rebuild).
fn rates_on(sys: &mut SphSystem<2>, threads: usize, parallel: bool) -> Vec<Rate<2>> {
    sys.parallel = parallel;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| {
        sys.rebuild().unwrap();
        sys.evaluate().unwrap();
    });
    sys.rates().to_vec()
}

/// Asserts that `got` (the rates of the last evaluation of `sys`) matches the one-sided pass
/// (`rates::particle_rate`, every pair from each side) to 1e-12 of each component's largest
/// magnitude, with equal largest |μ|; returns the number of axis-ghost entries.
fn assert_matches_one_sided(sys: &SphSystem<2>, got: &[Rate<2>], what: &str) -> usize {
    let n = sys.len();
    assert!(
        sys.kind.iter().all(|&k| k == FLUID),
        "the oracle below packs fluid particles only"
    );
    // The one-sided oracle from the same state: the packed data as the EoS pass builds it.
    let packed: Vec<Packed<2>> = (0..n)
        .map(|i| {
            let mut pk = Packed {
                x: sys.x[i],
                v: sys.v[i],
                vv: sys.v[i],
                h: sys.h[i],
                m: sys.m[i],
                mat: sys.mat[i] as f64,
                ..Packed::default()
            };
            let (p, c) = sys.materials[sys.mat[i] as usize]
                .pressure_sound_speed(sys.rho[i], sys.e[i])
                .unwrap();
            pk.set_thermo(&sys.params, sys.rho[i], p, c, sys.m[i]);
            pk
        })
        .collect();
    let grad = sys.velocity_gradients();
    // With the kernel-gradient correction, the corrections L_i of the same packed state.
    let corr: Vec<Correction<2>> = if sys.params.gradient_correction.on() {
        (0..n).map(|i| correction(&CubicSpline, &packed, sys, i)).collect()
    } else {
        Vec::new()
    };
    let mut scale = [0.0f64; 4];
    let mut dev = [0.0f64; 4];
    let mut ghosts = 0;
    for i in 0..n {
        ghosts += sys
            .neighbours_of(i)
            .iter()
            .filter(|&&e| e & undex::sph::GHOST != 0)
            .count();
        let r = particle_rate(&CubicSpline, &sys.params, &packed, grad, &corr, sys, i);
        let g = &got[i];
        let pairs = [(r.dv[0], g.dv[0]), (r.dv[1], g.dv[1]), (r.drho, g.drho), (r.de, g.de)];
        for (k, (a, b)) in pairs.into_iter().enumerate() {
            scale[k] = scale[k].max(a.abs());
            dev[k] = dev[k].max((a - b).abs());
        }
        assert_eq!(r.mu_max, g.mu_max, "particle {i}: the largest |μ| is a max, not a sum");
    }
    println!("{what}: n = {n}, ghost entries {ghosts}, max deviation / scale {dev:?} / {scale:?}");
    for k in 0..4 {
        assert!(scale[k] > 0.0, "a test that cannot fail");
        assert!(
            dev[k] <= 1e-12 * scale[k],
            "{what}: component {k}: {} of {}",
            dev[k],
            scale[k]
        );
    }
    ghosts
}

#[test]
fn symmetric_pass_matches_the_one_sided_pass_and_is_thread_independent() {
    for geo in [Geometry::Cartesian, Geometry::Axisymmetric] {
        let mut sys = lattice(72, geo, false);
        let got = rates_on(&mut sys, 2, true);
        let n = sys.len();
        assert!(symmetric_block(&sys, n).is_some(), "the symmetric pass must run here");
        let ghosts = assert_matches_one_sided(&sys, &got, &format!("{geo:?}"));
        if geo.axi() {
            assert!(ghosts > 0, "the axis mirror entries are exercised");
        }
        // Bit-identical for the serial executor and 1, 2 and 3 threads.
        let mut again = lattice(72, geo, false);
        for (threads, parallel) in [(1, false), (1, true), (3, true)] {
            assert!(
                rates_on(&mut again, threads, parallel) == got,
                "{geo:?}: rates differ on {threads} threads"
            );
        }
    }
}

#[test]
fn symmetric_pass_with_a_wall_balances_forces() {
    let mut sys = lattice(72, Geometry::Cartesian, true);
    let got = rates_on(&mut sys, 2, true);
    assert!(symmetric_block(&sys, sys.len()).is_some());
    // Σ_f m_f (a_f − g) + Σ_w load_w = 0: fluid–fluid forces cancel pair by pair, fluid–wall ones
    // are equal and opposite.
    let mut s = [0.0; 2];
    let mut scale = 0.0;
    for i in 0..sys.len() {
        if sys.kind[i] == FLUID {
            for q in 0..2 {
                let f = sys.m[i] * (got[i].dv[q] - sys.params.gravity[q]);
                s[q] += f;
                scale += f.abs();
            }
        }
    }
    let wf = sys.wall_force();
    println!("fluid forces {s:?}, wall load {wf:?}, scale {scale:.3e}");
    assert!(wf[1].abs() > 1e-6 * scale, "the wall carries a load");
    for q in 0..2 {
        assert!((s[q] + wf[q]).abs() < 1e-12 * scale, "axis {q}: {} vs {}", s[q], wf[q]);
    }
    let mut again = lattice(72, Geometry::Cartesian, true);
    assert!(
        rates_on(&mut again, 1, false) == got,
        "rates differ serial vs 2 threads"
    );
}

#[test]
fn split_ranges_of_the_symmetric_pass_are_bit_identical_to_the_full_evaluation() {
    let mut sys = lattice(72, Geometry::Axisymmetric, false);
    let full = rates_on(&mut sys, 2, true);
    let n = sys.len();
    assert!(symmetric_block(&sys, n).is_some());
    // Splits inside a block, at block edges and across several blocks.
    for split in [1, 1023, 1024, 2048, 3000, n - 1] {
        let mut got = Vec::new();
        for range in [0..split, split..n] {
            sys.evaluate_range(range.clone()).unwrap();
            got.extend_from_slice(&sys.rates()[range]);
        }
        assert!(
            got == full,
            "split at {split}: the rates differ from the full evaluation"
        );
    }
}

/// A fluid-only copy of `sys` with its particles in `order` (`order[new] = old`).
fn reordered(sys: &SphSystem<2>, order: &[usize]) -> SphSystem<2> {
    let mut out = SphSystem::<2>::new(sys.params, sys.materials.clone());
    for &o in order {
        out.add_fluid(sys.x[o], sys.v[o], sys.rho[o], sys.e[o], sys.m[o], sys.h[o], sys.mat[o]);
    }
    out
}

/// Max |a − b| over the density and energy rates and the accelerations of the particles mapped by
/// `map` (`a[k]` against `b[map[k]]`), and the largest |b| of each.
fn deviation(a: &[Rate<2>], b: &[Rate<2>], map: &[usize]) -> (f64, f64) {
    let (mut dev, mut scale) = (0.0f64, 0.0f64);
    for (k, &m) in map.iter().enumerate() {
        assert_eq!(
            a[k].mu_max, b[m].mu_max,
            "particle {k}: the largest |μ| is a max, not a sum"
        );
        let pairs = [
            (a[k].drho, b[m].drho),
            (a[k].de, b[m].de),
            (a[k].dv[0], b[m].dv[0]),
            (a[k].dv[1], b[m].dv[1]),
        ];
        for (x, y) in pairs {
            dev = dev.max((x - y).abs());
            scale = scale.max(y.abs());
        }
    }
    (dev, scale)
}

#[test]
fn far_pairs_are_added_one_sided_and_cell_order_removes_them() {
    for geo in [Geometry::Cartesian, Geometry::Axisymmetric] {
        // Every 16th row moved to the end: its pairs with the rows around it are far.
        let base = lattice(72, geo, false);
        let n = base.len();
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by_key(|&l| ((l / 72) % 16 == 5, l));
        let mut sys = reordered(&base, &order);
        let got = rates_on(&mut sys, 2, true);
        let plan = sys.symmetric_plan();
        println!("{geo:?}, rows moved: {plan:?}");
        assert!(plan.block.is_some(), "the symmetric pass must run here");
        assert!(plan.far_entries * 20 > plan.entries, "with many far pairs");
        assert_matches_one_sided(&sys, &got, &format!("{geo:?}, rows moved"));
        let mut again = reordered(&base, &order);
        for (threads, parallel) in [(1, false), (3, true)] {
            assert!(
                rates_on(&mut again, threads, parallel) == got,
                "{geo:?}: rates differ on {threads} threads"
            );
        }
        for split in [1000, 2048, n - 300] {
            let mut parts = Vec::new();
            for range in [0..split, split..n] {
                sys.evaluate_range(range.clone()).unwrap();
                parts.extend_from_slice(&sys.rates()[range]);
            }
            assert!(
                parts == got,
                "{geo:?}: split at {split} differs from the full evaluation"
            );
        }
        // Cell order: the same pairs under new indices (the lists are permuted, not rebuilt), no
        // far pairs left, the same rates to round-off.
        let perm = sys.sort_by_cells().unwrap();
        let after = sys.symmetric_plan();
        println!("{geo:?}, cell order: {after:?}");
        assert_eq!(after.entries, plan.entries);
        assert!(after.far_entries == 0 && after.block.is_some());
        sys.evaluate().unwrap();
        let sorted = sys.rates().to_vec();
        assert_matches_one_sided(&sys, &sorted, &format!("{geo:?}, cell order"));
        let (dev, scale) = deviation(&sorted, &got, &perm);
        assert!(
            dev <= 1e-12 * scale,
            "{geo:?}: sorted rates deviate by {dev} of {scale}"
        );
        // A fresh build in the new order: the same lists up to their order.
        let lists: Vec<Vec<u32>> = (0..n).map(|i| sorted_list(sys.neighbours_of(i))).collect();
        sys.rebuild().unwrap();
        for i in 0..n {
            assert_eq!(sorted_list(sys.neighbours_of(i)), lists[i], "particle {i}");
        }
    }
}

#[test]
fn wall_dummies_last_give_the_rates_of_dummies_first() {
    // The wall–fluid pairs far (dummies last) against near (dummies first): the same system under
    // other indices, so the same rates and wall loads to round-off.
    let mut first = lattice(72, Geometry::Cartesian, true);
    let mut last = lattice_with(72, Geometry::Cartesian, false, true);
    let a = rates_on(&mut first, 2, true);
    let b = rates_on(&mut last, 2, true);
    let plan = last.symmetric_plan();
    println!("dummies last: {plan:?}");
    assert!(plan.block.is_some() && plan.far_entries > 0);
    let nw = first.kind.iter().filter(|&&k| k != FLUID).count();
    let nf = first.len() - nw;
    // first: dummies 0..nw, fluid nw..; last: fluid 0..nf, dummies nf..
    let map: Vec<usize> = (0..first.len()).map(|k| if k < nw { nf + k } else { k - nw }).collect();
    assert!((0..first.len()).all(|k| first.x[k] == last.x[map[k]]));
    let (dev, scale) = deviation(&a, &b, &map);
    println!("max deviation {dev:.3e} of {scale:.3e}");
    assert!(dev <= 1e-12 * scale, "{dev} of {scale}");
    let mut again = lattice_with(72, Geometry::Cartesian, false, true);
    assert!(rates_on(&mut again, 1, false) == b, "rates differ serial vs 2 threads");
}

fn sorted_list(l: &[u32]) -> Vec<u32> {
    let mut v = l.to_vec();
    v.sort_unstable();
    v
}

/// The raw-viscosity variants of [`lattice`]: plain, and with the density diffusion (hydrostatic
/// correction, gravity) and the Riemann contact between two gases (the right half of the lattice
/// a second material), so that the lane pass's per-lane Riemann and diffusion branches run.
fn raw_lattice(geo: Geometry, contact: bool) -> SphSystem<2> {
    let mut sys = lattice(72, geo, false);
    sys.params.visc_reconstruct = false;
    if contact {
        sys.params.gravity = [0.0, -1.0, 0.0];
        sys.params.density_diffusion = DensityDiffusion::Fourtakas { delta: 0.1 };
        sys.params.contact_riemann = true;
        sys.materials.push(Material::IdealGas(
            IdealGas::new(IdealGasParams { gamma: 1.67 }).unwrap(),
        ));
        for i in 0..sys.len() {
            if sys.x[i][0] > 0.5 {
                sys.mat[i] = 1;
            }
        }
    }
    sys
}

#[test]
fn raw_viscosity_symmetric_lane_pass_matches_the_one_sided_pass() {
    for geo in [Geometry::Cartesian, Geometry::Axisymmetric] {
        for contact in [false, true] {
            let what = format!("raw, {geo:?}, contact and diffusion {contact}");
            let mut sys = raw_lattice(geo, contact);
            let got = rates_on(&mut sys, 2, true);
            let n = sys.len();
            assert!(
                symmetric_block(&sys, n).is_some(),
                "{what}: the symmetric pass must run here"
            );
            let ghosts = assert_matches_one_sided(&sys, &got, &what);
            assert_eq!(ghosts > 0, geo.axi(), "{what}: axis mirror entries");
            if contact {
                let mixed = (0..n).any(|i| {
                    sys.mat[i] == 0
                        && sys
                            .neighbours_of(i)
                            .iter()
                            .any(|&e| sys.mat[(e & !undex::sph::GHOST) as usize] == 1)
                });
                assert!(
                    mixed && got.iter().any(|r| r.drho_contact != 0.0),
                    "{what}: contact pairs exercised"
                );
                assert!(got.iter().any(|r| r.drho_diff != 0.0), "{what}: diffusion exercised");
            }
            let mut again = raw_lattice(geo, contact);
            for (threads, parallel) in [(1, false), (1, true), (3, true)] {
                assert!(
                    rates_on(&mut again, threads, parallel) == got,
                    "{what}: rates differ on {threads} threads"
                );
            }
            for split in [1, 1023, 2048, 3001, n - 1] {
                let mut parts = Vec::new();
                for range in [0..split, split..n] {
                    sys.evaluate_range(range.clone()).unwrap();
                    parts.extend_from_slice(&sys.rates()[range]);
                }
                assert!(
                    parts == got,
                    "{what}: split at {split} differs from the full evaluation"
                );
            }
        }
    }
}

#[test]
fn raw_viscosity_far_pairs_and_wall_balance() {
    // Far pairs (every 16th row moved to the end) through the raw lane pass.
    let base = raw_lattice(Geometry::Cartesian, false);
    let n = base.len();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&l| ((l / 72) % 16 == 5, l));
    let mut sys = reordered(&base, &order);
    let got = rates_on(&mut sys, 2, true);
    let plan = sys.symmetric_plan();
    assert!(plan.block.is_some() && plan.far_entries * 20 > plan.entries, "{plan:?}");
    assert_matches_one_sided(&sys, &got, "raw, rows moved");
    let mut again = reordered(&base, &order);
    assert!(
        rates_on(&mut again, 3, true) == got,
        "raw, rows moved: 3 threads differ"
    );
    // With a wall (dummies first): fluid forces and wall load balance (Newton's third law).
    let mut sys = lattice(72, Geometry::Cartesian, true);
    sys.params.visc_reconstruct = false;
    let got = rates_on(&mut sys, 2, true);
    assert!(symmetric_block(&sys, sys.len()).is_some());
    let (mut s, mut scale) = ([0.0; 2], 0.0);
    for i in 0..sys.len() {
        if sys.kind[i] == FLUID {
            for q in 0..2 {
                let f = sys.m[i] * (got[i].dv[q] - sys.params.gravity[q]);
                s[q] += f;
                scale += f.abs();
            }
        }
    }
    let wf = sys.wall_force();
    assert!(wf[1].abs() > 1e-6 * scale, "the wall carries a load");
    for q in 0..2 {
        assert!(
            (s[q] + wf[q]).abs() < 1e-12 * scale,
            "raw, axis {q}: {} vs {}",
            s[q],
            wf[q]
        );
    }
}

/// The corrected variants: [`lattice`] (reconstructed viscosity) or [`raw_lattice`] with the
/// kernel-gradient correction `mode`; `contact`: the right half a second gas with the Riemann
/// contact (and the density diffusion under gravity), the corrected contact continuity of
/// `rates::contact_continuity_corrected` (stage 1: reconstructed, contact, `Continuity`).
fn corrected_lattice(geo: Geometry, mode: GradientCorrection, contact: bool, reconstruct: bool) -> SphSystem<2> {
    let mut sys = raw_lattice(geo, contact);
    sys.params.visc_reconstruct = reconstruct;
    sys.params.gradient_correction = mode;
    sys
}

/// The drho of the one-sided pass without the correction, as a check that the correction matters.
fn uncorrected_drho(sys: &SphSystem<2>) -> Vec<f64> {
    let mut raw = SphSystem::<2>::new(
        SphParams {
            gradient_correction: GradientCorrection::Off,
            ..sys.params
        },
        sys.materials.clone(),
    );
    for i in 0..sys.len() {
        raw.add_fluid(sys.x[i], sys.v[i], sys.rho[i], sys.e[i], sys.m[i], sys.h[i], sys.mat[i]);
    }
    raw.rebuild().unwrap();
    raw.evaluate().unwrap();
    raw.rates().iter().map(|r| r.drho).collect()
}

#[test]
fn corrected_symmetric_pass_matches_the_one_sided_pass() {
    use GradientCorrection::{Continuity, Full};
    let cases = [
        (Continuity, false, true),
        (Full, false, true),
        (Continuity, true, true),
        (Continuity, true, false),
        (Full, true, false),
    ];
    for geo in [Geometry::Cartesian, Geometry::Axisymmetric] {
        for (mode, contact, reconstruct) in cases {
            let what = format!("{geo:?}, {mode:?}, contact {contact}, reconstructed {reconstruct}");
            let mut sys = corrected_lattice(geo, mode, contact, reconstruct);
            let got = rates_on(&mut sys, 2, true);
            let n = sys.len();
            assert!(
                symmetric_block(&sys, n).is_some(),
                "{what}: the symmetric pass must run here"
            );
            let ghosts = assert_matches_one_sided(&sys, &got, &what);
            assert_eq!(ghosts > 0, geo.axi(), "{what}: axis mirror entries");
            // The correction is exercised: the density rates move by more than round-off.
            let raw = uncorrected_drho(&sys);
            let (mut dev, mut scale) = (0.0f64, 0.0f64);
            for i in 0..n {
                dev = dev.max((raw[i] - got[i].drho).abs());
                scale = scale.max(raw[i].abs());
            }
            assert!(
                dev > 1e-4 * scale,
                "{what}: the correction changes nothing ({dev} of {scale})"
            );
            if contact {
                assert!(
                    got.iter().any(|r| r.drho_contact != 0.0),
                    "{what}: contact pairs exercised"
                );
            }
            let mut again = corrected_lattice(geo, mode, contact, reconstruct);
            for (threads, parallel) in [(1, false), (1, true), (3, true)] {
                assert!(
                    rates_on(&mut again, threads, parallel) == got,
                    "{what}: rates differ on {threads} threads"
                );
            }
            for split in [1, 1023, 2048, 3001, n - 1] {
                let mut parts = Vec::new();
                for range in [0..split, split..n] {
                    sys.evaluate_range(range.clone()).unwrap();
                    parts.extend_from_slice(&sys.rates()[range]);
                }
                assert!(
                    parts == got,
                    "{what}: split at {split} differs from the full evaluation"
                );
            }
        }
    }
}

#[test]
fn corrected_far_pairs_and_wall_balance() {
    use GradientCorrection::{Continuity, Full};
    // Far pairs (every 16th row moved to the end) with the corrected continuity across a contact.
    let base = corrected_lattice(Geometry::Axisymmetric, Continuity, true, true);
    let n = base.len();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&l| ((l / 72) % 16 == 5, l));
    let mut sys = reordered(&base, &order);
    let got = rates_on(&mut sys, 2, true);
    let plan = sys.symmetric_plan();
    assert!(plan.block.is_some() && plan.far_entries * 20 > plan.entries, "{plan:?}");
    assert_matches_one_sided(&sys, &got, "corrected, contact, rows moved");
    let mut again = reordered(&base, &order);
    assert!(
        rates_on(&mut again, 3, true) == got,
        "corrected, rows moved: 3 threads differ"
    );
    // With a wall (dummies first): fluid forces and wall load balance (Newton's third law), with
    // the raw gradient in the force (Continuity) and the symmetrised one (Full).
    for mode in [Continuity, Full] {
        for reconstruct in [true, false] {
            let mut sys = lattice(72, Geometry::Cartesian, true);
            sys.params.visc_reconstruct = reconstruct;
            sys.params.gradient_correction = mode;
            let got = rates_on(&mut sys, 2, true);
            assert!(symmetric_block(&sys, sys.len()).is_some());
            let (mut s, mut scale) = ([0.0; 2], 0.0);
            for i in 0..sys.len() {
                if sys.kind[i] == FLUID {
                    for q in 0..2 {
                        let f = sys.m[i] * (got[i].dv[q] - sys.params.gravity[q]);
                        s[q] += f;
                        scale += f.abs();
                    }
                }
            }
            let wf = sys.wall_force();
            println!("{mode:?}, reconstructed {reconstruct}: fluid forces {s:?}, wall load {wf:?}, scale {scale:.3e}");
            assert!(wf[1].abs() > 1e-6 * scale, "the wall carries a load");
            for q in 0..2 {
                assert!(
                    (s[q] + wf[q]).abs() < 1e-12 * scale,
                    "{mode:?}, axis {q}: {} vs {}",
                    s[q],
                    wf[q]
                );
            }
            let mut again = lattice(72, Geometry::Cartesian, true);
            again.params.visc_reconstruct = reconstruct;
            again.params.gradient_correction = mode;
            assert!(
                rates_on(&mut again, 1, false) == got,
                "{mode:?}: rates differ serial vs 2 threads"
            );
        }
    }
}
