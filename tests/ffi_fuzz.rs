//! A bounded, deterministic property fuzzer over the C ABI, on stable Rust (no cargo-fuzz needed):
//! every family of `extern "C"` entry points is called with random inputs (NaN, ±∞, ±0, denormals,
//! 1e±300, negative and merely perturbed physical values, random lengths and NULLs), and three
//! properties are asserted for every call:
//!
//! 1. the status is never `UNDEX_STATUS_PANIC` (the panic boundary is a last line of defence that no
//!    input may reach);
//! 2. an OK status comes with finite outputs;
//! 3. a failing call leaves its scalar outputs as they were (outputs are written only on success).
//!
//! The number of cases per family is `UNDEX_FUZZ_CASES` (default 20 000; a few hundred under Miri),
//! the seed `UNDEX_FUZZ_SEED`; a failure prints both, so it can be replayed. `.ci/test-all` runs this
//! file with more cases as its bounded fuzz step.
use undex::eos::{AdiabaticGasParams, IdealGasParams, JwlParams, MieGruneisenParams, TaitParams};
use undex::ffi::{coupling as cp, eos, kernel as kn};
use undex::Status;

/// xorshift64* (Vigna 2016): small, deterministic, good enough to spread inputs.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Any double, with the special values well represented.
    fn any(&mut self) -> f64 {
        match self.below(14) {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => 0.0,
            4 => -0.0,
            5 => 4.9e-324,
            6 => 1e-300,
            7 => 1e300,
            8 => f64::MAX,
            9 => -1.0,
            _ => {
                let sign = if self.below(4) == 0 { -1.0 } else { 1.0 };
                sign * 10f64.powf(-8.0 + 22.0 * self.unit())
            }
        }
    }
    /// `x` perturbed by up to ±50 %, or (one time in four) any double.
    fn near(&mut self, x: f64) -> f64 {
        if self.below(4) == 0 {
            self.any()
        } else {
            x * (0.5 + self.unit())
        }
    }
}

