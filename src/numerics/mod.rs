//! Generic numerics, with no knowledge of the actuator: the bracketed 1-D
//! solvers ([`solver`]), initial-value integrators ([`ode`]), the
//! Levenberg–Marquardt step ([`lm`]), projected gradient ascent in a box
//! ([`boxed`]), pseudo-arclength continuation of a curve in 3-D
//! ([`continuation`]), a double-double scalar ([`dd`]) and a stable sort
//! compiled once ([`order`]). Imports nothing else of the crate.

pub mod boxed;
pub mod continuation;
pub mod dd;
pub mod lm;
pub mod ode;
pub mod order;
pub mod solver;
