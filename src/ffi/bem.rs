//! C ABI for the `bem` module.
