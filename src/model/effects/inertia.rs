//! Inertia of the actuator and of the water it carries, for the
//! `dynamics` scene:
//!
//!   T = ½ M(θ) θ̇²,   M(θ) = ∫₀ᴸ [m′ (a² + b²) + m_a′ a²] ds
//!   m′ = ρ_e A_e + ρ_w A_w + ρ_opp A_opp        (structural line mass)
//!   m_a′ = C_a ρ_f π B²/4,  B = w_c0 + 2 w_m0   (added mass, normal motion)
//!
//! with a, b the normal and tangential θ-velocity of the arc
//! ([`crate::model::motion`]) and L = l_opp.
//!
//! Source: the arc kinematics of Supplementary Note 1 (Eq. 1–4); the areas
//! and densities are exactly the weight effect's ([`super::weight`]): the
//! chamber water moves with the actuator. The added mass per unit length
//! of a flat plate of width B moving normal to itself in an ideal fluid is
//! ρ_f π B²/4 (potential flow: Newman, *Marine Hydrodynamics*, 1977, §4.13,
//! Table 4.2; Blevins, *Formulas for Dynamics*, Table 14-2), applied strip
//! by strip. ρ_f is the `medium`'s density (water 997, air 1.204 kg/m³).
//!
//! Assumptions: the film keeps the SI's constant-curvature shape in motion
//! (one mode; its natural frequency is the Rayleigh estimate of that shape,
//! for a uniform cantilever 27 % above the first bending mode); strip
//! theory (B small against L, no end effects); the tangential motion of
//! the film carries no fluid; rotary inertia of the section is neglected.
//! C_a (key `C_a`, default 1) scales the potential-flow value, e.g. for
//! confinement or a finite aspect ratio.

use num_dual::DualNum;

use super::def::{settings, EffectDef, EnergyFn};
use super::weight::{self, areas, RHO_WATER};
use crate::model::motion::integrals;
use crate::model::schema::Core;

pub struct Inertia;

settings! {
    settings {
        /// Added-mass coefficient (dimensionless).
        // Potential flow about a flat plate: C_a = 1.
        c_a: "C_a", "Added-mass coefficient", "", Dynamics,
            range [0.0, false, 10.0], slider [0.0, 3.0, 0.01], default 1.0;
    }
    choices {}
}

/// Structural line mass m′ and added line mass m_a′, kg/m, from the
/// weight effect's densities and medium `w` and the added-mass
/// coefficient in `s`.
pub fn line_masses(c: &Core, w: &weight::Settings, s: &Settings) -> (f64, f64) {
    let (a_e, a_w, a_opp) = areas(c, w);
    let m = w.rho_e * a_e + RHO_WATER * a_w + w.rho_opp * a_opp;
    let g = &c.geometry;
    let b = g.w_c0 + 2.0 * g.w_m0;
    let m_a = s.c_a * w.medium.density() * std::f64::consts::PI * b * b / 4.0;
    (m, m_a)
}

/// M(θ), kg·m² (generic: a dual θ gives M′ too).
pub fn mass<D: DualNum<f64> + Copy>(c: &Core, w: &weight::Settings, s: &Settings, theta: D) -> D {
    let (m, m_a) = line_masses(c, w, s);
    let q = integrals(c.geometry.l_opp, theta, false);
    (q.a2 + q.b2) * m + q.a2 * m_a
}

/// Added mass over structural mass at θ: ∫m_a′a² / ∫m′(a² + b²).
pub fn added_mass_ratio(c: &Core, w: &weight::Settings, s: &Settings, theta: f64) -> f64 {
    let (m, m_a) = line_masses(c, w, s);
    let q = integrals(c.geometry.l_opp, theta, false);
    m_a * q.a2 / (m * (q.a2 + q.b2))
}

impl EffectDef for Inertia {
    const KEY: &'static str = "inertia";
    const LABEL: &'static str = "Inertia (½M(θ)θ̇², with water's added mass)";
    type Input = Input;

    /// Kinetic energy of the motion, used by the dynamics, not a term of the static U.
    fn energy<D: DualNum<f64> + Copy>() -> Option<EnergyFn<Settings, D>> {
        None
    }
}