fn cases() -> usize {
    let default = if cfg!(miri) { 200 } else { 20_000 };
    std::env::var("UNDEX_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn seed() -> u64 {
    std::env::var("UNDEX_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x9E37_79B9_7F4A_7C15)
}

/// An output's value before a call; a failing call must leave it bit for bit.
const SENTINEL: f64 = -7.25e-77;

/// Asserts the three properties for one call with scalar outputs `outs`.
fn check(family: &str, case: usize, st: Status, outs: &[f64]) {
    let ctx = || {
        format!(
            "{family}, case {case} (UNDEX_FUZZ_SEED={}, UNDEX_FUZZ_CASES={})",
            seed(),
            cases()
        )
    };
    assert_ne!(st, Status::Panic, "PANIC status: {}", ctx());
    if st == Status::Ok {
        assert!(
            outs.iter().all(|x| x.is_finite()),
            "OK with non-finite output {outs:?}: {}",
            ctx()
        );
    } else {
        assert!(
            outs.iter().all(|x| x.to_bits() == SENTINEL.to_bits()),
            "status {st:?} but outputs written {outs:?}: {}",
            ctx()
        );
    }
}

/// A parameter set of plain doubles (every EoS parameter struct is one), perturbed field by field.
fn perturb<P: Copy>(preset: &P, rng: &mut Rng) -> P {
    const { assert!(core::mem::size_of::<P>() % 8 == 0 && core::mem::align_of::<P>() == 8) };
    let mut p = *preset;
    let k = core::mem::size_of::<P>() / 8;
    // SAFETY: P is a #[repr(C)] struct of f64 fields only (asserted for size and alignment above, and
    // true of every EoS parameter struct), so it is exactly k doubles.
    let fields = unsafe { core::slice::from_raw_parts_mut(&mut p as *mut P as *mut f64, k) };
    if rng.below(2) == 0 {
        let i = rng.below(k as u64) as usize;
        fields[i] = rng.near(fields[i]);
    }
    p
}

type Scalar<P> = unsafe extern "C" fn(*const P, f64, f64, *mut f64) -> Status;
type Pair<P> = unsafe extern "C" fn(*const P, f64, f64, *mut f64, *mut f64) -> Status;
type Batch<P> = unsafe extern "C" fn(*const P, usize, *const f64, *const f64, *mut f64, *mut f64, *mut usize) -> Status;

/// One equation of state's entry points and a typical state (ρ [kg/m³], e [J/kg], p [Pa]).
struct Family<P> {
    name: &'static str,
    preset: P,
    state: [f64; 3],
    pressure: Scalar<P>,
    sound_speed: Scalar<P>,
    energy: Scalar<P>,
    both: Pair<P>,
    batch: Batch<P>,
}

fn fuzz_eos<P: Copy>(f: &Family<P>, rng: &mut Rng) {
    let [rho0, e0, p0] = f.state;
    for case in 0..cases() {
        let params = perturb(&f.preset, rng);
        let pp: *const P = if rng.below(50) == 0 { core::ptr::null() } else { &params };
        let (rho, e, p) = (rng.near(rho0), rng.near(e0), rng.near(p0));
        let mut out = [SENTINEL; 2];
        // SAFETY: valid or NULL parameter pointer, valid output pointers.
        unsafe {
            check(f.name, case, (f.pressure)(pp, rho, e, &mut out[0]), &out[..1]);
            out[0] = SENTINEL;
            check(f.name, case, (f.sound_speed)(pp, rho, e, &mut out[0]), &out[..1]);
            out[0] = SENTINEL;
            check(f.name, case, (f.energy)(pp, rho, p, &mut out[0]), &out[..1]);
            out[0] = SENTINEL;
            let [a, b] = &mut out;
            check(f.name, case, (f.both)(pp, rho, e, a, b), &out);
        }
        fuzz_batch(f, pp, rng, case);
    }
}

fn fuzz_batch<P: Copy>(f: &Family<P>, pp: *const P, rng: &mut Rng, case: usize) {
    let n = rng.below(6) as usize;
    let rho: Vec<f64> = (0..n).map(|_| rng.near(f.state[0])).collect();
    let e: Vec<f64> = (0..n).map(|_| rng.near(f.state[1])).collect();
    let (mut p, mut c) = (vec![SENTINEL; n], vec![SENTINEL; n]);
    let mut failed = usize::MAX;
    // A length one longer than the arrays would be an honest caller's bug, not tested here; NULL is.
    let null_out = rng.below(20) == 0;
    let pout = if null_out {
        core::ptr::null_mut()
    } else {
        p.as_mut_ptr()
    };
    // SAFETY: arrays of length n (or NULL), valid scalar output.
    let st = unsafe { (f.batch)(pp, n, rho.as_ptr(), e.as_ptr(), pout, c.as_mut_ptr(), &mut failed) };
    // The batch's documented contract (LAPACK's `info` convention, for per-cell hosts): the elements
    // before `failed_index` hold their results, the rest are untouched.
    let k = if st == Status::Ok { n } else { failed.min(n) };
    let ok_part: Vec<f64> = p[..k].iter().chain(&c[..k]).copied().filter(|_| !null_out).collect();
    check(f.name, case, Status::Ok, &ok_part);
    let rest: Vec<f64> = p[k..].iter().chain(&c[k..]).copied().collect();
    check(f.name, case, if k == n { Status::Ok } else { st }, &rest);
}

#[test]
fn eos_entry_points() {
    let mut rng = Rng(seed());
    let jwl = Family {
        name: "jwl",
        preset: JwlParams::TNT,
        state: [1630.0, 4.3e6, 2e10],
        pressure: eos::undex_jwl_pressure,
        sound_speed: eos::undex_jwl_sound_speed,
        energy: eos::undex_jwl_energy_from_density_pressure,
        both: eos::undex_jwl_pressure_sound_speed,
        batch: eos::undex_jwl_pressure_sound_speed_batch,
    };
    fuzz_eos(&jwl, &mut rng);
    let mg = Family {
        name: "mie_gruneisen",
        preset: MieGruneisenParams::WATER,
        state: [1100.0, 1e5, 1e8],
        pressure: eos::undex_mie_gruneisen_pressure,
        sound_speed: eos::undex_mie_gruneisen_sound_speed,
        energy: eos::undex_mie_gruneisen_energy_from_density_pressure,
        both: eos::undex_mie_gruneisen_pressure_sound_speed,
        batch: eos::undex_mie_gruneisen_pressure_sound_speed_batch,
    };
    fuzz_eos(&mg, &mut rng);
    let tait = Family {
        name: "tait",
        preset: TaitParams::WATER,
        state: [1010.0, 0.0, 1e7],
        pressure: eos::undex_tait_pressure,
        sound_speed: eos::undex_tait_sound_speed,
        energy: eos::undex_tait_energy_from_density_pressure,
        both: eos::undex_tait_pressure_sound_speed,
        batch: eos::undex_tait_pressure_sound_speed_batch,
    };
    fuzz_eos(&tait, &mut rng);
    let ideal = Family {
        name: "ideal_gas",
        preset: IdealGasParams { gamma: 1.4 },
        state: [1.2, 2e5, 1e5],
        pressure: eos::undex_ideal_gas_pressure,
        sound_speed: eos::undex_ideal_gas_sound_speed,
        energy: eos::undex_ideal_gas_energy_from_density_pressure,
        both: eos::undex_ideal_gas_pressure_sound_speed,
        batch: eos::undex_ideal_gas_pressure_sound_speed_batch,
    };
    fuzz_eos(&ideal, &mut rng);
    let adiabatic = Family {
        name: "adiabatic_gas",
        preset: AdiabaticGasParams::SEED_BUBBLE,
        state: [10.0, 0.0, 1e6],
        pressure: eos::undex_adiabatic_gas_pressure,
        sound_speed: eos::undex_adiabatic_gas_sound_speed,
        energy: eos::undex_adiabatic_gas_energy_from_density_pressure,
        both: eos::undex_adiabatic_gas_pressure_sound_speed,
        batch: eos::undex_adiabatic_gas_pressure_sound_speed_batch,
    };
    fuzz_eos(&adiabatic, &mut rng);
}

#[test]
fn eos_scalar_helpers() {
    let mut rng = Rng(seed() ^ 1);
    for case in 0..cases() {
        let gas = perturb(&AdiabaticGasParams::SEED_BUBBLE, &mut rng);
        let tait = perturb(&TaitParams::WATER, &mut rng);
        let mg = perturb(&MieGruneisenParams::WATER, &mut rng);
        let (w, v, p) = (rng.near(0.004), rng.near(0.06), rng.near(1e6));
        let mut o = [SENTINEL; 1];
        // SAFETY: valid parameter and output pointers.
        unsafe {
            check(
                "adiabatic p(W,V)",
                case,
                eos::undex_adiabatic_gas_pressure_from_mass_volume(&gas, w, v, &mut o[0]),
                &o,
            );
            o[0] = SENTINEL;
            check(
                "adiabatic V(W,p)",
                case,
                eos::undex_adiabatic_gas_volume_from_mass_pressure(&gas, w, p, &mut o[0]),
                &o,
            );
            o[0] = SENTINEL;
            check(
                "adiabatic rho(p)",
                case,
                eos::undex_adiabatic_gas_density_from_pressure(&gas, p, &mut o[0]),
                &o,
            );
            o[0] = SENTINEL;
            check(
                "tait p(rho)",
                case,
                eos::undex_tait_pressure_from_density(&tait, rng.near(1010.0), &mut o[0]),
                &o,
            );
            o[0] = SENTINEL;
            check(
                "tait rho(p)",
                case,
                eos::undex_tait_density_from_pressure(&tait, p, &mut o[0]),
                &o,
            );
            o[0] = SENTINEL;
            check(
                "mg Us(up)",
                case,
                eos::undex_mie_gruneisen_shock_velocity(&mg, rng.near(500.0), &mut o[0]),
                &o,
            );
            // μ_max ∈ [0, +∞] (+∞ documented when the Us–up cubic has no root): check it as 1/(1 + μ_max).
            o[0] = SENTINEL;
            let st = eos::undex_mie_gruneisen_compression_limit(&mg, &mut o[0]);
            if st == Status::Ok {
                assert!(o[0] >= 0.0, "mg mu_max: OK with {}, case {case}", o[0]);
                o[0] = 1.0 / (1.0 + o[0]);
            }
            check("mg mu_max", case, st, &o);
        }
    }
}

#[test]
fn kernel_entry_points() {
    let mut rng = Rng(seed() ^ 2);
    for case in 0..cases() {
        let kind = rng.below(3) as u32; // 2 is not a kernel
        let dim = rng.below(5) as u32; // 0 and 4 are not dimensions
        let (r, h) = (rng.near(0.01), rng.near(0.01));
        let dx = [rng.near(0.004), rng.near(-0.003), rng.near(0.002)];
        let mut o = [SENTINEL; 4];
        // SAFETY: `dx` holds 3 doubles (≥ dim for every valid dim), outputs valid.
        unsafe {
            let [a, b, ..] = &mut o;
            check(
                "kernel w_dw",
                case,
                kn::undex_kernel_w_dw(kind, dim, r, h, a, b),
                &o[..2],
            );
            o = [SENTINEL; 4];
            let (w, grad) = o.split_at_mut(1);
            let st = kn::undex_kernel_w_grad(kind, dim.min(3), dx.as_ptr(), h, &mut w[0], grad.as_mut_ptr());
            let used = 1 + dim.clamp(1, 3) as usize;
            check("kernel w_grad", case, st, &o[..used]);
            o = [SENTINEL; 4];
            let [a, b, c, _] = &mut o;
            check(
                "kernel axi",
                case,
                kn::undex_kernel_w_grad_axisymmetric(kind, dx[0], dx[1], h, a, b, c),
                &o[..3],
            );
            o = [SENTINEL; 4];
            check(
                "kernel axi density",
                case,
                kn::undex_kernel_axisymmetric_density(rng.near(0.5), r, &mut o[0]),
                &o[..1],
            );
        }
    }
}

/// A closed meridian (r ≥ 0, from the bottom pole to the top pole) of a sphere of radius `a`, with
/// optional garbage in one node.
fn meridian(rng: &mut Rng, n: usize, a: f64) -> (Vec<f64>, Vec<f64>) {
    let (mut r, mut z): (Vec<f64>, Vec<f64>) = (0..n)
        .map(|i| {
            let t = core::f64::consts::PI * i as f64 / (n - 1).max(1) as f64;
            (a * t.sin(), -a * t.cos())
        })
        .unzip();
    if rng.below(4) == 0 && n > 0 {
        let i = rng.below(n as u64) as usize;
        r[i] = rng.any();
        z[i] = rng.near(z[i]);
    }
    (r, z)
}

#[test]
fn coupling_entry_points() {
    let mut rng = Rng(seed() ^ 3);
    for case in 0..cases() / 4 {
        let n = rng.below(40) as usize;
        let a = rng.near(0.2);
        let (r, z) = meridian(&mut rng, n, a);
        let u: Vec<f64> = (0..2 * n).map(|_| rng.near(10.0)).collect();
        let gas = perturb(&AdiabaticGasParams::SEED_BUBBLE, &mut rng);
        let mut o = [SENTINEL; 2];
        // SAFETY: arrays of the lengths passed, valid outputs.
        unsafe {
            check(
                "meridian volume",
                case,
                cp::undex_meridian_volume(r.as_ptr(), z.as_ptr(), n, &mut o[0]),
                &o[..1],
            );
            let mut inside = u32::MAX;
            let st =
                cp::undex_meridian_contains(r.as_ptr(), z.as_ptr(), n, rng.near(0.05), rng.near(0.05), &mut inside);
            assert_ne!(st, Status::Panic, "meridian contains, case {case}");
            assert!(st != Status::Ok || inside <= 1, "meridian contains: OK with {inside}");
            o = [SENTINEL; 2];
            let [a, b] = &mut o;
            let st = cp::undex_coupling_bubble_gas_state(&gas, rng.near(0.004), rng.near(0.06), a, b);
            check("bubble gas state", case, st, &o);
            o = [SENTINEL; 2];
            let [a, b] = &mut o;
            let st = cp::undex_coupling_gas_velocity(
                r.as_ptr(),
                z.as_ptr(),
                u.as_ptr(),
                n,
                rng.near(0.01),
                rng.near(0.01),
                a,
                b,
            );
            check("gas velocity", case, st, &o);
            o = [SENTINEL; 2];
            let st = cp::undex_coupling_bernoulli_pressure(
                rng.near(1.1e5),
                rng.near(1000.0),
                rng.near(-50.0),
                rng.near(5.0),
                rng.near(5.0),
                rng.near(9.81),
                rng.near(-1.0),
                &mut o[0],
            );
            check("bernoulli pressure", case, st, &o[..1]);
        }
    }
}

#[test]
fn lattice_entry_points() {
    let mut rng = Rng(seed() ^ 4);
    for case in 0..cases() {
        let b = undex::coupling::lattice::MeridianBox {
            r_max: rng.near(0.3),
            z_min: rng.near(-0.3),
            z_max: rng.near(0.3),
        };
        let dx = if rng.below(2) == 0 { rng.any() } else { rng.near(0.004) };
        let (mut ni, mut nj) = (usize::MAX, usize::MAX);
        // SAFETY: valid box and outputs.
        let st = unsafe { cp::undex_coupling_lattice_dims(&b, dx, &mut ni, &mut nj) };
        assert_ne!(st, Status::Panic, "lattice dims, case {case}");
        if st == Status::Ok {
            // An OK size must be usable: the product of the dimensions must not overflow.
            assert!(
                ni.checked_mul(nj).is_some(),
                "lattice dims {ni} × {nj} overflow, case {case}, dx {dx}, {b:?}"
            );
        } else {
            assert_eq!(
                (ni, nj),
                (usize::MAX, usize::MAX),
                "lattice dims written on failure, case {case}"
            );
        }
    }
}

/// A random particle set for the SPH entry points: a jittered 1-D/2-D/3-D lattice of ideal gas in
/// the unit box, with random garbage in some fields.
struct Particles {
    x: Vec<f64>,
    v: Vec<f64>,
    rho: Vec<f64>,
    e: Vec<f64>,
    h: Vec<f64>,
    p: Vec<f64>,
    c: Vec<f64>,
    m: Vec<f64>,
    mat: Vec<u32>,
    kind: Vec<u32>,
}

impl Particles {
    fn random(rng: &mut Rng, dim: usize) -> Self {
        let n = rng.below(30) as usize;
        let dx = 0.1;
        let mut x: Vec<f64> = (0..n * dim).map(|_| 0.2 + 0.6 * rng.unit()).collect();
        let mut h = vec![1.3 * dx; n];
        let mut rho = vec![1.0; n];
        if n > 0 && rng.below(3) == 0 {
            let i = rng.below(n as u64) as usize;
            match rng.below(3) {
                0 => h[i] = rng.any(),
                1 => x[i * dim] = rng.any(),
                _ => rho[i] = rng.any(),
            }
        }
        let kind = (0..n)
            .map(|_| if rng.below(8) == 0 { rng.below(3) as u32 } else { 0 })
            .collect();
        let mat = (0..n).map(|_| if rng.below(30) == 0 { 7 } else { 0 }).collect();
        Particles {
            v: (0..n * dim).map(|_| rng.near(0.1)).collect(),
            e: vec![2.5; n],
            p: vec![SENTINEL; n],
            c: vec![SENTINEL; n],
            m: vec![dx.powi(dim as i32); n],
            x,
            h,
            rho,
            mat,
            kind,
        }
    }

    fn view(&mut self) -> undex::ffi::sph::SphParticles {
        undex::ffi::sph::SphParticles {
            n: self.h.len(),
            x: self.x.as_mut_ptr(),
            v: self.v.as_mut_ptr(),
            rho: self.rho.as_mut_ptr(),
            e: self.e.as_mut_ptr(),
            h: self.h.as_mut_ptr(),
            p: self.p.as_mut_ptr(),
            c: self.c.as_mut_ptr(),
            m: self.m.as_ptr(),
            mat: self.mat.as_ptr(),
            kind: self.kind.as_ptr(),
            t_light: core::ptr::null(),
            normal: core::ptr::null(),
        }
    }
}

fn ideal_gas_material() -> undex::ffi::sph::SphMaterial {
    // SAFETY: SphMaterial is a #[repr(C)] struct of a u32 and f64 parameter sets; all-zero is valid.
    let mut m: undex::ffi::sph::SphMaterial = unsafe { core::mem::zeroed() };
    m.kind = 3;
    m.ideal_gas.gamma = 1.4;
    m
}

#[test]
fn sph_entry_points() {
    use undex::ffi::sph as s;
    let mut rng = Rng(seed() ^ 5);
    for case in 0..cases() / 20 {
        let dim = 1 + rng.below(3) as usize;
        let mut parts = Particles::random(&mut rng, dim);
        let n = parts.h.len();
        let (lo, hi) = ([0.0; 3], [1.0; 3]);
        let mut cfg = core::mem::MaybeUninit::<s::SphConfig>::uninit();
        // SAFETY: valid corners and output.
        assert_eq!(
            unsafe { s::undex_sph_params_default(0, lo.as_ptr(), hi.as_ptr(), cfg.as_mut_ptr()) },
            Status::Ok
        );
        // SAFETY: initialised by the OK call above.
        let mut cfg = unsafe { cfg.assume_init() };
        if rng.below(3) == 0 {
            cfg.skin = rng.near(0.1);
            cfg.lo[rng.below(3) as usize] = rng.near(-0.1);
            cfg.hi[rng.below(3) as usize] = rng.near(1.0);
        }
        let mut cells = usize::MAX;
        // SAFETY: `h` has n doubles.
        let st = unsafe { s::undex_sph_cells_needed(&cfg, dim as u32, n, parts.h.as_ptr(), &mut cells) };
        assert_ne!(st, Status::Panic, "cells_needed, case {case}");
        if st != Status::Ok {
            assert_eq!(cells, usize::MAX, "cells_needed wrote on failure, case {case}");
            continue;
        }
        let cap = if rng.below(4) == 0 { rng.below(4) as usize } else { 64 };
        let mut len = s::SphWorkspaceLen {
            doubles: usize::MAX,
            indices: usize::MAX,
        };
        // SAFETY: valid output.
        let st = unsafe { s::undex_sph_workspace_len(dim as u32, n, cap, cells, &mut len) };
        assert_ne!(st, Status::Panic, "workspace_len, case {case}");
        if st != Status::Ok || len.doubles > 1 << 24 || len.indices > 1 << 24 {
            continue; // a huge but honest answer: not allocated here
        }
        let mut dwork = vec![0.0; len.doubles];
        let mut iwork = vec![0u32; len.indices];
        let mats = [ideal_gas_material()];
        let (mut drho, mut dv, mut de) = (vec![SENTINEL; n], vec![SENTINEL; n * dim], vec![SENTINEL; n]);
        let view = parts.view();
        // SAFETY: every array has the length the view and the workspace query state.
        let st = unsafe {
            s::undex_sph_evaluate(
                &cfg,
                mats.as_ptr(),
                mats.len(),
                dim as u32,
                &view,
                0.0,
                cap,
                cells,
                dwork.as_mut_ptr(),
                dwork.len(),
                iwork.as_mut_ptr(),
                iwork.len(),
                drho.as_mut_ptr(),
                dv.as_mut_ptr(),
                de.as_mut_ptr(),
            )
        };
        let mut outs = drho.clone();
        outs.extend_from_slice(&dv);
        outs.extend_from_slice(&de);
        check("sph evaluate", case, st, &outs);
    }
}

/// Bytes of a value, for the "a failing call leaves everything as it was" comparisons.
fn bytes_of<T: Copy>(x: &T) -> Vec<u8> {
    // SAFETY: reading the object representation of a Copy value of plain scalars (no padding in
    // BubbleState is read as uninitialised: the value was produced by a C-ABI call or zeroed).
    unsafe { core::slice::from_raw_parts(x as *const T as *const u8, core::mem::size_of::<T>()).to_vec() }
}

#[test]
fn bem_entry_points() {
    use undex::bem::{BemParams, BemScaling, BubbleState, SiBubbleParams};
    use undex::ffi::bem as b;
    let mut rng = Rng(seed() ^ 6);
    let mut stepped = 0;
    let total = (cases() / 200).max(4);
    for case in 0..total {
        // The seed's near-wall bubble (SI), with one field perturbed or replaced half of the time.
        let mut si = SiBubbleParams {
            rho: 1000.0,
            p_atm: 101_325.0,
            gravity: 9.81,
            depth: 1.0,
            p_vapour: 0.0,
            r_init: 0.0086,
            p_gas_init: 1.3e9,
            lambda: 1.25,
            wall_distance: 0.19,
            has_wall: rng.below(2) as u32,
            reserved: 0,
        };
        if rng.below(2) == 0 {
            let fields = [
                &mut si.rho,
                &mut si.p_atm,
                &mut si.gravity,
                &mut si.depth,
                &mut si.p_vapour,
                &mut si.r_init,
                &mut si.p_gas_init,
                &mut si.lambda,
                &mut si.wall_distance,
            ];
            let k = rng.below(fields.len() as u64) as usize;
            let f = fields.into_iter().nth(k).unwrap();
            *f = rng.near(*f + 1e-3);
        }
        // SAFETY: the C-ABI structs are plain scalars; all-zero is a valid bit pattern for each.
        let (mut p, mut sc): (BemParams, BemScaling) = unsafe { (core::mem::zeroed(), core::mem::zeroed()) };
        let mut r_init = SENTINEL;
        // SAFETY: valid pointers.
        let st = unsafe { b::undex_bem_setup_si(&si, &mut p, &mut sc, &mut r_init) };
        check("bem setup_si", case, st, &[r_init]);
        if st != Status::Ok {
            continue;
        }
        let n = 3 + rng.below(40) as usize;
        let mut ws_len = usize::MAX;
        // SAFETY: valid output.
        let st = unsafe { b::undex_bem_workspace_len(n, &mut ws_len) };
        assert_eq!(st == Status::Ok, n >= 5, "bem workspace_len({n}): {st:?}, case {case}");
        if st != Status::Ok {
            assert_eq!(ws_len, usize::MAX, "bem workspace_len wrote on failure");
            continue;
        }
        let (mut r, mut z, mut phi, mut ws) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; ws_len]);
        // SAFETY: zeroed plain-scalar struct.
        let mut state: BubbleState = unsafe { core::mem::zeroed() };
        let radius = if rng.below(8) == 0 { rng.any() } else { r_init };
        // SAFETY: arrays of n doubles, workspace of ws_len.
        let st = unsafe {
            b::undex_bem_init_sphere(
                &p,
                radius,
                0.0,
                rng.near(-0.1),
                n,
                r.as_mut_ptr(),
                z.as_mut_ptr(),
                phi.as_mut_ptr(),
                ws.as_mut_ptr(),
                ws_len,
                &mut state,
            )
        };
        assert_ne!(st, Status::Panic, "bem init_sphere, case {case}");
        if st != Status::Ok {
            continue;
        }
        for _ in 0..3 {
            if rng.below(10) == 0 {
                let i = rng.below(n as u64) as usize;
                phi[i] = rng.any(); // a garbage state: the step must refuse it and leave everything
            }
            let before = (r.clone(), z.clone(), phi.clone(), bytes_of(&state));
            // SAFETY: as above.
            let st = unsafe {
                b::undex_bem_step(
                    &p,
                    &mut state,
                    n,
                    r.as_mut_ptr(),
                    z.as_mut_ptr(),
                    phi.as_mut_ptr(),
                    ws.as_mut_ptr(),
                    ws_len,
                )
            };
            assert_ne!(st, Status::Panic, "bem step, case {case}");
            if st != Status::Ok {
                let after = (r.clone(), z.clone(), phi.clone(), bytes_of(&state));
                // Compare bit patterns (a NaN the caller put in stays the same NaN).
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                let same = [(&before.0, &after.0), (&before.1, &after.1), (&before.2, &after.2)]
                    .iter()
                    .map(|(a, b)| bits(a) == bits(b))
                    .collect::<Vec<_>>();
                assert!(
                    same.iter().all(|&x| x) && before.3 == after.3,
                    "bem step {st:?} changed the state (r, z, phi unchanged: {same:?}; state unchanged: {}), case {case}",
                    before.3 == after.3
                );
                break;
            }
            assert!(
                r.iter().chain(&z).chain(&phi).all(|x| x.is_finite()),
                "bem step OK with a non-finite node, case {case}"
            );
            stepped += 1;
        }
        fuzz_field(&p, &sc, (&r, &z, &phi), &mut rng, case);
    }
    println!("bem: {total} cases, {stepped} successful steps");
}

