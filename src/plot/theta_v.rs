//! Bending angle θ against voltage V along the stable branch from V = 0:
//! the chart of [`ThetaVCurve`] (its data from
//! [`theta_v_curve`](crate::analysis::curves::theta_v_curve), which ends
//! where the branch ends, approaching a fold so its steep final rise
//! θ ∝ θ_f − c√(V_f − V) is drawn, not cut off at the last grid voltage).

use plotters::coord::ranged1d::Ranged;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::format::sig;
use super::layout::{
    clip_polyline, place, plot_rect, text_height, text_width, y_label_area, Label, Layout, Rect,
};
use super::palette::{BLUE, VERMILLION};
use super::{nice_ceil, tick, DrawResult, Scale, FONT, GRID, INK};
use crate::analysis::curves::ThetaVCurve;
use crate::analysis::BranchEnd;

/// The θ axis of a curve (pure view maths on the analysis's data).
impl ThetaVCurve {
    /// Bottom of the θ axis: 0, or a round number below the smallest
    /// angle when a load bends the actuator backwards (θ < 0).
    pub fn theta_axis_min(&self) -> f64 {
        let m = self
            .points
            .iter()
            .map(|p| p.1)
            .filter(|t| t.is_finite())
            .fold(0.0, f64::min);
        if m < 0.0 {
            -nice_ceil(-m * 1.05)
        } else {
            0.0
        }
    }

    /// Top of the θ axis: a round number above the largest angle, ≥ 10°.
    pub fn theta_axis_max(&self) -> f64 {
        let m = self.points.iter().map(|p| p.1).fold(0.0, f64::max);
        nice_ceil((m * 1.05).max(10.0))
    }
}

/// The θ–V chart's axes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Axes {
    /// V from 0 and θ from 0, linear: the whole branch up to the fold.
    #[default]
    Linear,
    /// Both axes logarithmic, V from [`LOG_V_MIN_FRACTION`] · V_max: the
    /// low-voltage part becomes a straight line of slope 2 (θ ∝ V²).
    LogLog,
}

impl Axes {
    /// Log–log if `loglog`, else linear (the link's `loglog` flag).
    pub fn from_loglog(loglog: bool) -> Self {
        if loglog {
            Axes::LogLog
        } else {
            Axes::Linear
        }
    }
}

/// Left end of the log–log V axis as a fraction of V_max: two decades.
pub const LOG_V_MIN_FRACTION: f64 = 0.01;

/// The caption of the slope-2 reference line on log–log axes.
pub const QUADRATIC_CAPTION: &str = "θ ∝ V² at low voltage";

/// The log–log view of a curve: its axis ranges and the points that fall
/// on them (V ≥ V_lo and θ > 0; log axes cannot show θ = 0).
#[derive(Clone, Debug, PartialEq)]
pub struct LogView {
    /// V axis, kV: V_max/100 to V_max.
    pub v: (f64, f64),
    /// θ axis, degrees: a power of ten at or below the smallest angle
    /// shown, to the linear chart's top.
    pub theta: (f64, f64),
    /// The points drawn, (kV, deg).
    pub points: Vec<(f64, f64)>,
}

impl LogView {
    /// The log–log view of `curve`.
    pub fn of(curve: &ThetaVCurve) -> Self {
        let v_hi = curve.v_max_kv;
        let v_lo = v_hi * LOG_V_MIN_FRACTION;
        let points: Vec<(f64, f64)> = curve
            .points
            .iter()
            .copied()
            .filter(|&(v, t)| v >= v_lo && t > 0.0 && t.is_finite())
            .collect();
        let theta_hi = curve.theta_axis_max();
        let theta_lo = points.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
        let theta_lo = if theta_lo.is_finite() {
            10f64.powf(theta_lo.log10().floor()).min(theta_hi / 10.0)
        } else {
            theta_hi / 100.0
        };
        LogView {
            v: (v_lo, v_hi),
            theta: (theta_lo, theta_hi),
            points,
        }
    }

    /// The slope-2 reference line θ = θ₁ (V/V₁)² through the lowest-V point
    /// (V₁, θ₁), clipped to the axes: its two ends, if there is a point.
    pub fn quadratic_reference(&self) -> Option<[(f64, f64); 2]> {
        let &(v1, t1) = self.points.first()?;
        let v_at = |t: f64| v1 * (t / t1).sqrt();
        let v_start = self.v.0.max(v_at(self.theta.0));
        let v_end = self.v.1.min(v_at(self.theta.1));
        let t_at = |v: f64| t1 * (v / v1).powi(2);
        (v_end > v_start).then(|| [(v_start, t_at(v_start)), (v_end, t_at(v_end))])
    }
}

/// How far above the design's limit θ the automatic linear axis reaches
/// (before rounding up): the limit sits at 80 % of the height or lower.
pub const LIMIT_HEADROOM: f64 = 1.25;

/// Half a turn, deg: the tip points back along the clamp. A scene with no
/// limit (breakdown or pull-in) of its own gets this as the automatic θ
/// axis's working limit ([`Window::fit_limit`]: the top at 1.25 × 180° →
/// 250°). Table 2's branch runs on to 3100° at pull-in, and the state at
/// 5 kV (41°) sat on a 0–4000° axis; now it is at 17 % of the height.
/// The axis does not depend on V, so a V drag redraws no curve and the
/// state goes off the top (an arrow with its value) only past 250°.
pub const WORKING_THETA_DEG: f64 = 180.0;

/// What the window shows of the branch, in words: when part of it lies
/// above the top, what (the fold, or the largest angle drawn) and how to
/// see it, and `true`; else that the whole branch is in view, and
/// `false`. The page shows one or the other under the automatic view (a
/// design change that brings the whole branch into view swaps a
/// sentence, not the layout). None without points.
pub fn branch_note(curve: &ThetaVCurve, w: &Window) -> Option<(String, bool)> {
    let top = w.theta.1;
    let max = curve
        .points
        .iter()
        .map(|p| p.1)
        .fold(f64::NEG_INFINITY, f64::max);
    if !max.is_finite() {
        return None;
    }
    let end = curve.end.map(|(v, t)| {
        let (v, t) = (sig(v, 4), sig(t, 4));
        match curve.branch_end {
            BranchEnd::Fold { .. } => format!("the pull-in at {v} kV (θ = {t}°)"),
            BranchEnd::Locking { .. } => {
                format!("the branch's end at {v} kV (θ = {t}°), where the elastomer locks")
            }
            _ => format!("the branch's end at {v} kV (θ = {t}°), where λ1 reaches its limit"),
        }
    });
    if !(max > top) {
        return Some((
            match end {
                Some(e) => format!("The whole branch is in view, up to {e}."),
                None => format!(
                    "The whole branch is in view, to {} kV.",
                    sig(curve.v_max_kv, 4)
                ),
            },
            false,
        ));
    }
    let what = end.unwrap_or_else(|| {
        format!(
            "the branch rise to {}° at {} kV",
            sig(max, 4),
            sig(curve.v_max_kv, 4)
        )
    });
    Some((
        format!(
            "The θ axis ends at {}°: zoom out (− or “Show the whole branch”) to see {what}.",
            tick(top)
        ),
        true,
    ))
}

