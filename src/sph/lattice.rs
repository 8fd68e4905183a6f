//! Graded particle lattices: fine spacing near an origin, a geometric grading over a few layers, and a
//! coarse uniform lattice beyond (multi-resolution SPH by a smoothly varying spacing; docs/
//! sph_multiresolution.md).
//!
//! A [`GradedAxis`] is the 1-D sequence of layers in the distance s from the origin: `n_fine`
//! layers of thickness Δ_f on [0, a_0), then layers whose thickness grows by a constant ratio
//! q ≤ `ratio_max` from Δ_f to Δ_c, then layers of thickness Δ_c. Neighbouring layers differ by the
//! factor q at most, so that the smoothing length h = κ Δ (κ = [`super::SphParams::h_factor`]) varies
//! by at most q − 1 over one spacing: the symmetrised kernel W(x_ij, h̄_ij), h̄_ij = (h_i + h_j)/2,
//! then differs from either particle's own kernel by O((q − 1)/2), the error a graded lattice adds
//! to the SPH sums (Monaghan 1992, Annu. Rev. Astron. Astrophys. 30:543, §5 on variable h; Price
//! 2012, J. Comput. Phys. 231:759, §3.5). The pair forces stay antisymmetric for any h_i ≠ h_j, so
//! mass, momentum and (semi-discrete) energy are conserved exactly (`tests/sph_multires.rs`).
//!
//! A [`MeridianLattice`] fills a region of the meridian half-plane (r ≥ 0, z) of the axisymmetric
//! mode with rectangular cells laid out on square shells max(r, |z|) ∈ layer k of a [`GradedAxis`]:
//! the square core [0, a_0) × [−a_0, a_0) is a uniform lattice of spacing Δ_f, each graded shell
//! k is a strip of cells of thickness Δ_k along its right side (r ∈ layer k, |z| < a_k) and along
//! its top and bottom (|z| ∈ layer k, r < a_k), each side divided into the whole number of cells
//! nearest to its length over Δ_k, plus a Δ_k × Δ_k corner cell; beyond the graded box
//! [0, a_G) × [−a_G, a_G) a uniform lattice of spacing Δ_c aligned with r = 0 and z = 0
//! (a_G is a whole multiple of Δ_c, see [`GradedAxis::new`]). The cells tile the region exactly, so
//! particle masses from the cells' ring volumes 2π ∫∫ r dr dz = π (r_hi² − r_lo²)(z_hi − z_lo) sum to
//! the mass of the region. The same layout with a planar strip instead of the square shells is
//! [`strip_cells`] (2-D Cartesian tests).
//!
//! Everything works on the caller's storage: [`MeridianLattice::for_each`] visits the cells,
//! [`MeridianLattice::count`] and [`MeridianLattice::fill`] count them and write them into a slice.

use crate::error::{positive, Error, Result};
use crate::math::{abs, ln, powi, PI};

/// The grading ratio the driver uses: neighbouring layers differ in spacing by at most 5 %
/// (docs/sph_multiresolution.md gives the measurements behind the choice).
pub const GRADING_RATIO: f64 = 1.05;

/// An axis-aligned rectangular cell of a lattice, (r, z) in the meridian plane or (x, y).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// Lower corner [m].
    pub lo: [f64; 2],
    /// Upper corner [m].
    pub hi: [f64; 2],
}

impl Cell {
    /// Centre [m] (where the particle goes).
    pub fn centre(&self) -> [f64; 2] {
        [0.5 * (self.lo[0] + self.hi[0]), 0.5 * (self.lo[1] + self.hi[1])]
    }

    /// Area [m²].
    pub fn area(&self) -> f64 {
        (self.hi[0] - self.lo[0]) * (self.hi[1] - self.lo[1])
    }

    /// Volume of the ring swept by the cell about the axis r = 0 (first coordinate r ≥ 0),
    /// π (r_hi² − r_lo²)(z_hi − z_lo) = 2π r_c A with r_c the centre's r [m³].
    pub fn ring_volume(&self) -> f64 {
        PI * (self.hi[0] * self.hi[0] - self.lo[0] * self.lo[0]) * (self.hi[1] - self.lo[1])
    }

    /// Local spacing √A [m].
    pub fn spacing(&self) -> f64 {
        crate::math::sqrt(self.area())
    }
}

