//! Placing chart text without measuring it, and keeping lines inside the
//! plotting area.
//!
//! The charts lay text out from an estimate of its width (measuring text
//! on a canvas forces a page layout, which is slow while dragging). The
//! estimate, [`TEXT_EM`] × font size per character, is at or above the
//! average advance of the sans-serif fonts the page meets (DejaVu Sans
//! digits are 0.636 em, Liberation Sans 0.556 em), so a box placed from it
//! holds the real text. Every placed label is kept as a [`Label`]: the page
//! publishes them (`data-labels` on the canvas) so a browser test can
//! measure the real text and check that nothing overlaps.

/// Estimated advance per character, in em (see the module doc).
pub const TEXT_EM: f64 = 0.64;

/// Line height of chart text, in em (plotters draws text from its top).
pub const LINE_EM: f64 = 1.25;

/// Estimated width of `text` at `font_px`, px.
pub fn text_width(text: &str, font_px: f64) -> i32 {
    (text.chars().count() as f64 * TEXT_EM * font_px).ceil() as i32
}

/// Height of one line of text at `font_px`, px.
pub fn text_height(font_px: f64) -> i32 {
    (LINE_EM * font_px).ceil() as i32
}

use plotters::chart::ChartContext;
use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::ranged1d::Ranged;
use plotters::prelude::DrawingBackend;

/// A pixel rectangle, x0 ≤ x1, y0 ≤ y1 (y down).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rect {
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
}

/// The plotting area of a chart, px.
pub fn plot_rect<DB, X, Y>(chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>) -> Rect
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    Rect {
        x0: xr.start,
        y0: yr.start,
        x1: xr.end,
        y1: yr.end,
    }
}

impl Rect {
    /// Whether the two rectangles share any interior.
    pub fn overlaps(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }

    /// Whether `o` lies inside this rectangle.
    pub fn contains(&self, o: &Rect) -> bool {
        o.x0 >= self.x0 && o.x1 <= self.x1 && o.y0 >= self.y0 && o.y1 <= self.y1
    }
}

/// A text drawn on a chart: what, where (top-left, px) and how large.
#[derive(Clone, Debug, PartialEq)]
pub struct Label {
    pub text: String,
    pub x: i32,
    pub y: i32,
    pub font_px: f64,
}

impl Label {
    /// The estimated box of the text.
    pub fn rect(&self) -> Rect {
        Rect {
            x0: self.x,
            y0: self.y,
            x1: self.x + text_width(&self.text, self.font_px),
            y1: self.y + text_height(self.font_px),
        }
    }
}

/// What a chart drew where, for the page to publish and tests to check.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Layout {
    /// The plotting area (inside the axes), px.
    pub plot: Option<Rect>,
    /// Width reserved left of the plot for the y tick labels and the axis
    /// title, px, and the widest y tick label.
    pub y_area: i32,
    pub y_tick_widest: String,
    /// Free text placed on the plot.
    pub labels: Vec<Label>,
}

impl Layout {
    /// As JSON for a `data-labels` attribute (text is JSON-escaped).
    pub fn to_json(&self) -> String {
        let labels: Vec<serde_json::Value> = self
            .labels
            .iter()
            .map(|l| serde_json::json!({"text": l.text, "x": l.x, "y": l.y, "font": l.font_px}))
            .collect();
        let plot = self
            .plot
            .map(|r| serde_json::json!([r.x0, r.y0, r.x1, r.y1]));
        serde_json::json!({
            "plot": plot,
            "yArea": self.y_area,
            "yTickWidest": self.y_tick_widest,
            "labels": labels,
        })
        .to_string()
    }

    /// Whether two placed labels overlap (estimated boxes).
    pub fn any_overlap(&self) -> bool {
        let r: Vec<Rect> = self.labels.iter().map(Label::rect).collect();
        (0..r.len()).any(|i| (i + 1..r.len()).any(|j| r[i].overlaps(&r[j])))
    }
}

/// The first of `candidates` (top-left corners) where a `w`×`h` box lies
/// inside `bounds` clear of every `avoid` box; None if none does.
pub fn place_clear(
    candidates: &[(i32, i32)],
    (w, h): (i32, i32),
    bounds: Rect,
    avoid: &[Rect],
) -> Option<(i32, i32)> {
    candidates.iter().copied().find(|&(x, y)| {
        let b = Rect {
            x0: x,
            y0: y,
            x1: x + w,
            y1: y + h,
        };
        bounds.contains(&b) && !avoid.iter().any(|a| a.overlaps(&b))
    })
}

