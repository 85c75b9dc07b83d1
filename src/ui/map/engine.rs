//! The design map's engine on the page (the cells, then the boundary
//! lines, a step at a time), what the chart shows of it, and the runner
//! that runs it in slices while the panel is open.

use std::cell::{Cell, RefCell};
use std::rc::Rc;
use std::time::Duration;

use leptos::html::Details;
use leptos::prelude::*;

use super::super::job::{PanelJob, Slice, Stepper};
use super::super::slices::{ChunkStats, CHUNK_MS};
use super::super::state::now_ms;
use crate::design::boundary::{Curve, MapBoundaries};
use crate::design::map::{place, range_around, Axis, MapOut, Place};
use crate::design::map_run::{AxisRange, MapRun};
use crate::model::params::{spec, ParamSpec, Params, SPECS};
use crate::model::Scene;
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
    range(a).axis(n)
}

/// A selection as the engine takes it.
pub(super) fn range(a: &AxisSel) -> AxisRange {
    AxisRange {
        key: a.key,
        from: a.from,
        to: a.to,
    }
}

/// −1, 0, +1 per axis: where a point lies against the map, as drawn.
pub(super) fn sides(p: Place) -> (i32, i32) {
    (p.x.sign(), p.y.sign())
}

/// The map on the page's clock ([`MapRun`]), with its chart and CSV.
#[derive(Default)]
pub(super) struct Engine {
    pub(super) run: MapRun,
}

impl Engine {
    /// The finished cells as `dea map` prints them (header and one row a
    /// cell, rows of x within y); None until every cell is done.
    pub(super) fn csv(&self) -> Option<String> {
        let inp = self.run.inputs?;
        if self.run.cells.len() < self.run.total() {
            return None;
        }
        let mut csv = crate::export::map_header(inp.x.key, inp.y.key, inp.out);
        for c in &self.run.cells {
            crate::export::push_map_row(&mut csv, c);
        }
        Some(csv)
    }

    pub(super) fn chart(&self, path: &[(f64, f64)]) -> Option<MapChart> {
        let inp = self.run.inputs?;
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
        let bounds = if self.run.tracer.is_some() {
            MapBoundaries::default()
        } else {
            self.run.bounds.clone()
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
            values: self.run.cells[..self.run.cells.len() / inp.n * inp.n]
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
        let mut clock = now_ms;
        self.run.step(&mut clock)
    }
}

impl Runner {
    /// The engine, run in slices while the panel is open.
    pub(super) fn job(&self) -> PanelJob<Engine> {
        let after = self.clone();
        PanelJob::while_open(
            self.engine.clone(),
            self.details,
            self.state,
            CHUNK_MS,
            move |s| after.after_slice(s),
        )
    }

    /// The progress bar (and, when work is pending, the state) from the
    /// engine as it stands: cheap, no drawing.
    pub(super) fn show_progress(&self, e: &Engine) {
        let total = e.run.total().max(1);
        let pct = if e.run.busy() {
            (100.0 * e.run.cells.len() as f64 / total as f64)
                .floor()
                .min(99.0)
        } else {
            100.0
        };
        if self.progress.get_untracked() != pct {
            self.progress.set(pct);
        }
        if e.run.busy() && self.state.get_untracked() != "running" {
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
        if e.run.cells_ms > 0.0 {
            let r = (e.run.cells_timed as f64 / e.run.cells_ms * 1e3).round();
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
