//! Which charts the page shows for a scene: the view's choice, kept out
//! of the model (a scene there is its effects only). A leaf of `ui/`:
//! the memos (`state.rs`, `ghost.rs`) and the page (`mod.rs`,
//! `scenes.rs`) read it.

use crate::model::scene::SceneKind;
use crate::model::Scene;

/// A chart the page can show.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Chart {
    /// θ against V along the branch.
    ThetaV,
    /// The energy terms against θ at the current V.
    Energy,
    /// The actuator drawn to scale.
    Shape,
    /// Tip force against θ at the current V: the work curve.
    Force,
    /// θ–V curves of every material preset at the current geometry.
    MaterialsOverlay,
}

/// The charts the page shows for a kind of scene (a custom scene shows
/// the three of the SI's, whatever its effects).
pub fn charts(kind: SceneKind) -> &'static [Chart] {
    const ALL: &[Chart] = &[Chart::ThetaV, Chart::Energy, Chart::Shape];
    match kind {
        SceneKind::Si | SceneKind::Limits | SceneKind::Custom | SceneKind::Dynamics => ALL,
        SceneKind::Gripper => &[Chart::ThetaV, Chart::Force, Chart::Energy, Chart::Shape],
        SceneKind::Materials => &[
            Chart::ThetaV,
            Chart::MaterialsOverlay,
            Chart::Energy,
            Chart::Shape,
        ],
    }
}

/// Whether the page shows `chart` for `scene`.
pub fn scene_shows(scene: &Scene, chart: Chart) -> bool {
    charts(scene.kind()).contains(&chart)
}
