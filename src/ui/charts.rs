//! The three charts on `<canvas>`, each redrawn by its own effect, so only
//! a chart whose data changed is drawn again. The drawing itself is
//! [`crate::plot`]'s, shared with the SVG tests.

use leptos::html::Canvas;
use leptos::prelude::*;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters_canvas::CanvasBackend;
use web_sys::HtmlCanvasElement;

use super::state::{Derived, Effects, ThetaLogLog, Viewport};
use crate::model::Solution;
use crate::plot;
use crate::plot::theta_v::Axes;
use crate::plot::Scale;

/// A canvas's CSS box and the screen's density: the canvas holds
/// css × scale device pixels and the chart is drawn at that scale, so it
/// is sharp on a high-density screen.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Surface {
    /// CSS box, px.
    css: (u32, u32),
    /// Device pixels per CSS pixel (`devicePixelRatio`).
    scale: Scale,
}

impl Surface {
    /// The backing store's size, device px.
    fn device(&self) -> (u32, u32) {
        self.scale.size(self.css)
    }
}

/// A canvas's surface, measured only when the viewport changes (measuring
/// forces a layout, which is slow while dragging). A zoom, which changes
/// `devicePixelRatio`, fires a resize too.
fn canvas_surface(node: NodeRef<Canvas>) -> ReadSignal<Surface> {
    let Viewport(viewport) = expect_context::<Viewport>();
    let (surface, set_surface) = signal(Surface {
        css: (0, 0),
        scale: Scale::ONE,
    });
    Effect::new(move |_| {
        viewport.track();
        if let Some(c) = node.get() {
            let ratio = web_sys::window().map_or(1.0, |w| w.device_pixel_ratio());
            let now = Surface {
                css: (
                    c.client_width().max(0) as u32,
                    c.client_height().max(0) as u32,
                ),
                scale: Scale::from_ratio(ratio),
            };
            if now != surface.get_untracked() {
                set_surface.set(now);
            }
        }
    });
    surface
}

/// Paints with `f` on `canvas`, its backing store resized to the
/// surface's device size first if needed. Every chart paints its own
/// opaque background.
fn paint(
    canvas: &HtmlCanvasElement,
    surface: Surface,
    f: impl FnOnce(&DrawingArea<CanvasBackend, Shift>),
) {
    let (w, h) = surface.device();
    if w == 0 || h == 0 {
        return;
    }
    if canvas.width() != w {
        canvas.set_width(w);
    }
    if canvas.height() != h {
        canvas.set_height(h);
    }
    if let Some(backend) = CanvasBackend::with_canvas_object(canvas.clone()) {
        let root = backend.into_drawing_area();
        f(&root);
        let _ = root.present();
    }
}

/// Keeps the canvas at `node` painted with `draw` over the value of
/// `data`: repainted when the data changes or the canvas changes size or
/// pixel density, and only then.
fn keep_painted<T: Send + Sync + 'static>(
    node: NodeRef<Canvas>,
    data: Memo<Option<T>>,
    draw: impl Fn(&DrawingArea<CanvasBackend, Shift>, &T, Scale) + 'static,
) {
    let surface = canvas_surface(node);
    Effect::new(move |_| {
        let surface = surface.get();
        let Some(canvas) = node.get() else { return };
        data.with(|v| {
            if let Some(v) = v {
                paint(&canvas, surface, |a| draw(a, v, surface.scale));
            }
        });
    });
}

