//! Design tools on the page: the voltage for
//! a target θ or tip displacement ([`Model::inverse`]), marked on the θ–V
//! chart; the tornado chart of ∂ln θ/∂ln p ([`Model::sensitivities`]);
//! the first-order ±σ band on the θ–V curve
//! ([`Model::uncertainty_band`]); and the SI's Table 1 beside this
//! design's θ at its limit voltage.
//!
//! What each costs, and when it runs: the targets and the band depend on
//! the design, not on V (the model holds no voltage), so dragging V
//! recomputes neither; the band runs only while its checkbox is on. The
//! tornado is at the current state, so it follows V, and runs only while
//! its section is open; Table 1 runs once per design while its section is
//! open. `data-computes` on each says how often it ran (tests).
//!
//! The shared state is in [`state`] (in context: the θ–V chart's overlay,
//! [`overlay`], reads the targets and the band), the panel's tools in
//! [`panel`], the target fields in [`targets`].
//!
//! [`Model::inverse`]: crate::model::Model::inverse
//! [`Model::sensitivities`]: crate::model::Model::sensitivities
//! [`Model::uncertainty_band`]: crate::model::Model::uncertainty_band

mod overlay;
mod panel;
mod state;
mod targets;

pub use overlay::ThetaVToolsOverlay;
pub use panel::ToolsPanel;
pub use state::{provide, Tools};
