//! C ABI for the `eos` module.
