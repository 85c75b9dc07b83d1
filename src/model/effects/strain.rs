//! Strain energy of the active layer (Eq. 5–6), for the chosen
//! hyperelastic model (key `model`; see [`super::hyperelastic`]):
//!
//!   U_strain = l_0 w_c0 h_a0 · W(I1 − 3),   J
//!
//! Source: Supplementary Note 1, Eq. 5–6 (Yeoh, with Table 2's constants
//! for VHB 4905, the default). Assumptions: only the active domain
//! (chamber length × chamber width × h_a0) stores strain energy;
//! incompressible, λ2 = 1, so I2 = I1. I1 − 3 comes from [`Kinematics`]
//! in its cancellation-free form, so U_strain ∝ θ² stays exact as θ → 0.
//! Gent bounds θ short of its locking stretch, on both sides.

use num_dual::DualNum;

use super::def::{settings, EffectDef, EnergyFn, Term};
use super::hyperelastic::{gent, mooney_rivlin, neo_hookean, yeoh, Hyperelastic};
use crate::model::kinematics::{theta_at_compression, theta_at_stretch};
use crate::model::schema::{field_spec, Core, ParamSpec};

pub struct Strain;

const YEOH: Option<(&str, &[&str])> = Some(("model", &["yeoh"]));

settings! {
    settings {
        /// Shear modulus μ of the neo-Hookean and Gent models, Pa.
        // 2·C1 of Table 2: the neo-Hookean with the SI's small-strain
        // stiffness.
        mu: "mu", "Shear modulus μ", "MPa" * 1e6, Material,
            range [0.0, false, 100.0], slider [0.0, 1.0, 0.0001], default 0.02814,
            when "model" in ["neo_hookean", "gent"];
        /// Mooney–Rivlin C10, Pa.
        c10: "c10", "Mooney–Rivlin C10", "MPa" * 1e6, Material,
            range [0.0, false, 100.0], slider [0.0, 0.5, 0.0001], default 0.01407,
            when "model" in ["mooney_rivlin"];
        /// Mooney–Rivlin C01, Pa.
        c01: "c01", "Mooney–Rivlin C01", "MPa" * 1e6, Material,
            range [0.0, false, 100.0], slider [0.0, 0.5, 0.0001], default 0.0,
            when "model" in ["mooney_rivlin"];
        /// Gent's locking J_m (dimensionless).
        jm: "Jm", "Gent locking J_m", "", Material,
            range [0.0, true, 1.0e6], slider [1.0, 200.0, 0.1], default 100.0,
            when "model" in ["gent"];
    }
    choices {
        /// The hyperelastic model.
        model: Hyperelastic = "model", "Hyperelastic model", default Yeoh;
    }
}

impl EffectDef for Strain {
    const KEY: &'static str = "strain";
    const LABEL: &'static str = "U_strain (hyperelastic, Eq. 6)";
    const LEGEND: &'static str = "ΔU_strain";
    const CORE_SETTINGS: &'static [ParamSpec] = &[
        ParamSpec {
            when: YEOH,
            ..field_spec!(
                "c1", C1, "Yeoh C1", "MPa", Material, 0.0, false, 100.0, 0.0, 0.1, 0.00001
            )
        },
        ParamSpec {
            when: YEOH,
            ..field_spec!(
                "c2", C2, "Yeoh C2", "MPa", Material, -100.0, false, 100.0, -0.002, 0.002, 0.000001
            )
        },
        ParamSpec {
            when: YEOH,
            ..field_spec!(
                "c3", C3, "Yeoh C3", "MPa", Material, -100.0, false, 100.0, -0.00005, 0.00005,
                0.0000001
            )
        },
    ];

    type Input = Input;

    fn energy<D: DualNum<f64> + Copy>() -> Option<EnergyFn<Settings, D>> {
        Some(|c, s, k| {
            let g = &c.geometry;
            let volume = g.l0() * g.w_c0 * g.h_a0;
            let j = k.i1_minus_3;
            let w = match s.model {
                Hyperelastic::Yeoh => yeoh::w(c.yeoh, j),
                Hyperelastic::NeoHookean => neo_hookean::w(s.mu, j),
                Hyperelastic::MooneyRivlin => mooney_rivlin::w(s.c10, s.c01, j),
                Hyperelastic::Gent => gent::w(s.mu, s.jm, j),
            };
            Term::fixed(w * volume)
        })
    }

    fn theta_max(c: &Core, s: &Settings) -> f64 {
        match s.model {
            Hyperelastic::Gent => theta_at_stretch(&c.geometry, gent::locking_stretches(s.jm).0),
            _ => f64::INFINITY,
        }
    }

    fn theta_min(c: &Core, s: &Settings) -> f64 {
        match s.model {
            // On the root the kinematics follow: a λ− below the arc's
            // end is never reached, and the arc's end bounds θ instead.
            Hyperelastic::Gent => {
                theta_at_compression(&c.geometry, gent::locking_stretches(s.jm).1).theta
            }
            _ => f64::NEG_INFINITY,
        }
    }
}
