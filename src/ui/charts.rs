//! The three charts on `<canvas>`, each redrawn by its own effect, so only
//! a chart whose data changed is drawn again. The drawing itself is
//! [`crate::plot`]'s, shared with the SVG tests.

use leptos::html::Canvas;
use leptos::prelude::*;
use plotters::prelude::*;

use super::controls::FieldError;
use super::ghost::{GhostCurves, PinnedCurves};
pub use super::paint::Presentation;
use super::paint::{canvas_surface, keep_painted, paint, publish};
use super::scenes::{LimitsNote, LimitsOverlay};
use super::state::{Derived, Effects, ThetaLogLog, ThetaMax};
use crate::analysis::Solution;
use crate::model::params::fmt_num;
use crate::plot;
use crate::plot::format::clip;
use crate::plot::layout::Rect;
use crate::plot::theta_v::{Axes, Extras, Window};
use crate::share;

/// θ against V, from 0 to V_max, with the fold and the current V. The
/// curve is a canvas redrawn only when the curve or the view changes;
/// the marker is an SVG overlay placed with the chart's own pixel
/// mapping, so dragging V moves a few elements and redraws nothing. A
/// state off the chart is shown by an arrow at the edge with its value.
/// Wheel or the buttons zoom, a mouse drag pans, a double click resets;
/// the θ field sets the top of the axis.
#[component]
pub fn ThetaVChart() -> impl IntoView {
    let d = expect_context::<Derived>();
    let ghosts = expect_context::<GhostCurves>();
    let pinned = expect_context::<PinnedCurves>();
    let base = NodeRef::<Canvas>::new();
    let surface = canvas_surface(base);
    // The window, the marker and the zoom, shared with the exports
    // (`ThetaVView`), so an export shows what the page shows.
    let view = expect_context::<super::theta_view::ThetaVView>();
    let zoomed = view.zoomed;
    let set_zoom = move |w: Option<Window>| view.set_zoom(w);
    // In the link (`theta_max`), so a shared link shows the same θ axis.
    let ThetaMax(theta_max) = expect_context::<ThetaMax>();
    let shown = |t: Option<f64>| t.map(fmt_num).unwrap_or_default();
    let theta_text = RwSignal::new(shown(theta_max.get_untracked()));
    let theta_error = RwSignal::new(None::<String>);
    // A change from elsewhere (a link, Back, an import) rewrites the
    // field, unless it already reads as that value (the user is typing).
    Effect::new(move |_| {
        let t = theta_max.get();
        if theta_text.with_untracked(|x| share::parse_theta_max(x).ok()) != Some(t) {
            theta_text.set(shown(t));
            theta_error.set(None);
        }
    });
    // Another axis type makes an old window meaningless (not the first
    // run: a link's window is for the link's axes).
    Effect::new(move |prev: Option<Axes>| {
        let axes = d.axes.get();
        if prev.is_some_and(|p| p != axes) {
            set_zoom(None);
        }
        axes
    });
    let whole = view.whole;
    let window = view.window;
    let marker = view.marker;
    // The plotting area in CSS px, for the pointer handlers.
    let plot_css = StoredValue::new(None::<Rect>);
    Effect::new(move |_| {
        let surface = surface.get();
        let axes = d.axes.get();
        let Some(w) = window.get() else { return };
        let Some(canvas) = base.get() else { return };
        d.curve.with(|c| {
            let Some(c) = c else { return };
            ghosts.theta_v.with(|g| {
                pinned.theta_v.with(|a| {
                    let extras = Extras {
                        ghost: g.as_ref(),
                        pinned: a.as_ref(),
                    };
                    let layout = paint(&canvas, surface, |a| {
                        plot::theta_v::draw_base(a, &c.value, axes, &w, extras, surface.scale())
                            .ok()
                    })
                    .flatten();
                    let r = surface.dpr.0;
                    plot_css.set_value(layout.as_ref().and_then(|l| l.plot).map(|p| Rect {
                        x0: (f64::from(p.x0) / r) as i32,
                        y0: (f64::from(p.y0) / r) as i32,
                        x1: (f64::from(p.x1) / r) as i32,
                        y1: (f64::from(p.y1) / r) as i32,
                    }));
                    publish(&canvas, layout);
                })
            });
        });
    });
    // In device pixels, as the canvas: the overlay's viewBox is the
    // backing store's size.
    let px = Memo::new(move |_| {
        let s = surface.get();
        let axes = d.axes.get();
        let w = window.get()?;
        let (v, theta) = marker.get()?;
        d.curve.with(|c| {
            c.as_ref().and_then(|c| {
                plot::theta_v::marker_px(&c.value, axes, &w, s.device(), s.scale(), v, theta)
            })
        })
    });
    // Pointer position as fractions of the plotting area (x from the
    // left, y from the bottom).
    let fraction = move |x: i32, y: i32| {
        let p = plot_css.get_value()?;
        let w = f64::from((p.x1 - p.x0).max(1));
        let h = f64::from((p.y1 - p.y0).max(1));
        Some((f64::from(x - p.x0) / w, f64::from(p.y1 - y) / h))
    };
    // About `at` (the pointer), or without it about the state.
    let zoom_by = move |factor: f64, at: Option<(f64, f64)>| view.zoom_by(factor, at);
    let on_wheel = move |ev: leptos::ev::WheelEvent| {
        let Some(at) = fraction(ev.offset_x(), ev.offset_y()) else {
            return;
        };
        if !(0.0..=1.0).contains(&at.0) || !(0.0..=1.0).contains(&at.1) {
            return;
        }
        ev.prevent_default();
        // One notch (100 px of deltaY) zooms by 1.25.
        let factor = 1.25f64.powf((ev.delta_y() / 100.0).clamp(-5.0, 5.0));
        zoom_by(factor, Some(at));
    };
    let drag = StoredValue::new(None::<(i32, i32, Window)>);
    let on_down = move |ev: leptos::ev::PointerEvent| {
        // Mouse only: a finger on a phone scrolls the page.
        if ev.pointer_type() != "mouse" || ev.button() != 0 {
            return;
        }
        if let Some(w) = window.get_untracked() {
            drag.set_value(Some((ev.offset_x(), ev.offset_y(), w)));
            if let Some(c) = base.get_untracked() {
                let _ = c.set_pointer_capture(ev.pointer_id());
            }
        }
    };
    let on_move = move |ev: leptos::ev::PointerEvent| {
        let Some((x0, y0, w0)) = drag.get_value() else {
            return;
        };
        let Some(p) = plot_css.get_value() else {
            return;
        };
        let dx = f64::from(ev.offset_x() - x0) / f64::from((p.x1 - p.x0).max(1));
        let dy = f64::from(ev.offset_y() - y0) / f64::from((p.y1 - p.y0).max(1));
        if dx != 0.0 || dy != 0.0 {
            set_zoom(Some(w0.panned(d.axes.get_untracked(), (-dx, dy))));
        }
    };
    let on_up = move |_| drag.set_value(None);
    // Back to the automatic window: no zoom or pan, and no typed θ range.
    let reset_view = move || {
        set_zoom(None);
        theta_max.set(None);
        theta_text.set(String::new());
        theta_error.set(None);
    };
    let at_auto = move || {
        zoomed.with(Option::is_none)
            && theta_max.with(Option::is_none)
            && theta_text.with(String::is_empty)
    };
    let on_theta = move |ev: leptos::ev::Event| {
        let t = event_target_value(&ev);
        match share::parse_theta_max(&t) {
            Ok(v) => {
                theta_error.set(None);
                theta_max.set(v);
                set_zoom(None);
            }
            Err(e) => theta_error.set(Some(format!("theta_max = {}: {e}", clip(t.trim(), 24)))),
        }
        theta_text.set(t);
    };
    let sc = move || surface.get().scale();
    let ThetaLogLog(loglog) = expect_context::<ThetaLogLog>();
    let log_on = move || d.axes.get() == Axes::LogLog;
    let line = move || px.get().and_then(|p| p.line);
    let ring = move || px.get().and_then(|p| p.ring);
    let off = move || px.get().and_then(|p| p.off);
    let has_ghost = move || ghosts.theta_v.with(Option::is_some);
    // What the automatic view leaves out above its top, and how to see it
    // (not once the user zoomed or set the θ range: they chose the view).
    let note = Memo::new(move |_| {
        if zoomed.with(Option::is_some) || theta_max.with(Option::is_some) {
            return None;
        }
        let w = window.get()?;
        d.curve.with(|c| {
            c.as_ref()
                .and_then(|c| plot::theta_v::branch_note(&c.value, &w))
        })
    });
    let beyond = move || note.with(|n| n.as_ref().is_some_and(|n| n.1));
    let has_pinned = move || pinned.theta_v.with(Option::is_some).then_some("1");
    // Collapsed to its heading (a phone, where the chart is sticky and
    // would keep a third of the screen): the button shows only there.
    let collapsed = RwSignal::new(false);
    let super::state::Viewport(viewport) = expect_context::<super::state::Viewport>();
    let toggle_collapse = move |_| {
        collapsed.update(|c| *c = !*c);
        if !collapsed.get_untracked() {
            // The canvas had no size while hidden: re-measure.
            viewport.update(|v| *v += 1);
        }
    };
    view! {
        <figure
            class="chart chart-theta-v"
            id="chart-theta-v"
            data-ghost=move || has_ghost().then_some("1")
            data-pinned=has_pinned
            data-view=move || if at_auto() { "auto" } else { "user" }
            data-collapsed=move || collapsed.get().then_some("1")
        >
            <figcaption class="chart-head">
                <span>"Bending angle θ against voltage V"</span>
                <button
                    type="button"
                    class="chart-collapse"
                    data-testid="chart-collapse"
                    aria-controls="chart-theta-v-body"
                    aria-expanded=move || (!collapsed.get()).to_string()
                    aria-label=move || if collapsed.get() { "Show the θ–V chart" } else { "Hide the θ–V chart" }
                    on:click=toggle_collapse
                >
                    {move || if collapsed.get() { "Show" } else { "Hide" }}
                </button>
                <label class="check">
                    <input
                        type="checkbox"
                        data-testid="theta-v-loglog"
                        aria-describedby="theta-v-loglog-note"
                        prop:checked=log_on
                        on:change=move |ev| loglog.set(event_target_checked(&ev))
                    />
                    "log–log axes"
                </label>
            </figcaption>
            <div class="chart-tools" role="group" aria-label="θ–V chart view">
                <label for="theta-max" class="tool-label">"θ axis to"</label>
                <input
                    type="text"
                    inputmode="decimal"
                    id="theta-max"
                    class="theta-max"
                    data-testid="theta-max"
                    placeholder="auto"
                    autocomplete="off"
                    aria-label="Top of the θ axis, degrees (empty: automatic)"
                    aria-invalid=move || if theta_error.with(Option::is_some) { "true" } else { "false" }
                    aria-describedby="err-theta_max"
                    prop:value=move || theta_text.get()
                    on:input=on_theta
                />
                <span class="unit">"°"</span>
                <button type="button" data-testid="theta-v-zoom-in" aria-label="Zoom in" on:click=move |_| zoom_by(0.5, None)>"+"</button>
                <button type="button" data-testid="theta-v-zoom-out" aria-label="Zoom out" on:click=move |_| zoom_by(2.0, None)>"−"</button>
                <button
                    type="button"
                    data-testid="theta-v-reset-view"
                    disabled=at_auto
                    on:click=move |_| reset_view()
                >
                    "Reset view"
                </button>
            </div>
            <FieldError key="theta_max".to_string() error=theta_error />
            <div class="stack" id="chart-theta-v-body">
                <canvas
                    node_ref=base
                    data-testid="chart-theta-v"
                    data-zoomed=move || zoomed.with(Option::is_some).then_some("1")
                    data-window=move || {
                        // The window shown (tests): V kV and θ degrees.
                        window.get().map(|w| {
                            format!(
                                "{{\"v\":[{},{}],\"theta\":[{},{}]}}",
                                w.v.0, w.v.1, w.theta.0, w.theta.1
                            )
                        })
                    }
                    data-sweeps=move || {
                        // The θ–V sweeps run so far (tests: a V change must not add one).
                        d.curve.track();
                        super::state::SWEEPS.load(std::sync::atomic::Ordering::Relaxed).to_string()
                    }
                    role="img"
                    on:wheel=on_wheel
                    on:pointerdown=on_down
                    on:pointermove=on_move
                    on:pointerup=on_up
                    on:pointercancel=move |_| drag.set_value(None)
                    on:dblclick=move |_| reset_view()
                    aria-label=move || {
                        if log_on() {
                            format!(
                                "Bending angle against voltage on log–log axes, with a reference line of slope 2: {}",
                                plot::theta_v::QUADRATIC_CAPTION,
                            )
                        } else {
                            "Bending angle against voltage along the stable branch, ending at pull-in"
                                .to_string()
                        }
                    }
                ></canvas>
                <LimitsOverlay
                    size=Signal::derive(move || surface.get().device())
                    scale=Signal::derive(move || surface.get().scale())
                    window=window
                    axes=d.axes
                />
                <super::tools::ThetaVToolsOverlay
                    size=Signal::derive(move || surface.get().device())
                    scale=Signal::derive(move || surface.get().scale())
                    window=window
                    axes=d.axes
                />
                <svg
                    class="overlay"
                    data-testid="chart-theta-v-marker"
                    data-x-range=move || window.get().map(|w| w.axis_window().x_text())
                    data-y-range=move || window.get().map(|w| w.axis_window().y_text())
                    aria-hidden="true"
                    viewBox=move || {
                        let (w, h) = surface.get().device();
                        format!("0 0 {} {}", w.max(1), h.max(1))
                    }
                >
                    <line
                        x1=move || line().map_or(-100, |l| l.0).to_string()
                        x2=move || line().map_or(-100, |l| l.0).to_string()
                        y1=move || line().map_or(0, |l| l.1).to_string()
                        y2=move || line().map_or(0, |l| l.2).to_string()
                        stroke="#22222a"
                        stroke-width=move || sc().u(1).to_string()
                        stroke-dasharray=move || format!("{} {}", sc().u(5), sc().u(4))
                    ></line>
                    <circle
                        data-testid="theta-v-ring"
                        cx=move || ring().map_or(-100, |r| r.0).to_string()
                        cy=move || ring().map_or(-100, |r| r.1).to_string()
                        r=move || sc().u(6).to_string()
                        fill="none"
                        stroke="#22222a"
                        stroke-width=move || sc().u(2).to_string()
                    ></circle>
                    <polygon
                        data-testid="theta-v-offscale-arrow"
                        fill="#22222a"
                        points=move || {
                            off()
                                .map(|o| {
                                    o.arrow(sc().i(10))
                                        .iter()
                                        .map(|(x, y)| format!("{x},{y}"))
                                        .collect::<Vec<_>>()
                                        .join(" ")
                                })
                                .unwrap_or_default()
                        }
                    ></polygon>
                    <text
                        data-testid="theta-v-offscale"
                        data-edge=move || off().map(|o| format!("{:?}", o.edge).to_lowercase())
                        x=move || off().map_or(-1000, |o| o.label.x).to_string()
                        y=move || off().map_or(-1000, |o| o.label.y).to_string()
                        font-size=move || off().map_or(13.0, |o| o.label.font_px).to_string()
                        font-family="sans-serif"
                        dominant-baseline="hanging"
                        fill="#22222a"
                    >
                        {move || off().map(|o| o.label.text).unwrap_or_default()}
                    </text>
                </svg>
            </div>
            <p class="note" id="theta-v-loglog-note" data-testid="theta-v-note" hidden=move || !log_on()>
                {plot::theta_v::QUADRATIC_CAPTION}
                ": the dashed line has slope 2, through the lowest voltage shown (V_max/100)."
            </p>
            <p
                class="note"
                data-testid="theta-v-beyond"
                data-beyond=move || beyond().then_some("1")
                hidden=move || note.with(Option::is_none)
            >
                {move || note.with(|n| n.as_ref().map(|n| n.0.clone()).unwrap_or_default())}
                " "
                // Kept in the layout when the whole branch is in view, so
                // the note keeps its height while V is dragged.
                <button
                    type="button"
                    data-testid="theta-v-whole"
                    style:visibility=move || if beyond() { "visible" } else { "hidden" }
                    on:click=move |_| {
                        if let Some(w) = whole.get_untracked() {
                            set_zoom(Some(w));
                        }
                    }
                >
                    "Show the whole branch"
                </button>
            </p>
            <p class="note" data-testid="theta-v-ghost-note" hidden=move || !has_ghost()>
                "Grey: the curve before the effect was switched off."
            </p>
            <LimitsNote />
        </figure>
    }
}

