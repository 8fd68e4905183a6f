//! The seed's two cases (seed §2.4 and §3; docs/physics.md §0) and their resolutions.
//!
//! Every number here is a documented case parameter, not a fitted one: 4 g PETN, depth 1.0 m,
//! ambient 101325 Pa, standoff 0.19 m. Where the seed is silent we say what we chose:
//!
//! * **Explosive.** The seed gives 4 g of PETN as a 15 mm × 15 mm column (implied density
//!   1.51 g/cm³) but no JWL set. We use the PETN 1.77 set, the one whose A, B, R1, R2, ω docs/physics.md
//!   §1 lists as confirmed literature values; its ω = 0.25 also matches the seed's gas exponent
//!   γ = 1.25 of eq. (15), so the products expand along the same adiabat in the SPH and the BEM stages.
//!   The charge keeps the experiment's mass (4 g) and shape (length = diameter), so at 1.77 g/cm³ the
//!   column is 14.2 mm instead of 15 mm. [`Charge::petn_1_50_seed_geometry`] gives the alternative
//!   (PETN 1.50 set, 15 mm, 3.98 g) for comparison.
//! * **Initiation.** Not stated in the seed: a point at the charge centre (symmetric about z = 0).
//! * **Depth and ambient.** Not stated either; docs/physics.md §0 argues for about 1 atm at about 1 m
//!   from the bubble size and period: H = 1.0 m, p_atm = 101325 Pa, so P∞ = p_atm + ρ g H.

use std::vec::Vec;

use crate::eos::JwlParams;
use crate::math::{cbrt, PI};

/// The explosive charge: a column with length = `aspect` × diameter, centred at the origin with its
/// axis vertical.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Charge {
    /// JWL parameters of the products (with ρ0, e0, D and P_CJ of the explosive).
    pub explosive: JwlParams,
    /// Charge mass [kg].
    pub mass: f64,
    /// Length over diameter [-].
    pub aspect: f64,
    /// Name for logs and summaries.
    pub name: &'static str,
}

impl Charge {
    /// The seed's charge: 4 g PETN column, length = diameter, PETN 1.77 JWL set (see module docs).
    pub fn seed() -> Self {
        Charge {
            explosive: JwlParams::PETN_1_77,
            mass: 0.004,
            aspect: 1.0,
            name: "4 g PETN (JWL PETN 1.77)",
        }
    }

    /// The seed's 15 mm × 15 mm geometry with the PETN 1.50 set (docs/physics.md §1, tagged there as
    /// recalled): 3.98 g.
    pub fn petn_1_50_seed_geometry() -> Self {
        let v = PI * 0.0075 * 0.0075 * 0.015;
        Charge {
            explosive: JwlParams::PETN_1_50,
            mass: JwlParams::PETN_1_50.rho0 * v,
            aspect: 1.0,
            name: "15 mm PETN column (JWL PETN 1.50)",
        }
    }

    /// Charge volume [m³].
    pub fn volume(&self) -> f64 {
        self.mass / self.explosive.rho0
    }

    /// Column diameter [m]: V = π d² (aspect·d)/4.
    pub fn diameter(&self) -> f64 {
        cbrt(4.0 * self.volume() / (PI * self.aspect))
    }

    /// Column length [m].
    pub fn length(&self) -> f64 {
        self.aspect * self.diameter()
    }

    /// Radius of the sphere of the same volume [m] (the "charge radius" of similitude laws).
    pub fn equivalent_radius(&self) -> f64 {
        cbrt(3.0 * self.volume() / (4.0 * PI))
    }

    /// Detonation energy [J] (mass × e0).
    pub fn energy(&self) -> f64 {
        self.mass * self.explosive.e0
    }
}

/// Ambient water.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ambient {
    /// Atmospheric pressure at the free surface [Pa].
    pub p_atm: f64,
    /// Charge depth below the free surface [m].
    pub depth: f64,
    /// Water density [kg/m³].
    pub rho: f64,
    /// Gravitational acceleration [m/s²].
    pub g: f64,
    /// Vapour pressure inside the bubble [Pa] (0: neglected, as in the seed).
    pub p_vapour: f64,
}

impl Ambient {
    /// The seed's tank: 1 atm at the surface, charge 1.0 m deep (docs/physics.md §0).
    pub fn seed() -> Self {
        Ambient {
            p_atm: 101_325.0,
            depth: 1.0,
            rho: 1000.0,
            g: 9.81,
            p_vapour: 0.0,
        }
    }

    /// Hydrostatic pressure at the charge depth, P∞ = p_atm + ρ g H [Pa].
    pub fn p_inf(&self) -> f64 {
        self.p_atm + self.rho * self.g * self.depth
    }
}

