//! The solver accuracy panel: tolerance, method and the two charts'
//! resolutions, and what each costs, measured against a true reference.
//!
//! The controls and the solver's own counts (iterations, evaluations) are
//! always shown. The measurements live in "Accuracy vs time", a
//! `<details>`: they run only while it is open, in chunks of at most
//! [`CHUNK_MS`] that end before the next frame, at background priority
//! (`super::slices::next_slice`), so input and frames come between
//! chunks, and they stop at the next chunk once it is closed. Every timed
//! batch of solves adds one to `data-measurements` on the `<details>`
//! (`data-state` is `running`, `done` or `paused`; `data-longest-chunk`
//! is the longest chunk so far, ms).
//!
//! What is measured (errors by [`crate::analysis::accuracy`], times here with
//! the page clock, `performance.now()`, median of [`ROUNDS`] batches of
//! repeats, each batch ≥ [`BATCH_MS`] as the clock ticks in 0.1 ms):
//!
//! * every method × tolerance of [`TOLS`]: |θ − θ_ref|/θ_ref against the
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
use super::state::{
    now_ms, Accuracy, Debounce, Derived, EnergyPoints, SweepPoints, VMax, Viewport,
};
use crate::analysis::accuracy::{self, options, CurveError, Row, TOLS};
use crate::analysis::curves::{energy_curves, theta_v_curve};
use crate::analysis::reference::Reference;
use crate::analysis::Solution;
use crate::model::Model;
use crate::numerics::solver::{Method, Options};
use crate::plot;
use crate::plot::accuracy::{AccuracyChart, Hits, Point};
use crate::plot::energy::EnergyChart;
use crate::plot::format::{sig, tol as fmt_tol};
use crate::plot::theta_v::{Axes, Window};
use crate::plot::Scale;
use crate::share::{self, NPTS_RANGE, NTH_RANGE};

/// Work per chunk before yielding to the browser, ms.
const CHUNK_MS: f64 = 3.0;
/// Shortest timed batch, ms (the page clock ticks in 0.1 ms).
const BATCH_MS: f64 = 1.0;
/// Batches per measured item (the time shown is their median).
const ROUNDS: usize = 9;
/// Results are shown at most this often while measuring, ms.
const PUBLISH_MS: f64 = 150.0;
/// θ–V sweep resolutions measured (npts).
pub const NPTS_CANDIDATES: [usize; 9] = [11, 21, 41, 81, 161, 301, 601, 1201, 2401];
/// Energy chart resolutions measured (nth).
pub const NTH_CANDIDATES: [usize; 8] = [11, 21, 51, 101, 201, 401, 801, 1601];

/// Repeated timing of one computation: calibrated to batches of at least
/// [`BATCH_MS`], then one batch per visit.
#[derive(Clone, Debug, Default)]
struct Timer {
    reps: u32,
    calibrated: bool,
    /// ms per run, one per batch.
    samples: Vec<f64>,
}

impl Timer {
    /// Times one batch of `run`.
    fn batch(&mut self, mut run: impl FnMut()) {
        let reps = self.reps.max(1);
        let t0 = now_ms();
        for _ in 0..reps {
            run();
        }
        let dt = now_ms() - t0;
        if !self.calibrated {
            // The first long-enough batch is discarded too: it pays for
            // the browser's tier-up compilation of the hot code.
            if dt < BATCH_MS && reps < 1 << 20 {
                let grow = if dt < 0.2 {
                    8.0
                } else {
                    (1.3 * BATCH_MS / dt).ceil()
                };
                self.reps = ((f64::from(reps) * grow) as u32).min(1 << 20);
            } else {
                self.reps = reps;
                self.calibrated = true;
            }
            return;
        }
        if dt < 0.5 * BATCH_MS && reps < 1 << 20 {
            // Calibrated on a hiccup: the batch is too short for the
            // clock. Grow it, and keep nothing from this one.
            self.reps = (reps * 4).min(1 << 20);
            return;
        }
        self.samples.push(dt / f64::from(reps));
    }

