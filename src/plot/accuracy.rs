//! The accuracy-vs-time chart: for every solver method, one point per
//! tolerance at (measured time per solve, relative error against the
//! double-double reference), both on log axes.
//!
//! The page measures the times (this module has no clock) and hands them
//! in; this module only lays out and draws. An error of exactly 0 (the
//! solver landed on the reference's f64) cannot be drawn on a log axis: it
//! is drawn at [`ERROR_FLOOR`], hollow, on a labelled line, never at
//! log(0). Two guides show what f64 allows: ε (2.2e-16, the best any
//! method can do) and √ε (1.5e-8, golden's floor: it compares energies,
//! which near a minimum change by u″δ²/2 and so stop resolving θ there).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::RGBColor;

use super::{palette, Scale, FONT, GRID, INK};
use crate::numerics::solver::Method;

/// Where an exact (zero) error is drawn.
pub const ERROR_FLOOR: f64 = 1e-17;

/// Machine epsilon and its square root (the guides).
const EPS: f64 = f64::EPSILON;

/// One measured point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    pub method: Method,
    pub tol: f64,
    /// Median time per solve, µs.
    pub micros: f64,
    /// |θ − θ_ref| / θ_ref (may be exactly 0).
    pub rel_error: f64,
}

impl Point {
    /// The error as drawn: never below the floor.
    pub fn plotted_error(&self) -> f64 {
        self.rel_error.max(ERROR_FLOOR)
    }

    /// Whether the point sits on the floor (an exact answer, or one below it).
    pub fn on_floor(&self) -> bool {
        self.rel_error < ERROR_FLOOR
    }
}

/// What the chart shows.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AccuracyChart {
    /// The table: every method × tolerance that has an equilibrium and a time.
    pub points: Vec<Point>,
    /// The current setting (marked with a ring; it may be off the table's
    /// tolerances, e.g. a link's 3e-8).
    pub current: Option<Point>,
    /// The reference's own time per solve, µs (a vertical guide).
    pub reference_micros: Option<f64>,
}

/// A method's colour (Okabe–Ito).
pub fn colour(m: Method) -> RGBColor {
    match m {
        Method::Newton => palette::BLUE,
        Method::Brent => palette::BLUISH_GREEN,
        Method::Secant => palette::REDDISH_PURPLE,
        Method::Bisection => palette::VERMILLION,
        Method::Golden => palette::ORANGE,
    }
}

/// Where each drawn point went (index into `points`, device px).
pub type Hits = Vec<(usize, (i32, i32))>;

/// Decade ranges holding every value of `xs`, with half a decade of room.
fn log_range(xs: impl Iterator<Item = f64>, default: (f64, f64)) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for x in xs.filter(|x| x.is_finite() && *x > 0.0) {
        lo = lo.min(x);
        hi = hi.max(x);
    }
    if !(lo.is_finite() && hi > 0.0) {
        return default;
    }
    let lo = 10f64.powf((lo.log10() - 0.3).floor());
    let hi = 10f64.powf((hi.log10() + 0.3).ceil());
    (lo, hi.max(lo * 10.0))
}

/// A decade tick label: "1e-8", "10", "0.1".
fn decade(v: f64) -> String {
    let e = v.log10().round() as i32;
    match e {
        -2..=3 => super::tick(10f64.powi(e)),
        _ => format!("1e{e}"),
    }
}

/// The axis ranges: (time µs, error).
pub fn ranges(c: &AccuracyChart) -> ((f64, f64), (f64, f64)) {
    let t = log_range(
        c.points
            .iter()
            .chain(c.current.iter())
            .map(|p| p.micros)
            .chain(c.reference_micros),
        (0.1, 100.0),
    );
    let top = log_range(
        c.points
            .iter()
            .chain(c.current.iter())
            .map(|p| p.plotted_error()),
        (1e-17, 1.0),
    )
    .1;
    (t, (ERROR_FLOOR / 10.0, top.max(1e-1)))
}

