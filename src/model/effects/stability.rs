//! Stability: the fold structure of the equilibrium curve — pull-in,
//! snap-through, release and return. An analysis, not an energy: this file
//! registers the effect (its key and label); the analysis is
//! [`crate::analysis::stability`].

use super::def::EffectDef;

pub struct Stability;

impl EffectDef for Stability {
    const KEY: &'static str = "stability";
    const LABEL: &'static str = "Stability (folds of V²(θ): pull-in, snap, release)";
}