/// The part of the (V, θ) plane the chart shows: V in kV, θ in degrees.
/// On log–log axes both ranges are positive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Window {
    pub v: (f64, f64),
    pub theta: (f64, f64),
}

impl Window {
    /// The whole branch (and the ghost's, if any): linear from 0 to V_max
    /// and to a round θ above the largest angle; log–log as [`LogView`].
    /// `theta_max` (the θ-range control, degrees) replaces the top.
    pub fn auto(
        curve: &ThetaVCurve,
        ghost: Option<&ThetaVCurve>,
        axes: Axes,
        theta_max: Option<f64>,
    ) -> Self {
        let top = ghost.map_or(0.0, ThetaVCurve::theta_axis_max);
        let top = curve.theta_axis_max().max(top);
        let theta_max = theta_max.filter(|t| t.is_finite() && *t > 0.0);
        match axes {
            Axes::Linear => Window {
                v: (0.0, curve.v_max_kv),
                theta: (
                    curve
                        .theta_axis_min()
                        .min(ghost.map_or(0.0, ThetaVCurve::theta_axis_min)),
                    theta_max.unwrap_or(top),
                ),
            },
            Axes::LogLog => {
                let lv = LogView::of(curve);
                let lo = ghost.map_or(lv.theta.0, |g| lv.theta.0.min(LogView::of(g).theta.0));
                let hi = theta_max.unwrap_or(top);
                Window {
                    v: lv.v,
                    theta: (lo.min(hi / 10.0), hi),
                }
            }
        }
    }

    /// The automatic window fitted to the design's limit (breakdown or
    /// pull-in, whichever comes first) at `limit_theta_deg`: on linear
    /// axes θ runs to a round number above 1.25× the limit's θ, so the
    /// working range fills the chart instead of sitting on the axis. The
    /// top only ever comes down (a branch that stays below it keeps its
    /// own), and log–log axes, a missing or non-positive limit, or a top
    /// that would not clear the bottom leave the window as it is. A scene
    /// without a limit is fitted to [`WORKING_THETA_DEG`].
    pub fn fit_limit(self, axes: Axes, limit_theta_deg: Option<f64>) -> Self {
        let Some(t) = limit_theta_deg.filter(|t| t.is_finite() && *t > 0.0) else {
            return self;
        };
        if axes != Axes::Linear {
            return self;
        }
        let top = nice_ceil(t * LIMIT_HEADROOM);
        if top < self.theta.1 && top > self.theta.0 {
            Window {
                theta: (self.theta.0, top),
                ..self
            }
        } else {
            self
        }
    }

    /// A value on `axes` in the coordinate zoom and pan work in (log10 on
    /// log axes).
    fn fwd(axes: Axes, x: f64) -> f64 {
        match axes {
            Axes::Linear => x,
            Axes::LogLog => x.log10(),
        }
    }

    fn back(axes: Axes, u: f64) -> f64 {
        match axes {
            Axes::Linear => u,
            Axes::LogLog => 10f64.powf(u),
        }
    }

    /// Both ranges in the working coordinate.
    fn fwd_ranges(&self, axes: Axes) -> [(f64, f64); 2] {
        [self.v, self.theta].map(|(a, b)| (Self::fwd(axes, a), Self::fwd(axes, b)))
    }

    /// `theta_floor` (deg, ≤ 0): the lowest θ a linear window may show:
    /// 0, or the bottom of a window that already reaches below zero (a
    /// load bending the actuator backwards).
    fn from_ranges(axes: Axes, [v, t]: [(f64, f64); 2], theta_floor: f64) -> Self {
        let w = Window {
            v: (Self::back(axes, v.0), Self::back(axes, v.1)),
            theta: (Self::back(axes, t.0), Self::back(axes, t.1)),
        };
        match axes {
            // Nothing lies below V = 0 or the floor: slide the window up.
            Axes::Linear => {
                let lift =
                    |(a, b): (f64, f64), lo: f64| if a < lo { (lo, b - a + lo) } else { (a, b) };
                Window {
                    v: lift(w.v, 0.0),
                    theta: lift(w.theta, theta_floor.min(0.0)),
                }
            }
            Axes::LogLog => w,
        }
    }

    /// Zoomed by `factor` (< 1 zooms in) about `at`, a point given as
    /// fractions of the plotting area (x from the left, y from the
    /// bottom). A window narrower than 1e-6 of its value is not zoomed.
    pub fn zoomed(&self, axes: Axes, factor: f64, at: (f64, f64)) -> Self {
        let f = factor.clamp(0.05, 20.0);
        let [v, t] = self.fwd_ranges(axes);
        let z = |(a, b): (f64, f64), frac: f64| {
            let c = a + (b - a) * frac.clamp(0.0, 1.0);
            ((c - (c - a) * f), (c + (b - c) * f))
        };
        let next = Self::from_ranges(axes, [z(v, at.0), z(t, at.1)], self.theta.0);
        if next.is_usable() {
            next
        } else {
            *self
        }
    }

    /// Moved by `by`, fractions of the plotting area (x right, y up).
    pub fn panned(&self, axes: Axes, by: (f64, f64)) -> Self {
        let [v, t] = self.fwd_ranges(axes);
        let p = |(a, b): (f64, f64), d: f64| (a + (b - a) * d, b + (b - a) * d);
        let next = Self::from_ranges(axes, [p(v, by.0), p(t, by.1)], self.theta.0);
        if next.is_usable() {
            next
        } else {
            *self
        }
    }

    /// The window as the chart's axis window (V kV across, θ degrees up).
    pub fn axis_window(&self) -> super::record::AxisWindow {
        super::record::AxisWindow {
            x: self.v,
            y: self.theta,
        }
    }

