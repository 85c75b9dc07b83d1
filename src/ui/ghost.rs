//! Ghost curves: when an effect is switched off, the charts keep a faded
//! copy of the curves with it on, so each term's contribution is the gap
//! between the two. The ghost is the scene before the switch-off; its
//! curves are memos of the design like the live ones, so they stay right
//! while V or any parameter moves. Switching the effect back on (or any
//! scene that is not a strict subset of the ghost's) removes the ghost.
//!
//! The same machinery draws the design pinned as A in an A/B comparison
//! ([`super::compare`]): [`second_curves`] derives a second design's θ–V
//! and energy curves on the live chart's grids, for the ghost (the live
//! design in the ghost's scene) and for A (A's design, scene and V).

use leptos::prelude::*;

use crate::ui::erased::{effect, memo};

use super::scene_charts::{scene_shows, Chart};
use super::state::{Accuracy, Derived, Design, Effects, PinnedDesign, SweepPoints, VMax};
use crate::analysis::curves::{
    energy_curves, force_curve, free_angle_rad, theta_v_curve, EnergyCurves, ForceCurve,
    ThetaVCurve,
};
use crate::analysis::Solution;
use crate::model::{Effect as PhysEffect, Model, Scene};
use crate::plot::shape::Shape;

/// The scene the ghost curves are drawn for (None: no ghost), in context.
#[derive(Clone, Copy)]
pub struct Ghost(pub RwSignal<Option<Scene>>);

/// Whether `small` has fewer effects than `big` and none that `big` lacks.
/// (Compared by effects only: a scene's name may differ for the same set.)
pub fn strict_subset(small: &Scene, big: &Scene) -> bool {
    let fewer = PhysEffect::ALL.iter().any(|&e| big.has(e) && !small.has(e));
    fewer && PhysEffect::ALL.iter().all(|&e| !small.has(e) || big.has(e))
}

impl Ghost {
    /// Called before the scene changes from `before` to `after`: an effect
    /// switched off keeps (or, if there was none, starts) a ghost of the
    /// fuller scene.
    pub fn on_scene_change(&self, before: Scene, after: Scene) {
        let keep = self.0.get_untracked().filter(|g| strict_subset(&after, g));
        let next = match keep {
            Some(g) => Some(g),
            None if strict_subset(&after, &before) => Some(before),
            None => None,
        };
        if self.0.get_untracked() != next {
            self.0.set(next);
        }
    }
}

/// The ghost's curves, derived like the live ones.
#[derive(Clone, Copy)]
pub struct GhostCurves {
    pub theta_v: Memo<Option<ThetaVCurve>>,
    pub energy: Memo<Option<EnergyCurves>>,
}

/// Puts the ghost and its curves in context. Any scene change that
/// leaves the current scene no strict subset of the ghost's clears it
/// (Reset, a link, an import, effects switched back on).
pub fn provide(derived: Derived) -> Ghost {
    let ghost = Ghost(RwSignal::new(None));
    provide_context(ghost);
    let Effects(scene) = expect_context::<Effects>();
    effect(move |_| {
        let s = scene.get();
        if let Some(g) = ghost.0.get_untracked() {
            if !strict_subset(&s, &g) {
                ghost.0.set(None);
            }
        }
    });
    let Design(design) = expect_context::<Design>();
    let ghost_model = memo(move |_| {
        let g = ghost.0.get()?;
        design.with(|p| p.model(g).ok())
    });
    let v = memo(move |_| design.with(|p| p.v_kv));
    let (theta_v, energy) = second_curves(derived, ghost_model, v, None);
    provide_context(GhostCurves { theta_v, energy });
    provide_pinned(derived);
    ghost
}

/// θ–V and energy curves of a second `model` at voltage `v_kv`, derived
/// like the live ones: the θ–V curve over the live chart's V range and
/// points, the energy on the live chart's θ grid (so the two line up
/// sample by sample), with the equilibrium `theta` marked if given.
fn second_curves(
    derived: Derived,
    model: Memo<Option<Model>>,
    v_kv: Memo<f64>,
    theta: Option<Memo<Option<f64>>>,
) -> (Memo<Option<ThetaVCurve>>, Memo<Option<EnergyCurves>>) {
    let Accuracy(acc) = expect_context::<Accuracy>();
    let VMax(v_max) = expect_context::<VMax>();
    let SweepPoints(npts) = expect_context::<SweepPoints>();
    let theta_v = memo(move |_| {
        let m = model.get()?;
        Some(theta_v_curve(&m, v_max.get(), npts.get(), &acc.get()))
    });
    let energy = memo(move |_| {
        let m = model.get()?;
        let v = v_kv.get();
        let at = theta.and_then(|t| t.get());
        derived.energy.with(|e| {
            let e = e.as_ref()?;
            let hi = e.value.curves.theta_deg.last()?.to_radians();
            Some(energy_curves(&m, v, hi, e.value.curves.theta_deg.len(), at))
        })
    });
    (theta_v, energy)
}

/// The pinned design's (A's) model, equilibrium and curves, in context;
/// each None while nothing is pinned (or A's design is invalid).
#[derive(Clone, Copy)]
pub struct PinnedCurves {
    pub model: Memo<Option<Model>>,
    /// A's own voltage, kV.
    pub v_kv: Memo<f64>,
    pub solution: Memo<Option<Solution>>,
    pub theta_v: Memo<Option<ThetaVCurve>>,
    pub energy: Memo<Option<EnergyCurves>>,
    pub shape: Memo<Option<Shape>>,
    /// A's work curve at A's V (when both scenes have the tip load).
    pub force: Memo<Option<ForceCurve>>,
}

fn provide_pinned(derived: Derived) {
    let PinnedDesign(pinned) = expect_context::<PinnedDesign>();
    let Accuracy(acc) = expect_context::<Accuracy>();
    let model = memo(move |_| pinned.with(|p| p.as_ref()?.params.model(p.as_ref()?.scene).ok()));
    let v_kv = memo(move |_| pinned.with(|p| p.as_ref().map_or(0.0, |p| p.params.v_kv)));
    let solution = memo(move |_| Some(model.get()?.solve(v_kv.get(), &acc.get())));
    let theta = memo(move |_| solution.with(|s| s.as_ref()?.state().map(|st| st.theta_rad)));
    let (theta_v, energy) = second_curves(derived, model, v_kv, Some(theta));
    let shape = memo(move |_| {
        let g = model.get()?.design.geometry;
        solution.with(|s| {
            let (t, l) = s.as_ref()?.drawn_at(&g);
            Some(Shape::new(&g, t, l))
        })
    });
    let Effects(live_scene) = expect_context::<Effects>();
    let force = memo(move |_| {
        if !live_scene.with(|s| scene_shows(s, Chart::Force)) {
            return None;
        }
        let m = model.get()?;
        if !m.scene.has(PhysEffect::TipLoad) {
            return None;
        }
        let (v, opts) = (v_kv.get(), acc.get());
        let blocked = m.blocked_force(v).filter(|f| f.is_finite())?;
        let (free, f_tip) = pinned.with(|p| {
            let p = p.as_ref()?;
            let free = free_angle_rad(&p.params, p.scene, v, &opts);
            Some((free, p.params.effects.tip_load.f_tip))
        })?;
        let now = theta.get();
        Some(force_curve(&m, v, blocked, free, now, f_tip))
    });
    provide_context(PinnedCurves {
        model,
        v_kv,
        solution,
        theta_v,
        energy,
        shape,
        force,
    });
}
