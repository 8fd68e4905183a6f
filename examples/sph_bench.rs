//! SPH throughput benchmark: one full rate evaluation (EoS, continuity, momentum and energy with
//! Monaghan viscosity) and one neighbour rebuild for N ≈ 10⁵ particles on 2-D and 3-D lattices,
//! single-threaded and with all cores. Prints particle–neighbour interactions per second
//! (N × mean neighbours per particle, self included, per second of one rate evaluation, the way
//! PySPH counts them) and bytes per particle, and writes `output/bench/sph.json`.
//!
//! Neighbours are counted as PySPH counts them: the pairs inside the kernel support,
//! |x_ij| < 2 h̄_ij with h̄_ij = (h_i + h_j)/2, plus the particle itself (`neighbours_mean`; found by
//! the benchmark from the positions and the lists after the rebuild, outside the timed work). The
//! neighbour lists also hold the skin entries ((1 + skin) · 2 h̄_ij, skin 0.1), which the rate pass
//! visits and skips: their mean, self included, is `list_entries_mean` (about 25 vs 21 in 2-D and
//! 87 vs 76 in 3-D on these lattices with h = 1.3 dx).
//!
//! Each configuration runs with the seed's viscosity on the raw pair velocity jumps and with the
//! reconstructed viscosity (`SphParams::visc_reconstruct`, one more neighbour pass for the velocity
//! gradients; key `visc_reconstruct` in the JSON records). Timings are medians of 7 calls.
//!
//! Whole steps (`SphSystem::step`: lists rebuilt only where the Verlet criterion asks, EoS, rates
//! at t_n and at the midpoint, integration) are timed over 12 steps of the moving lattice after a
//! rebuild: `step_s`, `step_particles_per_s` (N per second of a step), `step_interactions_per_s`
//! and `rebuilds_per_step` in the JSON.
//!
//! Run: `cargo run --release --example sph_bench`; `SPH_BENCH_DIMS=3`, `SPH_BENCH_THREADS=2`,
//! `SPH_BENCH_VISC=raw|reconstructed` restrict the runs, `SPH_BENCH_EVAL_ONLY=k` only does k rate
//! evaluations (for CPU-time counts), `SPH_BENCH_STEPS_ONLY=k` only k whole steps, `SPH_BENCH_GRADIENT_CORRECTION=full|continuity` turns on the
//! kernel-gradient correction (`SphParams::gradient_correction`), `SPH_BENCH_STAGE=k` times k steps
//! of the near-wall stage 1 as built and in cell order ([`stage_bench`]), `SPH_BENCH_STAGE1=1` the
//! whole stage 1 ([`stage1_run`]). Side by side with PySPH 1.0b2 on the same lattice and thread
//! count: `benches/pysph/run.sh` (prints the table of medians and ratios).

use rayon::prelude::*;
use std::fmt::Write as _;
use std::time::Instant;
use undex::driver::sph_par::SphSystem;
use undex::eos::Eos;
use undex::eos::{Material, MieGruneisen};
use undex::kernel::CubicSpline;
use undex::kernel::SUPPORT;
use undex::sph::exec::Avx2;
use undex::sph::rates::{pair_symmetric, particle_rate_with, Packed, Rate};
use undex::sph::viscosity::VelocityGradient;
use undex::sph::{Geometry, GradientCorrection, SphParams, GHOST};

struct Rec {
    dim: usize,
    n: usize,
    threads: usize,
    visc_reconstruct: bool,
    neighbours_mean: f64,
    list_entries_mean: f64,
    rates_s: f64,
    rebuild_s: f64,
    interactions_per_s: f64,
    step_s: f64,
    step_particles_per_s: f64,
    step_interactions_per_s: f64,
    rebuilds_per_step: f64,
    bytes_per_particle: f64,
}

/// Median of a few timings [s].
fn median(mut t: Vec<f64>) -> f64 {
    t.sort_by(f64::total_cmp);
    let k = t.len() / 2;
    if t.len() % 2 == 1 {
        t[k]
    } else {
        0.5 * (t[k - 1] + t[k])
    }
}

