//! Smoothing kernels W(r, h) and their gradients, in 1-D, 2-D and 3-D from one source.
//!
//! Both kernels have compact support `r < 2h` (so one smoothing length means the same neighbours
//! whichever kernel is chosen) and are returned together with their radial derivative, since every
//! SPH loop needs both.
//!
//! * [`CubicSpline`] — the M4 B-spline of Monaghan & Lattanzio (1985), the seed's kernel
//!   (seed §2.1, "the cubic spline function is used in this paper"); normalisation from Liu & Liu,
//!   *Smoothed Particle Hydrodynamics* (2003) eq. (3.22): σ = 2/3, 10/(7π), 1/π.
//! * [`WendlandC2`] — Wendland (1995) C2, with the 1-D variant of Dehnen & Aly (2012), MNRAS 425:1068,
//!   Table 1, rescaled to support 2h: no pairing instability, useful for long water runs.
//!
//! **Axisymmetric convention.** In the (r, z) axisymmetric mode the kernel is the 2-D kernel in the
//! meridian plane ([`Kernel::w_grad`] with `D = 2`), as in Omang, Børve & Trulsen (2006), JCP 213:391,
//! and García-Senz et al. (2012): the 2-D "area density" η = Σ m_j W₂(x − x_j) relates to the volume
//! density by ρ = η / (2π r). See [`axisymmetric_density`].

use crate::math::{self, PI};

/// Support radius of every kernel here, in units of the smoothing length h.
pub const SUPPORT: f64 = 2.0;

/// A radially symmetric smoothing kernel with support `SUPPORT · h`.
pub trait Kernel: Copy + Send + Sync {
    /// Kernel value W [1/m^D] and radial derivative dW/dr [1/m^(D+1)] at distance `r` [m] for
    /// smoothing length `h` [m], in `D` dimensions (`D` ∈ {1, 2, 3}).
    fn w_dw<const D: usize>(&self, r: f64, h: f64) -> (f64, f64);

    /// The radial derivative dW/dr [1/m^(D+1)] of [`Kernel::w_dw`] from q = r/h [-] and 1/h [1/m],
    /// without a division and without branches (the same formula, for pair loops that form 1/h
    /// together with their other reciprocals); 0 for q ≥ `SUPPORT`.
    #[inline(always)]
    fn dw_q<const D: usize>(&self, q: f64, h_inv: f64) -> f64 {
        self.w_dw::<D>(q / h_inv, 1.0 / h_inv).1
    }

    /// Kernel value and gradient ∇ᵢW = dW/dr · dx/r with respect to the first particle, for the
    /// separation `dx = xᵢ − xⱼ` [m]. The gradient is exactly zero at `dx = 0`.
    #[inline(always)]
    fn w_grad<const D: usize>(&self, dx: &[f64; D], h: f64) -> (f64, [f64; D]) {
        let r2 = math::dot(dx, dx);
        let r = math::sqrt(r2);
        let (w, dw) = self.w_dw::<D>(r, h);
        let mut g = [0.0; D];
        if r > 0.0 {
            let f = dw / r;
            for k in 0..D {
                g[k] = f * dx[k];
            }
        }
        (w, g)
    }
}

/// The M4 cubic B-spline (seed §2.1).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CubicSpline;

/// The Wendland C2 kernel.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct WendlandC2;

/// Run-time kernel choice (crosses the C ABI as a `uint32_t`).
#[repr(u32)]
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum KernelKind {
    /// [`CubicSpline`].
    #[default]
    CubicSpline = 0,
    /// [`WendlandC2`].
    WendlandC2 = 1,
}

impl KernelKind {
    /// The kernel with C code `code`, if any.
    pub fn from_u32(code: u32) -> Option<Self> {
        match code {
            0 => Some(KernelKind::CubicSpline),
            1 => Some(KernelKind::WendlandC2),
            _ => None,
        }
    }
}

