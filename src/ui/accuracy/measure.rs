//! "Accuracy vs time": the measurements while the `<details>` is open,
//! the chart of error against time per solve (click a point to use its
//! method and tolerance), the reference, and the two resolution tables.

use std::cell::{Cell, RefCell};
use std::rc::Rc;

use leptos::html::{Canvas, Details};
use leptos::prelude::*;

use crate::ui::erased::{effect, memo};

use super::super::job::is_open;
use super::super::state::{Accuracy, Derived, EnergyPoints, SweepPoints, VMax, Viewport};
use super::engine::{err_text, ms_text, plot_css, Engine, Px, Runner, Snapshot};
use crate::analysis::accuracy_run::{Inputs, ROUNDS};
use crate::analysis::Solution;
use crate::numerics::solver::Method;
use crate::plot;
use crate::plot::accuracy::Hits;
use crate::plot::format::{sig, tol as fmt_tol};
use crate::plot::theta_v::{Axes, Window};
use crate::plot::Scale;

/// The measurements, run while open, and what they show.
#[component]
pub(super) fn AccuracyVsTime(
    /// What was measured, published after slices.
    snapshot: RwSignal<Snapshot>,
    /// Whether the `<details>` is open.
    open: RwSignal<bool>,
) -> impl IntoView {
    let Accuracy(opts) = expect_context::<Accuracy>();
    let derived = expect_context::<Derived>();
    let SweepPoints(npts) = expect_context::<SweepPoints>();
    let EnergyPoints(nth) = expect_context::<EnergyPoints>();
    let VMax(v_max) = expect_context::<VMax>();
    let Viewport(viewport) = expect_context::<Viewport>();
    // The measurements.
    let details = NodeRef::<Details>::new();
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
        effect(move |_| {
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
        effect(move |_| {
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
            let is_open = is_open(runner.details);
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
    effect(move |_| {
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
    view! {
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
                <p class="note" data-testid="accuracy-reference">{move || reference_text()}</p>
                <AccuracyCanvas snapshot open />
                <p class="note">
                    "Each series runs from tol 1e-2 (left, top) to 1e-14. Errors are against the "
                    "double-double reference; exact answers sit hollow on the “0 (exact)” line. "
                    "Golden compares energies, so it stops near √ε. Ring: the current setting. "
                    "Click a point to use it. Times: median of " {ROUNDS} " batches, page clock."
                </p>
                <ResolutionTable which="npts" snapshot auto=auto_npts />
                <ResolutionTable which="nth" snapshot auto=auto_nth />
                <p class="note">
                    "px: the error in pixels of the chart as drawn (θ–V: its automatic θ range). "
                    "Auto picks the fewest points below one pixel, while this panel is open."
                </p>
            </details>
    }
}

/// The chart of error against time per solve, drawn when the snapshot
/// changes while open; clicking a point selects its method and tolerance.
#[component]
fn AccuracyCanvas(
    /// What was measured.
    snapshot: RwSignal<Snapshot>,
    /// Whether the `<details>` is open.
    open: RwSignal<bool>,
) -> impl IntoView {
    let Accuracy(opts) = expect_context::<Accuracy>();
    let Viewport(viewport) = expect_context::<Viewport>();
    let canvas = NodeRef::<Canvas>::new();
    // The chart, drawn when the snapshot changes while open.
    let hits = StoredValue::new(Hits::new());
    let dpr = StoredValue::new(1.0f64);
    let chart = memo(move |_| snapshot.with(|s| s.chart.clone()));
    effect(move |_| {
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
            super::super::paint::queue_texts(&c, pic.texts());
            super::super::canvas::replay(&c, pic);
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
    view! {
        <canvas
            node_ref=canvas
            class="chart-accuracy"
            data-testid="chart-accuracy"
            data-points=move || points()
            data-current=move || current_attr()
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
    }
}

/// A resolution table (θ–V sweep points or energy-chart points), with its
/// "auto" switch.
#[component]
fn ResolutionTable(
    /// `npts` or `nth`.
    which: &'static str,
    /// What was measured.
    snapshot: RwSignal<Snapshot>,
    /// Whether "auto" picks the count.
    auto: RwSignal<bool>,
) -> impl IntoView {
    let SweepPoints(npts) = expect_context::<SweepPoints>();
    let EnergyPoints(nth) = expect_context::<EnergyPoints>();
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
                auto,
                "auto-npts",
                "sweep",
            )
        } else {
            (
                "accuracy-energy",
                "Energy chart: error of the plotted minimum ",
                auto,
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

    res_section(which)
}
