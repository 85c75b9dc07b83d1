//! The θ–V chart: the canvas (curve, ghost, pinned design) redrawn only
//! when the curve or the view changes, its head and view tools, the
//! marker overlay and the notes under it. The window, the marker and the
//! zoom are [`ThetaVView`]'s, shared with the exports.

use leptos::html::Canvas;
use leptos::prelude::*;

use crate::ui::erased::{effect, memo};

use crate::model::params::fmt_num;
use crate::plot;
use crate::plot::format::clip;
use crate::plot::layout::Rect;
use crate::plot::theta_v::{Axes, Extras, Window};
use crate::share;
use crate::ui::controls::FieldError;
use crate::ui::ghost::{GhostCurves, PinnedCurves};
use crate::ui::paint::{canvas_surface, paint, publish, Surface};
use crate::ui::scenes::{svg_points, LimitsNote, LimitsOverlay};
use crate::ui::state::{Derived, ThetaLogLog, ThetaMax, Viewport, SWEEPS};
use crate::ui::theta_view::ThetaVView;
use crate::ui::tools::ThetaVToolsOverlay;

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
    let view = expect_context::<ThetaVView>();
    let field = ThetaField::new(view);
    // Another axis type makes an old window meaningless (not the first
    // run: a link's window is for the link's axes).
    effect(move |prev: Option<Axes>| {
        let axes = d.axes.get();
        if prev.is_some_and(|p| p != axes) {
            view.set_zoom(None);
        }
        axes
    });
    let plot_css = paint_base(base, surface, view);
    let has_ghost = move || ghosts.theta_v.with(Option::is_some);
    let has_pinned = move || pinned.theta_v.with(Option::is_some).then_some("1");
    // Collapsed to its heading (a phone, where the chart is sticky and
    // would keep a third of the screen): the button shows only there.
    let collapsed = RwSignal::new(false);
    let window = view.window;
    view! {
        <figure
            class="chart chart-theta-v"
            id="chart-theta-v"
            data-ghost=move || has_ghost().then_some("1")
            data-pinned=move || has_pinned()
            data-view=move || if field.at_auto() { "auto" } else { "user" }
            data-collapsed=move || collapsed.get().then_some("1")
        >
            <ThetaVHead collapsed=collapsed />
            <ThetaVTools field=field />
            <FieldError key="theta_max".to_string() error=field.error />
            <div class="stack" id="chart-theta-v-body">
                <ThetaVCanvas base=base plot_css=plot_css field=field />
                <LimitsOverlay
                    size=Signal::derive(move || surface.get().device())
                    scale=Signal::derive(move || surface.get().scale())
                    window=window
                    axes=d.axes
                />
                <ThetaVToolsOverlay
                    size=Signal::derive(move || surface.get().device())
                    scale=Signal::derive(move || surface.get().scale())
                    window=window
                    axes=d.axes
                />
                <ThetaVMarker surface=surface />
            </div>
            <ThetaVNotes />
            <p class="note" data-testid="theta-v-ghost-note" hidden=move || !has_ghost()>
                "Grey: the curve before the effect was switched off."
            </p>
            <LimitsNote />
        </figure>
    }
}

/// The θ axis field and what resets it: the text typed, its rejection,
/// and the link's `theta_max` (so a shared link shows the same θ axis).
#[derive(Clone, Copy)]
struct ThetaField {
    view: ThetaVView,
    theta_max: RwSignal<Option<f64>>,
    text: RwSignal<String>,
    error: RwSignal<Option<String>>,
}

impl ThetaField {
    fn new(view: ThetaVView) -> Self {
        let ThetaMax(theta_max) = expect_context::<ThetaMax>();
        let text = RwSignal::new(shown(theta_max.get_untracked()));
        let error = RwSignal::new(None::<String>);
        // A change from elsewhere (a link, Back, an import) rewrites the
        // field, unless it already reads as that value (the user is typing).
        effect(move |_| {
            let t = theta_max.get();
            if text.with_untracked(|x| share::parse_theta_max(x).ok()) != Some(t) {
                text.set(shown(t));
                error.set(None);
            }
        });
        Self {
            view,
            theta_max,
            text,
            error,
        }
    }

    /// Back to the automatic window: no zoom or pan, and no typed θ range.
    fn reset(&self) {
        self.view.set_zoom(None);
        self.theta_max.set(None);
        self.text.set(String::new());
        self.error.set(None);
    }

    /// Whether the view is the automatic one (tracked).
    fn at_auto(&self) -> bool {
        self.view.zoomed.with(Option::is_none)
            && self.theta_max.with(Option::is_none)
            && self.text.with(String::is_empty)
    }

    /// The field's text changed: applied if it parses, flagged if not.
    fn input(&self, t: String) {
        match share::parse_theta_max(&t) {
            Ok(v) => {
                self.error.set(None);
                self.theta_max.set(v);
                self.view.set_zoom(None);
            }
            Err(e) => self
                .error
                .set(Some(format!("theta_max = {}: {e}", clip(t.trim(), 24)))),
        }
        self.text.set(t);
    }
}

/// θ as the field shows it (empty: automatic).
fn shown(t: Option<f64>) -> String {
    t.map(fmt_num).unwrap_or_default()
}

