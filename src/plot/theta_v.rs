//! Bending angle θ against voltage V along the stable branch from V = 0.
//!
//! The curve comes from one continuation sweep ([`Model::sweep`]) and ends
//! where the branch ends: at a fold (pull-in) the last points approach it
//! geometrically in V, so the steep final rise θ ∝ θ_f − c√(V_f − V) is
//! drawn, not cut off at the last grid voltage.

use plotters::coord::ranged1d::Ranged;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::palette::{BLUE, VERMILLION};
use super::{nice_ceil, tick, DrawResult, Scale, FONT, GRID, INK};
use crate::model::{BranchEnd, Model};
use crate::solver::Options;

/// Points of the θ–V curve, in the units shown (kV, degrees).
#[derive(Clone, Debug, PartialEq)]
pub struct ThetaCurve {
    /// Right end of the V axis, kV.
    pub v_max_kv: f64,
    /// (V, θ) along the stable branch, in increasing V, kV and degrees.
    pub points: Vec<(f64, f64)>,
    /// Where the branch ends, if that is inside 0..=v_max: (V kV, θ deg).
    pub end: Option<(f64, f64)>,
    /// How the branch ends (whether inside the range or not).
    pub branch_end: BranchEnd,
    /// Solver cost of the whole curve.
    pub iterations: u32,
    pub evaluations: u32,
}

impl ThetaCurve {
    /// Sweeps `steps` voltages over 0..=v_max_kv (≥ 2) and, if the branch
    /// ends inside, adds 24 points closing in on the end.
    pub fn compute(model: &Model, v_max_kv: f64, steps: usize, opts: &Options) -> Self {
        let v_max_kv = if v_max_kv.is_finite() && v_max_kv > 0.0 {
            v_max_kv
        } else {
            1.0
        };
        let sweep = model.sweep(0.0, v_max_kv, steps.max(2), opts);
        let mut iterations = sweep.iterations;
        let mut evaluations = sweep.evaluations;
        let mut points: Vec<(f64, f64)> = sweep
            .points
            .iter()
            .map_while(|(v, st)| st.as_ref().map(|s| (*v, s.theta_deg)))
            .collect();
        let v_end = sweep.end.v_kv();
        let end_in_range = match sweep.end {
            BranchEnd::Fold { .. } | BranchEnd::StretchLimit { .. } => v_end <= v_max_kv,
            _ => false,
        };
        let end = if end_in_range {
            let theta_end = sweep.end.theta_rad().to_degrees();
            if let Some(&(v_last, _)) = points.last() {
                // Close in on the end: V_k = V_end − (V_end − V_last)·2^−k.
                let gap = v_end - v_last;
                let mut m = *model;
                for k in 1..=24 {
                    let v = v_end - gap * 0.5f64.powi(k);
                    if v <= v_last {
                        continue;
                    }
                    m.design.voltage = v * 1e3;
                    let sol = m.solve(opts);
                    match sol.state() {
                        Some(st) if st.theta_deg <= theta_end => {
                            iterations += st.iterations;
                            evaluations += st.evaluations;
                            points.push((v, st.theta_deg));
                        }
                        _ => break,
                    }
                }
            }
            points.push((v_end, theta_end));
            Some((v_end, theta_end))
        } else {
            None
        };
        ThetaCurve {
            v_max_kv,
            points,
            end,
            branch_end: sweep.end,
            iterations,
            evaluations,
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
    pub fn of(curve: &ThetaCurve) -> Self {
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

/// A chart with linear (V kV, θ deg) axes.
type Frame<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;
/// A chart with logarithmic (V kV, θ deg) axes.
type LogFrame<'a, DB> = ChartContext<'a, DB, Cartesian2d<LogCoord<f64>, LogCoord<f64>>>;

/// The chart's builder with its margins: the same for both axes, so the
/// plotting area does not jump when the axes are switched.
fn builder<'a, 'b, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    sc: Scale,
) -> ChartBuilder<'a, 'b, DB> {
    let mut b = ChartBuilder::on(area);
    b.margin_top(sc.u(14))
        .margin_right(sc.u(18))
        .x_label_area_size(sc.u(40))
        .y_label_area_size(sc.u(58));
    b
}

/// The linear chart's coordinate system on `area`: shared by the base
/// layer and the marker overlay, so both map (V, θ) to the same pixels.
fn frame<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    curve: &ThetaCurve,
    sc: Scale,
) -> Result<Frame<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    builder(area, sc).build_cartesian_2d(0.0..curve.v_max_kv, 0.0..curve.theta_axis_max())
}

/// The log–log chart's coordinate system on `area`.
fn log_frame<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    view: &LogView,
    sc: Scale,
) -> Result<LogFrame<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    builder(area, sc).build_cartesian_2d(
        (view.v.0..view.v.1).log_scale(),
        (view.theta.0..view.theta.1).log_scale(),
    )
}