/// Layers in the distance from an origin: fine, geometrically graded, coarse (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GradedAxis {
    dx_fine: f64,
    n_fine: usize,
    q: f64,
    /// Thickness of the first graded layer [m] (Δ_f q times the fitting scale).
    t_first: f64,
    n_graded: usize,
    dx_coarse: f64,
    graded_end: f64,
}

impl GradedAxis {
    /// Layers of thickness `dx_fine` [m] out to at least `fine_extent` [m], then a geometric
    /// grading with ratio q ≤ `ratio_max` [-] (1 < ratio_max ≤ 2) to `dx_coarse` [m] (≥ dx_fine),
    /// with at least one graded layer when dx_coarse > dx_fine: Δ_f, Δ_f q, …, Δ_f q^(K−1), Δ_c with
    /// q = (Δ_c/Δ_f)^(1/K), K = max(2, ⌈ln(Δ_c/Δ_f)/ln ratio_max⌉). The end of the graded layers
    /// a_G is made a whole multiple of Δ_c (so that the coarse lattice beyond lines up with the
    /// origin): the fine region gets up to ⌈Δ_c/Δ_f⌉ more layers, chosen so that the graded
    /// thicknesses need the least rescaling (by a factor within Δ_f/Σ of 1, Σ their sum).
    pub fn new(dx_fine: f64, fine_extent: f64, dx_coarse: f64, ratio_max: f64) -> Result<Self> {
        positive(dx_fine, "fine spacing")?;
        positive(dx_coarse, "coarse spacing")?;
        crate::error::finite(fine_extent, "fine extent")?;
        if !(ratio_max > 1.0 && ratio_max <= 2.0) || dx_coarse < dx_fine || fine_extent < 0.0 {
            return Err(Error::InvalidParameter {
                what: "graded axis: need 1 < ratio_max <= 2, dx_coarse >= dx_fine, fine_extent >= 0",
            });
        }
        let n0 = libm::ceil(fine_extent / dx_fine - 1e-9).max(1.0) as usize;
        let ratio = dx_coarse / dx_fine;
        if ratio == 1.0 {
            return Ok(GradedAxis {
                dx_fine,
                n_fine: n0,
                q: 1.0,
                t_first: dx_fine,
                n_graded: 0,
                dx_coarse,
                graded_end: n0 as f64 * dx_fine,
            });
        }
        let k = libm::ceil(ln(ratio) / ln(ratio_max) - 1e-12).max(2.0) as i32;
        let q = libm::exp(ln(ratio) / k as f64);
        // Σ_{j=1}^{K−1} Δ_f q^j
        let sum = dx_fine * (powi(q, k) - q) / (q - 1.0);
        let mut best = (f64::INFINITY, n0, 1.0, 0.0);
        for n in n0..=n0 + libm::ceil(ratio) as usize {
            let a0 = n as f64 * dx_fine;
            let m = libm::round((a0 + sum) / dx_coarse).max(libm::floor(a0 / dx_coarse) + 1.0);
            let end = m * dx_coarse;
            let scale = (end - a0) / sum;
            if abs(scale - 1.0) < best.0 {
                best = (abs(scale - 1.0), n, scale, end);
            }
        }
        let (_, n_fine, scale, graded_end) = best;
        Ok(GradedAxis {
            dx_fine,
            n_fine,
            q,
            t_first: scale * dx_fine * q,
            n_graded: (k - 1) as usize,
            dx_coarse,
            graded_end,
        })
    }

    /// Fine spacing Δ_f [m].
    pub fn dx_fine(&self) -> f64 {
        self.dx_fine
    }

    /// Coarse spacing Δ_c [m].
    pub fn dx_coarse(&self) -> f64 {
        self.dx_coarse
    }

    /// Grading ratio q between neighbouring graded layers [-] (1 without grading).
    pub fn ratio(&self) -> f64 {
        self.q
    }

    /// Number of fine layers.
    pub fn n_fine(&self) -> usize {
        self.n_fine
    }

    /// Number of graded layers.
    pub fn n_graded(&self) -> usize {
        self.n_graded
    }

    /// End of the fine layers a_0 [m].
    pub fn fine_end(&self) -> f64 {
        self.n_fine as f64 * self.dx_fine
    }

    /// End of the graded layers a_G [m] (a whole multiple of Δ_c), where the coarse lattice starts.
    pub fn graded_end(&self) -> f64 {
        self.graded_end
    }