/// The energy terms against θ at the current V.
#[component]
pub fn EnergyChart() -> impl IntoView {
    let d = expect_context::<Derived>();
    let node = NodeRef::<Canvas>::new();
    let ghosts = expect_context::<GhostCurves>();
    let pinned = expect_context::<PinnedCurves>();
    // The ghost (and A) are read inside the drawing effect, so they redraw
    // the chart too (no copy of the curves per V step).
    keep_painted(node, d.energy, move |a, e, scale| {
        ghosts.energy.with(|g| {
            pinned.energy.with(|p| {
                plot::energy::draw_compare(a, &e.value, g.as_ref(), p.as_ref(), false, scale).ok()
            })
        })
    });
    let has_ghost = move || ghosts.energy.with(Option::is_some);
    let has_pinned = move || pinned.energy.with(Option::is_some).then_some("1");
    view! {
        <figure class="chart chart-energy" data-ghost=move || has_ghost().then_some("1") data-pinned=has_pinned>
            <figcaption>"Energy terms against θ at the current V, relative to the flat state"</figcaption>
            <canvas
                node_ref=node
                data-testid="chart-energy"
                role="img"
                aria-label="Strain, electric, bending and total energy against bending angle, equilibrium marked"
            ></canvas>
            <EnergyLegend />
        </figure>
    }
}