/// Draws the whole chart: [`draw_base`] then [`draw_marker`].
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    curve: &ThetaCurve,
    axes: Axes,
    current_v_kv: f64,
    current_theta_deg: Option<f64>,
) -> DrawResult<DB> {
    draw_base(area, curve, axes, Scale::ONE)?;
    draw_marker(
        area,
        curve,
        axes,
        Scale::ONE,
        current_v_kv,
        current_theta_deg,
    )
}

/// The layer that depends only on the curve: axes, the branch, the fold
/// and the region without equilibrium; on log–log axes also the slope-2
/// reference line and its caption.
pub fn draw_base<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    curve: &ThetaCurve,
    axes: Axes,
    sc: Scale,
) -> DrawResult<DB> {
    area.fill(&WHITE)?;
    let label_style = (FONT, sc.font(13.0)).into_font().color(&INK);
    let desc_style = (FONT, sc.font(14.0)).into_font().color(&INK);
    match axes {
        Axes::Linear => {
            let mut chart = frame(area, curve, sc)?;
            chart
                .configure_mesh()
                .light_line_style(TRANSPARENT)
                .bold_line_style(GRID)
                .x_label_formatter(&|v| tick(*v))
                .y_label_formatter(&|v| tick(*v))
                .axis_style(INK)
                .x_labels(7)
                .y_labels(6)
                .label_style(label_style)
                .axis_desc_style(desc_style)
                .x_desc("V (kV)")
                .y_desc("θ (deg)")
                .draw()?;
            let y = (0.0, curve.theta_axis_max());
            draw_branch(area, &mut chart, curve, curve.points.iter().copied(), y, sc)
        }
        Axes::LogLog => {
            let view = LogView::of(curve);
            let mut chart = log_frame(area, &view, sc)?;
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
            let font = (FONT, sc.font(13.0)).into_font().color(&INK);
            let (left, top) = chart.backend_coord(&(view.v.0, view.theta.1));
            let (left, top) = (left + sc.i(8), top + sc.i(6));
            match view.quadratic_reference() {
                Some(line) => {
                    chart.draw_series(std::iter::once(DashedPathElement::new(
                        line.to_vec(),
                        sc.u(6),
                        sc.u(4),
                        VERMILLION.stroke_width(sc.u(2)),
                    )))?;
                    // "slope 2" just above the line's middle.
                    let mid = (
                        (line[0].0 * line[1].0).sqrt(),
                        (line[0].1 * line[1].1).sqrt(),
                    );
                    let (mx, my) = chart.backend_coord(&mid);
                    area.draw(&Text::new(
                        "slope 2",
                        (mx - sc.i(62), my - sc.i(16)),
                        font.clone(),
                    ))?;
                    area.draw(&Text::new(QUADRATIC_CAPTION, (left, top), font))?;
                }
                None => {
                    area.draw(&Text::new(
                        "θ = 0 at every V: nothing to show on log axes",
                        (left, top),
                        font,
                    ))?;
                }
            }
            let y = view.theta;
            draw_branch(area, &mut chart, curve, view.points.into_iter(), y, sc)
        }
    }
}