/// θ against V, from 0 to V_max, with the fold and the current V. The
/// curve is a canvas redrawn only when the curve changes; the marker is an
/// SVG overlay placed with the chart's own pixel mapping, so dragging V
/// moves two elements and redraws nothing.
#[component]
pub fn ThetaVChart() -> impl IntoView {
    let d = expect_context::<Derived>();
    let base = NodeRef::<Canvas>::new();
    let surface = canvas_surface(base);
    // The marker: current V and its θ (if any). A memo, so changes
    // elsewhere in the solution do not move it.
    let marker = Memo::new(move |_| {
        d.solution.with(|s| match s {
            Ok(Solution::Ok(st)) => Some((st.v_kv, Some(st.theta_deg))),
            Ok(Solution::NoEquilibrium { .. }) => d
                .model
                .with(|m| m.as_ref().ok().map(|m| (m.design.voltage * 1e-3, None))),
            Err(_) => None,
        })
    });
    Effect::new(move |_| {
        let surface = surface.get();
        let axes = d.axes.get();
        let Some(canvas) = base.get() else { return };
        d.curve.with(|c| {
            if let Some(c) = c {
                paint(&canvas, surface, |a| {
                    let _ = plot::theta_v::draw_base(a, &c.value, axes, surface.scale);
                });
            }
        });
    });
    // In device pixels, as the canvas: the overlay's viewBox is the
    // backing store's size.
    let px = Memo::new(move |_| {
        let s = surface.get();
        let axes = d.axes.get();
        let (v, theta) = marker.get()?;
        d.curve.with(|c| {
            c.as_ref().and_then(|c| {
                plot::theta_v::marker_px(&c.value, axes, s.device(), s.scale, v, theta)
            })
        })
    });
    let sc = move || surface.get().scale;
    let ThetaLogLog(loglog) = expect_context::<ThetaLogLog>();
    let log_on = move || d.axes.get() == Axes::LogLog;
    let x = move || px.get().map_or(-100, |p| p.x).to_string();
    let ring = move || px.get().and_then(|p| p.ring);
    view! {
        <figure class="chart">
            <figcaption class="chart-head">
                <span>"Bending angle θ against voltage V"</span>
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
            <div class="stack">
                <canvas
                    node_ref=base
                    data-testid="chart-theta-v"
                    role="img"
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
                <svg
                    class="overlay"
                    data-testid="chart-theta-v-marker"
                    aria-hidden="true"
                    viewBox=move || {
                        let (w, h) = surface.get().device();
                        format!("0 0 {} {}", w.max(1), h.max(1))
                    }
                >
                    <line
                        x1=x
                        x2=x
                        y1=move || px.get().map_or(0, |p| p.y_top).to_string()
                        y2=move || px.get().map_or(0, |p| p.y_bottom).to_string()
                        stroke="#22222a"
                        stroke-width=move || sc().u(1).to_string()
                        stroke-dasharray=move || format!("{} {}", sc().u(5), sc().u(4))
                    ></line>
                    <circle
                        cx=move || ring().map_or(-100, |r| r.0).to_string()
                        cy=move || ring().map_or(-100, |r| r.1).to_string()
                        r=move || sc().u(6).to_string()
                        fill="none"
                        stroke="#22222a"
                        stroke-width=move || sc().u(2).to_string()
                    ></circle>
                </svg>
            </div>
            <p class="note" id="theta-v-loglog-note" data-testid="theta-v-note" hidden=move || !log_on()>
                {plot::theta_v::QUADRATIC_CAPTION}
                ": the dashed line has slope 2, through the lowest voltage shown (V_max/100)."
            </p>
        </figure>
    }
}

/// The energy terms against θ at the current V.
#[component]
pub fn EnergyChart() -> impl IntoView {
    let d = expect_context::<Derived>();
    let node = NodeRef::<Canvas>::new();
    keep_painted(node, d.energy, |a, e, scale| {
        let _ = plot::energy::draw_with(a, &e.value, false, scale);
    });
    view! {
        <figure class="chart">
            <figcaption>"Energy terms against θ at the current V"</figcaption>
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
    keep_painted(node, d.shape, |a, s, scale| {
        let _ = plot::shape::draw_with(a, s, false, scale);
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
        <figure class="chart chart-shape">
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
    let items = move || {
        let scene = scene.get();
        scene
            .effects()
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
                view! {
                    <li>
                        <span class="line" style=css></span>
                        {plot::energy::series_label(e)}
                    </li>
                }
            })
            .collect_view()
    };
    view! { <ul class="legend" aria-label="Series">{items}</ul> }
}