/// Numerical resolution of the three stages.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resolution {
    /// Stage-1 particle spacing [m].
    pub sph1_dx: f64,
    /// Stage-1 graded lattice: particles per charge column radius d/2 near the charge (None: the
    /// uniform lattice of `sph1_dx`). With it the spacing is (d/2)/N in and around the charge out to
    /// the box max(r, |z|) < d, grows by at most [`crate::sph::lattice::GRADING_RATIO`] per layer, and
    /// is `sph1_dx` (snapped to the standoff) beyond ([`crate::driver::sph_stage`]).
    pub sph1_fine_per_radius: Option<usize>,
    /// Stage-1 domain: radius and half-height above the charge [m] (the wall bounds it below in the
    /// near-wall case).
    pub sph1_extent: f64,
    /// Hand-off time SPH → BEM [s] (seed: 0.267 ms).
    pub t_handoff: f64,
    /// Number of BEM nodes on the meridian.
    pub bem_nodes: usize,
    /// Stage-3 particle spacing [m].
    pub sph3_dx: f64,
    /// Duration of stage 3 after the BEM → SPH hand-off [s].
    pub sph3_duration: f64,
    /// Frames written per stage (VTK).
    pub frames: usize,
    /// Name for logs.
    pub name: &'static str,
}

impl Resolution {
    /// The default: the whole pipeline in a few minutes on two cores.
    pub fn default_run() -> Self {
        Resolution {
            sph1_dx: 2.0e-3,
            sph1_fine_per_radius: None,
            sph1_extent: 0.25,
            t_handoff: 0.267e-3,
            bem_nodes: 65,
            // The coarsest stage-3 spacing whose wall-centre impulse over the first 0.7 ms agrees
            // within 10 % with the next finer one (2.8 and 2 mm: 3.12e3 and 3.40e3 Pa s; 4 mm is
            // 8.5 % above 2 mm, not monotone): docs/stage3_convergence.md. ≈ 3.5 min on two cores.
            sph3_dx: 2.8e-3,
            sph3_duration: 2.0e-3,
            frames: 40,
            name: "default",
        }
    }

    /// The seed's resolution: 1 mm particles in both SPH stages.
    pub fn fine() -> Self {
        Resolution {
            sph1_dx: 1.0e-3,
            bem_nodes: 97,
            sph3_dx: 1.0e-3,
            frames: 80,
            name: "fine",
            ..Self::default_run()
        }
    }

    /// The default with a graded stage-1 lattice of `n` particles per charge column radius near the
    /// charge ([`Self::sph1_fine_per_radius`]; the convergence study of the README).
    pub fn graded(n: usize) -> Self {
        Resolution {
            sph1_fine_per_radius: Some(n),
            name: "graded",
            ..Self::default_run()
        }
    }

    /// A coarse resolution for the end-to-end tests (minutes in debug-optimised builds).
    pub fn coarse_test() -> Self {
        Resolution {
            sph1_dx: 4.0e-3,
            sph1_fine_per_radius: None,
            sph1_extent: 0.12,
            t_handoff: 0.1e-3,
            bem_nodes: 33,
            sph3_dx: 10.0e-3,
            sph3_duration: 0.3e-3,
            frames: 4,
            name: "coarse-test",
        }
    }
}

/// Published numbers a case is compared with (docs/physics.md §0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct References {
    /// Experimental maximum bubble radius [m].
    pub r_max_exp: f64,
    /// The seed's numerical maximum radius [m].
    pub r_max_seed: f64,
    /// The seed's jet time window [s] (onset .. penetration).
    pub t_jet_seed: (f64, f64),
    /// Experimental wall-centre pressure at jet impact [Pa] (NaN: not measured).
    pub wall_pressure_exp: f64,
    /// The seed's wall-centre pressure at jet impact [Pa] (NaN: not reported).
    pub wall_pressure_seed: f64,
    /// The seed's peak bubble-wall speed early in the expansion [m/s] (NaN: not reported).
    pub peak_pole_speed_seed: f64,
    /// The seed's peak pressure in the water as the jet penetrates the bubble [Pa] (NaN: not
    /// reported).
    pub jet_pressure_seed: f64,
}

