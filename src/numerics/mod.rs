//! Generic numerics, with no knowledge of the actuator: the bracketed 1-D
//! solvers ([`solver`]), initial-value integrators ([`ode`]), the
//! Levenberg–Marquardt step ([`lm`]), projected gradient ascent in a box
//! ([`boxed`]) and a double-double scalar ([`dd`]). Imports
//! nothing else of the crate.

pub mod boxed;
pub mod dd;
pub mod lm;
pub mod ode;
pub mod solver;
