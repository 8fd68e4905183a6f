//! C ABI for the `sph` module.
