//! The actuator model of Supplementary Note 1, in SI units.
//!
//! Start here: [`Params`] (user units, validated) → [`Design`] (SI) +
//! [`Scene`] (enabled effects) → [`Model`], whose [`Model::solve`] follows
//! the equilibrium branch and whose [`Model::sweep`] traces it in V.
//! Knows nothing of any UI.

pub mod effects;
pub mod energy;
pub mod equilibrium;
pub mod kinematics;
pub mod params;
pub mod scene;
pub mod section;

pub use effects::Effect;
pub use energy::Model;
pub use equilibrium::{BranchEnd, Solution, State, Sweep};
pub use params::{BendLength, Design, ParamError, Params};
pub use scene::Scene;

impl Params {
    /// Validates and builds the model for `scene`.
    pub fn model(&self, scene: Scene) -> Result<Model, ParamError> {
        Ok(Model::new(self.validate()?, scene))
    }
}
