//! The actuator model of Supplementary Note 1, in SI units.
//!
//! Start here: [`Params`] (user units, validated) → [`Design`] (SI) +
//! [`Scene`] (enabled effects) → [`Model`], whose [`Model::solve`] finds
//! the equilibrium at a voltage, whose [`Model::sweep`] traces the branch
//! in V and whose [`Model::limits`] finds what limits the design. V is the
//! load the model is solved at, never part of it. Knows nothing of any UI.

pub mod accuracy;
pub mod boundary;
pub mod dd;
pub mod effects;
pub mod energy;
pub mod equilibrium;
pub mod fit;
pub mod inverse;
pub mod kinematics;
pub mod limits;
pub mod map;
pub mod materials;
pub mod optimize;
pub mod param_sweep;
pub mod params;
pub mod reference;
pub mod scene;
pub mod section;
pub mod sensitivity;
pub mod stream;
pub mod table1;

pub use effects::Effect;
pub use energy::Model;
pub use equilibrium::{BranchEnd, Fill, Solution, State, Sweep};
pub use limits::{LimitedBy, Limits};
pub use params::{BendLength, Design, ParamError, Params};
pub use scene::{Scene, SceneKind};
pub use stream::{Grid, SweepCost};

impl Params {
    /// Validates and builds the model for `scene` (without V: solve it at
    /// `self.v_kv`).
    pub fn model(&self, scene: Scene) -> Result<Model, ParamError> {
        Ok(Model::new(self.validate()?, scene))
    }
}
