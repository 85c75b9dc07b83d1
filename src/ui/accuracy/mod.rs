//! The solver accuracy panel: tolerance, method and the two charts'
//! resolutions, and what each costs, measured against a true reference.
//!
//! The controls and the solver's own counts (iterations, evaluations) are
//! always shown ([`SolverControls`]). The measurements live in "Accuracy
//! vs time" ([`measure`]), a `<details>`: they run only while it is open,
//! in chunks of at most 3 ms that end before the next frame, at
//! background priority (a [`PanelJob`](super::job::PanelJob) of the
//! page's one runner, [`super::job`]), so input and frames come between
//! chunks, and they stop at the next chunk once it is closed. Every timed
//! batch of solves adds one to `data-measurements` on the `<details>`
//! (`data-state` is `running`, `done` or `paused`; `data-longest-chunk`
//! is the longest chunk so far, ms).
//!
//! What is measured ([`crate::analysis::accuracy_run`], on the page
//! clock, `performance.now()`; errors by [`crate::analysis::accuracy`]):
//!
//! * every method × tolerance: |θ − θ_ref|/θ_ref against the
//!   double-double reference (solved once per design and V), against time
//!   per solve: the `chart-accuracy` chart; clicking a point selects its
//!   method and tolerance;
//! * the reference's own time and value;
//! * the θ–V sweep at each candidate npts: its worst interpolation error
//!   at the midpoints in degrees and in pixels of the θ–V chart, and the
//!   sweep's time;
//! * the energy chart at each candidate nth: the error of its sampled
//!   minimum and its time;
//! * "auto" for npts and nth: the fewest candidates whose drawn error is
//!   below one pixel.
//!
//! The files: this one (the panel, the controls, a resolution field),
//! [`measure`] ("Accuracy vs time": the runner's effects, the chart, the
//! tables), [`engine`] (the measurements on the page's clock and charts,
//! what the panel shows of them, the runner's hooks).

mod engine;
mod measure;

use leptos::prelude::*;

use crate::ui::erased::effect;

use super::controls::FieldError;
use super::state::{Accuracy, Debounce, Derived, EnergyPoints, SweepPoints};
use crate::analysis::Solution;
use crate::numerics::solver::Method;
use crate::plot::format::{sig, tol as fmt_tol};
use crate::share::{self, NPTS_RANGE, NTH_RANGE};
use engine::{err_text, CurrentView, Snapshot};
use measure::AccuracyVsTime;

/// A resolution (a point count the link holds) as a number field, with
/// what the current value costs next to it. Text that is not a whole
/// number in `range` (the link's own range) is flagged and not applied;
/// Escape restores the applied value.
#[component]
fn ResolutionField(
    /// Link key, also the field's label and test id (`param-<key>`).
    key: &'static str,
    /// What the count is, in words.
    desc: &'static str,
    /// Allowed values, inclusive (from [`crate::share`]).
    range: (usize, usize),
    /// The count.
    count: RwSignal<usize>,
    /// The measured cost of the current count, as text.
    cost: Signal<String>,
    /// `data-testid` of the cost.
    cost_testid: &'static str,
) -> impl IntoView {
    let text = RwSignal::new(count.get_untracked().to_string());
    let error = RwSignal::new(None::<String>);
    // A change from elsewhere (a link, Reset) rewrites the text, unless
    // the text already reads as that value.
    effect(move |_| {
        let n = count.get();
        if text.with_untracked(|t| share::parse_count(t, range).ok()) != Some(n) {
            text.set(n.to_string());
        }
        error.set(None);
    });
    let on_input = move |ev: leptos::ev::Event| {
        let t = event_target_value(&ev);
        match share::parse_count(&t, range) {
            Ok(n) => {
                error.set(None);
                text.set(t);
                if count.get_untracked() != n {
                    count.set(n);
                }
            }
            Err(m) => {
                error.set(Some(format!(
                    "{key} = {}: {m}",
                    crate::plot::format::clip(&t, 24)
                )));
                text.set(t);
            }
        }
    };
    let on_key = move |ev: leptos::ev::KeyboardEvent| {
        if ev.key() == "Escape" {
            text.set(count.get_untracked().to_string());
            error.set(None);
        }
    };
    let id = format!("param-{key}");
    let err_id = format!("err-{key}");
    let invalid = move || error.with(Option::is_some);
    view! {
        <div class="field" class:invalid=move || invalid()>
            <div class="field-head">
                <label for=id.clone()><span class="key">{key}</span></label>
                <span class="desc">{desc}</span>
            </div>
            <div class="field-row">
                <input
                    type="text"
                    inputmode="numeric"
                    autocomplete="off"
                    spellcheck="false"
                    id=id.clone()
                    data-testid=id.clone()
                    aria-label=format!("{key} ({desc})")
                    aria-invalid=move || if invalid() { "true" } else { "false" }
                    aria-describedby=format!("{err_id} cost-{key}")
                    prop:value=move || text.get()
                    on:input=on_input
                    on:keydown=on_key
                />
                <output class="res-cost" id=format!("cost-{key}") data-testid=cost_testid for=id>
                    {move || cost.get()}
                </output>
            </div>
            <FieldError key=key.to_string() error=error />
        </div>
    }
}

