//! # undex — hybrid SPH–BEM simulation of an underwater explosion near a rigid wall
//!
//! `undex` implements the three-stage method of Zhang, Wang, Zhang, Silberschmidt & Wang,
//! *SPH-BEM simulation of underwater explosion and bubble dynamics near rigid wall*
//! (Sci China Tech Sci, the "seed paper"):
//!
//! 1. **Detonation and shock** — smoothed particle hydrodynamics ([`sph`]): JWL explosive products and
//!    Mie–Grüneisen water ([`eos`]), programmed burn, Monaghan artificial viscosity, Adami dummy-particle
//!    walls (seed eqs. 1–9).
//! 2. **Bubble pulsation** — an axisymmetric boundary element method ([`bem`]): potential flow around
//!    the gas bubble, rigid wall by images, gravity, adiabatic explosion gas (seed eqs. 10–13).
//! 3. **Jet formation and impact** — SPH again, started from the BEM state ([`coupling`], seed §2.3,
//!    eqs. 14–15).
//!
//! ## Layers
//!
//! * The **core** ([`math`], [`kernel`], [`eos`], [`sph`], [`bem`], [`coupling`]) is `#![no_std]` and
//!   does not allocate: pure functions and small validated `Copy` parameter structs over caller-owned
//!   slices. Scratch memory comes from caller workspaces whose length is queried first.
//! * The **C ABI** ([`ffi`], header `include/undex.h`) is a thin, checked surface over the core: every
//!   function validates its pointers and lengths, returns a [`Status`], and never unwinds.
//! * The **driver** (`driver`, feature `driver`, on by default) runs the seed's cases end to end and
//!   writes VTK, CSV, PNG and JSON output.
//!
//! ## Conventions
//!
//! SI units everywhere, `f64` only. **Internal energy is always specific (per unit mass, J/kg)** in
//! the whole API; equations of state written per unit volume in their sources (seed eqs. 5–6) convert
//! internally and say so.
#![no_std]
#![deny(missing_docs)]
// Units are written in brackets after each quantity ("[kg/m³]"), which rustdoc would read as links.
#![allow(rustdoc::broken_intra_doc_links)]
#![forbid(unsafe_op_in_unsafe_fn)]

#[cfg(feature = "std")]
extern crate std;

pub mod bem;
pub mod bem3d;
pub mod coupling;
#[cfg(feature = "driver")]
pub mod driver;
pub mod eos;
pub mod error;
pub mod ffi;
pub mod kernel;
pub mod math;
pub mod similitude;
pub mod sph;

pub use error::{Error, Result, Status};

/// Panic handler for bare-metal builds without `std` (e.g. `thumbv7em-none-eabihf`), so that
/// `libundex.a` links into C firmware that cannot supply a Rust one. The core never panics on caller
/// input (errors are returned); reaching this is a bug, and the handler parks the core. A Rust
/// application with its own handler turns this one off with feature `external-panic-handler`.
#[cfg(all(
    not(feature = "std"),
    not(feature = "external-panic-handler"),
    not(test),
    target_os = "none"
))]
#[panic_handler]
fn panic(_info: &core::panic::PanicInfo<'_>) -> ! {
    loop {
        core::hint::spin_loop();
    }
}
