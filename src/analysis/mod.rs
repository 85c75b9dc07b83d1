//! Analyses of a [`Model`](crate::model::Model): equilibrium and the
//! branch in V ([`equilibrium`]), streamed sweeps and grids ([`stream`]),
//! the fold structure ([`stability`]), the breakdown limit
//! ([`breakdown`]), what limits a design ([`limits`]), the blocked force
//! ([`blocked_force`]), the time and frequency response ([`dynamics`]),
//! the data of the page's curves ([`curves`]: θ–V, energy, force–angle,
//! the materials overlay), the A/B comparison of two designs
//! ([`compare`]), the double-double reference solution
//! ([`reference`]) and the accuracy measurement of the solver against it
//! ([`accuracy`]). Most are `impl Model` blocks, so call sites read
//! `model.solve(…)`. Imports `crate::model` and `crate::numerics` only.

pub mod accuracy;
pub mod accuracy_run;
pub mod blocked_force;
pub mod breakdown;
pub mod compare;
pub mod curves;
pub mod dynamics;
pub mod equilibrium;
pub mod limits;
pub mod reference;
pub mod stability;
pub mod stream;

pub use equilibrium::{BranchEnd, Fill, Solution, State, Sweep};
pub use limits::{LimitedBy, Limits};
pub use stream::{Grid, SweepCost};
