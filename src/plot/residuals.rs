//! The fit's residual plot: θ_model − θ_measured (degrees) against the
//! measured voltage, one point per data line, with ±σ bars where the data
//! give σ, and the zero line. A good fit scatters evenly about zero; a
//! trend says the model (or the choice of fitted keys) misses something.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::palette::{BLUE, VERMILLION};
use super::{tick, DrawResult, Scale, FONT, GRID, INK};

/// What the chart shows: one entry per measured point.
#[derive(Clone, Debug, PartialEq)]
pub struct Residuals {
    /// Measured voltage, kV.
    pub v_kv: Vec<f64>,
    /// θ_model − θ_measured, deg.
    pub r_deg: Vec<f64>,
    /// The point's σ, deg, if the data gave one.
    pub sigma_deg: Vec<Option<f64>>,
    /// Root mean square of `r_deg`, deg (for the caption).
    pub rms_deg: f64,
}

impl Residuals {
    /// The axis ranges: V from 0 (or the lowest V) to the highest, padded;
    /// residuals symmetric about zero, covering every point and σ bar, and
    /// never a zero span (an exact fit has all residuals ≈ 0).
    pub fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let finite = |x: &&f64| x.is_finite();
        let vmax = self.v_kv.iter().filter(finite).cloned().fold(0.0, f64::max);
        let vmin = self
            .v_kv
            .iter()
            .filter(finite)
            .cloned()
            .fold(vmax, f64::min);
        let span = (vmax - vmin).max(vmax * 0.1).max(1e-3);
        let v = ((vmin - 0.05 * span).max(0.0), vmax + 0.05 * span);
        let reach = self
            .r_deg
            .iter()
            .zip(&self.sigma_deg)
            .filter(|(r, _)| r.is_finite())
            .map(|(r, s)| r.abs() + s.unwrap_or(0.0))
            .fold(0.0, f64::max);
        // An exact fit leaves residuals at rounding level (1e-12°): show
        // them against a span that says so rather than blow noise up.
        let top = (reach * 1.15).max(1e-9);
        (v, (-top, top))
    }
}

/// A tick value to 3 figures, with the round-off of a step sum printed as
/// 0: ticks stepped from −0.3 by 0.1 reach 5.55×10⁻¹⁷, not 0 (issue 20
/// #11), so a value under 10⁻⁹ of the axis `span` is zero.
pub fn round_off_zero(v: f64, span: f64) -> String {
    if v.abs() <= 1e-9 * span.abs() {
        "0".into()
    } else {
        super::format::sig(v, 3)
    }
}

