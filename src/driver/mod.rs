//! The std driver: the seed's cases, the three-stage pipeline, output writers (VTK, CSV, PNG, JSON)
//! and progress reporting.
//!
//! * [`output`] — writers for everything a run leaves in `output/<case>/`: VTK files for ParaView
//!   (`.vtu` particles, `.vtp` surfaces, `.pvd` collections), CSV time histories, PNG plots, the JSON
//!   summary, per-stage progress bars and the run log. The file layout is described there.

pub mod bem_stage;
pub mod cases;
pub mod error;
pub mod output;