    /// Finite, ordered, and wide enough to draw ticks on.
    pub fn is_usable(&self) -> bool {
        [self.v, self.theta].iter().all(|&(a, b)| {
            a.is_finite() && b.is_finite() && b > a && (b - a) > 1e-6 * a.abs().max(b.abs())
        })
    }

    /// The smallest window holding both.
    pub fn union(&self, o: &Window) -> Window {
        Window {
            v: (self.v.0.min(o.v.0), self.v.1.max(o.v.1)),
            theta: (self.theta.0.min(o.theta.0), self.theta.1.max(o.theta.1)),
        }
    }

    /// Kept within `bounds` (the data and V's range): each range no wider
    /// than the bounds' (in the working coordinate, log10 on log axes),
    /// then slid back inside them. Zooming out thus stops at the whole
    /// branch, and a pan or a zoom about an edge never leaves the data.
    pub fn kept_in(&self, axes: Axes, bounds: &Window) -> Window {
        if !bounds.is_usable()
            || (axes == Axes::LogLog && !(bounds.v.0 > 0.0 && bounds.theta.0 > 0.0))
        {
            return *self;
        }
        let [v, t] = self.fwd_ranges(axes);
        let [bv, bt] = bounds.fwd_ranges(axes);
        let keep = |(a, b): (f64, f64), (lo, hi): (f64, f64)| {
            if b - a >= hi - lo {
                (lo, hi)
            } else if a < lo {
                (lo, lo + (b - a))
            } else if b > hi {
                (hi - (b - a), hi)
            } else {
                (a, b)
            }
        };
        let [v, t] = [keep(v, bv), keep(t, bt)];
        let w = Window {
            v: (Self::back(axes, v.0), Self::back(axes, v.1)),
            theta: (Self::back(axes, t.0), Self::back(axes, t.1)),
        };
        if w.is_usable() {
            w
        } else {
            *self
        }
    }

    /// Where (V kV, θ deg) lies on the window, as fractions of the
    /// plotting area (x from the left, y from the bottom); None if it is
    /// off the window (or cannot be shown on log axes).
    pub fn fraction_of(&self, axes: Axes, (v, t): (f64, f64)) -> Option<(f64, f64)> {
        if !(self.has_v(v) && self.has_theta(t)) {
            return None;
        }
        if axes == Axes::LogLog && !(v > 0.0 && t > 0.0) {
            return None;
        }
        let [rv, rt] = self.fwd_ranges(axes);
        let f = |(a, b): (f64, f64), x: f64| (Self::fwd(axes, x) - a) / (b - a);
        let at = (f(rv, v), f(rt, t));
        (at.0.is_finite() && at.1.is_finite()).then_some(at)
    }

    /// Whether V (kV) is on the chart.
    pub fn has_v(&self, v: f64) -> bool {
        v >= self.v.0 && v <= self.v.1
    }

    /// Whether θ (degrees) is on the chart.
    pub fn has_theta(&self, t: f64) -> bool {
        t >= self.theta.0 && t <= self.theta.1
    }
}

/// A chart with linear (V kV, θ deg) axes.
type Frame<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;
/// A chart with logarithmic (V kV, θ deg) axes.
type LogFrame<'a, DB> = ChartContext<'a, DB, Cartesian2d<LogCoord<f64>, LogCoord<f64>>>;

/// Chart text size, px at scale 1.
const FONT_PX: f64 = 13.0;

/// Width of the y label area for `w` on `axes`, px at scale 1: the widest
/// tick label plus the axis title (so "θ (deg)" never overlaps 5-digit
/// ticks), and the label.
fn y_area(w: &Window, axes: Axes) -> (i32, String) {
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
fn tick_counts(w: &Window, plot: Rect, sc: Scale) -> (usize, usize) {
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
pub(crate) fn frame<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    w: &Window,
    sc: Scale,
) -> Result<Frame<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    let chart = builder(area, w, Axes::Linear, sc)
        .build_cartesian_2d(w.v.0..w.v.1, w.theta.0..w.theta.1)?;
    super::record::note_axes(&chart);
    Ok(chart)
}

/// The log–log chart's coordinate system on `area`.
pub(crate) fn log_frame<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    w: &Window,
    sc: Scale,
) -> Result<LogFrame<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    let chart = builder(area, w, Axes::LogLog, sc).build_cartesian_2d(
        (w.v.0..w.v.1).log_scale(),
        (w.theta.0..w.theta.1).log_scale(),
    )?;
    super::record::note_axes(&chart);
    Ok(chart)
}

/// What the chart shows besides the curve: a faded copy of another curve
/// (the design before an effect was switched off), and the curve of the
/// design pinned as A in an A/B comparison (dashed, labelled A).
#[derive(Clone, Copy, Debug, Default)]
pub struct Extras<'a> {
    pub ghost: Option<&'a ThetaVCurve>,
    pub pinned: Option<&'a ThetaVCurve>,
}

/// Draws the whole chart: [`draw_base`] then [`draw_marker`].
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    curve: &ThetaVCurve,
    axes: Axes,
    window: &Window,
    current_v_kv: f64,
    current_theta_deg: Option<f64>,
) -> DrawResult<DB> {
    draw_base(area, curve, axes, window, Extras::default(), Scale::ONE)?;
    draw_marker(
        area,
        curve,
        axes,
        window,
        Scale::ONE,
        current_v_kv,
        current_theta_deg,
    )
}

