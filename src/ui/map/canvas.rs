//! The map's chart (painted through the shared helper; click a cell to
//! move the design there) and where the design and the optimum are
//! against it.

use leptos::html::Canvas;
use leptos::prelude::*;

use crate::ui::erased::memo;

use super::super::paint::keep_painted;
use super::super::state::{Design, DesignNoV};
use super::engine::{axis_of, axis_sel};
use super::sel::MapSel;
use crate::design::map::{off_map_note, place, Axis};
use crate::model::params::spec;
use crate::plot::map::{MapChart, MapHits};

/// The chart, and the note under it.
#[component]
pub(super) fn MapCanvas(
    /// The panel's shared signals.
    sel: MapSel,
    /// The chart as last published (None: nothing yet).
    chart: RwSignal<Option<MapChart>>,
    /// Cells per second on this page.
    rate: RwSignal<f64>,
) -> impl IntoView {
    let Design(design) = expect_context::<Design>();
    let MapSel { x, y, open, .. } = sel;
    let canvas = NodeRef::<Canvas>::new();
    // The chart, painted through the shared helper.
    let hits = StoredValue::new(MapHits::default());
    let data = memo(move |_| if open.get() { chart.get() } else { None });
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
    view! {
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
    }
}

/// Where the design and the optimum are against the map, in words when
/// off it (the chart draws an arrow at the edge), and a button that
/// centres the map on the design.
#[component]
pub(super) fn MapOffMap(
    /// The panel's shared signals.
    sel: MapSel,
) -> impl IntoView {
    let Design(design) = expect_context::<Design>();
    let DesignNoV(no_v) = expect_context::<DesignNoV>();
    let MapSel {
        x,
        y,
        n,
        path,
        optimum,
        custom,
        range_error,
        ..
    } = sel;
    // Where the design and the optimum are against the map, in words when
    // off it (the chart draws an arrow at the edge).
    let off_map = memo(move |_| {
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
    }
}
