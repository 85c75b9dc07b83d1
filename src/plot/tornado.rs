//! The tornado chart: ∂ln θ/∂ln p for every parameter in use at the
//! current state (from [`Model::sensitivities`], the implicit function
//! theorem dθ/dp = −U_θp/U_θθ), one signed horizontal bar per key, sorted
//! by magnitude, largest at the top. A bar of +1 means θ rises 1 % per
//! 1 % rise of the parameter; right (blue) raises θ, left (vermillion)
//! lowers it.
//!
//! [`Model::sensitivities`]: crate::model::Model::sensitivities

use plotters::coord::Shift;
use plotters::prelude::*;

use super::format::sig;
use super::layout::{text_height, text_width};
use super::palette::{BLUE, VERMILLION};
use super::{nice_ceil, tick, DrawResult, Scale, FONT, GRID, INK};
use crate::design::sensitivity::Sensitivity;

/// One bar: a parameter's key and ∂ln θ/∂ln p.
#[derive(Clone, Debug, PartialEq)]
pub struct Bar {
    pub key: &'static str,
    pub relative: f64,
}

/// What the chart shows: the bars, largest |∂ln θ/∂ln p| first.
#[derive(Clone, Debug, PartialEq)]
pub struct Tornado {
    pub bars: Vec<Bar>,
}

impl Tornado {
    /// The bars of `sens`, sorted by magnitude (largest first; equal
    /// magnitudes keep the schema's order). Non-finite values are left out.
    pub fn new(sens: &[Sensitivity]) -> Self {
        let mut bars: Vec<Bar> = sens
            .iter()
            .filter(|s| s.relative.is_finite())
            .map(|s| Bar {
                key: s.key,
                relative: s.relative,
            })
            .collect();
        // A stable sort: ties stay in schema order.
        crate::numerics::order::sort_by(&mut bars, |a, b| {
            b.relative.abs().total_cmp(&a.relative.abs())
        });
        Tornado { bars }
    }

    /// The half-width of the x axis: the largest magnitude with 30 %
    /// room for its value text, rounded up to a nice number (1 when every
    /// bar is zero).
    pub fn half_range(&self) -> f64 {
        let m = self
            .bars
            .iter()
            .map(|b| b.relative.abs())
            .fold(0.0, f64::max);
        if m > 0.0 {
            nice_ceil(1.3 * m)
        } else {
            1.0
        }
    }
}

/// The text at a bar's end: the value to 3 significant figures, signed.
pub fn value_text(r: f64) -> String {
    if r > 0.0 {
        format!("+{}", sig(r, 3))
    } else if r < 0.0 {
        format!("−{}", sig(-r, 3))
    } else {
        "0".into()
    }
}

/// Chart text size, px at scale 1.
const FONT_PX: f64 = 13.0;

