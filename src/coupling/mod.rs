//! SPH → BEM and BEM → SPH hand-offs (seed §2.3, eqs. 14–15).
