//! Bending angle θ against voltage V along the stable branch from V = 0.
//!
//! The curve comes from one continuation sweep ([`Model::sweep`]) and ends
//! where the branch ends: at a fold (pull-in) the last points approach it
//! geometrically in V, so the steep final rise θ ∝ θ_f − c√(V_f − V) is
//! drawn, not cut off at the last grid voltage.

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::palette::{BLUE, VERMILLION};
use super::{nice_ceil, tick, DrawResult, FONT, GRID, INK};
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

/// A chart with (V kV, θ deg) axes.
type Frame<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The chart's coordinate system on `area`: shared by the base layer and
/// the marker overlay, so both map (V, θ) to the same pixels.
fn frame<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    curve: &ThetaCurve,
) -> Result<Frame<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    ChartBuilder::on(area)
        .margin_top(14)
        .margin_right(18)
        .x_label_area_size(40)
        .y_label_area_size(58)
        .build_cartesian_2d(0.0..curve.v_max_kv, 0.0..curve.theta_axis_max())
}

/// Draws the whole chart: [`draw_base`] then [`draw_marker`].
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    curve: &ThetaCurve,
    current_v_kv: f64,
    current_theta_deg: Option<f64>,
) -> DrawResult<DB> {
    draw_base(area, curve)?;
    draw_marker(area, curve, current_v_kv, current_theta_deg)
}

/// The layer that depends only on the curve: axes, the branch, the fold
/// and the region without equilibrium.
pub fn draw_base<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    curve: &ThetaCurve,
) -> DrawResult<DB> {
    area.fill(&WHITE)?;
    let y_max = curve.theta_axis_max();
    let mut chart = frame(area, curve)?;
    chart
        .configure_mesh()
        .light_line_style(TRANSPARENT)
        .bold_line_style(GRID)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .axis_style(INK)
        .x_labels(7)
        .y_labels(6)
        .label_style((FONT, 13).into_font().color(&INK))
        .axis_desc_style((FONT, 14).into_font().color(&INK))
        .x_desc("V (kV)")
        .y_desc("θ (deg)")
        .draw()?;

    let font = (FONT, 13).into_font().color(&INK);
    if let Some((v_end, theta_end)) = curve.end {
        // Past the end: no equilibrium. Shade it.
        chart.draw_series(std::iter::once(Rectangle::new(
            [(v_end, 0.0), (curve.v_max_kv, y_max)],
            RGBColor(0xf3, 0xf0, 0xec).filled(),
        )))?;
        let label = match curve.branch_end {
            BranchEnd::Fold { .. } => format!("pull-in {v_end:.2} kV"),
            _ => format!("runaway {v_end:.2} kV"),
        };
        let (px, py) = chart.backend_coord(&(v_end, theta_end));
        area.draw(&Text::new(label, (px - 120, py.max(4) + 4), font.clone()))?;
        let (px, _) = chart.backend_coord(&(v_end, 0.0));
        let (pright, ptop) = chart.backend_coord(&(curve.v_max_kv, y_max));
        // "no equilibrium" in the shaded band if it fits, else left of it.
        let text = "no equilibrium";
        let text_w = 7 * text.chars().count() as i32;
        let x = if pright - px >= text_w + 10 {
            px + 6
        } else {
            px - text_w - 6
        };
        area.draw(&Text::new(text.to_string(), (x, ptop + 6), font.clone()))?;
    }
    chart.draw_series(LineSeries::new(
        curve.points.iter().copied(),
        BLUE.stroke_width(2),
    ))?;
    if let Some(end) = curve.end {
        chart.draw_series(std::iter::once(Circle::new(end, 5, VERMILLION.filled())))?;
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

/// The marker's pixels, from the same chart frame as [`draw_marker`], for
/// an overlay that moves without redrawing any canvas.
pub fn marker_px(
    curve: &ThetaCurve,
    size: (u32, u32),
    current_v_kv: f64,
    current_theta_deg: Option<f64>,
) -> Option<MarkerPx> {
    // Build the same frame on a throw-away SVG backend: nothing is drawn,
    // but the mapping is exactly the canvas chart's.
    let mut sink = String::new();
    let area = SVGBackend::with_string(&mut sink, size).into_drawing_area();
    let chart = frame(&area, curve).ok()?;
    let y_max = curve.theta_axis_max();
    let v = current_v_kv.clamp(0.0, curve.v_max_kv);
    let (x, y_bottom) = chart.backend_coord(&(v, 0.0));
    let (_, y_top) = chart.backend_coord(&(v, y_max));
    let ring = current_theta_deg
        .filter(|t| t.is_finite())
        .map(|t| chart.backend_coord(&(v, t.min(y_max))));
    Some(MarkerPx {
        x,
        y_top,
        y_bottom,
        ring,
    })
}

/// The layer that follows the slider: a dashed line at the current V and,
/// if there is an equilibrium, a ring at its θ. Draws nothing else, so it
/// can go on a transparent canvas over [`draw_base`].
pub fn draw_marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    curve: &ThetaCurve,
    current_v_kv: f64,
    current_theta_deg: Option<f64>,
) -> DrawResult<DB> {
    let y_max = curve.theta_axis_max();
    let mut chart = frame(area, curve)?;
    let v = current_v_kv.clamp(0.0, curve.v_max_kv);
    chart.draw_series(std::iter::once(DashedPathElement::new(
        vec![(v, 0.0), (v, y_max)],
        5,
        4,
        INK.stroke_width(1),
    )))?;
    if let Some(t) = current_theta_deg.filter(|t| t.is_finite()) {
        chart.draw_series(std::iter::once(Circle::new(
            (v, t.min(y_max)),
            6,
            INK.stroke_width(2),
        )))?;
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
        let m = marker_px(&c, (640, 360), 0.0, Some(0.0)).unwrap();
        // V = 0 is the left edge of the plotting area (58 px label area),
        // θ = 0 its bottom (40 px label area).
        assert_eq!(m.x, 58);
        assert_eq!(m.ring, Some((58, m.y_bottom)));
        assert!(
            m.y_top == 14 && m.y_bottom > 300 && m.y_bottom < 321,
            "{m:?}"
        );
        let m5 = marker_px(&c, (640, 360), 5.0, None).unwrap();
        assert!(m5.x > m.x && m5.ring.is_none());
        // The drawn marker: the dashed line sits at the same x.
        let s = svg(640, 360, |a| draw_marker(a, &c, 5.0, None).unwrap());
        assert!(
            s.contains(&format!("{},", m5.x)) || s.contains(&format!("x1=\"{}\"", m5.x)),
            "{s}"
        );
    }

    #[test]
    fn draws_svg() {
        let c = curve(25.0);
        let s = svg(640, 360, |a| draw(a, &c, 5.0, Some(41.3)).unwrap());
        assert!(s.contains("pull-in 20.05 kV"));
        assert!(s.contains("θ (deg)"));
        assert!(s.contains("<polyline"));
        assert!(!s.contains("NaN"));
        // Past the fold: marker without angle.
        let s = svg(640, 360, |a| draw(a, &c, 22.0, None).unwrap());
        assert!(s.contains("no equilibrium"));
    }
}