fn fuzz_field(
    p: &undex::bem::BemParams,
    sc: &undex::bem::BemScaling,
    (r, z, phi): (&[f64], &[f64], &[f64]),
    rng: &mut Rng,
    case: usize,
) {
    use undex::ffi::bem as b;
    let n = r.len();
    let m = 1 + rng.below(6) as usize;
    let pts: Vec<f64> = (0..2 * m).map(|_| rng.near(0.1)).collect();
    let mut len = 0;
    // SAFETY: valid output.
    if unsafe { b::undex_bem_field_workspace_len(n, m, &mut len) } != Status::Ok {
        return;
    }
    let mut ws = vec![0.0; len];
    let s = SENTINEL;
    let mut out = vec![
        undex::bem::BemFieldSample {
            phi: s,
            u_r: s,
            u_z: s,
            phi_t: s,
            pressure: s
        };
        m
    ];
    // SAFETY: node arrays of n, points of 2m, outputs of m, workspace of len.
    let st = unsafe {
        b::undex_bem_field_pressure(
            p,
            sc,
            n,
            r.as_ptr(),
            z.as_ptr(),
            phi.as_ptr(),
            m,
            pts.as_ptr(),
            out.as_mut_ptr(),
            ws.as_mut_ptr(),
            len,
        )
    };
    let flat: Vec<f64> = out
        .iter()
        .flat_map(|o| [o.phi, o.u_r, o.u_z, o.phi_t, o.pressure])
        .collect();
    check("bem field pressure", case, st, &flat);
}