/// Normalisation σ_D of the cubic spline, W = σ_D / h^D · f(q) (Liu & Liu 2003 eq. 3.22).
const fn cubic_sigma(d: usize) -> f64 {
    match d {
        1 => 2.0 / 3.0,
        2 => 10.0 / (7.0 * PI),
        _ => 1.0 / PI,
    }
}

/// Normalisation of Wendland C2 for support 2h (Dehnen & Aly 2012, Table 1, with H = 2h).
const fn wendland_sigma(d: usize) -> f64 {
    match d {
        1 => 5.0 / 8.0,
        2 => 7.0 / (4.0 * PI),
        _ => 21.0 / (16.0 * PI),
    }
}

#[inline(always)]
fn h_pow<const D: usize>(h: f64) -> f64 {
    match D {
        1 => h,
        2 => h * h,
        _ => h * h * h,
    }
}

impl Kernel for CubicSpline {
    #[inline(always)]
    fn w_dw<const D: usize>(&self, r: f64, h: f64) -> (f64, f64) {
        let q = r / h;
        let s = cubic_sigma(D) / h_pow::<D>(h);
        if q < 1.0 {
            let w = 1.0 - 1.5 * q * q + 0.75 * q * q * q;
            let dw = -3.0 * q + 2.25 * q * q;
            (s * w, s * dw / h)
        } else if q < 2.0 {
            let t = 2.0 - q;
            (s * 0.25 * t * t * t, -s * 0.75 * t * t / h)
        } else {
            (0.0, 0.0)
        }
    }

    #[inline(always)]
    fn dw_q<const D: usize>(&self, q: f64, h_inv: f64) -> f64 {
        // Both branches of `w_dw` evaluated and selected (no mispredicted branch per pair).
        let s = cubic_sigma(D) * h_pow::<D>(h_inv) * h_inv;
        let inner = -3.0 * q + 2.25 * q * q;
        let t = 2.0 - q;
        let outer = -0.75 * t * t;
        let d = if q < 1.0 { inner } else { outer };
        if q < 2.0 {
            s * d
        } else {
            0.0
        }
    }
}

impl Kernel for WendlandC2 {
    #[inline(always)]
    fn w_dw<const D: usize>(&self, r: f64, h: f64) -> (f64, f64) {
        let q = r / h;
        if q >= 2.0 {
            return (0.0, 0.0);
        }
        let s = wendland_sigma(D) / h_pow::<D>(h);
        let t = 1.0 - 0.5 * q;
        if D == 1 {
            // (1 − q/2)³ (1 + 3q/2); derivative −3 q (1 − q/2)² · (3/4)·… simplified: −(9/4)·q·t²·… below.
            let t2 = t * t;
            let w = t2 * t * (1.5 * q + 1.0);
            let dw = -1.5 * t2 * (1.5 * q + 1.0) + 1.5 * t2 * t;
            (s * w, s * dw / h)
        } else {
            // (1 − q/2)⁴ (1 + 2q); dW/dq = −5 q (1 − q/2)³.
            let t3 = t * t * t;
            let w = t3 * t * (2.0 * q + 1.0);
            let dw = -5.0 * q * t3;
            (s * w, s * dw / h)
        }
    }

    #[inline(always)]
    fn dw_q<const D: usize>(&self, q: f64, h_inv: f64) -> f64 {
        let s = wendland_sigma(D) * h_pow::<D>(h_inv) * h_inv;
        let t = 1.0 - 0.5 * q;
        let t2 = t * t;
        let dw = if D == 1 {
            -1.5 * t2 * (1.5 * q + 1.0) + 1.5 * t2 * t
        } else {
            -5.0 * q * t2 * t
        };
        if q < 2.0 {
            s * dw
        } else {
            0.0
        }
    }
}

