//! Physical effects: each one a file with its energy as a function of θ.
//!
//! An effect maps the kinematic state to a [`Term`]: an energy written as
//! `fixed + V²·per_v2`. Electrostatic energy is linear in V² at fixed
//! geometry, so this split is exact for any electrostatic effect and lets
//! the equilibrium solver treat V² as the load parameter.
//!
//! Every effect is generic over the number type, so the same code gives the
//! energy (f64), its slope and curvature in θ (`Dual2_64`) and, for fold
//! location, the third derivative (`Dual3_64`).
//!
//! Adding an effect: write `effects/<name>.rs` with an `energy` function,
//! then add one variant and its three match arms below.

mod bending;
mod electric;
pub use electric::capacitance;
mod strain;

use num_dual::DualNum;
use serde::{Deserialize, Serialize};

use super::kinematics::Kinematics;
use super::params::Design;

/// One effect's energy at θ: U = fixed + V² · per_v2, J (per_v2 in J/V²).
#[derive(Clone, Copy, Debug)]
pub struct Term<D> {
    pub fixed: D,
    pub per_v2: D,
}

impl<D: DualNum<f64> + Copy> Term<D> {
    /// A V-independent energy.
    pub fn fixed(u: D) -> Self {
        Term {
            fixed: u,
            per_v2: D::from(0.0),
        }
    }
    /// An energy proportional to V².
    pub fn per_v2(u: D) -> Self {
        Term {
            fixed: D::from(0.0),
            per_v2: u,
        }
    }
    /// The energy at load s = V², J.
    pub fn at(&self, s: f64) -> D {
        self.fixed + self.per_v2 * s
    }
}

/// The effects the model knows, in the order the SI sums them (Eq. 17).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Effect {
    /// Yeoh strain energy of the active layer (Eq. 5–6).
    Strain,
    /// Electrostatic energy −½CV² (Eq. 7).
    Electric,
    /// Bending energy of the U-shaped passive section (Eq. 8–16).
    Bending,
}

impl Effect {
    /// All effects, in summation order.
    pub const ALL: [Effect; 3] = [Effect::Strain, Effect::Electric, Effect::Bending];

    /// Key in links, JSON and CLI output (`U_<key>_J`).
    pub fn key(self) -> &'static str {
        match self {
            Effect::Strain => "strain",
            Effect::Electric => "electric",
            Effect::Bending => "bending",
        }
    }

    /// Short human label.
    pub fn label(self) -> &'static str {
        match self {
            Effect::Strain => "U_strain (Yeoh, Eq. 6)",
            Effect::Electric => "U_electric (−½CV², Eq. 7)",
            Effect::Bending => "U_bend (½Kθ², Eq. 16)",
        }
    }

    /// Parses a key.
    pub fn from_key(key: &str) -> Option<Effect> {
        Effect::ALL.into_iter().find(|e| e.key() == key)
    }

    /// This effect's energy at the kinematic state `k`.
    pub fn energy<D: DualNum<f64> + Copy>(self, d: &Design, k: &Kinematics<D>) -> Term<D> {
        match self {
            Effect::Strain => strain::energy(d, k),
            Effect::Electric => electric::energy(d, k),
            Effect::Bending => bending::energy(d, k),
        }
    }
}

#[cfg(test)]
mod tests;