/// The experiment's tank as the BEM sees it (docs/bem_tank.md): the seed's 2 m × 2 m × 2 m steel
/// tank, the charge H = [`Ambient::depth`] below the free surface. Both planes by images: the free
/// surface linearised about its undisturbed plane (φ = 0), the floor a rigid plane; optionally
/// the side walls as a rigid cylinder of the tank's area ([`Tank::SIDE_WALL_RADIUS`], meshed:
/// [`crate::bem::cylinder`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tank {
    /// The free surface H above the charge centre (linearised): on or off.
    pub free_surface: bool,
    /// Distance from the charge centre down to the tank floor [m] (None: no floor). Behind the
    /// plate of the near-wall case the floor is outside the liquid and has no effect.
    pub floor_depth: Option<f64>,
    /// Radius of the side walls' axisymmetric stand-in, a rigid cylinder from the floor (or the
    /// plate) up to the free surface [m] (None: no side walls; needs the free surface and a rigid
    /// plane).
    pub side_wall_radius: Option<f64>,
    /// Also run stage 2 below the fully nonlinear free surface, side by side with the linearised
    /// one that feeds the hand-off ([`crate::driver::bem_free_surface`]; not with side walls).
    pub nonlinear_surface: bool,
}

impl Tank {
    /// The seed's tank: 2 m deep, the charge at H = 1.0 m, so the floor is 1.0 m below it.
    pub const TANK_DEPTH: f64 = 2.0;

    /// Radius of the cylinder of the tank's cross-section area, (2 m)² = π a²: a = 2/√π =
    /// 1.128 m [m]. Equal area rather than the inscribed 1 m: the liquid displaced by the bubble
    /// must rise through the tank's cross-section to the surface, and that area sets the
    /// confinement's first effect (the added mass of the liquid column, docs/bem_tank.md).
    pub const SIDE_WALL_RADIUS: f64 = std::f64::consts::FRAC_2_SQRT_PI;

    /// Free surface and floor of the seed's tank for ambient `amb` (floor at 2 m − H below the
    /// charge).
    pub fn seed(amb: &Ambient) -> Self {
        Tank {
            free_surface: true,
            floor_depth: Some(Self::TANK_DEPTH - amb.depth),
            side_wall_radius: None,
            nonlinear_surface: false,
        }
    }

    /// [`Tank::seed`] with the side walls ([`Tank::SIDE_WALL_RADIUS`]).
    pub fn seed_with_walls(amb: &Ambient) -> Self {
        Tank {
            side_wall_radius: Some(Self::SIDE_WALL_RADIUS),
            ..Self::seed(amb)
        }
    }
}

/// One of the seed's cases.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaseConfig {
    /// Case name (also the output folder).
    pub name: &'static str,
    /// The charge.
    pub charge: Charge,
    /// Ambient water.
    pub ambient: Ambient,
    /// Distance from the charge centre down to a rigid plate [m] (None: free field).
    pub wall_standoff: Option<f64>,
    /// The tank's free surface and floor in stage 2 (None, the default: unbounded liquid; see
    /// [`CaseConfig::in_tank`]).
    pub tank: Option<Tank>,
    /// Resolution.
    pub resolution: Resolution,
    /// Published numbers to compare with.
    pub references: References,
}

impl CaseConfig {
    /// Free field (seed §2.4): 4 g PETN, 1 m deep.
    pub fn free_field(resolution: Resolution) -> Self {
        CaseConfig {
            name: "free_field",
            charge: Charge::seed(),
            ambient: Ambient::seed(),
            wall_standoff: None,
            tank: None,
            resolution,
            references: References {
                r_max_exp: 0.2705,
                r_max_seed: 0.2633,
                t_jet_seed: (43.43e-3, 44.62e-3),
                wall_pressure_exp: f64::NAN,
                wall_pressure_seed: f64::NAN,
                peak_pole_speed_seed: f64::NAN,
                jet_pressure_seed: 23.0e6,
            },
        }
    }

    /// Near a rigid wall (seed §3): the charge 0.19 m above a rigid plate.
    pub fn near_wall(resolution: Resolution) -> Self {
        CaseConfig {
            name: "near_wall",
            wall_standoff: Some(0.19),
            references: References {
                r_max_exp: 0.2710,
                r_max_seed: 0.2633,
                t_jet_seed: (43.43e-3, 43.91e-3),
                wall_pressure_exp: 13.0e6,
                wall_pressure_seed: 14.0e6,
                peak_pole_speed_seed: 114.7,
                jet_pressure_seed: f64::NAN,
            },
            ..Self::free_field(resolution)
        }
        .named("near_wall")
    }

    /// The same case in the experiment's tank ([`Tank::seed`]: the linearised free surface H above
    /// the charge and the floor below it; side walls not modelled). Not the default: with the assumed
    /// depth H = 1.0 m it turns the free-field jet downward, against the upward jet the experiment
    /// shows (seed §2.4, conclusion 2), and the unmodelled walls are estimated to lengthen the period
    /// more than surface and floor shorten it (docs/bem_tank.md).
    /// The seed cases are renamed `near_wall_tank` / `free_field_tank` (their output folders).
    pub fn in_tank(mut self) -> Self {
        self.tank = Some(Tank::seed(&self.ambient));
        self.name = match self.name {
            "near_wall" => "near_wall_tank",
            "free_field" => "free_field_tank",
            other => other,
        };
        self
    }

