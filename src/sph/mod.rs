//! SPH stage (seed §2.1): neighbour search, rates (seed eqs. 1–3), Monaghan artificial viscosity,
//! programmed burn, Adami dummy-particle walls (seed eqs. 7–9), second-order time integration,
//! gauges and conservation totals — on caller buffers, `no_std`, without allocation.
//!
//! # Layout
//!
//! * [`geometry`] — 1-D, 2-D planar, 3-D (const generic `D`) and the 2-D **axisymmetric** (r, z)
//!   mode ([`Geometry::Axisymmetric`], `D = 2`, the 2-D kernel in the meridian plane).
//! * [`neighbours`] — cell-linked list by counting sort into caller buffers; fixed-capacity neighbour
//!   lists (flat index buffer + counts, or `heapless::Vec`); axis ghosts as flagged indices.
//! * [`viscosity`], [`rates`] — the pair terms of seed eqs. (1)–(3).
//! * [`burn`] — programmed burn (lighting times, burn-fraction ramp).
//! * [`walls`] — dummy-particle wall pressure and density (seed eqs. 8–9), wall lattices.
//! * [`lattice`] — graded (multi-resolution) particle lattices.
//! * [`integrate`] — predictor–corrector (midpoint) step with CFL, viscous and force limits.
//! * [`gauges`] — Shepard-normalised pressure gauges, mass/momentum/energy totals.
//! * [`exec`] — the per-particle loop abstraction: [`exec::Serial`] here, a rayon executor in the
//!   std driver (`driver::sph_par`), bit-identical results for any thread count.
//!
//! # State
//!
//! Particles live in caller slices (structure of arrays, [`Particles`]). Every particle has a kind
//! ([`FLUID`] or [`WALL`]) and a material id indexing a `&[Material]`. Internal energy is specific
//! (J/kg). A wall dummy's `m` entry is its volume (its mass follows its density). In the
//! axisymmetric mode `x[i] = [r, z]`, `v[i] = [v_r, v_z]`, and `m[i]` is the mass of
//! the whole ring (2π r ρ A for a particle of meridian area A).

// Index loops over the `D` components read clearer than iterator chains in the vector algebra here.
#![allow(clippy::needless_range_loop)]

pub mod burn;
pub mod correction;
pub mod exec;
pub mod gauges;
pub mod geometry;
pub mod integrate;
pub mod lattice;
pub mod neighbours;
pub mod rates;
pub mod viscosity;
pub mod walls;

pub use correction::{Correction, GradientCorrection};
pub use exec::{Exec, Serial};
pub use gauges::{disc_average_points, disc_point_count, gauge_pressure, totals, Totals};
pub use geometry::Geometry;
pub use integrate::{step, StepInfo, Workspace};
pub use neighbours::{Grid, NeighbourLists, Neighbours, GHOST};
pub use rates::{Packed, Rate};

use crate::eos::Material;
use crate::error::{Error, Result};
use crate::kernel::KernelKind;

/// Particle kind: a fluid particle (explosive, products, water, gas).
pub const FLUID: u32 = 0;
/// Particle kind: a wall dummy particle (Adami et al. 2012), moved by prescription, not by forces.
pub const WALL: u32 = 1;

/// Treatment of the tangential velocity at dummy-particle walls (Adami et al. 2012 §2.3).
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WallSlip {
    /// Free slip: the dummy velocity mirrors only the normal relative velocity (needs wall normals).
    #[default]
    FreeSlip = 0,
    /// No slip: dummy velocity ṽ_w = 2 u_w − û_w (Adami et al. 2012 eq. 23).
    NoSlip = 1,
}

/// How the density of a wall dummy particle follows from its extrapolated pressure.
#[repr(u32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WallDensity {
    /// Seed eq. (9): ρ_w = ρ_r (p_w/B0 + 1)^{1/δ} with [`SphParams::wall_tait`].
    #[default]
    Tait = 0,
    /// Invert the wall particle's own material EoS at its (fixed) specific energy by Newton's method.
    MaterialInverse = 1,
}