/// The 3-D BEM family: a small sphere mesh whose coordinates, indices and points are sometimes
/// replaced by garbage, the panel call, the influence block, the collocation rows and the solve.
#[test]
fn bem3d_entry_points() {
    use undex::bem3d::{Bem3dRules, PanelInfluence};
    use undex::ffi::bem3d as b;
    let mut rng = Rng(seed() ^ 14);
    let total = (cases() / 100).max(4);
    let (mut ok_block, mut ok_solve) = (0, 0);
    for case in 0..total {
        let base = rng.below(3) as u32; // 2: an invalid base
        let k = rng.below(4) as usize; // 0: invalid
        let (mut nn, mut nt) = (usize::MAX, usize::MAX);
        // SAFETY: valid outputs.
        let st = unsafe { b::undex_bem3d_sphere_counts(base, k, &mut nn, &mut nt) };
        assert_ne!(st, Status::Panic);
        if st != Status::Ok {
            assert_eq!(
                (nn, nt),
                (usize::MAX, usize::MAX),
                "sphere_counts wrote on failure, case {case}"
            );
            continue;
        }
        let (mut v, mut t) = (vec![SENTINEL; 3 * nn], vec![0u32; 3 * nt]);
        let centre = [rng.near(0.1), 0.0, 0.0];
        let radius = if rng.below(6) == 0 { rng.any() } else { 1.0 };
        // SAFETY: buffers of the counted sizes.
        let st = unsafe {
            b::undex_bem3d_sphere_mesh(base, k, radius, centre.as_ptr(), v.as_mut_ptr(), nn, t.as_mut_ptr(), nt)
        };
        check(
            "bem3d sphere_mesh",
            case,
            st,
            if st == Status::Ok { &v } else { &v[..1] },
        );
        if st != Status::Ok {
            continue;
        }
        // garbage: a coordinate, an index
        if rng.below(6) == 0 {
            let i = rng.below(v.len() as u64) as usize;
            v[i] = rng.any();
        }
        if rng.below(10) == 0 {
            let i = rng.below(t.len() as u64) as usize;
            t[i] = rng.below(nn as u64 + 2) as u32;
        }
        let rules = if rng.below(8) == 0 {
            Bem3dRules {
                mid: rng.any(),
                far: rng.any(),
            }
        } else {
            Bem3dRules::DEFAULT
        };
        // one point against one panel
        let x: [f64; 3] = core::array::from_fn(|_| if rng.below(5) == 0 { rng.any() } else { rng.near(0.7) });
        let tri = rng.below(nt as u64) as usize;
        let pv: Vec<f64> = (0..9)
            .map(|m| v[3 * (t[3 * tri + m / 3] as usize % nn) + m % 3])
            .collect();
        let mut f = PanelInfluence {
            slp: [SENTINEL; 3],
            dlp: [SENTINEL; 3],
        };
        let flag = rng.below(3) as u32;
        // SAFETY: valid pointers of the stated sizes.
        let st = unsafe { b::undex_bem3d_panel_influence(x.as_ptr(), pv.as_ptr(), flag, &rules, &mut f) };
        check("bem3d panel_influence", case, st, &[f.slp, f.dlp].concat());
        // the block
        let np = 1 + rng.below(4) as usize;
        let pts: Vec<f64> = (0..3 * np)
            .map(|_| if rng.below(20) == 0 { rng.any() } else { rng.near(0.9) })
            .collect();
        let mut len = 3 * np * nt;
        if rng.below(8) == 0 {
            len = rng.below(2 * len as u64 + 2) as usize;
        }
        let (mut s, mut d) = (vec![SENTINEL; len], vec![SENTINEL; len]);
        // SAFETY: valid pointers of the stated sizes (len is what the buffers hold).
        let st = unsafe {
            b::undex_bem3d_influence_block(
                pts.as_ptr(),
                np,
                v.as_ptr(),
                nn,
                t.as_ptr(),
                nt,
                &rules,
                s.as_mut_ptr(),
                d.as_mut_ptr(),
                len,
            )
        };
        check("bem3d influence_block", case, st, &[s, d].concat());
        ok_block += (st == Status::Ok) as usize;
        // the full matrices and the solve
        ok_solve += bem3d_solve_case(&mut rng, case, (&v, nn), (&t, nt), &rules) as usize;
    }
    println!("bem3d: {total} cases, {ok_block} blocks and {ok_solve} solves OK");
    // a third of the cases have an invalid base or k = 0 on purpose: a handful (Miri) may not reach
    // a successful call, a hundred must
    if total >= 100 {
        assert!(
            ok_block > 0 && ok_solve > 0,
            "the fuzzer never reached a successful call"
        );
    }
}

/// The full matrices of a fuzzed 3-D mesh and the Dirichlet → Neumann solve; true when the solve
/// succeeded.
fn bem3d_solve_case(
    rng: &mut Rng,
    case: usize,
    (v, nn): (&[f64], usize),
    (t, nt): (&[u32], usize),
    rules: &undex::bem3d::Bem3dRules,
) -> bool {
    use undex::ffi::bem3d as b;
    let (mut sm, mut km) = (vec![SENTINEL; nn * nn], vec![SENTINEL; nn * nn]);
    // SAFETY: valid pointers of the stated sizes.
    let st = unsafe {
        b::undex_bem3d_assemble_rows(
            v.as_ptr(),
            nn,
            t.as_ptr(),
            nt,
            rules,
            0,
            nn,
            sm.as_mut_ptr(),
            km.as_mut_ptr(),
            nn * nn,
        )
    };
    check("bem3d assemble_rows", case, st, &[sm.clone(), km.clone()].concat());
    if st != Status::Ok {
        return false;
    }
    let u: Vec<f64> = (0..nn)
        .map(|_| if rng.below(30) == 0 { rng.any() } else { rng.near(1.0) })
        .collect();
    let mut ws_len = 0;
    // SAFETY: valid output.
    assert_eq!(
        unsafe { b::undex_bem3d_solve_workspace_len(nn, &mut ws_len) },
        Status::Ok
    );
    let ws_len = if rng.below(10) == 0 {
        rng.below(ws_len as u64) as usize
    } else {
        ws_len
    };
    let mut ws = vec![0.0; ws_len];
    let mut q = vec![SENTINEL; nn];
    // SAFETY: valid pointers of the stated sizes.
    let st = unsafe {
        b::undex_bem3d_neumann_from_dirichlet(
            sm.as_ptr(),
            km.as_ptr(),
            nn,
            u.as_ptr(),
            q.as_mut_ptr(),
            ws.as_mut_ptr(),
            ws_len,
        )
    };
    check("bem3d neumann_from_dirichlet", case, st, &q);
    st == Status::Ok
}

