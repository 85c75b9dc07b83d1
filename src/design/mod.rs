//! Design tools on top of the analyses: the inverse problem
//! ([`inverse`]), sensitivities ([`sensitivity`]), fitting to measured
//! data ([`fit`]), the optimiser ([`optimize`]), the design map and its
//! limit boundaries ([`map`], [`boundary`]), parameter sweeps
//! ([`param_sweep`]) and Table 1 ([`table1`]). Imports `crate::analysis`,
//! `crate::model` and `crate::numerics` only.

pub mod boundary;
pub mod fit;
pub mod inverse;
pub mod map;
pub mod map_run;
pub mod optimize;
pub mod param_sweep;
pub mod sensitivity;
pub mod table1;
