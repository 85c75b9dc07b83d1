//! Stability: the fold structure of the equilibrium curve — pull-in,
//! snap-through, release and return. An analysis, not an energy: this file
//! registers the effect (its key and label); the analysis is
//! [`crate::analysis::stability`].

use num_dual::DualNum;

use super::def::{EffectDef, EnergyFn, NoSettings};

pub struct Stability;

impl EffectDef for Stability {
    const KEY: &'static str = "stability";
    const LABEL: &'static str = "Stability (folds of V²(θ): pull-in, snap, release)";

    type Input = NoSettings;

    /// An analysis of the branch, not a term of U.
    fn energy<D: DualNum<f64> + Copy>() -> Option<EnergyFn<NoSettings, D>> {
        None
    }
}
