//! Geometry: Cartesian 1-D/2-D/3-D (const generic `D`) and the axisymmetric (r, z) mode.
//!
//! **Axisymmetric formulation.** We follow the area-density ("η") form of axisymmetric SPH of
//! Brookshaw (2003, ANZIAM J 44E:C114), which García-Senz, Relaño, Cabezón & Bravo (MNRAS 2009,
//! arXiv:0810.1918, "Axisymmetric SPH with self-gravity") and Omang, Børve & Trulsen (2006, JCP
//! 213:391) take as their far-from-axis limit. Near the axis we use reflective ghost particles (the
//! symmetry-line treatment) rather than García-Senz's analytic correction factors:
//!
//! * particles move in the meridian plane (r, z), the kernel is the 2-D kernel there, and a particle
//!   mass is the mass of its ring, m = 2π r ρ A (A: meridian area);
//! * the planar density is η = 2π r ρ; the pair terms use η where Cartesian SPH uses ρ and the
//!   "pressure" Q = 2π r p where Cartesian SPH uses p, so that Σ_j m_j (Q_i + Q_j)/(η_i η_j) ∇W ≈
//!   ∇p/ρ + p/(ρ r) ê_r;
//! * the hoop terms restore the cylindrical divergence and the pressure balance:
//!   dρ/dt gets −ρ v_r/r and dv_r/dt gets +p/(ρ r) = 2π p/η, both multiplied by the discrete
//!   derivative D[r] = Σ_j V_j (r_j − r_i) ∂_rW_ij (≈ 1), so that a uniform pressure is in exact
//!   discrete balance in the interior and the hoop work matches the hoop force's power (our addition: with the
//!   analytic factor 1 the ~1 % kernel-moment error of D[r] drives a spurious inflow ∝ p/(ρ r) at
//!   the axis, and a spherical charge's peak on the axis came out 7 % below the equator's); the energy follows
//!   de/dt = (p/ρ²) dρ/dt + viscous heating (which contains the hoop work −p v_r/(ρ r)). Mass is
//!   exact; axial momentum and energy are conserved to truncation error (the axis images, below,
//!   and the energy form break exact pairwise balance);
//! * the axis r = 0 is a symmetry line: each particle within reach of it sees the mirror image of its
//!   neighbours (and of itself) at (−r, z) with v_r → −v_r and Q → −Q ([`super::GHOST`] entries in
//!   the neighbour lists), which keeps the kernel sums complete and makes ∇Q exact for Q ∝ r.
//!
//! Near the axis the 1/r of the hoop terms is regularised with r_eff = max(r, 0.05 h).

/// Coordinate system of the particle set.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Geometry {
    /// Cartesian coordinates in `D` = 1, 2 or 3 dimensions.
    #[default]
    Cartesian = 0,
    /// Axisymmetric (r, z) meridian plane, `D` = 2, coordinate 0 is r ≥ 0, coordinate 1 is z.
    Axisymmetric = 1,
}

impl Geometry {
    /// The geometry with C code `code`, if any.
    pub fn from_u32(code: u32) -> Option<Self> {
        match code {
            0 => Some(Geometry::Cartesian),
            1 => Some(Geometry::Axisymmetric),
            _ => None,
        }
    }

    /// True for [`Geometry::Axisymmetric`].
    #[inline(always)]
    pub fn axi(self) -> bool {
        self == Geometry::Axisymmetric
    }
}

/// Regularised radius r_eff = max(r, 0.05 h) [m] used in the 1/r hoop terms.
#[inline(always)]
pub fn r_eff(r: f64, h: f64) -> f64 {
    let rmin = 0.05 * h;
    if r > rmin {
        r
    } else {
        rmin
    }
}

/// Factor turning a volume density into the density the pair terms use: 1 (Cartesian) or
/// 2π r_eff (axisymmetric, η = 2π r ρ) [m].
#[inline(always)]
pub fn ring(geo: Geometry, r: f64, h: f64) -> f64 {
    if geo.axi() {
        2.0 * crate::math::PI * r_eff(r, h)
    } else {
        1.0
    }
}

/// `V^{1/D}` without `powf` (D = 1, 2, 3).
#[inline(always)]
pub fn root_d<const D: usize>(v: f64) -> f64 {
    match D {
        1 => v,
        2 => crate::math::sqrt(v),
        _ => crate::math::cbrt(v),
    }
}

/// Smoothing length h = κ V^{1/D} for a particle of mass `m` [kg] and density `rho` [kg/m³]; in the
/// axisymmetric mode V is the meridian area m/(2π r ρ) (`ring` = 2π r_eff).
#[inline(always)]
pub fn smoothing_length<const D: usize>(kappa: f64, m: f64, rho: f64, ring: f64) -> f64 {
    kappa * root_d::<D>(m / (rho * ring))
}