    /// Median ms per run.
    fn median(&self) -> Option<f64> {
        if self.samples.is_empty() {
            return None;
        }
        let mut s = self.samples.clone();
        s.sort_by(f64::total_cmp);
        Some(s[s.len() / 2])
    }

    /// Samples so far (calibration counts as none).
    fn count(&self) -> usize {
        self.samples.len()
    }
}

/// What the measurements depend on.
#[derive(Clone, Debug, PartialEq)]
struct Inputs {
    model: Model,
    v_kv: f64,
    opts: Options,
    v_max: f64,
    /// The energy chart's range and the solved θ, rad (None without an
    /// equilibrium).
    energy: Option<(f64, f64)>,
}

/// The method × tolerance table and the reference (per design and V).
#[derive(Clone, Debug)]
struct Grid {
    key: (Model, f64),
    /// Newton at 1e-14 (the reference's start), None without an equilibrium.
    near: Option<Option<f64>>,
    reference: Option<Option<Reference>>,
    ref_timer: Timer,
    rows: Vec<Row>,
    timers: Vec<Timer>,
}

/// The current setting (per design, V and options).
#[derive(Clone, Debug)]
struct Current {
    key: (Model, f64, Options),
    /// Index in the grid's rows, if the setting is one of them.
    in_grid: Option<usize>,
    row: Option<Row>,
    timer: Timer,
}

/// A resolution's errors and times per candidate.
#[derive(Clone, Debug)]
struct Resolution<K, E> {
    key: K,
    errs: Vec<Option<E>>,
    timers: Vec<Timer>,
}

impl<K, E> Resolution<K, E> {
    fn new(key: K, n: usize) -> Self {
        Resolution {
            key,
            errs: (0..n).map(|_| None).collect(),
            timers: vec![Timer::default(); n],
        }
    }
}

type SweepKey = (Model, f64, Options);
type EnergyKey = (Model, f64, Options, Option<(f64, f64)>);

/// All measurements, and what to do next.
#[derive(Debug, Default)]
struct Engine {
    inputs: Option<Inputs>,
    grid: Option<Grid>,
    current: Option<Current>,
    sweep: Option<Resolution<SweepKey, CurveError>>,
    energy: Option<Resolution<EnergyKey, f64>>,
    /// Timed batches run since the page loaded (`data-measurements`).
    batches: u32,
    /// Batch sizes of the last table (a new design or V starts from them).
    prev_reps: Vec<u32>,
    /// The last complete chart and reference, shown while a new design's
    /// table is measured (so dragging does not empty the chart).
    last_chart: Option<(AccuracyChart, Option<RefView>)>,
}

/// Which timer to visit next.
#[derive(Clone, Copy, Debug)]
enum Item {
    Row(usize),
    Reference,
    Current,
    Sweep(usize),
    Energy(usize),
}

impl Engine {
    /// New inputs: keeps every measurement they do not change.
    fn set_inputs(&mut self, i: Inputs) {
        let gk = (i.model, i.v_kv);
        if self.grid.as_ref().is_none_or(|g| g.key != gk) {
            if let Some(g) = &self.grid {
                if g.timers.iter().all(|t| t.calibrated) && !g.timers.is_empty() {
                    self.prev_reps = g
                        .timers
                        .iter()
                        .map(|t| t.reps)
                        .chain([g.ref_timer.reps])
                        .collect();
                }
            }
            self.grid = Some(Grid {
                key: gk,
                near: None,
                reference: None,
                ref_timer: Timer::default(),
                rows: Vec::new(),
                timers: Vec::new(),
            });
        }
        let ck = (i.model, i.v_kv, i.opts);
        if self.current.as_ref().is_none_or(|c| c.key != ck) {
            self.current = Some(Current {
                key: ck,
                in_grid: None,
                row: None,
                timer: Timer::default(),
            });
        }
        let sk = (i.model, i.v_max, i.opts);
        if self.sweep.as_ref().is_none_or(|r| r.key != sk) {
            self.sweep = Some(Resolution::new(sk, NPTS_CANDIDATES.len()));
        }
        let ek = (i.model, i.v_kv, i.opts, i.energy);
        if self.energy.as_ref().is_none_or(|r| r.key != ek) {
            self.energy = Some(Resolution::new(ek, NTH_CANDIDATES.len()));
        }
        self.inputs = Some(i);
    }