    /// The same case in the experiment's tank with its side walls ([`Tank::seed_with_walls`]: free
    /// surface, floor and the rigid cylinder of the tank's area), renamed `<case>_tank_walls`.
    pub fn in_tank_with_walls(mut self) -> Self {
        self.tank = Some(Tank::seed_with_walls(&self.ambient));
        self.name = match self.name {
            "near_wall" | "near_wall_tank" => "near_wall_tank_walls",
            "free_field" | "free_field_tank" => "free_field_tank_walls",
            other => other,
        };
        self
    }

    /// The name of the same case without the tank (`near_wall_tank_walls` → `near_wall`): stage 1
    /// does not see the tank (only stage 2 models it), so a tank run can restart stage 2 from the
    /// unbounded run's SPH hand-off.
    pub fn unbounded_name(&self) -> &'static str {
        match self.name {
            "near_wall_tank" | "near_wall_tank_walls" => "near_wall",
            "free_field_tank" | "free_field_tank_walls" => "free_field",
            other => other,
        }
    }

    /// The same case in an unbounded liquid (no tank: no free surface, no floor; the plate stays).
    /// This is the default, as in the seed's own computation.
    pub fn unbounded(mut self) -> Self {
        self.tank = None;
        self
    }

    /// Names of the boundaries stage 2 models, for `summary.json` (`boundaries`): "plate",
    /// "free_surface", "floor" (the floor only where no plate shadows it).
    pub fn boundaries(&self) -> Vec<&'static str> {
        let mut b = Vec::new();
        if self.wall_standoff.is_some() {
            b.push("plate");
        }
        if let Some(t) = self.tank {
            if t.free_surface {
                b.push("free_surface");
            }
            if t.floor_depth.is_some() && self.wall_standoff.is_none() {
                b.push("floor");
            }
            if t.side_wall_radius.is_some() {
                b.push("side_walls");
            }
        }
        b
    }

    /// Whether the first-order Kelvin impulse points down, so the jet is expected downward
    /// (Blake, Taib & Doherty 1986, J Fluid Mech 170:479; Blake 1988): a rigid plane at standoff
    /// γ (in units of R_max, here the experiment's [`References::r_max_exp`]) gives an impulse
    /// ∝ c/γ² toward itself with c = 0.442² (their null-impulse line γδ = 0.442 against buoyancy
    /// ∝ δ², δ² = ρ g R_max/Δp, upward); a free surface, the rigid plane's sign-reversed image,
    /// gives c/γ² away from itself; the planes superpose to first order. With the plate
    /// (γ ≈ 0.7) down by far; in the tank without plate (surface and floor at γ ≈ 3.7 each,
    /// 2c/γ² = 0.029 against δ² = 0.024) down, marginally; unbounded up.
    pub fn expects_jet_down(&self) -> bool {
        let r = self.references.r_max_exp;
        let amb = &self.ambient;
        let delta2 = amb.rho * amb.g * r / (amb.p_inf() - amb.p_vapour);
        let c = 0.442 * 0.442;
        let plane = |d: f64| c * (r / d) * (r / d);
        let mut down = self.wall_standoff.map_or(0.0, plane);
        if let Some(t) = self.tank {
            if t.free_surface {
                down += plane(amb.depth);
            }
            if let (Some(f), None) = (t.floor_depth, self.wall_standoff) {
                down += plane(f);
            }
        }
        down > delta2
    }

    fn named(mut self, name: &'static str) -> Self {
        self.name = name;
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_charge_geometry() {
        let c = Charge::seed();
        // 4 g at 1770 kg/m³ is 2.26 cm³; D = L gives 14.2 mm.
        assert!((c.volume() - 0.004 / 1770.0).abs() < 1e-15);
        assert!((c.diameter() - 0.01423).abs() < 1e-4);
        assert!((PI * c.diameter().powi(2) / 4.0 * c.length() - c.volume()).abs() < 1e-15);
        let s = Charge::petn_1_50_seed_geometry();
        assert!((s.diameter() - 0.015).abs() < 1e-12 && (s.mass - 3.976e-3).abs() < 1e-5);
        assert!((Ambient::seed().p_inf() - 111_135.0).abs() < 1e-9);
        assert_eq!(CaseConfig::near_wall(Resolution::default_run()).name, "near_wall");
    }
}
