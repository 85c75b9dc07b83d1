//! The force–angle chart of the gripper: the tip force F(θ) that holds
//! each angle at the current V (the actuator's work curve, from
//! [`Model::force_curve`]), from the blocked force at θ = 0 to F = 0 at the
//! free angle, with the current state (F_tip, θ) marked. A load larger than
//! the blocked force bends the actuator backwards: the curve then goes on
//! below θ = 0, to the current angle.
//!
//! F = −(F′ + V² P′)/y_tip′ has a pole where the tip stops rising
//! (y_tip′ = 0 at tan(θ/2) = θ, 133.6°, [`tip_rise_end`]): the curve ends
//! short of it, the pole is drawn as a dashed line, and the F axis holds
//! the part of the curve where the tip's lever arm is at least
//! [`USEFUL_LEVER_ARM`](crate::analysis::curves::USEFUL_LEVER_ARM) of its value at θ = 0 (the rise towards the pole
//! leaves the top of the axis).

use plotters::coord::Shift;
use plotters::prelude::*;

use plotters::element::DashedPathElement;

use super::layout::{
    clip_polyline, place_clear, plot_rect, text_height, text_width, Label, Layout, Rect,
};
use super::palette::{BLUE, VERMILLION};
use super::{tick, DrawResult, Scale, FONT, GRID, INK};
use crate::analysis::curves::ForceCurve;

/// The chart's view of the analysis's curve: its θ span and axis ranges.
impl ForceCurve {
    /// The θ range of the drawn curve, deg (None without points).
    pub fn theta_span(&self) -> Option<(f64, f64)> {
        Some((self.points.first()?.0, self.points.last()?.0))
    }

    /// Axis ranges (θ deg, F mN), with 0 on both axes: θ over everything
    /// drawn (the free angle and the pole too), F over the blocked force,
    /// the current load and the curve where |θ| ≤ `useful_deg`.
    pub fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let mut t = (0.0f64, 0.0f64);
        let mut f = (0.0f64, self.blocked_mn.max(0.0));
        if !self.blocked_mn.is_finite() {
            f = (0.0, 0.0);
        }
        for &(a, b) in self.points.iter().chain(self.current.iter()) {
            t = (t.0.min(a), t.1.max(a));
            if a.abs() <= self.useful_deg {
                f = (f.0.min(b), f.1.max(b));
            }
        }
        for &(_, b) in self.current.iter() {
            f = (f.0.min(b), f.1.max(b));
        }
        let free = self.theta_free_deg.filter(|t| *t > 0.0);
        for a in self.pole_deg.iter().chain(free.iter()) {
            t = (t.0.min(*a), t.1.max(*a));
        }
        let pad = |(lo, hi): (f64, f64), min_span: f64| {
            let span = (hi - lo).max(min_span);
            (
                if lo < 0.0 { lo - 0.05 * span } else { lo },
                hi + 0.08 * span,
            )
        };
        (pad(t, 1.0), pad(f, 1e-3))
    }
}

/// Draws the curve, the blocked force at θ = 0, the free angle and the
/// current state.
pub fn draw_with<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    c: &ForceCurve,
    sc: Scale,
) -> DrawResult<DB> {
    draw_ab(area, c, None, sc).map(|_| ())
}