#[test]
fn bem_cylinder_workspace_len() {
    // the tank's cylinder in the parameters: the length is reported only for valid parameters and
    // node counts, never written on failure, and covers the workspace the step needs
    use undex::bem::{workspace_len_for, BemParams};
    use undex::ffi::bem as b;
    let mut rng = Rng(seed() ^ 23);
    for case in 0..(cases() / 20).max(10) {
        let mut p = BemParams::benchmark(100.0, 1.4, 0.2);
        p.has_wall = rng.below(2) as u32;
        p.wall_z = -rng.near(3.0).abs();
        p.has_surface = rng.below(2) as u32;
        p.surface_z = rng.near(3.0);
        p.cylinder_nodes = [0, 3, 5, 17, 9000, u32::MAX][rng.below(6) as usize];
        p.cylinder_radius = if rng.below(4) == 0 { rng.any() } else { rng.near(4.0) };
        let n = [3, 5, 25, 100_000][rng.below(4) as usize];
        let mut len = usize::MAX;
        // SAFETY: valid pointers.
        let st = unsafe { b::undex_bem_workspace_len_params(&p, n, &mut len) };
        assert_ne!(st, Status::Panic, "case {case}");
        let valid = p.validate().is_ok() && (5..=8192).contains(&n) && p.cylinder_nodes <= 8192;
        assert_eq!(st == Status::Ok, valid, "case {case}: {st:?} for {p:?}, n = {n}");
        if st == Status::Ok {
            assert_eq!(len, workspace_len_for(&p, n), "case {case}");
        } else {
            assert_eq!(len, usize::MAX, "case {case}: written on failure");
        }
        // the field and hand-off queries with the parameters: the same validity, their own lengths
        let m = [0, 7, 1 << 24, (1 << 24) + 1][rng.below(4) as usize];
        let mut flen = usize::MAX;
        // SAFETY: valid pointers.
        let st = unsafe { b::undex_bem_field_workspace_len_params(&p, n, m, &mut flen) };
        assert_eq!(st == Status::Ok, valid && m <= 1 << 24, "case {case}: {st:?}");
        if st == Status::Ok {
            assert_eq!(
                flen,
                undex::bem::field_pressure_workspace_len_for(&p, n, m),
                "case {case}"
            );
        } else {
            assert_eq!(flen, usize::MAX, "case {case}: written on failure");
        }
        let bx = undex::coupling::lattice::MeridianBox {
            r_max: rng.near(1.0).abs(),
            z_min: -0.5,
            z_max: 0.5,
        };
        let dx = [0.1, 1e-9, -1.0, f64::NAN][rng.below(4) as usize];
        let (mut np, mut hl) = (usize::MAX, usize::MAX);
        // SAFETY: valid pointers.
        let st = unsafe { b::undex_bem_handoff_workspace_len_params(&p, n, &bx, dx, &mut np, &mut hl) };
        assert_ne!(st, Status::Panic, "case {case}");
        if st == Status::Ok {
            assert!(valid, "case {case}");
            assert_eq!(
                hl,
                undex::coupling::handoff::handoff_workspace_len_for(&p, n, np),
                "case {case}"
            );
        } else {
            assert_eq!((np, hl), (usize::MAX, usize::MAX), "case {case}: written on failure");
        }
    }
}

/// Bit-for-bit equality (NaN included).
fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

/// The 3-D bubble family: small icospheres with garbage parameters, radius, centre, workspace
/// length, node count, a coordinate or an index; start, two steps and the diagnostics. A failing
/// call leaves the nodes, φ and the state bit for bit; an OK one leaves them finite.
#[test]
fn bem3d_bubble_entry_points() {
    use undex::bem3d::{Bubble3dDiagnostics, Bubble3dParams, Bubble3dState};
    use undex::ffi::bem3d as b;
    let mut rng = Rng(seed() ^ 24);
    let total = (cases() / 100).max(4);
    let (mut ok_start, mut ok_step) = (0, 0);
    for case in 0..total {
        let k = 1 + rng.below(2) as usize;
        let (mut nn, mut nt) = (0, 0);
        // SAFETY: valid outputs.
        assert_eq!(
            unsafe { b::undex_bem3d_sphere_counts(0, k, &mut nn, &mut nt) },
            Status::Ok
        );
        let (mut v, mut t) = (vec![0.0; 3 * nn], vec![0u32; 3 * nt]);
        // SAFETY: buffers of the counted sizes.
        let st =
            unsafe { b::undex_bem3d_sphere_mesh(0, k, 0.2, [0.0; 3].as_ptr(), v.as_mut_ptr(), nn, t.as_mut_ptr(), nt) };
        assert_eq!(st, Status::Ok);
        let mut p = Bubble3dParams::benchmark(100.0, 1.4, 4.0 / 3.0 * std::f64::consts::PI * 0.008);
        match rng.below(8) {
            0 => p.epsilon = rng.any(),
            1 => p.lambda = rng.near(1.4),
            2 => p.dphi = rng.any(),
            3 => {
                p.has_wall = rng.below(3) as u32;
                p.wall_point = [0.0, 0.0, -rng.near(0.5)];
            }
            4 => p.up = [rng.near(1.0), 0.0, 0.0],
            _ => {}
        }
        if rng.below(6) == 0 {
            let i = rng.below(v.len() as u64) as usize;
            v[i] = rng.any();
        }
        if rng.below(8) == 0 {
            let i = rng.below(t.len() as u64) as usize;
            t[i] = rng.below(nn as u64 + 2) as u32;
        }
        let radius = if rng.below(6) == 0 { rng.any() } else { 0.2 };
        let centre = [if rng.below(8) == 0 { rng.any() } else { 0.0 }, 0.0, 0.0];
        let want = nn * nn + 48 * nn;
        let ws_len = if rng.below(6) == 0 { want - 1 } else { want };
        let n_arg = if rng.below(10) == 0 { nn - 1 } else { nn }; // nn − 1: refused, buffers large enough
        let mut ws = vec![0.0; ws_len];
        let mut phi = vec![SENTINEL; nn];
        let mut st3 = Bubble3dState {
            t: SENTINEL,
            ..Default::default()
        };
        let v_in = v.clone();
        // SAFETY: buffers of at least the stated lengths (n_arg ≤ nn).
        let s = unsafe {
            b::undex_bem3d_bubble_start(
                &p,
                t.as_ptr(),
                nt,
                radius,
                centre.as_ptr(),
                0.0,
                v.as_mut_ptr(),
                phi.as_mut_ptr(),
                n_arg,
                ws.as_mut_ptr(),
                ws_len,
                &mut st3,
            )
        };
        assert_ne!(s, Status::Panic, "bubble3d start, case {case}");
        if s != Status::Ok {
            assert!(
                same_bits(&v, &v_in) && phi.iter().all(|x| x.to_bits() == SENTINEL.to_bits()),
                "start wrote on failure, case {case}"
            );
            assert_eq!(
                st3.t.to_bits(),
                SENTINEL.to_bits(),
                "start wrote the state on failure, case {case}"
            );
            continue;
        }
        ok_start += 1;
        check("bem3d bubble start", case, s, &[v.clone(), phi.clone()].concat());
        for _ in 0..2 {
            let (v0, phi0, st0) = (v.clone(), phi.clone(), st3);
            // SAFETY: as above.
            let s = unsafe {
                b::undex_bem3d_bubble_step(
                    &p,
                    &mut st3,
                    t.as_ptr(),
                    nt,
                    v.as_mut_ptr(),
                    phi.as_mut_ptr(),
                    n_arg,
                    ws.as_mut_ptr(),
                    ws_len,
                )
            };
            assert_ne!(s, Status::Panic, "bubble3d step, case {case}");
            if s != Status::Ok {
                assert!(
                    v == v0 && phi == phi0 && st3 == st0,
                    "step wrote on failure, case {case}"
                );
                break;
            }
            ok_step += 1;
            check("bem3d bubble step", case, s, &[v.clone(), phi.clone()].concat());
        }
        let mut d = Bubble3dDiagnostics {
            volume: SENTINEL,
            ..Default::default()
        };
        // SAFETY: valid pointers.
        let s = unsafe { b::undex_bem3d_bubble_diagnostics(&st3, &mut d) };
        assert_eq!(s, Status::Ok, "case {case}");
        let all = [
            d.t,
            d.volume,
            d.r_eq,
            d.e_kinetic,
            d.e_potential,
            d.e_gas,
            d.e_total,
            d.p_gas,
            d.wall_gap,
            d.max_speed,
            d.jet_gap,
            d.jet_node,
        ];
        assert!(
            d.volume > 0.0 && all.iter().chain(&d.centroid).chain(&d.kelvin).all(|x| x.is_finite()),
            "case {case}: OK with a non-finite diagnostic {d:?}"
        );
    }
    println!("bem3d bubble: {total} cases, {ok_start} starts and {ok_step} steps OK");
    if total >= 20 {
        assert!(
            ok_start > 0 && ok_step > 0,
            "the fuzzer never reached a successful call"
        );
    }
}