/// Median wall time [s] of `reps` calls of `f`.
fn time_median(reps: usize, mut f: impl FnMut()) -> f64 {
    let mut t = Vec::with_capacity(reps);
    for _ in 0..reps {
        let s = Instant::now();
        f();
        t.push(s.elapsed().as_secs_f64());
    }
    median(t)
}

/// The order in which the lattice sites (linear index, x fastest) are added: row by row, or with
/// `SPH_BENCH_ORDER=blocked` in blocks of `B`^D sites (block-major, x-fastest within a block and
/// among blocks), a cell-like order whose neighbours lie close in memory.
fn lattice_order<const D: usize>(side: usize) -> Vec<usize> {
    let total = side.pow(D as u32);
    if std::env::var("SPH_BENCH_ORDER").as_deref() != Ok("blocked") {
        return (0..total).collect();
    }
    const B: usize = 4;
    let key = |l: usize| {
        let (mut r, mut blk, mut within) = (l, 0usize, 0usize);
        let nb = side.div_ceil(B);
        let (mut sb, mut sw) = (1usize, 1usize);
        for _ in 0..D {
            let c = r % side;
            r /= side;
            blk += (c / B) * sb;
            within += (c % B) * sw;
            sb *= nb;
            sw *= B;
        }
        (blk, within)
    };
    let mut o: Vec<usize> = (0..total).collect();
    o.sort_by_key(|&l| key(l));
    o
}

fn lattice<const D: usize>(side: usize, reconstruct: bool) -> SphSystem<D> {
    let dx = 1e-3;
    let mut p = SphParams::new(Geometry::Cartesian, [-0.01; 3], [side as f64 * dx + 0.01; 3]);
    p.alpha = 1.0;
    p.beta = 10.0;
    p.visc_reconstruct = reconstruct;
    // `SPH_BENCH_GRADIENT_CORRECTION=full` (or `continuity`): with the kernel-gradient correction.
    p.gradient_correction = match std::env::var("SPH_BENCH_GRADIENT_CORRECTION").as_deref() {
        Ok("full") => GradientCorrection::Full,
        Ok("continuity") => GradientCorrection::Continuity,
        _ => GradientCorrection::Off,
    };
    let mut sys = SphSystem::<D>::new(p, vec![Material::MieGruneisen(MieGruneisen::water())]);
    let total = side.pow(D as u32);
    let mut s = 12345u64;
    let order = lattice_order::<D>(side);
    for &l in &order[..total] {
        let mut x = [0.0; D];
        let mut v = [0.0; D];
        let mut r = l;
        for k in 0..D {
            x[k] = ((r % side) as f64 + 0.5) * dx;
            r /= side;
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            v[k] = ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 10.0; // random: half the pairs approach
        }
        let m = sys.lattice_mass(&x, 1000.0, dx);
        sys.add_fluid(x, v, 1001.0, 200.0, m, 1.3 * dx, 0);
    }
    sys
}

/// Number of list entries (i, j) with |x_i − x_j| < SUPPORT · (h_i + h_j)/2 (axis ghosts as their
/// mirror images), self excluded: the pairs inside the kernel support.
fn in_support<const D: usize>(sys: &SphSystem<D>) -> usize {
    let mut count = 0;
    for i in 0..sys.len() {
        for &e in sys.neighbours_of(i) {
            let j = (e & !GHOST) as usize;
            let mut xj = sys.x[j];
            if e & GHOST != 0 {
                xj[0] = -xj[0];
            }
            let r2: f64 = (0..D).map(|k| (sys.x[i][k] - xj[k]).powi(2)).sum();
            let rmax = SUPPORT * 0.5 * (sys.h[i] + sys.h[j]);
            if r2 < rmax * rmax {
                count += 1;
            }
        }
    }
    count
}

