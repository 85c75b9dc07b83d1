//! Bending energy of the passive U-section (Eq. 16).
//!
//!   U_bend = ½ K θ²,   K = Y I_U / L
//!
//! Source: Supplementary Note 1, Eq. 8–16; Y from Table 2. Assumptions:
//! I_U from Eq. 15 with the water in the chamber counted as elastomer (as
//! in the SI); L the deformed length l(θ) ([`BendLength::Deformed`], as
//! printed) or the film length l_opp ([`BendLength::Opp`]).

use num_dual::DualNum;

use super::def::{EffectDef, EnergyFn, NoSettings, Term};
use crate::model::schema::{field_spec, BendLength, Core, ParamSpec};

pub struct Bending;

impl Bending {
    /// The bending length L (m) and stiffness K = Y I_U / L (N·m/rad) of
    /// design `d` at deformed length `l_m` (m): what Eq. 16 multiplies by
    /// ½θ², for readers that show it (the teaching panel).
    pub fn stiffness(d: &Core, l_m: f64) -> (f64, f64) {
        let len = match d.bend_len {
            BendLength::Deformed => l_m,
            BendLength::Opp => d.geometry.l_opp,
        };
        (d.y * d.section.inertia_u / len, len)
    }
}

impl EffectDef for Bending {
    const KEY: &'static str = "bending";
    const LABEL: &'static str = "U_bend (½Kθ², Eq. 16)";
    const LEGEND: &'static str = "ΔU_bend";
    const CORE_SETTINGS: &'static [ParamSpec] = &[field_spec!(
        "Y",
        Y,
        "Young's modulus",
        "MPa",
        Material,
        0.0,
        false,
        1000.0,
        0.0,
        2.0,
        0.001
    )];

    type Input = NoSettings;

    fn energy<D: DualNum<f64> + Copy>() -> Option<EnergyFn<NoSettings, D>> {
        Some(|d, _, k| {
            let yi = d.y * d.section.inertia_u;
            let theta_sq = k.theta * k.theta;
            let u = match d.bend_len {
                BendLength::Deformed => theta_sq / k.l * (0.5 * yi),
                BendLength::Opp => theta_sq * (0.5 * yi / d.geometry.l_opp),
            };
            Term::fixed(u)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::kinematics::Kinematics;
    use crate::model::Params;

    #[test]
    fn the_stiffness_times_half_theta_squared_is_the_energy() {
        // K from `stiffness` against the energy function itself, both
        // bending lengths: ½Kθ² equals U_bend to rounding (a few ulps of
        // the product, 1e-14 relative).
        for bend_len in [BendLength::Deformed, BendLength::Opp] {
            let mut d = Params::default().validate().unwrap();
            d.bend_len = bend_len;
            let theta = 0.9;
            let k = Kinematics::at(&d.geometry, theta);
            let u = (Bending::energy::<f64>().unwrap())(&d, &NoSettings, &k).fixed;
            let (big_k, _) = Bending::stiffness(&d, k.l);
            let half = 0.5 * big_k * theta * theta;
            assert!((half / u - 1.0).abs() < 1e-14, "{bend_len:?}: {half} vs {u}");
        }
    }
}
