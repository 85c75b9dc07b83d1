//! The solver accuracy panel: tolerance, method and the two charts'
//! resolutions, and what each costs, measured against a true reference.
//!
//! The controls and the solver's own counts (iterations, evaluations) are
//! always shown. The measurements live in "Accuracy vs time", a
//! `<details>`: they run only while it is open, in chunks of at most
//! [`CHUNK_MS`] that end before the next frame, at background priority
//! (a [`PanelJob`] of the page's one runner, [`super::job`]), so input and
//! frames come between chunks, and they stop at the next chunk once it is
//! closed. Every timed
//! batch of solves adds one to `data-measurements` on the `<details>`
//! (`data-state` is `running`, `done` or `paused`; `data-longest-chunk`
//! is the longest chunk so far, ms).
//!
//! What is measured ([`crate::analysis::accuracy_run`]: errors by
//! [`crate::analysis::accuracy`], times with the page clock,
//! `performance.now()`, median of [`ROUNDS`] batches of repeats, each
//! batch ≥ [`BATCH_MS`](crate::analysis::accuracy_run::BATCH_MS) as the clock ticks in 0.1 ms):
//!
//! * every method × tolerance of [`TOLS`](accuracy::TOLS): |θ − θ_ref|/θ_ref against the
//!   double-double [`Model::reference`] (solved once per design and V),
//!   against time per solve: the `chart-accuracy` chart; clicking a point
//!   selects its method and tolerance;
//! * the reference's own time and value;
//! * the θ–V sweep at each of [`NPTS_CANDIDATES`]: its worst
//!   interpolation error at the midpoints ([`Model::curve_error`]) in
//!   degrees and in pixels of the θ–V chart, and the sweep's time;
//! * the energy chart at each of [`NTH_CANDIDATES`]: the error of its
//!   sampled minimum ([`Model::energy_min_error`]) and its time;
//! * "auto" for npts and nth: the fewest candidates whose drawn error is
//!   below one pixel ([`accuracy::auto_resolution`]).

use std::cell::{Cell, RefCell};
use std::rc::Rc;

use leptos::html::{Canvas, Details};
use leptos::prelude::*;

use super::controls::FieldError;
use super::job::{Hooks, PanelJob, Slice, Stepper};
use super::state::{
    now_ms, Accuracy, Debounce, Derived, EnergyPoints, SweepPoints, VMax, Viewport,
};
use crate::analysis::accuracy;
use crate::analysis::accuracy_run::{
    ChartCost, Inputs, Measurements, Timer, NPTS_CANDIDATES, NTH_CANDIDATES, ROUNDS,
};
use crate::analysis::Solution;
use crate::model::Model;
use crate::numerics::solver::{Method, Options};
use crate::plot;
use crate::plot::accuracy::{AccuracyChart, Hits, Point};
use crate::plot::energy::EnergyCurves;
use crate::plot::format::{sig, tol as fmt_tol};
use crate::plot::theta_v::{Axes, ThetaCurve, Window};
use crate::plot::Scale;
use crate::share::{self, NPTS_RANGE, NTH_RANGE};

/// Work per chunk before yielding to the browser, ms.
const CHUNK_MS: f64 = 3.0;
/// Results are shown at most this often while measuring, ms.
const PUBLISH_MS: f64 = 150.0;
/// The page's charts, computed as they are for drawing: what the panel
/// times at each resolution.
struct PageCharts;

impl ChartCost for PageCharts {
    fn sweep(&self, m: &Model, v_max: f64, n: usize, opts: &Options) {
        drop(std::hint::black_box(ThetaCurve::compute(m, v_max, n, opts)));
    }

    fn energy(&self, m: &Model, v: f64, hi: f64, n: usize, eq: f64) {
        drop(std::hint::black_box(EnergyCurves::compute(
            m,
            v,
            hi,
            n,
            Some(eq),
        )));
    }
}

/// The measurements ([`Measurements`]) on the page's clock, and the last
/// complete chart.
#[derive(Default)]
struct Engine {
    run: Measurements,
    /// The last complete chart and reference, shown while a new design's
    /// table is measured (so dragging does not empty the chart).
    last_chart: Option<(AccuracyChart, Option<RefView>)>,
}

impl Stepper for Engine {
    fn step(&mut self) -> bool {
        let mut clock = now_ms;
        self.run.step(&mut clock, &PageCharts)
    }
}