/// The layer that depends only on the curve and the window: axes, the
/// branch, the fold and the region without equilibrium; on log–log axes
/// also the slope-2 reference line and its caption. Returns where its
/// text went.
pub fn draw_base<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    curve: &ThetaVCurve,
    axes: Axes,
    window: &Window,
    extras: Extras<'_>,
    sc: Scale,
) -> Result<Layout, DrawingAreaErrorKind<DB::ErrorType>> {
    area.fill(&WHITE)?;
    let w = *window;
    let label_style = (FONT, sc.font(FONT_PX)).into_font().color(&INK);
    let desc_style = (FONT, sc.font(14.0)).into_font().color(&INK);
    let (y_w, widest) = y_area(&w, axes);
    let mut layout = Layout {
        y_area: sc.i(y_w.max(46)),
        y_tick_widest: widest,
        ..Layout::default()
    };
    match axes {
        Axes::Linear => {
            let mut chart = frame(area, &w, sc)?;
            let (nx, ny) = tick_counts(&w, plot_rect(&chart), sc);
            chart
                .configure_mesh()
                .light_line_style(TRANSPARENT)
                .bold_line_style(GRID)
                .x_label_formatter(&|v| tick(*v))
                .y_label_formatter(&|v| tick(*v))
                .axis_style(INK)
                .x_labels(nx)
                .y_labels(ny)
                .label_style(label_style)
                .axis_desc_style(desc_style)
                .x_desc("V (kV)")
                .y_desc("θ (deg)")
                .draw()?;
            let plot = plot_rect(&chart);
            layout.plot = Some(plot);
            draw_branch(
                area,
                &mut chart,
                curve,
                axes,
                &w,
                extras,
                plot,
                sc,
                &mut layout,
            )?;
        }
        Axes::LogLog => {
            let mut chart = log_frame(area, &w, sc)?;
            chart
                .configure_mesh()
                .light_line_style(TRANSPARENT)
                .bold_line_style(GRID)
                .x_label_formatter(&|v| tick(*v))
                .y_label_formatter(&|v| tick(*v))
                .axis_style(INK)
                .x_labels(7)
                .y_labels(8)
                .label_style(label_style)
                .axis_desc_style(desc_style)
                .x_desc("V (kV, log)")
                .y_desc("θ (deg, log)")
                .draw()?;
            let plot = plot_rect(&chart);
            layout.plot = Some(plot);
            let font_px = sc.font(FONT_PX);
            let font = (FONT, font_px).into_font().color(&INK);
            let caption_at = (plot.x0 + sc.i(8), plot.y0 + sc.i(6));
            let view = LogView::of(curve);
            match view.quadratic_reference() {
                Some(line) => {
                    let mapped: Vec<(f64, f64)> =
                        line.iter().map(|&(v, t)| (v.log10(), t.log10())).collect();
                    for piece in clip_polyline(&mapped, log_range(w.v), log_range(w.theta)) {
                        let piece: Vec<(f64, f64)> = piece
                            .into_iter()
                            .map(|(a, b)| (10f64.powf(a), 10f64.powf(b)))
                            .collect();
                        chart.draw_series(std::iter::once(DashedPathElement::new(
                            piece,
                            sc.u(6),
                            sc.u(4),
                            VERMILLION.stroke_width(sc.u(2)),
                        )))?;
                    }
                    let caption = Label {
                        text: QUADRATIC_CAPTION.to_string(),
                        x: caption_at.0,
                        y: caption_at.1,
                        font_px,
                    };
                    // "slope 2" just above the line's middle, clear of the caption.
                    let mid = (
                        (line[0].0 * line[1].0).sqrt(),
                        (line[0].1 * line[1].1).sqrt(),
                    );
                    if w.has_v(mid.0) && w.has_theta(mid.1) {
                        let (mx, my) = chart.backend_coord(&mid);
                        let size = (text_width("slope 2", font_px), text_height(font_px));
                        let at = place(
                            &[
                                (mx - size.0 - sc.i(8), my - size.1 - sc.i(4)),
                                (mx + sc.i(8), my + sc.i(4)),
                            ],
                            size,
                            inset(plot, sc.i(2)),
                            &[caption.rect()],
                        );
                        layout.labels.push(Label {
                            text: "slope 2".into(),
                            x: at.0,
                            y: at.1,
                            font_px,
                        });
                    }
                    layout.labels.push(caption);
                }
                None => layout.labels.push(Label {
                    text: match curve.end {
                        Some((v_end, _)) if v_end < w.v.0 => {
                            format!("the branch ends at {} kV, left of this axis", sig(v_end, 4))
                        }
                        _ => "θ = 0 at every V: nothing to show on log axes".into(),
                    },
                    x: caption_at.0,
                    y: caption_at.1,
                    font_px,
                }),
            }
            for l in &layout.labels {
                area.draw(&Text::new(l.text.clone(), (l.x, l.y), font.clone()))?;
            }
            draw_branch(
                area,
                &mut chart,
                curve,
                axes,
                &w,
                extras,
                plot,
                sc,
                &mut layout,
            )?;
        }
    }
    Ok(layout)
}

/// log10 of both ends.
fn log_range((a, b): (f64, f64)) -> (f64, f64) {
    (a.log10(), b.log10())
}

/// `r` shrunk by `d` px on every side.
fn inset(r: Rect, d: i32) -> Rect {
    Rect {
        x0: r.x0 + d,
        y0: r.y0 + d,
        x1: r.x1 - d,
        y1: r.y1 - d,
    }
}

/// The points of a curve that can be drawn on `axes` (θ > 0 and V > 0 on
/// log axes), cut to the window; in data units.
fn visible(points: &[(f64, f64)], axes: Axes, w: &Window) -> Vec<Vec<(f64, f64)>> {
    match axes {
        Axes::Linear => clip_polyline(points, w.v, w.theta),
        Axes::LogLog => {
            let mapped: Vec<(f64, f64)> = points
                .iter()
                .filter(|p| p.0 > 0.0 && p.1 > 0.0 && p.1.is_finite())
                .map(|&(v, t)| (v.log10(), t.log10()))
                .collect();
            clip_polyline(&mapped, log_range(w.v), log_range(w.theta))
                .into_iter()
                .map(|p| {
                    p.into_iter()
                        .map(|(a, b)| (10f64.powf(a), 10f64.powf(b)))
                        .collect()
                })
                .collect()
        }
    }
}

