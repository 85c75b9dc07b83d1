//! The design map: one output over a grid of two parameters as a heatmap
//! with contour lines and a colour legend, the current design marked, the
//! boundary lines (pull-in = V, breakdown = V, traced by continuation in
//! [`crate::design::boundary`]) and an optimiser's path drawn on top.
//!
//! The grid may be partly computed (the page fills it row by row): rows
//! not yet computed are left blank. A cell without a value (no
//! equilibrium, no limit) is grey. Colours are a viridis ramp (perceptually
//! uniform, readable in grey and with colour-vision deficiencies),
//! quantised to [`LEVELS`] steps so that runs of equal colour in a row are
//! drawn as one rectangle (a 100 × 100 map is then ~2000 rectangles, not
//! 10 000). Contours: marching squares on the cell centres at the legend's
//! ticks. Values that are all positive and span at least [`LOG_SPAN`]
//! (θ over thin and thick layers: 2°–600°) are coloured on a log scale,
//! with 1–2–5 ticks and contours, so the low end is not one colour.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::RGBColor;

use super::{palette, tick, DrawResult, Scale, FONT, INK};

/// Colour steps of the ramp.
pub const LEVELS: usize = 48;

/// Ratio max/min of all-positive values from which the colours are on a
/// log scale.
pub const LOG_SPAN: f64 = 30.0;

/// How values map to the ramp: linear or logarithmic over (lo, hi).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColourScale {
    pub lo: f64,
    pub hi: f64,
    pub log: bool,
}

impl ColourScale {
    /// The scale for a value range: log when lo > 0 and hi/lo ≥ [`LOG_SPAN`].
    pub fn of((lo, hi): (f64, f64)) -> Self {
        let log = lo > 0.0 && hi / lo >= LOG_SPAN && hi.is_finite();
        Self { lo, hi, log }
    }

    /// Position of v on the ramp, in [0, 1].
    pub fn unit(&self, v: f64) -> f64 {
        let u = if self.log {
            (v / self.lo).ln() / (self.hi / self.lo).ln()
        } else {
            (v - self.lo) / (self.hi - self.lo)
        };
        if u.is_finite() {
            u.clamp(0.0, 1.0)
        } else {
            0.0
        }
    }

    /// Contour levels (and the legend's inner ticks).
    pub fn levels(&self) -> Vec<f64> {
        if self.log {
            log_levels((self.lo, self.hi))
        } else {
            contour_levels((self.lo, self.hi))
        }
    }
}

/// What the map shows.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MapChart {
    /// Axis titles with units, and the output's.
    pub x_label: String,
    pub y_label: String,
    pub out_label: String,
    /// Grid values per axis: n values from `.0` to `.1`, both included.
    pub x: (f64, f64),
    pub y: (f64, f64),
    pub nx: usize,
    pub ny: usize,
    /// Computed rows, row-major (y outer): `values.len()` is a multiple
    /// of `nx`. None: no value (no equilibrium / no limit / invalid).
    pub values: Vec<Option<f64>>,
    /// The current design (x, y).
    pub current: Option<(f64, f64)>,
    /// Boundary lines, each a polyline in (x, y).
    pub pull_in: Vec<Vec<(f64, f64)>>,
    pub breakdown: Vec<Vec<(f64, f64)>>,
    /// An optimiser's path (x, y), start first, and its end.
    pub path: Vec<(f64, f64)>,
    /// Where the design and the optimum (the path's end) lie against the
    /// map, per axis −1 (below), 0 (on) or +1 (above), as the model says
    /// ([`crate::design::map::place`]). A point off the map is drawn as an
    /// arrow at the edge pointing to it, never as a ring on the edge.
    pub current_side: (i32, i32),
    pub optimum_side: (i32, i32),
}

impl MapChart {
    /// The value range of the computed cells (min, max), if any.
    pub fn range(&self) -> Option<(f64, f64)> {
        let mut it = self.values.iter().flatten().filter(|v| v.is_finite());
        let first = *it.next()?;
        let (lo, hi) = it.fold((first, first), |(a, b), &v| (a.min(v), b.max(v)));
        Some(if hi > lo {
            (lo, hi)
        } else {
            (lo - 0.5, hi + 0.5)
        })
    }