impl Engine {
    /// What the panel shows now.
    fn snapshot(&mut self, px: Px) -> Snapshot {
        let mut out = Snapshot::default();
        if let Some(g) = &self.run.grid {
            out.no_equilibrium = matches!(g.near, Some(None));
            if let Some(Some(r)) = g.reference {
                out.reference = Some(RefView {
                    theta_deg: r.theta_rad.to_degrees(),
                    iterations: r.iterations,
                    evaluations: r.evaluations,
                    micros: g.ref_timer.median().map(|t| t * 1e3),
                    newton_micros: g
                        .rows
                        .iter()
                        .zip(&g.timers)
                        .find(|(r, _)| r.method == Method::Newton && r.tol == 1e-14)
                        .and_then(|(_, t)| t.median())
                        .map(|t| t * 1e3),
                });
            }
            for (r, t) in g.rows.iter().zip(&g.timers) {
                if let (Some(e), Some(ms)) = (r.rel_error, t.median()) {
                    out.chart.points.push(Point {
                        method: r.method,
                        tol: r.tol,
                        micros: ms * 1e3,
                        rel_error: e,
                    });
                }
            }
            out.chart.reference_micros = out.reference.and_then(|r| r.micros);
            // A table still being measured shows the last complete one.
            let complete = !g.rows.is_empty()
                && g.rows
                    .iter()
                    .zip(&g.timers)
                    .all(|(r, t)| r.theta_rad.is_none() || t.count() > 0);
            if complete {
                self.last_chart = Some((out.chart.clone(), out.reference));
            } else if let Some((c, r)) = &self.last_chart {
                if !out.no_equilibrium {
                    out.chart = c.clone();
                    out.reference = out.reference.or(*r);
                }
            }
            if let Some(c) = &self.run.current {
                let timer = c.in_grid.and_then(|k| g.timers.get(k)).unwrap_or(&c.timer);
                if let Some(row) = c.row {
                    out.current = Some(CurrentView {
                        method: row.method,
                        tol: row.tol,
                        rel_error: row.rel_error,
                        micros: timer.median().map(|t| t * 1e3),
                        batches: timer.count(),
                    });
                    if let (Some(e), Some(ms)) = (row.rel_error, timer.median()) {
                        out.chart.current = Some(Point {
                            method: row.method,
                            tol: row.tol,
                            micros: ms * 1e3,
                            rel_error: e,
                        });
                    }
                }
            }
        }
        if let Some(s) = &self.run.sweep {
            out.sweep = res_rows(
                &NPTS_CANDIDATES,
                &s.errs,
                &s.timers,
                |e| e.max_err_deg,
                px.theta_v,
            );
            out.auto_npts = s.errs.iter().all(Option::is_some).then(|| {
                let px = px.theta_v.unwrap_or(1.0);
                accuracy::auto_resolution(&NPTS_CANDIDATES, px, |n| {
                    err_of(&NPTS_CANDIDATES, &s.errs, n, |e| e.max_err_deg)
                })
            });
        }
        if let Some(e) = &self.run.energy {
            if self.run.inputs.as_ref().is_some_and(|i| i.energy.is_some()) {
                out.energy = res_rows(&NTH_CANDIDATES, &e.errs, &e.timers, |e| *e, px.energy);
                out.auto_nth = e.errs.iter().all(Option::is_some).then(|| {
                    let px = px.energy.unwrap_or(1.0);
                    accuracy::auto_resolution(&NTH_CANDIDATES, px, |n| {
                        err_of(&NTH_CANDIDATES, &e.errs, n, |e| *e)
                    })
                });
            }
        }
        out.px = px;
        out
    }
}

/// The error of candidate `n`.
fn err_of<E>(cands: &[usize], errs: &[Option<E>], n: usize, deg: impl Fn(&E) -> f64) -> f64 {
    cands
        .iter()
        .position(|c| *c == n)
        .and_then(|k| errs[k].as_ref())
        .map_or(f64::INFINITY, deg)
}

fn res_rows<E>(
    cands: &[usize],
    errs: &[Option<E>],
    timers: &[Timer],
    deg: impl Fn(&E) -> f64,
    px_per_deg: Option<f64>,
) -> Vec<ResRow> {
    cands
        .iter()
        .zip(errs.iter().zip(timers))
        .map(|(&n, (e, t))| {
            let err_deg = e.as_ref().map(&deg);
            ResRow {
                n,
                err_deg,
                err_px: err_deg.zip(px_per_deg).map(|(e, p)| e * p),
                ms: t.median(),
            }
        })
        .collect()
}