/// Density diffusion in the continuity equation (δ-SPH), which damps the spurious high-frequency
/// density (pressure) oscillations of weakly damped SPH water without touching the momentum
/// equation. For each pair of fluid particles **of the same material** the continuity equation of
/// particle i gains (Molteni & Colagrossi 2009, Comput. Phys. Commun. 180:861, eq. 8; Antuono et
/// al. 2010, Comput. Phys. Commun. 181:532, eq. 3)
///
/// D_i = δ h̄_ij c̄_ij Σ_j ψ_ij · ∇_iW_ij V_j w_ij,  ψ_ij = 2 (ρ_j − ρ_i − Δρ^H_ji) (x_j − x_i)/|x_j − x_i|²,
///
/// with h̄, c̄ the pair means of smoothing length and sound speed (c̄ takes the place of the
/// reference sound speed c0 of weakly compressible SPH: symmetric, so the term stays
/// antisymmetric), V_j = m_j/ρ*_j the pair volume and w_ij = 1 in Cartesian runs. In the
/// axisymmetric mode w_ij = (r_i + r_j)/(2 r_i) (with the regularised radii of the ring factor):
/// the meridian-plane sum is then the flux form (1/r) ∇·(r̄ ∇ρ) of the 3-D Laplacian, and
/// Σ_i (ring volume)_i D_i = 0 still holds pair by pair. Δρ^H_ji is the hydrostatic density
/// difference, zero for [`DensityDiffusion::MolteniColagrossi`]; for [`DensityDiffusion::Fourtakas`]
/// it is ρ̄ g·(x_j − x_i)/c̄² (dp = ρ g·dx, dρ = dp/c²; Fourtakas et al. 2019, Comput. Fluids
/// 190:346, eq. 12, linearised for any EoS), so a fluid at rest in hydrostatic equilibrium gets
/// no diffusion, also where its kernel support is truncated (free surface, walls).
///
/// Since ψ_ji = −ψ_ij and the weights are symmetric, Σ_i V_i D_i = 0 pair by pair (the "mass" Σ V ρ
/// is conserved; the particle masses are untouched anyway), and the momentum equation is unchanged
/// (its pair forces stay antisymmetric). Pairs of different materials (the gas–water or products–
/// water contact) and pairs with wall dummies get no diffusion: across a contact the density jumps
/// physically, and a dummy's density is an extrapolation, not a state. The energy equation does
/// not see D (also in the axisymmetric mode, where de/dt = (p/ρ²) dρ/dt takes dρ/dt without D):
/// the diffusion moves density, not energy, so total energy stays conserved.
/// δ = 0.1 is the usual value (Antuono et al. 2012, Comput. Phys. Commun. 183:2570).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum DensityDiffusion {
    /// No density diffusion: the continuity equation of the seed (eq. 1).
    #[default]
    Off,
    /// Molteni & Colagrossi (2009) term with coefficient `delta` δ [-]; a hydrostatic column drifts
    /// near its free surface and walls (truncated kernel supports).
    MolteniColagrossi {
        /// Coefficient δ [-] (0.1 usual).
        delta: f64,
    },
    /// The Molteni–Colagrossi term with the hydrostatic correction of Fourtakas et al. (2019):
    /// hydrostatic equilibrium is a steady state of the corrected term.
    Fourtakas {
        /// Coefficient δ [-] (0.1 usual).
        delta: f64,
    },
}

impl DensityDiffusion {
    /// The coefficient δ [-] (0 when off) and whether the hydrostatic correction applies.
    #[inline(always)]
    pub fn coefficients(self) -> (f64, bool) {
        match self {
            DensityDiffusion::Off => (0.0, false),
            DensityDiffusion::MolteniColagrossi { delta } => (delta, false),
            DensityDiffusion::Fourtakas { delta } => (delta, true),
        }
    }
}

