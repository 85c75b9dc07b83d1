//! The design map on the page: one output
//! (`theta_deg`, `limit_kV`, `field_over_breakdown`) over a grid of two
//! parameters at the design's V, as a heatmap with contours
//! ([`crate::plot::map`]), the boundary lines where pull-in and breakdown
//! equal V ([`crate::design::boundary`], by continuation), the current
//! design marked, and the optimiser's path. Clicking a cell sets both
//! parameters to that cell's values. The axes' ranges are fields, as
//! `dea map --x KEY:FROM:TO:N` takes them, and the open map is in the
//! link ([`MapLink`]: `map`, `map_out`, `map_n`), so a shared link opens
//! it as it was.
//!
//! **Off the critical path: chunks, not a Web Worker.** The map runs
//! only while its `<details>` is open, as a [`PanelJob`] of the page's one
//! runner ([`super::job`]): in slices of at most
//! [`super::slices::CHUNK_MS`] that end before the next frame is due, so
//! input and frames come between slices; a change of the design or V
//! restarts it at the next slice. Chunks rather than a worker because a worker needs
//! a second wasm entry point and message passing of the whole design and
//! scene, which Trunk builds only as a separate worker target; the cells
//! are independent and small (one solve each, tens of µs), so slicing
//! them costs nothing in speed and keeps one code path. Each cell is
//! [`crate::design::map::cell`], so it equals `dea map` bit for bit.
//! The cells come first, row by row, then the boundaries (one seed line
//! or one curve per slice). `data-testid="map-progress"` shows
//! the share of cells done (`data-value`, %), the `<details>` its
//! `data-state` (`running`, `done`, `paused`), `data-longest-chunk` (ms)
//! and `data-cells-per-s`.
//!
//! The longest single engine step (a cell, a continuation step, a seed
//! line's candidate) is `data-longest-step` (ms), the slices' 95th
//! percentile `data-chunk-p95` (ms: one slice preempted by another
//! process on a loaded machine sets the longest, not the percentile).
//!
//! **Optimise θ at the limit** runs an [`Optimizer`] over the map's two
//! parameters in slices of its own ([`super::job::drive`], one
//! objective evaluation per step), showing the iterations so far; a change
//! of the design (not V: the objective is at the limit voltage), the
//! scene, the accuracy or the axes restarts it from the new design.
//! `data-testid="map-optimum"` carries `data-state`, `data-longest-chunk`
//! and `data-longest-step` as the map does.

use std::cell::{Cell, RefCell};
use std::rc::Rc;
use std::time::Duration;

use leptos::html::{Canvas, Details};
use leptos::prelude::*;

use super::export::SaveButton;
use super::job::{drive, Hooks, PanelJob, Slice, Stepper};
use super::paint::keep_painted;
use super::slices::{ChunkStats, CHUNK_MS};
use super::state::{
    now_ms, Accuracy, Derived, Design, DesignNoV, Effects, MapLink, MapLinkView, Viewport,
};
use crate::design::boundary::{BoundaryTracer, Curve, MapBoundaries};
use crate::design::map::{
    cell, off_map_note, place, range_around, Axis, Cell as MapCell, MapOut, Place,
};
use crate::design::optimize::{
    check_keys, voltage_within_limit, OptProgress, OptimizeOptions, Optimizer,
};
use crate::model::params::{clip_echo, fmt_num, spec, ParamSpec, Params, SPECS};
use crate::model::Scene;
use crate::numerics::solver::Options;
use crate::plot::format::sig;
use crate::plot::map::{MapChart, MapHits};
use crate::share::{is_map_key, MapAxis, MAP_SIZES};

/// The chart is redrawn at most this often while computing, ms.
const PUBLISH_MS: f64 = 200.0;

/// One axis as chosen: a key and its range (as the link carries it).
type AxisSel = MapAxis;

/// Keys a map can have: positive geometry and material parameters in use.
fn map_keys(p: &Params, scene: Scene) -> Vec<&'static ParamSpec> {
    SPECS
        .iter()
        .filter(|s| is_map_key(s) && s.applies(p, &scene))
        .collect()
}

fn axis_sel(key: &'static str, p: &Params) -> AxisSel {
    // Around the design's value (÷3…×3, [`range_around`]), so that a map
    // opened on a design shows it.
    let sp = spec(key).expect("a map key");
    let (from, to) = range_around(sp, sp.value(p));
    AxisSel { key, from, to }
}

/// The map's axis of a selection with `n` values.
fn axis_of(a: &AxisSel, n: usize) -> Axis {
    Axis::over(spec(a.key).expect("a map key"), (a.from, a.to), n)
}

/// −1, 0, +1 per axis: where a point lies against the map, as drawn.
fn sides(p: Place) -> (i32, i32) {
    (p.x.sign(), p.y.sign())
}

/// What a map is computed from.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Inputs {
    base: Params,
    scene: Scene,
    out: MapOut,
    x: AxisSel,
    y: AxisSel,
    n: usize,
    opts: Options,
}

impl Inputs {
    fn axes(&self) -> (Axis, Axis) {
        (axis_of(&self.x, self.n), axis_of(&self.y, self.n))
    }

    /// What the cells depend on: not the design's own x and y (every
    /// cell sets them), nor V for `limit_kV`.
    fn cells_key(&self) -> Inputs {
        let mut k = *self;
        for a in [&self.x, &self.y] {
            if let Some(sp) = spec(a.key) {
                sp.put(&mut k.base, a.from);
            }
        }
        if self.out == MapOut::LimitKv {
            k.base.v_kv = 0.0;
        }
        k
    }
}

