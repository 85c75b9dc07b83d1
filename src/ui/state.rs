//! Shared state, in context: what the user edits (signals, each wrapped in
//! a newtype that says what it is) and what is derived from it (memos).
//! Nothing derived is stored or synchronised by hand.

use leptos::prelude::*;

use crate::ui::erased::{effect, memo};

use super::scene_charts::{scene_shows, Chart};
use crate::analysis::{Limits, Solution};
use crate::model::params::ParamSpec;
use crate::model::{Effect as PhysEffect, Model, Params, Scene};

/// θ–V sweeps run since the page loaded (shown to tests as `data-sweeps`
/// on the θ–V chart: a change of V must not rerun the sweep).
pub static SWEEPS: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);
use crate::analysis::curves::{
    energy_curves, force_curve, free_angle_rad, materials_overlay, theta_in_media, theta_v_curve,
    ForceCurve, MaterialsOverlay, ThetaVCurve, MATERIALS_MAX_STEPS,
};
use crate::numerics::solver::Options;
use crate::plot::energy::{held_range_rad, EnergyChart};
use crate::plot::shape::Shape;
use crate::plot::theta_v::Axes;
use crate::share::{LinkState, Pinned, View};

/// The design being edited, in user units (kV, mm, MPa).
#[derive(Clone, Copy)]
pub struct Design(pub RwSignal<Params>);

/// The design with V set to 0: what depends on the design but not on V
/// reads this, so a V drag reruns one memo for all of them (it compares
/// equal) instead of each.
#[derive(Clone, Copy)]
pub struct DesignNoV(pub Memo<Params>);

/// Which physical effects are simulated.
#[derive(Clone, Copy)]
pub struct Effects(pub RwSignal<Scene>);

/// Solver options: tolerance and method (the accuracy panel).
#[derive(Clone, Copy)]
pub struct Accuracy(pub RwSignal<Options>);

/// Right end of the θ–V chart's voltage axis, kV.
#[derive(Clone, Copy)]
pub struct VMax(pub RwSignal<f64>);

/// Voltages on the θ–V curve (the link's `npts`; plus up to 24 closing in
/// on a fold).
#[derive(Clone, Copy)]
pub struct SweepPoints(pub RwSignal<usize>);

/// θ samples on the energy chart (the link's `nth`).
#[derive(Clone, Copy)]
pub struct EnergyPoints(pub RwSignal<usize>);

/// Whether the θ–V chart is on log–log axes (the link's `loglog`).
#[derive(Clone, Copy)]
pub struct ThetaLogLog(pub RwSignal<bool>);

/// Top of the θ–V chart's θ axis, degrees (the link's `theta_max`; None:
/// automatic).
#[derive(Clone, Copy)]
pub struct ThetaMax(pub RwSignal<Option<f64>>);

/// The parameter the θ–p chart is shown against (the link's `theta_p`;
/// None: hidden).
#[derive(Clone, Copy)]
pub struct ThetaPView(pub RwSignal<Option<&'static str>>);

/// The θ–V chart's zoom/pan window (the link's `zoom`: V0, V1, θ0, θ1
/// in kV and degrees; None: the automatic window).
#[derive(Clone, Copy)]
pub struct ThetaVZoom(pub RwSignal<Option<[f64; 4]>>);

/// The design map as the link carries it (`map`, `map_out`, `map_n`):
/// its axes when open (None: closed), its output and grid. The map panel
/// keeps it in step with its controls, and follows it when a link, an
/// import or undo changes it.
#[derive(Clone, Copy)]
pub struct MapLink(pub RwSignal<MapLinkView>);

/// The design map's part of [`View`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapLinkView {
    pub map: Option<[crate::share::MapAxis; 2]>,
    pub out: crate::design::map::MapOut,
    pub n: usize,
}

impl MapLinkView {
    pub fn of(v: &View) -> Self {
        MapLinkView {
            map: v.map,
            out: v.map_out,
            n: v.map_n,
        }
    }
}

/// The design pinned as A for an A/B comparison (the link's `ab=1` and
/// `a.` keys; None: nothing pinned). See [`super::compare`].
#[derive(Clone, Copy)]
pub struct PinnedDesign(pub RwSignal<Option<Pinned>>);