/// Parameters of the SPH solver (plain scalars; the C ABI passes the same fields as
/// `ffi::sph::SphConfig` with numeric codes for the enums). Vectors are stored with three
/// components; only the first `D` are used.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphParams {
    /// Smoothing kernel.
    pub kernel: KernelKind,
    /// Cartesian or axisymmetric geometry.
    pub geometry: Geometry,
    /// Monaghan viscosity α [-] (1 for explosions).
    pub alpha: f64,
    /// Monaghan viscosity β [-] (10 for explosions).
    pub beta: f64,
    /// Viscosity regulariser η as a fraction of h̄ [-] (0.1).
    pub eta: f64,
    /// Courant number C of dt = C h/(c + |v| + 1.2(α c + β μ_max)) [-].
    pub cfl: f64,
    /// Coefficient of the force limit dt = C_f √(h/|a|) [-].
    pub cfl_force: f64,
    /// Smoothing-length factor κ: h = κ V^{1/D} with V the particle volume (area in the meridian
    /// plane for axisymmetry) [-]; 0 keeps every h fixed.
    pub h_factor: f64,
    /// Relative skin added to the neighbour search radius so that lists stay valid over a step [-].
    pub skin: f64,
    /// Gravity g [m/s²].
    pub gravity: [f64; 3],
    /// Prescribed acceleration of all wall particles a_w [m/s²] (moving-wall term of seed eq. 8).
    pub wall_accel: [f64; 3],
    /// Slip condition at walls.
    pub wall_slip: WallSlip,
    /// Wall density rule.
    pub wall_density: WallDensity,
    /// Seed eq. (9) parameters: [ρ_r [kg/m³], B0 [Pa], δ [-]].
    pub wall_tait: [f64; 3],
    /// Pressure given to a wall particle without fluid neighbours [Pa].
    pub wall_p_default: f64,
    /// Background pressure p_b [Pa] subtracted from every pressure in the momentum equation (and its
    /// axisymmetric hoop term), not in the energy equation: Σ (p_i + p_j − 2 p_b)… leaves ∇p unchanged
    /// inside the fluid, while a free surface of the particle set then stands at p_b instead of 0 —
    /// an open boundary at the far-field pressure (the jet stage uses p∞). 0 in the seed's form.
    pub p_background: f64,
    /// Length of the programmed-burn ramp behind the lighting front [m] (a few h).
    pub burn_width: f64,
    /// Lower corner of the domain [m]; a particle leaving the box is an error.
    pub lo: [f64; 3],
    /// Upper corner of the domain [m].
    pub hi: [f64; 3],
    /// Contact treatment for pairs of different fluid materials (Parshikov & Medin 2002, JCP
    /// 180:358; Inutsuka 2002, JCP 179:238): the pair pressure p_i + p_j and the Monaghan Π_ij of
    /// such pairs are replaced by 2 p*, with p* the linearised (acoustic) Riemann solution along the
    /// line of centres, and their work and continuity terms use the contact velocity u* (see
    /// [`rates::contact_pair`]).
    /// Same-material and wall pairs are unchanged. false in the seed's form.
    pub contact_riemann: bool,
    /// Reconstructed artificial viscosity: the velocity jump of each pair in the linear term of the
    /// Monaghan Π_ij is replaced by its limited linear reconstruction to the pair midpoint
    /// (Christensen 1990; Frontiere, Raskin & Owen 2017; Rosswog 2020; minmod pair limiter, see
    /// [`viscosity::reconstructed_vr`]), with consistent, Barth–Jespersen-limited velocity gradients
    /// ([`rates::velocity_gradient`], one more neighbour pass); the quadratic term keeps the raw
    /// jump ([`viscosity::monaghan_split`]). α, β and the form of Π are unchanged. The viscosity then
    /// acts in shock fronts rather than over the whole smeared compression: a weak acoustic pulse
    /// keeps 93 % of its amplitude over 20 widths (79 % with the raw jumps), the spherical shock of
    /// `examples/shock_similitude.rs` at 6 particles per charge radius peaks 17 % below an exact
    /// spherical-symmetry reference instead of 30–37 %. The price: a steady water shock overshoots at
    /// a gauge by +3 % (none with the raw jumps; the overshoot falls with resolution), Sod's plateau
    /// sits a few per cent high, and a rate evaluation costs 3–4 times as much as the raw form's
    /// (one more neighbour pass for the limited velocity gradients, and a pair loop that does not
    /// vectorise; `examples/sph_bench.rs`). false in the seed's form.
    pub visc_reconstruct: bool,
    /// Density diffusion in the continuity equation ([`DensityDiffusion`]; δ-SPH). Off in the
    /// seed's form.
    pub density_diffusion: DensityDiffusion,
    /// The surface of a rigid plane wall that no fluid particle may cross ([`walls::WallSurface`]):
    /// every step ends by keeping the fluid particles' cells off it ([`walls::hold_off`], the
    /// wall's impenetrability as a constraint, for what the dummies' pressure does not hold), and a
    /// step that still ends with a fluid particle behind it (inside the dummy slab: one that was
    /// there at its start) returns [`Error::WallPenetrated`] ([`walls::check_penetration`]).
    /// None: neither (the seed's form).
    pub wall_surface: Option<walls::WallSurface>,
    /// Riemann wall: every fluid–dummy pair interacts through the acoustic Riemann problem between
    /// the fluid particle and its mirror state at the wall (Zhang, Hu & Adams 2017, JCP 335:605;
    /// [`rates::wall_pair`]) instead of p_i + p_w and Π_iw, so that a particle approaching the wall
    /// at U meets the rigid-wall reflection pressure p + ρ c U at once. false in the seed's form.
    pub wall_riemann: bool,
    /// Kernel-gradient correction (Randles & Libersky 1996; Bonet & Lok 1999;
    /// [`correction`]): the continuity equation with the first-order consistent gradient
    /// L_i ∇_iW_ij, and with [`GradientCorrection::Full`] the momentum and energy pair terms with the
    /// symmetrised ½(L_i + L_j) ∇_iW_ij (still antisymmetric: momentum and energy conserved);
    /// [`GradientCorrection::FullLimited`] the same with the force's correction weighted off where
    /// the support is non-uniform (shock fronts, contacts). One more neighbour pass per rate
    /// evaluation. Off in the seed's form.
    pub gradient_correction: GradientCorrection,
}