/// Pixels per degree of the θ–V chart (vertical) and the energy chart
/// (horizontal), CSS px; None when the chart is not on the page.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Px {
    theta_v: Option<f64>,
    energy: Option<f64>,
}

/// The plotting area a chart published (`data-labels`), CSS px: (w, h).
fn plot_css(testid: &str) -> Option<(f64, f64)> {
    let w = web_sys::window()?;
    let el = w
        .document()?
        .query_selector(&format!("[data-testid=\"{testid}\"]"))
        .ok()??;
    let labels: serde_json::Value = serde_json::from_str(&el.get_attribute("data-labels")?).ok()?;
    let p = labels.get("plot")?.as_array()?;
    let f = |i: usize| p.get(i).and_then(serde_json::Value::as_f64);
    let r = Scale::from_ratio(w.device_pixel_ratio()).0;
    Some(((f(2)? - f(0)?) / r, (f(3)? - f(1)?) / r))
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct RefView {
    theta_deg: f64,
    iterations: u32,
    evaluations: u32,
    micros: Option<f64>,
    newton_micros: Option<f64>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct CurrentView {
    method: Method,
    tol: f64,
    rel_error: Option<f64>,
    micros: Option<f64>,
    batches: usize,
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct ResRow {
    n: usize,
    err_deg: Option<f64>,
    err_px: Option<f64>,
    ms: Option<f64>,
}

/// Everything the panel shows, published after chunks.
#[derive(Clone, Debug, Default, PartialEq)]
struct Snapshot {
    chart: AccuracyChart,
    reference: Option<RefView>,
    no_equilibrium: bool,
    current: Option<CurrentView>,
    sweep: Vec<ResRow>,
    energy: Vec<ResRow>,
    auto_npts: Option<usize>,
    auto_nth: Option<usize>,
    px: Px,
}

/// The measuring machinery shared by the effects and the slices.
#[derive(Clone)]
struct Runner {
    engine: Rc<RefCell<Engine>>,
    last_publish: Rc<Cell<f64>>,
    longest: Rc<Cell<f64>>,
    details: NodeRef<Details>,
    snapshot: RwSignal<Snapshot>,
    batches: RwSignal<u32>,
    state: RwSignal<&'static str>,
    longest_ms: RwSignal<f64>,
    px: Rc<dyn Fn() -> Px>,
}

impl Runner {
    fn is_open(&self) -> bool {
        self.details.get_untracked().is_some_and(|d| d.open())
    }

    /// The measurements, run in slices of at most [`CHUNK_MS`] while the
    /// panel is open.
    fn job(&self) -> PanelJob<Engine> {
        let (open, after, state) = (self.clone(), self.clone(), self.state);
        PanelJob::new(
            self.engine.clone(),
            Hooks {
                cap_ms: CHUNK_MS,
                open: Box::new(move || open.is_open()),
                paused: Box::new(move || state.set("paused")),
                on_slice: Box::new(move |s| after.after_slice(s)),
            },
        )
    }

    fn publish(&self) {
        self.last_publish.set(now_ms());
        let px = (self.px)();
        let snap = self.engine.borrow_mut().snapshot(px);
        if self.snapshot.with_untracked(|s| *s != snap) {
            self.snapshot.set(snap);
        }
    }

    /// After a slice: its length, the count of batches, the results now
    /// and then, the state.
    fn after_slice(&self, s: Slice) {
        let dt = s.chunk_ms;
        if dt > self.longest.get() {
            self.longest.set(dt);
            self.longest_ms.set((dt * 10.0).round() / 10.0);
        }
        let n = self.engine.borrow().run.batches;
        if self.batches.get_untracked() != n {
            self.batches.set(n);
        }
        if s.done || now_ms() - self.last_publish.get() > PUBLISH_MS {
            self.publish();
        }
        if !s.done {
            if self.state.get_untracked() != "running" {
                self.state.set("running");
            }
        } else {
            self.state.set("done");
        }
    }
}

fn ms_text(t: f64) -> String {
    if t < 0.1 {
        format!("{} µs", sig(t * 1e3, 2))
    } else {
        format!("{} ms", sig(t, 2))
    }
}

fn err_text(e: f64) -> String {
    if e == 0.0 {
        "0 (exact)".into()
    } else {
        sig(e, 2)
    }
}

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
    Effect::new(move |_| {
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
        <div class="field" class:invalid=invalid>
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
    let Accuracy(opts) = expect_context::<Accuracy>();
    let derived = expect_context::<Derived>();
    let SweepPoints(npts) = expect_context::<SweepPoints>();
    let EnergyPoints(nth) = expect_context::<EnergyPoints>();
    let VMax(v_max) = expect_context::<VMax>();
    let Viewport(viewport) = expect_context::<Viewport>();
    // The page clock ticks in 0.1 ms (coarser without cross-origin
    // isolation), so a shorter time reads as "< 0.1 ms", not "0 ms".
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
    Effect::new(move |_| {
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

    // The measurements.
    let details = NodeRef::<Details>::new();
    let canvas = NodeRef::<Canvas>::new();
    let open = RwSignal::new(false);
    let snapshot = RwSignal::new(Snapshot::default());
    let batches = RwSignal::new(0u32);
    let state = RwSignal::new("paused");
    let longest_ms = RwSignal::new(0.0f64);
    // Pixels per degree of the two charts, from the plotting areas they
    // publish and the θ–V chart's automatic (linear) θ range: the
    // user's zoom and log–log axes are not followed.
    let px = move || {
        let theta_span = derived.curve.with_untracked(|c| {
            c.as_ref().map(|c| {
                let w = Window::auto(&c.value, None, Axes::Linear, None);
                w.theta.1 - w.theta.0
            })
        });
        // The energy chart's own θ range (held along a drag).
        let energy_span = derived
            .energy
            .with_untracked(|e| e.as_ref().map(|e| e.value.reach_rad().abs().to_degrees()));
        let per = |span: Option<f64>, len: Option<f64>| {
            span.zip(len)
                .filter(|(s, l)| *s > 0.0 && *l > 0.0)
                .map(|(s, l)| l / s)
        };
        Px {
            theta_v: per(theta_span, plot_css("chart-theta-v").map(|p| p.1)),
            energy: per(energy_span, plot_css("chart-energy").map(|p| p.0)),
        }
    };
    let runner = Runner {
        engine: Rc::new(RefCell::new(Engine::default())),
        last_publish: Rc::new(Cell::new(0.0)),
        longest: Rc::new(Cell::new(0.0)),
        details,
        snapshot,
        batches,
        state,
        longest_ms,
        px: Rc::new(px),
    };
    let job = runner.job();
    // New inputs: the engine keeps what they leave valid and carries on
    // (only while open; the inputs are cheap to hand over).
    {
        let (runner, job) = (runner.clone(), job.clone());
        Effect::new(move |_| {
            let Ok(model) = derived.model.get() else {
                return;
            };
            // The range the energy chart samples (held along a drag).
            let reach = derived
                .energy
                .with(|e| e.as_ref().map(|e| e.value.reach_rad()));
            let energy = derived.solution.with(|s| match s {
                Ok(Solution::Ok(st)) => reach.map(|r| (r, st.theta_rad)),
                _ => None,
            });
            let inputs = Inputs {
                model,
                v_kv: derived.v_kv.get(),
                opts: opts.get(),
                v_max: v_max.get(),
                energy,
            };
            runner.engine.borrow_mut().run.set_inputs(inputs);
            if open.get_untracked() {
                // Said at once: the first slice may wait for a frame, and
                // until it runs the table is the old design's. (A change
                // that leaves nothing to do is "done" again after it.)
                if state.get_untracked() != "running" {
                    state.set("running");
                }
                job.run();
            }
        });
    }
    {
        let runner = runner.clone();
        Effect::new(move |_| {
            viewport.track();
            derived.curve.track();
            if open.get_untracked() {
                runner.publish();
            }
        });
    }
    let on_toggle = {
        let runner = runner.clone();
        move |_| {
            let is_open = runner.is_open();
            open.set(is_open);
            if is_open {
                runner.publish();
                job.run();
            } else {
                state.set("paused");
            }
        }
    };
    // "auto": the fewest points that keep the drawn error below a pixel.
    let auto_npts = RwSignal::new(false);
    let auto_nth = RwSignal::new(false);
    Effect::new(move |_| {
        let (a, b) = snapshot.with(|s| (s.auto_npts, s.auto_nth));
        if let (true, Some(n)) = (auto_npts.get(), a) {
            if npts.get_untracked() != n {
                npts.set(n);
            }
        }
        if let (true, Some(n)) = (auto_nth.get(), b) {
            if nth.get_untracked() != n {
                nth.set(n);
            }
        }
    });

    // The chart, drawn when the snapshot changes while open.
    let hits = StoredValue::new(Hits::new());
    let dpr = StoredValue::new(1.0f64);
    let chart = Memo::new(move |_| snapshot.with(|s| s.chart.clone()));
    Effect::new(move |_| {
        viewport.track();
        if !open.get() {
            return;
        }
        let Some(c) = canvas.get() else { return };
        chart.with(|s| {
            let r = Scale::from_ratio(web_sys::window().map_or(1.0, |w| w.device_pixel_ratio()));
            let css = (
                c.client_width().max(0) as u32,
                c.client_height().max(0) as u32,
            );
            let (w, h) = r.size(css);
            if w == 0 || h == 0 {
                return;
            }
            let (pic, drawn) =
                crate::plot::record::record((w, h), |root| plot::accuracy::draw(root, s, r));
            // Every text drawn (`data-texts`), as the other charts publish it.
            super::paint::queue_texts(&c, pic.texts());
            super::canvas::replay(&c, pic);
            if let Ok(hh) = drawn {
                // Where each point went, CSS px (for the browser tests).
                let json: Vec<serde_json::Value> = hh
                    .iter()
                    .map(|(k, (x, y))| {
                        let p = &s.points[*k];
                        serde_json::json!({
                            "method": p.method.key(),
                            "tol": fmt_tol(p.tol),
                            "x": f64::from(*x) / r.0,
                            "y": f64::from(*y) / r.0,
                        })
                    })
                    .collect();
                let _ = c.set_attribute("data-hits", &serde_json::Value::from(json).to_string());
                hits.set_value(hh);
            }
            dpr.set_value(r.0);
        });
    });
    let on_click = move |ev: leptos::ev::MouseEvent| {
        let r = dpr.get_value();
        let at = (
            (f64::from(ev.offset_x()) * r) as i32,
            (f64::from(ev.offset_y()) * r) as i32,
        );
        let Some(k) = hits.with_value(|h| plot::accuracy::nearest(h, at, (12.0 * r) as i32)) else {
            return;
        };
        let Some(p) = snapshot.with_untracked(|s| s.chart.points.get(k).copied()) else {
            return;
        };
        opts.update(|o| {
            o.method = p.method;
            o.tol = p.tol;
        });
    };
    let points = move || snapshot.with(|s| s.chart.points.len().to_string());
    let current_attr = move || {
        snapshot.with(|s| {
            s.current
                .map(|c| format!("{},{}", c.method.key(), fmt_tol(c.tol)))
        })
    };
    let reference_text = move || {
        snapshot.with(|s| match (s.reference, s.no_equilibrium) {
            (Some(r), _) => {
                let cost = match r.micros {
                    Some(t) => {
                        let times = r
                            .newton_micros
                            .map(|n| format!(", {}× Newton at 1e-14", sig(t / n, 2)))
                            .unwrap_or_default();
                        format!("{} µs per solve{times}", sig(t, 2))
                    }
                    None => "timing…".to_string(),
                };
                format!(
                    "Reference θ = {}° (double-double Newton, ~32 digits; {} steps, {} evaluations): {cost}.",
                    sig(r.theta_deg, 16),
                    r.iterations,
                    r.evaluations,
                )
            }
            (None, true) => "No equilibrium at this voltage: nothing to measure.".to_string(),
            (None, false) => "Solving the reference…".to_string(),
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
    let res_table = move |which: &'static str| {
        move || {
            snapshot.with(|s| {
                let (rows, chosen, now) = if which == "npts" {
                    (&s.sweep, s.auto_npts, npts.get())
                } else {
                    (&s.energy, s.auto_nth, nth.get())
                };
                rows.iter()
                    .map(|r| {
                        let mark = match (r.n == now, Some(r.n) == chosen) {
                            (true, true) => " ◀ auto",
                            (true, false) => " ◀",
                            (false, true) => " (auto)",
                            _ => "",
                        };
                        view! {
                            <tr class:now=r.n == now>
                                <th scope="row">{r.n}{mark}</th>
                                <td>{r.err_deg.map_or("…".to_string(), |e| format!("{}°", err_text(e)))}</td>
                                <td>{r.err_px.map_or("—".to_string(), err_text)}</td>
                                <td>{r.ms.map_or("…".to_string(), ms_text)}</td>
                            </tr>
                        }
                    })
                    .collect_view()
            })
        }
    };

    // The two resolution tables (θ–V sweep points, energy-chart points):
    // the same columns, each with its own "auto" switch.
    let res_section = move |which: &'static str| {
        let (testid, caption, auto, auto_id, last_col) = if which == "npts" {
            (
                "accuracy-sweep",
                "θ–V sweep: worst interpolation error at the midpoints ",
                auto_npts,
                "auto-npts",
                "sweep",
            )
        } else {
            (
                "accuracy-energy",
                "Energy chart: error of the plotted minimum ",
                auto_nth,
                "auto-nth",
                "curves",
            )
        };
        view! {
            <table class="compare-table" data-testid=testid>
                <caption>
                    {caption}
                    <label class="check">
                        <input
                            type="checkbox"
                            data-testid=auto_id
                            prop:checked=move || auto.get()
                            on:change=move |ev| auto.set(event_target_checked(&ev))
                        />
                        {format!("auto {which}")}
                    </label>
                </caption>
                <thead>
                    <tr>
                        <th scope="col">{which}</th>
                        <th scope="col">"error"</th>
                        <th scope="col">"px"</th>
                        <th scope="col">{last_col}</th>
                    </tr>
                </thead>
                <tbody>{res_table(which)}</tbody>
            </table>
            {(which == "npts").then(|| view! {
                <p class="note" data-testid="accuracy-sweep-note">
                    "Near pull-in the error need not fall as npts grows: the worst midpoint is in the "
                    "last step before the fold, where θ rises like √(V_pull-in − V). How close the "
                    "last sample lands to the fold depends on how the npts voltages fall against it, "
                    "so a sweep with more points can step past the fold differently, end nearer to it "
                    "and meet a steeper piece of the curve. Away from the fold the error falls as 1/npts²."
                </p>
            })}
        }
    };

    view! {
        <fieldset class="group">
            <legend>"Solver accuracy"</legend>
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
                <dd data-testid="solve-time">{solve_time}</dd>
                <dt>"|θ − θref| / θref"</dt>
                <dd data-testid="theta-error">{theta_error}</dd>
            </dl>
            <details
                class="acc-details"
                node_ref=details
                data-testid="accuracy-details"
                data-measurements=move || batches.get().to_string()
                data-state=move || state.get()
                data-longest-chunk=move || format!("{:.1}", longest_ms.get())
                on:toggle=on_toggle
            >
                <summary>"Accuracy vs time"</summary>
                <p class="note" data-testid="accuracy-reference">{reference_text}</p>
                <canvas
                    node_ref=canvas
                    class="chart-accuracy"
                    data-testid="chart-accuracy"
                    data-points=points
                    data-current=current_attr
                    role="img"
                    aria-label="Relative error in θ against measured time per solve, one series per method over tolerances 1e-2 to 1e-14, log axes; click a point to use that method and tolerance"
                    on:click=on_click
                ></canvas>
                <ul class="legend" aria-label="Methods">
                    {Method::ALL
                        .into_iter()
                        .map(|m| {
                            let css = format!("background:{}", plot::css_hex(plot::accuracy::colour(m)));
                            view! {
                                <li>
                                    <span class="swatch" style=css></span>
                                    {m.key()}
                                </li>
                            }
                        })
                        .collect_view()}
                </ul>
                <p class="note">
                    "Each series runs from tol 1e-2 (left, top) to 1e-14. Errors are against the "
                    "double-double reference; exact answers sit hollow on the “0 (exact)” line. "
                    "Golden compares energies, so it stops near √ε. Ring: the current setting. "
                    "Click a point to use it. Times: median of " {ROUNDS} " batches, page clock."
                </p>
                {res_section("npts")}
                {res_section("nth")}
                <p class="note">
                    "px: the error in pixels of the chart as drawn (θ–V: its automatic θ range). "
                    "Auto picks the fewest points below one pixel, while this panel is open."
                </p>
            </details>
            <Show when=move || derived.model.with(|m| m.as_ref().is_ok_and(|m| m.scene.has(crate::model::Effect::Inertia)))>
                <super::dynamics_accuracy::DynamicsAccuracy />
            </Show>
        </fieldset>
    }
}
