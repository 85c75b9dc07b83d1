//! The θ–V chart's frames: its margins and label areas on linear or
//! log–log axes, the one mapping from (V, θ) to pixels that the chart,
//! its overlays and the marker all build.

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::window::{Axes, Window};
use crate::plot::layout::{text_height, text_width, y_label_area, Rect};
use crate::plot::{tick, Scale};

/// A chart with linear (V kV, θ deg) axes.
pub(super) type Frame<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;
/// A chart with logarithmic (V kV, θ deg) axes.
pub(super) type LogFrame<'a, DB> = ChartContext<'a, DB, Cartesian2d<LogCoord<f64>, LogCoord<f64>>>;

/// Chart text size, px at scale 1.
pub(super) const FONT_PX: f64 = 13.0;

/// Width of the y label area for `w` on `axes`, px at scale 1: the widest
/// tick label plus the axis title (so "θ (deg)" never overlaps 5-digit
/// ticks), and the label.
pub(super) fn y_area(w: &Window, axes: Axes) -> (i32, String) {
    match axes {
        Axes::Linear => y_label_area(w.theta.0, w.theta.1, 6, FONT_PX, tick),
        Axes::LogLog => {
            // Decade ticks: the widest is at one end.
            let lo = 10f64.powf(w.theta.0.log10().ceil());
            let hi = 10f64.powf(w.theta.1.log10().floor());
            let (a, b) = (tick(lo), tick(hi));
            let widest = if a.chars().count() > b.chars().count() {
                a
            } else {
                b
            };
            let width = text_width(&widest, FONT_PX) + 6 + text_height(FONT_PX) + 10;
            (width.max(58), widest)
        }
    }
}

/// How many ticks the linear axes ask for (at most 7 across, 6 up):
/// thinned so that the widest V label, with a gap of 1.5 em, fits each
/// step across the plot, and a label height and a half each step up (a
/// phone's plot, a zoomed window's long labels: they overlapped).
pub(super) fn tick_counts(w: &Window, plot: Rect, sc: Scale) -> (usize, usize) {
    let font = sc.font(FONT_PX);
    let (_, widest) = y_label_area(w.v.0, w.v.1, 7, FONT_PX, tick);
    let step_x = text_width(&widest, font) + (1.5 * font).ceil() as i32;
    let step_y = (1.5 * f64::from(text_height(font))).ceil() as i32;
    let fit = |len: i32, step: i32, most: usize| {
        usize::try_from(len / step.max(1))
            .unwrap_or(0)
            .clamp(2, most)
    };
    (
        fit(plot.x1 - plot.x0, step_x, 7),
        fit(plot.y1 - plot.y0, step_y, 6),
    )
}

/// The chart's builder with its margins and label areas.
fn builder<'a, 'b, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    w: &Window,
    axes: Axes,
    sc: Scale,
) -> ChartBuilder<'a, 'b, DB> {
    let (y_w, _) = y_area(w, axes);
    let mut b = ChartBuilder::on(area);
    b.margin_top(sc.u(14))
        .margin_right(sc.u(18))
        .x_label_area_size(sc.u(40))
        .y_label_area_size(sc.u(y_w.max(46) as u32));
    b
}

/// The linear chart's coordinate system on `area`: shared by the base
/// layer and the marker overlay, so both map (V, θ) to the same pixels.
pub fn frame<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    w: &Window,
    sc: Scale,
) -> Result<Frame<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    let chart = builder(area, w, Axes::Linear, sc)
        .build_cartesian_2d(w.v.0..w.v.1, w.theta.0..w.theta.1)?;
    crate::plot::record::note_axes(&chart);
    Ok(chart)
}

/// The log–log chart's coordinate system on `area`.
pub fn log_frame<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    w: &Window,
    sc: Scale,
) -> Result<LogFrame<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    let chart = builder(area, w, Axes::LogLog, sc).build_cartesian_2d(
        (w.v.0..w.v.1).log_scale(),
        (w.theta.0..w.theta.1).log_scale(),
    )?;
    crate::plot::record::note_axes(&chart);
    Ok(chart)
}

/// `r` shrunk by `d` px on every side.
pub(super) fn inset(r: Rect, d: i32) -> Rect {
    Rect {
        x0: r.x0 + d,
        y0: r.y0 + d,
        x1: r.x1 - d,
        y1: r.y1 - d,
    }
}