/// The 3-D bubble's refresh, getters and field at host points (`undex_bem3d_bubble_refresh`,
/// `_normal_derivative`, `_node_rates`, `undex_bem3d_field`, `undex_bem3d_panel_gradient`): a
/// started bubble, then perturbed parameters, scales, points (inside the bubble, behind a wall,
/// non-finite, huge), lengths, a stale state and a corrupted workspace. The three properties, and
/// an OK field call equals the core's `field_at_si` bit for bit.
#[test]
fn bem3d_field_entry_points() {
    use undex::bem3d::{Bubble3dParams, Bubble3dState};
    use undex::ffi::bem3d as b;
    let mut rng = Rng(seed() ^ 25);
    let total = (cases() / 100).max(4);
    let (mut ok_field, mut ok_get, mut ok_grad) = (0, 0, 0);
    for case in 0..total {
        // Miri: the 12-node icosahedron only
        let k = if cfg!(miri) { 1 } else { 1 + rng.below(2) as usize };
        let (mut nn, mut nt) = (0, 0);
        // SAFETY: valid outputs.
        assert_eq!(
            unsafe { b::undex_bem3d_sphere_counts(0, k, &mut nn, &mut nt) },
            Status::Ok
        );
        let (mut v, mut t) = (vec![0.0; 3 * nn], vec![0u32; 3 * nt]);
        // SAFETY: buffers of the counted sizes.
        let s =
            unsafe { b::undex_bem3d_sphere_mesh(0, k, 0.2, [0.0; 3].as_ptr(), v.as_mut_ptr(), nn, t.as_mut_ptr(), nt) };
        assert_eq!(s, Status::Ok);
        let p0 = Bubble3dParams::benchmark(100.0, 1.4, 4.0 / 3.0 * std::f64::consts::PI * 0.008);
        let ws_len = nn * nn + 48 * nn;
        let mut ws = vec![0.0; ws_len];
        let mut phi = vec![0.0; nn];
        let mut st = Bubble3dState::default();
        // SAFETY: buffers of the stated lengths.
        let s = unsafe {
            b::undex_bem3d_bubble_start(
                &p0,
                t.as_ptr(),
                nt,
                0.2,
                [0.0; 3].as_ptr(),
                -0.05,
                v.as_mut_ptr(),
                phi.as_mut_ptr(),
                nn,
                ws.as_mut_ptr(),
                ws_len,
                &mut st,
            )
        };
        assert_eq!(s, Status::Ok, "case {case}");
        let mut p = p0;
        match rng.below(8) {
            0 => p.epsilon = rng.any(),
            1 => p.delta = rng.near(0.3),
            2 => {
                p.has_wall = rng.below(3) as u32;
                p.wall_point = [0.0, 0.0, -rng.near(0.5)];
            }
            3 => p.up = [rng.near(1.0), 0.0, 0.0],
            _ => {}
        }
        if rng.below(8) == 0 {
            let i = rng.below(phi.len() as u64) as usize;
            phi[i] = rng.any();
        }
        // refresh (perturbed parameters): the state only on success
        let st0 = st;
        // SAFETY: buffers of the stated lengths.
        let s = unsafe {
            b::undex_bem3d_bubble_refresh(
                &p,
                &mut st,
                t.as_ptr(),
                nt,
                v.as_ptr(),
                phi.as_ptr(),
                nn,
                ws.as_mut_ptr(),
                ws_len,
            )
        };
        assert_ne!(s, Status::Panic, "refresh, case {case}");
        if s != Status::Ok {
            assert_eq!(st, st0, "refresh wrote the state on failure, case {case}");
        }
        // getters, with a stale state or a corrupted workspace now and then
        let mut stg = st;
        if rng.below(6) == 0 {
            stg.velocity_valid = rng.below(3) as u32;
        }
        if rng.below(6) == 0 {
            let i = rng.below(ws_len as u64) as usize;
            ws[i] = rng.any();
        }
        let n_arg = if rng.below(10) == 0 { nn - 1 } else { nn };
        let wl = if rng.below(8) == 0 { ws_len - 1 } else { ws_len };
        let (mut q, mut vel, mut dp) = (vec![SENTINEL; nn], vec![SENTINEL; 3 * nn], vec![SENTINEL; nn]);
        // SAFETY: outputs of at least n_arg (3 n_arg) doubles.
        let s = unsafe { b::undex_bem3d_bubble_normal_derivative(&stg, ws.as_ptr(), wl, q.as_mut_ptr(), n_arg) };
        check("bem3d normal_derivative", case, s, &q[..n_arg]);
        let s2 = unsafe {
            b::undex_bem3d_bubble_node_rates(&stg, ws.as_ptr(), wl, vel.as_mut_ptr(), dp.as_mut_ptr(), n_arg)
        };
        check(
            "bem3d node_rates",
            case,
            s2,
            &[&vel[..3 * n_arg], &dp[..n_arg]].concat(),
        );
        ok_get += (s == Status::Ok && s2 == Status::Ok) as usize;
        ok_field += fuzz3_field(&mut rng, case, &p, &t, &v, &phi) as usize;
        ok_grad += fuzz3_panel_gradient(&mut rng, case, &v) as usize;
    }
    println!("bem3d field: {total} cases, {ok_get} getter pairs, {ok_field} field calls, {ok_grad} panel gradients OK");
    if total >= 20 {
        assert!(
            ok_get > 0 && ok_field > 0 && ok_grad > 0,
            "the fuzzer never reached a successful call"
        );
    }
}

/// One fuzzed `undex_bem3d_field` call at 1 to 3 host points [m] on a started state: the outputs
/// only on success and equal to the core's bit for bit. Returns whether it succeeded.
fn fuzz3_field(
    rng: &mut Rng,
    case: usize,
    p: &undex::bem3d::Bubble3dParams,
    t: &[u32],
    v: &[f64],
    phi: &[f64],
) -> bool {
    use undex::bem::BemScaling;
    use undex::bem3d::field::{field_at_si, field_workspace_len, Field3dSample};
    use undex::ffi::bem3d as b;
    let (nn, nt) = (v.len() / 3, t.len() / 3);
    // the field at 1 to 3 host points [m]
    let mut sc = BemScaling::from_si(1000.0, 1.5e5, 2340.0, 0.3).unwrap();
    if rng.below(8) == 0 {
        sc.velocity = rng.near(sc.velocity);
    }
    let m = 1 + rng.below(3) as usize;
    let mut pts: Vec<f64> = (0..3 * m).map(|_| 0.3 * (rng.unit() - 0.5)).collect();
    for i in 0..m {
        pts[3 * i] += 0.12; // outside the bubble (radius 0.2 · 0.3 m = 0.06 m)
    }
    if rng.below(6) == 0 {
        let i = rng.below(pts.len() as u64) as usize;
        pts[i] = rng.any();
    }
    let want = field_workspace_len(nn, m);
    let fl = if rng.below(8) == 0 { want - 1 } else { want };
    let mut fws = vec![0.0; want];
    let mut out = vec![
        Field3dSample {
            phi: SENTINEL,
            velocity: [SENTINEL; 3],
            phi_t: SENTINEL,
            pressure: SENTINEL
        };
        m
    ];
    // SAFETY: buffers of the stated lengths.
    let s = unsafe {
        b::undex_bem3d_field(
            p,
            &sc,
            t.as_ptr(),
            nt,
            v.as_ptr(),
            phi.as_ptr(),
            nn,
            m,
            pts.as_ptr(),
            out.as_mut_ptr(),
            fws.as_mut_ptr(),
            fl,
        )
    };
    let flat: Vec<f64> = out
        .iter()
        .flat_map(|o| [o.phi, o.velocity[0], o.velocity[1], o.velocity[2], o.phi_t, o.pressure])
        .collect();
    check("bem3d field", case, s, &flat);
    if s == Status::Ok {
        let pp: Vec<[f64; 3]> = pts.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
        let mut core = vec![Field3dSample::default(); m];
        field_at_si(p, &sc, t, v, phi, &pp, &mut core, &mut fws).unwrap();
        assert_eq!(core, out, "C ABI and core differ, case {case}");
    }
    s == Status::Ok
}

/// One fuzzed `undex_bem3d_panel_gradient` call: a panel of the mesh `v` (perturbed now and then)
/// against a random point. Returns whether it succeeded.
fn fuzz3_panel_gradient(rng: &mut Rng, case: usize, v: &[f64]) -> bool {
    use undex::bem3d::field::PanelGradient;
    use undex::bem3d::PanelInfluence;
    use undex::ffi::bem3d as b;
    // a panel against a random point
    let a: Vec<f64> = v[..9]
        .iter()
        .map(|&c| if rng.below(12) == 0 { rng.any() } else { c })
        .collect();
    let x = [
        rng.near(0.3),
        rng.near(-0.1),
        if rng.below(10) == 0 { rng.any() } else { rng.near(0.2) },
    ];
    let mut f = PanelInfluence {
        slp: [SENTINEL; 3],
        dlp: [SENTINEL; 3],
    };
    let mut g = PanelGradient {
        slp: [[SENTINEL; 3]; 3],
        dlp: [[SENTINEL; 3]; 3],
    };
    // SAFETY: valid pointers.
    let s = unsafe { b::undex_bem3d_panel_gradient(x.as_ptr(), a.as_ptr(), &mut f, &mut g) };
    let all: Vec<f64> = f
        .slp
        .iter()
        .chain(&f.dlp)
        .chain(g.slp.iter().flatten())
        .chain(g.dlp.iter().flatten())
        .copied()
        .collect();
    check("bem3d panel_gradient", case, s, &all);
    s == Status::Ok
}

/// A rigid structure for [`bem3d_rigid_entry_points`]: an octahedral sphere of radius 0.3 below the
/// bubble, possibly perturbed (a coordinate, an index), and its cache length.
fn fuzz_structure(rng: &mut Rng) -> (Vec<f64>, Vec<u32>) {
    use undex::bem3d::{sphere_counts, sphere_mesh, SphereBase};
    let k = 1 + rng.below(2) as usize;
    let (nn, nt) = sphere_counts(SphereBase::Octahedron, k).unwrap();
    let (mut v, mut t) = (vec![0.0; 3 * nn], vec![0u32; 3 * nt]);
    sphere_mesh(SphereBase::Octahedron, k, 0.3, [0.0, 0.0, -0.7], &mut v, &mut t).unwrap();
    if rng.below(8) == 0 {
        let i = rng.below(v.len() as u64) as usize;
        v[i] = rng.any();
    }
    if rng.below(10) == 0 {
        let i = rng.below(t.len() as u64) as usize;
        t[i] = rng.below(nn as u64 + 2) as u32;
    }
    if rng.below(10) == 0 {
        t.swap(0, 1); // one triangle turned: not closed and oriented, maybe refused by the volume
    }
    (v, t)
}