/// The packed pair data of a Cartesian fluid system (what the EoS pass of an evaluation builds).
fn packed_of<const D: usize>(sys: &SphSystem<D>) -> Vec<Packed<D>> {
    (0..sys.len())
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
        .collect()
}

/// Particles per block of [`symmetric_blocked`]; it must exceed the largest index distance of a
/// listed pair.
const SYM_BLOCK: usize = 8192;

/// The pair sums with every pair once (`rates::pair_symmetric`, both particles updated), in a
/// fixed order for any thread count: the particles fall into blocks of [`SYM_BLOCK`] consecutive
/// indices; in a first phase the tasks of the even blocks (one per block, in parallel) take the
/// pairs (i, j > i) of their particles i, which lie in that block or the next one; then the odd
/// blocks. No two tasks of a phase write the same particle, and each particle receives its pair
/// terms in list order, first phase first, whatever the number of threads. Returns false (sums
/// incomplete) where a pair spans more than one block boundary.
fn symmetric_blocked<const D: usize>(
    sys: &SphSystem<D>,
    packed: &[Packed<D>],
    grad: &[VelocityGradient<D>],
    rate: &mut [Rate<D>],
) -> bool {
    let n = packed.len();
    let k = CubicSpline;
    let params = &sys.params;
    rate.fill(Rate::default());
    let mut ok = true;
    for phase in 0..2 {
        let off = phase * SYM_BLOCK;
        if off >= n {
            break;
        }
        ok &= rate[off..]
            .par_chunks_mut(2 * SYM_BLOCK)
            .enumerate()
            .map(|(c, out)| {
                let base = off + c * 2 * SYM_BLOCK;
                let mut fits = true;
                for li in 0..SYM_BLOCK.min(out.len()) {
                    let i = base + li;
                    for &e in sys.neighbours_of(i) {
                        let j = e as usize;
                        if j <= i {
                            continue;
                        }
                        if j - base >= out.len() {
                            fits = false;
                            continue;
                        }
                        let (a, b) = out.split_at_mut(j - base);
                        pair_symmetric(
                            &k, params, &packed[i], &packed[j], &grad[i], &grad[j], &mut a[li], &mut b[0],
                        );
                    }
                }
                fits
            })
            .reduce(|| true, |a, b| a && b);
    }
    ok
}

/// `SPH_BENCH_SYMMETRIC=1` (issue 15 item 4): the pair sums over the built lists (no EoS, no
/// gradient pass, no per-particle terms after the sums), timed on the benchmark's thread count:
/// the production one-sided pass (`rates::particle_rate_with`, lane groups, AVX2 where the CPU
/// has it; every pair twice) against [`symmetric_blocked`] (every pair once, one pair at a time),
/// and whether the blocked sums are bit-identical on one thread and on the benchmark's threads.
/// Cartesian fluid lattices only (no ghosts, walls, contacts). The summation order differs from the
/// one-sided pass, so the two agree to round-off, not bit for bit.
fn symmetric_experiment<const D: usize>(sys: &SphSystem<D>, threads: usize) {
    let packed = packed_of(sys);
    let n = packed.len();
    let zero = vec![[[0.0; D]; D]; n];
    let grad = if sys.params.visc_reconstruct {
        sys.velocity_gradients()
    } else {
        &zero[..]
    };
    let (k, params) = (CubicSpline, &sys.params);
    #[cfg(target_arch = "x86_64")]
    // SAFETY: detected just now.
    let avx2 = std::is_x86_feature_detected!("avx2").then(|| unsafe { Avx2::assume() });
    #[cfg(not(target_arch = "x86_64"))]
    let avx2 = None;
    let mut one = vec![Rate::<D>::default(); n];
    let one_sided = time_median(7, || {
        one.par_iter_mut()
            .enumerate()
            .for_each(|(i, r)| *r = particle_rate_with(avx2, &k, params, &packed, grad, &[], sys, i));
    });
    let mut sym = vec![Rate::<D>::default(); n];
    let mut fits = true;
    let symmetric = time_median(7, || fits = symmetric_blocked(sys, &packed, grad, &mut sym));
    let serial = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let mut sym1 = vec![Rate::<D>::default(); n];
    serial.install(|| symmetric_blocked(sys, &packed, grad, &mut sym1));
    let same = sym1 == sym;
    let mut dev = 0.0f64;
    let mut scale = 0.0f64;
    for i in 0..n {
        for a in 0..D {
            dev = dev.max((one[i].dv[a] - sym[i].dv[a]).abs());
            scale = scale.max(one[i].dv[a].abs());
        }
    }
    println!(
        "D = {D}, N = {n}, threads = {threads}, reconstruct {}: pair sums one-sided (production pass) {:.1} ms, \
         symmetric (blocked) {:.1} ms, ratio {:.2}; blocks fit {fits}; symmetric 1 thread == {threads} threads: {same}; \
         max |dv| difference one-sided vs symmetric {:.1e} of max |dv|",
        params.visc_reconstruct,
        one_sided * 1e3,
        symmetric * 1e3,
        symmetric / one_sided,
        dev / scale
    );
}

