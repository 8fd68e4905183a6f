//! BEM panel integrals on a sphere against analytic layer potentials and identities.
use undex::bem::solver::assemble;
use undex::bem::surface::{build_surface, Surface};
use undex::bem::*;

fn sphere(n: usize, rad: f64, zc: f64) -> (Vec<f64>, Vec<f64>) {
    let mut r = vec![0.0; n];
    let mut z = vec![0.0; n];
    let mut p = vec![0.0; n];
    init_sphere(rad, zc, 0.0, &mut r, &mut z, &mut p).unwrap();
    (r, z)
}

fn matrices(r: &[f64], z: &[f64], wall: Wall) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = r.len();
    let (mut s, mut mr, mut mz, mut sc) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; 2 * n]);
    build_surface(r, z, &mut s, &mut mr, &mut mz, &mut sc).unwrap();
    let surf = Surface {
        r,
        z,
        s: &s,
        mr: &mr,
        mz: &mz,
    };
    let (mut g, mut h, mut zeta) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n]);
    let mut cache = vec![0.0; undex::bem::panel::panel_cache_len(n)];
    assemble(&surf, wall, &mut g, &mut h, &mut zeta, &mut cache);
    (g, h, zeta)
}

#[test]
fn solid_angle_row_sum_is_two_pi() {
    let (r, z) = sphere(41, 0.7, 0.3);
    let (_, _, zeta) = matrices(&r, &z, Wall::None);
    let worst = zeta
        .iter()
        .map(|v| (v / (2.0 * std::f64::consts::PI) - 1.0).abs())
        .fold(0.0, f64::max);
    println!("double-layer row sum / 2pi: max relative deviation {worst:.2e} (n = 41, incl. poles)");
    assert!(worst < 1e-4);
}

#[test]
fn single_layer_of_uniform_source_on_sphere() {
    // ∮ dS/|x − x'| over a sphere of radius R seen from a point on it = 4π R.
    let rad = 0.8;
    let (r, z) = sphere(41, rad, 0.0);
    let (g, _, _) = matrices(&r, &z, Wall::None);
    let n = r.len();
    let mut worst: f64 = 0.0;
    for i in 0..n {
        let s: f64 = g[i * n..(i + 1) * n].iter().sum();
        worst = worst.max((s / (4.0 * std::f64::consts::PI * rad) - 1.0).abs());
    }
    println!("single layer of a uniform source on a sphere vs 4 pi R: max rel. error {worst:.2e}");
    assert!(worst < 2e-3);
}

#[test]
fn dirichlet_recovers_source_and_dipole_fields() {
    // exterior fields φ = 1/ρ (source) and φ = cosθ/ρ² (dipole) on the unit sphere:
    // ∂φ/∂n with n into the bubble = −∂φ/∂ρ: 1 and 2 cosθ.
    for &n in &[21usize, 41, 81] {
        let (r, z) = sphere(n, 1.0, 0.0);
        let mut ws = vec![0.0; solve_workspace_len(n)];
        let mut q = vec![0.0; n];
        let phi_s: Vec<f64> = vec![1.0; n];
        solve_dirichlet(&r, &z, Wall::None, &phi_s, &mut q, &mut ws).unwrap();
        let es = q.iter().map(|v| (v - 1.0).abs()).fold(0.0, f64::max);
        let phi_d: Vec<f64> = z.clone();
        solve_dirichlet(&r, &z, Wall::None, &phi_d, &mut q, &mut ws).unwrap();
        let ed = q
            .iter()
            .zip(z.iter())
            .map(|(v, c)| (v - 2.0 * c).abs())
            .fold(0.0, f64::max);
        // Neumann: back from q to φ
        let mut phi = vec![0.0; n];
        let qd: Vec<f64> = z.iter().map(|c| 2.0 * c).collect();
        solve_neumann(&r, &z, Wall::None, &qd, &mut phi, &mut ws).unwrap();
        let en = phi.iter().zip(z.iter()).map(|(v, c)| (v - c).abs()).fold(0.0, f64::max);
        println!("n = {n}: source q err {es:.2e}, dipole q err {ed:.2e}, Neumann dipole phi err {en:.2e}");
        if n == 81 {
            assert!(es < 2e-3 && ed < 5e-3 && en < 5e-3);
        }
    }
}