/// The pull-in (or runaway) label and "no equilibrium", placed clear of
/// the axes and of each other: at the top of the shaded band past the
/// end if it is wide enough, else left of the end point. `end_px` is the
/// end point's pixel (None if the end is off the chart) and `band_x0` the
/// band's left edge, px. Shared by the drawing and the marker overlay,
/// which starts its V line below them.
fn end_labels(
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
fn end_geometry<DB, X, Y>(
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

/// The branch on either axes: the ghost, the shaded region past its end
/// with the pull-in (or runaway) label, the curve, and the end point.
#[allow(clippy::too_many_arguments)]
fn draw_branch<DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    chart: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    curve: &ThetaVCurve,
    axes: Axes,
    w: &Window,
    extras: Extras<'_>,
    plot: Rect,
    sc: Scale,
    layout: &mut Layout,
) -> DrawResult<DB>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let font = (FONT, sc.font(FONT_PX)).into_font().color(&INK);
    if let Some(g) = extras.ghost {
        for piece in visible(&g.points, axes, w) {
            chart.draw_series(std::iter::once(PathElement::new(
                piece,
                GHOST.stroke_width(sc.u(3)),
            )))?;
        }
    }
    if let Some(p) = extras.pinned {
        draw_pinned(
            area,
            chart.plotting_area(),
            &visible(&p.points, axes, w),
            None,
            sc,
        )?;
    }
    if let Some((v_end, _)) = curve.end {
        if v_end < w.v.1 {
            // Past the end: no equilibrium. Shade it.
            chart.draw_series(std::iter::once(Rectangle::new(
                [(v_end.max(w.v.0), w.theta.0), (w.v.1, w.theta.1)],
                RGBColor(0xf3, 0xf0, 0xec).filled(),
            )))?;
        }
        let (end_px, band) = end_geometry(chart, curve, w);
        let avoid: Vec<Rect> = layout.labels.iter().map(Label::rect).collect();
        for l in end_labels(curve, plot, end_px, band, &avoid, sc) {
            area.draw(&Text::new(l.text.clone(), (l.x, l.y), font.clone()))?;
            layout.labels.push(l);
        }
    }
    for piece in visible(&curve.points, axes, w) {
        chart.draw_series(std::iter::once(PathElement::new(
            piece,
            BLUE.stroke_width(sc.u(2)),
        )))?;
    }
    if let Some((v, t)) = curve.end {
        if w.has_v(v) && w.has_theta(t) {
            chart.draw_series(std::iter::once(Circle::new(
                (v, t),
                sc.u(5),
                VERMILLION.filled(),
            )))?;
        }
    }
    Ok(())
}

/// Colour of the ghost curve (the design before an effect was switched
/// off): light grey, under everything else.
pub const GHOST: RGBColor = RGBColor(0xb4, 0xb8, 0xc0);

/// Colour of the pinned design's (A's) curves on every chart: dark grey,
/// dashed, apart from the live design's colours and the ghost's.
pub const PINNED: RGBColor = RGBColor(0x4a, 0x4a, 0x55);

/// Whether an SVG shows the pinned design: A's dashed colour (many dash
/// segments) and the label A.
#[cfg(test)]
pub(crate) fn shows_pinned(svg: &str) -> bool {
    let hex = crate::plot::css_hex(PINNED).to_uppercase();
    svg.matches(&format!("stroke=\"{hex}\"")).count() > 5 && svg.contains(">\nA\n</text>")
}

/// Draws A's curve (`pieces`, in the chart's coordinates) dashed, with
/// the label "A" at `label_at` or else its last visible point. Shared by
/// every chart that shows the pinned design. (`plot` is the chart's
/// plotting area, primary or secondary.)
pub fn draw_pinned<DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    plot: &DrawingArea<DB, Cartesian2d<X, Y>>,
    pieces: &[Vec<(f64, f64)>],
    label_at: Option<(f64, f64)>,
    sc: Scale,
) -> DrawResult<DB>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for piece in pieces.iter().filter(|p| p.len() >= 2) {
        plot.draw(&DashedPathElement::new(
            piece.clone(),
            sc.u(7),
            sc.u(4),
            PINNED.stroke_width(sc.u(2)),
        ))?;
    }
    if let Some(end) = label_at.or_else(|| pieces.iter().rev().find_map(|p| p.last().copied())) {
        let (x, y) = plot.map_coordinate(&end);
        let font = (FONT, sc.font(FONT_PX)).into_font().color(&PINNED);
        area.draw(&Text::new(
            "A".to_string(),
            (x + sc.i(5), y - sc.i(18)),
            font,
        ))?;
    }
    Ok(())
}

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
    let area = super::record::frame_area(size);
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