/// Bumped when the window is resized: charts re-measure their canvas.
#[derive(Clone, Copy)]
pub struct Viewport(pub RwSignal<u32>);

/// Every signal a link describes, together: what [`crate::share`] encodes
/// into the URL and what a link or an imported file sets.
#[derive(Clone, Copy)]
pub struct LinkSignals {
    pub design: Design,
    pub effects: Effects,
    pub accuracy: Accuracy,
    pub v_max: VMax,
    pub npts: SweepPoints,
    pub nth: EnergyPoints,
    pub loglog: ThetaLogLog,
    pub theta_max: ThetaMax,
    pub theta_p: ThetaPView,
    pub map: MapLink,
    pub zoom: ThetaVZoom,
    pub pinned: PinnedDesign,
}

impl LinkSignals {
    /// New signals holding `s`.
    pub fn new(s: &LinkState) -> Self {
        LinkSignals {
            design: Design(RwSignal::new(s.params)),
            effects: Effects(RwSignal::new(s.scene)),
            accuracy: Accuracy(RwSignal::new(s.solver_options())),
            v_max: VMax(RwSignal::new(s.view.vmax)),
            npts: SweepPoints(RwSignal::new(s.view.npts)),
            nth: EnergyPoints(RwSignal::new(s.view.nth)),
            loglog: ThetaLogLog(RwSignal::new(s.view.loglog)),
            theta_max: ThetaMax(RwSignal::new(s.view.theta_max)),
            theta_p: ThetaPView(RwSignal::new(s.view.theta_p)),
            map: MapLink(RwSignal::new(MapLinkView::of(&s.view))),
            zoom: ThetaVZoom(RwSignal::new(s.view.zoom)),
            pinned: PinnedDesign(RwSignal::new(s.pinned)),
        }
    }

    /// Puts each signal in context, under its own newtype.
    pub fn provide(&self) {
        provide_context(*self);
        provide_context(self.design);
        provide_context(self.effects);
        provide_context(self.accuracy);
        provide_context(self.v_max);
        provide_context(self.npts);
        provide_context(self.nth);
        provide_context(self.loglog);
        provide_context(self.theta_max);
        provide_context(self.theta_p);
        provide_context(self.map);
        provide_context(self.zoom);
        provide_context(self.pinned);
        provide_context(FieldValues::new(self.design));
        let design = self.design.0;
        provide_context(DesignNoV(memo(move |_| {
            design.with(|p| Params { v_kv: 0.0, ..*p })
        })));
    }

    /// The current state (tracked: an effect calling this reruns on any
    /// change).
    pub fn get(&self) -> LinkState {
        let opts = self.accuracy.0.get();
        let map = self.map.0.get();
        LinkState {
            params: self.design.0.get(),
            scene: self.effects.0.get(),
            view: View {
                vmax: self.v_max.0.get(),
                npts: self.npts.0.get(),
                nth: self.nth.0.get(),
                tol: opts.tol,
                method: opts.method,
                loglog: self.loglog.0.get(),
                theta_max: self.theta_max.0.get(),
                theta_p: self.theta_p.0.get(),
                map: map.map,
                map_out: map.out,
                map_n: map.n,
                zoom: self.zoom.0.get(),
            },
            pinned: self.pinned.0.get(),
        }
    }

    /// The current state, untracked (for event handlers).
    pub fn get_untracked(&self) -> LinkState {
        untrack(|| self.get())
    }

    /// Sets every signal that differs from `s` (an unchanged one is not
    /// set, so nothing derived from it reruns).
    pub fn set(&self, s: &LinkState) {
        fn put<T: PartialEq + Send + Sync + 'static>(sig: RwSignal<T>, v: T) {
            if sig.with_untracked(|old| *old != v) {
                sig.set(v);
            }
        }
        put(self.design.0, s.params);
        put(self.effects.0, s.scene);
        let opts = self.accuracy.0.get_untracked();
        put(
            self.accuracy.0,
            Options {
                tol: s.view.tol,
                method: s.view.method,
                ..opts
            },
        );
        put(self.v_max.0, s.view.vmax);
        put(self.npts.0, s.view.npts);
        put(self.nth.0, s.view.nth);
        put(self.loglog.0, s.view.loglog);
        put(self.theta_max.0, s.view.theta_max);
        put(self.theta_p.0, s.view.theta_p);
        put(self.map.0, MapLinkView::of(&s.view));
        put(self.zoom.0, s.view.zoom);
        put(self.pinned.0, s.pinned);
    }
}