/// The actuator to scale in its bent state.
#[component]
pub fn ShapeChart() -> impl IntoView {
    let d = expect_context::<Derived>();
    let node = NodeRef::<Canvas>::new();
    let pinned = expect_context::<PinnedCurves>();
    keep_painted(node, d.shape, move |a, s, scale| {
        pinned.shape.with(|p| {
            let _ = plot::shape::draw_compare(a, s, p.as_ref(), false, scale);
        });
        None
    });
    let caption = move || {
        let past = d
            .solution
            .with(|s| matches!(s, Ok(Solution::NoEquilibrium { .. })));
        let note = d.shape.with(|s| s.map(|s| s.note()).unwrap_or_default());
        if past {
            format!("No equilibrium: drawn at the end of the branch. {note}")
        } else {
            note
        }
    };
    view! {
        <figure class="chart chart-shape" data-pinned=move || pinned.shape.with(Option::is_some).then_some("1")>
            <figcaption>"The actuator, side view"</figcaption>
            <canvas
                node_ref=node
                data-testid="chart-shape"
                role="img"
                aria-label="Side view of the bent actuator, drawn to scale"
            ></canvas>
            <ul class="legend" aria-label="Layers">
                {plot::shape::LAYERS
                    .iter()
                    .map(|(c, name)| {
                        view! {
                            <li>
                                <span class="swatch" style=format!("background:{}", plot::css_hex(*c))></span>
                                {*name}
                            </li>
                        }
                    })
                    .collect_view()}
            </ul>
            <p class="note" data-testid="shape-note">{caption}</p>
        </figure>
    }
}

