//! The std driver: the seed's cases, the three-stage pipeline, output writers (VTK, CSV, PNG, JSON)
//! and progress reporting.
pub mod sph_par;
