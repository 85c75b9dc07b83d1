//! Underwater DEA designer: the model of an underwater dielectric elastomer
//! bending actuator (OPP film, VHB layers, water chamber, PET frames) and a
//! bracketed 1-D solver. The web UI and the `dea` CLI are thin layers on top.
//!
//! Layers, imports running one way (docs/architecture.md; tests/layers.rs
//! checks it): [`numerics`] ← [`model`] ← [`analysis`] ← [`design`] ←
//! {[`plot`], [`share`], [`export`]} ← `ui`, the binaries. [`decimal`],
//! [`frames`] and [`parallel`] import nothing of the crate.

pub mod analysis;
pub mod decimal;
pub mod design;
pub mod export;
pub mod frames;
pub mod model;
pub mod numerics;
pub mod parallel;
pub mod plot;
pub mod share;
#[cfg(target_arch = "wasm32")]
pub mod ui;