impl Kernel for KernelKind {
    #[inline(always)]
    fn w_dw<const D: usize>(&self, r: f64, h: f64) -> (f64, f64) {
        match self {
            KernelKind::CubicSpline => CubicSpline.w_dw::<D>(r, h),
            KernelKind::WendlandC2 => WendlandC2.w_dw::<D>(r, h),
        }
    }

    #[inline(always)]
    fn dw_q<const D: usize>(&self, q: f64, h_inv: f64) -> f64 {
        match self {
            KernelKind::CubicSpline => CubicSpline.dw_q::<D>(q, h_inv),
            KernelKind::WendlandC2 => WendlandC2.dw_q::<D>(q, h_inv),
        }
    }
}

/// Volume density ρ [kg/m³] from the meridian-plane area density η = Σ m_j W₂ [kg/m²·(1/m)… per radian
/// convention] at radius `r` [m]: ρ = η / (2π r) (Omang, Børve & Trulsen 2006, eq. 9). Returns `None`
/// on the axis (r ≤ 0), where the caller must use the axis treatment of its formulation.
#[inline]
pub fn axisymmetric_density(eta: f64, r: f64) -> Option<f64> {
    if r > 0.0 {
        Some(eta / (2.0 * PI * r))
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫ f(|x|) dV in D dimensions by a radial midpoint rule (shell measure 2, 2πr, 4πr²).
    fn radial_integral<const D: usize>(f: impl Fn(f64) -> f64, rmax: f64) -> f64 {
        let n = 200_000;
        let dr = rmax / n as f64;
        let mut s = 0.0;
        for i in 0..n {
            let r = (i as f64 + 0.5) * dr;
            let shell = match D {
                1 => 2.0,
                2 => 2.0 * PI * r,
                _ => 4.0 * PI * r * r,
            };
            s += f(r) * shell * dr;
        }
        s
    }

    fn check_kernel<K: Kernel, const D: usize>(k: K) {
        let h = 0.37;
        // Normalisation ∫W dV = 1.
        let norm = radial_integral::<D>(|r| k.w_dw::<D>(r, h).0, SUPPORT * h);
        assert!((norm - 1.0).abs() < 1e-6, "D={D} norm {norm}");
        // Compact support, non-negativity, monotone decay.
        assert_eq!(k.w_dw::<D>(SUPPORT * h, h), (0.0, 0.0));
        assert_eq!(k.w_dw::<D>(5.0 * h, h), (0.0, 0.0));
        let mut prev = f64::INFINITY;
        for i in 0..=400 {
            let r = i as f64 / 400.0 * SUPPORT * h;
            let (w, dw) = k.w_dw::<D>(r, h);
            assert!(w >= 0.0 && w <= prev + 1e-15);
            prev = w;
            // dW/dr against a central finite difference.
            let e = 1e-6 * h;
            if r > e && r < SUPPORT * h - e {
                let fd = (k.w_dw::<D>(r + e, h).0 - k.w_dw::<D>(r - e, h).0) / (2.0 * e);
                assert!(
                    (fd - dw).abs() <= 1e-6 * (1.0 + dw.abs()) / h.powi(D as i32 + 1),
                    "D={D} r={r} fd={fd} dw={dw}"
                );
            }
        }
        // Gradient vanishes at the origin.
        let (_, g) = k.w_grad::<D>(&[0.0; D], h);
        assert!(g.iter().all(|&x| x == 0.0));
        // ∇W points from j to i times dW/dr < 0: antisymmetric, and matches FD in every component.
        let mut dx = [0.0; D];
        for (c, v) in dx.iter_mut().enumerate() {
            *v = 0.21 * h * (c as f64 + 1.0);
        }
        let (_, g) = k.w_grad::<D>(&dx, h);
        for c in 0..D {
            let e = 1e-6 * h;
            let mut p = dx;
            let mut m = dx;
            p[c] += e;
            m[c] -= e;
            let fd = (k.w_grad::<D>(&p, h).0 - k.w_grad::<D>(&m, h).0) / (2.0 * e);
            assert!(
                (fd - g[c]).abs() < 1e-6 * (1.0 + g[c].abs()),
                "component {c}: {fd} vs {}",
                g[c]
            );
            assert!(g[c] < 0.0, "gradient must point against the separation");
        }
    }

    /// `dw_q` (the division-free form of the pair loops) against `w_dw`, to round-off, for q on both
    /// sides of the branch points and outside the support.
    fn check_dw_q<K: Kernel, const D: usize>(k: K) {
        let h: f64 = 0.37;
        let scale = 1.0 / h.powi(D as i32 + 1);
        let mut worst: f64 = 0.0;
        for i in 0..=1000 {
            let q = i as f64 / 400.0;
            let dw = k.w_dw::<D>(q * h, h).1;
            let dq = k.dw_q::<D>(q, 1.0 / h);
            worst = worst.max((dq - dw).abs() / scale);
            if q >= SUPPORT {
                assert_eq!(dq, 0.0);
            }
        }
        std::println!("D={D}: max |dw_q - dW/dr| = {worst:.2e} (units of 1/h^(D+1))");
        assert!(worst < 1e-14);
    }

    #[test]
    fn division_free_derivative_matches_w_dw() {
        check_dw_q::<CubicSpline, 1>(CubicSpline);
        check_dw_q::<CubicSpline, 2>(CubicSpline);
        check_dw_q::<CubicSpline, 3>(CubicSpline);
        check_dw_q::<WendlandC2, 1>(WendlandC2);
        check_dw_q::<WendlandC2, 2>(WendlandC2);
        check_dw_q::<WendlandC2, 3>(WendlandC2);
        check_dw_q::<KernelKind, 3>(KernelKind::WendlandC2);
    }

    #[test]
    fn cubic_spline_properties_in_every_dimension() {
        check_kernel::<_, 1>(CubicSpline);
        check_kernel::<_, 2>(CubicSpline);
        check_kernel::<_, 3>(CubicSpline);
    }

    #[test]
    fn wendland_c2_properties_in_every_dimension() {
        check_kernel::<_, 1>(WendlandC2);
        check_kernel::<_, 2>(WendlandC2);
        check_kernel::<_, 3>(WendlandC2);
    }

    #[test]
    fn lattice_sums_are_normalised_and_first_moments_vanish() {
        // Cartesian lattice quadrature of ∫W dV and ∫x W dV around an off-lattice centre, D = 2 and 3.
        fn lattice<K: Kernel, const D: usize>(k: K) {
            let h = 1.0;
            let dx = 0.05;
            let n = (2.0 * SUPPORT / dx) as i64 + 2;
            let c = [0.013; D];
            let mut s0 = 0.0;
            let mut s1 = [0.0; D];
            let mut idx = [-n; D];
            loop {
                let mut x = [0.0; D];
                for a in 0..D {
                    x[a] = idx[a] as f64 * dx - c[a];
                }
                let (w, _) = k.w_grad::<D>(&x, h);
                let vol = dx.powi(D as i32);
                s0 += w * vol;
                for a in 0..D {
                    s1[a] += x[a] * w * vol;
                }
                // odometer increment
                let mut a = 0;
                loop {
                    idx[a] += 1;
                    if idx[a] <= n {
                        break;
                    }
                    idx[a] = -n;
                    a += 1;
                    if a == D {
                        break;
                    }
                }
                if a == D {
                    break;
                }
            }
            assert!((s0 - 1.0).abs() < 1e-6, "D={D} sum {s0}");
            for m in s1 {
                // The odd moment of an even kernel about an offset centre: lattice error only.
                assert!(m.abs() < 1e-6, "D={D} first moment {m}");
            }
        }
        lattice::<_, 2>(CubicSpline);
        lattice::<_, 3>(WendlandC2);
        lattice::<_, 2>(KernelKind::WendlandC2);
    }
}
