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
//!
//! The files: this one (the panel: its signals, the engine's and the
//! link's effects), [`engine`] (the cells and boundaries a step at a time,
//! the chart of them, the runner's hooks), [`sel`] (the signals the parts
//! share), [`fields`] (keys, output, grid, ranges), [`canvas`] (the chart
//! and where the design is against it), [`optimise`].

mod canvas;
mod engine;
mod fields;
mod optimise;
mod sel;

use std::cell::{Cell, RefCell};
use std::rc::Rc;

use leptos::html::Details;
use leptos::prelude::*;

use crate::ui::erased::effect;

use super::job::is_open;
use super::slices::ChunkStats;
use super::state::{Accuracy, Derived, Design, Effects, MapLink, MapLinkView, Viewport};
use crate::design::map_run::Inputs;
use crate::plot::map::MapChart;
use canvas::{MapCanvas, MapOffMap};
use engine::{axis_sel, range, Engine, Runner};
use fields::{MapControls, MapRanges};
use optimise::MapOptimiser;
use sel::{MapSel, OptView};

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
    // The axes' ranges typed by the user or given by a link (kept when the
    // map is opened again) rather than set around a design.
    let custom = RwSignal::new(at_load.map.is_some());
    let range_error = RwSignal::new(None::<(&'static str, String)>);
    let sel = MapSel {
        x,
        y,
        out,
        n,
        path,
        optimum,
        custom,
        range_error,
        open,
    };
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
        effect(move |_| {
            if derived.model.with(|m| m.is_err()) {
                return;
            }
            let inputs = Inputs {
                base: design.get(),
                scene: effects.get(),
                out: out.get(),
                x: range(&x.get()),
                y: range(&y.get()),
                n: n.get(),
                opts: opts.get(),
            };
            runner.engine.borrow_mut().run.set_inputs(inputs);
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
        effect(move |_| {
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
            let is_open = is_open(runner.details);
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
    effect(move |_| {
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
    effect(move |_| {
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
            <MapControls sel progress />
            <MapRanges sel progress save=save_csv />
            <MapCanvas sel chart rate />
            <MapOffMap sel />
            <MapOptimiser sel />
        </details>
    }
}