/// The energy chart's legend in HTML: one entry per enabled effect and the
/// total, in the series' colours.
#[component]
fn EnergyLegend() -> impl IntoView {
    let Effects(scene) = expect_context::<Effects>();
    let d = expect_context::<Derived>();
    let ghosts = expect_context::<GhostCurves>();
    let own = Memo::new(move |_| {
        d.energy
            .with(|e| e.as_ref().is_some_and(|e| e.value.total_on_own_axis()))
    });
    let ghost_item = move || {
        ghosts.energy.with(Option::is_some).then(|| {
            let css = format!(
                "background:{};height:2px",
                plot::css_hex(plot::ghost::GHOST)
            );
            view! {
                <li data-testid="legend-ghost">
                    <span class="line" style=css></span>
                    "before the switch-off"
                </li>
            }
        })
    };
    let items = move || {
        let scene = scene.get();
        let own = own.get();
        scene
            .energies()
            .map(Some)
            .chain(std::iter::once(None))
            .map(|e| {
                let style = plot::energy::series_style(e);
                let (r, g, b) = style.color.rgb();
                let css = format!(
                    "background:{};height:{}px",
                    plot::css_hex(RGBColor(r, g, b)),
                    style.stroke_width
                );
                let note = (e.is_none() && own).then_some(" (right axis)");
                view! {
                    <li>
                        <span class="line" style=css></span>
                        {plot::energy::series_label(e)}
                        {note}
                    </li>
                }
            })
            .collect_view()
    };
    view! { <ul class="legend" aria-label="Series">{items}{ghost_item}</ul> }
}