    /// Layer `k` (0-based) as [lo, hi) in the distance from the origin [m].
    pub fn layer(&self, k: usize) -> (f64, f64) {
        if k < self.n_fine {
            return (k as f64 * self.dx_fine, (k + 1) as f64 * self.dx_fine);
        }
        let j = k - self.n_fine;
        if j < self.n_graded {
            let a0 = self.fine_end();
            let qj = powi(self.q, j as i32);
            let lo = a0 + self.t_first * (qj - 1.0) / (self.q - 1.0);
            let hi = if j + 1 == self.n_graded {
                self.graded_end
            } else {
                a0 + self.t_first * (qj * self.q - 1.0) / (self.q - 1.0)
            };
            return (lo, hi);
        }
        let c = (j - self.n_graded) as f64;
        (
            self.graded_end + c * self.dx_coarse,
            self.graded_end + (c + 1.0) * self.dx_coarse,
        )
    }

    /// Number of layers whose centre lies below `s` [m].
    pub fn layers_below(&self, s: f64) -> usize {
        let mut k = 0;
        loop {
            let (lo, hi) = self.layer(k);
            if 0.5 * (lo + hi) >= s {
                return k;
            }
            k += 1;
        }
    }
}

/// The cells of a 2-D planar strip layered along x: layer k of `axis` ([lo, hi) in x, mirrored to
/// (−hi, −lo] too when `mirror`) over y ∈ [0, `height`) divided into the whole number of cells
/// nearest to height/(hi − lo), for the first `layers` layers; visits each cell.
pub fn strip_cells(axis: &GradedAxis, layers: usize, height: f64, mirror: bool, f: &mut dyn FnMut(&Cell)) {
    for k in 0..layers {
        let (lo, hi) = axis.layer(k);
        let n = libm::round(height / (hi - lo)).max(1.0) as usize;
        let dy = height / n as f64;
        for j in 0..n {
            let (y0, y1) = (j as f64 * dy, if j + 1 == n { height } else { (j + 1) as f64 * dy });
            f(&Cell {
                lo: [lo, y0],
                hi: [hi, y1],
            });
            if mirror {
                f(&Cell {
                    lo: [-hi, y0],
                    hi: [-lo, y1],
                });
            }
        }
    }
}

/// A graded lattice of the meridian half-plane (module docs): square shells about the origin out to
/// the graded box [0, a_G) × [−a_G, a_G), the coarse lattice beyond, clipped to the region
/// `r_max`, `z_min`, `z_max` and, if set, the ball r² + z² < `ball`² (by cell centres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeridianLattice {
    /// The layers.
    pub axis: GradedAxis,
    /// Outer radius of the region [m] (≥ a_G).
    pub r_max: f64,
    /// Lower end of the region [m] (≤ −a_G; a whole multiple of Δ_c for a plane boundary there
    /// without a staircase).
    pub z_min: f64,
    /// Upper end of the region [m] (≥ a_G).
    pub z_max: f64,
    /// Radius of a ball the region is cut to [m] (None: the box only).
    pub ball: Option<f64>,
}

impl MeridianLattice {
    /// Checks that the graded box lies inside the region.
    pub fn validate(&self) -> Result<()> {
        let a = self.axis.graded_end();
        let ok = self.r_max >= a && self.z_min <= -a && self.z_max >= a && self.ball.is_none_or(|b| b >= a);
        if !(ok && self.r_max.is_finite() && self.z_min.is_finite() && self.z_max.is_finite()) {
            return Err(Error::InvalidParameter {
                what: "meridian lattice: the graded box must lie inside the region",
            });
        }
        Ok(())
    }

    fn inside(&self, c: &Cell) -> bool {
        let [r, z] = c.centre();
        r < self.r_max && z > self.z_min && z < self.z_max && self.ball.is_none_or(|b| r * r + z * z < b * b)
    }