/// The rigid-structure family: garbage structures, caches (length, a corrupted entry, another
/// wall), parameters and workspaces; prepare, start, a step, the structure potential and a wall
/// refinement pass. OK results equal the core's bit for bit; a failing call leaves its outputs.
#[test]
fn bem3d_rigid_entry_points() {
    use undex::bem3d::bubble::{start_rigid, step_rigid, workspace_len_rigid};
    use undex::bem3d::{sphere_counts, sphere_mesh, Bubble3dParams, Bubble3dState, RigidSurface, SphereBase};
    use undex::ffi::bem3d as b;
    let mut rng = Rng(seed() ^ 31);
    let total = (cases() / 200).max(4);
    let (mut ok_prepare, mut ok_step) = (0, 0);
    for case in 0..total {
        let mut p = Bubble3dParams::benchmark(100.0, 1.4, 4.0 / 3.0 * std::f64::consts::PI * 0.008);
        match rng.below(6) {
            0 => p.epsilon = rng.any(),
            1 => {
                p.has_wall = rng.below(3) as u32;
                p.wall_point = [0.0, 0.0, -rng.near(1.5)];
            }
            2 => p.dphi = rng.any(),
            _ => {}
        }
        let (rv, rt) = fuzz_structure(&mut rng);
        let (nr, nrt) = (rv.len() / 3, rt.len() / 3);
        let Some((cache, cl)) = fuzz3_rigid_prepare(&mut rng, case, &mut p, &rv, &rt) else {
            continue;
        };
        ok_prepare += 1;
        let (nn, nt) = sphere_counts(SphereBase::Icosahedron, 1).unwrap();
        let (mut v, mut t) = (vec![0.0; 3 * nn], vec![0u32; 3 * nt]);
        sphere_mesh(SphereBase::Icosahedron, 1, 0.2, [0.0; 3], &mut v, &mut t).unwrap();
        let wl = workspace_len_rigid(nn, nr).unwrap();
        let ws_len = if rng.below(8) == 0 { wl - 1 } else { wl };
        let rig = b::Rigid3d {
            vertices: rv.as_ptr(),
            n_nodes: nr,
            triangles: rt.as_ptr(),
            n_triangles: nrt,
            cache: cache.as_ptr(),
            cache_len: cl,
        };
        let (mut ws, mut phi) = (vec![0.0; ws_len], vec![SENTINEL; nn]);
        let mut st = Bubble3dState::default();
        let v_in = v.clone();
        // SAFETY: buffers of the stated lengths.
        let s = unsafe {
            b::undex_bem3d_bubble_start_rigid(
                &p,
                &rig,
                t.as_ptr(),
                nt,
                0.2,
                [0.0; 3].as_ptr(),
                0.0,
                v.as_mut_ptr(),
                phi.as_mut_ptr(),
                nn,
                ws.as_mut_ptr(),
                ws_len,
                &mut st,
            )
        };
        check("bem3d rigid start", case, s, &phi);
        // the core on the same inputs
        let core = RigidSurface::new(&p, &rv, &rt, &cache);
        let (mut cv, mut cphi, mut cws, mut cst) = (v_in.clone(), vec![SENTINEL; nn], vec![0.0; wl], st);
        let cs = core.and_then(|r| {
            start_rigid(
                &p,
                Some(&r),
                &t,
                0.2,
                [0.0; 3],
                0.0,
                &mut cst,
                &mut cv,
                &mut cphi,
                &mut cws[..ws_len],
            )
        });
        assert_eq!(
            s,
            cs.as_ref().map_or_else(|e| e.status(), |_| Status::Ok),
            "start status, case {case}"
        );
        if s != Status::Ok {
            assert!(
                same_bits(&v, &v_in) && same_bits(&phi, &cphi),
                "start wrote, case {case}"
            );
            continue;
        }
        assert!(
            same_bits(&v, &cv) && same_bits(&phi, &cphi) && st == cst,
            "start differs, case {case}"
        );
        let (v0, phi0, st0) = (v.clone(), phi.clone(), st);
        // SAFETY: as above.
        let s = unsafe {
            b::undex_bem3d_bubble_step_rigid(
                &p,
                &rig,
                &mut st,
                t.as_ptr(),
                nt,
                v.as_mut_ptr(),
                phi.as_mut_ptr(),
                nn,
                ws.as_mut_ptr(),
                ws_len,
            )
        };
        check_in_place("bem3d rigid step", case, s, &[v.clone(), phi.clone()].concat());
        let r = RigidSurface::new(&p, &rv, &rt, &cache).unwrap();
        let cs = step_rigid(&p, Some(&r), &mut cst, &t, &mut cv, &mut cphi, &mut cws[..ws_len]);
        assert_eq!(
            s,
            cs.as_ref().map_or_else(|e| e.status(), |_| Status::Ok),
            "step status, case {case}"
        );
        if s != Status::Ok {
            assert!(v == v0 && phi == phi0 && st == st0, "step wrote, case {case}");
            continue;
        }
        assert!(
            same_bits(&v, &cv) && same_bits(&phi, &cphi) && st == cst,
            "step differs, case {case}"
        );
        ok_step += 1;
        fuzz3_rigid_potential(&mut rng, case, (&st, &ws, nn, nr), (&cst, &cws));
        fuzz3_rigid_refresh(
            &mut rng,
            case,
            (&p, &rig, &r),
            (&mut st, &mut ws, &v, &phi, &t),
            (&mut cst, &mut cws, &cv),
        );
        fuzz3_rigid_field(&mut rng, case, &p, &rig, (&rv, &rt, &cache), (&v, &phi, &t));
        fuzz3_refine(&mut rng, case, &p, st, &v, &phi, &t);
    }
    println!("bem3d rigid family: {total} cases, {ok_prepare} prepared, {ok_step} OK steps");
    assert!(ok_step > 0, "no OK step");
}

/// Prepares a structure's cache through the C ABI (its length sometimes one too long) and against
/// the core, bit for bit; then sometimes corrupts an entry or moves the wall. `None` where the C
/// call failed (the cache untouched).
fn fuzz3_rigid_prepare(
    rng: &mut Rng,
    case: usize,
    p: &mut undex::bem3d::Bubble3dParams,
    rv: &[f64],
    rt: &[u32],
) -> Option<(Vec<f64>, usize)> {
    use undex::bem3d::rigid::{cache_len, prepare};
    use undex::ffi::bem3d as b;
    let (nr, nrt) = (rv.len() / 3, rt.len() / 3);
    let want = nr * nr + 4;
    let cl = if rng.below(8) == 0 { want + 1 } else { want };
    let mut cache = vec![SENTINEL; cl];
    // SAFETY: buffers of the stated lengths.
    let s = unsafe { b::undex_bem3d_rigid_prepare(p, rv.as_ptr(), nr, rt.as_ptr(), nrt, cache.as_mut_ptr(), cl) };
    check("bem3d rigid prepare", case, s, &cache);
    if s != Status::Ok {
        assert!(
            cache.iter().all(|x| x.to_bits() == SENTINEL.to_bits()),
            "prepare wrote, case {case}"
        );
        return None;
    }
    let mut core_cache = vec![0.0; cache_len(nr).unwrap()];
    prepare(p, rv, rt, &mut core_cache).unwrap();
    assert!(
        same_bits(&cache, &core_cache),
        "prepare differs from the core, case {case}"
    );
    match rng.below(8) {
        0 => cache[rng.below(cl as u64) as usize] = rng.any(),
        1 => p.wall_point[2] -= 0.5, // another wall than the one prepared
        _ => {}
    }
    Some((cache, cl))
}

/// The structure potential of a stepped state through the C ABI (its output sometimes one too
/// long) against the core's state `cst` / workspace `cws`, bit for bit; a failure writes nothing.
fn fuzz3_rigid_potential(
    rng: &mut Rng,
    case: usize,
    (st, ws, nn, nr): (&undex::bem3d::Bubble3dState, &[f64], usize, usize),
    (cst, cws): (&undex::bem3d::Bubble3dState, &[f64]),
) {
    use undex::ffi::bem3d as b;
    let n_out = if rng.below(6) == 0 { nr + 1 } else { nr };
    let mut pr = vec![SENTINEL; n_out];
    // SAFETY: buffers of the stated lengths.
    let s = unsafe { b::undex_bem3d_bubble_rigid_potential(st, ws.as_ptr(), ws.len(), nn, pr.as_mut_ptr(), n_out) };
    check("bem3d rigid potential", case, s, &pr);
    if s == Status::Ok {
        let mut cp = vec![0.0; nr];
        undex::bem3d::bubble::rigid_potential(cst, nr, cws, &mut cp).unwrap();
        assert!(same_bits(&pr, &cp), "rigid potential differs, case {case}");
    } else {
        assert!(
            pr.iter().all(|x| x.to_bits() == SENTINEL.to_bits()),
            "potential wrote, case {case}"
        );
    }
}

/// A refresh of the stepped nodes with φ perturbed at one node (possibly to garbage) through the C
/// ABI against the core: equal on success; on failure the state and the committed velocity,
/// ∂φ/∂n and structure potential are as they were.
#[allow(clippy::type_complexity)]
fn fuzz3_rigid_refresh(
    rng: &mut Rng,
    case: usize,
    (p, rig, r): (
        &undex::bem3d::Bubble3dParams,
        &undex::ffi::bem3d::Rigid3d,
        &undex::bem3d::RigidSurface<'_>,
    ),
    (st, ws, v, phi, t): (&mut undex::bem3d::Bubble3dState, &mut Vec<f64>, &[f64], &[f64], &[u32]),
    (cst, cws, cv): (&mut undex::bem3d::Bubble3dState, &mut Vec<f64>, &[f64]),
) {
    use undex::ffi::bem3d as b;
    let (nn, nt, ws_len) = (phi.len(), t.len() / 3, ws.len());
    let nr = r.n_nodes();
    // refresh of the same nodes (φ perturbed at one node, possibly to garbage): as the core
    let mut phi2 = phi.to_vec();
    phi2[rng.below(nn as u64) as usize] = if rng.below(4) == 0 { rng.any() } else { 0.01 };
    let (st_keep, ws_keep) = (*st, ws.clone());
    // SAFETY: buffers of the stated lengths.
    let s = unsafe {
        b::undex_bem3d_bubble_refresh_rigid(
            p,
            rig,
            st,
            t.as_ptr(),
            nt,
            v.as_ptr(),
            phi2.as_ptr(),
            nn,
            ws.as_mut_ptr(),
            ws_len,
        )
    };
    assert_ne!(s, Status::Panic, "refresh, case {case}");
    let cs = undex::bem3d::bubble::refresh_rigid(p, Some(r), cst, t, cv, &phi2, &mut cws[..ws_len]);
    assert_eq!(
        s,
        cs.as_ref().map_or_else(|e| e.status(), |_| Status::Ok),
        "refresh status, case {case}"
    );
    if s == Status::Ok {
        assert!(
            *st == *cst && same_bits(ws, &cws[..ws_len]),
            "refresh differs, case {case}"
        );
    } else {
        // the state and the committed velocity, ∂φ/∂n and structure potential are as they were
        let committed = |st: &undex::bem3d::Bubble3dState, w: &[f64]| {
            let (mut q, mut u, mut d, mut pr) = (vec![0.0; nn], vec![0.0; 3 * nn], vec![0.0; nn], vec![0.0; nr]);
            undex::bem3d::bubble::normal_derivative(st, w, &mut q).unwrap();
            undex::bem3d::bubble::node_rates(st, w, &mut u, &mut d).unwrap();
            undex::bem3d::bubble::rigid_potential(st, nr, w, &mut pr).unwrap();
            [q, u, d, pr].concat()
        };
        assert!(*st == st_keep, "refresh wrote the state, case {case}");
        assert!(
            same_bits(&committed(st, ws), &committed(&st_keep, &ws_keep)),
            "refresh changed the committed velocity, case {case}"
        );
    }
}

