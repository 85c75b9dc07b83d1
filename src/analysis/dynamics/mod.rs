//! How fast the actuator bends: the time response of a model whose scene
//! has `inertia` (the `dynamics` scene), and its periodic steady state
//! under a unipolar sine (the frequency response).
//!
//! Equation of motion, one degree of freedom θ (the SI's constant-curvature
//! arc, Lagrange's equation with T = ½M(θ)θ̇²):
//!
//!   M(θ) θ̈ + ½ M′(θ) θ̇² + ∂U/∂θ(θ, V_c) + Σ q_k = Q_drag(θ, θ̇)
//!
//! U is the scene's static energy, every enabled energy effect at the
//! capacitor voltage V_c. The state is y = (θ, θ̇, q₁, q₂, q₃, V_c); the
//! internal forces q_k evolve only with `viscoelastic`, V_c only with a
//! series resistance in `supply` (else V_c is the drive V_s(t)). Each
//! term comes from its effect's file: M from [`inertia`](crate::model::effects::inertia), Q_drag from
//! [`drag`](crate::model::effects::drag), the Prony spectrum from [`viscoelastic`](crate::model::effects::viscoelastic), the drive and R_s
//! from [`supply`](crate::model::effects::supply); an effect not in the scene is neither evaluated nor
//! counted.
//!
//! Start: the rest state at V = 0 (θ₀, at rest, q = 0, V_c = 0). Along the
//! path the breakdown check (if the scene has `breakdown`) and the static
//! pull-in angle (if it has `stability`) are watched, and the first time
//! each is reached is reported.
//!
//! One job a file: the equation of motion and its integration over a
//! span ([`system`]: [`Dynamics`], [`DynOptions`], [`run_span`]), the time
//! response to a step, sine or square drive ([`response`]), the periodic
//! steady state and the frequency response ([`frequency`]), and the
//! integrators' accuracy table ([`accuracy`]). This file only declares
//! them and re-exports their public items; no child imports it.

pub mod accuracy;
pub mod frequency;
pub mod response;
pub mod system;

pub use accuracy::{accuracy_table, AccuracyJob, AccuracyRow, DYN_TOLS, RK4_FRACTIONS};
pub use frequency::{
    frequency_summary, log_space, unwrap_phase, FreqRow, FreqSummary, PeriodicJob,
};
pub use response::{Response, ResponseJob, RunEnd, Summary, WINDOWS};
pub use system::{run_span, static_theta, DynError, DynOptions, Dynamics, N, RUNAWAY_RAD};