/// Each schema parameter's value and whether the design uses it, one
/// signal per key, set from [`Design`] by one effect and only where they
/// changed. The parameter fields and their groups read these instead of
/// the whole design: with a memo of its own per field (and per field's
/// `Show`), each of the ~80 subscribers of `Design` was marked, rerun and
/// compared on every V input, although only V's field had changed
/// (docs/benchmarks.md, "Page latency"). This is the one place a derived value is copied by
/// hand; it is a projection of `Design`, never written from elsewhere.
#[derive(Clone, Copy)]
pub struct FieldValues(StoredValue<Vec<(RwSignal<f64>, RwSignal<bool>)>>);

impl FieldValues {
    /// Signals holding `design`'s current values, kept up to date.
    pub fn new(design: Design) -> Self {
        use crate::model::params::SPECS;
        let sigs = design.0.with_untracked(|p| {
            SPECS
                .iter()
                .map(|s| (RwSignal::new(s.value(p)), RwSignal::new(p.uses(s))))
                .collect::<Vec<_>>()
        });
        let me = FieldValues(StoredValue::new(sigs));
        effect(move |_| {
            design.0.with(|p| {
                me.0.with_value(|v| {
                    for (s, (value, used)) in SPECS.iter().zip(v) {
                        let x = s.value(p);
                        // Bits, not ==: -0.0 and 0.0 print differently.
                        if value.get_untracked().to_bits() != x.to_bits() {
                            value.set(x);
                        }
                        let u = p.uses(s);
                        if used.get_untracked() != u {
                            used.set(u);
                        }
                    }
                })
            })
        });
        me
    }

    fn index(spec: &ParamSpec) -> usize {
        use crate::model::params::SPECS;
        SPECS
            .iter()
            .position(|s| s.key == spec.key)
            .expect("a spec of the schema")
    }

    /// The value of `spec` in the design (tracked).
    pub fn value(&self, spec: &ParamSpec) -> ReadSignal<f64> {
        let i = Self::index(spec);
        self.0.with_value(|v| v[i].0.read_only())
    }

    /// Whether the design uses `spec` (its choices select it; tracked).
    pub fn used(&self, spec: &ParamSpec) -> ReadSignal<bool> {
        let i = Self::index(spec);
        self.0.with_value(|v| v[i].1.read_only())
    }
}

/// A value with the wall time it took to compute, ms.
#[derive(Clone, Debug, PartialEq)]
pub struct Timed<T> {
    pub value: T,
    pub ms: f64,
}

/// Milliseconds from the page's clock (`performance.now()`).
pub fn now_ms() -> f64 {
    thread_local! {
        // Asked for once: window() and performance() are each a call into
        // the browser, and the page reads the clock several times per input.
        static PERF: Option<web_sys::Performance> =
            web_sys::window().and_then(|w| w.performance());
    }
    PERF.with(|p| p.as_ref().map_or(0.0, |p| p.now()))
}

/// A trailing-edge debounce that leaves the browser's timers alone while
/// calls keep coming: [`Debounce::call`] stores the action and moves the
/// deadline; one timer is armed at a time, and when it fires early (the
/// deadline moved) it is armed again for the rest. Clearing and setting a
/// timeout on every input, as a plain debounce does, costs a closure
/// handed to the browser and two calls into it per slider move.
#[derive(Clone, Copy)]
pub struct Debounce {
    inner: StoredValue<DebounceInner, LocalStorage>,
}

struct DebounceInner {
    ms: f64,
    /// When the stored action is due, ms on [`now_ms`]'s clock.
    deadline: f64,
    armed: bool,
    action: Option<Box<dyn FnOnce()>>,
}

impl Debounce {
    /// A debounce that runs an action `ms` after the last call.
    pub fn new(ms: u64) -> Self {
        Debounce {
            inner: StoredValue::new_local(DebounceInner {
                ms: ms as f64,
                deadline: 0.0,
                armed: false,
                action: None,
            }),
        }
    }

