use undex::driver::sph_par::SphSystem;
use undex::eos::{Jwl, Material, MieGruneisen};
use undex::sph::{Geometry, SphParams};
fn main() {
    let dx = 1e-3;
    let rc = 4e-3;
    let rout = 4.5 * rc;
    let rg = 3.0 * rc;
    let l = rout + 10.0 * dx;
    let mut p = SphParams::new(Geometry::Cartesian, [-l; 3], [l; 3]);
    p.alpha = 1.0;
    p.beta = 10.0;
    p.h_factor = 1.2;
    p.burn_width = 2.0 * dx;
    let mut sys = SphSystem::<3>::new(
        p,
        vec![Material::Jwl(Jwl::tnt()), Material::MieGruneisen(MieGruneisen::water())],
    );
    let n = (rout / dx).ceil() as i64;
    for i in -n..n {
        for j in -n..n {
            for k in -n..n {
                let x = [(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx, (k as f64 + 0.5) * dx];
                let r = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
                if r < rout {
                    let (rho, e, mat) = if r < rc {
                        (1630.0, 4.29e6, 0)
                    } else {
                        (1000.0, 202.65, 1)
                    };
                    let m = sys.lattice_mass(&x, rho, dx);
                    sys.add_fluid(x, [0.0; 3], rho, e, m, 1.2 * dx, mat);
                }
            }
        }
    }
    sys.ignite(&[[0.0, 0.0, 0.0]], &[0.0]).unwrap();
    let s2 = std::f64::consts::FRAC_1_SQRT_2;
    let s3 = 1.0 / 3f64.sqrt();
    sys.gauges = vec![[rg, 0.0, 0.0], [rg * s2, rg * s2, 0.0], [rg * s3, rg * s3, rg * s3]];
    let e0 = sys.totals();
    sys.run_until(1.25 * rg / 2000.0, f64::INFINITY).unwrap();
    let e1 = sys.totals();
    println!(
        "3-D: peaks {:?}; energy {:.5e} -> {:.5e} ({:+.3} %)",
        sys.gauge_peaks()
            .iter()
            .map(|x| (x.0 / 1e9, x.1 * 1e6))
            .collect::<Vec<_>>(),
        e0.energy,
        e1.energy,
        100.0 * (e1.energy / e0.energy - 1.0)
    );
}