/// Draws the chart and returns where each point went, for hit-testing a
/// click (device px).
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    c: &AccuracyChart,
    sc: Scale,
) -> Result<Hits, DrawingAreaErrorKind<DB::ErrorType>> {
    area.fill(&WHITE)?;
    let ((t0, t1), (e0, e1)) = ranges(c);
    let font = (FONT, sc.font(12.0)).into_font().color(&INK);
    let small = (FONT, sc.font(11.0)).into_font().color(&INK.mix(0.75));
    // The widest decade label ("1e-17") and the title beside it: at 50 px
    // the ticks were printed over the title (issue 20 #11).
    let widest = (e0.log10().floor() as i32..=e1.log10().ceil() as i32)
        .map(|e| decade(10f64.powi(e)))
        .max_by_key(|t| t.chars().count())
        .unwrap_or_default();
    let y_w = super::layout::text_width(&widest, 12.0) + 6 + super::layout::text_height(12.0) + 10;
    let mut chart = ChartBuilder::on(area)
        .margin(sc.u(8))
        .margin_right(sc.u(14))
        .x_label_area_size(sc.u(34))
        .y_label_area_size(sc.u(y_w.max(50) as u32))
        .build_cartesian_2d((t0..t1).log_scale(), (e0..e1).log_scale())?;
    super::record::note_axes(&chart);
    chart
        .configure_mesh()
        .light_line_style(WHITE)
        .bold_line_style(GRID)
        .axis_style(INK)
        .label_style(font.clone())
        .axis_desc_style(font.clone())
        .x_desc("time per solve (µs)")
        .y_desc("|θ − θref| / θref")
        .x_label_formatter(&|v| decade(*v))
        .y_label_formatter(&|v| decade(*v))
        .x_labels(5)
        .y_labels(8)
        .draw()?;
    // Guides: ε, √ε and the floor; the reference's own cost.
    let dashed = INK.mix(0.35).stroke_width(sc.u(1));
    for (y, label, style) in [
        (EPS, "ε", dashed),
        (EPS.sqrt(), "√ε (golden's floor)", dashed),
        (ERROR_FLOOR, "0 (exact)", INK.mix(0.2).stroke_width(sc.u(1))),
    ] {
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(t0, y), (t1, y)],
            style,
        )))?;
        let (x, py) = chart.backend_coord(&(t0, y));
        area.draw(&Text::new(
            label.to_string(),
            (x + sc.i(4), py - sc.i(13)),
            small.clone(),
        ))?;
    }
    if let Some(r) = c.reference_micros.filter(|r| *r > 0.0) {
        let style = INK.mix(0.5).stroke_width(sc.u(1));
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(r, e0), (r, e1)],
            style,
        )))?;
        let (x, y) = chart.backend_coord(&(r, e1));
        area.draw(&Text::new(
            "reference".to_string(),
            (x - sc.i(58), y + sc.i(3)),
            small.clone(),
        ))?;
    }
    let mut hits = Hits::new();
    for m in Method::ALL {
        let mut pts: Vec<(usize, &Point)> = c
            .points
            .iter()
            .enumerate()
            .filter(|(_, p)| p.method == m)
            .collect();
        crate::numerics::order::sort_by(&mut pts, |a, b| b.1.tol.total_cmp(&a.1.tol));
        let col = colour(m);
        chart.draw_series(std::iter::once(PathElement::new(
            pts.iter()
                .map(|(_, p)| (p.micros, p.plotted_error()))
                .collect::<Vec<_>>(),
            col.mix(0.7).stroke_width(sc.u(1)),
        )))?;
        for (i, p) in pts {
            let at = (p.micros, p.plotted_error());
            let style = if p.on_floor() {
                col.stroke_width(sc.u(2))
            } else {
                col.filled()
            };
            chart.draw_series(std::iter::once(Circle::new(at, sc.u(4), style)))?;
            hits.push((i, chart.backend_coord(&at)));
        }
    }
    if let Some(p) = c.current {
        let at = (p.micros, p.plotted_error());
        chart.draw_series(std::iter::once(Circle::new(
            at,
            sc.u(8),
            INK.stroke_width(sc.u(2)),
        )))?;
    }
    Ok(hits)
}

/// The point nearest `at` (device px) within `radius` px.
pub fn nearest(hits: &Hits, at: (i32, i32), radius: i32) -> Option<usize> {
    hits.iter()
        .map(|(i, (x, y))| (*i, i64::from(x - at.0).pow(2) + i64::from(y - at.1).pow(2)))
        .filter(|(_, d)| *d <= i64::from(radius).pow(2))
        .min_by_key(|(_, d)| *d)
        .map(|(i, _)| i)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::test_util::svg;

    fn chart() -> AccuracyChart {
        let mut points = Vec::new();
        for (k, m) in Method::ALL.into_iter().enumerate() {
            for (j, tol) in crate::analysis::accuracy::TOLS.into_iter().enumerate() {
                points.push(Point {
                    method: m,
                    tol,
                    micros: 1.0 + k as f64 + 0.3 * j as f64,
                    rel_error: if j == 6 { 0.0 } else { tol * 0.1 },
                });
            }
        }
        AccuracyChart {
            current: Some(points[3]),
            points,
            reference_micros: Some(40.0),
        }
    }

    #[test]
    fn zero_errors_are_drawn_at_the_floor_never_at_log_zero() {
        let c = chart();
        let mut hits = Hits::new();
        let out = svg(400, 300, |a| hits = draw(a, &c, Scale::ONE).unwrap());
        assert_eq!(hits.len(), 35);
        assert!(!out.contains("NaN") && !out.contains("inf"));
        assert!(out.contains("0 (exact)") && out.contains("golden"));
        let ((_, _), (e0, _)) = ranges(&c);
        assert!(e0 > 0.0 && e0 < ERROR_FLOOR);
        // Exact points all lie on one pixel row, inside the plot.
        let floor: Vec<i32> = hits
            .iter()
            .filter(|(i, _)| c.points[*i].on_floor())
            .map(|h| h.1 .1)
            .collect();
        assert_eq!(floor.len(), 5);
        assert!(floor.iter().all(|y| *y == floor[0] && *y > 0 && *y < 300));
    }

    #[test]
    fn a_click_finds_the_nearest_point() {
        let c = chart();
        let mut hits = Hits::new();
        svg(400, 300, |a| hits = draw(a, &c, Scale::ONE).unwrap());
        let (i, (x, y)) = hits[10];
        assert_eq!(nearest(&hits, (x + 2, y - 1), 10), Some(i));
        assert_eq!(nearest(&hits, (-100, -100), 10), None);
    }

    #[test]
    fn empty_chart_draws() {
        let out = svg(300, 200, |a| {
            draw(a, &AccuracyChart::default(), Scale::ONE).unwrap();
        });
        assert!(!out.contains("NaN"));
        assert_eq!(decade(1e-8), "1e-8");
        assert_eq!(decade(10.0), "10");
    }
}