    /// Grid value i of an axis.
    fn at(r: (f64, f64), n: usize, i: usize) -> f64 {
        if n <= 1 {
            r.0
        } else {
            r.0 + (r.1 - r.0) * (i as f64 / (n - 1) as f64)
        }
    }

    /// Half a cell, per axis.
    fn half(r: (f64, f64), n: usize) -> f64 {
        if n <= 1 {
            (r.1 - r.0).abs().max(r.0.abs() * 0.1).max(1e-9) * 0.5
        } else {
            0.5 * (r.1 - r.0) / (n - 1) as f64
        }
    }

    /// The plotted ranges: the grid plus half a cell each side.
    pub fn extent(&self) -> ((f64, f64), (f64, f64)) {
        let (hx, hy) = (Self::half(self.x, self.nx), Self::half(self.y, self.ny));
        (
            (self.x.0 - hx, self.x.1 + hx),
            (self.y.0 - hy, self.y.1 + hy),
        )
    }
}

/// Viridis at nine stops (matplotlib's table, every 32nd entry).
const VIRIDIS: [(u8, u8, u8); 9] = [
    (68, 1, 84),
    (71, 44, 122),
    (59, 81, 139),
    (44, 113, 142),
    (33, 144, 141),
    (39, 173, 129),
    (92, 200, 99),
    (170, 220, 50),
    (253, 231, 37),
];

