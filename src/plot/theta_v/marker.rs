//! The layer that follows the slider: the line at the current V, the
//! ring at its θ, or an arrow at the edge the state lies beyond.

use plotters::coord::ranged1d::Ranged;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::frame::{frame, inset, log_frame, FONT_PX};
use super::labels::base_labels;
use super::window::{Axes, Window};
use crate::analysis::curves::ThetaVCurve;
use crate::plot::format::sig;
use crate::plot::layout::{place, plot_rect, text_height, text_width, Label, Rect};
use crate::plot::{DrawResult, Scale, FONT, INK};

/// Which edge an off-scale arrow points at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Edge {
    Left,
    Right,
    Top,
    Bottom,
}

/// The state when it lies off the chart: an arrow at the edge it lies
/// beyond, and its value in words.
#[derive(Clone, Debug, PartialEq)]
pub struct OffScale {
    /// The arrow's tip, px, on the edge.
    pub tip: (i32, i32),
    pub edge: Edge,
    /// "V = 5 kV, θ = 41.33° →", placed inside the plot next to the arrow.
    pub label: Label,
}

impl OffScale {
    /// The arrow's three corners, `size` px long.
    pub fn arrow(&self, size: i32) -> [(i32, i32); 3] {
        let (x, y) = self.tip;
        let s = size;
        let h = size / 2;
        match self.edge {
            Edge::Left => [(x, y), (x + s, y - h), (x + s, y + h)],
            Edge::Right => [(x, y), (x - s, y - h), (x - s, y + h)],
            Edge::Top => [(x, y), (x - h, y + s), (x + h, y + s)],
            Edge::Bottom => [(x, y), (x - h, y - s), (x + h, y - s)],
        }
    }
}

/// Where the marker goes on a `size` px chart.
#[derive(Clone, Debug, PartialEq)]
pub struct MarkerPx {
    /// The dashed line at the current V: x and its vertical extent (None
    /// if V is off the chart). It runs from the axis up to the ring, or,
    /// without an equilibrium, up to just below the labels of the band.
    pub line: Option<(i32, i32, i32)>,
    /// The ring at (V, θ), if both are on the chart.
    pub ring: Option<(i32, i32)>,
    /// The indicator at the edge, if V or θ is off the chart.
    pub off: Option<OffScale>,
}

/// The marker's pixels in a chart frame.
#[allow(clippy::too_many_arguments)]
fn marker_in<DB, X, Y>(
    chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
    _curve: &ThetaVCurve,
    w: &Window,
    sc: Scale,
    base_labels: &[Label],
    v: f64,
    theta: Option<f64>,
) -> MarkerPx
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let plot = plot_rect(chart);
    let font_px = sc.font(FONT_PX);
    let theta = theta.filter(|t| t.is_finite());
    let value_text = match theta {
        Some(t) => format!("V = {} kV, θ = {}°", sig(v, 4), sig(t, 4)),
        None => format!("V = {} kV, no equilibrium", sig(v, 4)),
    };
    let (lh, gap) = (text_height(font_px), sc.i(6));
    let bounds = inset(plot, sc.i(3));
    let label_at = |text: &str, cands: &[(i32, i32)]| {
        let size = (text_width(text, font_px), lh);
        let avoid: Vec<Rect> = base_labels.iter().map(Label::rect).collect();
        let (x, y) = place(cands, size, bounds, &avoid);
        Label {
            text: text.to_string(),
            x,
            y,
            font_px,
        }
    };
    if !w.has_v(v) {
        // Off to the left or right: an arrow at that edge, at the θ height
        // if θ is on the chart, else mid-height.
        let edge = if v < w.v.0 { Edge::Left } else { Edge::Right };
        let y = match theta {
            Some(t) if w.has_theta(t) => chart.backend_coord(&(w.v.0, t)).1,
            Some(t) if t > w.theta.1 => plot.y0 + sc.i(10),
            Some(_) => plot.y1 - sc.i(10),
            None => (plot.y0 + plot.y1) / 2,
        };
        let x = if edge == Edge::Left { plot.x0 } else { plot.x1 };
        let text = if edge == Edge::Left {
            format!("← {value_text}")
        } else {
            format!("{value_text} →")
        };
        let tw = text_width(&text, font_px);
        let cands = if edge == Edge::Left {
            [
                (x + sc.i(14), y - lh / 2),
                (x + sc.i(14), y + sc.i(8)),
                (x + sc.i(14), y - lh - sc.i(8)),
            ]
        } else {
            [
                (x - sc.i(14) - tw, y - lh / 2),
                (x - sc.i(14) - tw, y + sc.i(8)),
                (x - sc.i(14) - tw, y - lh - sc.i(8)),
            ]
        };
        let label = label_at(&text, &cands);
        return MarkerPx {
            line: None,
            ring: None,
            off: Some(OffScale {
                tip: (x, y),
                edge,
                label,
            }),
        };
    }
    let (x, y_bottom) = chart.backend_coord(&(v, w.theta.0));
    match theta {
        Some(t) if w.has_theta(t) => {
            let ring = chart.backend_coord(&(v, t));
            MarkerPx {
                line: Some((x, ring.1 + sc.i(6), y_bottom)),
                ring: Some(ring),
                off: None,
            }
        }
        Some(t) => {
            let edge = if t > w.theta.1 {
                Edge::Top
            } else {
                Edge::Bottom
            };
            let y = if edge == Edge::Top { plot.y0 } else { plot.y1 };
            let text = if edge == Edge::Top {
                format!("θ = {}° ↑", sig(t, 4))
            } else {
                format!("θ = {}° ↓", sig(t, 4))
            };
            let tw = text_width(&text, font_px);
            let ly = if edge == Edge::Top {
                y + sc.i(14)
            } else {
                y - sc.i(14) - lh
            };
            let label = label_at(&text, &[(x + gap, ly), (x - gap - tw, ly)]);
            let (top, bottom) = if edge == Edge::Top {
                (plot.y0 + sc.i(12), y_bottom)
            } else {
                (plot.y0, plot.y1 - sc.i(12))
            };
            MarkerPx {
                line: Some((x, top, bottom)),
                ring: None,
                off: Some(OffScale {
                    tip: (x, y),
                    edge,
                    label,
                }),
            }
        }
        None => {
            // No equilibrium: the line stops below any label it would cross.
            let mut top = plot.y0;
            for l in base_labels {
                let r = l.rect();
                if x >= r.x0 - sc.i(2) && x <= r.x1 + sc.i(2) {
                    top = top.max(r.y1 + sc.i(4));
                }
            }
            MarkerPx {
                line: Some((x, top.min(y_bottom), y_bottom)),
                ring: None,
                off: None,
            }
        }
    }
}

