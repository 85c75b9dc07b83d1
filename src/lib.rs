//! Underwater DEA designer: the model of an underwater dielectric elastomer
//! bending actuator (OPP film, VHB layers, water chamber, PET frames) and a
//! bracketed 1-D solver. The web UI and the `dea` CLI are thin layers on top.

pub mod decimal;
pub mod export;
pub mod frames;
pub mod model;
pub mod parallel;
pub mod plot;
pub mod share;
pub mod solver;
#[cfg(target_arch = "wasm32")]
pub mod ui;