/// The map being computed.
#[derive(Default)]
struct Engine {
    inputs: Option<Inputs>,
    /// The cells so far, row by row (what `dea map` prints).
    cells: Vec<MapCell>,
    tracer: Option<BoundaryTracer>,
    bounds: MapBoundaries,
    /// Time spent on cells, ms, and cells computed in it.
    cells_ms: f64,
    cells_timed: usize,
}

impl Engine {
    fn total(&self) -> usize {
        self.inputs.map_or(0, |i| i.n * i.n)
    }

    /// The finished cells as `dea map` prints them (header and one row a
    /// cell, rows of x within y); None until every cell is done.
    fn csv(&self) -> Option<String> {
        let inp = self.inputs?;
        if self.cells.len() < self.total() {
            return None;
        }
        let mut csv = crate::export::map_header(inp.x.key, inp.y.key, inp.out);
        for c in &self.cells {
            crate::export::push_map_row(&mut csv, c);
        }
        Some(csv)
    }

    fn set_inputs(&mut self, new: Inputs) {
        if self.inputs.map(|o| o.cells_key()) != Some(new.cells_key()) {
            self.cells.clear();
            self.cells_ms = 0.0;
            self.cells_timed = 0;
        }
        if self.inputs != Some(new) || self.tracer.is_none() {
            let (ax, ay) = new.axes();
            self.tracer = Some(BoundaryTracer::new(
                &new.base, new.scene, &ax, &ay, &new.opts,
            ));
            self.bounds = MapBoundaries::default();
        }
        self.inputs = Some(new);
    }

    /// One piece of work; false when all is done. Cells first (a change
    /// of V alone keeps `limit_kV` cells and restarts only the lines),
    /// then the boundary lines.
    fn step(&mut self) -> bool {
        let Some(inp) = self.inputs else {
            return false;
        };
        let k = self.cells.len();
        if k < self.total() {
            let (ax, ay) = inp.axes();
            let (i, j) = (k % inp.n, k / inp.n);
            let t0 = now_ms();
            let c = cell(
                &inp.base,
                inp.out.scene(inp.scene),
                inp.out,
                (ax.spec.key, ax.value(i)),
                (ay.spec.key, ay.value(j)),
                &inp.opts,
            );
            self.cells_ms += now_ms() - t0;
            self.cells_timed += 1;
            self.cells.push(c);
            return true;
        }
        if let Some(t) = &mut self.tracer {
            if t.step() {
                return true;
            }
            self.bounds = t.out.clone();
            self.tracer = None;
        }
        false
    }

    fn busy(&self) -> bool {
        self.tracer.is_some() || self.cells.len() < self.total()
    }

    fn chart(&self, path: &[(f64, f64)]) -> Option<MapChart> {
        let inp = self.inputs?;
        let sp = |k: &str| spec(k).expect("a map key");
        let label = |k: &'static str| {
            let s = sp(k);
            if s.unit.is_empty() {
                k.to_string()
            } else {
                format!("{k} ({})", s.unit)
            }
        };
        let pieces = |cs: &[Curve]| {
            let mut out = Vec::new();
            for c in cs {
                let mut cur: Vec<(f64, f64)> = Vec::new();
                for p in &c.points {
                    if p.on_branch {
                        cur.push((p.at[0], p.at[1]));
                    } else if !cur.is_empty() {
                        out.push(std::mem::take(&mut cur));
                    }
                }
                if cur.len() >= 2 {
                    out.push(cur);
                }
            }
            out
        };
        // Boundaries of the current trace only when it is finished.
        let bounds = if self.tracer.is_some() {
            MapBoundaries::default()
        } else {
            self.bounds.clone()
        };
        let (ax, ay) = inp.axes();
        let current = (
            sp(inp.x.key).value(&inp.base),
            sp(inp.y.key).value(&inp.base),
        );
        let optimum_side = path.last().map_or((0, 0), |&e| sides(place(&ax, &ay, e)));
        Some(MapChart {
            x_label: label(inp.x.key),
            y_label: label(inp.y.key),
            out_label: match inp.out {
                MapOut::ThetaDeg => "θ (°)".into(),
                MapOut::LimitKv => "limit (kV)".into(),
                MapOut::FieldOverBreakdown => "E / E_b".into(),
            },
            x: (inp.x.from, inp.x.to),
            y: (inp.y.from, inp.y.to),
            nx: inp.n,
            ny: inp.n,
            values: self.cells[..self.cells.len() / inp.n * inp.n]
                .iter()
                .map(|c| c.value.filter(|v| v.is_finite()))
                .collect(),
            current: Some(current),
            pull_in: pieces(&bounds.pull_in),
            breakdown: pieces(&bounds.breakdown),
            path: path.to_vec(),
            current_side: sides(place(&ax, &ay, current)),
            optimum_side,
        })
    }
}