/// The marker's pixels, from the same chart frame as [`draw_base`], for
/// an overlay that moves without redrawing any canvas. A V or θ off the
/// window gives an edge indicator, never a point that is not the state.
pub fn marker_px(
    curve: &ThetaVCurve,
    axes: Axes,
    window: &Window,
    size: (u32, u32),
    sc: Scale,
    current_v_kv: f64,
    current_theta_deg: Option<f64>,
) -> Option<MarkerPx> {
    if !window.is_usable() || !current_v_kv.is_finite() {
        return None;
    }
    // Build the same frame on a throw-away recording area: nothing is kept,
    // but the mapping is exactly the canvas chart's.
    let area = crate::plot::record::frame_area(size);
    let (v, t) = (current_v_kv, current_theta_deg);
    Some(match axes {
        Axes::Linear => {
            let chart = frame(&area, window, sc).ok()?;
            let labels = base_labels(&chart, curve, axes, window, sc);
            marker_in(&chart, curve, window, sc, &labels, v, t)
        }
        Axes::LogLog => {
            let chart = log_frame(&area, window, sc).ok()?;
            let labels = base_labels(&chart, curve, axes, window, sc);
            marker_in(&chart, curve, window, sc, &labels, v, t)
        }
    })
}

/// The layer that follows the slider: the dashed line at the current V,
/// the ring at its θ, or the off-scale indicator. Draws nothing else, so
/// it can go over [`draw_base`] (exports draw both).
pub fn draw_marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    curve: &ThetaVCurve,
    axes: Axes,
    window: &Window,
    sc: Scale,
    current_v_kv: f64,
    current_theta_deg: Option<f64>,
) -> DrawResult<DB> {
    let (w, h) = area.dim_in_pixel();
    let Some(m) = marker_px(
        curve,
        axes,
        window,
        (w, h),
        sc,
        current_v_kv,
        current_theta_deg,
    ) else {
        return Ok(());
    };
    if let Some((x, y0, y1)) = m.line {
        area.draw(&DashedPathElement::new(
            vec![(x, y0), (x, y1)],
            sc.u(5),
            sc.u(4),
            INK.stroke_width(sc.u(1)),
        ))?;
    }
    if let Some(r) = m.ring {
        area.draw(&Circle::new(r, sc.u(6), INK.stroke_width(sc.u(2))))?;
    }
    if let Some(off) = &m.off {
        area.draw(&Polygon::new(off.arrow(sc.i(10)).to_vec(), INK.filled()))?;
        let l = &off.label;
        area.draw(&Text::new(
            l.text.clone(),
            (l.x, l.y),
            (FONT, l.font_px).into_font().color(&INK),
        ))?;
    }
    Ok(())
}
