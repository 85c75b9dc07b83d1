//! The signals the map panel's parts share.

use leptos::prelude::*;

use super::engine::AxisSel;
use crate::design::map::MapOut;

/// An optimisation's result as shown.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct OptView {
    pub(super) keys: [&'static str; 2],
    /// The map's ranges it was searched within, and the keys whose
    /// optimum is at an end of them ("h_p0 at its lower end").
    pub(super) ranges: [(f64, f64); 2],
    pub(super) edges: Vec<String>,
    pub(super) values: [f64; 2],
    pub(super) theta_deg: f64,
    pub(super) limit_kv: f64,
    pub(super) by: &'static str,
    pub(super) iterations: u32,
    pub(super) status: &'static str,
    /// The optimiser's work (its slices added up) and wall time, ms.
    pub(super) ms: f64,
    pub(super) wall_ms: f64,
    pub(super) path: Vec<(f64, f64)>,
}

/// What the panel's parts share: the axes, the output and the grid (as
/// the link carries them), the optimiser's path and result, and the
/// state of the range fields.
#[derive(Clone, Copy)]
pub(super) struct MapSel {
    pub(super) x: RwSignal<AxisSel>,
    pub(super) y: RwSignal<AxisSel>,
    pub(super) out: RwSignal<MapOut>,
    pub(super) n: RwSignal<usize>,
    /// The optimiser's path, drawn on the map.
    pub(super) path: RwSignal<Vec<(f64, f64)>>,
    pub(super) optimum: RwSignal<Option<Result<OptView, String>>>,
    /// The axes' ranges typed by the user or given by a link (kept when
    /// the map is opened again) rather than set around a design.
    pub(super) custom: RwSignal<bool>,
    /// A range field's complaint: (its test id, the message).
    pub(super) range_error: RwSignal<Option<(&'static str, String)>>,
    /// Whether the panel is open.
    pub(super) open: RwSignal<bool>,
}
