//! BEM stage (seed §2.2): axisymmetric potential-flow bubble dynamics near a rigid wall
//! (seed eqs. 10–13).
