//! Complete elliptic integrals K(m) and E(m) (parameter m = k²) for the axisymmetric BEM.
//!
//! (Owned by the BEM stage; see `src/bem`.)
