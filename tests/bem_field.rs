//! Interior evaluation (Green's representation formula) of φ, ∇φ and φ_t on a spherical bubble
//! against the closed forms φ = −R²Ṙ/ρ, φ_t = −(2RṘ² + R²R̈)/ρ (physics.md §7).
use undex::bem::*;

#[test]
fn potential_gradient_and_phi_t_around_a_sphere() {
    let n = 41;
    let (rad, rdot) = (0.8, -1.3);
    let eps = 3.0;
    let mut p = BemParams::benchmark(eps, 1.4, rad); // V_ref = current volume: p_gas = ε
    p.delta = 0.0;
    let mut r = vec![0.0; n];
    let mut z = vec![0.0; n];
    let mut phi = vec![0.0; n];
    init_sphere(rad, 0.0, -rad * rdot, &mut r, &mut z, &mut phi).unwrap();
    let mut st = BubbleState::new(n);
    let mut ws = vec![0.0; workspace_len(n)];
    refresh(&p, &mut st, &r, &z, &phi, &mut ws).unwrap();
    // node velocities: u = Ṙ along the outward radius
    let (mut ur, mut uz, mut dpdt) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    node_velocities(&st, &ws, &mut ur, &mut uz, &mut dpdt).unwrap();
    let uerr = (0..n)
        .map(|i| (ur[i] - rdot * r[i] / rad).hypot(uz[i] - rdot * z[i] / rad))
        .fold(0.0, f64::max);
    println!("node velocities vs R' n_out: max error {uerr:.2e}");
    assert!(uerr < 1e-5);
    let (mut q, mut phit, mut qt) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    phi_t_boundary(&p, &st, &r, &z, &phi, &mut ws, &mut q, &mut phit, &mut qt).unwrap();
    // Rayleigh–Plesset: R R̈ = p_g − 1 − 1.5 Ṙ²
    let rddot = (eps - 1.0 - 1.5 * rdot * rdot) / rad;
    let phit_surface = -(2.0 * rad * rdot * rdot + rad * rad * rddot) / rad;
    let qerr = q.iter().map(|v| (v + rdot).abs()).fold(0.0, f64::max);
    let pterr = phit.iter().map(|v| (v - phit_surface).abs()).fold(0.0, f64::max);
    println!(
        "surface: dphi/dn err {qerr:.2e} (exact {:.3}), phi_t Dirichlet data err {pterr:.2e} (exact {phit_surface:.4})",
        -rdot
    );
    let mut fws = vec![0.0; field_workspace_len(n)];
    let fe = FieldEvaluator::new(&r, &z, Wall::None, &mut fws).unwrap();
    let mut worst = [0.0f64; 3];
    for &(rho, th) in &[
        (1.05 * rad, 0.3),
        (1.5 * rad, 1.2),
        (3.0 * rad, 2.0),
        (10.0 * rad, 0.0),
        (1.2 * rad, 3.1),
    ] {
        let (r0, z0) = (rho * f64::sin(th), rho * f64::cos(th));
        let (v, dr, dz) = fe.potential_gradient(&phi, &q, r0, z0).unwrap();
        let exact = -rad * rad * rdot / rho;
        let g = rad * rad * rdot / (rho * rho);
        let (gr, gz) = (g * f64::sin(th), g * f64::cos(th));
        let vt = fe.potential(&phit, &qt, r0, z0).unwrap();
        let all = fe.evaluate(&phi, &q, &phit, &qt, r0, z0).unwrap();
        assert!((all.phi - v).abs() < 1e-12 && (all.phi_t - vt).abs() < 1e-12);
        assert!((all.u_r - dr).abs() < 1e-9 && (all.u_z - dz).abs() < 1e-9);
        let exact_t = -(2.0 * rad * rdot * rdot + rad * rad * rddot) / rho;
        let e = [
            (v - exact).abs() / exact.abs(),
            ((dr - gr).hypot(dz - gz)) / g.abs(),
            (vt - exact_t).abs() / exact_t.abs(),
        ];
        println!(
            "rho/R = {:.2}, theta = {th}: phi {v:.6} vs {exact:.6}, |grad| err {:.2e}, phi_t {vt:.6} vs {exact_t:.6}",
            rho / rad,
            e[1]
        );
        for k in 0..3 {
            worst[k] = worst[k].max(e[k]);
        }
    }
    println!(
        "max relative errors: phi {:.2e}, grad phi {:.2e}, phi_t {:.2e}",
        worst[0], worst[1], worst[2]
    );
    assert!(qerr < 1e-5 && pterr < 1e-5);
    assert!(worst[0] < 1e-5 && worst[1] < 1e-4 && worst[2] < 1e-5);
    // a point inside the bubble is refused
    assert!(fe.potential(&phi, &q, 0.1, 0.1).is_err());
    // the pressure helper: p = 1 − φ_t − ½|∇φ|² far away → 1
    let far = pressure_nd(&p, fe.potential(&phit, &qt, 0.0, 1e3).unwrap(), 0.0, 0.0);
    assert!((far - 1.0).abs() < 1e-2);
}

#[test]
fn wall_image_makes_the_wall_impermeable() {
    // a sphere (φ = −R Ṙ) 0.5 R above the wall: after the Dirichlet solve with the image, the
    // normal velocity ∂φ/∂z evaluated on the wall plane vanishes, while ∂φ/∂r does not
    let n = 41;
    let (rad, rdot) = (1.0, 1.0);
    let mut r = vec![0.0; n];
    let mut z = vec![0.0; n];
    let mut phi = vec![0.0; n];
    init_sphere(rad, 1.5, -rad * rdot, &mut r, &mut z, &mut phi).unwrap();
    let mut q = vec![0.0; n];
    let mut ws = vec![0.0; solve_workspace_len(n)];
    solve_dirichlet(&r, &z, Wall::Plane(0.0), &phi, &mut q, &mut ws).unwrap();
    let mut fws = vec![0.0; field_workspace_len(n)];
    let fe = FieldEvaluator::new(&r, &z, Wall::Plane(0.0), &mut fws).unwrap();
    let mut worst: f64 = 0.0;
    let mut tang: f64 = 0.0;
    for &r0 in &[0.0, 0.3, 1.0, 2.0] {
        let (_, dr, dz) = fe.potential_gradient(&phi, &q, r0, 1e-9).unwrap();
        worst = worst.max(dz.abs());
        tang = tang.max(dr.abs());
    }
    println!("on the wall: max |dphi/dz| = {worst:.2e} (0 by the image), max |dphi/dr| = {tang:.3}");
    assert!(worst < 1e-6 && tang > 0.05);
    // beyond the wall is refused
    assert!(fe.potential(&phi, &q, 0.5, -0.1).is_err());
}
