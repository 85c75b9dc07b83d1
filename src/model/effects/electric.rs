//! Electrostatic energy of the active layer (Eq. 7).
//!
//!   U_electric = −½ C V²,   C = ε0 ε_r l w_c / h_a = ε0 ε_r l_0 w_c0 λ1² / h_a0
//!
//! Source: Supplementary Note 1, Eq. 7; ε_r and ε0 from Table 2.
//! Assumptions: a parallel-plate capacitor over the active domain, fringe
//! fields neglected; λ2 = 1, λ3 = 1/λ1. The sign is negative because the
//! source does work on the actuator. The term is returned per V² (see
//! [`Term`]).

use num_dual::DualNum;

use super::def::{EffectDef, EnergyFn, NoSettings, Term};
use crate::model::kinematics::Kinematics;
use crate::model::schema::{field_spec, Core, ParamSpec, EPS0};

pub struct Electric;

/// Capacitance C(θ), F.
pub fn capacitance<D: DualNum<f64> + Copy>(d: &Core, k: &Kinematics<D>) -> D {
    let g = &d.geometry;
    k.lambda1_sq() * (EPS0 * d.eps_r * g.l0() * g.w_c0 / g.h_a0)
}

impl EffectDef for Electric {
    const KEY: &'static str = "electric";
    const LABEL: &'static str = "U_electric (−½CV², Eq. 7)";
    const LEGEND: &'static str = "ΔU_electric";
    const CORE_SETTINGS: &'static [ParamSpec] = &[field_spec!(
        "eps_r",
        EpsR,
        "Relative permittivity",
        "",
        Material,
        1.0,
        false,
        100.0,
        1.0,
        10.0,
        0.01
    )];

    type Input = NoSettings;

    fn energy<D: DualNum<f64> + Copy>() -> Option<EnergyFn<NoSettings, D>> {
        Some(|c, _, k| Term::per_v2(capacitance(c, k) * -0.5))
    }
}