impl SphParams {
    /// Defaults for a box `[lo, hi]`: cubic spline, α = 1, β = 2, η = 0.1, C = 0.25, C_f = 0.25,
    /// κ = 1.3, skin 0.1, no gravity, free-slip walls with seed eq. (9) water (ρ_r = 1000, B0 =
    /// 3.129e8 Pa, δ = 7), no burn ramp.
    pub fn new(geometry: Geometry, lo: [f64; 3], hi: [f64; 3]) -> Self {
        SphParams {
            kernel: KernelKind::CubicSpline,
            geometry,
            alpha: 1.0,
            beta: 2.0,
            eta: 0.1,
            cfl: 0.25,
            cfl_force: 0.25,
            h_factor: 1.3,
            skin: 0.1,
            gravity: [0.0; 3],
            wall_accel: [0.0; 3],
            wall_slip: WallSlip::FreeSlip,
            wall_density: WallDensity::Tait,
            wall_tait: [1000.0, 1000.0 * 1480.0 * 1480.0 / 7.0, 7.0],
            wall_p_default: 0.0,
            p_background: 0.0,
            burn_width: 0.0,
            lo,
            hi,
            contact_riemann: false,
            visc_reconstruct: false,
            density_diffusion: DensityDiffusion::Off,
            wall_surface: None,
            wall_riemann: false,
            gradient_correction: GradientCorrection::Off,
        }
    }

