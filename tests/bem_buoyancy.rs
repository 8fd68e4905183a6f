//! A buoyant bubble in free field: the Kelvin impulse grows by the buoyancy force,
//! dI/dt = δ² V (Blake 1988; nondimensional, z up), and kinetic + potential (including the
//! hydrostatic term) + gas energy is conserved.
#[path = "bem_common/mod.rs"]
mod common;
use common::*;
use undex::bem::*;

#[test]
fn kelvin_impulse_follows_buoyancy_and_energy_is_conserved() {
    let r0 = 0.16510;
    let delta = 0.2;
    let mut p = BemParams::benchmark(100.0, 1.4, r0);
    p.delta = delta;
    p.dphi = 0.02;
    let mut run = Run::sphere(p, 33, r0, 0.0);
    let e0 = run.st.diag.e_total;
    let i0 = run.st.diag.kelvin_z;
    let (mut integral, mut t_prev, mut v_prev) = (0.0, 0.0, run.st.diag.volume);
    let mut drift: f64 = 0.0;
    let mut worst: f64 = 0.0;
    while run.st.t < 1.6 {
        run.step().unwrap();
        let d = run.st.diag;
        integral += 0.5 * (d.volume + v_prev) * (d.t - t_prev);
        t_prev = d.t;
        v_prev = d.volume;
        drift = drift.max((d.e_total / e0 - 1.0).abs());
        let expect = delta * delta * integral;
        worst = worst.max((d.kelvin_z - i0 - expect).abs() / expect.abs().max(1e-3));
    }
    let d = run.st.diag;
    println!(
        "t = {:.3}: Kelvin impulse I_z = {:.5} vs delta^2 * int V dt = {:.5} (max rel. dev. over the run {:.2e}); energy drift {:.3} %",
        d.t,
        d.kelvin_z - i0,
        delta * delta * integral,
        worst,
        100.0 * drift
    );
    assert!(worst < 1e-2);
    assert!(drift < 1e-2);
}
