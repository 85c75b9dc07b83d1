//! The design limits on the θ–V chart, as pixels for an overlay: the
//! breakdown voltage (a line, and a shade beyond it) and the jumps of the
//! hysteresis loop (pull-in → snap, release → return) as arrows. The
//! mapping is the θ–V chart's own frame ([`super::theta_v`]), built on a
//! throw-away SVG backend, so the overlay sits exactly on the canvas.
//!
//! Nothing here depends on V: the overlay moves only when the design, the
//! window or the canvas changes.

use plotters::prelude::*;

use super::layout::{self, Rect};
use super::theta_v::{self, Axes, Window};
use super::Scale;

/// The limits to mark, in chart units (kV, degrees).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LimitMarks {
    /// V_breakdown, kV, and θ there, degrees.
    pub breakdown: Option<(f64, f64)>,
    /// Pull-in (V kV, θ deg) → snap θ deg.
    pub snap: Option<((f64, f64), f64)>,
    /// Release (V kV, θ deg) → return θ deg.
    pub ret: Option<((f64, f64), f64)>,
}

/// The breakdown line and shade, device px.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BreakdownPx {
    /// x of V_breakdown.
    pub x: i32,
    /// The plotting area: the shade runs from `x` to `plot.x1`.
    pub plot: Rect,
}

/// One jump, device px: a vertical arrow at constant V from `from` to
/// `to`, each clamped to the plotting area; `clipped` says whether the
/// head (or tail) lies beyond the edge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JumpPx {
    pub x: i32,
    pub y_from: i32,
    pub y_to: i32,
    /// The target θ is off the chart (the arrow stops at the edge).
    pub to_clipped: bool,
    /// The start θ is off the chart.
    pub from_clipped: bool,
}

impl JumpPx {
    /// The arrow head's triangle at `y_to`, `size` px.
    pub fn head(&self, size: i32) -> [(i32, i32); 3] {
        let up = self.y_to < self.y_from;
        let (x, y, h) = (self.x, self.y_to, size / 2);
        if up {
            [(x, y), (x - h, y + size), (x + h, y + size)]
        } else {
            [(x, y), (x - h, y - size), (x + h, y - size)]
        }
    }
}

/// Everything the overlay draws.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LimitsPx {
    pub breakdown: Option<BreakdownPx>,
    pub snap: Option<JumpPx>,
    pub ret: Option<JumpPx>,
}

/// The limits' pixels on a `size` px θ–V chart with `axes` and `window`.
/// A limit whose V is off the window is left out.
pub fn limits_px(
    marks: &LimitMarks,
    axes: Axes,
    window: &Window,
    size: (u32, u32),
    sc: Scale,
) -> Option<LimitsPx> {
    if !window.is_usable() {
        return None;
    }
    let area = super::record::frame_area(size);
    Some(match axes {
        Axes::Linear => {
            let chart = theta_v::frame(&area, window, sc).ok()?;
            build(&chart, marks, window)
        }
        Axes::LogLog => {
            let chart = theta_v::log_frame(&area, window, sc).ok()?;
            build(&chart, marks, window)
        }
    })
}

fn build<DB, X, Y>(
    chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
    marks: &LimitMarks,
    w: &Window,
) -> LimitsPx
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let plot = layout::plot_rect(chart);
    let breakdown = marks
        .breakdown
        .filter(|(v, _)| v.is_finite() && w.has_v(*v))
        .map(|(v, _)| BreakdownPx {
            x: chart.backend_coord(&(v, w.theta.0)).0,
            plot,
        });
    // θ clamped to the window (log axes cannot map θ ≤ 0).
    let y_of = |t: f64| -> (i32, bool) {
        let c = t.clamp(w.theta.0, w.theta.1);
        let y = chart.backend_coord(&(w.v.0, c)).1;
        (y, !w.has_theta(t))
    };
    let jump = |j: Option<((f64, f64), f64)>| {
        let ((v, from), to) = j?;
        if !(v.is_finite() && from.is_finite() && to.is_finite() && w.has_v(v)) {
            return None;
        }
        let x = chart.backend_coord(&(v, w.theta.0)).0;
        let (y_from, from_clipped) = y_of(from);
        let (y_to, to_clipped) = y_of(to);
        (y_from != y_to).then_some(JumpPx {
            x,
            y_from,
            y_to,
            to_clipped,
            from_clipped,
        })
    };
    LimitsPx {
        breakdown,
        snap: jump(marks.snap),
        ret: jump(marks.ret),
    }
}

/// A polyline of (V kV, θ deg) points in device px on the θ–V chart, with
/// the plotting area to clip it to. Points off the window map beyond the
/// plot (the overlay clips them); on log axes, points with V or θ ≤ 0 are
/// left out.
pub fn polyline_px(
    points: &[(f64, f64)],
    axes: Axes,
    window: &Window,
    size: (u32, u32),
    sc: Scale,
) -> Option<(Vec<(i32, i32)>, Rect)> {
    if !window.is_usable() {
        return None;
    }
    let area = super::record::frame_area(size);
    let ok = |&&(v, t): &&(f64, f64)| {
        v.is_finite() && t.is_finite() && (axes == Axes::Linear || (v > 0.0 && t > 0.0))
    };
    Some(match axes {
        Axes::Linear => {
            let chart = theta_v::frame(&area, window, sc).ok()?;
            let px = points
                .iter()
                .filter(ok)
                .map(|p| chart.backend_coord(p))
                .collect();
            (px, layout::plot_rect(&chart))
        }
        Axes::LogLog => {
            let chart = theta_v::log_frame(&area, window, sc).ok()?;
            let px = points
                .iter()
                .filter(ok)
                .map(|p| chart.backend_coord(p))
                .collect();
            (px, layout::plot_rect(&chart))
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn breakdown_line_is_where_the_axis_puts_its_voltage() {
        let w = Window {
            v: (0.0, 20.0),
            theta: (0.0, 100.0),
        };
        let marks = LimitMarks {
            breakdown: Some((10.0, 50.0)),
            ..Default::default()
        };
        let px = limits_px(&marks, Axes::Linear, &w, (600, 400), Scale::ONE).unwrap();
        let b = px.breakdown.unwrap();
        let mid = (b.plot.x0 + b.plot.x1) / 2;
        assert!((b.x - mid).abs() <= 1, "{b:?}");
        // Off the window: nothing.
        let marks = LimitMarks {
            breakdown: Some((30.0, 50.0)),
            ..Default::default()
        };
        let px = limits_px(&marks, Axes::Linear, &w, (600, 400), Scale::ONE).unwrap();
        assert!(px.breakdown.is_none());
    }

    #[test]
    fn jumps_are_clamped_to_the_plot() {
        let w = Window {
            v: (0.0, 25.0),
            theta: (0.0, 4000.0),
        };
        let marks = LimitMarks {
            snap: Some(((20.0, 3100.0), 17800.0)),
            ret: Some(((17.7, 12000.0), 1000.0)),
            ..Default::default()
        };
        let px = limits_px(&marks, Axes::Linear, &w, (600, 400), Scale::ONE).unwrap();
        let s = px.snap.unwrap();
        assert!(s.to_clipped && !s.from_clipped && s.y_to < s.y_from);
        let r = px.ret.unwrap();
        assert!(r.from_clipped && !r.to_clipped && r.y_to > r.y_from);
    }
}