/// Draws the bars with their keys on the left and values at their ends.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    t: &Tornado,
    sc: Scale,
) -> DrawResult<DB> {
    area.fill(&WHITE)?;
    let font_px = sc.font(FONT_PX);
    let font = (FONT, font_px).into_font().color(&INK);
    if t.bars.is_empty() {
        area.draw(&Text::new(
            "No sensitivities: no equilibrium at this voltage".to_string(),
            (sc.i(12), sc.i(12)),
            font,
        ))?;
        return Ok(());
    }
    let widest_key = t
        .bars
        .iter()
        .map(|b| text_width(b.key, font_px))
        .max()
        .unwrap_or(0);
    let n = t.bars.len();
    let m = t.half_range();
    let mut chart = ChartBuilder::on(area)
        .margin_top(sc.u(10))
        .margin_bottom(sc.u(4))
        .margin_left(sc.u(6))
        .margin_right(sc.u(14))
        .x_label_area_size(sc.u(38))
        .y_label_area_size((widest_key + sc.i(12)).max(1) as u32)
        .build_cartesian_2d(-m..m, 0.0..n as f64)?;
    super::record::note_axes(&chart);
    chart
        .configure_mesh()
        .disable_y_mesh()
        .light_line_style(TRANSPARENT)
        .bold_line_style(GRID)
        .axis_style(INK)
        .x_labels(5)
        .y_labels(0)
        .x_label_formatter(&|v| tick(*v))
        .label_style(font.clone())
        .axis_desc_style(font.clone())
        .x_desc("∂ln θ / ∂ln p")
        .draw()?;
    let (xr, _) = chart.plotting_area().get_pixel_range();
    let row_px = |i: usize| {
        // Row i from the top: the bar fills the middle 60 % of its slot.
        let top = (n - i) as f64;
        (top - 0.2, top - 0.8)
    };
    // The zero line.
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(0.0, 0.0), (0.0, n as f64)],
        INK.stroke_width(sc.u(1)),
    )))?;
    let lh = text_height(font_px);
    for (i, b) in t.bars.iter().enumerate() {
        let (y_hi, y_lo) = row_px(i);
        let colour = if b.relative >= 0.0 { BLUE } else { VERMILLION };
        chart.draw_series(std::iter::once(Rectangle::new(
            [(0.0, y_hi), (b.relative.clamp(-m, m), y_lo)],
            colour.filled(),
        )))?;
        let (_, y_mid) = chart.backend_coord(&(0.0, 0.5 * (y_hi + y_lo)));
        let ty = y_mid - lh / 2 + sc.i(1);
        // The key, right-aligned left of the plotting area.
        area.draw(&Text::new(
            b.key.to_string(),
            (xr.start - sc.i(8) - text_width(b.key, font_px), ty),
            font.clone(),
        ))?;
        // The value beyond the bar's end, or inside it where it would
        // leave the plot.
        let (x_end, _) = chart.backend_coord(&(b.relative.clamp(-m, m), y_mid as f64));
        let text = value_text(b.relative);
        let w = text_width(&text, font_px);
        let x = if b.relative >= 0.0 {
            if x_end + sc.i(4) + w <= xr.end {
                x_end + sc.i(4)
            } else {
                x_end - sc.i(4) - w
            }
        } else if x_end - sc.i(4) - w >= xr.start {
            x_end - sc.i(4) - w
        } else {
            x_end + sc.i(4)
        };
        area.draw(&Text::new(text, (x, ty), font.clone()))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Params;
    use crate::model::Scene;

    /// Whether the SVG has a text element reading exactly `t`.
    fn has_text(svg: &str, t: &str) -> bool {
        svg.contains(&format!(">{t}</text>")) || svg.contains(&format!(">\n{t}\n</text>"))
    }

    fn table2_tornado() -> Tornado {
        let p = Params::default();
        let m = p.model(Scene::SI).unwrap();
        let theta = m.solve(5.0, &Default::default()).state().unwrap().theta_rad;
        Tornado::new(&m.sensitivities(&p, 5.0, theta))
    }

    #[test]
    fn bars_are_sorted_by_magnitude_and_keep_their_sign() {
        let t = table2_tornado();
        let mags: Vec<f64> = t.bars.iter().map(|b| b.relative.abs()).collect();
        assert!(mags.windows(2).all(|w| w[0] >= w[1]), "{mags:?}");
        // docs/cli.md (`dea sensitivity` at Table 2, 5 kV): V +2.07, h_a0 −2.01.
        assert_eq!(t.bars[0].key, "V");
        assert_eq!(t.bars[1].key, "h_a0");
        assert!(t.bars[0].relative > 2.0 && t.bars[1].relative < -2.0);
        assert_eq!(t.half_range(), 3.0);
        assert_eq!(value_text(-2.0123), "−2.01");
        assert_eq!(value_text(1.04), "+1.04");
    }

    #[test]
    fn svg_has_a_labelled_bar_per_key_in_both_colours() {
        let t = table2_tornado();
        let svg = crate::plot::test_util::svg(560, 360, |a| draw(a, &t, Scale::ONE).unwrap());
        for b in &t.bars {
            assert!(has_text(&svg, b.key), "label {}", b.key);
            assert!(svg.contains(&value_text(b.relative)), "value of {}", b.key);
        }
        let blue = format!(
            "opacity=\"1\" fill=\"{}\"",
            crate::plot::css_hex(BLUE).to_uppercase()
        );
        let red = format!(
            "opacity=\"1\" fill=\"{}\"",
            crate::plot::css_hex(VERMILLION).to_uppercase()
        );
        let count = |s: &str| svg.matches(s).count();
        let pos = t.bars.iter().filter(|b| b.relative >= 0.0).count();
        let neg = t.bars.len() - pos;
        assert_eq!((count(&blue), count(&red)), (pos, neg), "one bar per key");
        assert!(!svg.contains("NaN"));
    }

    #[test]
    fn no_bars_draws_a_message() {
        let svg = crate::plot::test_util::svg(400, 200, |a| {
            draw(a, &Tornado { bars: vec![] }, Scale::ONE).unwrap()
        });
        assert!(svg.contains("No sensitivities"));
    }
}
