//! Three-dimensional Laplace boundary element method on flat triangles with linear (nodal) elements
//! (issue 14): the panel integrals, influence blocks, collocation matrices, sphere meshes and the
//! exterior Dirichlet → Neumann solve. Beside the axisymmetric [`crate::bem`], which stays the fast
//! path for the seed's cases.
//!
//! * [`panel`]: single- and double-layer coefficients of one panel on one point, exact (closed form)
//!   for every point including the self and near-singular cases, Gauss rules far away.
//! * [`assemble`]: [`Mesh`], the points × panels block, collocation rows at the nodes (split over
//!   threads by the caller, bit-identical for any split), the free term from the rigid mode, the
//!   dense solve.
//! * [`bubble`]: bubble dynamics (state, RK4 step, gas law, gravity, wall by images, tangential
//!   smoothing, jet detector, volume / centroid / energy / Kelvin impulse).
//! * [`field`]: the flow at host points (φ, ∇φ, ∂φ/∂t, pressure) from a bubble state.
//! * [`rigid`]: rigid structures as Neumann panels beside the bubble (the mixed system, its cache).
//! * [`mesh`]: icosahedral and octahedral sphere meshes on caller buffers, node normals and conforming
//!   local refinement by longest-edge bisection (Rivara 1984).
//!
//! Linear elements with collocation at the nodes are the discretisation of the seed's ref. 48 (Zhang,
//! Yeo, Khoo & Wang 2001): the unknowns live at the nodes, where a bubble surface moves, and a mesh of
//! T triangles has about T/2 unknowns (constant elements would have T). The method notes, the
//! validation and the bempp-cl comparison are in docs/bem3d.md.
//!
//! ```
//! use undex::bem3d::*;
//! let (nn, nt) = sphere_counts(SphereBase::Octahedron, 8).unwrap();
//! let (mut v, mut t) = (vec![0.0; 3 * nn], vec![0u32; 3 * nt]);
//! sphere_mesh(SphereBase::Octahedron, 8, 1.0, [0.0; 3], &mut v, &mut t).unwrap();
//! let mesh = Mesh::new(&v, &t).unwrap();
//! let mut k = vec![0.0; nn * nn];
//! assemble_rows(&mesh, &Bem3dRules::DEFAULT, 0, None, Some(&mut k)).unwrap();
//! let mut c = vec![0.0; nn];
//! exterior_free_term(&k, nn, &mut c).unwrap();
//! // ½ on a smooth surface; a convex polyhedral vertex sees a little more of the exterior, O(h)
//! assert!(c.iter().all(|&ci| ci > 0.5 && ci < 0.6));
//! ```

// Index loops mirror the formulas; `!(x > 0)` also rejects NaN.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

pub mod assemble;
pub mod bubble;
pub mod field;
pub mod mesh;
pub mod panel;
pub mod rigid;

pub use assemble::{
    assemble_rows, exterior_free_term, influence_block, neumann_from_dirichlet, solve_workspace_len, Mesh, MIN_ASPECT,
};
pub use bubble::{Bubble3dDiagnostics, Bubble3dParams, Bubble3dState, WallRefine};
pub use mesh::{
    node_normals, oriented_icosphere, refine_marked, refine_scratch_len, sphere_counts, sphere_mesh, EdgeSplit,
    SphereBase, MAX_DIVISIONS,
};
pub use panel::{
    influence, influence_exact, influence_geom, normal_area, solid_angle, Bem3dRules, PanelGeom, PanelInfluence,
};
pub use rigid::RigidSurface;
