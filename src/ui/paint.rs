//! Keeping a `<canvas>` painted: its surface (CSS box, pixel density, text
//! zoom), painting a chart onto it through [`crate::plot`]'s recorder,
//! publishing its label layout (`data-labels`) and repainting only when the
//! data or the surface changes while it is on screen. Used by every chart
//! panel (taken out of `charts/` so the panels do not import each other).

use leptos::html::Canvas;
use leptos::prelude::*;

use crate::ui::erased::effect;
use plotters::coord::Shift;
use plotters::prelude::*;
use web_sys::HtmlCanvasElement;

use super::state::Viewport;
use crate::plot::layout::Layout;
use crate::plot::record::{self, Recorder};
use crate::plot::Scale;

/// A canvas's CSS box, the screen's density and how large its text is:
/// the canvas holds css × dpr device pixels (sharp on a high-density
/// screen), and the chart is laid out at `dpr × zoom`, where `zoom` grows
/// with the chart's width (text scales with the chart: 13 px at 560 px
/// wide and below, up to twice that on a projector) and in presentation
/// mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Surface {
    /// CSS box, px.
    pub(crate) css: (u32, u32),
    /// Device pixels per CSS pixel (`devicePixelRatio`).
    pub(crate) dpr: Scale,
    /// Text and line scale on top of `dpr`.
    pub(crate) zoom: f64,
}

impl Surface {
    /// The backing store's size, device px.
    pub(crate) fn device(&self) -> (u32, u32) {
        self.dpr.size(self.css)
    }

    /// The scale the chart is drawn at.
    pub(crate) fn scale(&self) -> Scale {
        Scale(self.dpr.0 * self.zoom)
    }
}

/// Chart width at which text is drawn at its base size, CSS px (the
/// layout of `crate::plot` is written for charts about this wide).
pub(crate) const BASE_CHART_WIDTH: f64 = 560.0;

/// The text zoom of a chart `css_w` px wide. In presentation mode
/// (`present`: the page's root font size, px, which the stylesheet grows
/// with the screen) chart text is drawn at the page's type size, as the
/// readouts and legends are: the tick labels (13 px at zoom 1) at the
/// root size.
pub(crate) fn text_zoom(css_w: u32, present: Option<f64>) -> f64 {
    match present {
        Some(root_px) if root_px.is_finite() && root_px > 0.0 => (root_px / 13.0).clamp(1.0, 2.0),
        _ => (f64::from(css_w) / BASE_CHART_WIDTH).clamp(1.0, 2.0),
    }
}

/// The page's root font size, px (None if it cannot be read).
fn root_font_px() -> Option<f64> {
    let w = web_sys::window()?;
    let root = w.document()?.document_element()?;
    let size = w
        .get_computed_style(&root)
        .ok()??
        .get_property_value("font-size")
        .ok()?;
    size.trim_end_matches("px").parse().ok()
}