/// The field at a garbage or plain host point and the load on the structure through the C ABI
/// against the core, bit for bit; failures leave the outputs at the sentinel.
fn fuzz3_rigid_field(
    rng: &mut Rng,
    case: usize,
    p: &undex::bem3d::Bubble3dParams,
    rig: &undex::ffi::bem3d::Rigid3d,
    structure: (&[f64], &[u32], &[f64]),
    bubble: (&[f64], &[f64], &[u32]),
) {
    use undex::bem::BemScaling;
    use undex::bem3d::field::{field_at_si_rigid, field_workspace_len_rigid, rigid_load_si, Field3dSample};
    use undex::bem3d::RigidSurface;
    use undex::ffi::bem3d as b;
    let (rv, rt, cache) = structure;
    let (v, phi, t) = bubble;
    let (nn, nt, nr) = (phi.len(), t.len() / 3, rv.len() / 3);
    let sc = BemScaling {
        length: 1.0,
        pressure: 1.0,
        density: 1.0,
        velocity: 1.0,
        time: 1.0,
        p_inf: 1.0,
        p_vapour: 0.0,
    };
    let y = match rng.below(4) {
        0 => [rng.any(), 0.0, 0.0],
        1 => [0.0, 0.0, -0.7], // inside the structure
        _ => [0.3, rng.near(0.2), 0.1],
    };
    let wl = field_workspace_len_rigid(nn, nr, 1).unwrap();
    let ws_len = if rng.below(8) == 0 { wl - 1 } else { wl };
    let mut ws = vec![0.0; ws_len];
    let sentinel = Field3dSample {
        phi: SENTINEL,
        velocity: [SENTINEL; 3],
        phi_t: SENTINEL,
        pressure: SENTINEL,
    };
    let arr = |s: &Field3dSample| [s.phi, s.velocity[0], s.velocity[1], s.velocity[2], s.phi_t, s.pressure];
    let mut out = [sentinel];
    // SAFETY: buffers of the stated lengths.
    let s = unsafe {
        b::undex_bem3d_field_rigid(
            p,
            &sc,
            rig,
            t.as_ptr(),
            nt,
            v.as_ptr(),
            phi.as_ptr(),
            nn,
            1,
            y.as_ptr(),
            out.as_mut_ptr(),
            ws.as_mut_ptr(),
            ws_len,
        )
    };
    check("bem3d field rigid", case, s, &arr(&out[0]));
    let r = RigidSurface::new(p, rv, rt, cache).unwrap();
    // the C ABI refuses coordinates beyond ±1e50 (MAX_COORD) before the core sees them
    if !y.iter().all(|c| c.abs() <= undex::ffi::bem3d::MAX_COORD) {
        assert_ne!(s, Status::Ok, "case {case}");
        return;
    }
    let mut cout = [sentinel];
    let mut cws = vec![0.0; ws_len];
    let cs = field_at_si_rigid(p, Some(&r), &sc, t, v, phi, &[y], &mut cout, &mut cws);
    assert_eq!(
        s,
        cs.as_ref().map_or_else(|e| e.status(), |_| Status::Ok),
        "field status, case {case}, y {y:?}, ws {ws_len} of {wl}, core {cs:?}"
    );
    assert!(same_bits(&arr(&out[0]), &arr(&cout[0])), "field differs, case {case}");
    let ll = undex::bem3d::field::flow_workspace_len_rigid(nn, nr).unwrap();
    let (mut vel, mut pr) = (vec![SENTINEL; 3 * nr], vec![SENTINEL; nr]);
    let mut lws = vec![0.0; ll];
    // SAFETY: buffers of the stated lengths.
    let s = unsafe {
        b::undex_bem3d_rigid_load(
            p,
            &sc,
            rig,
            t.as_ptr(),
            nt,
            v.as_ptr(),
            phi.as_ptr(),
            nn,
            vel.as_mut_ptr(),
            pr.as_mut_ptr(),
            nr,
            lws.as_mut_ptr(),
            ll,
        )
    };
    check("bem3d rigid load", case, s, &[vel.clone(), pr.clone()].concat());
    let (mut cv, mut cp) = (vec![SENTINEL; 3 * nr], vec![SENTINEL; nr]);
    let cs = rigid_load_si(p, &r, &sc, t, v, phi, &mut cv, &mut cp, &mut vec![0.0; ll]);
    assert_eq!(
        s,
        cs.as_ref().map_or_else(|e| e.status(), |_| Status::Ok),
        "load status, case {case}"
    );
    assert!(same_bits(&vel, &cv) && same_bits(&pr, &cp), "load differs, case {case}");
}

/// A wall refinement pass with garbage controls and capacities: OK equals the core bit for bit,
/// a failure writes nothing but the scratch.
fn fuzz3_refine(
    rng: &mut Rng,
    case: usize,
    p: &undex::bem3d::Bubble3dParams,
    st: undex::bem3d::Bubble3dState,
    v: &[f64],
    phi: &[f64],
    t: &[u32],
) {
    use undex::bem3d::bubble::refine_at_wall;
    use undex::bem3d::WallRefine;
    use undex::ffi::bem3d as b;
    let mut p = *p;
    p.has_wall = 1;
    p.wall_point = [0.0, 0.0, -0.25];
    let r = WallRefine {
        h_min: if rng.below(6) == 0 { rng.any() } else { 0.05 },
        alpha: if rng.below(6) == 0 { rng.any() } else { 0.5 },
    };
    let (nn, nt) = (st.n_nodes, t.len() / 3);
    let ncap = if rng.below(4) == 0 { nn + 1 } else { 4 * nn };
    let tcap = 4 * nt;
    let sl = if rng.below(8) == 0 { 3 * nt - 1 } else { 3 * nt };
    let mut x = vec![0.0; 3 * ncap];
    x[..3 * nn].copy_from_slice(v);
    let mut f = vec![0.0; ncap];
    f[..nn].copy_from_slice(phi);
    let mut tt = vec![0u32; 3 * tcap];
    tt[..3 * nt].copy_from_slice(t);
    let (mut keys, mut mids) = (vec![0u64; sl], vec![0u32; sl]);
    let (x0, f0, t0) = (x.clone(), f.clone(), tt.clone());
    let (mut s1, mut nt_out) = (st, usize::MAX);
    // SAFETY: buffers of the stated capacities.
    let s = unsafe {
        b::undex_bem3d_bubble_refine_at_wall(
            &p,
            &r,
            &mut s1,
            x.as_mut_ptr(),
            f.as_mut_ptr(),
            ncap,
            tt.as_mut_ptr(),
            nt,
            tcap,
            keys.as_mut_ptr(),
            mids.as_mut_ptr(),
            sl,
            &mut nt_out,
        )
    };
    check_in_place("bem3d refine at wall", case, s, &x);
    let (mut cx, mut cf, mut ct, mut cs1) = (x0.clone(), f0.clone(), t0.clone(), st);
    let (mut ck, mut cm) = (vec![0u64; sl], vec![0u32; sl]);
    let cr = refine_at_wall(&p, &r, &mut cs1, &mut cx, &mut cf, &mut ct, nt, &mut ck, &mut cm);
    assert_eq!(
        s,
        cr.as_ref().map_or_else(|e| e.status(), |_| Status::Ok),
        "refine status, case {case}"
    );
    if s == Status::Ok {
        assert!(
            same_bits(&x, &cx) && same_bits(&f, &cf) && tt == ct && s1 == cs1,
            "refine differs, case {case}"
        );
        assert_eq!(nt_out, cr.unwrap().1, "case {case}");
    } else {
        assert!(
            same_bits(&x, &x0) && same_bits(&f, &f0) && tt == t0 && s1 == st && nt_out == usize::MAX,
            "refine wrote, case {case}"
        );
    }
}

/// [`check`] for a call that updates its outputs in place (a failure leaves them as they were,
/// checked by the caller): no panic, OK only with finite outputs.
fn check_in_place(family: &str, case: usize, st: Status, outs: &[f64]) {
    assert_ne!(st, Status::Panic, "PANIC status: {family}, case {case}");
    if st == Status::Ok {
        assert!(
            outs.iter().all(|x| x.is_finite()),
            "OK with non-finite output: {family}, case {case}"
        );
    }
}