fn bench<const D: usize>(side: usize, threads: usize, reconstruct: bool, out: &mut Vec<Rec>) {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    let mut sys = lattice::<D>(side, reconstruct);
    sys.validate().unwrap();
    pool.install(|| {
        sys.rebuild().unwrap();
        sys.evaluate().unwrap();
        // `SPH_BENCH_EVAL_ONLY=k`: only k rate evaluations (for counting cycles with `perf stat`).
        if let Some(k) = std::env::var("SPH_BENCH_EVAL_ONLY").ok().and_then(|s| s.parse::<usize>().ok()) {
            for _ in 0..k {
                sys.evaluate().unwrap();
            }
            return;
        }
        // `SPH_BENCH_STEPS_ONLY=k`: only k whole steps (for profiles and CPU-time counts of a step).
        if let Some(k) = std::env::var("SPH_BENCH_STEPS_ONLY").ok().and_then(|s| s.parse::<usize>().ok()) {
            let c0 = cpu_seconds();
            for _ in 0..k {
                sys.step(f64::INFINITY).unwrap();
            }
            println!("steps_only cpu_ms_per_step {:.1}", (cpu_seconds() - c0) / k.max(1) as f64 * 1e3);
            return;
        }
        if std::env::var("SPH_BENCH_SYMMETRIC").is_ok() {
            symmetric_experiment(&sys, threads);
            return;
        }
        let reps = 7;
        let rebuild_s = time_median(reps, || {
            sys.rebuild().unwrap();
        });
        let rates_s = time_median(reps, || sys.evaluate().unwrap());
        let n = sys.len();
        let entries = sys.neighbour_counts().iter().map(|&c| c as f64).sum::<f64>() / n as f64 + 1.0;
        let mean = in_support(&sys) as f64 / n as f64 + 1.0;
        let ips = n as f64 * mean / rates_s;
        // Whole steps (rebuild where the Verlet criterion asks for it, EoS, rates twice, integration):
        // the mean over `steps` steps of the moving lattice.
        let steps = 12;
        let builds0 = sys.rebuild_count();
        let t = Instant::now();
        for _ in 0..steps {
            sys.step(f64::INFINITY).unwrap();
        }
        let step_s = t.elapsed().as_secs_f64() / steps as f64;
        let rebuilds_per_step = (sys.rebuild_count() - builds0) as f64 / steps as f64;
        println!(
            "D = {D}, N = {n:6}, threads = {threads}, reconstruct {reconstruct:5}: neighbours/particle (self incl.) {mean:6.1} \
             (list entries {entries:6.1}), rebuild {:7.2} ms, rates {:7.2} ms, {:.3e} interactions/s, step {:7.2} ms \
             ({:.3e} particles/s, {rebuilds_per_step:.2} rebuilds/step), {:.0} bytes/particle",
            rebuild_s * 1e3,
            rates_s * 1e3,
            ips,
            step_s * 1e3,
            n as f64 / step_s,
            sys.bytes_per_particle()
        );
        out.push(Rec {
            dim: D,
            n,
            threads,
            visc_reconstruct: reconstruct,
            neighbours_mean: mean,
            list_entries_mean: entries,
            rates_s,
            rebuild_s,
            interactions_per_s: ips,
            step_s,
            step_particles_per_s: n as f64 / step_s,
            step_interactions_per_s: n as f64 * mean / step_s,
            rebuilds_per_step,
            bytes_per_particle: sys.bytes_per_particle(),
        });
    });
}

