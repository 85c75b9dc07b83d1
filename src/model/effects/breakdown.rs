//! Electrical breakdown of the active layer: a limit, not an energy.
//!
//!   E = V λ1 / h_a0                    true field (the layer thins to h_a0/λ1)
//!   E_b(λ1) = E_b λ1ⁿ                  breakdown field, stiffening with stretch
//!   E / E_b(λ1) = V λ1^(1−n) / (h_a0 E_b)   reaches 1 at breakdown
//!
//! Sources: the stretch law E_b ∝ λⁿ is the form fitted to VHB data by
//! Koh, Zhao & Suo (2011, n = 1.13, after Plante & Dubowsky 2006) and by
//! Huang, Shian, Diebold, Suo & Clarke (Appl. Phys. Lett. 101, 122905,
//! 2012: E_B = 51 h^−0.25 λ^0.63 MV/m, equal-biaxial stretch). The default
//! E_b = 20 V/µm is representative of unstretched millimetre-thick VHB
//! (Kofod et al., J. Intell. Mater. Syst. Struct. 14, 787, 2003, about
//! 20 MV/m for VHB 4910 without prestretch; Smirnov et al., Tech. Phys.
//! 2018, 35–70 kV/mm for VHB 4905 over 0–500 % uniaxial prestretch, quasi-
//! static); n = 0.63 is Huang et al.'s exponent. Both are representative:
//! the literature spreads by a factor of two or more, with rate, electrode
//! and thickness.
//!
//! Assumptions: the field is uniform across the active layer (parallel
//! plates, fringe fields neglected, as Eq. 7); breakdown is a sharp
//! threshold; only λ1 enters (λ2 = 1 by the PET frames). E_b's thickness
//! dependence is not modelled.
//!
//! The limit along the branch (`Model::breakdown_on`) is the lowest V at
//! which the ratio reaches 1. On the branch V²(θ) = s(θ) is explicit, so the
//! search is a 1-D root of
//!
//!   φ(θ) = ½ ln s(θ) + (1 − n) ln λ1(θ) − ln(h_a0 E_b) = 0
//!
//! in θ (log form: φ is then the relative error in V), bracketed by the
//! branch march. The voltage is reported as V_b = h_a0 E_b λ1(θ_b)^(n−1),
//! which for n = 1 is the nominal-field closed form h_a0 E_b exactly.

use num_dual::DualNum;

use super::def::{settings, Check, EffectDef, EnergyFn};
use crate::model::kinematics::Kinematics;
use crate::model::schema::Core;

pub struct Breakdown;

settings! {
    settings {
        /// Breakdown field of the unstretched layer E_b, V/m.
        e_b: "E_b", "Breakdown field, unstretched", "V/µm" * 1e6, Limits,
            range [0.0, true, 10000.0], slider [1.0, 200.0, 0.1], default 20.0;
        /// Stretch exponent n of E_b(λ1) = E_b λ1ⁿ (dimensionless).
        e_b_exp: "E_b_exp", "Breakdown stretch exponent n", "", Limits,
            range [0.0, false, 3.0], slider [0.0, 2.0, 0.01], default 0.63;
    }
    choices {}
}

/// Output key of the per-state check.
pub const RATIO_KEY: &str = "field_over_breakdown";

impl EffectDef for Breakdown {
    const KEY: &'static str = "breakdown";
    const LABEL: &'static str = "Breakdown (E = Vλ1/h_a0 ≤ E_b λ1ⁿ)";
    const CHECK_KEY: &'static str = RATIO_KEY;
    type Input = Input;

    /// A limit on the field, not a term of U.
    fn energy<D: DualNum<f64> + Copy>() -> Option<EnergyFn<Settings, D>> {
        None
    }

    fn check(c: &Core, s: &Settings, k: &Kinematics<f64>, v: f64) -> Option<Check> {
        Some(Check {
            key: RATIO_KEY,
            value: ratio(c, s, k.lambda1, v),
        })
    }
}


/// E / E_b(λ1) at stretch λ1 and voltage v (V).
///
/// Not inlined: inlined into `Model::state`'s loop over the effects, its
/// `powf` (an LLVM intrinsic, free to speculate) was hoisted out of the
/// `breakdown` branch and called for every state of every scene (~3 % of
/// a `dea sweep` row).
#[inline(never)]
pub fn ratio(c: &Core, s: &Settings, lambda1: f64, v: f64) -> f64 {
    v * lambda1.powf(1.0 - s.e_b_exp) / (c.geometry.h_a0 * s.e_b)
}