    /// Checks the parameters for dimension `D`.
    pub fn validate<const D: usize>(&self) -> Result<()> {
        if !(1..=3).contains(&D) {
            return Err(Error::InvalidParameter {
                what: "SPH dimension must be 1, 2 or 3",
            });
        }
        if self.geometry == Geometry::Axisymmetric && D != 2 {
            return Err(Error::InvalidParameter {
                what: "axisymmetric geometry needs D = 2 (r, z)",
            });
        }
        for (x, w) in [
            (self.alpha, "viscosity alpha"),
            (self.beta, "viscosity beta"),
            (self.h_factor, "h_factor"),
            (self.skin, "skin"),
            (self.burn_width, "burn_width"),
        ] {
            if !x.is_finite() || x < 0.0 {
                return Err(Error::InvalidParameter { what: w });
            }
            let _ = w;
        }
        for (x, w) in [
            (self.eta, "viscosity eta"),
            (self.cfl, "cfl"),
            (self.cfl_force, "cfl_force"),
        ] {
            if !x.is_finite() || x <= 0.0 {
                return Err(Error::InvalidParameter { what: w });
            }
        }
        for k in 0..3 {
            if !(self.gravity[k].is_finite() && self.wall_accel[k].is_finite()) {
                return Err(Error::NonFinite {
                    what: "gravity or wall acceleration",
                });
            }
        }
        for k in 0..D {
            if !(self.lo[k].is_finite() && self.hi[k].is_finite() && self.hi[k] > self.lo[k]) {
                return Err(Error::InvalidParameter {
                    what: "domain box: need finite lo < hi",
                });
            }
        }
        if self.geometry == Geometry::Axisymmetric && self.lo[0] > 0.0 {
            return Err(Error::InvalidParameter {
                what: "axisymmetric domain must contain the axis (lo[0] <= 0)",
            });
        }
        if self.wall_density == WallDensity::Tait && !(self.wall_tait.iter().all(|x| x.is_finite() && *x > 0.0)) {
            return Err(Error::InvalidParameter {
                what: "wall_tait must be positive",
            });
        }
        if !self.p_background.is_finite() {
            return Err(Error::NonFinite { what: "p_background" });
        }
        let (delta, _) = self.density_diffusion.coefficients();
        if !(delta.is_finite() && (0.0..=1.0).contains(&delta)) {
            return Err(Error::InvalidParameter {
                what: "density diffusion delta must lie in [0, 1]",
            });
        }
        if let Some(w) = &self.wall_surface {
            w.validate::<D>()?;
        }
        if !self.wall_p_default.is_finite() {
            return Err(Error::NonFinite { what: "wall_p_default" });
        }
        Ok(())
    }

    /// The Monaghan (α, β) the pair terms use. In the axisymmetric mode they are scaled by
    /// 4/5 = (2 + 2)/(3 + 2): the viscosity acts through the 2-D meridian-plane kernel, whose
    /// effective shear viscosity ν = α c h/(2(d + 2)) (d = 2: αch/8) exceeds the 3-D one (αch/10)
    /// by 5/4 (Monaghan 2005, Rep. Prog. Phys. 68:1703, §4; Lodato & Price 2010), so `alpha`,
    /// `beta` keep their 3-D meaning for axisymmetric runs of 3-D flows. (Measured: with unscaled
    /// coefficients a spherical charge's peak at 3 R_c was 8.7 % below the 3-D run's; scaled, 0.8 %.)
    #[inline(always)]
    pub fn viscosity_coefficients(&self) -> (f64, f64) {
        if self.geometry.axi() {
            (0.8 * self.alpha, 0.8 * self.beta)
        } else {
            (self.alpha, self.beta)
        }
    }

    /// The close-pair threshold η_c of the reconstructed viscosity ([`viscosity::reconstructed_vr`]):
    /// the mean particle spacing in units of h, 1/κ for h = κ V^{1/D} (Rosswog 2020 takes the mean
    /// spacing of his kernel); 0 (no close-pair factor) with fixed smoothing lengths.
    pub fn reconstruct_eta_c(&self) -> f64 {
        if self.h_factor > 0.0 {
            1.0 / self.h_factor
        } else {
            0.0
        }
    }

    /// The first `D` components of a 3-vector (e.g. gravity for a `D`-dimensional run).
    #[inline(always)]
    pub fn vec_pub<const D: usize>(a: &[f64; 3]) -> [f64; D] {
        Self::vec::<D>(a)
    }

    #[inline(always)]
    pub(crate) fn vec<const D: usize>(a: &[f64; 3]) -> [f64; D] {
        let mut v = [0.0; D];
        v.copy_from_slice(&a[..D]);
        v
    }
}

