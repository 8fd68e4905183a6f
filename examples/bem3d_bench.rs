//! 3-D BEM throughput on a unit sphere of flat triangles (octahedral, 2048 and 8192 triangles, the
//! sizes of the bempp-cl comparison in docs/bem3d.md): single-layer and double-layer assembly
//! (collocation rows split over rayon's threads; the matrices are checked bit-identical against a
//! one-thread assembly), the dense LU solve of the exterior Dirichlet → Neumann problem of a point
//! source inside, and its `dudn_rel_error` (relative rms at the nodes). Times are medians.
//!
//! Run: `cargo run --release --example bem3d_bench [-- --k 16,32 --repeats 3 --solve-repeats 3 --out FILE]`;
//! writes
//! `output/bench/bem3d.json`. `RAYON_NUM_THREADS` sets the thread count.
//! `-- --write-mesh DIR --k 16,32` writes the meshes (`sphere_<T>.txt`: node count, triangle count,
//! nodes, triangles) for benches/bempp/run.sh and exits.

use rayon::prelude::*;
use std::time::Instant;
use undex::bem3d::*;

/// The point source of the exterior problem (inside the unit sphere).
const X0: [f64; 3] = [0.2, -0.1, 0.3];
/// Collocation rows per rayon task.
const ROWS_PER_TASK: usize = 8;

struct Sphere {
    v: Vec<f64>,
    t: Vec<u32>,
}

fn sphere(k: usize) -> Sphere {
    let (nn, nt) = sphere_counts(SphereBase::Octahedron, k).unwrap();
    let (mut v, mut t) = (vec![0.0; 3 * nn], vec![0u32; 3 * nt]);
    sphere_mesh(SphereBase::Octahedron, k, 1.0, [0.0; 3], &mut v, &mut t).unwrap();
    Sphere { v, t }
}

#[derive(Clone, Copy, PartialEq)]
enum Layer {
    Single,
    Double,
}

/// One layer's full N × N matrix, rows split over the current rayon pool.
fn assemble(mesh: &Mesh<'_>, layer: Layer, out: &mut [f64]) {
    let n = mesh.n_nodes();
    out.par_chunks_mut(ROWS_PER_TASK * n).enumerate().for_each(|(c, rows)| {
        let row0 = c * ROWS_PER_TASK;
        let r = match layer {
            Layer::Single => assemble_rows(mesh, &Bem3dRules::DEFAULT, row0, Some(rows), None),
            Layer::Double => assemble_rows(mesh, &Bem3dRules::DEFAULT, row0, None, Some(rows)),
        };
        r.expect("assembly");
    });
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v[v.len() / 2]
}

fn timed<F: FnMut()>(repeats: usize, mut f: F) -> f64 {
    median(
        (0..repeats)
            .map(|_| {
                let t0 = Instant::now();
                f();
                t0.elapsed().as_secs_f64()
            })
            .collect(),
    )
}

/// Relative rms error of ∂u/∂n against the point source's exact normal derivative.
fn dudn_error(s: &Sphere, q: &[f64]) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for (i, qi) in q.iter().enumerate() {
        let x = &s.v[3 * i..3 * i + 3];
        let d = [x[0] - X0[0], x[1] - X0[1], x[2] - X0[2]];
        let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let exact = -(d[0] * x[0] + d[1] * x[1] + d[2] * x[2]) / (r * r * r);
        num += (qi - exact) * (qi - exact);
        den += exact * exact;
    }
    (num / den).sqrt()
}

