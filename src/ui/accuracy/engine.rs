//! The accuracy panel's engine on the page: the measurements
//! ([`crate::analysis::accuracy_run`]) on the page's clock with the
//! page's charts, what the panel shows of them ([`Snapshot`]), and the
//! runner that runs them in slices ([`Runner`]).

use std::cell::{Cell, RefCell};
use std::rc::Rc;

use leptos::html::Details;
use leptos::prelude::*;

use super::super::job::{PanelJob, Slice, Stepper};
use super::super::state::now_ms;
use crate::analysis::accuracy;
use crate::analysis::accuracy_run::{
    ChartCost, Measurements, Timer, NPTS_CANDIDATES, NTH_CANDIDATES,
};
use crate::analysis::curves::{energy_curves, theta_v_curve};
use crate::model::Model;
use crate::numerics::solver::{Method, Options};
use crate::plot::accuracy::{AccuracyChart, Point};
use crate::plot::energy::EnergyChart;
use crate::plot::format::sig;
use crate::plot::Scale;

/// Work per chunk before yielding to the browser, ms.
pub(super) const CHUNK_MS: f64 = 3.0;
/// Results are shown at most this often while measuring, ms.
pub(super) const PUBLISH_MS: f64 = 150.0;
/// The page's charts, computed as they are for drawing: what the panel
/// times at each resolution.
pub(super) struct PageCharts;

impl ChartCost for PageCharts {
    fn sweep(&self, m: &Model, v_max: f64, n: usize, opts: &Options) {
        drop(std::hint::black_box(theta_v_curve(m, v_max, n, opts)));
    }

    fn energy(&self, m: &Model, v: f64, hi: f64, n: usize, eq: f64) {
        drop(std::hint::black_box(EnergyChart::new(
            energy_curves(m, v, hi, n, Some(eq)),
            None,
        )));
    }
}

/// The measurements ([`Measurements`]) on the page's clock, and the last
/// complete chart.
#[derive(Default)]
pub(super) struct Engine {
    pub(super) run: Measurements,
    /// The last complete chart and reference, shown while a new design's
    /// table is measured (so dragging does not empty the chart).
    pub(super) last_chart: Option<(AccuracyChart, Option<RefView>)>,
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
pub(super) fn err_of<E>(
    cands: &[usize],
    errs: &[Option<E>],
    n: usize,
    deg: impl Fn(&E) -> f64,
) -> f64 {
    cands
        .iter()
        .position(|c| *c == n)
        .and_then(|k| errs[k].as_ref())
        .map_or(f64::INFINITY, deg)
}

pub(super) fn res_rows<E>(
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
pub(super) struct Px {
    pub(super) theta_v: Option<f64>,
    pub(super) energy: Option<f64>,
}

/// The plotting area a chart published (`data-labels`), CSS px: (w, h).
pub(super) fn plot_css(testid: &str) -> Option<(f64, f64)> {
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
pub(super) struct RefView {
    pub(super) theta_deg: f64,
    pub(super) iterations: u32,
    pub(super) evaluations: u32,
    pub(super) micros: Option<f64>,
    pub(super) newton_micros: Option<f64>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct CurrentView {
    pub(super) method: Method,
    pub(super) tol: f64,
    pub(super) rel_error: Option<f64>,
    pub(super) micros: Option<f64>,
    pub(super) batches: usize,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct ResRow {
    pub(super) n: usize,
    pub(super) err_deg: Option<f64>,
    pub(super) err_px: Option<f64>,
    pub(super) ms: Option<f64>,
}

/// Everything the panel shows, published after chunks.
#[derive(Clone, Debug, Default, PartialEq)]
pub(super) struct Snapshot {
    pub(super) chart: AccuracyChart,
    pub(super) reference: Option<RefView>,
    pub(super) no_equilibrium: bool,
    pub(super) current: Option<CurrentView>,
    pub(super) sweep: Vec<ResRow>,
    pub(super) energy: Vec<ResRow>,
    pub(super) auto_npts: Option<usize>,
    pub(super) auto_nth: Option<usize>,
    pub(super) px: Px,
}

/// The measuring machinery shared by the effects and the slices.
#[derive(Clone)]
pub(super) struct Runner {
    pub(super) engine: Rc<RefCell<Engine>>,
    pub(super) last_publish: Rc<Cell<f64>>,
    pub(super) longest: Rc<Cell<f64>>,
    pub(super) details: NodeRef<Details>,
    pub(super) snapshot: RwSignal<Snapshot>,
    pub(super) batches: RwSignal<u32>,
    pub(super) state: RwSignal<&'static str>,
    pub(super) longest_ms: RwSignal<f64>,
    pub(super) px: Rc<dyn Fn() -> Px>,
}

impl Runner {
    /// The measurements, run in slices of at most [`CHUNK_MS`] while the
    /// panel is open.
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

    pub(super) fn publish(&self) {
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

pub(super) fn ms_text(t: f64) -> String {
    if t < 0.1 {
        format!("{} µs", sig(t * 1e3, 2))
    } else {
        format!("{} ms", sig(t, 2))
    }
}

pub(super) fn err_text(e: f64) -> String {
    if e == 0.0 {
        "0 (exact)".into()
    } else {
        sig(e, 2)
    }
}