/// The gripper's force–angle chart at the current V: the work curve from
/// the blocked force (θ = 0) to the free angle (F = 0), extended below
/// θ = 0 when the load bends the actuator backwards, with the current
/// state (F_tip, θ) marked.
#[component]
pub fn ForceChart() -> impl IntoView {
    let d = expect_context::<Derived>();
    let node = NodeRef::<Canvas>::new();
    let pinned = expect_context::<PinnedCurves>();
    let both = Memo::new(move |_| Some((d.force.get()?, pinned.force.get())));
    keep_painted(node, both, |a, (c, pa), scale| {
        plot::force::draw_ab(a, c, pa.as_ref(), scale).ok()
    });
    let points = move || {
        d.force
            .with(|c| c.as_ref().map(|c| c.points.len().to_string()))
    };
    let current = move || {
        d.force.with(|c| {
            c.as_ref()
                .and_then(|c| c.current)
                .map(|(t, f)| format!("{f},{t}"))
        })
    };
    // Where the curve was ended at its pole (the free or current angle
    // lies past 133.6°), deg.
    let pole = move || d.force.with(|c| c.as_ref().and_then(|c| c.pole_deg));
    let span = move || {
        d.force.with(|c| {
            c.as_ref()
                .and_then(|c| c.theta_span())
                .map(|(a, b)| format!("{a},{b}"))
        })
    };
    // Past pull-in there is no F = 0 state: say why the curve is a point.
    let no_free = move || {
        d.force
            .with(|c| c.as_ref().is_some_and(|c| c.theta_free_deg.is_none()))
    };
    // What the dashed curve is, said only as it is: A's work curve when
    // one is drawn, why not when A is pinned without one.
    let ab_note = move || {
        if pinned.force.with(Option::is_some) {
            "Dashed: A's work curve at A's V."
        } else if pinned.model.with(Option::is_none) {
            "Pin a design with a tip load (A/B) to compare its work curve, dashed."
        } else if pinned.model.with(|m| {
            m.as_ref()
                .is_some_and(|m| !m.scene.has(crate::model::Effect::TipLoad))
        }) {
            "A's scene has no tip load: A has no work curve to compare."
        } else {
            "A has no work curve at A's V (no finite blocked force)."
        }
    };
    view! {
        <figure class="chart chart-force" data-pinned=move || pinned.force.with(Option::is_some).then_some("1")>
            <figcaption>"Tip force against θ at the current V (work curve)"</figcaption>
            <canvas
                node_ref=node
                data-testid="chart-force"
                data-points=points
                data-current=current
                data-pole=move || pole().map(|p| p.to_string())
                data-theta-span=span
                role="img"
                aria-label="Tip force that holds each bending angle at the current voltage, from the blocked force at zero angle to zero force at the free angle; the current load marked"
            ></canvas>
            <p class="note">
                "Blue: the force that holds each θ at this V. Ring: the current load F_tip and its θ. "
                <span data-testid="force-ab-note">{ab_note}</span>
            </p>
            <p class="note" data-testid="force-pole-note" hidden=move || pole().is_none()>
                {move || {
                    pole()
                        .map(|p| {
                            let p = plot::format::sig(p.abs(), 4);
                            format!(
                                "Past {p}° the tip stops rising (y_tip = l(1 − cos θ)/θ peaks where tan(θ/2) = θ): \
                                 a push on the tip has no lever arm at {p}° and helps the bending beyond it, \
                                 so no tip force holds a larger angle. The work curve ends at the dashed line; \
                                 near it F grows without bound and leaves the axis, which is kept on the part a gripper uses."
                            )
                        })
                        .unwrap_or_default()
                }}
            </p>
            <p class="note warn" data-testid="force-no-free" hidden=move || !no_free()>
                "No free angle at this V: without a tip load the actuator has no equilibrium (past pull-in), "
                "so the work curve has only its blocked-force end. Lower V to see the curve."
            </p>
        </figure>
    }
}