/// [`draw_with`], plus the pinned design's (A's) work curve dashed and
/// labelled "A" (A/B comparison); the axes hold both. Returns where its
/// text went: the labels are placed inside the plot and clear of each
/// other (the current state's label used to sit on the x ticks when
/// F_tip = 0, where the ring lies on the bottom of the plot).
pub fn draw_ab<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    c: &ForceCurve,
    pinned: Option<&ForceCurve>,
    sc: Scale,
) -> Result<Layout, DrawingAreaErrorKind<DB::ErrorType>> {
    area.fill(&WHITE)?;
    let ((mut t0, mut t1), (mut f0, mut f1)) = c.ranges();
    if let Some(a) = pinned {
        let ((a0, a1), (b0, b1)) = a.ranges();
        (t0, t1, f0, f1) = (t0.min(a0), t1.max(a1), f0.min(b0), f1.max(b1));
    }
    let font = (FONT, sc.font(13.0)).into_font().color(&INK);
    let mut chart = ChartBuilder::on(area)
        .margin(sc.u(10))
        .margin_right(sc.u(18))
        .x_label_area_size(sc.u(36))
        .y_label_area_size(sc.u(56))
        .build_cartesian_2d(t0..t1, f0..f1)?;
    super::record::note_axes(&chart);
    chart
        .configure_mesh()
        .light_line_style(WHITE)
        .bold_line_style(GRID)
        .axis_style(INK)
        .label_style(font.clone())
        .axis_desc_style(font.clone())
        .x_desc("θ (°)")
        .y_desc("tip force F (mN)")
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .x_labels(6)
        .y_labels(6)
        .draw()?;
    // The axes through zero, where the curve's ends lie.
    let zero = INK.mix(0.5).stroke_width(sc.u(1));
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(t0, 0.0), (t1, 0.0)],
        zero,
    )))?;
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(0.0, f0), (0.0, f1)],
        zero,
    )))?;
    // The curve rises off the F axis towards its pole: clipped to it
    // (plotters does not clip series).
    let clip = |pts: &[(f64, f64)]| clip_polyline(pts, (t0, t1), (f0, f1));
    if let Some(a) = pinned {
        super::ghost::draw_pinned(area, chart.plotting_area(), &clip(&a.points), None, sc)?;
    }
    for piece in clip(&c.points) {
        chart.draw_series(std::iter::once(PathElement::new(
            piece,
            BLUE.stroke_width(sc.u(2)),
        )))?;
    }
    // The pole: where the tip stops rising, dashed across the plot.
    if let Some(p) = c.pole_deg.filter(|p| *p > t0 && *p < t1) {
        chart.draw_series(std::iter::once(DashedPathElement::new(
            vec![(p, f0), (p, f1)],
            sc.u(5),
            sc.u(4),
            INK.mix(0.7).stroke_width(sc.u(1)),
        )))?;
    }
    // Blocked force at θ = 0 and the free angle at F = 0.
    chart.draw_series(std::iter::once(Circle::new(
        (0.0, c.blocked_mn),
        sc.u(4),
        BLUE.filled(),
    )))?;
    let plot = plot_rect(&chart);
    let font_px = sc.font(13.0);
    let (th, gap) = (text_height(font_px), sc.i(8));
    let mut layout = Layout {
        plot: Some(plot),
        y_area: sc.i(56),
        y_tick_widest: String::new(),
        labels: Vec::new(),
    };
    // The markers' own boxes, so no label covers a dot or the ring.
    let dot = |(x, y): (i32, i32), r: i32| Rect {
        x0: x - r,
        y0: y - r,
        x1: x + r,
        y1: y + r,
    };
    let mut avoid: Vec<Rect> = Vec::new();
    let blocked = chart.backend_coord(&(0.0, c.blocked_mn));
    avoid.push(dot(blocked, sc.i(4)));
    let free = c
        .theta_free_deg
        .filter(|t| *t > 0.0)
        .map(|tf| (tf, chart.backend_coord(&(tf, 0.0))));
    if let Some((_, p)) = free {
        avoid.push(dot(p, sc.i(4)));
    }
    let current = c
        .current
        .map(|(t, f)| ((t, f), chart.backend_coord(&(t, f))));
    if let Some((_, p)) = current {
        avoid.push(dot(p, sc.i(8)));
    }
    // Each label: candidates right/left × above/below its point, the
    // first that fits inside the plot clear of the markers and of the
    // labels placed before it; then the same with its short form. A label
    // that fits nowhere (a small chart) is left out rather than printed
    // over another: its value is in the readouts.
    let mut put = |texts: &[String], (x, y): (i32, i32), avoid: &mut Vec<Rect>| {
        for text in texts {
            let w = text_width(text, font_px);
            let cands = [
                (x + gap, y - gap - th),
                (x + gap, y + gap),
                (x - gap - w, y - gap - th),
                (x - gap - w, y + gap),
                (x - w / 2, y - 2 * gap - 2 * th),
                (x - gap - w, y - 2 * gap - 2 * th),
            ];
            if let Some((lx, ly)) = place_clear(&cands, (w, th), plot, avoid) {
                let l = Label {
                    text: text.clone(),
                    x: lx,
                    y: ly,
                    font_px,
                };
                avoid.push(l.rect());
                layout.labels.push(l);
                return;
            }
        }
    };
    if let Some((tf, _)) = free {
        chart.draw_series(std::iter::once(Circle::new(
            (tf, 0.0),
            sc.u(4),
            BLUE.filled(),
        )))?;
    }
    if let Some(((t, f), p)) = current {
        chart.draw_series(std::iter::once(Circle::new(
            (t, f),
            sc.u(6),
            VERMILLION.stroke_width(sc.u(2)),
        )))?;
        let (f, t) = (super::format::sig(f, 3), super::format::sig(t, 3));
        // The state's label first: it is the one a reader looks for.
        put(
            &[
                format!("F_tip = {f} mN, θ = {t}°"),
                format!("F_tip = {f} mN"),
            ],
            p,
            &mut avoid,
        );
    }
    let blocked_mn = super::format::sig(c.blocked_mn, 4);
    put(
        &[
            format!("blocked {blocked_mn} mN"),
            format!("{blocked_mn} mN"),
        ],
        blocked,
        &mut avoid,
    );
    if let Some((_, p)) = free {
        put(&["free".to_string()], p, &mut avoid);
    }
    if let Some(p) = c.pole_deg.filter(|p| *p > t0 && *p < t1) {
        // At the pole's foot, clear of the ring and the free dot.
        let foot = chart.backend_coord(&(p, f0.max(0.0).min(f1)));
        let p = super::format::sig(p, 4);
        put(
            &[format!("tip stops rising, {p}°"), format!("{p}°")],
            foot,
            &mut avoid,
        );
    }
    for l in &layout.labels {
        area.draw(&Text::new(l.text.clone(), (l.x, l.y), font.clone()))?;
    }
    Ok(layout)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::curves::force_curve;
    use crate::model::scene::SceneKind;
    use crate::model::{Params, Scene};

    #[test]
    fn the_curve_runs_from_the_blocked_force_to_the_free_angle_and_draws() {
        let p = Params::default();
        let m = p.model(Scene::named(SceneKind::Gripper)).unwrap();
        let b = m.blocked_force(5.0).unwrap();
        let c = force_curve(&m, 5.0, b, Some(0.7), Some(-0.1), 30.0);
        assert_eq!(c.points.first().unwrap().0, (-0.1f64 * 1.15).to_degrees());
        // y_tip′(0) = l/2 exactly vs. the dual-number derivative: rounding.
        let at0 = c.points.iter().find(|p| p.0 == 0.0).unwrap();
        assert!(
            (at0.1 - b).abs() <= 1e-12 * b.abs(),
            "F(0) is the blocked force"
        );
        assert!(c.points.windows(2).all(|w| w[0].0 < w[1].0), "θ increases");
        let ((t0, t1), (f0, f1)) = c.ranges();
        assert!(t0 < -5.0 && t1 > 40.0 && f0 <= 0.0 && f1 > b);
        let svg = super::super::test_util::svg(560, 320, |a| draw_with(a, &c, Scale::ONE).unwrap());
        assert!(svg.contains("blocked") && !svg.contains("NaN"));
    }

    /// `?scene=gripper&V=9.5`: the free angle (166.6°) lies past the pole
    /// at 133.6°, where the curve used to spike to ±300 mN.
    #[test]
    fn the_curve_ends_at_its_pole_and_the_axis_keeps_the_useful_part() {
        use crate::analysis::blocked_force::{tip_lever_arm, tip_rise_end};
        let pole = tip_rise_end();
        // tan(θ/2) = θ: the bisection brackets the root to an ulp, and
        // tan's slope there (1 + θ²)/2 ≈ 3.2 makes the residual a few ulp.
        assert!(((0.5 * pole).tan() - pole).abs() <= 8.0 * f64::EPSILON * pole);
        assert!((pole.to_degrees() - 133.563_473).abs() < 1e-6);
        assert!(tip_lever_arm(pole - 1e-6) > 0.0 && tip_lever_arm(pole + 1e-6) < 0.0);
        assert_eq!(tip_lever_arm(0.0), 1.0);

        let p = Params {
            v_kv: 9.5,
            ..Params::default()
        };
        let m = p.model(Scene::named(SceneKind::Gripper)).unwrap();
        let b = m.blocked_force(9.5).unwrap();
        let free = 2.9082516224264365; // dea solve 'scene=gripper&V=9.5', F_tip = 0
        let c = force_curve(&m, 9.5, b, Some(free), Some(free), 0.0);
        assert_eq!(c.pole_deg, Some(pole.to_degrees()));
        let (lo, hi) = c.theta_span().unwrap();
        assert!(
            lo == 0.0 && hi < pole.to_degrees(),
            "ends short of the pole: {hi}"
        );
        assert!(c.points.iter().all(|p| p.1.is_finite()));
        let ((t0, t1), (f0, f1)) = c.ranges();
        // Free angle and pole on the θ axis; the F axis on the useful
        // part: the blocked force 4.54 mN and the curve up to 110°
        // (5.8 mN), 8 % headroom; it used to reach 300 mN.
        assert!(t0 == 0.0 && t1 > free.to_degrees(), "θ {t0}..{t1}");
        assert!(f0 == 0.0 && f1 > b && f1 < 2.0 * b, "F {f0}..{f1}");
        let svg = super::super::test_util::svg(560, 320, |a| draw_with(a, &c, Scale::ONE).unwrap());
        assert!(svg.contains("tip stops rising, 133.6°") && !svg.contains("NaN"));

        // Below the pole nothing changes: V = 5, free at 41°.
        let c5 = force_curve(
            &m,
            5.0,
            m.blocked_force(5.0).unwrap(),
            Some(0.72),
            Some(0.72),
            0.0,
        );
        assert_eq!(c5.pole_deg, None);
        // θ_free·(n−1)/(n−1) and to_degrees: a rounding or two.
        let end = c5.theta_span().unwrap().1;
        assert!((end - 0.72f64.to_degrees()).abs() <= 1e-12 * end, "{end}");
    }
}