    /// Does one unit of work (one untimed computation or one timed batch).
    /// False when everything is measured.
    fn step(&mut self) -> bool {
        let Some(i) = self.inputs.clone() else {
            return false;
        };
        let (Some(g), Some(cur), Some(sw), Some(en)) = (
            self.grid.as_mut(),
            self.current.as_mut(),
            self.sweep.as_mut(),
            self.energy.as_mut(),
        ) else {
            return false;
        };
        let m = &i.model;
        let v = i.v_kv;
        // Untimed first: the reference, then the table, then the setting.
        let Some(near) = g.near else {
            g.near = Some(
                m.solve(v, &options(Method::Newton, 1e-14))
                    .state()
                    .map(|s| s.theta_rad),
            );
            return true;
        };
        let Some(reference) = g.reference else {
            g.reference = Some(near.and_then(|t| m.reference(v, t)));
            return true;
        };
        if let (Some(r), true) = (reference, g.rows.is_empty()) {
            g.rows = m.accuracy_rows(v, r.theta_rad, &Method::ALL, &TOLS);
            g.timers = vec![Timer::default(); g.rows.len()];
            // Start from the last table's batch sizes (already past the
            // browser's tier-up: no calibration needed).
            if self.prev_reps.len() == g.rows.len() + 1 {
                for (t, &r) in g
                    .timers
                    .iter_mut()
                    .chain([&mut g.ref_timer])
                    .zip(&self.prev_reps)
                {
                    t.reps = r;
                    t.calibrated = true;
                }
            }
            return true;
        }
        if cur.row.is_none() {
            let o = i.opts;
            cur.in_grid = g
                .rows
                .iter()
                .position(|r| r.method == o.method && r.tol == o.tol);
            cur.row = Some(match cur.in_grid {
                Some(k) => g.rows[k],
                None => {
                    let mut r = m.accuracy_rows(
                        v,
                        reference.map_or(0.0, |r| r.theta_rad),
                        &[o.method],
                        &[o.tol],
                    )[0];
                    if reference.is_none() {
                        r.rel_error = None;
                    }
                    r
                }
            });
            return true;
        }
        // Then the timer with the fewest samples, in this order.
        let mut best: Option<(usize, Item)> = None;
        let mut consider = |n: usize, it: Item| {
            if n < ROUNDS && best.is_none_or(|(b, _)| n < b) {
                best = Some((n, it));
            }
        };
        for (k, (t, r)) in g.timers.iter().zip(&g.rows).enumerate() {
            if r.theta_rad.is_some() {
                consider(t.count(), Item::Row(k));
            }
        }
        if reference.is_some() {
            consider(g.ref_timer.count(), Item::Reference);
        }
        if cur.in_grid.is_none() && cur.row.is_some_and(|r| r.theta_rad.is_some()) {
            consider(cur.timer.count(), Item::Current);
        }
        for (k, t) in sw.timers.iter().enumerate() {
            consider(t.count(), Item::Sweep(k));
        }
        if i.energy.is_some() {
            for (k, t) in en.timers.iter().enumerate() {
                consider(t.count(), Item::Energy(k));
            }
        }
        let Some((_, item)) = best else { return false };
        match item {
            Item::Row(k) => {
                let o = options(g.rows[k].method, g.rows[k].tol);
                g.timers[k].batch(|| {
                    std::hint::black_box(m.solve(v, &o));
                });
            }
            Item::Reference => {
                let t = near.unwrap_or(0.0);
                g.ref_timer.batch(|| {
                    std::hint::black_box(m.reference(v, t));
                });
            }
            Item::Current => {
                let o = i.opts;
                cur.timer.batch(|| {
                    std::hint::black_box(m.solve(v, &o));
                });
            }
            Item::Sweep(k) => {
                let n = NPTS_CANDIDATES[k];
                if sw.errs[k].is_none() {
                    sw.errs[k] = Some(m.curve_error(i.v_max, n, &i.opts));
                    return true;
                }
                let o = i.opts;
                sw.timers[k].batch(|| drop(std::hint::black_box(theta_v_curve(m, i.v_max, n, &o))));
            }
            Item::Energy(k) => {
                let n = NTH_CANDIDATES[k];
                let Some((hi, eq)) = i.energy else {
                    return true;
                };
                if en.errs[k].is_none() {
                    en.errs[k] = Some(m.energy_min_error(v, hi, n, eq));
                    return true;
                }
                en.timers[k].batch(|| {
                    drop(std::hint::black_box(EnergyChart::new(
                        energy_curves(m, v, hi, n, Some(eq)),
                        None,
                    )))
                });
            }
        }
        self.batches += 1;
        true
    }

