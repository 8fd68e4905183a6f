//! Hydrostatic tank with dummy-particle walls (Adami, Hu & Adams 2012, JCP 231:7057, §6):
//! after settling p = ρ g (H − y) to 2 % of ρ g H, and no particle crosses a wall.

use undex::driver::sph_par::SphSystem;
use undex::eos::{Material, Tait, TaitParams};
use undex::sph::walls::WallPlane;
use undex::sph::{Geometry, SphParams, WallDensity, WallSlip, FLUID};

#[test]
fn hydrostatic_tank_with_dummy_walls() {
    let (h_w, w, g) = (0.1, 0.1, 9.81);
    let n = 20;
    let dx = h_w / n as f64;
    // Weakly compressible water, c0 = 10 √(gH) (Adami §6 uses the same Mach scaling).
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
    let mut sys = SphSystem::<2>::new(p, vec![Material::Tait(water)]);
    let h = 1.3 * dx;
    for i in 0..n {
        for j in 0..n {
            let x = [(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx];
            let rho = water.density_from_pressure(1000.0 * g * (h_w - x[1])).unwrap();
            sys.add_fluid(x, [0.0, 0.0], rho, 0.0, 1000.0 * dx * dx, h, 0);
        }
    }
    let walls = [
        WallPlane {
            axis: 1,
            side: 1.0,
            position: 0.0,
            lo: [-4.0 * dx, 0.0],
            hi: [w + 4.0 * dx, 0.0],
            dx,
            layers: 4,
        },
        WallPlane {
            axis: 0,
            side: 1.0,
            position: 0.0,
            lo: [0.0, 0.0],
            hi: [0.0, 0.15],
            dx,
            layers: 4,
        },
        WallPlane {
            axis: 0,
            side: -1.0,
            position: w,
            lo: [0.0, 0.0],
            hi: [0.0, 0.15],
            dx,
            layers: 4,
        },
    ];
    for pl in &walls {
        sys.add_wall_plane(pl, 1000.0, 0.0, h, 0).unwrap();
    }
    let t_ref = (h_w / g).sqrt();
    let steps = sys.run_until(8.0 * t_ref, f64::INFINITY).unwrap();
    sys.rebuild().unwrap();
    sys.evaluate().unwrap();
    let rgh = 1000.0 * g * h_w;
    let mut worst: f64 = 0.0;
    let mut worst_y = 0.0;
    let mut through = 0;
    let mut vmax: f64 = 0.0;
    for i in 0..sys.len() {
        if sys.kind[i] != FLUID {
            continue;
        }
        let [x, y] = sys.x[i];
        if y <= 0.0 || x <= 0.0 || x >= w {
            through += 1;
        }
        let err = (sys.p[i] - 1000.0 * g * (h_w - y)).abs() / rgh;
        if std::env::var("HYDRO_DEBUG").is_ok() && err > 0.01 {
            println!("  x = {x:.4} y = {y:.4} err = {err:.4} p = {:.1}", sys.p[i]);
        }
        if err > worst {
            worst = err;
            worst_y = y;
        }
        vmax = vmax.max((sys.v[i][0].powi(2) + sys.v[i][1].powi(2)).sqrt());
    }
    println!(
        "hydrostatic tank: {steps} steps to t = {:.3} s ({:.1} t_ref); max |p - rho g (H - y)| / (rho g H) = {:.4} at y = {:.4} m; \
         max |v| = {:.2e} m/s (c0 = {c0:.1}); particles through a wall: {through}",
        sys.t,
        sys.t / t_ref,
        worst,
        worst_y,
        vmax
    );
    assert_eq!(through, 0);
    assert!(worst < 0.02, "hydrostatic error {worst}");
}
