//! Viscoelastic VHB, quasi-linear with a three-term Prony series, for the
//! `dynamics` scene:
//!
//!   F_m(θ) = ∂(U_strain + U_bend)/∂θ              (long-term, the SI's)
//!   q̇_k = β_k F_m′(θ) θ̇ − q_k/τ_k,   q_k(0) = 0,  k = 1, 2, 3
//!   restoring force = F_m + Σ q_k
//!
//! So the static limit is exactly the SI's model, and a sudden change of θ
//! meets the instantaneous stiffness (1 + Σβ_k) F_m′. Keys `beta1`,
//! `tau1_s`, `beta2`, `tau2_s`, `beta3`, `tau3_s`; β = 0 switches a
//! process off.
//!
//! Source: the quasi-linear viscoelastic form (Fung, *Biomechanics*, 1993,
//! §7.6) of a generalised Maxwell solid, F(t) = F_m(θ(t)) +
//! Σ β_k ∫ e^{−(t−s)/τ_k} dF_m(θ(s)), applied to the elastomer's force.
//! The defaults are a representative three-process spectrum of acrylic
//! VHB: relaxation strengths of order one spread over decades from 0.1 s
//! to 100 s, as the multi-process fits of VHB 4905/4910 relaxation report
//! (e.g. Hossain, Vu & Steinmann, *Comput. Mater. Sci.* 59, 2012, for
//! VHB 4910). They are not a fit to the SI's actuator: measure the film
//! and set them.
//!
//! Assumptions: one relaxation spectrum for the strain and bending terms
//! alike; linear in the history of F_m (quasi-linear), so large stretches
//! relax as small ones do; no temperature dependence; the electric term
//! is not viscous.

use num_dual::DualNum;

use super::def::{settings, EffectDef, EnergyFn};

pub struct Viscoelastic;

settings! {
    settings {
        /// Relaxation strength β₁ (dimensionless).
        beta1: "beta1", "Relaxation strength β₁", "", Dynamics,
            range [0.0, false, 100.0], slider [0.0, 3.0, 0.01], default 1.0;
        /// Relaxation time τ₁, s.
        tau1_s: "tau1_s", "Relaxation time τ₁", "s", Dynamics,
            range [0.0, true, 1e6], slider [0.001, 100.0, 0.001], default 0.1;
        /// Relaxation strength β₂.
        beta2: "beta2", "Relaxation strength β₂", "", Dynamics,
            range [0.0, false, 100.0], slider [0.0, 3.0, 0.01], default 0.5;
        /// Relaxation time τ₂, s.
        tau2_s: "tau2_s", "Relaxation time τ₂", "s", Dynamics,
            range [0.0, true, 1e6], slider [0.001, 100.0, 0.001], default 3.0;
        /// Relaxation strength β₃.
        beta3: "beta3", "Relaxation strength β₃", "", Dynamics,
            range [0.0, false, 100.0], slider [0.0, 3.0, 0.01], default 0.3;
        /// Relaxation time τ₃, s.
        tau3_s: "tau3_s", "Relaxation time τ₃", "s", Dynamics,
            range [0.0, true, 1e6], slider [0.001, 100.0, 0.001], default 60.0;
    }
    choices {}
}

/// The (β_k, τ_k in s) of the three processes.
pub fn prony(s: &Settings) -> [(f64, f64); 3] {
    [(s.beta1, s.tau1_s), (s.beta2, s.tau2_s), (s.beta3, s.tau3_s)]
}

impl EffectDef for Viscoelastic {
    const KEY: &'static str = "viscoelastic";
    const LABEL: &'static str = "Viscoelastic VHB (Prony series, 3 processes)";
    type Input = Input;

    /// A relaxation of the elastomer force in time, not a term of the static U.
    fn energy<D: DualNum<f64> + Copy>() -> Option<EnergyFn<Settings, D>> {
        None
    }
}
