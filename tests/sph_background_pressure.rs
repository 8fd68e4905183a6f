//! The background-pressure option of the SPH momentum equation (`SphParams::p_background`): a
//! block of water at a uniform pressure p with free surfaces is in equilibrium when p_b = p (the free
//! surface then stands at the ambient pressure, the open boundary of the jet stage), and blows apart
//! when p_b = 0 (the seed's form, where a free surface stands at zero pressure). Oracles: a uniform
//! pressure field exerts no force (∇p = 0); a free surface released from pressure p sends a
//! rarefaction into the water and moves out at the acoustic release speed u = p/(ρ c)
//! (linear acoustics: Δp = ρ c Δu).

use undex::driver::sph_par::SphSystem;
use undex::eos::{Material, Tait, TaitParams};
use undex::sph::{Geometry, SphParams};

fn block(p_b: f64) -> f64 {
    let p_amb = 1.0e5;
    let tait = Tait::new(TaitParams {
        p_background: p_amb,
        ..TaitParams::WATER
    })
    .unwrap();
    let dx = 0.005;
    let (n_r, n_z) = (20, 30);
    let mut params = SphParams::new(Geometry::Axisymmetric, [0.0, -0.5, 0.0], [0.5, 0.5, 0.0]);
    params.p_background = p_b;
    params.alpha = 0.1;
    params.beta = 0.0;
    let mut sys = SphSystem::<2>::new(params, vec![Material::Tait(tait)]);
    for i in 0..n_r {
        for j in 0..n_z {
            let x = [(i as f64 + 0.5) * dx, (j as f64 - n_z as f64 / 2.0) * dx];
            let m = sys.lattice_mass(&x, 1000.0, dx);
            sys.add_fluid(x, [0.0, 0.0], 1000.0, 0.0, m, 1.3 * dx, 0);
        }
    }
    sys.run_until(2.0e-4, f64::INFINITY).unwrap();
    sys.v
        .iter()
        .map(|v| (v[0] * v[0] + v[1] * v[1]).sqrt())
        .fold(0.0, f64::max)
}

#[test]
fn free_surface_stands_at_the_background_pressure() {
    let with = block(1.0e5);
    let without = block(0.0);
    let release = 1.0e5 / (1000.0 * 1480.0);
    println!(
        "max speed after 0.2 ms: p_b = p: {with:.3e} m/s; p_b = 0: {without:.4} m/s vs acoustic release p/(ρc) = {release:.4} m/s"
    );
    assert!((without / release - 1.0).abs() < 0.15, "{without} vs {release}");
    assert!(with < 1e-3 * release, "{with}");
}
