//! C ABI for the `coupling` module.
