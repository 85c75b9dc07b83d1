//! The tools' shared state: the targets, their voltages and the ±σ band,
//! and how often each computation ran (`data-computes`, tests).

use leptos::prelude::*;

use crate::ui::erased::memo;

use crate::design::inverse::{Inverse, Target};
use crate::ui::state::{now_ms, Accuracy, Derived, DesignNoV, Timed, VMax};

/// Voltages on the band: enough for a smooth outline (σ varies slowly
/// except near the fold), few enough to stay a one-off cost.
const BAND_POINTS: usize = 61;

/// The tools' shared state, in context (the θ–V chart's overlay reads the
/// targets and the band).
#[derive(Clone, Copy)]
pub struct Tools {
    /// Target angle, deg (None: no target).
    pub theta_target: RwSignal<Option<f64>>,
    /// Target tip displacement, mm.
    pub tip_target: RwSignal<Option<f64>>,
    /// Whether the ±σ band is shown (and computed).
    pub band_on: RwSignal<bool>,
    /// The voltage for each target (None without a target or a model).
    pub theta_inverse: Memo<Option<Inverse>>,
    pub tip_inverse: Memo<Option<Inverse>>,
    /// (V kV, θ deg, σ_θ deg) along the branch, while shown.
    pub band: Memo<Option<Timed<Band>>>,
}

/// The ±σ band: (V kV, θ deg, σ_θ deg) along the branch.
pub type Band = Vec<(f64, f64, f64)>;

/// Band computations since the page loaded (`data-computes`).
pub(super) static BANDS: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);
/// Tornado and Table 1 computations since the page loaded.
pub(super) static TORNADOS: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);
pub(super) static TABLE1S: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);

pub(super) fn count(c: &std::sync::atomic::AtomicU32) -> String {
    c.load(std::sync::atomic::Ordering::Relaxed).to_string()
}

pub(super) fn bump(c: &std::sync::atomic::AtomicU32) {
    c.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
}

/// Builds the tools' state and puts it in context (call once in `App`).
pub fn provide(d: Derived) {
    let Accuracy(acc) = expect_context::<Accuracy>();
    let VMax(v_max) = expect_context::<VMax>();
    let theta_target = RwSignal::new(None::<f64>);
    let tip_target = RwSignal::new(None::<f64>);
    let band_on = RwSignal::new(false);
    let inverse = move |t: Option<Target>| {
        let t = t?;
        let opts = acc.get();
        d.model
            .with(|m| m.as_ref().ok().map(|m| m.inverse(t, &opts)))
    };
    let theta_inverse = memo(move |_| inverse(theta_target.get().map(Target::ThetaDeg)));
    let tip_inverse = memo(move |_| inverse(tip_target.get().map(Target::TipMm)));
    // The design without V: the band depends on this, never on V.
    let DesignNoV(design_no_v) = expect_context::<DesignNoV>();
    let band = memo(move |_| {
        if !band_on.get() {
            return None;
        }
        let opts = acc.get();
        let top = v_max.get();
        let m = d.model.get().ok()?;
        bump(&BANDS);
        let t0 = now_ms();
        let value = design_no_v.with(|p| m.uncertainty_band(p, top, BAND_POINTS, &opts));
        Some(Timed {
            value,
            ms: now_ms() - t0,
        })
    });
    provide_context(Tools {
        theta_target,
        tip_target,
        band_on,
        theta_inverse,
        tip_inverse,
        band,
    });
}