/// Tolerance (as a power of ten) and method, the resolutions of the θ–V
/// curve and the energy chart (each next to the time its chart took), the
/// solver's counts, and "Accuracy vs time": what each setting costs and
/// how wrong it is, measured while open.
#[component]
pub fn AccuracyPanel() -> impl IntoView {
    let derived = expect_context::<Derived>();
    // What "Accuracy vs time" measured, and whether it is open (the
    // controls show the current setting's time and error from it).
    let snapshot = RwSignal::new(Snapshot::default());
    let open = RwSignal::new(false);
    view! {
        <fieldset class="group">
            <legend>"Solver accuracy"</legend>
            <SolverControls snapshot open />
            <AccuracyVsTime snapshot open />
            <Show when=move || derived.model.with(|m| m.as_ref().is_ok_and(|m| m.scene.has(crate::model::Effect::Inertia)))>
                <super::dynamics_accuracy::DynamicsAccuracy />
            </Show>
        </fieldset>
    }
}

/// The tolerance, the method, the two resolutions and the solver's
/// counts, with the current setting's measured time and error.
#[component]
fn SolverControls(
    /// What "Accuracy vs time" measured.
    snapshot: RwSignal<Snapshot>,
    /// Whether it is open.
    open: RwSignal<bool>,
) -> impl IntoView {
    let Accuracy(opts) = expect_context::<Accuracy>();
    let derived = expect_context::<Derived>();
    let SweepPoints(npts) = expect_context::<SweepPoints>();
    let EnergyPoints(nth) = expect_context::<EnergyPoints>();
    let ms = |t: f64| {
        if t < 0.1 {
            "< 0.1 ms".to_string()
        } else {
            format!("{} ms", sig(t, 2))
        }
    };
    let sweep_cost = Signal::derive(move || {
        derived.curve.with(|c| match c {
            Some(c) => format!(
                "{} points, {} evaluations, {}",
                c.value.points.len(),
                c.value.evaluations,
                ms(c.ms)
            ),
            None => "—".to_string(),
        })
    });
    // The energy curves are recomputed on every V change: their time is
    // shown once the input pauses, as rewriting the text on every drag
    // step cost ~1 ms per input (measured with tests/e2e/latency.mjs).
    let energy_ms = RwSignal::new(None::<f64>);
    let energy_pending = Debounce::new(150);
    effect(move |_| {
        let t = derived.energy.with(|e| e.as_ref().map(|e| e.ms));
        energy_pending.call(move || {
            if energy_ms.get_untracked() != t {
                energy_ms.set(t);
            }
        });
    });
    let energy_cost = Signal::derive(move || match energy_ms.get() {
        Some(t) => format!("{} per V change", ms(t)),
        None => "—".to_string(),
    });
    let exponent = move || opts.with(|o| o.tol.log10().round() as i32);
    let on_tol = move |ev: leptos::ev::Event| {
        if let Ok(e) = event_target_value(&ev).parse::<i32>() {
            let e = e.clamp(-14, -2);
            opts.update(|o| o.tol = 10f64.powi(e));
        }
    };
    let on_method = move |ev: leptos::ev::Event| {
        if let Some(m) = Method::parse(&event_target_value(&ev)) {
            opts.update(|o| o.method = m);
        }
    };
    let counts = move || {
        derived.solution.with(|s| match s {
            Ok(Solution::Ok(st)) => (st.iterations, st.evaluations),
            Ok(Solution::NoEquilibrium {
                iterations,
                evaluations,
                ..
            }) => (*iterations, *evaluations),
            Err(_) => (0, 0),
        })
    };

    let solve_time = move || {
        if !open.get() {
            return "open “Accuracy vs time” to measure".to_string();
        }
        snapshot.with(
            |s| match s.current.and_then(|c| c.micros.map(|t| (t, c.batches))) {
                Some((t, n)) => format!("{} µs (median of {n} batches)", sig(t, 3)),
                None => "measuring…".to_string(),
            },
        )
    };
    let theta_error = move || {
        if !open.get() {
            return "open “Accuracy vs time” to measure".to_string();
        }
        snapshot.with(|s| match s.current {
            Some(CurrentView {
                rel_error: Some(e), ..
            }) => err_text(e),
            Some(_) => "no equilibrium".to_string(),
            None => "measuring…".to_string(),
        })
    };
    view! {
            <div class="field">
                <div class="field-head">
                    <label for="tol-exp"><span class="key">"tol"</span></label>
                    <span class="desc">"Stop when |dU/dθ| ≤ tol · Σ|dU_i/dθ| (golden: bracket ≤ tol·θ)"</span>
                </div>
                <div class="field-row">
                    <input
                        type="range"
                        id="tol-exp"
                        data-testid="tol"
                        aria-label="tol (power of ten)"
                        aria-valuetext=move || fmt_tol(10f64.powi(exponent()))
                        min="-14"
                        max="-2"
                        step="1"
                        prop:value=move || exponent().to_string()
                        on:input=on_tol
                    />
                    // The tolerance in use, which a link may set between
                    // the slider's powers of ten.
                    <output data-testid="tol-value" for="tol-exp">
                        {move || opts.with(|o| fmt_tol(o.tol))}
                    </output>
                </div>
            </div>
            <div class="field">
                <div class="field-head">
                    <label for="method"><span class="key">"method"</span></label>
                    <span class="desc">"How the equilibrium is found"</span>
                </div>
                <select
                    id="method"
                    data-testid="method"
                    prop:value=move || opts.with(|o| o.method.key())
                    on:change=on_method
                >
                    <option value="newton">"newton (safeguarded, on dU/dθ)"</option>
                    <option value="brent">"brent (on dU/dθ)"</option>
                    <option value="secant">"secant (on dU/dθ)"</option>
                    <option value="bisection">"bisection (on dU/dθ)"</option>
                    <option value="golden">"golden (minimises U by its values)"</option>
                </select>
            </div>
            <ResolutionField
                key="npts"
                desc="θ–V sweep voltages"
                range=NPTS_RANGE
                count=npts
                cost=sweep_cost
                cost_testid="sweep-time"
            />
            <ResolutionField
                key="nth"
                desc="Energy chart θ points"
                range=NTH_RANGE
                count=nth
                cost=energy_cost
                cost_testid="energy-time"
            />
            <dl class="cost">
                <dt>"iterations"</dt>
                <dd data-testid="iterations">{move || counts().0}</dd>
                <dt>"evaluations"</dt>
                <dd data-testid="evaluations">{move || counts().1}</dd>
                <dt>"time per solve"</dt>
                <dd data-testid="solve-time">{move || solve_time()}</dd>
                <dt>"|θ − θref| / θref"</dt>
                <dd data-testid="theta-error">{move || theta_error()}</dd>
            </dl>
    }
}