/// Thread counts from `SPH_BENCH_THREADS` (comma-separated), default 1 and all cores.
fn thread_counts() -> Vec<usize> {
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    match std::env::var("SPH_BENCH_THREADS") {
        Ok(s) => s.split(',').filter_map(|t| t.trim().parse().ok()).collect(),
        Err(_) => {
            let mut v = vec![1, cores];
            v.dedup();
            v
        }
    }
}

/// CPU time (user + system, all threads) of this process so far [s], from `/proc/self/stat`
/// (clock ticks of 10 ms); NaN where it cannot be read.
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // Fields after the command name (which is in parentheses and may hold spaces), from the
    // state: utime and stime are the 12th and 13th.
    let rest = stat.rsplit_once(')').map_or("", |(_, r)| r);
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = |k: usize| f.get(k).and_then(|x| x.parse::<f64>().ok()).unwrap_or(f64::NAN);
    (tick(11) + tick(12)) / 100.0
}

/// `SPH_BENCH_STAGE=k` (issue 15 items 1 and 3): the near-wall stage-1 particle set at the default
/// resolution (`driver::sph_stage::build_detonation`), as the stage builds it (dummies after the
/// fluid) and in cell order (`SphSystem::sort_by_cells`, what the stage runs), alternating over
/// three rounds: the CPU time of k steps from the initial state (all threads), the rebuilds per step,
/// and the wall time of one rebuild and one evaluation (medians of 3), so that the amortised rebuild
/// per step can be set against a rate evaluation.
fn stage_bench(steps: usize, threads: usize) {
    use undex::driver::cases::{CaseConfig, Resolution};
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    let case = CaseConfig::near_wall(Resolution::default_run());
    for round in 0..3 {
        for sorted in [false, true] {
            let (mut sys, ..) = undex::driver::sph_stage::build_detonation(&case).unwrap();
            if sorted {
                sys.sort_by_cells().unwrap();
                sys.reorder = true;
            }
            pool.install(|| {
                sys.rebuild().unwrap();
                sys.evaluate().unwrap();
                let rebuild_s = time_median(3, || {
                    sys.rebuild().unwrap();
                });
                let rates_s = time_median(3, || sys.evaluate().unwrap());
                let plan = sys.symmetric_plan();
                let (b0, c0, t0) = (sys.rebuild_count(), cpu_seconds(), Instant::now());
                for _ in 0..steps {
                    sys.step(f64::INFINITY).unwrap();
                }
                let cpu = (cpu_seconds() - c0) / steps as f64;
                let wall = t0.elapsed().as_secs_f64() / steps as f64;
                let per_step = (sys.rebuild_count() - b0) as f64 / steps as f64;
                println!(
                    "stage 1 round {round} {}: N = {}, threads {threads}: {steps} steps, CPU {:.1} ms/step, wall {:.1} ms/step, \
                     {per_step:.3} rebuilds/step; rebuild {:.1} ms, evaluation {:.1} ms: amortised rebuild {:.1} % of an \
                     evaluation; symmetric pass block {:?}, far entries {:.2} %, {} reorders",
                    if sorted { "cell order" } else { "as built  " },
                    sys.len(),
                    cpu * 1e3,
                    wall * 1e3,
                    rebuild_s * 1e3,
                    rates_s * 1e3,
                    100.0 * per_step * rebuild_s / rates_s,
                    plan.block,
                    100.0 * plan.far_entries as f64 / plan.entries.max(1) as f64,
                    sys.reorders()
                );
            });
        }
    }
}