/// The first of `candidates` (top-left corners) whose box of `w`×`h` lies
/// inside `bounds` and clear of every rectangle in `avoid`; else the
/// first candidate moved inside `bounds`.
pub fn place(
    candidates: &[(i32, i32)],
    (w, h): (i32, i32),
    bounds: Rect,
    avoid: &[Rect],
) -> (i32, i32) {
    if let Some(c) = place_clear(candidates, (w, h), bounds, avoid) {
        return c;
    }
    let boxed = |(x, y): (i32, i32)| Rect {
        x0: x,
        y0: y,
        x1: x + w,
        y1: y + h,
    };
    // None fits as given: each moved inside `bounds`, the first clear of
    // `avoid` (a label pushed in from an edge must not land on the mark
    // it names); else the first, moved inside.
    let inside = |(x, y): (i32, i32)| {
        (
            x.clamp(bounds.x0, (bounds.x1 - w).max(bounds.x0)),
            y.clamp(bounds.y0, (bounds.y1 - h).max(bounds.y0)),
        )
    };
    candidates
        .iter()
        .map(|&c| inside(c))
        .find(|&c| !avoid.iter().any(|a| a.overlaps(&boxed(c))))
        .unwrap_or_else(|| {
            inside(
                candidates
                    .first()
                    .copied()
                    .unwrap_or((bounds.x0, bounds.y0)),
            )
        })
}

/// Width to reserve left of a y axis spanning `lo..hi` for its tick labels
/// and the rotated axis title, px at scale 1 for `font_px` text: the
/// widest label among the ticks a 1-2-5 step near span/`n` gives, plus
/// the title's line and the gaps. Returns the width and that label.
pub fn y_label_area(
    lo: f64,
    hi: f64,
    n: usize,
    font_px: f64,
    fmt: impl Fn(f64) -> String,
) -> (i32, String) {
    let mut widest = fmt(lo);
    if lo.is_finite() && hi.is_finite() && hi > lo {
        let step = nice_step((hi - lo) / n.max(1) as f64);
        // A coarser and a finer step too: plotters may pick either.
        for s in [step / 2.0, step, step * 2.0] {
            let mut v = (lo / s).ceil() * s;
            let mut k = 0;
            while v <= hi && k < 64 {
                let t = fmt(v);
                if t.chars().count() > widest.chars().count() {
                    widest = t;
                }
                v += s;
                k += 1;
            }
        }
        let t = fmt(hi);
        if t.chars().count() > widest.chars().count() {
            widest = t;
        }
    }
    // Tick text, a 6 px gap to the axis, the title line and 8 px around it.
    let w = text_width(&widest, font_px) + 6 + text_height(font_px) + 10;
    (w, widest)
}

/// A 1, 2 or 5 times a power of ten near `x` (> 0).
pub fn nice_step(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return 1.0;
    }
    let p = 10f64.powf(x.log10().floor());
    let m = x / p;
    let k = if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    };
    k * p
}

/// Cuts a polyline to the rectangle `x`×`y` (in the coordinates given,
/// e.g. log10 values on log axes): the pieces inside, each at least two
/// points (Liang–Barsky per segment). plotters does not clip series to
/// the plotting area, and a zoomed chart must not draw over its axes.
pub fn clip_polyline(
    points: &[(f64, f64)],
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        match clip_segment(a, b, (x0, x1), (y0, y1)) {
            Some((p, q)) => {
                if current.last() != Some(&p) {
                    if current.len() >= 2 {
                        out.push(std::mem::take(&mut current));
                    }
                    current.clear();
                    current.push(p);
                }
                current.push(q);
                if q != b {
                    out.push(std::mem::take(&mut current));
                }
            }
            None => {
                if current.len() >= 2 {
                    out.push(std::mem::take(&mut current));
                }
                current.clear();
            }
        }
    }
    if current.len() >= 2 {
        out.push(current);
    }
    out
}

