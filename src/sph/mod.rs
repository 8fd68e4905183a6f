//! SPH stage (seed §2.1): neighbour search, rates (seed eqs. 1–3), artificial viscosity, programmed
//! burn, dummy-particle walls (seed eqs. 7–9) and time integration, on caller buffers.
