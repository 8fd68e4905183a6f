//! BEM stage (seed §2.2): axisymmetric potential-flow bubble dynamics near a rigid wall
//! (seed eqs. 10–13).
//!
//! * [`panel`]: ring-source single- and double-layer kernels (complete elliptic integrals,
//!   [`crate::math::elliptic`]), log-singular self panels, adaptive near-singular quadrature.
//! * [`surface`], [`spline`]: the meridian as cubic splines in arclength with axis end conditions.
//! * [`solver`]: assembly of seed eq. 11 (solid angle from the double-layer row sum, wall by image),
//!   Dirichlet and Neumann solves, Green's representation formula at field points.
//! * [`linalg`]: dense LU with partial pivoting in the caller's workspace.
//! * [`bubble`]: parameters, state, RK4 time stepping, smoothing, diagnostics, jet detector, and
//!   the φ_t problem for the pressure in the water.
//! * [`scaling`]: SI ↔ nondimensional.
//!
//! Everything works on caller slices: nodes `r`, `z`, `phi` (length n = N + 1, top pole first) and a
//! workspace of [`workspace_len`]`(n)` f64.

// Index loops mirror the formulas (row i, panel j) and often touch several arrays at once; the
// `!(x > 0)` tests are deliberate: they also reject NaN.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

pub mod bubble;
pub mod linalg;
pub mod panel;
pub mod quad;
pub mod scaling;
pub mod solver;
pub mod spline;
pub mod surface;

pub use bubble::{
    init_sphere, phi_t_boundary, pressure_nd, refresh, smooth_lhc, step, workspace_len, BemDiagnostics, BemParams,
    BubbleState,
};
pub use scaling::{rp_volume_ratio, setup_si, BemScaling, SiBubbleParams, SiSetup};
pub use solver::{
    field_workspace_len, solve_dirichlet, solve_dirichlet_again, solve_neumann, solve_workspace_len, FieldEvaluator,
    FieldValues, Wall,
};
