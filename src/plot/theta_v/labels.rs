//! The labels at the branch's end (pull-in, runaway, "no equilibrium"),
//! placed clear of the axes, of each other and of the marker.

use plotters::coord::ranged1d::Ranged;
use plotters::prelude::*;

use super::frame::{inset, FONT_PX};
use super::window::{Axes, Window, QUADRATIC_CAPTION};
use crate::analysis::curves::ThetaVCurve;
use crate::analysis::BranchEnd;
use crate::plot::format::sig;
use crate::plot::layout::{place, plot_rect, text_height, text_width, Label, Rect};
use crate::plot::Scale;

/// The pull-in (or runaway) label and "no equilibrium", placed clear of
/// the axes and of each other: at the top of the shaded band past the
/// end if it is wide enough, else left of the end point. `end_px` is the
/// end point's pixel (None if the end is off the chart) and `band_x0` the
/// band's left edge, px. Shared by the drawing and the marker overlay,
/// which starts its V line below them.
pub(super) fn end_labels(
    curve: &ThetaVCurve,
    plot: Rect,
    end_px: Option<(i32, i32)>,
    band_x0: Option<i32>,
    avoid: &[Rect],
    sc: Scale,
) -> Vec<Label> {
    let Some((v_end, _)) = curve.end else {
        return Vec::new();
    };
    let font_px = sc.font(FONT_PX);
    let h = text_height(font_px);
    let first = match curve.branch_end {
        BranchEnd::Fold { .. } => format!("pull-in {} kV", sig(v_end, 4)),
        _ => format!("runaway {} kV", sig(v_end, 4)),
    };
    let second = "no equilibrium".to_string();
    let (w1, w2) = (text_width(&first, font_px), text_width(&second, font_px));
    let bounds = inset(plot, sc.i(3));
    let gap = sc.i(6);
    let mut candidates1 = Vec::new();
    let mut candidates2 = Vec::new();
    if let Some(bx) = band_x0 {
        // Top of the band, or lower rows of it if something is there.
        for k in 0..4 {
            candidates1.push((bx + gap, plot.y0 + gap + k * (h + sc.i(2))));
        }
        candidates2.push((bx + gap, plot.y0 + gap + h + sc.i(2)));
    }
    if let Some((px, py)) = end_px {
        candidates1.extend([
            (px - w1 - gap, py + sc.i(4)),
            (px - w1 - gap, py - h - sc.i(4)),
            (px + gap, py + sc.i(4)),
            (px - w1 / 2, py + h),
        ]);
        candidates2.extend([
            (px - w2 - gap, py + h + sc.i(8)),
            (px + gap, py + h + sc.i(8)),
            (px - w2 - gap, py - 2 * h - sc.i(6)),
        ]);
    }
    if candidates1.is_empty() {
        return Vec::new();
    }
    let a = place(&candidates1, (w1, h), bounds, avoid);
    let l1 = Label {
        text: first,
        x: a.0,
        y: a.1,
        font_px,
    };
    let mut avoid2 = avoid.to_vec();
    avoid2.push(l1.rect());
    let mut out = vec![l1];
    if band_x0.is_some() {
        // Below the first, in the band or beside the end point.
        let mut c2 = vec![(a.0, a.1 + h + sc.i(2))];
        c2.extend(candidates2);
        let b = place(&c2, (w2, h), bounds, &avoid2);
        out.push(Label {
            text: second,
            x: b.0,
            y: b.1,
            font_px,
        });
    }
    out
}

/// The end point and band in pixels, for [`end_labels`].
pub(super) fn end_geometry<DB, X, Y>(
    chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
    curve: &ThetaVCurve,
    w: &Window,
) -> (Option<(i32, i32)>, Option<i32>)
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let Some((v_end, t_end)) = curve.end else {
        return (None, None);
    };
    let end_px =
        (w.has_v(v_end) && w.has_theta(t_end)).then(|| chart.backend_coord(&(v_end, t_end)));
    let band = (v_end < w.v.1).then(|| chart.backend_coord(&(v_end.max(w.v.0), w.theta.1)).0);
    (end_px, band)
}

/// The band labels [`draw_base`] places (the log caption included), for
/// the marker to keep clear of.
pub(super) fn base_labels<DB, X, Y>(
    chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
    curve: &ThetaVCurve,
    axes: Axes,
    w: &Window,
    sc: Scale,
) -> Vec<Label>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let plot = plot_rect(chart);
    let mut avoid = Vec::new();
    if axes == Axes::LogLog {
        let font_px = sc.font(FONT_PX);
        let caption = Label {
            text: QUADRATIC_CAPTION.to_string(),
            x: plot.x0 + sc.i(8),
            y: plot.y0 + sc.i(6),
            font_px,
        };
        avoid.push(caption);
    }
    let (end_px, band) = end_geometry(chart, curve, w);
    let rects: Vec<Rect> = avoid.iter().map(Label::rect).collect();
    let mut out = end_labels(curve, plot, end_px, band, &rects, sc);
    out.extend(avoid);
    out
}
