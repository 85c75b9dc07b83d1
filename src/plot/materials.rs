//! The materials overlay: the θ–V curve of every material preset at the
//! current geometry, each ending at its own limit (breakdown or pull-in,
//! from [`Model::limits`](crate::model::Model::limits)) or at the end of its branch, with a legend.
//! The data: [`materials_overlay`](crate::analysis::curves::materials_overlay),
//! computed once per design (not per V: the page keeps it in a memo).

use plotters::coord::Shift;
use plotters::prelude::*;

use super::palette::{BLACK, BLUE, BLUISH_GREEN, ORANGE, REDDISH_PURPLE, SKY_BLUE, VERMILLION};
use super::{nice_ceil, tick, DrawResult, Scale, FONT, GRID, INK};
use crate::analysis::curves::{MaterialsOverlay, PresetCurve, ThetaVCurve};
use crate::analysis::LimitedBy;

/// Colours of the presets, in [`MATERIALS`](crate::model::materials::MATERIALS) order (Okabe–Ito).
const COLOURS: [RGBColor; 7] = [
    BLUE,
    VERMILLION,
    BLUISH_GREEN,
    REDDISH_PURPLE,
    ORANGE,
    SKY_BLUE,
    BLACK,
];

/// The colour of preset `i`.
pub fn colour(i: usize) -> RGBColor {
    COLOURS[i % COLOURS.len()]
}

/// The chart's θ axis for the analysis's overlay.
impl MaterialsOverlay {
    /// θ axis (deg): 0 (or below, for a negative angle) to a round number
    /// above the largest angle.
    pub fn theta_range(&self) -> (f64, f64) {
        let all = self
            .curves
            .iter()
            .flat_map(|c| c.points.iter().map(|p| p.1));
        let (lo, hi) = all.fold((0.0f64, 0.0f64), |(a, b), t| (a.min(t), b.max(t)));
        let lo = if lo < 0.0 {
            -nice_ceil(-lo * 1.05)
        } else {
            0.0
        };
        (lo, nice_ceil((hi * 1.05).max(10.0)))
    }
}

/// The legend text of a curve: its label and where it ends.
pub fn legend_text(c: &PresetCurve) -> String {
    match (&c.error, c.limit) {
        (Some(e), _) => format!("{}: {e}", c.label),
        (None, Some((v, by))) => format!(
            "{} (to {} kV, {})",
            c.label,
            super::format::sig(v, 3),
            match by {
                LimitedBy::Breakdown => "breakdown",
                LimitedBy::PullIn => "pull-in",
            }
        ),
        (None, None) => c.label.to_string(),
    }
}

/// Draws every curve, a dot at each limit, and (if `annotate`) the legend
/// on the canvas (the page shows the legend in HTML instead).
pub fn draw_with<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    o: &MaterialsOverlay,
    annotate: bool,
    sc: Scale,
) -> DrawResult<DB> {
    draw_compare(area, o, None, annotate, sc)
}

/// [`draw_with`] and the θ–V curve of the design pinned as A (A/B
/// comparison), dashed and labelled A, up to the top of this chart's θ
/// axis (A's own branch may run far past the presets' limits).
pub fn draw_compare<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    o: &MaterialsOverlay,
    pinned: Option<&ThetaVCurve>,
    annotate: bool,
    sc: Scale,
) -> DrawResult<DB> {
    area.fill(&WHITE)?;
    let (t0, t1) = o.theta_range();
    let font = (FONT, sc.font(13.0)).into_font().color(&INK);
    let mut chart = ChartBuilder::on(area)
        .margin(sc.u(10))
        .margin_right(sc.u(18))
        .x_label_area_size(sc.u(36))
        .y_label_area_size(sc.u(52))
        .build_cartesian_2d(0.0..o.v_max_kv, t0..t1)?;
    super::record::note_axes(&chart);
    chart
        .configure_mesh()
        .light_line_style(WHITE)
        .bold_line_style(GRID)
        .axis_style(INK)
        .label_style(font.clone())
        .axis_desc_style(font.clone())
        .x_desc("V (kV)")
        .y_desc("θ (°)")
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .draw()?;
    for (i, c) in o.curves.iter().enumerate() {
        if c.points.len() < 2 {
            continue;
        }
        let col = colour(i);
        chart.draw_series(std::iter::once(PathElement::new(
            c.points.clone(),
            col.stroke_width(sc.u(2)),
        )))?;
        if c.limit.is_some() {
            if let Some(&end) = c.points.last() {
                chart.draw_series(std::iter::once(Circle::new(end, sc.u(4), col.filled())))?;
            }
        }
    }
    if let Some(a) = pinned {
        let piece: Vec<(f64, f64)> = a
            .points
            .iter()
            .copied()
            .take_while(|&(v, t)| v <= o.v_max_kv && t <= t1 && t >= t0)
            .collect();
        super::ghost::draw_pinned(area, chart.plotting_area(), &[piece], None, sc)?;
    }
    if annotate {
        let rows: Vec<_> = o
            .curves
            .iter()
            .enumerate()
            .map(|(i, c)| (legend_text(c), colour(i).stroke_width(sc.u(2))))
            .collect();
        let plot = chart.plotting_area().get_pixel_range();
        super::legend(
            area,
            (plot.0.start + sc.i(8), plot.1.start + sc.i(8)),
            &rows,
            sc,
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::curves::materials_overlay;
    use crate::model::materials::MATERIALS;
    use crate::model::scene::SceneKind;
    use crate::model::{Params, Scene};
    use crate::numerics::solver::Options;

    #[test]
    fn the_pinned_design_is_drawn_on_the_overlay() {
        let scene = Scene::named(SceneKind::Materials);
        let o = materials_overlay(&Params::default(), scene, 15.0, 24, &Options::default());
        let pa = Params {
            h_a0: 0.4,
            ..Params::default()
        };
        let a = crate::analysis::curves::theta_v_curve(
            &pa.model(scene).unwrap(),
            15.0,
            61,
            &Options::default(),
        );
        let with = super::super::test_util::svg(560, 320, |ar| {
            draw_compare(ar, &o, Some(&a), false, Scale::ONE).unwrap()
        });
        assert!(crate::plot::ghost::shows_pinned(&with));
        let without = super::super::test_util::svg(560, 320, |ar| {
            draw_with(ar, &o, false, Scale::ONE).unwrap()
        });
        assert!(!crate::plot::ghost::shows_pinned(&without));
    }

    #[test]
    fn one_curve_per_preset_each_to_its_limit() {
        let o = materials_overlay(
            &Params::default(),
            Scene::named(SceneKind::Materials),
            30.0,
            24,
            &Options::default(),
        );
        assert_eq!(o.curves.len(), MATERIALS.len());
        assert_eq!(o.drawn(), MATERIALS.len(), "every preset gives a curve");
        for c in &o.curves {
            if let Some((v, _)) = c.limit {
                let last = c.points.last().unwrap().0;
                assert!(last <= v * (1.0 + 1e-12), "{}: past its limit", c.key);
            }
            assert!(c.points.iter().all(|p| p.0.is_finite() && p.1.is_finite()));
        }
        let svg =
            super::super::test_util::svg(560, 320, |a| draw_with(a, &o, true, Scale::ONE).unwrap());
        assert!(!svg.contains("NaN"));
    }
}
