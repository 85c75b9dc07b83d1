//! Hyperelastic models of the active layer, one file each. Each gives the
//! strain-energy density W as a function of J = I1 − 3 (≥ 0), because in
//! this actuator λ2 = 1 and λ3 = 1/λ1, so
//!
//!   I1 = λ1² + 1 + λ1⁻²,   I2 = λ1⁻² + 1 + λ1² = I1,
//!
//! and every model of (I1, I2) here is a function of J alone. J comes from
//! [`crate::model::kinematics::Kinematics`] in its cancellation-free form
//! (λ1 − 1/λ1)², so W ∝ J stays exact as θ → 0, for θ < 0 (compression,
//! λ1 < 1) as well.
//!
//! The model is chosen with the key `model` (`yeoh`, the SI's, is the
//! default); its constants are the strain effect's settings.

pub mod gent;
pub mod mooney_rivlin;
pub mod neo_hookean;
pub mod yeoh;

/// The hyperelastic models, in the order of the `model` choice.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Hyperelastic {
    Yeoh,
    NeoHookean,
    MooneyRivlin,
    Gent,
}

impl Hyperelastic {
    /// The model's name and its W(I1) as its file gives it (here I2 = I1),
    /// for the teaching panel's Eq. 6.
    pub const fn formula(self) -> (&'static str, &'static str) {
        match self {
            Hyperelastic::Yeoh => ("Yeoh", "W = Σ C_i (I1 − 3)^i"),
            Hyperelastic::NeoHookean => ("neo-Hookean", "W = ½ μ (I1 − 3)"),
            Hyperelastic::MooneyRivlin => (
                "Mooney–Rivlin",
                "W = C10 (I1 − 3) + C01 (I2 − 3) = (C10 + C01)(I1 − 3)",
            ),
            Hyperelastic::Gent => ("Gent", "W = −½ μ J_m ln(1 − (I1 − 3)/J_m)"),
        }
    }
}

impl crate::model::effects::def::Options for Hyperelastic {
    const ALL: &'static [Self] = &[
        Hyperelastic::Yeoh,
        Hyperelastic::NeoHookean,
        Hyperelastic::MooneyRivlin,
        Hyperelastic::Gent,
    ];
    const OPTIONS: &'static [(&'static str, &'static str)] = &[
        ("yeoh", "Yeoh (SI, Eq. 5)"),
        ("neo_hookean", "neo-Hookean"),
        ("mooney_rivlin", "Mooney–Rivlin"),
        ("gent", "Gent"),
    ];
}