    /// What the panel shows now.
    fn snapshot(&mut self, px: Px) -> Snapshot {
        let mut out = Snapshot::default();
        if let Some(g) = &self.grid {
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
            if let Some(c) = &self.current {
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
        if let Some(s) = &self.sweep {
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
        if let Some(e) = &self.energy {
            if self.inputs.as_ref().is_some_and(|i| i.energy.is_some()) {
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

/// The measuring machinery shared by the effects and the timeouts.
#[derive(Clone)]
struct Runner {
    engine: Rc<RefCell<Engine>>,
    scheduled: Rc<Cell<bool>>,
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

    /// Queues a chunk unless one is queued.
    fn schedule(&self) {
        if self.scheduled.replace(true) {
            return;
        }
        let me = self.clone();
        super::slices::next_slice(move || me.chunk());
    }

    fn publish(&self) {
        self.last_publish.set(now_ms());
        let px = (self.px)();
        let snap = self.engine.borrow_mut().snapshot(px);
        if self.snapshot.with_untracked(|s| *s != snap) {
            self.snapshot.set(snap);
        }
    }

    /// Runs for about [`CHUNK_MS`], then yields (queues the next chunk).
    fn chunk(&self) {
        self.scheduled.set(false);
        if !self.is_open() {
            self.state.set("paused");
            return;
        }
        // Cut to end before the next frame, or after it (`ui::slices`).
        let Some(budget) = super::slices::slice_budget(CHUNK_MS) else {
            self.schedule();
            return;
        };
        let t0 = now_ms();
        let mut more = true;
        {
            let mut e = self.engine.borrow_mut();
            while more && now_ms() - t0 < budget {
                more = e.step();
            }
        }
        let dt = now_ms() - t0;
        if dt > self.longest.get() {
            self.longest.set(dt);
            self.longest_ms.set((dt * 10.0).round() / 10.0);
        }
        let n = self.engine.borrow().batches;
        if self.batches.get_untracked() != n {
            self.batches.set(n);
        }
        if !more || now_ms() - self.last_publish.get() > PUBLISH_MS {
            self.publish();
        }
        if more {
            if self.state.get_untracked() != "running" {
                self.state.set("running");
            }
            self.schedule();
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
        let energy_span = derived.energy.with_untracked(|e| {
            e.as_ref()
                .map(|e| e.value.curves.reach_rad().abs().to_degrees())
        });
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
        scheduled: Rc::new(Cell::new(false)),
        last_publish: Rc::new(Cell::new(0.0)),
        longest: Rc::new(Cell::new(0.0)),
        details,
        snapshot,
        batches,
        state,
        longest_ms,
        px: Rc::new(px),
    };
    // New inputs: the engine keeps what they leave valid and carries on
    // (only while open; the inputs are cheap to hand over).
    {
        let runner = runner.clone();
        Effect::new(move |_| {
            let Ok(model) = derived.model.get() else {
                return;
            };
            // The range the energy chart samples (held along a drag).
            let reach = derived
                .energy
                .with(|e| e.as_ref().map(|e| e.value.curves.reach_rad()));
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
            runner.engine.borrow_mut().set_inputs(inputs);
            if open.get_untracked() {
                // Said at once: the first slice may wait for a frame, and
                // until it runs the table is the old design's. (A change
                // that leaves nothing to do is "done" again after it.)
                if state.get_untracked() != "running" {
                    state.set("running");
                }
                runner.schedule();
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
                runner.schedule();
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
