//! The design map's engine on the page (the cells, then the boundary
//! lines, a step at a time), what the chart shows of it, and the runner
//! that runs it in slices while the panel is open.

use std::cell::{Cell, RefCell};
use std::rc::Rc;
use std::time::Duration;

use leptos::html::Details;
use leptos::prelude::*;

use super::super::job::{Hooks, PanelJob, Slice, Stepper};
use super::super::slices::{ChunkStats, CHUNK_MS};
use super::super::state::now_ms;
use crate::design::boundary::{BoundaryTracer, Curve, MapBoundaries};
use crate::design::map::{cell, place, range_around, Axis, Cell as MapCell, MapOut, Place};
use crate::model::params::{spec, ParamSpec, Params, SPECS};
use crate::model::Scene;
use crate::numerics::solver::Options;
use crate::plot::map::MapChart;
use crate::share::{is_map_key, MapAxis};

/// The chart is redrawn at most this often while computing, ms.
pub(super) const PUBLISH_MS: f64 = 200.0;

/// One axis as chosen: a key and its range (as the link carries it).
pub(super) type AxisSel = MapAxis;

/// Keys a map can have: positive geometry and material parameters in use.
pub(super) fn map_keys(p: &Params, scene: Scene) -> Vec<&'static ParamSpec> {
    SPECS
        .iter()
        .filter(|s| is_map_key(s) && s.applies(p, &scene))
        .collect()
}

pub(super) fn axis_sel(key: &'static str, p: &Params) -> AxisSel {
    // Around the design's value (÷3…×3, [`range_around`]), so that a map
    // opened on a design shows it.
    let sp = spec(key).expect("a map key");
    let (from, to) = range_around(sp, sp.value(p));
    AxisSel { key, from, to }
}

/// The map's axis of a selection with `n` values.
pub(super) fn axis_of(a: &AxisSel, n: usize) -> Axis {
    Axis::over(spec(a.key).expect("a map key"), (a.from, a.to), n)
}

/// −1, 0, +1 per axis: where a point lies against the map, as drawn.
pub(super) fn sides(p: Place) -> (i32, i32) {
    (p.x.sign(), p.y.sign())
}

/// What a map is computed from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Inputs {
    pub(super) base: Params,
    pub(super) scene: Scene,
    pub(super) out: MapOut,
    pub(super) x: AxisSel,
    pub(super) y: AxisSel,
    pub(super) n: usize,
    pub(super) opts: Options,
}

impl Inputs {
    pub(super) fn axes(&self) -> (Axis, Axis) {
        (axis_of(&self.x, self.n), axis_of(&self.y, self.n))
    }

    /// What the cells depend on: not the design's own x and y (every
    /// cell sets them), nor V for `limit_kV`.
    pub(super) fn cells_key(&self) -> Inputs {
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
pub(super) struct Engine {
    pub(super) inputs: Option<Inputs>,
    /// The cells so far, row by row (what `dea map` prints).
    pub(super) cells: Vec<MapCell>,
    pub(super) tracer: Option<BoundaryTracer>,
    pub(super) bounds: MapBoundaries,
    /// Time spent on cells, ms, and cells computed in it.
    pub(super) cells_ms: f64,
    pub(super) cells_timed: usize,
}

impl Engine {
    pub(super) fn total(&self) -> usize {
        self.inputs.map_or(0, |i| i.n * i.n)
    }

    /// The finished cells as `dea map` prints them (header and one row a
    /// cell, rows of x within y); None until every cell is done.
    pub(super) fn csv(&self) -> Option<String> {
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

    pub(super) fn set_inputs(&mut self, new: Inputs) {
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
    pub(super) fn step(&mut self) -> bool {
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

    pub(super) fn busy(&self) -> bool {
        self.tracer.is_some() || self.cells.len() < self.total()
    }

    pub(super) fn chart(&self, path: &[(f64, f64)]) -> Option<MapChart> {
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

/// What the map panel shows of its engine, and its timings.
#[derive(Clone)]
pub(super) struct Runner {
    pub(super) engine: Rc<RefCell<Engine>>,
    pub(super) last_publish: Rc<Cell<f64>>,
    pub(super) longest: Rc<Cell<f64>>,
    pub(super) longest_step: Rc<Cell<f64>>,
    pub(super) chunks: Rc<RefCell<ChunkStats>>,
    pub(super) details: NodeRef<Details>,
    pub(super) chart: RwSignal<Option<MapChart>>,
    pub(super) progress: RwSignal<f64>,
    pub(super) state: RwSignal<&'static str>,
    pub(super) longest_ms: RwSignal<f64>,
    pub(super) longest_step_ms: RwSignal<f64>,
    pub(super) chunk_p95: RwSignal<f64>,
    /// Longest redraw (publish), ms.
    pub(super) longest_publish: RwSignal<f64>,
    pub(super) rate: RwSignal<f64>,
    pub(super) path: RwSignal<Vec<(f64, f64)>>,
}

impl Stepper for Engine {
    fn step(&mut self) -> bool {
        Engine::step(self)
    }
}

impl Runner {
    pub(super) fn is_open(&self) -> bool {
        self.details.get_untracked().is_some_and(|d| d.open())
    }

    /// The engine, run in slices while the panel is open.
    pub(super) fn job(&self) -> PanelJob<Engine> {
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
    pub(super) fn show_progress(&self, e: &Engine) {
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

    pub(super) fn publish(&self) {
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
    pub(super) fn after_slice(&self, s: Slice) {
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
