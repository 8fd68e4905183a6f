//! C ABI for the `kernel` module.
