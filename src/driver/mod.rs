//! The std driver: the seed's cases, the three-stage pipeline, output writers (VTK, CSV, PNG, JSON)
//! and progress reporting.
//!
//! * [`output`] — writers for everything a run leaves in `output/<case>/`: VTK files for ParaView
//!   (`.vtu` particles, `.vtp` surfaces, `.pvd` collections), CSV time histories, PNG plots, the JSON
//!   summary, per-stage progress bars and the run log. The file layout is described there.
//! * [`cases`] — the seed's two cases and their resolutions.
//! * [`bem_stage`] — stage 2, the BEM bubble pulsation, in SI units.
//! * [`sph_stage`] — stage 1, the SPH detonation; [`handoff`] — the hand-offs between stages.
//! * [`wall_load`] — the plate stations, the transducer model, `wall_pressure.csv` / `.png`.
//! * [`bem_handoff`] — the BEM state at the BEM → SPH hand-off as a text file, so that stage 3
//!   can be rerun (at another resolution) without stages 1–2.
//! * [`sph_handoff`] — the stage-2 start at the SPH → BEM hand-off as a text file, so that stage 2
//!   can be rerun (in the tank, with the nonlinear surface) without stage 1.
//! * [`step_limits`] — what set the SPH time step over a stage (criterion, material, particle).
//! * [`bubble3d`] — a 3-D BEM bubble run held in `Vec`s (the set-up of `examples/bubble3d.rs`).
//! * [`sph_par`] — the rayon executor and the `Vec`-owning [`sph_par::SphSystem`].

pub mod bem_free_surface;
pub mod bem_handoff;
pub mod bem_stage;
pub mod bubble3d;
pub mod cases;
pub mod error;
pub mod handoff;
pub mod jet_stage;
pub mod output;
pub mod pipeline;
pub mod sph_handoff;
pub mod sph_par;
pub mod sph_stage;
pub mod sphere1d;
pub mod spherical_charge;
pub mod step_limits;
pub mod wall_load;