/// The particle state in caller slices (structure of arrays), all of length `n`.
///
/// `p` and `c` are outputs of the EoS pass (burn-scaled pressure for explosives, extrapolated wall
/// pressure for dummies); `t_light` holds the lighting time of explosive particles (`f64::INFINITY`
/// or any value for the others: it is only read for JWL materials); `normal` holds the unit outward
/// normal of wall particles (fluid entries are ignored; may be empty when no wall uses free slip).
pub struct Particles<'a, const D: usize> {
    /// Position [m] (axisymmetric: [r, z]).
    pub x: &'a mut [[f64; D]],
    /// Velocity [m/s] (walls: prescribed).
    pub v: &'a mut [[f64; D]],
    /// Density [kg/m³].
    pub rho: &'a mut [f64],
    /// Specific internal energy [J/kg].
    pub e: &'a mut [f64],
    /// Smoothing length [m].
    pub h: &'a mut [f64],
    /// Pressure [Pa] (output of the EoS and wall passes).
    pub p: &'a mut [f64],
    /// Sound speed [m/s] (output of the EoS pass).
    pub c: &'a mut [f64],
    /// Mass [kg] (axisymmetric: mass of the ring). **For wall dummies: their volume [m^D]**
    /// (axisymmetric: ring volume 2π r A), since a dummy's mass follows its extrapolated density.
    pub m: &'a [f64],
    /// Material id: index into the material slice.
    pub mat: &'a [u32],
    /// Kind: [`FLUID`] or [`WALL`].
    pub kind: &'a [u32],
    /// Lighting time of explosive particles [s] ([`burn::lighting_times`]); may be empty, meaning
    /// that no explosive is lit (unlit explosive carries no pressure until compressed).
    pub t_light: &'a [f64],
    /// Unit normal of wall particles pointing into the fluid [-] (empty allowed without free slip).
    pub normal: &'a [[f64; D]],
}

impl<const D: usize> Particles<'_, D> {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.m.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.m.is_empty()
    }

    /// Checks lengths, kinds, material ids, masses and smoothing lengths.
    pub fn validate(&self, materials: &[Material], params: &SphParams) -> Result<()> {
        let n = self.m.len();
        let lens: [(&'static str, usize); 9] = [
            ("x", self.x.len()),
            ("v", self.v.len()),
            ("rho", self.rho.len()),
            ("e", self.e.len()),
            ("h", self.h.len()),
            ("p", self.p.len()),
            ("c", self.c.len()),
            ("mat", self.mat.len()),
            ("kind", self.kind.len()),
        ];
        for (what, got) in lens {
            if got != n {
                return Err(Error::LengthMismatch { what, expected: n, got });
            }
        }
        if !self.t_light.is_empty() && self.t_light.len() != n {
            return Err(Error::LengthMismatch {
                what: "t_light",
                expected: n,
                got: self.t_light.len(),
            });
        }
        let need_normals = params.wall_slip == WallSlip::FreeSlip && self.kind.contains(&WALL);
        if need_normals && self.normal.len() != n {
            return Err(Error::LengthMismatch {
                what: "normal",
                expected: n,
                got: self.normal.len(),
            });
        }
        for i in 0..n {
            if self.kind[i] > WALL {
                return Err(Error::OutOfRange {
                    what: "particle kind",
                    value: self.kind[i] as f64,
                    min: 0.0,
                    max: 1.0,
                });
            }
            if self.mat[i] as usize >= materials.len() {
                return Err(Error::OutOfRange {
                    what: "material id",
                    value: self.mat[i] as f64,
                    min: 0.0,
                    max: materials.len() as f64 - 1.0,
                });
            }
            if !(self.m[i].is_finite() && self.m[i] > 0.0) {
                return Err(Error::NonPositive {
                    what: "particle mass",
                    value: self.m[i],
                });
            }
            if !(self.h[i].is_finite() && self.h[i] > 0.0) {
                return Err(Error::NonPositive {
                    what: "smoothing length",
                    value: self.h[i],
                });
            }
            if !(self.rho[i].is_finite() && self.rho[i] > 0.0) {
                return Err(Error::NonPositive {
                    what: "density",
                    value: self.rho[i],
                });
            }
            let ok = self.e[i].is_finite() && (0..D).all(|k| self.x[i][k].is_finite() && self.v[i][k].is_finite());
            if !ok {
                return Err(Error::ParticleLost { particle: i });
            }
        }
        Ok(())
    }
}