/// Paints the curve (with the ghost and the pinned design) whenever it,
/// the window or the canvas change; returns the plotting area in CSS px,
/// for the pointer handlers.
fn paint_base(
    base: NodeRef<Canvas>,
    surface: ReadSignal<Surface>,
    view: ThetaVView,
) -> StoredValue<Option<Rect>> {
    let d = expect_context::<Derived>();
    let ghosts = expect_context::<GhostCurves>();
    let pinned = expect_context::<PinnedCurves>();
    let window = view.window;
    let plot_css = StoredValue::new(None::<Rect>);
    effect(move |_| {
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
    plot_css
}

/// The chart's heading: its title, the collapse button (phones) and the
/// log–log switch.
#[component]
fn ThetaVHead(
    /// Whether the chart is collapsed to its heading.
    collapsed: RwSignal<bool>,
) -> impl IntoView {
    let d = expect_context::<Derived>();
    let ThetaLogLog(loglog) = expect_context::<ThetaLogLog>();
    let Viewport(viewport) = expect_context::<Viewport>();
    let log_on = move || d.axes.get() == Axes::LogLog;
    let toggle_collapse = move |_| {
        collapsed.update(|c| *c = !*c);
        if !collapsed.get_untracked() {
            // The canvas had no size while hidden: re-measure.
            viewport.update(|v| *v += 1);
        }
    };
    view! {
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
                    prop:checked=move || log_on()
                    on:change=move |ev| loglog.set(event_target_checked(&ev))
                />
                "log–log axes"
            </label>
        </figcaption>
    }
}

/// The view tools: the top of the θ axis, zoom in and out, reset.
#[component]
fn ThetaVTools(
    /// The θ axis field.
    field: ThetaField,
) -> impl IntoView {
    let view = field.view;
    view! {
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
                aria-invalid=move || if field.error.with(Option::is_some) { "true" } else { "false" }
                aria-describedby="err-theta_max"
                prop:value=move || field.text.get()
                on:input=move |ev| field.input(event_target_value(&ev))
            />
            <span class="unit">"°"</span>
            <button type="button" data-testid="theta-v-zoom-in" aria-label="Zoom in" on:click=move |_| view.zoom_by(0.5, None)>"+"</button>
            <button type="button" data-testid="theta-v-zoom-out" aria-label="Zoom out" on:click=move |_| view.zoom_by(2.0, None)>"−"</button>
            <button
                type="button"
                data-testid="theta-v-reset-view"
                disabled=move || field.at_auto()
                on:click=move |_| field.reset()
            >
                "Reset view"
            </button>
        </div>
    }
}

/// The canvas the curve is painted on, with the pointer's zoom and pan:
/// the wheel zooms about the pointer, a mouse drag pans, a double click
/// resets.
#[component]
fn ThetaVCanvas(
    /// The canvas (painted by [`paint_base`]).
    base: NodeRef<Canvas>,
    /// The plotting area, CSS px (None: not painted yet).
    plot_css: StoredValue<Option<Rect>>,
    /// The θ axis field (a double click resets it).
    field: ThetaField,
) -> impl IntoView {
    let d = expect_context::<Derived>();
    let view = field.view;
    let zoomed = view.zoomed;
    let window = view.window;
    let log_on = move || d.axes.get() == Axes::LogLog;
    // Pointer position as fractions of the plotting area (x from the
    // left, y from the bottom).
    let fraction = move |x: i32, y: i32| {
        let p = plot_css.get_value()?;
        let w = f64::from((p.x1 - p.x0).max(1));
        let h = f64::from((p.y1 - p.y0).max(1));
        Some((f64::from(x - p.x0) / w, f64::from(p.y1 - y) / h))
    };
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
        view.zoom_by(factor, Some(at));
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
            view.set_zoom(Some(w0.panned(d.axes.get_untracked(), (-dx, dy))));
        }
    };
    let on_up = move |_| drag.set_value(None);
    view! {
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
                SWEEPS.load(std::sync::atomic::Ordering::Relaxed).to_string()
            }
            role="img"
            on:wheel=on_wheel
            on:pointerdown=on_down
            on:pointermove=on_move
            on:pointerup=on_up
            on:pointercancel=move |_| drag.set_value(None)
            on:dblclick=move |_| field.reset()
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
    }
}

/// The marker over the canvas: the current V's line, the ring at its θ,
/// and an arrow at the edge with the value for a state off the chart. In
/// device pixels, as the canvas: the overlay's viewBox is the backing
/// store's size.
#[component]
fn ThetaVMarker(
    /// The canvas's surface.
    surface: ReadSignal<Surface>,
) -> impl IntoView {
    let d = expect_context::<Derived>();
    let view = expect_context::<ThetaVView>();
    let window = view.window;
    let marker = view.marker;
    let px = memo(move |_| {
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
    let sc = move || surface.get().scale();
    let line = move || px.get().and_then(|p| p.line);
    let ring = move || px.get().and_then(|p| p.ring);
    let off = move || px.get().and_then(|p| p.off);
    view! {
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
                            svg_points(&o.arrow(sc().i(10)))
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
    }
}

/// The notes under the chart: the log–log caption, and what the automatic
/// view leaves out above its top, with a button to see it.
#[component]
fn ThetaVNotes() -> impl IntoView {
    let d = expect_context::<Derived>();
    let view = expect_context::<ThetaVView>();
    let ThetaMax(theta_max) = expect_context::<ThetaMax>();
    let zoomed = view.zoomed;
    let window = view.window;
    let whole = view.whole;
    let log_on = move || d.axes.get() == Axes::LogLog;
    // Not once the user zoomed or set the θ range: they chose the view.
    let note = memo(move |_| {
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
    view! {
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
                        view.set_zoom(Some(w));
                    }
                }
            >
                "Show the whole branch"
            </button>
        </p>
    }
}
