//! The exact solution of the ideal-gas Riemann problem (Toro, *Riemann Solvers and Numerical Methods
//! for Fluid Dynamics*, 3rd ed. 2009, ch. 4), the oracle of the shock-tube tests of the SPH solver
//! (`tests/sph_sod.rs`) and of the 1-D reference solver (`tests/sphere1d.rs`). Written here, in the
//! tests, independently of the code under test.

/// Exact solution of the ideal-gas Riemann problem (Toro ch. 4: Newton iteration on the pressure
/// function, then the wave pattern sampled at ξ = x/t). Returns (ρ, u, p) at ξ.
pub struct ExactRiemann {
    g: f64,
    l: (f64, f64, f64),
    r: (f64, f64, f64),
    /// Star-region pressure p*.
    pub ps: f64,
    /// Star-region (contact) velocity u*.
    pub us: f64,
}

impl ExactRiemann {
    fn f_k(&self, p: f64, (rho, _u, pk): (f64, f64, f64)) -> (f64, f64) {
        let g = self.g;
        let c = (g * pk / rho).sqrt();
        if p > pk {
            let a = 2.0 / ((g + 1.0) * rho);
            let b = (g - 1.0) / (g + 1.0) * pk;
            let q = (a / (p + b)).sqrt();
            ((p - pk) * q, q * (1.0 - 0.5 * (p - pk) / (b + p)))
        } else {
            let pr = p / pk;
            let f = 2.0 * c / (g - 1.0) * (pr.powf((g - 1.0) / (2.0 * g)) - 1.0);
            (f, 1.0 / (rho * c) * pr.powf(-(g + 1.0) / (2.0 * g)))
        }
    }

    /// Solves the problem for ratio of specific heats `g` and left/right states (ρ, u, p).
    pub fn new(g: f64, l: (f64, f64, f64), r: (f64, f64, f64)) -> Self {
        let mut s = ExactRiemann {
            g,
            l,
            r,
            ps: 0.0,
            us: 0.0,
        };
        let mut p = 0.5 * (l.2 + r.2);
        for _ in 0..100 {
            let (fl, dl) = s.f_k(p, l);
            let (fr, dr) = s.f_k(p, r);
            let dp = (fl + fr + r.1 - l.1) / (dl + dr);
            p = (p - dp).max(1e-12);
            if dp.abs() < 1e-14 * p {
                break;
            }
        }
        let (fl, _) = s.f_k(p, l);
        let (fr, _) = s.f_k(p, r);
        s.ps = p;
        s.us = 0.5 * (l.1 + r.1) + 0.5 * (fr - fl);
        s
    }

    /// (ρ, u, p) at ξ = x/t. Right of the contact the pattern is the mirror image (x → −x, u → −u)
    /// of a left-hand one, so one wave sampler serves both sides.
    pub fn sample(&self, xi: f64) -> (f64, f64, f64) {
        if xi <= self.us {
            self.sample_left(self.l, self.us, xi)
        } else {
            let (rho, u, p) = self.r;
            let (rho_s, u_s, p_s) = self.sample_left((rho, -u, p), -self.us, -xi);
            (rho_s, -u_s, p_s)
        }
    }

    /// The left-hand wave (shock or rarefaction) from state (ρ, u, p) into the star region (p*, u*
    /// = `us`), sampled at ξ ≤ u*.
    fn sample_left(&self, (rho, u, p): (f64, f64, f64), us: f64, xi: f64) -> (f64, f64, f64) {
        let (g, ps) = (self.g, self.ps);
        let c = (g * p / rho).sqrt();
        if ps > p {
            let s = u - c * ((g + 1.0) / (2.0 * g) * ps / p + (g - 1.0) / (2.0 * g)).sqrt();
            if xi < s {
                (rho, u, p)
            } else {
                let q = ps / p;
                let gg = (g - 1.0) / (g + 1.0);
                (rho * (q + gg) / (gg * q + 1.0), us, ps)
            }
        } else {
            let cs = c * (ps / p).powf((g - 1.0) / (2.0 * g));
            if xi < u - c {
                (rho, u, p)
            } else if xi > us - cs {
                (rho * (ps / p).powf(1.0 / g), us, ps)
            } else {
                let k = 2.0 / (g + 1.0) + (g - 1.0) / ((g + 1.0) * c) * (u - xi);
                (
                    rho * k.powf(2.0 / (g - 1.0)),
                    2.0 / (g + 1.0) * (c + (g - 1.0) / 2.0 * u + xi),
                    p * k.powf(2.0 * g / (g - 1.0)),
                )
            }
        }
    }
}