/// `SPH_BENCH_STAGE1=1` (issue 15 item 6): the whole near-wall stage 1 at the default resolution
/// (`driver::sph_stage::run_detonation`, no output files), on `SPH_BENCH_THREADS` (the last
/// count, default all cores): its steps, list builds, wall and CPU time (all threads).
fn stage1_run(threads: usize) {
    use undex::driver::cases::{CaseConfig, Resolution};
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    let case = CaseConfig::near_wall(Resolution::default_run());
    let (c0, t0) = (cpu_seconds(), Instant::now());
    let r = pool
        .install(|| undex::driver::sph_stage::run_detonation(&case, None))
        .unwrap();
    println!(
        "stage 1 (near wall, default resolution), threads {threads}: N = {}, {} steps, {} list builds, wall {:.1} s, \
         CPU {:.1} s",
        r.sys.len(),
        r.steps,
        r.sys.rebuild_count(),
        t0.elapsed().as_secs_f64(),
        cpu_seconds() - c0
    );
}

fn main() {
    if std::env::var("SPH_BENCH_STAGE1").is_ok() {
        stage1_run(thread_counts().last().copied().unwrap_or(1));
        return;
    }
    if let Some(k) = std::env::var("SPH_BENCH_STAGE")
        .ok()
        .and_then(|s| s.parse::<usize>().ok())
    {
        stage_bench(k, thread_counts().last().copied().unwrap_or(1));
        return;
    }
    // `SPH_BENCH_DIMS=3` (or `2`) restricts the lattices, `SPH_BENCH_THREADS=2` the thread counts.
    let dims = std::env::var("SPH_BENCH_DIMS").unwrap_or_else(|_| "2,3".into());
    let mut recs = Vec::new();
    for th in thread_counts() {
        // `SPH_BENCH_VISC=raw` (or `reconstructed`) restricts the viscosity forms.
        let visc = std::env::var("SPH_BENCH_VISC").unwrap_or_default();
        for rec in [false, true] {
            if (visc == "raw" && rec) || (visc == "reconstructed" && !rec) {
                continue;
            }
            if dims.contains('2') {
                bench::<2>(316, th, rec, &mut recs);
            }
            if dims.contains('3') {
                bench::<3>(46, th, rec, &mut recs);
            }
        }
    }
    let mut js = String::from("[\n");
    for (k, r) in recs.iter().enumerate() {
        let _ = writeln!(
            js,
            "  {{\"dim\": {}, \"n\": {}, \"threads\": {}, \"visc_reconstruct\": {}, \"neighbours_mean\": {:.3}, \"list_entries_mean\": {:.3}, \"rates_s\": {:.6e}, \"rebuild_s\": {:.6e}, \
             \"interactions_per_s\": {:.6e}, \"step_s\": {:.6e}, \"step_particles_per_s\": {:.6e}, \
             \"step_interactions_per_s\": {:.6e}, \"rebuilds_per_step\": {:.4}, \"bytes_per_particle\": {:.1}}}{}",
            r.dim,
            r.n,
            r.threads,
            r.visc_reconstruct,
            r.neighbours_mean,
            r.list_entries_mean,
            r.rates_s,
            r.rebuild_s,
            r.interactions_per_s,
            r.step_s,
            r.step_particles_per_s,
            r.step_interactions_per_s,
            r.rebuilds_per_step,
            r.bytes_per_particle,
            if k + 1 < recs.len() { "," } else { "" }
        );
    }
    js.push_str("]\n");
    std::fs::create_dir_all("output/bench").unwrap();
    std::fs::write("output/bench/sph.json", js).unwrap();
    println!("wrote output/bench/sph.json");
}