fn case(k: usize, repeats: usize, solve_repeats: usize) -> String {
    let s = sphere(k);
    let mesh = Mesh::new(&s.v, &s.t).unwrap();
    let (n, nt) = (mesh.n_nodes(), mesh.n_triangles());
    let threads = rayon::current_num_threads();
    let mut slp = vec![0.0; n * n];
    let mut dlp = vec![0.0; n * n];
    let t_slp = timed(repeats, || assemble(&mesh, Layer::Single, &mut slp));
    let t_dlp = timed(repeats, || assemble(&mesh, Layer::Double, &mut dlp));
    // the same matrices from one thread, bit for bit
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let mut check = vec![0.0; n * n];
    let mut identical = true;
    for (layer, m) in [(Layer::Single, &slp), (Layer::Double, &dlp)] {
        one.install(|| assemble(&mesh, layer, &mut check));
        identical &= check.iter().zip(m.iter()).all(|(a, b)| a.to_bits() == b.to_bits());
    }
    drop(check);
    let u: Vec<f64> = (0..n)
        .map(|i| {
            let x = &s.v[3 * i..3 * i + 3];
            1.0 / ((x[0] - X0[0]).powi(2) + (x[1] - X0[1]).powi(2) + (x[2] - X0[2]).powi(2)).sqrt()
        })
        .collect();
    let mut q = vec![0.0; n];
    let mut ws = vec![0.0; solve_workspace_len(n)];
    let t_solve = timed(solve_repeats, || {
        neumann_from_dirichlet(&slp, &dlp, n, &u, &mut q, &mut ws).expect("solve")
    });
    let err = dudn_error(&s, &q);
    println!(
        "{nt:5} triangles ({n} nodes), {threads} threads: SLP {t_slp:.3} s, DLP {t_dlp:.3} s, solve {t_solve:.3} s, \
         dudn_rel_error {err:.3e}, bit-identical to 1 thread: {identical}"
    );
    assert!(identical, "assembly differs between thread counts");
    format!(
        "  {{\"triangles\": {nt}, \"nodes\": {n}, \"threads\": {threads}, \"repeats\": {repeats}, \"solve_repeats\": {solve_repeats}, \
         \"assemble_slp_s\": {t_slp:.6}, \"assemble_dlp_s\": {t_dlp:.6}, \"solve_s\": {t_solve:.6}, \
         \"dudn_rel_error\": {err:.6e}, \"bit_identical_1_thread\": {identical}}}"
    )
}

fn write_mesh(dir: &str, k: usize) -> std::io::Result<()> {
    let s = sphere(k);
    let (nn, nt) = (s.v.len() / 3, s.t.len() / 3);
    let mut txt = format!("{nn} {nt}\n");
    for p in s.v.chunks(3) {
        txt += &format!("{:.17e} {:.17e} {:.17e}\n", p[0], p[1], p[2]);
    }
    for t in s.t.chunks(3) {
        txt += &format!("{} {} {}\n", t[0], t[1], t[2]);
    }
    std::fs::create_dir_all(dir)?;
    std::fs::write(format!("{dir}/sphere_{nt}.txt"), txt)
}

fn main() -> std::io::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let arg = |name: &str| args.iter().position(|a| a == name).map(|i| args[i + 1].clone());
    let ks: Vec<usize> = arg("--k")
        .unwrap_or_else(|| "16,32".into())
        .split(',')
        .map(|s| s.parse().expect("--k: comma-separated divisions"))
        .collect();
    if let Some(dir) = arg("--write-mesh") {
        for &k in &ks {
            write_mesh(&dir, k)?;
        }
        return Ok(());
    }
    let repeats: usize = arg("--repeats").map_or(3, |s| s.parse().expect("--repeats"));
    let solve_repeats: usize = arg("--solve-repeats").map_or(repeats, |s| s.parse().expect("--solve-repeats"));
    let out = arg("--out").unwrap_or_else(|| "output/bench/bem3d.json".into());
    let records: Vec<String> = ks.iter().map(|&k| case(k, repeats, solve_repeats)).collect();
    if let Some(dir) = std::path::Path::new(&out).parent() {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(&out, format!("[\n{}\n]\n", records.join(",\n")))?;
    println!("wrote {out}");
    Ok(())
}