/// Draws the residuals: zero line, ±σ bars, points.
pub fn draw_with<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    r: &Residuals,
    sc: Scale,
) -> DrawResult<DB> {
    area.fill(&WHITE)?;
    let ((v0, v1), (r0, r1)) = r.ranges();
    let font = (FONT, sc.font(13.0)).into_font().color(&INK);
    // Wide enough for the widest tick and the title beside it.
    let (y_w, _) = super::layout::y_label_area(r0, r1, 5, 13.0, |v| round_off_zero(v, r1 - r0));
    let mut chart = ChartBuilder::on(area)
        .margin(sc.u(10))
        .margin_right(sc.u(18))
        .x_label_area_size(sc.u(36))
        .y_label_area_size(sc.u(y_w.max(64) as u32))
        .build_cartesian_2d(v0..v1, r0..r1)?;
    super::record::note_axes(&chart);
    chart
        .configure_mesh()
        .light_line_style(WHITE)
        .bold_line_style(GRID)
        .axis_style(INK)
        .label_style(font.clone())
        .axis_desc_style(font.clone())
        .x_desc("V (kV)")
        .y_desc("θ model − measured (°)")
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| round_off_zero(*v, r1 - r0))
        .x_labels(6)
        .y_labels(5)
        .draw()?;
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(v0, 0.0), (v1, 0.0)],
        INK.mix(0.5).stroke_width(sc.u(1)),
    )))?;
    let pts = r
        .v_kv
        .iter()
        .zip(&r.r_deg)
        .zip(&r.sigma_deg)
        .filter(|((v, e), _)| v.is_finite() && e.is_finite());
    for ((v, e), s) in pts.clone() {
        if let Some(s) = s.filter(|s| s.is_finite()) {
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(*v, e - s), (*v, e + s)],
                BLUE.mix(0.6).stroke_width(sc.u(1)),
            )))?;
        }
    }
    chart
        .draw_series(pts.map(|((v, e), _)| Circle::new((*v, *e), sc.u(4), VERMILLION.filled())))?;
    let (x, y) = (
        chart.plotting_area().get_pixel_range().0.start + sc.i(8),
        sc.i(14),
    );
    area.draw(&Text::new(
        format!(
            "{} points, RMS {}°",
            r.r_deg.len(),
            super::format::sig(r.rms_deg, 3)
        ),
        (x, y),
        font,
    ))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(sigma: bool) -> Residuals {
        let v: Vec<f64> = (1..=8).map(f64::from).collect();
        let r: Vec<f64> = v.iter().map(|v| 0.3 * (v * 1.7).sin()).collect();
        let rms = (r.iter().map(|x| x * x).sum::<f64>() / r.len() as f64).sqrt();
        Residuals {
            sigma_deg: vec![sigma.then_some(0.2); v.len()],
            v_kv: v,
            r_deg: r,
            rms_deg: rms,
        }
    }

    #[test]
    fn draws_every_point_and_its_sigma_bar() {
        for sigma in [false, true] {
            let r = sample(sigma);
            let svg = super::super::test_util::svg(560, 300, |a| {
                draw_with(a, &r, Scale::ONE).unwrap();
            });
            // One filled vermillion circle per point.
            let dots = svg.matches("<circle").count();
            assert_eq!(dots, 8, "{sigma}");
            assert!(svg.contains("8 points, RMS"));
            assert!(!svg.contains("NaN"));
            // σ bars are blue paths; without σ there are none.
            let bars = svg.matches("stroke=\"#0072B2\"").count();
            assert_eq!(bars > 0, sigma, "σ bars drawn iff σ given");
        }
    }

    #[test]
    fn a_round_off_zero_tick_reads_0() {
        assert_eq!(round_off_zero(5.551115123125783e-17, 0.6), "0");
        assert_eq!(round_off_zero(-0.1, 0.6), "-0.100");
        // An exact fit's span (1e-9°) keeps its own small ticks.
        assert_ne!(round_off_zero(5e-10, 2e-9), "0");
    }

    #[test]
    fn ranges_cover_the_bars_and_never_collapse() {
        let r = sample(true);
        let ((v0, v1), (lo, hi)) = r.ranges();
        assert!(v0 <= 1.0 && v1 >= 8.0);
        assert_eq!(lo, -hi);
        let reach = r.r_deg.iter().map(|x| x.abs() + 0.2).fold(0.0, f64::max);
        assert!(hi >= reach);
        // An exact fit: residuals at rounding level, a finite span.
        let exact = Residuals {
            r_deg: vec![0.0; 8],
            sigma_deg: vec![None; 8],
            rms_deg: 0.0,
            ..r.clone()
        };
        let (_, (lo, hi)) = exact.ranges();
        assert!(hi > 0.0 && lo < 0.0 && hi.is_finite());
        let svg = super::super::test_util::svg(400, 240, |a| {
            draw_with(a, &exact, Scale::ONE).unwrap();
        });
        assert!(!svg.contains("NaN"));
        // Non-finite input (never produced by the fit) is skipped, not drawn.
        let bad = Residuals {
            r_deg: vec![f64::NAN; 8],
            ..r
        };
        let svg = super::super::test_util::svg(400, 240, |a| {
            draw_with(a, &bad, Scale::ONE).unwrap();
        });
        assert!(!svg.contains("NaN") && svg.matches("<circle").count() == 0);
    }
}