/// An optimisation's result as shown.
#[derive(Clone, Debug, PartialEq)]
struct OptView {
    keys: [&'static str; 2],
    /// The map's ranges it was searched within, and the keys whose
    /// optimum is at an end of them ("h_p0 at its lower end").
    ranges: [(f64, f64); 2],
    edges: Vec<String>,
    values: [f64; 2],
    theta_deg: f64,
    limit_kv: f64,
    by: &'static str,
    iterations: u32,
    status: &'static str,
    /// The optimiser's work (its slices added up) and wall time, ms.
    ms: f64,
    wall_ms: f64,
    path: Vec<(f64, f64)>,
}

/// What an optimisation depends on: the design without V (the objective
/// is taken at the limit voltage), the scene, the accuracy, the keys.
#[derive(Clone, Copy, Debug, PartialEq)]
struct OptKey {
    base: Params,
    scene: Scene,
    opts: Options,
    keys: [&'static str; 2],
    /// The map's ranges the optimum is searched within.
    ranges: [(f64, f64); 2],
}

impl OptKey {
    fn of(p: &Params, scene: Scene, opts: Options, axes: [AxisSel; 2]) -> OptKey {
        let mut base = *p;
        base.v_kv = 0.0;
        OptKey {
            base,
            scene,
            opts,
            keys: axes.map(|a| a.key),
            ranges: axes.map(|a| (a.from, a.to)),
        }
    }
}

/// What the map panel shows of its engine, and its timings.
#[derive(Clone)]
struct Runner {
    engine: Rc<RefCell<Engine>>,
    last_publish: Rc<Cell<f64>>,
    longest: Rc<Cell<f64>>,
    longest_step: Rc<Cell<f64>>,
    chunks: Rc<RefCell<ChunkStats>>,
    details: NodeRef<Details>,
    chart: RwSignal<Option<MapChart>>,
    progress: RwSignal<f64>,
    state: RwSignal<&'static str>,
    longest_ms: RwSignal<f64>,
    longest_step_ms: RwSignal<f64>,
    chunk_p95: RwSignal<f64>,
    /// Longest redraw (publish), ms.
    longest_publish: RwSignal<f64>,
    rate: RwSignal<f64>,
    path: RwSignal<Vec<(f64, f64)>>,
}

impl Stepper for Engine {
    fn step(&mut self) -> bool {
        Engine::step(self)
    }
}

impl Runner {
    fn is_open(&self) -> bool {
        self.details.get_untracked().is_some_and(|d| d.open())
    }

    /// The engine, run in slices while the panel is open.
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

    /// The progress bar (and, when work is pending, the state) from the
    /// engine as it stands: cheap, no drawing.
    fn show_progress(&self, e: &Engine) {
        let total = e.total().max(1);
        let pct = if e.busy() {
            (100.0 * e.cells.len() as f64 / total as f64)
                .floor()
                .min(99.0)
        } else {
            100.0
        };
        if self.progress.get_untracked() != pct {
            self.progress.set(pct);
        }
        if e.busy() && self.state.get_untracked() != "running" {
            self.state.set("running");
        }
    }

    fn publish(&self) {
        let t0 = now_ms();
        self.last_publish.set(t0);
        let e = self.engine.borrow();
        let c = self.path.with_untracked(|p| e.chart(p));
        if self.chart.with_untracked(|o| *o != c) {
            self.chart.set(c);
        }
        let p95 = (self.chunks.borrow().p95_ms() * 10.0).round() / 10.0;
        if self.chunk_p95.get_untracked() != p95 {
            self.chunk_p95.set(p95);
        }
        self.show_progress(&e);
        if e.cells_ms > 0.0 {
            let r = (e.cells_timed as f64 / e.cells_ms * 1e3).round();
            if self.rate.get_untracked() != r {
                self.rate.set(r);
            }
        }
        drop(e);
        let dt = now_ms() - t0;
        if dt > self.longest_publish.get_untracked() {
            self.longest_publish.set((dt * 10.0).round() / 10.0);
        }
    }