/// The branch on either axes: the shaded region past its end with the
/// pull-in (or runaway) label, the curve, and the end point. `y` is the θ
/// axis range, degrees.
fn draw_branch<DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    chart: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    curve: &ThetaCurve,
    points: impl Iterator<Item = (f64, f64)>,
    (y_lo, y_hi): (f64, f64),
    sc: Scale,
) -> DrawResult<DB>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let font = (FONT, sc.font(13.0)).into_font().color(&INK);
    if let Some((v_end, theta_end)) = curve.end {
        // Past the end: no equilibrium. Shade it.
        chart.draw_series(std::iter::once(Rectangle::new(
            [(v_end, y_lo), (curve.v_max_kv, y_hi)],
            RGBColor(0xf3, 0xf0, 0xec).filled(),
        )))?;
        let label = match curve.branch_end {
            BranchEnd::Fold { .. } => format!("pull-in {v_end:.2} kV"),
            _ => format!("runaway {v_end:.2} kV"),
        };
        let (px, py) = chart.backend_coord(&(v_end, theta_end.clamp(y_lo, y_hi)));
        let label_y = py.max(sc.i(4)) + sc.i(4);
        area.draw(&Text::new(label, (px - sc.i(120), label_y), font.clone()))?;
        let (px, _) = chart.backend_coord(&(v_end, y_lo));
        let (pright, ptop) = chart.backend_coord(&(curve.v_max_kv, y_hi));
        // "no equilibrium" in the shaded band if it fits, else left of it
        // and below the pull-in label (the band is narrow on log axes).
        let text = "no equilibrium";
        let text_w = sc.i(7 * text.chars().count() as i32);
        let (x, y) = if pright - px >= text_w + sc.i(10) {
            (px + sc.i(6), ptop + sc.i(6))
        } else {
            (
                px - text_w - sc.i(6),
                (ptop + sc.i(6)).max(label_y + sc.i(18)),
            )
        };
        area.draw(&Text::new(text.to_string(), (x, y), font.clone()))?;
    }
    chart.draw_series(LineSeries::new(points, BLUE.stroke_width(sc.u(2))))?;
    if let Some((v, t)) = curve.end {
        chart.draw_series(std::iter::once(Circle::new(
            (v, t.clamp(y_lo, y_hi)),
            sc.u(5),
            VERMILLION.filled(),
        )))?;
    }
    Ok(())
}

/// Where the marker goes on a `size` px chart: the x of the current V, the
/// top and bottom of the plotting area, and the ring at (V, θ) if any.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MarkerPx {
    pub x: i32,
    pub y_top: i32,
    pub y_bottom: i32,
    pub ring: Option<(i32, i32)>,
}

/// The marker's pixels in a chart frame whose axes span `x` and `y`.
fn marker_in<DB, X, Y>(
    chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
    (x_lo, x_hi): (f64, f64),
    (y_lo, y_hi): (f64, f64),
    current_v_kv: f64,
    current_theta_deg: Option<f64>,
) -> MarkerPx
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let v = current_v_kv.clamp(x_lo, x_hi);
    let (x, y_bottom) = chart.backend_coord(&(v, y_lo));
    let (_, y_top) = chart.backend_coord(&(v, y_hi));
    let ring = current_theta_deg
        .filter(|t| t.is_finite())
        .map(|t| chart.backend_coord(&(v, t.clamp(y_lo, y_hi))));
    MarkerPx {
        x,
        y_top,
        y_bottom,
        ring,
    }
}

/// The marker's pixels, from the same chart frame as [`draw_marker`], for
/// an overlay that moves without redrawing any canvas. On log–log axes a
/// V or θ below the axis sits at its lower end.
pub fn marker_px(
    curve: &ThetaCurve,
    axes: Axes,
    size: (u32, u32),
    sc: Scale,
    current_v_kv: f64,
    current_theta_deg: Option<f64>,
) -> Option<MarkerPx> {
    // Build the same frame on a throw-away SVG backend: nothing is drawn,
    // but the mapping is exactly the canvas chart's.
    let mut sink = String::new();
    let area = SVGBackend::with_string(&mut sink, size).into_drawing_area();
    let (v, t) = (current_v_kv, current_theta_deg);
    Some(match axes {
        Axes::Linear => {
            let chart = frame(&area, curve, sc).ok()?;
            let y = (0.0, curve.theta_axis_max());
            marker_in(&chart, (0.0, curve.v_max_kv), y, v, t)
        }
        Axes::LogLog => {
            let view = LogView::of(curve);
            let chart = log_frame(&area, &view, sc).ok()?;
            marker_in(&chart, view.v, view.theta, v, t)
        }
    })
}

