use undex::driver::spherical_charge::SphericalCharge;
fn main() {
    let per: f64 = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(5.0);
    let problem = SphericalCharge {
        per_rc: per,
        r_out_over_rc: 10.0,
        ..SphericalCharge::default()
    };
    let b = problem.build().unwrap();
    let mut sys = b.sys;
    let ks = [5.0, 8.0];
    sys.gauges = ks.iter().map(|k| [k * b.rc, 0.0]).collect();
    let t_end = 9.0 * b.rc / 1480.0;
    let mut pmax = [0.0f64; 2];
    let mut pmax_eq = [0.0f64; 2];
    while sys.t < t_end {
        sys.step(t_end - sys.t + 1e-12).unwrap();
        for (g, k) in ks.iter().enumerate() {
            let rg = k * b.rc;
            for i in 0..sys.len() {
                if sys.kind[i] != 0 {
                    continue;
                }
                let (r, z) = (sys.x[i][0], sys.x[i][1]);
                let rr = (r * r + z * z).sqrt();
                if (rr - rg).abs() < 0.5 * b.dx {
                    let ang = z.atan2(r).abs();
                    if ang < 1.0 {
                        pmax[g] = pmax[g].max(sys.p[i]);
                    }
                    if ang < 0.2 {
                        pmax_eq[g] = pmax_eq[g].max(sys.p[i]);
                    }
                }
            }
        }
    }
    let peaks = sys.gauge_peaks();
    for g in 0..2 {
        println!(
            "{} Rc: gauge {:.2} MPa, max particle in shell (|angle|<57 deg) {:.2} MPa, near equator {:.2} MPa",
            ks[g],
            peaks[g].0 / 1e6,
            pmax[g] / 1e6,
            pmax_eq[g] / 1e6
        );
    }
}