/// The part of segment a–b inside the rectangle, if any.
fn clip_segment(
    a: (f64, f64),
    b: (f64, f64),
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let mut t0: f64 = 0.0;
    let mut t1: f64 = 1.0;
    for (p, q) in [
        (-dx, a.0 - x0),
        (dx, x1 - a.0),
        (-dy, a.1 - y0),
        (dy, y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if t0 > t1 || !(t0.is_finite() && t1.is_finite()) {
        return None;
    }
    let at = |t: f64| {
        if t == 0.0 {
            a
        } else if t == 1.0 {
            b
        } else {
            (a.0 + t * dx, a.1 + t * dy)
        }
    };
    Some((at(t0), at(t1)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn placement_avoids_and_stays_inside() {
        let bounds = Rect {
            x0: 50,
            y0: 10,
            x1: 600,
            y1: 300,
        };
        let avoid = [Rect {
            x0: 100,
            y0: 20,
            x1: 200,
            y1: 40,
        }];
        // The first candidate collides, the second is outside, the third fits.
        let p = place(&[(120, 25), (590, 25), (210, 25)], (60, 16), bounds, &avoid);
        assert_eq!(p, (210, 25));
        // None fits: the first, moved inside.
        let p = place(&[(-40, 400)], (60, 16), bounds, &[]);
        assert_eq!(p, (50, 284));
        // Issue 20 #11: a mark near the bottom of a narrow plot, its
        // label too wide for either side. Moved inside, the first
        // candidate landed on the mark ("equilibrium …°" under its
        // marker); now the first one moved inside that stays clear of it.
        let bounds = Rect {
            x0: 450,
            y0: 10,
            x1: 600,
            y1: 300,
        };
        let mark = Rect {
            x0: 520,
            y0: 285,
            x1: 534,
            y1: 299,
        };
        let (w, h) = (120, 16);
        let cands = [(542, 293), (542, 261), (392, 293), (392, 261)];
        let p = place(&cands, (w, h), bounds, &[mark]);
        let r = Rect {
            x0: p.0,
            y0: p.1,
            x1: p.0 + w,
            y1: p.1 + h,
        };
        assert!(bounds.contains(&r) && !r.overlaps(&mark), "{r:?}");
    }

    #[test]
    fn y_area_grows_with_the_tick_labels() {
        let f = |v: f64| crate::plot::tick(v);
        let (small, _) = y_label_area(0.0, 50.0, 6, 13.0, f);
        let (big, widest) = y_label_area(0.0, 50000.0, 6, 13.0, f);
        assert_eq!(widest.len(), 5, "{widest}");
        // 5 digits at ≥ 0.556 em (the narrowest font's digits) + the title
        // line: the label area holds them.
        assert!(f64::from(big) >= 5.0 * 0.556 * 13.0 + 16.0 + 6.0, "{big}");
        assert!(big > small);
        let (_, w) = y_label_area(-0.00012, 0.00031, 5, 13.0, f);
        assert!(w.starts_with("-0.0001") || w.starts_with("0.000"), "{w}");
    }

    #[test]
    fn polylines_are_cut_at_the_window() {
        let pts = [(0.0, 0.0), (1.0, 1.0), (2.0, 4.0), (3.0, 9.0)];
        let pieces = clip_polyline(&pts, (0.5, 2.5), (0.0, 5.0));
        assert_eq!(pieces.len(), 1);
        let p = &pieces[0];
        assert_eq!(p[0], (0.5, 0.5));
        assert_eq!(p[1], (1.0, 1.0));
        assert_eq!(p[2], (2.0, 4.0));
        // Leaves through the top at θ = 5, between (2, 4) and (3, 9).
        assert!((p[3].1 - 5.0).abs() < 1e-12 && (p[3].0 - 2.2).abs() < 1e-12);
        // Out, in, out again: two pieces.
        let zig = [(0.0, 0.0), (1.0, 10.0), (2.0, 0.0), (3.0, 10.0)];
        // (pieces meeting at (2, 0) on the bottom edge join).
        assert_eq!(clip_polyline(&zig, (0.0, 3.0), (0.0, 5.0)).len(), 2);
        assert!(clip_polyline(&pts, (10.0, 20.0), (0.0, 5.0)).is_empty());
    }

    #[test]
    fn json_escapes_text() {
        let l = Layout {
            plot: Some(Rect {
                x0: 1,
                y0: 2,
                x1: 3,
                y1: 4,
            }),
            y_area: 60,
            y_tick_widest: "4000".into(),
            labels: vec![Label {
                text: "a\"<b>".into(),
                x: 1,
                y: 2,
                font_px: 13.0,
            }],
        };
        let j: serde_json::Value = serde_json::from_str(&l.to_json()).unwrap();
        assert_eq!(j["labels"][0]["text"], "a\"<b>");
        assert_eq!(j["plot"][2], 3);
    }
}