/// The layer that follows the slider: a dashed line at the current V and,
/// if there is an equilibrium, a ring at its θ. Draws nothing else, so it
/// can go on a transparent canvas over [`draw_base`].
pub fn draw_marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    curve: &ThetaCurve,
    axes: Axes,
    sc: Scale,
    current_v_kv: f64,
    current_theta_deg: Option<f64>,
) -> DrawResult<DB> {
    let (w, h) = area.dim_in_pixel();
    let Some(m) = marker_px(curve, axes, (w, h), sc, current_v_kv, current_theta_deg) else {
        return Ok(());
    };
    area.draw(&DashedPathElement::new(
        vec![(m.x, m.y_top), (m.x, m.y_bottom)],
        sc.u(5),
        sc.u(4),
        INK.stroke_width(sc.u(1)),
    ))?;
    if let Some(r) = m.ring {
        area.draw(&Circle::new(r, sc.u(6), INK.stroke_width(sc.u(2))))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Params, Scene};
    use crate::plot::test_util::svg;

    fn curve(v_max: f64) -> ThetaCurve {
        let m = Params::default().model(Scene::default()).unwrap();
        ThetaCurve::compute(&m, v_max, 241, &Options::default())
    }

    #[test]
    fn ends_at_the_fold() {
        let c = curve(25.0);
        let (v_end, theta_end) = c.end.expect("fold at 20.05 kV is inside 0..25");
        assert!((v_end - 20.05).abs() < 0.01, "{v_end}");
        assert!(theta_end > 3000.0 && theta_end < 3200.0, "{theta_end}");
        assert_eq!(*c.points.last().unwrap(), (v_end, theta_end));
        // ≥ 200 points on the branch, V and θ both increasing.
        assert!(c.points.len() >= 200, "{}", c.points.len());
        for w in c.points.windows(2) {
            assert!(w[1].0 > w[0].0 && w[1].1 >= w[0].1, "{w:?}");
        }
        // The point at 5 kV is the cold solve's 41.3°.
        let p = c.points.iter().find(|p| (p.0 - 5.0).abs() < 1e-9).unwrap();
        assert!((p.1 - 41.333).abs() < 0.01);
        // The closing-in points get within 1% of the fold angle.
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
        let c = ThetaCurve::compute(&m, 25.0, 200, &Options::default());
        assert!(c.end.is_none());
        assert!(c.points.iter().all(|p| p.1 == 0.0));
    }

    #[test]
    fn marker_pixels_match_the_drawing() {
        let c = curve(25.0);
        let m = marker_px(&c, Axes::Linear, (640, 360), Scale::ONE, 0.0, Some(0.0)).unwrap();
        // V = 0 is the left edge of the plotting area (58 px label area),
        // θ = 0 its bottom (40 px label area).
        assert_eq!(m.x, 58);
        assert_eq!(m.ring, Some((58, m.y_bottom)));
        assert!(
            m.y_top == 14 && m.y_bottom > 300 && m.y_bottom < 321,
            "{m:?}"
        );
        let m5 = marker_px(&c, Axes::Linear, (640, 360), Scale::ONE, 5.0, None).unwrap();
        assert!(m5.x > m.x && m5.ring.is_none());
        // The drawn marker: the dashed line sits at the same x.
        let s = svg(640, 360, |a| {
            draw_marker(a, &c, Axes::Linear, Scale::ONE, 5.0, None).unwrap()
        });
        assert!(
            s.contains(&format!("{},", m5.x)) || s.contains(&format!("x1=\"{}\"", m5.x)),
            "{s}"
        );
    }

    #[test]
    fn draws_svg() {
        let c = curve(25.0);
        let s = svg(640, 360, |a| {
            draw(a, &c, Axes::Linear, 5.0, Some(41.3)).unwrap()
        });
        assert!(s.contains("pull-in 20.05 kV"));
        assert!(s.contains("θ (deg)"));
        assert!(s.contains("<polyline"));
        assert!(!s.contains("NaN"));
        // Past the fold: marker without angle.
        let s = svg(640, 360, |a| draw(a, &c, Axes::Linear, 22.0, None).unwrap());
        assert!(s.contains("no equilibrium"));
        assert!(!s.contains(QUADRATIC_CAPTION));
    }

    #[test]
    fn log_view_is_quadratic_at_low_voltage() {
        let c = curve(25.0);
        let v = LogView::of(&c);
        assert_eq!(v.v, (0.25, 25.0));
        // θ(0.25 kV) ≈ 41.3°/400 ≈ 0.1°: the axis starts at the decade below.
        // 241 voltages, 0.104 kV apart: the first at or above 0.25 kV is
        // the fourth, 0.3125 kV, where θ = 0.156°: 4% below 41.33°·(0.3125/5)²,
        // as θ/V² grows with V.
        let (v1, t1) = v.points[0];
        assert_eq!(v1, 0.3125);
        assert!((t1 - 0.1557).abs() < 1e-4, "{t1}");
        assert_eq!(v.theta, (0.1, 4000.0));
        assert!(v.points.iter().all(|p| p.0 >= 0.25 && p.1 > 0.0));
        // The curve's local slope d ln θ / d ln V is 2 at low V (to 1%),
        // and rises above 2 towards the fold (the film softens).
        let slope = |a: (f64, f64), b: (f64, f64)| (b.1 / a.1).ln() / (b.0 / a.0).ln();
        assert!((slope(v.points[0], v.points[1]) - 2.0).abs() < 0.01);
        let i5 = v.points.iter().position(|p| p.0 >= 15.0).unwrap();
        assert!(slope(v.points[i5], v.points[i5 + 1]) > 2.5);
        // The reference line: slope exactly 2 through the first point,
        // clipped to the axes (here it starts where it meets θ = 0.1°).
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
        let lin = svg(640, 360, |a| {
            draw(a, &c, Axes::Linear, 5.0, Some(41.3)).unwrap()
        });
        let s = svg(640, 360, |a| {
            draw(a, &c, Axes::LogLog, 5.0, Some(41.3)).unwrap()
        });
        assert_ne!(s, lin);
        assert!(s.contains(QUADRATIC_CAPTION), "{s}");
        assert!(s.contains("slope 2"));
        assert!(s.contains("θ (deg, log)"));
        assert!(s.contains("V (kV, log)"));
        assert!(s.contains("pull-in 20.05 kV"));
        assert!(s.contains("<polyline"));
        assert!(!s.contains("NaN") && !s.contains("inf"));
        // Decade ticks.
        for t in ["\n1\n<", "\n10\n<", "\n100\n<", "\n1000\n<"] {
            assert!(s.contains(t), "tick {t}");
        }
        // The marker: V = 0 and θ = 0 sit at the axes' lower ends, not off
        // the chart.
        let m = marker_px(&c, Axes::LogLog, (640, 360), Scale::ONE, 0.0, Some(0.0)).unwrap();
        assert_eq!(m.x, 58);
        assert_eq!(m.ring, Some((58, m.y_bottom)));
        let m5 = marker_px(&c, Axes::LogLog, (640, 360), Scale::ONE, 5.0, Some(41.3)).unwrap();
        let (x, y) = m5.ring.unwrap();
        assert!(
            x > 58 && x < 622 && y > m5.y_top && y < m5.y_bottom,
            "{m5:?}"
        );
        // No electric term: θ = 0 everywhere, said in words.
        let m0 = Params::default()
            .model(Scene::of(&[
                crate::model::Effect::Strain,
                crate::model::Effect::Bending,
            ]))
            .unwrap();
        let flat = ThetaCurve::compute(&m0, 25.0, 50, &Options::default());
        let s = svg(640, 360, |a| {
            draw(a, &flat, Axes::LogLog, 5.0, Some(0.0)).unwrap()
        });
        assert!(s.contains("nothing to show on log axes"));
        assert!(!s.contains("NaN"));
    }

    #[test]
    fn scale_two_draws_the_same_chart_at_twice_the_pixels() {
        let c = curve(25.0);
        let two = Scale(2.0);
        for axes in [Axes::Linear, Axes::LogLog] {
            let s = svg(1280, 720, |a| draw_base(a, &c, axes, two).unwrap());
            // Fonts and the curve's line width double (the SVG backend
            // writes a 13 px font as 10.48).
            assert!(s.contains("font-size=\"20.9677"), "{axes:?}");
            assert!(
                s.contains("stroke=\"#0072B2\" stroke-width=\"4\""),
                "{axes:?}"
            );
            // The marker lands where the 1× chart puts it, doubled (± the
            // one-pixel rounding of each).
            for (v, t) in [(0.0, Some(0.0)), (5.0, Some(41.3)), (22.0, None)] {
                let m1 = marker_px(&c, axes, (640, 360), Scale::ONE, v, t).unwrap();
                let m2 = marker_px(&c, axes, (1280, 720), two, v, t).unwrap();
                let near = |a: i32, b: i32| (2 * a - b).abs() <= 2;
                assert!(
                    near(m1.x, m2.x) && near(m1.y_top, m2.y_top),
                    "{m1:?} {m2:?}"
                );
                assert!(near(m1.y_bottom, m2.y_bottom), "{m1:?} {m2:?}");
                match (m1.ring, m2.ring) {
                    (Some(a), Some(b)) => assert!(near(a.0, b.0) && near(a.1, b.1)),
                    (None, None) => {}
                    other => panic!("{other:?}"),
                }
            }
        }
    }
}