    /// After a slice: its timings, a redraw now and then, the state.
    fn after_slice(&self, s: Slice) {
        if s.longest_step_ms > self.longest_step.get() {
            self.longest_step.set(s.longest_step_ms);
            self.longest_step_ms
                .set((s.longest_step_ms * 100.0).round() / 100.0);
        }
        let dt = s.chunk_ms;
        self.chunks.borrow_mut().add(dt);
        if dt > self.longest.get() {
            self.longest.set(dt);
            self.longest_ms.set((dt * 10.0).round() / 10.0);
        }
        if s.done || now_ms() - self.last_publish.get() > PUBLISH_MS {
            // Drawing in a task of its own, so no task holds a slice and a
            // redraw.
            self.last_publish.set(now_ms());
            let me = self.clone();
            set_timeout(move || me.publish(), Duration::ZERO);
        }
        if !s.done {
            if self.state.get_untracked() != "running" {
                self.state.set("running");
            }
        } else if self.state.get_untracked() != "done" {
            self.state.set("done");
        }
    }
}

/// The design map panel (a `<details>`, closed by default).
#[component]
pub fn MapPanel() -> impl IntoView {
    let Design(design) = expect_context::<Design>();
    let Effects(effects) = expect_context::<Effects>();
    let Accuracy(opts) = expect_context::<Accuracy>();
    let Viewport(viewport) = expect_context::<Viewport>();
    let derived = expect_context::<Derived>();
    let start = design.get_untracked();
    // Open, over which axes, what and how fine: the link's `map`, `map_out`
    // and `map_n` (a link with `map` opens the panel).
    let MapLink(link_map) = expect_context::<MapLink>();
    let at_load = link_map.get_untracked();
    let (x0, y0) = match at_load.map {
        Some([a, b]) => (a, b),
        None => (axis_sel("h_a0", &start), axis_sel("h_p0", &start)),
    };
    let x = RwSignal::new(x0);
    let y = RwSignal::new(y0);
    let out = RwSignal::new(at_load.out);
    let n = RwSignal::new(at_load.n);
    let details = NodeRef::<Details>::new();
    let canvas = NodeRef::<Canvas>::new();
    let open = RwSignal::new(at_load.map.is_some());
    let chart = RwSignal::new(None::<MapChart>);
    let progress = RwSignal::new(0.0f64);
    let state = RwSignal::new("paused");
    let longest_ms = RwSignal::new(0.0f64);
    let longest_step_ms = RwSignal::new(0.0f64);
    let chunk_p95 = RwSignal::new(0.0f64);
    let longest_publish = RwSignal::new(0.0f64);
    let rate = RwSignal::new(0.0f64);
    let path = RwSignal::new(Vec::<(f64, f64)>::new());
    let optimum = RwSignal::new(None::<Result<OptView, String>>);
    // What "Use the optimum" did to V, if anything.
    let apply_note = RwSignal::new(None::<String>);
    // The axes' ranges typed by the user or given by a link (kept when the
    // map is opened again) rather than set around a design.
    let custom = RwSignal::new(at_load.map.is_some());
    let runner = Runner {
        engine: Rc::new(RefCell::new(Engine::default())),
        last_publish: Rc::new(Cell::new(0.0)),
        longest: Rc::new(Cell::new(0.0)),
        longest_step: Rc::new(Cell::new(0.0)),
        chunks: Rc::new(RefCell::new(ChunkStats::default())),
        details,
        chart,
        progress,
        state,
        longest_ms,
        longest_step_ms,
        chunk_p95,
        longest_publish,
        rate,
        path,
    };
    let job = runner.job();
    // New inputs restart what they change (cheap: nothing is computed here).
    {
        let (runner, job) = (runner.clone(), job.clone());
        Effect::new(move |_| {
            if derived.model.with(|m| m.is_err()) {
                return;
            }
            let inputs = Inputs {
                base: design.get(),
                scene: effects.get(),
                out: out.get(),
                x: x.get(),
                y: y.get(),
                n: n.get(),
                opts: opts.get(),
            };
            runner.engine.borrow_mut().set_inputs(inputs);
            if open.get_untracked() {
                // Not drawn here (this runs in the input's own task), nor
                // forced: a drag would redraw the whole map per input. The
                // slices redraw at most every PUBLISH_MS, in tasks of their
                // own. The state says at once that the map is out of date:
                // the first slice may wait for a frame.
                runner.show_progress(&runner.engine.borrow());
                job.run();
            }
        });
    }
    {
        let runner = runner.clone();
        Effect::new(move |_| {
            path.track();
            if open.get_untracked() {
                runner.publish();
            }
        });
    }
    let on_toggle = {
        let runner = runner.clone();
        let job = job.clone();
        move |_| {
            let is_open = runner.is_open();
            if is_open && !open.get_untracked() && !custom.get_untracked() {
                // Opened by the user over ranges no one chose: around the
                // design as it is now (typed since the page loaded), not
                // as it was at load.
                let p = design.get_untracked();
                let (xs, ys) = (x.get_untracked(), y.get_untracked());
                let (nx, ny) = (axis_sel(xs.key, &p), axis_sel(ys.key, &p));
                if nx != xs || ny != ys {
                    x.set(nx);
                    y.set(ny);
                    path.set(Vec::new());
                    optimum.set(None);
                }
            }
            open.set(is_open);
            if is_open {
                // The canvas had no size while closed: re-measure.
                viewport.update(|v| *v += 1);
                runner.publish();
                job.run();
            } else {
                state.set("paused");
            }
        }
    };
    // The panel into the link: its axes while open, its output and grid.
    Effect::new(move |_| {
        let v = MapLinkView {
            map: open.get().then(|| [x.get(), y.get()]),
            out: out.get(),
            n: n.get(),
        };
        if link_map.with_untracked(|l| *l != v) {
            link_map.set(v);
        }
    });
    // The link into the panel, when a link, an import or undo changes it.
    // `open` is set here too, before the toggle event, so the effect above
    // does not write the old state back meanwhile.
    Effect::new(move |_| {
        let l = link_map.get();
        untrack(|| {
            if let Some([a, b]) = l.map {
                if x.get() != a {
                    x.set(a);
                    custom.set(true);
                }
                if y.get() != b {
                    y.set(b);
                    custom.set(true);
                }
            }
            if out.get() != l.out {
                out.set(l.out);
            }
            if n.get() != l.n {
                n.set(l.n);
            }
            let want = l.map.is_some();
            if open.get() != want {
                open.set(want);
                if let Some(d) = details.get() {
                    d.set_open(want);
                }
            }
        });
    });
    // The chart, painted through the shared helper.
    let hits = StoredValue::new(MapHits::default());
    let data = Memo::new(move |_| if open.get() { chart.get() } else { None });
    keep_painted(canvas, data, move |area, m, sc| {
        if let Ok(h) = crate::plot::map::draw(area, m, sc) {
            hits.set_value(h);
            // For the browser tests: the plot (CSS px), the axes, the path.
            if let Some(c) = canvas.get_untracked() {
                let r = f64::from(c.width()) / f64::from(c.client_width().max(1));
                let (l, t, rr, b) = h.plot;
                let css = |v: i32| (f64::from(v) / r * 10.0).round() / 10.0;
                let _ = c.set_attribute(
                    "data-plot",
                    &format!("{},{},{},{}", css(l), css(t), css(rr), css(b)),
                );
                let axes = serde_json::json!({"x": [m.x.0, m.x.1], "y": [m.y.0, m.y.1], "n": m.nx});
                let _ = c.set_attribute("data-axes", &axes.to_string());
                let _ = c.set_attribute("data-path", &m.path.len().to_string());
                // The ring's and the optimum's centres (CSS px; empty when
                // off the map, then drawn as an edge arrow), which side of
                // the map each is on, the colour bar and its scale.
                let px = |p: Option<(i32, i32)>| {
                    p.map_or(String::new(), |(a, b)| format!("{},{}", css(a), css(b)))
                };
                let _ = c.set_attribute("data-current-px", &px(h.current));
                let _ = c.set_attribute("data-optimum-px", &px(h.optimum));
                let side = |s: (i32, i32)| format!("{},{}", s.0, s.1);
                let _ = c.set_attribute("data-current-side", &side(m.current_side));
                let _ = c.set_attribute("data-optimum-side", &side(m.optimum_side));
                let (b0, b1, b2, b3) = h.bar;
                let _ = c.set_attribute(
                    "data-bar",
                    &format!("{},{},{},{}", css(b0), css(b1), css(b2), css(b3)),
                );
                let scale = h.scale.map_or(String::new(), |s| {
                    format!("{},{},{}", s.lo, s.hi, if s.log { "log" } else { "linear" })
                });
                let _ = c.set_attribute("data-scale", &scale);
                let lines = m.pull_in.len() + m.breakdown.len();
                let _ = c.set_attribute("data-lines", &lines.to_string());
            }
        }
        None
    });
    // The finished map as a file: `dea map`'s CSV for the same axes, with
    // the design's link as its first line (as every export).
    let link = expect_context::<super::state::LinkSignals>();
    let save_csv = {
        let runner = runner.clone();
        move || match runner.engine.borrow().csv() {
            Some(t) => {
                let t =
                    crate::plot::meta::csv_link_comment(&super::export::design_link(&link)) + &t;
                super::export::save_text("dea-map.csv", "text/csv", &t)
            }
            None => "The map is not finished yet".into(),
        }
    };
    let on_click = move |ev: leptos::ev::MouseEvent| {
        let Some(c) = canvas.get_untracked() else {
            return;
        };
        let r = f64::from(c.width()) / f64::from(c.client_width().max(1));
        let at = (
            (f64::from(ev.offset_x()) * r) as i32,
            (f64::from(ev.offset_y()) * r) as i32,
        );
        let Some(m) = chart.get_untracked() else {
            return;
        };
        let Some(ij) = hits.with_value(|h| h.cell(&m, at)) else {
            return;
        };
        // The cell's values rounded to the map's resolution (0.571, not
        // 0.5710101010101010), as a user would type them.
        let (vx, vy) = MapHits::values(&m, ij);
        let (kx, ky) = (x.get_untracked().key, y.get_untracked().key);
        let round = |k: &str, r: (f64, f64), n: usize, v: f64| {
            spec(k).map_or(v, |sp| Axis::over(sp, r, n).round(v))
        };
        let (vx, vy) = (round(kx, m.x, m.nx, vx), round(ky, m.y, m.ny, vy));
        let mut p = design.get_untracked();
        if p.set(kx, vx).and_then(|_| p.set(ky, vy)).is_ok() {
            design.set(p);
        }
    };
    // The keys offered, as a memo: the options are rebuilt only when the
    // list changes, not on every change of the design (dragging V rebuilt
    // both selects' 18 options per input).
    let DesignNoV(no_v) = expect_context::<DesignNoV>();
    let keys = Memo::new(move |_| {
        map_keys(&no_v.get(), effects.get())
            .into_iter()
            .map(|s| s.key)
            .collect::<Vec<&'static str>>()
    });
    let key_select = move |which: RwSignal<AxisSel>, id: &'static str, label: &'static str| {
        let on_change = move |ev: leptos::ev::Event| {
            let v = event_target_value(&ev);
            if let Some(sp) = spec(&v) {
                which.set(axis_sel(sp.key, &design.get_untracked()));
                path.set(Vec::new());
                optimum.set(None);
            }
        };
        // The scene's keys, plus this axis's own if the scene does not use
        // it (a link may name one): the select shows what is mapped.
        let offered = Memo::new(move |_| {
            let mut k = keys.get();
            let own = which.with(|a| a.key);
            if !k.contains(&own) {
                k.push(own);
            }
            k
        });
        view! {
            <label class="map-field">
                {label}
                <select data-testid=id prop:value=move || which.get().key on:change=on_change>
                    {move || {
                        offered
                            .get()
                            .into_iter()
                            .map(|k| view! { <option value=k>{k}</option> })
                            .collect_view()
                    }}
                </select>
            </label>
        }
    };
    // The axes' ranges, as `dea map --x KEY:FROM:TO:N` takes them: each
    // end a value of the key (its range check), FROM below TO. Applied when
    // the text is committed (Enter or leaving the field), not per keystroke:
    // each change restarts the map.
    let range_error = RwSignal::new(None::<(&'static str, String)>);
    let range_field = move |which: RwSignal<AxisSel>,
                            is_from: bool,
                            id: &'static str,
                            axis: &'static str| {
        let on_change = move |ev: leptos::ev::Event| {
            let text = event_target_value(&ev);
            let a = which.get_untracked();
            let sp = spec(a.key).expect("a map key");
            let end = if is_from { "from" } else { "to" };
            let v = match sp.parse(&text) {
                Ok(v) => v,
                Err(e) => {
                    let msg = format!(
                        "{axis} {end} ({}): `{}` {}",
                        a.key,
                        clip_echo(&e.value),
                        e.message
                    );
                    range_error.set(Some((id, msg)));
                    return;
                }
            };
            let (from, to) = if is_from { (v, a.to) } else { (a.from, v) };
            if !(from < to) {
                let msg = format!(
                    "{axis} {end} ({}): {} must be below {} (the {} end)",
                    a.key,
                    fmt_num(from),
                    fmt_num(to),
                    if is_from { "to" } else { "from" }
                );
                range_error.set(Some((id, msg)));
                return;
            }
            range_error.set(None);
            custom.set(true);
            which.set(AxisSel {
                key: a.key,
                from,
                to,
            });
            path.set(Vec::new());
            optimum.set(None);
        };
        view! {
            <label class="map-field map-range-field">
                {if is_from { "from " } else { "to " }}
                <input
                    type="text"
                    inputmode="decimal"
                    size="7"
                    aria-label=format!("{axis} {}", if is_from { "from" } else { "to" })
                    data-testid=id
                    aria-invalid=move || range_error.with(|e| e.as_ref().is_some_and(|(f, _)| *f == id)).to_string()
                    prop:value=move || {
                        let a = which.get();
                        fmt_num(if is_from { a.from } else { a.to })
                    }
                    on:change=on_change
                />
            </label>
        }
    };
    // A new key resets its range, and with it any complaint about it.
    Effect::new(move |_| {
        x.track();
        y.track();
        range_error.set(None);
    });
    // The optimiser over the map's two parameters.
    let can_optimise = move || {
        let (a, b) = (x.get().key, y.get().key);
        check_keys(&no_v.get(), &[a, b]).is_ok()
    };
    let busy = RwSignal::new(false);
    // The running optimisation: its generation (a newer start makes older
    // slices stop), what it depends on, its progress; the longest slice
    // and step seen.
    let generation = StoredValue::new(0u64);
    let opt_key = StoredValue::new(None::<OptKey>);
    let opt_progress = RwSignal::new(None::<OptProgress>);
    let opt_state = RwSignal::new("idle");
    let opt_chunk = RwSignal::new(0.0f64);
    let opt_step = RwSignal::new(0.0f64);
    let opt_restarts = RwSignal::new(0u32);
    let opt_p95 = RwSignal::new(0.0f64);
    let opt_steps = RwSignal::new((0u64, 0u32));
    let current_key = move || {
        OptKey::of(
            &design.get_untracked(),
            effects.get_untracked(),
            opts.get_untracked(),
            [x.get_untracked(), y.get_untracked()],
        )
    };
    let start_opt = move |restarted: bool| {
        generation.update_value(|g| *g += 1);
        let me = generation.get_value();
        let key = current_key();
        let [a, b] = key.keys;
        optimum.set(None);
        path.set(Vec::new());
        apply_note.set(None);
        opt_restarts.set(if restarted {
            opt_restarts.get_untracked() + 1
        } else {
            0
        });
        // Within the map's ranges, so that the optimum is on the map.
        let o = Optimizer::new(
            &design.get_untracked(),
            key.scene,
            &[a, b],
            None,
            &key.opts,
            &OptimizeOptions::default(),
        )
        .and_then(|o| o.within(&key.ranges));
        let o = match o {
            Ok(o) => o,
            Err(e) => {
                opt_key.set_value(None);
                optimum.set(Some(Err(e.to_string())));
                busy.set(false);
                opt_state.set("done");
                return;
            }
        };
        opt_key.set_value(Some(key));
        busy.set(true);
        opt_state.set("running");
        opt_progress.set(None);
        let t0 = now_ms();
        drive(
            o,
            Optimizer::step,
            move || generation.get_value() == me,
            move |o: &Optimizer, s| {
                if s.chunk_ms > opt_chunk.get_untracked() {
                    opt_chunk.set(s.chunk_ms);
                }
                if s.longest_step_ms > opt_step.get_untracked() {
                    opt_step.set(s.longest_step_ms);
                }
                opt_p95.set(s.chunk_p95_ms);
                opt_steps.set((s.steps, s.slow_steps));
                opt_progress.set(Some(o.progress()));
            },
            move |mut o, total| {
                let wall_ms = now_ms() - t0;
                opt_key.set_value(None);
                opt_progress.set(None);
                if let Some(r) = o.take_result() {
                    let v = r.map(|o| OptView {
                        ranges: key.ranges,
                        edges: o
                            .keys
                            .iter()
                            .zip(&o.at_bound)
                            .filter_map(|(k, b)| b.map(|b| format!("{k} at its {} end", b.key())))
                            .collect(),
                        keys: [a, b],
                        values: [o.values[0], o.values[1]],
                        theta_deg: o.objective.theta_rad.to_degrees(),
                        limit_kv: o.objective.limit_kv,
                        by: o.objective.by.key(),
                        iterations: o.iterations,
                        status: o.status.key(),
                        ms: total.work_ms,
                        wall_ms,
                        path: o.path.iter().map(|(v, _)| (v[0], v[1])).collect(),
                    });
                    path.set(v.as_ref().map(|v| v.path.clone()).unwrap_or_default());
                    optimum.set(Some(v.map_err(|e| e.to_string())));
                }
                busy.set(false);
                opt_state.set("done");
            },
        );
    };
    let on_optimise = move |_| start_opt(false);
    // A new design (not V alone), scene, accuracy or axis while the
    // optimiser runs: restart it from there (or stop, if the axes cannot
    // be optimised).
    Effect::new(move |_| {
        let key = OptKey::of(&design.get(), effects.get(), opts.get(), [x.get(), y.get()]);
        if let Some(k) = opt_key.get_value() {
            if k != key {
                if check_keys(&design.get_untracked(), &key.keys).is_ok() {
                    start_opt(true);
                } else {
                    generation.update_value(|g| *g += 1);
                    opt_key.set_value(None);
                    opt_progress.set(None);
                    busy.set(false);
                    opt_state.set("done");
                }
            }
        }
    });
    // The optimum into the design, and V below the optimum's limit when
    // it was past it (breakdown or pull-in of the new design), said so.
    let apply = move |_| {
        if let Some(Ok(v)) = optimum.get_untracked() {
            let mut p = design.get_untracked();
            for (k, val) in v.keys.iter().zip(v.values) {
                let _ = p.set(k, val);
            }
            let step = spec("V").map_or(0.01, |s| s.step);
            let old = p.v_kv;
            let (new_v, lowered) = voltage_within_limit(old, v.limit_kv, step);
            if lowered && p.set("V", new_v).is_ok() {
                apply_note.set(Some(format!(
                    "V lowered from {} to {} kV: the optimum's limit ({}) is {} kV.",
                    fmt_num(old),
                    fmt_num(new_v),
                    v.by.replace('_', "-"),
                    sig(v.limit_kv, 4)
                )));
            } else {
                apply_note.set(None);
            }
            design.set(p);
        }
    };
    let optimum_text = move || {
        match optimum.get() {
        None if busy.get() => match opt_progress.get() {
            Some(p) => format!(
                "optimising… iteration {}, {} evaluations, θ = {}°{}",
                p.iterations,
                p.evaluations,
                sig(p.theta_rad.to_degrees(), 5),
                if opt_restarts.get() > 0 { " (restarted: the design changed)" } else { "" }
            ),
            None => "optimising…".to_string(),
        },
        None => String::new(),
        Some(Err(e)) => e,
        Some(Ok(v)) => format!(
            "{} = {}, {} = {}: θ = {}° at {} kV (limited by {}), the best within the map's ranges ({} {}–{}, {} {}–{}){}; {} iterations ({}), {} ms of work ({} ms on the clock, in slices)",
            v.keys[0],
            sig(v.values[0], 5),
            v.keys[1],
            sig(v.values[1], 5),
            sig(v.theta_deg, 5),
            sig(v.limit_kv, 4),
            v.by,
            v.keys[0],
            fmt_num(v.ranges[0].0),
            fmt_num(v.ranges[0].1),
            v.keys[1],
            fmt_num(v.ranges[1].0),
            fmt_num(v.ranges[1].1),
            if v.edges.is_empty() {
                String::new()
            } else {
                format!(
                    "; on the map's edge ({}): a wider range may do better",
                    v.edges.join(", ")
                )
            },
            v.iterations,
            v.status,
            sig(v.ms, 3),
            sig(v.wall_ms, 3)
        ),
    }
    };
    let optimum_value = move || match optimum.get() {
        Some(Ok(v)) => Some(format!("{}", v.theta_deg)),
        _ => None,
    };
    let optimum_limit = move || match optimum.get() {
        Some(Ok(v)) => Some(format!("{}", v.limit_kv)),
        _ => None,
    };
    let optimum_at = move || match optimum.get() {
        Some(Ok(v)) => Some(format!("{},{}", v.values[0], v.values[1])),
        _ => None,
    };
    // Where the design and the optimum are against the map, in words when
    // off it (the chart draws an arrow at the edge).
    let off_map = Memo::new(move |_| {
        let (xs, ys, nn) = (x.get(), y.get(), n.get());
        let (ax, ay) = (axis_of(&xs, nn), axis_of(&ys, nn));
        let here = no_v.with(|p| {
            (
                spec(xs.key).map_or(f64::NAN, |s| s.value(p)),
                spec(ys.key).map_or(f64::NAN, |s| s.value(p)),
            )
        });
        let mut notes = Vec::new();
        let design_on = place(&ax, &ay, here).on_map();
        if let Some(t) = off_map_note(&ax, &ay, here, "This design") {
            notes.push(t);
        }
        if let Some(Ok(v)) = optimum.get() {
            if let Some(t) = off_map_note(&ax, &ay, (v.values[0], v.values[1]), "The optimum") {
                notes.push(t);
            }
        }
        (design_on, notes.join(" "))
    });
    let centre = move |_| {
        let p = design.get_untracked();
        x.set(axis_sel(x.get_untracked().key, &p));
        y.set(axis_sel(y.get_untracked().key, &p));
        custom.set(false);
        range_error.set(None);
        path.set(Vec::new());
        optimum.set(None);
    };

    view! {
        <details
            class="map-details"
            node_ref=details
            open=at_load.map.is_some()
            data-testid="map-details"
            data-state=move || state.get()
            data-longest-chunk=move || format!("{:.1}", longest_ms.get())
            data-longest-step=move || format!("{:.2}", longest_step_ms.get())
            data-chunk-p95=move || format!("{:.1}", chunk_p95.get())
            data-cells-per-s=move || rate.get().to_string()
            data-longest-publish=move || format!("{:.1}", longest_publish.get())
            on:toggle=on_toggle
        >
            <summary>"Design map"</summary>
            <div class="map-controls">
                {key_select(x, "map-x", "x ")}
                {key_select(y, "map-y", "y ")}
                <label class="map-field">
                    "output "
                    <select
                        data-testid="map-out"
                        prop:value=move || out.get().key()
                        on:change=move |ev| {
                            if let Some(o) = MapOut::parse(&event_target_value(&ev)) {
                                out.set(o);
                            }
                        }
                    >
                        {MapOut::ALL
                            .into_iter()
                            .map(|o| view! { <option value=o.key()>{o.key()}</option> })
                            .collect_view()}
                    </select>
                </label>
                <label class="map-field">
                    "grid "
                    <select
                        data-testid="map-n"
                        prop:value=move || n.get().to_string()
                        on:change=move |ev| {
                            if let Ok(v) = event_target_value(&ev).parse::<usize>() {
                                if MAP_SIZES.contains(&v) {
                                    n.set(v);
                                }
                            }
                        }
                    >
                        {MAP_SIZES
                            .into_iter()
                            .map(|s| view! { <option value=s.to_string()>{format!("{s} × {s}")}</option> })
                            .collect_view()}
                    </select>
                </label>
                <span
                    class="map-progress"
                    data-testid="map-progress"
                    data-value=move || progress.get().to_string()
                    role="progressbar"
                    aria-valuemin="0"
                    aria-valuemax="100"
                    aria-valuenow=move || progress.get().to_string()
                >
                    {move || format!("{} %", progress.get())}
                </span>
            </div>
            <p class="note map-range" data-testid="map-range">
                <span class="map-range-key">{move || x.get().key}</span>
                {range_field(x, true, "map-x-from", "x")}
                {range_field(x, false, "map-x-to", "x")}
                <span class="map-range-key">{move || y.get().key}</span>
                {range_field(y, true, "map-y-from", "y")}
                {range_field(y, false, "map-y-to", "y")}
                " "
                <SaveButton
                    testid="map-csv"
                    label="CSV"
                    what="Download the map's cells as CSV (as dea map prints them)"
                    disabled=Signal::derive(move || progress.get() < 100.0)
                    save=save_csv
                />
            </p>
            <p
                class="error"
                data-testid="map-range-error"
                data-field=move || range_error.with(|e| e.as_ref().map(|(f, _)| *f).unwrap_or(""))
                aria-live="polite"
                hidden=move || range_error.with(Option::is_none)
            >
                {move || range_error.with(|e| e.as_ref().map(|(_, m)| m.clone()).unwrap_or_default())}
            </p>
            <canvas
                node_ref=canvas
                class="chart-map"
                data-testid="chart-map"
                role="img"
                aria-label="Design map: the chosen output over two parameters at the design's voltage; click a cell to move the design there"
                on:click=on_click
            ></canvas>
            <p class="note">
                "Vermilion: pull-in = V; white, edged in black: breakdown = V (both traced by continuation of the fold "
                "and of the breakdown point, not contoured). Grey: no value (past pull-in, or no limit). "
                "Ring: this design (an arrow at the edge when it is off the map). Click a cell to move the design there. "
                {move || {
                    let r = rate.get();
                    if r > 0.0 { format!("{r} cells/s on this page.") } else { String::new() }
                }}
            </p>
            <p
                class="note map-offmap"
                data-testid="map-offmap"
                data-design-on-map=move || off_map.with(|o| o.0.to_string())
                hidden=move || off_map.with(|o| o.1.is_empty())
            >
                {move || off_map.with(|o| o.1.clone())}
                " "
                <button
                    type="button"
                    data-testid="map-centre"
                    hidden=move || off_map.with(|o| o.0)
                    on:click=centre
                >
                    "Centre the map on this design"
                </button>
            </p>
            <div class="map-opt">
                <button
                    type="button"
                    data-testid="map-optimize"
                    prop:disabled=move || !can_optimise() || busy.get()
                    on:click=on_optimise
                >
                    "Optimise θ at the limit"
                </button>
                <span
                    class="note"
                    data-testid="map-optimum"
                    data-value=optimum_value
                    data-limit-kv=optimum_limit
                    data-at=optimum_at
                    data-state=move || opt_state.get()
                    data-longest-chunk=move || format!("{:.1}", opt_chunk.get())
                    data-longest-step=move || format!("{:.2}", opt_step.get())
                    data-chunk-p95=move || format!("{:.1}", opt_p95.get())
                    data-steps=move || opt_steps.get().0.to_string()
                    data-slow-steps=move || opt_steps.get().1.to_string()
                    data-restarts=move || opt_restarts.get().to_string()
                >
                    {optimum_text}
                </span>
                <Show when=move || matches!(optimum.get(), Some(Ok(_)))>
                    <button type="button" data-testid="map-apply" on:click=apply>
                        "Use the optimum"
                    </button>
                </Show>
                <span
                    class="note"
                    data-testid="map-apply-note"
                    hidden=move || apply_note.with(Option::is_none)
                >
                    {move || apply_note.get().unwrap_or_default()}
                </span>
            </div>
        </details>
    }
}