    /// Runs `f` once no call has come for the debounce's time (replacing
    /// the action of any earlier call still waiting).
    pub fn call(self, f: impl FnOnce() + 'static) {
        let now = now_ms();
        let arm = self.inner.try_update_value(|d| {
            d.deadline = now + d.ms;
            d.action = Some(Box::new(f));
            let arm = !d.armed;
            d.armed = true;
            arm.then_some(d.ms)
        });
        if let Some(Some(ms)) = arm {
            self.arm(ms);
        }
    }

    /// Drops the waiting action, if any (its timer fires and does nothing).
    pub fn cancel(self) {
        self.inner.try_update_value(|d| d.action = None);
    }

    fn arm(self, ms: f64) {
        let ms = ms.clamp(0.0, 1e7).ceil() as u64;
        if set_timeout_with_handle(move || self.fire(), std::time::Duration::from_millis(ms))
            .is_err()
        {
            // No timer: run now rather than never.
            self.inner.try_update_value(|d| d.deadline = 0.0);
            self.fire();
        }
    }

    fn fire(self) {
        let now = now_ms();
        let next = self.inner.try_update_value(|d| {
            if now < d.deadline && d.action.is_some() {
                Err(d.deadline - now)
            } else {
                d.armed = false;
                Ok(d.action.take())
            }
        });
        match next {
            Some(Err(rest)) => self.arm(rest),
            Some(Ok(Some(f))) => f(),
            _ => {}
        }
    }
}

/// Everything derived from the design, the scene and the solver options.
#[derive(Clone, Copy)]
pub struct Derived {
    /// The validated model (an error names the offending key).
    pub model: Memo<Result<Model, String>>,
    /// The voltage, kV (the load the model is solved at).
    pub v_kv: Memo<f64>,
    /// The equilibrium at the design's voltage.
    pub solution: Memo<Result<Solution, String>>,
    /// Breakdown, pull-in and the hysteresis loop (None unless the scene
    /// has `breakdown` or `stability`).
    pub limits: Memo<Option<Limits>>,
    /// θ–V curve. It depends on everything except V, so dragging V does
    /// not recompute it.
    pub curve: Memo<Option<Timed<ThetaVCurve>>>,
    /// Energy terms against θ at the current V, with the time they took.
    pub energy: Memo<Option<Timed<EnergyChart>>>,
    /// The shape to draw: the equilibrium, or the end of the branch.
    pub shape: Memo<Option<Shape>>,
    /// The θ–V chart's axes (from the link's `loglog`).
    pub axes: Memo<Axes>,
    /// The blocked force at the current V, mN (scene has `tip_load`).
    pub blocked: Memo<Option<f64>>,
    /// The force–angle work curve at the current V (scene has `tip_load`).
    pub force: Memo<Option<ForceCurve>>,
    /// θ (deg) of the current design underwater and in air, each None
    /// without an equilibrium (scene has `weight`).
    pub media: Memo<Option<(Option<f64>, Option<f64>)>>,
    /// θ–V curves of every material preset (materials scene). Recomputed
    /// when the design other than V changes, never for V alone.
    pub overlay: Memo<Option<Timed<MaterialsOverlay>>>,
}

/// Material-overlay computations since the page loaded (`data-computes`
/// on the chart: a change of V must not add one).
pub static OVERLAYS: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);