/// The band labels [`draw_base`] places (the log caption included), for
/// the marker to keep clear of.
fn base_labels<DB, X, Y>(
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::curves::theta_v_curve;
    use crate::model::{Params, Scene};
    use crate::numerics::solver::Options;
    use crate::plot::test_util::svg;

    fn curve(v_max: f64) -> ThetaVCurve {
        let m = Params::default().model(Scene::default()).unwrap();
        theta_v_curve(&m, v_max, 241, &Options::default())
    }

    fn auto(c: &ThetaVCurve, axes: Axes) -> Window {
        Window::auto(c, None, axes, None)
    }

    fn layout(c: &ThetaVCurve, axes: Axes, w: &Window, size: (u32, u32)) -> Layout {
        let mut out = None;
        svg(size.0, size.1, |a| {
            out = Some(draw_base(a, c, axes, w, Extras::default(), Scale::ONE).unwrap())
        });
        out.unwrap()
    }

    #[test]
    fn ends_at_the_fold() {
        let c = curve(25.0);
        let (v_end, theta_end) = c.end.expect("fold at 20.05 kV is inside 0..25");
        assert!((v_end - 20.05).abs() < 0.01, "{v_end}");
        assert!(theta_end > 3000.0 && theta_end < 3200.0, "{theta_end}");
        assert_eq!(*c.points.last().unwrap(), (v_end, theta_end));
        assert!(c.points.len() >= 200, "{}", c.points.len());
        for w in c.points.windows(2) {
            assert!(w[1].0 > w[0].0 && w[1].1 >= w[0].1, "{w:?}");
        }
        let p = c.points.iter().find(|p| (p.0 - 5.0).abs() < 1e-9).unwrap();
        assert!((p.1 - 41.333).abs() < 0.01);
        let before = c.points[c.points.len() - 2];
        assert!(before.1 > 0.9 * theta_end, "{before:?}");
    }

    #[test]
    fn below_the_fold_no_end_is_drawn() {
        let c = curve(10.0);
        assert!(c.end.is_none());
        assert_eq!(c.points.len(), 241);
        assert_eq!(c.theta_axis_max(), 200.0);
    }

    #[test]
    fn no_electric_term_gives_a_flat_line() {
        let m = Params::default()
            .model(Scene::of(&[
                crate::model::Effect::Strain,
                crate::model::Effect::Bending,
            ]))
            .unwrap();
        let c = theta_v_curve(&m, 25.0, 200, &Options::default());
        assert!(c.end.is_none());
        assert!(c.points.iter().all(|p| p.1 == 0.0));
    }

    #[test]
    fn marker_on_the_chart_is_a_ring_on_the_state() {
        let c = curve(25.0);
        let w = auto(&c, Axes::Linear);
        let m = marker_px(&c, Axes::Linear, &w, (640, 360), Scale::ONE, 0.0, Some(0.0)).unwrap();
        let plot = layout(&c, Axes::Linear, &w, (640, 360)).plot.unwrap();
        // V = 0 is the left edge of the plotting area, θ = 0 its bottom.
        // (The pixel range's end is exclusive: the last row is y1 − 1.)
        let (rx, ry) = m.ring.unwrap();
        assert!(rx == plot.x0 && (plot.y1 - ry).abs() <= 1, "{m:?} {plot:?}");
        assert!(m.off.is_none());
        let m5 = marker_px(
            &c,
            Axes::Linear,
            &w,
            (640, 360),
            Scale::ONE,
            5.0,
            Some(41.3),
        )
        .unwrap();
        let (x, y) = m5.ring.unwrap();
        assert!(x > plot.x0 && y < plot.y1 && y > plot.y0);
        // The dashed line runs from the axis up to the ring, not above it.
        let (lx, top, bottom) = m5.line.unwrap();
        assert!(lx == x && (plot.y1 - bottom).abs() <= 1);
        assert!(top > y);
    }

    #[test]
    fn off_the_chart_the_marker_is_an_arrow_with_the_value() {
        // ?vmax=1: V = 5 kV is right of the chart.
        let c = curve(1.0);
        let w = auto(&c, Axes::Linear);
        let m = marker_px(
            &c,
            Axes::Linear,
            &w,
            (640, 360),
            Scale::ONE,
            5.0,
            Some(41.33),
        )
        .unwrap();
        assert!(m.ring.is_none() && m.line.is_none(), "{m:?}");
        let off = m.off.unwrap();
        assert_eq!(off.edge, Edge::Right);
        assert_eq!(off.label.text, "V = 5.000 kV, θ = 41.33° →");
        // ?loglog=1&V=0.1 and V=0: left of the log axis (which starts at 0.25 kV).
        let c = curve(25.0);
        let w = auto(&c, Axes::LogLog);
        for v in [0.1, 0.0] {
            let t = if v == 0.0 { 0.0 } else { 0.0165 };
            let m = marker_px(&c, Axes::LogLog, &w, (640, 360), Scale::ONE, v, Some(t)).unwrap();
            assert!(m.ring.is_none(), "{v}: {m:?}");
            let off = m.off.unwrap();
            assert_eq!(off.edge, Edge::Left);
            assert!(
                off.label
                    .text
                    .starts_with(&format!("← V = {} kV", sig(v, 4))),
                "{}",
                off.label.text
            );
        }
        // θ above a θ range cut by hand: an arrow at the top, the line stays.
        let w = Window::auto(&c, None, Axes::Linear, Some(20.0));
        let m = marker_px(
            &c,
            Axes::Linear,
            &w,
            (640, 360),
            Scale::ONE,
            5.0,
            Some(41.33),
        )
        .unwrap();
        assert_eq!(m.off.as_ref().unwrap().edge, Edge::Top);
        assert!(m.line.is_some() && m.ring.is_none());
        // The drawn marker (exports): the arrow and text are in the SVG.
        let s = svg(640, 360, |a| {
            draw(a, &c, Axes::Linear, &w, 5.0, Some(41.33)).unwrap()
        });
        assert!(s.contains("θ = 41.33° ↑"), "{s}");
    }

    #[test]
    fn labels_avoid_the_axes_each_other_and_the_edges() {
        // The links: a fold at low V (label would cross the y
        // ticks), at h_a0 = 0.25, and 5-digit θ ticks.
        let cases: Vec<Params> = vec![
            Params {
                c3: -100.0,
                ..Params::default()
            },
            Params {
                c2: -100.0,
                ..Params::default()
            },
            Params {
                h_a0: 0.001,
                ..Params::default()
            },
            Params {
                h_a0: 0.25,
                ..Params::default()
            },
            Params {
                bend_len: crate::model::params::BendLength::Opp,
                ..Params::default()
            },
        ];
        for p in cases {
            let m = p.model(Scene::default()).unwrap();
            let c = theta_v_curve(&m, 100.0, 301, &Options::default());
            for axes in [Axes::Linear, Axes::LogLog] {
                let w = auto(&c, axes);
                let l = layout(&c, axes, &w, (640, 400));
                let plot = l.plot.unwrap();
                assert!(!l.any_overlap(), "{p:?} {axes:?} {l:?}");
                for lab in &l.labels {
                    assert!(
                        plot.contains(&lab.rect()),
                        "{p:?} {axes:?} {lab:?} outside {plot:?}"
                    );
                }
                // The y label area holds the widest tick and the title.
                let need = text_width(&l.y_tick_widest, 13.0) + text_height(13.0);
                assert!(l.y_area >= need, "{l:?}");
                // Past the fold, the V line starts below the band labels.
                if let Some((v_end, _)) = c.end {
                    let v = (v_end + 100.0) / 2.0;
                    let mk = marker_px(&c, axes, &w, (640, 400), Scale::ONE, v, None).unwrap();
                    if let Some((x, top, _)) = mk.line {
                        for lab in &l.labels {
                            let r = lab.rect();
                            assert!(
                                !(x >= r.x0 && x <= r.x1 && top < r.y1),
                                "{p:?} {axes:?} line through {lab:?}"
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn zoom_and_pan_keep_the_window_sane() {
        let c = curve(25.0);
        let w = auto(&c, Axes::Linear);
        let z = w.zoomed(Axes::Linear, 0.5, (0.2, 0.0));
        assert!((z.v.1 - z.v.0 - 12.5).abs() < 1e-9);
        assert!(
            (z.v.0 - 2.5).abs() < 1e-9,
            "zoom about 20 % of the width: {z:?}"
        );
        assert_eq!(z.theta.0, 0.0);
        // Panning below zero slides the window back to zero.
        let p = z.panned(Axes::Linear, (-1.0, -1.0));
        assert_eq!(p.v.0, 0.0);
        assert_eq!(p.theta.0, 0.0);
        assert!((p.v.1 - 12.5).abs() < 1e-9);
        // A window reaching below zero (θ < 0 under a tip load) keeps its
        // floor: panning down stops there, not at 0.
        let neg = Window {
            v: (0.0, 10.0),
            theta: (-50.0, 50.0),
        };
        let pn = neg.panned(Axes::Linear, (0.0, -1.0));
        assert_eq!(pn.theta, (-50.0, 50.0));
        let zn = neg.zoomed(Axes::Linear, 0.5, (0.5, 0.25));
        assert!(
            zn.theta.0 < 0.0,
            "zooming about a negative θ keeps it: {zn:?}"
        );
        // Log axes zoom in decades.
        let lw = auto(&c, Axes::LogLog);
        let lz = lw.zoomed(Axes::LogLog, 0.5, (0.5, 0.5));
        let decades = |(a, b): (f64, f64)| (b / a).log10();
        assert!((decades(lz.v) - decades(lw.v) / 2.0).abs() < 1e-9);
        // Degenerate zooms are refused.
        let mut tiny = w;
        for _ in 0..200 {
            tiny = tiny.zoomed(Axes::Linear, 0.05, (0.5, 0.5));
        }
        assert!(tiny.is_usable());
        // A zoomed chart does not draw the curve over its axes.
        let s = svg(640, 360, |a| {
            draw_base(a, &c, Axes::Linear, &z, Extras::default(), Scale::ONE).unwrap();
        });
        assert!(!s.contains("NaN"));
    }

    /// Issue 20 #7: "−" ×30 then "+" ×60 ended at 409 600 kV. Kept within
    /// the data, zooming out stops at the bounds and zooming back in
    /// about the state keeps the state in view.
    #[test]
    fn zoom_is_kept_within_the_data() {
        let c = curve(25.0);
        let b = auto(&c, Axes::Linear);
        let state = (5.0, 41.0);
        let mut w = b.fit_limit(Axes::Linear, Some(WORKING_THETA_DEG));
        for _ in 0..30 {
            let at = w.fraction_of(Axes::Linear, state).unwrap_or((0.5, 0.5));
            w = w.zoomed(Axes::Linear, 2.0, at).kept_in(Axes::Linear, &b);
            assert!(
                w.v.0 >= 0.0 && w.v.1 <= 25.0,
                "V stays in [0, V_max]: {w:?}"
            );
            assert!(w.theta.1 <= b.theta.1, "θ stays on the data: {w:?}");
        }
        assert_eq!(w, b, "zooming out stops at the whole branch");
        for i in 0..60 {
            let at = w.fraction_of(Axes::Linear, state);
            assert!(
                at.is_some(),
                "zoom {i} about the state keeps it in view: {w:?}"
            );
            let next = w
                .zoomed(Axes::Linear, 0.5, at.unwrap())
                .kept_in(Axes::Linear, &b);
            assert!(next.is_usable());
            w = next;
        }
        // Panning past the data slides back onto it.
        let p = w.panned(Axes::Linear, (1e6, 1e6)).kept_in(Axes::Linear, &b);
        assert!(p.v.1 <= 25.0 && p.theta.1 <= b.theta.1, "{p:?}");
        // Log axes, in decades.
        let lb = auto(&c, Axes::LogLog);
        let big = lb
            .zoomed(Axes::LogLog, 20.0, (0.5, 0.5))
            .kept_in(Axes::LogLog, &lb);
        assert!(
            (big.v.0 / lb.v.0 - 1.0).abs() < 1e-9 && (big.v.1 / lb.v.1 - 1.0).abs() < 1e-9,
            "{big:?}"
        );
        assert_eq!(
            b.fraction_of(Axes::Linear, (30.0, 10.0)),
            None,
            "off the window"
        );
    }

    #[test]
    fn draws_svg() {
        let c = curve(25.0);
        let w = auto(&c, Axes::Linear);
        let s = svg(640, 360, |a| {
            draw(a, &c, Axes::Linear, &w, 5.0, Some(41.3)).unwrap()
        });
        assert!(s.contains("pull-in 20.05 kV"), "{s}");
        assert!(s.contains("θ (deg)"));
        assert!(s.contains("<polyline"));
        assert!(!s.contains("NaN"));
        let s = svg(640, 360, |a| {
            draw(a, &c, Axes::Linear, &w, 22.0, None).unwrap()
        });
        assert!(s.contains("no equilibrium"));
        assert!(!s.contains(QUADRATIC_CAPTION));
    }

    #[test]
    fn the_pinned_design_is_drawn_dashed_and_labelled_a() {
        let c = curve(25.0);
        let stiffer = Params {
            y: 0.5,
            ..Params::default()
        };
        let m = stiffer.model(Scene::default()).unwrap();
        let a = theta_v_curve(&m, 25.0, 241, &Options::default());
        let w = Window::auto(&c, Some(&a), Axes::Linear, None);
        let hex = crate::plot::css_hex(PINNED).to_uppercase();
        for axes in [Axes::Linear, Axes::LogLog] {
            let w = if axes == Axes::Linear {
                w
            } else {
                Window::auto(&c, Some(&a), axes, None)
            };
            let with = svg(640, 360, |ar| {
                let ex = Extras {
                    pinned: Some(&a),
                    ..Extras::default()
                };
                draw_base(ar, &c, axes, &w, ex, Scale::ONE).unwrap();
            });
            let without = svg(640, 360, |ar| {
                draw_base(ar, &c, axes, &w, Extras::default(), Scale::ONE).unwrap();
            });
            // Dashed: many short segments in A's colour; and the label.
            let dashes = with.matches(&format!("stroke=\"{hex}\"")).count();
            assert!(dashes > 10, "{axes:?}: {dashes} dashes");
            assert!(with.contains(">\nA\n</text>"), "{axes:?}: label A");
            assert!(!without.contains(&hex) && !without.contains(">\nA\n</text>"));
        }
    }

    #[test]
    fn ghost_is_drawn_under_the_curve() {
        let c = curve(25.0);
        let m = Params::default()
            .model(Scene::of(&[
                crate::model::Effect::Strain,
                crate::model::Effect::Electric,
            ]))
            .unwrap();
        let without_bending = theta_v_curve(&m, 25.0, 241, &Options::default());
        let w = Window::auto(&without_bending, Some(&c), Axes::Linear, None);
        let s = svg(640, 360, |a| {
            draw_base(
                a,
                &without_bending,
                Axes::Linear,
                &w,
                Extras {
                    ghost: Some(&c),
                    ..Extras::default()
                },
                Scale::ONE,
            )
            .unwrap();
        });
        assert!(s.contains("#B4B8C0"), "ghost colour");
        let plain = svg(640, 360, |a| {
            draw_base(
                a,
                &without_bending,
                Axes::Linear,
                &w,
                Extras::default(),
                Scale::ONE,
            )
            .unwrap();
        });
        assert!(!plain.contains("#B4B8C0"));
    }

    #[test]
    fn without_a_limit_the_automatic_view_works_to_half_a_turn() {
        // Table 2 at 25 kV: the whole branch to 4000° (fold at 3100°).
        let c = curve(25.0);
        let w = auto(&c, Axes::Linear);
        assert_eq!(w.theta, (0.0, 4000.0));
        // 1.25 × 180° = 225° → 250°: the state at 5 kV (41.3°) at 17 %.
        let f = w.fit_limit(Axes::Linear, Some(WORKING_THETA_DEG));
        assert_eq!((f.v, f.theta), (w.v, (0.0, 250.0)));
        assert!(41.33 / f.theta.1 > 0.1);
        // The words: what lies above the top and how to see it.
        let (text, beyond) = branch_note(&c, &f).unwrap();
        assert!(beyond);
        assert_eq!(
            text,
            "The θ axis ends at 250°: zoom out (− or “Show the whole branch”) to see the pull-in at 20.05 kV (θ = 3100°)."
        );
        let (text, beyond) = branch_note(&c, &w).unwrap();
        assert!(
            !beyond && text.contains("whole branch is in view"),
            "{text}"
        );
    }

    #[test]
    fn limit_sets_the_automatic_theta_top() {
        let w = Window {
            v: (0.0, 25.0),
            theta: (0.0, 4000.0),
        };
        // 177° × 1.25 = 221° → 250°; V untouched.
        let f = w.fit_limit(Axes::Linear, Some(177.0));
        assert_eq!(
            f,
            Window {
                v: (0.0, 25.0),
                theta: (0.0, 250.0)
            }
        );
        // No limit, a bad one, log axes, or a branch below the top: unchanged.
        assert_eq!(w.fit_limit(Axes::Linear, None), w);
        assert_eq!(w.fit_limit(Axes::Linear, Some(f64::NAN)), w);
        assert_eq!(w.fit_limit(Axes::Linear, Some(-3.0)), w);
        assert_eq!(w.fit_limit(Axes::LogLog, Some(177.0)), w);
        let low = Window {
            v: (0.0, 25.0),
            theta: (0.0, 200.0),
        };
        assert_eq!(low.fit_limit(Axes::Linear, Some(177.0)), low);
        // A window reaching below zero keeps its bottom.
        let neg = Window {
            v: (0.0, 25.0),
            theta: (-50.0, 4000.0),
        };
        assert_eq!(neg.fit_limit(Axes::Linear, Some(40.0)).theta, (-50.0, 50.0));
    }

    #[test]
    fn log_view_is_quadratic_at_low_voltage() {
        let c = curve(25.0);
        let v = LogView::of(&c);
        assert_eq!(v.v, (0.25, 25.0));
        let (v1, t1) = v.points[0];
        assert_eq!(v1, 0.3125);
        assert!((t1 - 0.1557).abs() < 1e-4, "{t1}");
        assert_eq!(v.theta, (0.1, 4000.0));
        let slope = |a: (f64, f64), b: (f64, f64)| (b.1 / a.1).ln() / (b.0 / a.0).ln();
        assert!((slope(v.points[0], v.points[1]) - 2.0).abs() < 0.01);
        let i5 = v.points.iter().position(|p| p.0 >= 15.0).unwrap();
        assert!(slope(v.points[i5], v.points[i5 + 1]) > 2.5);
        let [a, b] = v.quadratic_reference().unwrap();
        assert!((slope(a, (v1, t1)) - 2.0).abs() < 1e-9);
        assert!((slope(a, b) - 2.0).abs() < 1e-9);
        assert!(
            a.0 >= 0.25 && a.0 < v1 && (a.1 - 0.1).abs() < 1e-12,
            "{a:?}"
        );
        assert!(b.0 <= 25.0 && b.1 <= 4000.0 * (1.0 + 1e-12));
    }

    #[test]
    fn draws_svg_on_log_axes() {
        let c = curve(25.0);
        let lw = auto(&c, Axes::LogLog);
        let s = svg(640, 360, |a| {
            draw(a, &c, Axes::LogLog, &lw, 5.0, Some(41.3)).unwrap()
        });
        assert!(s.contains(QUADRATIC_CAPTION), "{s}");
        assert!(s.contains("slope 2"));
        assert!(s.contains("θ (deg, log)"));
        assert!(s.contains("V (kV, log)"));
        assert!(s.contains("pull-in 20.05 kV"));
        assert!(!s.contains("NaN") && !s.contains("inf"));
        for t in ["\n1\n<", "\n10\n<", "\n100\n<", "\n1000\n<"] {
            assert!(s.contains(t), "tick {t}");
        }
        let m5 = marker_px(
            &c,
            Axes::LogLog,
            &lw,
            (640, 360),
            Scale::ONE,
            5.0,
            Some(41.3),
        )
        .unwrap();
        assert!(m5.ring.is_some() && m5.off.is_none());
        let m0 = Params::default()
            .model(Scene::of(&[
                crate::model::Effect::Strain,
                crate::model::Effect::Bending,
            ]))
            .unwrap();
        let flat = theta_v_curve(&m0, 25.0, 50, &Options::default());
        let fw = auto(&flat, Axes::LogLog);
        let s = svg(640, 360, |a| {
            draw(a, &flat, Axes::LogLog, &fw, 5.0, Some(0.0)).unwrap()
        });
        assert!(s.contains("nothing to show on log axes"));
        assert!(!s.contains("NaN"));
    }

    #[test]
    fn scale_two_draws_the_same_chart_at_twice_the_pixels() {
        let c = curve(25.0);
        let two = Scale(2.0);
        for axes in [Axes::Linear, Axes::LogLog] {
            let w = auto(&c, axes);
            let s = svg(1280, 720, |a| {
                draw_base(a, &c, axes, &w, Extras::default(), two).unwrap();
            });
            assert!(s.contains("font-size=\"20.9677"), "{axes:?}");
            for (v, t) in [(1.0, Some(0.5)), (5.0, Some(41.3)), (22.0, None)] {
                let m1 = marker_px(&c, axes, &w, (640, 360), Scale::ONE, v, t).unwrap();
                let m2 = marker_px(&c, axes, &w, (1280, 720), two, v, t).unwrap();
                let near = |a: i32, b: i32| (2 * a - b).abs() <= 2;
                match (m1.ring, m2.ring) {
                    (Some(a), Some(b)) => assert!(near(a.0, b.0) && near(a.1, b.1), "{a:?} {b:?}"),
                    (None, None) => {}
                    other => panic!("{other:?}"),
                }
                if let (Some(a), Some(b)) = (m1.line, m2.line) {
                    assert!(near(a.0, b.0) && near(a.2, b.2), "{a:?} {b:?}");
                }
            }
        }
    }
}
