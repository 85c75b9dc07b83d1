//! Shared state, in context: what the user edits (signals, each wrapped in
//! a newtype that says what it is) and what is derived from it (memos).
//! Nothing derived is stored or synchronised by hand.

use leptos::prelude::*;

use crate::model::kinematics::Kinematics;
use crate::model::{Model, Params, Scene, Solution};
use crate::plot::energy::EnergyCurves;
use crate::plot::shape::Shape;
use crate::plot::theta_v::ThetaCurve;
use crate::solver::Options;

/// The design being edited, in user units (kV, mm, MPa).
#[derive(Clone, Copy)]
pub struct Design(pub RwSignal<Params>);

/// Which physical effects are simulated.
#[derive(Clone, Copy)]
pub struct Effects(pub RwSignal<Scene>);

/// Solver options: tolerance and method (the accuracy panel).
#[derive(Clone, Copy)]
pub struct Accuracy(pub RwSignal<Options>);

/// Right end of the θ–V chart's voltage axis, kV.
#[derive(Clone, Copy)]
pub struct VMax(pub RwSignal<f64>);

/// Bumped when the window is resized: charts re-measure their canvas.
#[derive(Clone, Copy)]
pub struct Viewport(pub RwSignal<u32>);

/// Default right end of the θ–V chart, kV.
pub const V_MAX_DEFAULT: f64 = 25.0;
/// Voltages on the θ–V curve (plus up to 24 closing in on a fold).
pub const CURVE_STEPS: usize = 301;
/// θ samples on the energy chart.
pub const ENERGY_SAMPLES: usize = 401;

/// A value with the wall time it took to compute, ms.
#[derive(Clone, Debug, PartialEq)]
pub struct Timed<T> {
    pub value: T,
    pub ms: f64,
}

/// Milliseconds from the page's clock (`performance.now()`).
pub fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map(|p| p.now())
        .unwrap_or(0.0)
}

/// Everything derived from the design, the scene and the solver options.
#[derive(Clone, Copy)]
pub struct Derived {
    /// The validated model (an error names the offending key).
    pub model: Memo<Result<Model, String>>,
    /// The equilibrium at the design's voltage.
    pub solution: Memo<Result<Solution, String>>,
    /// θ–V curve. It depends on everything except V, so dragging V does
    /// not recompute it.
    pub curve: Memo<Option<Timed<ThetaCurve>>>,
    /// Energy terms against θ at the current V.
    pub energy: Memo<Option<EnergyCurves>>,
    /// The shape to draw: the equilibrium, or the end of the branch.
    pub shape: Memo<Option<Shape>>,
}

impl Derived {
    /// Builds the memos over the given inputs.
    pub fn new(design: Design, effects: Effects, accuracy: Accuracy, v_max: VMax) -> Self {
        let model = Memo::new(move |_| {
            design
                .0
                .with(|p| p.model(effects.0.get()))
                .map_err(|e| e.to_string())
        });
        // The same model at V = 0: equal (so nothing downstream reruns)
        // while only V changes.
        let model_at_rest = Memo::new(move |_| {
            model.with(|m| {
                m.as_ref().ok().map(|m| {
                    let mut m = *m;
                    m.design.voltage = 0.0;
                    m
                })
            })
        });
        let solution = Memo::new(move |_| {
            let opts = accuracy.0.get();
            model.with(|m| m.as_ref().map(|m| m.solve(&opts)).map_err(Clone::clone))
        });
        let curve = Memo::new(move |_| {
            let opts = accuracy.0.get();
            let v_max = v_max.0.get();
            model_at_rest.get().map(|m| {
                let t0 = now_ms();
                let value = ThetaCurve::compute(&m, v_max, CURVE_STEPS, &opts);
                Timed {
                    value,
                    ms: now_ms() - t0,
                }
            })
        });
        let energy = Memo::new(move |_| {
            let m = model.get().ok()?;
            solution.with(|sol| {
                let sol = sol.as_ref().ok()?;
                let (state, end) = match sol {
                    Solution::Ok(st) => (Some(st), None),
                    Solution::NoEquilibrium { end, .. } => (None, Some(*end)),
                };
                let end = end.unwrap_or(crate::model::BranchEnd::NoLoad);
                let hi = EnergyCurves::range_rad(state, &end);
                Some(EnergyCurves::compute(
                    &m,
                    hi,
                    ENERGY_SAMPLES,
                    state.map(|s| s.theta_rad),
                ))
            })
        });
        let shape = Memo::new(move |_| {
            let m = model.get().ok()?;
            let g = m.design.geometry;
            solution.with(|sol| match sol.as_ref().ok()? {
                Solution::Ok(st) => Some(Shape::new(&g, st.theta_rad, st.lambda1)),
                Solution::NoEquilibrium { end, .. } => {
                    let t = end.theta_rad();
                    Some(Shape::new(&g, t, Kinematics::at(&g, t).lambda1))
                }
            })
        });
        Derived {
            model,
            solution,
            curve,
            energy,
            shape,
        }
    }
}