    /// Visits every cell of the region (core, shells, coarse lattice, in that order).
    pub fn for_each(&self, f: &mut dyn FnMut(&Cell)) -> Result<()> {
        self.validate()?;
        let ax = &self.axis;
        let (nf, dxf) = (ax.n_fine(), ax.dx_fine());
        for i in 0..nf {
            for j in 0..2 * nf {
                let (r0, z0) = (i as f64 * dxf, (j as f64 - nf as f64) * dxf);
                f(&Cell {
                    lo: [r0, z0],
                    hi: [r0 + dxf, z0 + dxf],
                });
            }
        }
        for k in nf..nf + ax.n_graded() {
            let (a, b) = ax.layer(k);
            let t = b - a;
            let n_side = libm::round(2.0 * a / t).max(1.0) as usize;
            let dz = 2.0 * a / n_side as f64;
            for j in 0..n_side {
                let z0 = -a + j as f64 * dz;
                let z1 = if j + 1 == n_side { a } else { z0 + dz };
                f(&Cell {
                    lo: [a, z0],
                    hi: [b, z1],
                });
            }
            let n_top = libm::round(a / t).max(1.0) as usize;
            let dr = a / n_top as f64;
            for i in 0..n_top {
                let r0 = i as f64 * dr;
                let r1 = if i + 1 == n_top { a } else { r0 + dr };
                f(&Cell {
                    lo: [r0, a],
                    hi: [r1, b],
                });
                f(&Cell {
                    lo: [r0, -b],
                    hi: [r1, -a],
                });
            }
            f(&Cell { lo: [a, a], hi: [b, b] });
            f(&Cell {
                lo: [a, -b],
                hi: [b, -a],
            });
        }
        let (dxc, ag) = (ax.dx_coarse(), ax.graded_end());
        let ni = libm::ceil(self.r_max / dxc) as i64;
        let (j0, j1) = (
            libm::floor(self.z_min / dxc) as i64,
            libm::ceil(self.z_max / dxc) as i64,
        );
        for i in 0..ni {
            for j in j0..j1 {
                let c = Cell {
                    lo: [i as f64 * dxc, j as f64 * dxc],
                    hi: [(i + 1) as f64 * dxc, (j + 1) as f64 * dxc],
                };
                let [r, z] = c.centre();
                if (r < ag && abs(z) < ag) || !self.inside(&c) {
                    continue;
                }
                f(&c);
            }
        }
        Ok(())
    }

    /// Number of cells.
    pub fn count(&self) -> Result<usize> {
        let mut n = 0;
        self.for_each(&mut |_| n += 1)?;
        Ok(n)
    }

    /// Writes the cells into `out` (in [`Self::for_each`] order); returns their number. On
    /// [`Error::WorkspaceTooSmall`] `out` is untouched.
    pub fn fill(&self, out: &mut [Cell]) -> Result<usize> {
        let n = self.count()?;
        if out.len() < n {
            return Err(Error::WorkspaceTooSmall {
                needed: n,
                got: out.len(),
            });
        }
        let mut k = 0;
        self.for_each(&mut |c| {
            out[k] = *c;
            k += 1;
        })?;
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn graded_axis_layers_are_contiguous_and_graded() {
        let ax = GradedAxis::new(1.0, 10.0, 4.0, 1.1).unwrap();
        assert!(ax.ratio() <= 1.1 + 1e-12 && ax.n_graded() >= 13);
        let mut prev = (0.0, 0.0);
        for k in 0..ax.n_fine() + ax.n_graded() + 5 {
            let (lo, hi) = ax.layer(k);
            assert!((lo - prev.1).abs() < 1e-12, "gap at layer {k}");
            if k > 0 {
                let r = (hi - lo) / (prev.1 - prev.0);
                assert!(r > 0.999 && r < 1.1 * 1.02, "ratio {r} at layer {k}");
            }
            prev = (lo, hi);
        }
        let n = libm::round(ax.graded_end() / 4.0);
        assert!((ax.graded_end() - 4.0 * n).abs() < 1e-12);
    }

    #[test]
    fn meridian_cells_tile_the_region() {
        let ax = GradedAxis::new(0.5, 3.0, 2.0, 1.15).unwrap();
        let lat = MeridianLattice {
            axis: ax,
            r_max: 40.0,
            z_min: -30.0,
            z_max: 40.0,
            ball: None,
        };
        let mut vol = 0.0;
        let mut area = 0.0;
        lat.for_each(&mut |c| {
            vol += c.ring_volume();
            area += c.area();
        })
        .unwrap();
        assert!((area / (40.0 * 70.0) - 1.0).abs() < 1e-12, "area {area}");
        assert!((vol / (PI * 40.0 * 40.0 * 70.0) - 1.0).abs() < 1e-12, "volume {vol}");
        let n = lat.count().unwrap();
        let mut short = [Cell {
            lo: [0.0; 2],
            hi: [0.0; 2],
        }; 4];
        assert!(matches!(lat.fill(&mut short), Err(Error::WorkspaceTooSmall { .. })));
        assert_eq!(short[0].hi, [0.0; 2]);
        assert!(n > 100);
    }
}