/// The materials overlay: the θ–V curve of every preset at this geometry,
/// each to its own limit (a dot), with an HTML legend. `data-curves` says
/// how many curves are drawn, `data-computes` how often the overlay was
/// computed (a change of V must not add one).
#[component]
pub fn MaterialsChart() -> impl IntoView {
    let d = expect_context::<Derived>();
    let node = NodeRef::<Canvas>::new();
    let data = Memo::new(move |_| d.overlay.with(|o| o.as_ref().map(|o| o.value.clone())));
    let pinned = expect_context::<PinnedCurves>();
    keep_painted(node, data, move |a, o, scale| {
        pinned.theta_v.with(|p| {
            let _ = plot::materials::draw_compare(a, o, p.as_ref(), false, scale);
        });
        None
    });
    let curves = move || data.with(|o| o.as_ref().map(|o| o.drawn().to_string()));
    let computes = move || {
        d.overlay.track();
        super::state::OVERLAYS
            .load(std::sync::atomic::Ordering::Relaxed)
            .to_string()
    };
    let items = move || {
        data.with(|o| {
            o.as_ref().map(|o| {
                o.curves
                    .iter()
                    .enumerate()
                    .map(|(i, c)| {
                        let css = format!(
                            "background:{};height:2px",
                            plot::css_hex(plot::materials::colour(i))
                        );
                        view! {
                            <li data-testid=format!("legend-material-{}", c.key)>
                                <span class="line" style=css></span>
                                {plot::materials::legend_text(c)}
                            </li>
                        }
                    })
                    .collect_view()
            })
        })
    };
    view! {
        <figure class="chart chart-materials" data-pinned=move || pinned.theta_v.with(Option::is_some).then_some("1")>
            <figcaption>"θ against V for every material preset at this geometry"</figcaption>
            <canvas
                node_ref=node
                data-testid="chart-materials"
                data-curves=curves
                data-computes=computes
                data-ms=move || d.overlay.with(|o| o.as_ref().map(|o| format!("{:.1}", o.ms)))
                role="img"
                aria-label="Bending angle against voltage for each material preset, each curve ending at its own limit"
            ></canvas>
            <ul class="legend" aria-label="Material presets" data-testid="materials-legend">{items}</ul>
            <p class="note">"A dot ends a curve at its limit (breakdown or pull-in)."</p>
        </figure>
    }
}