/// A canvas's surface, measured only when the viewport changes (measuring
/// forces a layout, which is slow while dragging). A zoom, which changes
/// `devicePixelRatio`, fires a resize too.
pub(crate) fn canvas_surface(node: NodeRef<Canvas>) -> ReadSignal<Surface> {
    let Viewport(viewport) = expect_context::<Viewport>();
    let Presentation(present) = expect_context::<Presentation>();
    let (surface, set_surface) = signal(Surface {
        css: (0, 0),
        dpr: Scale::ONE,
        zoom: 1.0,
    });
    effect(move |_| {
        viewport.track();
        let present = present.get();
        if let Some(c) = node.get() {
            let ratio = web_sys::window().map_or(1.0, |w| w.device_pixel_ratio());
            let css = (
                c.client_width().max(0) as u32,
                c.client_height().max(0) as u32,
            );
            let now = Surface {
                css,
                dpr: Scale::from_ratio(ratio),
                zoom: text_zoom(css.0, present.then(root_font_px).flatten()),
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
/// opaque background. The chart is recorded ([`record`]) and replayed
/// on the canvas ([`super::canvas::replay`]); a picture the canvas already
/// shows is not painted again.
pub(crate) fn paint<R>(
    canvas: &HtmlCanvasElement,
    surface: Surface,
    f: impl FnOnce(&DrawingArea<Recorder, Shift>) -> R,
) -> Option<R> {
    let (w, h) = surface.device();
    if w == 0 || h == 0 {
        return None;
    }
    let (pic, r) = record::record((w, h), f);
    queue_texts(canvas, pic.texts());
    super::canvas::replay(canvas, pic);
    Some(r)
}

/// Labels (`data-labels` JSON) waiting to be written, and whether a
/// write is due.
#[derive(Default)]
pub(crate) struct PendingLabels {
    /// Kept as laid out: serialised only when written (a V drag lays a
    /// chart out per input, ~0.15 ms of JSON each).
    charts: Vec<(HtmlCanvasElement, Layout)>,
    /// Every text a chart drew (`data-texts`), likewise.
    texts: Vec<(HtmlCanvasElement, Vec<record::TextAt>)>,
    armed: bool,
    hooked: bool,
}

thread_local! {
    static LABELS: std::cell::RefCell<PendingLabels> = std::cell::RefCell::default();
}

/// How often pending labels are written while a control is dragged, ms.
pub(crate) const LABELS_EVERY_MS: u64 = 100;

/// Publishes where a chart's text went (`data-labels`, device px), for
/// the browser tests that measure the real text. The attribute is
/// written off the input's task, at most every [`LABELS_EVERY_MS`]
/// (reading and writing a long attribute per paint was ~1 ms of a V
/// move), and at once by `window.deaFlushLabels()`, which the tests call
/// before they read it.
pub(crate) fn publish(canvas: &HtmlCanvasElement, layout: Option<Layout>) {
    let Some(l) = layout else { return };
    let go = LABELS.with(|p| {
        let mut p = p.borrow_mut();
        p.charts.retain(|(c, _)| c != canvas);
        p.charts.push((canvas.clone(), l));
        arm(&mut p)
    });
    schedule(go);
}

/// Queues every text of a chart's picture for its `data-texts` (written
/// as `data-labels` is): `[{"t", "x", "y", "f" (font px), "a" (l|c|r),
/// "b" (t|m|b), "r" (clockwise degrees)}]`, device px, so a test can
/// measure each text as drawn and check that no two overlap and none is
/// cut at the canvas's edge.
pub(crate) fn queue_texts(canvas: &HtmlCanvasElement, texts: Vec<record::TextAt>) {
    let go = LABELS.with(|p| {
        let mut p = p.borrow_mut();
        p.texts.retain(|(c, _)| c != canvas);
        p.texts.push((canvas.clone(), texts));
        arm(&mut p)
    });
    schedule(go);
}

/// Marks a write as due; (whether to set the timer, whether to install
/// `deaFlushLabels`).
fn arm(p: &mut PendingLabels) -> (bool, bool) {
    let arm = !p.armed;
    p.armed = true;
    let hook = !p.hooked;
    p.hooked = true;
    (arm, hook)
}

fn schedule((arm, hook): (bool, bool)) {
    use wasm_bindgen::closure::Closure;
    let Some(w) = web_sys::window() else { return };
    if hook {
        let flush = Closure::<dyn Fn()>::new(flush_labels);
        let _ = js_sys::Reflect::set(&w, &"deaFlushLabels".into(), flush.as_ref());
        // Lives as long as the page.
        flush.forget();
    }
    if arm {
        set_timeout(
            flush_labels,
            std::time::Duration::from_millis(LABELS_EVERY_MS),
        );
    }
}

/// Writes every pending `data-labels` that changed.
pub(crate) fn flush_labels() {
    let (charts, texts) = LABELS.with(|p| {
        let mut p = p.borrow_mut();
        p.armed = false;
        (std::mem::take(&mut p.charts), std::mem::take(&mut p.texts))
    });
    for (canvas, t) in texts {
        let json = record::texts_json(&t);
        if canvas.get_attribute("data-texts").as_deref() != Some(json.as_str()) {
            let _ = canvas.set_attribute("data-texts", &json);
        }
    }
    for (canvas, layout) in charts {
        let json = layout.to_json();
        if canvas.get_attribute("data-labels").as_deref() != Some(json.as_str()) {
            let _ = canvas.set_attribute("data-labels", &json);
        }
    }
}

/// Whether the element is (partly) in the viewport, from an
/// IntersectionObserver; false until its first report (the next frame).
pub(crate) fn on_screen<E>(node: NodeRef<E>) -> ReadSignal<bool>
where
    E: leptos::html::ElementType,
    E::Output: wasm_bindgen::JsCast + Clone + 'static,
{
    use wasm_bindgen::closure::Closure;
    use wasm_bindgen::JsCast;
    use web_sys::{js_sys, IntersectionObserver, IntersectionObserverEntry};
    let (visible, set_visible) = signal(false);
    effect(move |_| {
        let Some(el) = node.get() else { return };
        let el: &web_sys::Element = el.unchecked_ref();
        let cb = Closure::<dyn FnMut(js_sys::Array)>::new(move |entries: js_sys::Array| {
            if let Some(e) = entries.iter().last() {
                set_visible.set(
                    e.unchecked_into::<IntersectionObserverEntry>()
                        .is_intersecting(),
                );
            }
        });
        match IntersectionObserver::new(cb.as_ref().unchecked_ref()) {
            Ok(obs) => {
                obs.observe(el);
                // The observer and its callback live as long as the page.
                cb.forget();
            }
            // No observer: always visible.
            Err(_) => set_visible.set(true),
        }
    });
    visible
}

/// Keeps the canvas at `node` painted with `draw` over the value of
/// `data`: repainted when the data changes or the canvas changes size or
/// pixel density, and only then. Off screen nothing is tracked or drawn
/// (dragging V with the shape scrolled away does not draw the shape); the
/// chart catches up when it scrolls into view.
pub(crate) fn keep_painted<T: Send + Sync + 'static>(
    node: NodeRef<Canvas>,
    data: Memo<Option<T>>,
    draw: impl Fn(&DrawingArea<Recorder, Shift>, &T, Scale) -> Option<Layout> + 'static,
) {
    let surface = canvas_surface(node);
    let visible = on_screen(node);
    effect(move |_| {
        if !visible.get() {
            return;
        }
        let surface = surface.get();
        let Some(canvas) = node.get() else { return };
        data.with(|v| {
            if let Some(v) = v {
                let layout = paint(&canvas, surface, |a| draw(a, v, surface.scale())).flatten();
                publish(&canvas, layout);
            }
        });
    });
}

/// Whether presentation mode is on (larger type, fewer panels), in context.
#[derive(Clone, Copy)]
pub struct Presentation(pub RwSignal<bool>);