impl Derived {
    /// Builds the memos over the given inputs.
    pub fn new(link: LinkSignals) -> Self {
        let LinkSignals {
            design,
            effects,
            accuracy,
            v_max,
            npts,
            nth,
            loglog,
            ..
        } = link;
        let axes = memo(move |_| Axes::from_loglog(loglog.0.get()));
        // The model holds no voltage, so it is equal (and nothing derived
        // from it reruns) while only V changes.
        let DesignNoV(design_no_v) = expect_context::<DesignNoV>();
        let model = memo(move |_| {
            design_no_v
                .with(|p| p.model(effects.0.get()))
                .map_err(|e| e.to_string())
        });
        let v_kv = memo(move |_| design.0.with(|p| p.v_kv));
        let solution = memo(move |_| {
            let opts = accuracy.0.get();
            let v = v_kv.get();
            model.with(|m| m.as_ref().map(|m| m.solve(v, &opts)).map_err(Clone::clone))
        });
        // What limits the design: computed once per design, and only when
        // the scene has breakdown or stability.
        let limits = memo(move |_| {
            let opts = accuracy.0.get();
            model.with(|m| {
                let m = m.as_ref().ok()?;
                (m.scene.has(PhysEffect::Breakdown) || m.scene.has(PhysEffect::Stability))
                    .then(|| m.limits(&opts))
            })
        });
        let curve = memo(move |_| {
            let opts = accuracy.0.get();
            let v_max = v_max.0.get();
            let steps = npts.0.get();
            model.get().ok().map(|m| {
                SWEEPS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let t0 = now_ms();
                let value = theta_v_curve(&m, v_max, steps, &opts);
                Timed {
                    value,
                    ms: now_ms() - t0,
                }
            })
        });
        // The energy chart's θ range and axes are held from one V input to
        // the next while they still fit (plot::steady), so a V drag shows
        // the curves and the minimum move on still axes. A change of the
        // design starts afresh: the picture of a design does not depend
        // on the designs shown before it.
        let held_for = StoredValue::new(None::<Model>);
        let energy = memo(move |prev: Option<&Option<Timed<EnergyChart>>>| {
            let samples = nth.0.get();
            let m = model.get().ok()?;
            let same = held_for.get_value() == Some(m);
            held_for.set_value(Some(m));
            let prev = prev
                .and_then(Option::as_ref)
                .map(|t| &t.value)
                .filter(|_| same);
            solution.with(|sol| {
                let sol = sol.as_ref().ok()?;
                let (state, end) = match sol {
                    Solution::Ok(st) => (Some(st), None),
                    Solution::NoEquilibrium { end, .. } => (None, Some(*end)),
                };
                let end = end.unwrap_or(crate::analysis::BranchEnd::NoLoad);
                let hi = held_range_rad(prev.map(|p| p.curves.reach_rad()), state, &end);
                let t0 = now_ms();
                let curves = energy_curves(&m, v_kv.get(), hi, samples, state.map(|s| s.theta_rad));
                let value = EnergyChart::new(curves, prev.map(|p| &p.axes));
                Some(Timed {
                    value,
                    ms: now_ms() - t0,
                })
            })
        });
        let shape = memo(move |_| {
            let m = model.get().ok()?;
            let g = m.design.geometry;
            solution.with(|sol| {
                let (t, l) = sol.as_ref().ok()?.drawn_at(&g);
                Some(Shape::new(&g, t, l))
            })
        });
        let blocked = memo(move |_| {
            let v = v_kv.get();
            model
                .with(|m| m.as_ref().ok()?.blocked_force(v))
                .filter(|f| f.is_finite())
        });
        let force = memo(move |_| {
            // Only where the chart is shown (a custom scene with tip_load
            // shows the blocked force but not the chart).
            if !effects.0.with(|s| scene_shows(s, Chart::Force)) {
                return None;
            }
            let b = blocked.get()?;
            let opts = accuracy.0.get();
            let v = v_kv.get();
            let scene = effects.0.get();
            let (theta_free, f_tip) = design.0.with(|p| {
                let free = free_angle_rad(p, scene, v, &opts);
                (free, p.effects.tip_load.f_tip)
            });
            let now = solution.with(|s| s.as_ref().ok()?.state().map(|st| st.theta_rad));
            model.with(|m| {
                let m = m.as_ref().ok()?;
                Some(force_curve(m, v, b, theta_free, now, f_tip))
            })
        });
        let media = memo(move |_| {
            let scene = effects.0.get();
            if !scene.has(PhysEffect::Weight) {
                return None;
            }
            let opts = accuracy.0.get();
            let v = v_kv.get();
            Some(design.0.with(|p| theta_in_media(p, scene, v, &opts)))
        });
        let overlay = memo(move |_| {
            let scene = effects.0.get();
            if !scene_shows(&scene, Chart::MaterialsOverlay) {
                return None;
            }
            let opts = accuracy.0.get();
            let v_max = v_max.0.get();
            // The θ–V chart keeps the full npts.
            let steps = npts.0.get().min(MATERIALS_MAX_STEPS);
            OVERLAYS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let t0 = now_ms();
            let value = design_no_v.with(|p| materials_overlay(p, scene, v_max, steps, &opts));
            Some(Timed {
                value,
                ms: now_ms() - t0,
            })
        });
        Derived {
            blocked,
            force,
            media,
            overlay,
            model,
            v_kv,
            solution,
            limits,
            curve,
            energy,
            shape,
            axes,
        }
    }
}