/// The ramp's colour at u in [0, 1].
pub fn ramp(u: f64) -> RGBColor {
    let u = if u.is_finite() {
        u.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let f = u * (VIRIDIS.len() - 1) as f64;
    let i = (f.floor() as usize).min(VIRIDIS.len() - 2);
    let t = f - i as f64;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    let mix = |a: u8, b: u8| (f64::from(a) + t * (f64::from(b) - f64::from(a))).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// A contour level's label: 3 significant figures without trailing zeros
/// ("50", "2.5", "0.005", "2×10⁻⁴").
pub fn level_label(v: f64) -> String {
    let s = super::format::sig(v, 3);
    let (mantissa, rest) = match s.find('×') {
        Some(i) => s.split_at(i),
        None => (s.as_str(), ""),
    };
    if !mantissa.contains('.') {
        return s;
    }
    format!(
        "{}{rest}",
        mantissa.trim_end_matches('0').trim_end_matches('.')
    )
}

/// The quantised colour step of v on `scale`.
fn level(v: f64, scale: &ColourScale) -> usize {
    ((scale.unit(v) * LEVELS as f64) as usize).min(LEVELS - 1)
}

/// Round levels strictly inside `range` on a log scale (lo > 0): 1–2–5 per
/// decade, or 1 per decade (then every other decade) when that gives more
/// than 8.
pub fn log_levels((lo, hi): (f64, f64)) -> Vec<f64> {
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return Vec::new();
    }
    let (d0, d1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let within = |mults: &[f64], every: i32| -> Vec<f64> {
        let mut out = Vec::new();
        for d in (d0..=d1).filter(|d| (d - d0) % every == 0) {
            for &m in mults {
                // Decimal text → f64, so 0.2 is the f64 nearest 0.2.
                let v: f64 = format!("{m}e{d}").parse().unwrap_or(f64::NAN);
                if v > lo && v < hi {
                    out.push(v);
                }
            }
        }
        out
    };
    for (mults, every) in [(&[1.0, 2.0, 5.0][..], 1), (&[1.0][..], 1), (&[1.0][..], 2)] {
        let out = within(mults, every);
        if out.len() <= 8 {
            return out;
        }
    }
    within(&[1.0], (d1 - d0) / 8 + 1)
}

/// Nice contour levels inside `range`: 4–8 round values.
pub fn contour_levels((lo, hi): (f64, f64)) -> Vec<f64> {
    let span = hi - lo;
    if !(span > 0.0 && span.is_finite()) {
        return Vec::new();
    }
    let raw = span / 6.0;
    let p = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .map(|m| m * p)
        .find(|s| span / s <= 8.0)
        .unwrap_or(10.0 * p);
    let mut out = Vec::new();
    let mut v = (lo / step).ceil() * step;
    while v <= hi && out.len() < 12 {
        if v > lo {
            out.push(v);
        }
        v += step;
    }
    out
}

/// Marching squares: segments of the contour `c` over the computed rows.
pub fn contour(m: &MapChart, c: f64) -> Vec<((f64, f64), (f64, f64))> {
    let rows = m.values.len() / m.nx.max(1);
    let mut out = Vec::new();
    if m.nx < 2 || rows < 2 {
        return out;
    }
    let val = |i: usize, j: usize| m.values[j * m.nx + i];
    let xy = |i: f64, j: f64| {
        let x = m.x.0 + (m.x.1 - m.x.0) * i / (m.nx - 1) as f64;
        let y = m.y.0 + (m.y.1 - m.y.0) * j / (m.ny.max(2) - 1) as f64;
        (x, y)
    };
    for j in 0..rows - 1 {
        for i in 0..m.nx - 1 {
            let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let v: Vec<f64> = corners.iter().filter_map(|&(a, b)| val(a, b)).collect();
            if v.len() < 4 {
                continue;
            }
            // Crossings on the four edges, in order.
            let mut pts = Vec::new();
            for k in 0..4 {
                let (a, b) = (v[k], v[(k + 1) % 4]);
                if (a < c) != (b < c) {
                    let t = (c - a) / (b - a);
                    let (p, q) = (corners[k], corners[(k + 1) % 4]);
                    pts.push(xy(
                        p.0 as f64 + t * (q.0 as f64 - p.0 as f64),
                        p.1 as f64 + t * (q.1 as f64 - p.1 as f64),
                    ));
                }
            }
            match pts.len() {
                2 => out.push((pts[0], pts[1])),
                4 => {
                    out.push((pts[0], pts[1]));
                    out.push((pts[2], pts[3]));
                }
                _ => {}
            }
        }
    }
    out
}

/// Where the plotting area went (device px) and its value ranges, to map
/// a click back to a cell.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MapHits {
    /// Left, top, right, bottom, device px.
    pub plot: (i32, i32, i32, i32),
    /// Where the design's ring (or its edge arrow's tip) and the optimum's
    /// marker went, device px.
    pub current: Option<(i32, i32)>,
    pub optimum: Option<(i32, i32)>,
    /// The colour bar: left, top, right, bottom, device px, and its scale.
    pub bar: (i32, i32, i32, i32),
    pub scale: Option<ColourScale>,
}

impl MapHits {
    /// The grid cell (i, j) under device pixel `at`, if inside the plot.
    pub fn cell(&self, m: &MapChart, at: (i32, i32)) -> Option<(usize, usize)> {
        let (l, t, r, b) = self.plot;
        if at.0 < l || at.0 > r || at.1 < t || at.1 > b || r <= l || b <= t {
            return None;
        }
        let fx = f64::from(at.0 - l) / f64::from(r - l);
        let fy = f64::from(b - at.1) / f64::from(b - t);
        let pick = |f: f64, n: usize| ((f * n as f64) as usize).min(n.saturating_sub(1));
        Some((pick(fx, m.nx), pick(fy, m.ny)))
    }

    /// The parameter values (x, y) of cell (i, j).
    pub fn values(m: &MapChart, (i, j): (usize, usize)) -> (f64, f64) {
        (MapChart::at(m.x, m.nx, i), MapChart::at(m.y, m.ny, j))
    }
}

/// Pull-in line colour (with a white casing), breakdown (white, black
/// casing), path (black).
pub const PULL_IN: RGBColor = palette::VERMILLION;
pub const BREAKDOWN: RGBColor = WHITE;

/// Draws the map; returns where the plot went.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    m: &MapChart,
    sc: Scale,
) -> Result<MapHits, DrawingAreaErrorKind<DB::ErrorType>> {
    area.fill(&WHITE)?;
    let font = (FONT, sc.font(12.0)).into_font().color(&INK);
    let small = (FONT, sc.font(11.0)).into_font().color(&INK);
    let ((x0, x1), (y0, y1)) = m.extent();
    let (w, _) = area.dim_in_pixel();
    let bar_w = sc.i(70);
    let (main, side) = area.split_horizontally(w as i32 - bar_w);
    let mut chart = ChartBuilder::on(&main)
        .margin(sc.u(8))
        .x_label_area_size(sc.u(36))
        .y_label_area_size(sc.u(52))
        .build_cartesian_2d(x0..x1, y0..y1)?;
    super::record::note_axes(&chart);
    chart
        .configure_mesh()
        .disable_mesh()
        .axis_style(INK)
        .label_style(font.clone())
        .axis_desc_style(font.clone())
        .x_desc(m.x_label.clone())
        .y_desc(m.y_label.clone())
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .x_labels(6)
        .y_labels(6)
        .draw()?;
    let range = m.range();
    let scale = range.map(ColourScale::of);
    let (hx, hy) = (MapChart::half(m.x, m.nx), MapChart::half(m.y, m.ny));
    let rows = m.values.len() / m.nx.max(1);
    // Cells: runs of equal colour in a row as one rectangle.
    for j in 0..rows {
        let y = MapChart::at(m.y, m.ny, j);
        let mut i = 0;
        while i < m.nx {
            let key = |v: Option<f64>| match (v, &scale) {
                (Some(v), Some(sc)) if v.is_finite() => Some(level(v, sc)),
                _ => None,
            };
            let k = key(m.values[j * m.nx + i]);
            let mut e = i + 1;
            while e < m.nx && key(m.values[j * m.nx + e]) == k {
                e += 1;
            }
            let colour = match k {
                Some(l) => ramp((l as f64 + 0.5) / LEVELS as f64),
                None => RGBColor(0xc8, 0xc8, 0xcc),
            };
            let (xa, xb) = (
                MapChart::at(m.x, m.nx, i) - hx,
                MapChart::at(m.x, m.nx, e - 1) + hx,
            );
            chart.draw_series(std::iter::once(Rectangle::new(
                [(xa, y - hy), (xb, y + hy)],
                colour.filled(),
            )))?;
            i = e;
        }
    }
    // Contours at the legend's levels.
    let levels = scale.map(|sc| sc.levels()).unwrap_or_default();
    for &c in &levels {
        let segs = contour(m, c);
        chart
            .draw_series(segs.into_iter().map(|(a, b)| {
                PathElement::new(vec![a, b], WHITE.mix(0.55).stroke_width(sc.u(1)))
            }))?;
    }
    // Boundary lines, cased so they read on any colour.
    let lines = |chart: &mut ChartContext<'_, DB, _>,
                 polys: &[Vec<(f64, f64)>],
                 fill: RGBColor,
                 casing: RGBColor|
     -> DrawResult<DB> {
        for p in polys.iter().filter(|p| p.len() >= 2) {
            chart.draw_series(std::iter::once(PathElement::new(
                p.clone(),
                casing.stroke_width(sc.u(5)),
            )))?;
            chart.draw_series(std::iter::once(PathElement::new(
                p.clone(),
                fill.stroke_width(sc.u(2)),
            )))?;
        }
        Ok(())
    };
    lines(&mut chart, &m.pull_in, PULL_IN, WHITE)?;
    lines(&mut chart, &m.breakdown, BREAKDOWN, palette::BLACK)?;
    // The optimiser's path.
    if m.path.len() >= 2 {
        chart.draw_series(std::iter::once(PathElement::new(
            m.path.clone(),
            WHITE.stroke_width(sc.u(4)),
        )))?;
        chart.draw_series(std::iter::once(PathElement::new(
            m.path.clone(),
            palette::BLACK.stroke_width(sc.u(2)),
        )))?;
        chart.draw_series(
            m.path
                .iter()
                .map(|&p| Circle::new(p, sc.u(2), palette::BLACK.filled())),
        )?;
    }
    let (l, t) = chart.backend_coord(&(x0, y1));
    let (r, b) = chart.backend_coord(&(x1, y0));
    // A point off the map: an arrow whose tip is at the plot's edge (its
    // corner when both are off), pointing to where the point is.
    let edge_arrow = |p: (f64, f64), side: (i32, i32), fill: RGBColor| -> DrawResult<DB> {
        let at = |v: f64, s: i32, lo: f64, hi: f64| match s {
            -1 => lo,
            1 => hi,
            _ => v.clamp(lo, hi),
        };
        // The plot is linear in both axes: value → device px.
        let px = f64::from(l) + (at(p.0, side.0, x0, x1) - x0) / (x1 - x0) * f64::from(r - l);
        let py = f64::from(b) - (at(p.1, side.1, y0, y1) - y0) / (y1 - y0) * f64::from(b - t);
        let inset = sc.i(2);
        let tip = (
            f64::from(match side.0 {
                -1 => l + inset,
                1 => r - inset,
                _ => px.round() as i32,
            }),
            f64::from(match side.1 {
                -1 => b - inset,
                1 => t + inset,
                _ => py.round() as i32,
            }),
        );
        let (dx, dy) = (f64::from(side.0), -f64::from(side.1));
        let norm = (dx * dx + dy * dy).sqrt().max(1.0);
        let (dx, dy) = (dx / norm, dy / norm);
        let (len, half) = (f64::from(sc.i(16)), f64::from(sc.i(8)));
        let base = (tip.0 - dx * len, tip.1 - dy * len);
        let pt = |x: f64, y: f64| (x.round() as i32, y.round() as i32);
        let tri = vec![
            pt(tip.0, tip.1),
            pt(base.0 - dy * half, base.1 + dx * half),
            pt(base.0 + dy * half, base.1 - dx * half),
        ];
        let mut closed = tri.clone();
        closed.push(tri[0]);
        area.draw(&Polygon::new(tri, fill.filled()))?;
        area.draw(&PathElement::new(
            closed,
            palette::BLACK.stroke_width(sc.u(2)),
        ))?;
        Ok(())
    };
    let mut optimum_px = None;
    if let Some(&end) = m.path.last() {
        if m.optimum_side == (0, 0) {
            chart.draw_series(std::iter::once(Circle::new(
                end,
                sc.u(6),
                palette::YELLOW.filled(),
            )))?;
            chart.draw_series(std::iter::once(Circle::new(
                end,
                sc.u(6),
                palette::BLACK.stroke_width(sc.u(2)),
            )))?;
            optimum_px = Some(chart.backend_coord(&end));
        } else {
            edge_arrow(end, m.optimum_side, palette::YELLOW)?;
        }
    }
    // The current design: a black ring in a white ring, or an arrow at
    // the edge when it is off the map.
    let mut current_px = None;
    if let Some(c) = m.current {
        if m.current_side == (0, 0) {
            chart.draw_series(std::iter::once(Circle::new(
                c,
                sc.u(7),
                WHITE.stroke_width(sc.u(4)),
            )))?;
            chart.draw_series(std::iter::once(Circle::new(
                c,
                sc.u(7),
                palette::BLACK.stroke_width(sc.u(2)),
            )))?;
            current_px = Some(chart.backend_coord(&c));
        } else {
            edge_arrow(c, m.current_side, WHITE)?;
        }
    }
    // Legend of the lines, top-left.
    let mut rows_l = Vec::new();
    if m.pull_in.iter().any(|p| p.len() >= 2) {
        rows_l.push(("pull-in = V".to_string(), PULL_IN.stroke_width(sc.u(3))));
    }
    if m.breakdown.iter().any(|p| p.len() >= 2) {
        rows_l.push((
            "breakdown = V".to_string(),
            palette::BLACK.stroke_width(sc.u(3)),
        ));
    }
    if m.path.len() >= 2 {
        rows_l.push(("optimiser path".to_string(), INK.stroke_width(sc.u(2))));
    }
    if !rows_l.is_empty() {
        super::legend(area, (l + sc.i(6), t + sc.i(6)), &rows_l, sc)?;
    }
    // The colour bar, right.
    let (_, sh) = side.dim_in_pixel();
    let (bx0, bx1) = (sc.i(8), sc.i(24));
    // Room above the bar for its title, clear of the top tick's label.
    let (by0, by1) = (t.max(sc.i(24)), b.min(sh as i32 - sc.i(10)));
    let out_label = match scale {
        Some(cs) if cs.log => format!("{}, log", m.out_label),
        _ => m.out_label.clone(),
    };
    side.draw(&Text::new(
        out_label,
        (sc.i(2), (by0 - sc.i(22)).max(0)),
        small.clone(),
    ))?;
    if let (Some(cs), true) = (scale, by1 > by0) {
        let (lo, hi) = (cs.lo, cs.hi);
        let steps = LEVELS as i32;
        for k in 0..steps {
            let ya = by1 - (by1 - by0) * (k + 1) / steps;
            let yb = by1 - (by1 - by0) * k / steps;
            side.draw(&Rectangle::new(
                [(bx0, ya), (bx1, yb)],
                ramp((f64::from(k) + 0.5) / f64::from(steps)).filled(),
            ))?;
        }
        // The ends always (they say the range), then the inner levels
        // that keep a label's height from every tick drawn.
        let ticks: Vec<f64> = [lo, hi].into_iter().chain(levels.iter().copied()).collect();
        let mut drawn: Vec<i32> = Vec::new();
        for v in ticks {
            let y = by1 - (cs.unit(v) * f64::from(by1 - by0)).round() as i32;
            if drawn.iter().any(|&d| (d - y).abs() < sc.i(14)) && drawn.len() >= 2 {
                continue;
            }
            drawn.push(y);
            side.draw(&PathElement::new(
                vec![(bx1, y), (bx1 + sc.i(4), y)],
                INK.stroke_width(sc.u(1)),
            ))?;
            // The ends are data (3 figures: 2.19); the levels round
            // numbers, printed without trailing zeros (50, not 50.0).
            let text = if drawn.len() <= 2 {
                super::format::sig(v, 3)
            } else {
                level_label(v)
            };
            side.draw(&Text::new(
                text,
                (bx1 + sc.i(6), y - sc.i(6)),
                small.clone(),
            ))?;
        }
    }
    let bar_x = w as i32 - bar_w;
    Ok(MapHits {
        plot: (l, t, r, b),
        current: current_px,
        optimum: optimum_px,
        bar: (bar_x + bx0, by0, bar_x + bx1, by1),
        scale,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::test_util::svg;

    fn chart(rows: usize) -> MapChart {
        let (nx, ny) = (20, 10);
        let mut values = Vec::new();
        for j in 0..rows {
            for i in 0..nx {
                values.push(if i == 0 && j == 0 {
                    None
                } else {
                    Some(i as f64 + 2.0 * j as f64)
                });
            }
        }
        MapChart {
            x_label: "h_a0 (mm)".into(),
            y_label: "h_p0 (mm)".into(),
            out_label: "θ (°)".into(),
            x: (0.1, 1.0),
            y: (0.1, 2.0),
            nx,
            ny,
            values,
            current: Some((0.5, 0.5)),
            pull_in: vec![vec![(0.2, 0.1), (0.3, 2.0)]],
            breakdown: vec![vec![(0.4, 0.1), (0.45, 2.0)]],
            path: vec![(0.5, 0.5), (0.6, 0.8), (0.7, 1.0)],
            current_side: (0, 0),
            optimum_side: (0, 0),
        }
    }

    #[test]
    fn draws_cells_contours_lines_and_legend() {
        let mut c = chart(10);
        // Plateaus of 5 equal cells per row: 4 runs a row.
        for (k, v) in c.values.iter_mut().enumerate() {
            if v.is_some() {
                *v = Some(((k % 20) / 5) as f64 + 2.0 * (k / 20) as f64);
            }
        }
        let mut hits = MapHits::default();
        let out = svg(600, 400, |a| hits = draw(a, &c, Scale::ONE).unwrap());
        assert!(!out.contains("NaN") && !out.contains("inf"));
        for s in [
            "h_a0 (mm)",
            "h_p0 (mm)",
            "θ (°)",
            "pull-in = V",
            "breakdown = V",
            "optimiser path",
        ] {
            assert!(out.contains(s), "{s}");
        }
        // Runs of equal colour merge: 10 rows × 4 runs (+1 for the grey
        // cell), the legend's LEVELS steps and a few boxes, not 200 cells.
        let rects = out.matches("<rect").count();
        assert!((41 + LEVELS..41 + LEVELS + 10).contains(&rects), "{rects}");
        // The no-value cell is grey.
        assert!(out.contains("#C8C8CC") || out.contains("#c8c8cc"));
        // A click in the plot maps to a cell and back to values.
        let (l, t, r, b) = hits.plot;
        assert!(l < r && t < b);
        assert_eq!(hits.cell(&c, (l + 1, b - 1)), Some((0, 0)));
        assert_eq!(hits.cell(&c, (r - 1, t + 1)), Some((19, 9)));
        assert_eq!(MapHits::values(&c, (19, 9)), (1.0, 2.0));
        assert_eq!(hits.cell(&c, (l - 5, t)), None);
    }

    #[test]
    fn a_partial_map_draws_only_its_rows() {
        let full = svg(600, 400, |a| {
            draw(a, &chart(10), Scale::ONE).unwrap();
        });
        let part = svg(600, 400, |a| {
            draw(a, &chart(3), Scale::ONE).unwrap();
        });
        assert!(part.matches("<rect").count() < full.matches("<rect").count());
        let empty = svg(600, 400, |a| {
            draw(
                a,
                &MapChart {
                    nx: 5,
                    ny: 5,
                    x: (0.0, 1.0),
                    y: (0.0, 1.0),
                    ..Default::default()
                },
                Scale::ONE,
            )
            .unwrap();
        });
        assert!(!empty.contains("NaN"));
    }

    #[test]
    fn a_point_off_the_map_is_an_edge_arrow_not_a_ring_on_the_edge() {
        // On the map: the ring and the optimum's marker where they are.
        let on = chart(10);
        let mut hits = MapHits::default();
        let svg_on = svg(600, 400, |a| hits = draw(a, &on, Scale::ONE).unwrap());
        let (l, t, r, b) = hits.plot;
        let (cx, cy) = hits.current.expect("a ring");
        assert!(l < cx && cx < r && t < cy && cy < b);
        assert!(hits.optimum.is_some());
        // The design left of the map and the optimum above it: no ring, no
        // marker, two arrows (filled polygons) instead.
        let mut off = chart(10);
        off.current = Some((0.01, 0.5));
        off.current_side = (-1, 0);
        off.optimum_side = (0, 1);
        let svg_off = svg(600, 400, |a| hits = draw(a, &off, Scale::ONE).unwrap());
        assert_eq!((hits.current, hits.optimum), (None, None));
        assert_eq!(
            svg_off.matches("<polygon").count(),
            svg_on.matches("<polygon").count() + 2
        );
        assert!(svg_off.matches("<circle").count() < svg_on.matches("<circle").count());
        // The colour bar is right of the plot.
        assert!(hits.bar.0 > r && hits.bar.3 > hits.bar.1);
    }

    #[test]
    fn contours_cross_where_the_values_do() {
        let c = chart(10);
        // v = i + 2j: the contour v = 10 passes through i = 10 at j = 0.
        let segs = contour(&c, 10.0);
        assert!(!segs.is_empty());
        for (a, b) in &segs {
            for p in [a, b] {
                let i = (p.0 - 0.1) / 0.9 * 19.0;
                let j = (p.1 - 0.1) / 1.9 * 9.0;
                assert!((i + 2.0 * j - 10.0).abs() < 1e-9, "{p:?}");
            }
        }
        assert_eq!(
            contour_levels((0.0, 38.0)),
            vec![5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0]
        );
        assert_eq!(ramp(0.0), RGBColor(68, 1, 84));
        assert_eq!(ramp(1.0), RGBColor(253, 231, 37));
    }

    #[test]
    fn wide_positive_ranges_are_coloured_on_a_log_scale() {
        // θ over thin and thick layers (the page's default h_a0 × h_p0 map
        // in the limits scene spans 2.19°–625°): log.
        let cs = ColourScale::of((2.19, 625.0));
        assert!(cs.log);
        assert_eq!(cs.unit(2.19), 0.0);
        assert_eq!(cs.unit(625.0), 1.0);
        // The geometric mean is mid-ramp (to rounding of ln: 1e-15).
        assert!((cs.unit((2.19f64 * 625.0).sqrt()) - 0.5).abs() < 1e-15);
        assert_eq!(
            cs.levels(),
            vec![5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0]
        );
        // Narrow, or reaching zero or below: linear, as before.
        for r in [(5.0, 40.0), (0.0, 625.0), (-3.0, 625.0)] {
            let cs = ColourScale::of(r);
            assert!(!cs.log, "{r:?}");
            assert_eq!(cs.levels(), contour_levels(r));
            assert!((cs.unit(0.5 * (r.0 + r.1)) - 0.5).abs() < 1e-15);
        }
        // Many decades: at most 8 levels, each a power of ten inside.
        for r in [(1e-3, 1e6), (1.5, 2e20), (1e-300, 1e300)] {
            let l = log_levels(r);
            assert!(!l.is_empty() && l.len() <= 8, "{r:?}: {l:?}");
            for v in &l {
                assert!(*v > r.0 && *v < r.1);
                let d = v.log10();
                assert!((d - d.round()).abs() < 1e-12, "{v}");
            }
        }
        assert!(log_levels((0.0, 10.0)).is_empty());
        for (v, t) in [
            (50.0, "50"),
            (2.5, "2.5"),
            (0.005, "0.005"),
            (2e-4, "2×10⁻⁴"),
            (1e20, "1×10²⁰"),
            (15.0, "15"),
        ] {
            assert_eq!(level_label(v), t);
        }
        assert!(log_levels((5.0, f64::INFINITY)).is_empty());
    }

    #[test]
    fn a_log_map_labels_its_bar_and_ticks_by_decade() {
        let mut c = chart(10);
        // v = 10^(i/5 + j/3): 1 … ~10^6.8.
        for (k, v) in c.values.iter_mut().enumerate() {
            if v.is_some() {
                let (i, j) = ((k % 20) as f64, (k / 20) as f64);
                *v = Some(10f64.powf(i / 5.0 + j / 3.0));
            }
        }
        let out = svg(600, 400, |a| {
            draw(a, &c, Scale::ONE).unwrap();
        });
        assert!(out.contains("θ (°), log"), "the bar says log");
        // The bar's ticks (text at the bar's x), value → y: each decade
        // the same height (to the 1 px rounding of each tick's y).
        let lines: Vec<&str> = out.lines().collect();
        let mut ticks = Vec::new();
        let mut ys = Vec::new();
        for w in lines.windows(2) {
            if w[0].starts_with("<text x=\"560\"") {
                ys.push((w[0].to_string(), w[1].trim().to_string()));
                let y: f64 = w[0]
                    .split("y=\"")
                    .nth(1)
                    .and_then(|r| r.split('"').next())
                    .unwrap()
                    .parse()
                    .unwrap();
                if let Ok(v) = w[1].trim().parse::<f64>() {
                    ticks.push((v, y));
                }
            }
        }
        let decades: Vec<(f64, f64)> = ticks
            .iter()
            .copied()
            .filter(|(v, _)| [10.0, 100.0, 1e3, 1e4, 1e5].contains(v))
            .collect();
        // Both ends are labelled (1.58 and 6.31×10⁶), and no two labels
        // are closer than a label's height (14 px at scale 1).
        let texts: Vec<&str> = ys.iter().map(|(_, t)| t.as_str()).collect();
        assert!(
            texts.contains(&"1.58") && texts.iter().any(|t| t.starts_with("6.31")),
            "{texts:?}"
        );
        let at: Vec<f64> = ys
            .iter()
            .map(|(l, _)| {
                l.split("y=\"")
                    .nth(1)
                    .and_then(|r| r.split('"').next())
                    .unwrap()
                    .parse()
                    .unwrap()
            })
            .collect();
        for (i, a) in at.iter().enumerate() {
            for b in &at[i + 1..] {
                assert!((a - b).abs() >= 14.0, "{at:?}");
            }
        }
        // (1e6 and the ends print in exponent form, which this skips.)
        assert_eq!(decades.len(), 5, "{ticks:?}");
        let gaps: Vec<f64> = decades.windows(2).map(|p| p[0].1 - p[1].1).collect();
        for g in &gaps {
            assert!((g - gaps[0]).abs() <= 1.0 && *g > 20.0, "{gaps:?}");
        }
        // The page's default θ map spans 2.19°–625°: its top level, 500,
        // sits a label's height from the end; the end is kept.
        let mut c = chart(10);
        let n = c.values.len() as f64;
        for (k, v) in c.values.iter_mut().enumerate() {
            *v = Some(2.19 * (625.0f64 / 2.19).powf(k as f64 / (n - 1.0)));
        }
        let out = svg(600, 400, |a| {
            draw(a, &c, Scale::ONE).unwrap();
        });
        let bar: Vec<&str> = out
            .lines()
            .collect::<Vec<_>>()
            .windows(2)
            .filter(|w| w[0].starts_with("<text x=\"560\""))
            .map(|w| w[1].trim())
            .collect();
        assert!(bar.contains(&"625") && bar.contains(&"2.19"), "{bar:?}");
        // Linear (6…42, a ratio of 7), the bar says nothing more.
        let mut c = chart(10);
        for v in c.values.iter_mut().flatten() {
            *v += 5.0;
        }
        let lin = svg(600, 400, |a| {
            draw(a, &c, Scale::ONE).unwrap();
        });
        assert!(!lin.contains(", log"));
    }
}
