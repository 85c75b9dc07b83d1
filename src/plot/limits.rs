//! The design limits on the θ–V chart, as pixels for an overlay: the
//! breakdown voltage (a line, and a shade beyond it) and the jumps of the
//! hysteresis loop (pull-in → snap, release → return) as arrows. The
//! mapping is the θ–V chart's own frame ([`super::theta_v`]), built on a
//! throw-away SVG backend, so the overlay sits exactly on the canvas.
//!
//! Nothing here depends on V: the overlay moves only when the design, the
//! window or the canvas changes.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::format::sig;
use super::layout::{self, Rect};
use super::theta_v::{self, Axes, Window};
use super::{DrawResult, Scale, FONT};
use crate::analysis::Limits;

/// The limits to mark, in chart units (kV, degrees).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LimitMarks {
    /// V_breakdown, kV, and θ there, degrees.
    pub breakdown: Option<(f64, f64)>,
    /// Pull-in (V kV, θ deg) → snap θ deg.
    pub snap: Option<((f64, f64), f64)>,
    /// Release (V kV, θ deg) → return θ deg.
    pub ret: Option<((f64, f64), f64)>,
}

impl LimitMarks {
    /// The limits to mark on the θ–V chart (breakdown only if the scene
    /// has it; the jumps only with `stability`).
    pub fn of(l: &Limits) -> Self {
        let h = l.hysteresis.as_ref();
        LimitMarks {
            breakdown: l
                .breakdown
                .and_then(|b| Some((b.v_kv?, b.theta_rad?.to_degrees()))),
            snap: h.and_then(|h| {
                let (v, t) = h.pull_in?;
                let s = h.snap.as_ref().ok()?;
                Some(((v, t.to_degrees()), s.theta_deg))
            }),
            ret: h.and_then(|h| {
                let (v, t) = *h.release.as_ref().ok()?;
                let r = h.ret.as_ref().ok()?;
                Some(((v, t.to_degrees()), r.theta_deg))
            }),
        }
    }

    /// The breakdown label's text, "breakdown 9.775 kV"; with an arrow
    /// ("← breakdown 9.775 kV") when the window lies wholly past it (the
    /// line is left of the plot, the whole plot shaded).
    pub fn breakdown_text(&self, px: &BreakdownPx) -> Option<String> {
        let (v, _) = self.breakdown?;
        let t = format!("breakdown {} kV", sig(v, 4));
        Some(if px.line { t } else { format!("← {t}") })
    }
}

/// Vermillion (Okabe–Ito) for breakdown, blue for the jumps: the page's
/// overlay and the exports draw in these.
pub const BREAKDOWN_COLOUR: RGBColor = super::palette::VERMILLION;
pub const JUMP_COLOUR: RGBColor = super::palette::BLUE;
/// Opacity of the shade past breakdown.
pub const BREAKDOWN_SHADE_ALPHA: f64 = 0.12;
/// Size of the limits' text, px at scale 1.
pub const LIMITS_FONT_PX: f64 = 12.0;

/// The breakdown line and shade, device px.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BreakdownPx {
    /// x of V_breakdown, or the plot's left edge when the window lies
    /// wholly past breakdown.
    pub x: i32,
    /// The plotting area: the shade runs from `x` to `plot.x1`.
    pub plot: Rect,
    /// Whether V_breakdown is on the window (the line is drawn); false
    /// when the window lies wholly past it (only the shade).
    pub line: bool,
}

/// One jump, device px: a vertical arrow at constant V from `from` to
/// `to`, each clamped to the plotting area; `clipped` says whether the
/// head (or tail) lies beyond the edge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JumpPx {
    pub x: i32,
    pub y_from: i32,
    pub y_to: i32,
    /// The target θ is off the chart (the arrow stops at the edge).
    pub to_clipped: bool,
    /// The start θ is off the chart.
    pub from_clipped: bool,
}

impl JumpPx {
    /// The arrow head's triangle at `y_to`, `size` px.
    pub fn head(&self, size: i32) -> [(i32, i32); 3] {
        let up = self.y_to < self.y_from;
        let (x, y, h) = (self.x, self.y_to, size / 2);
        if up {
            [(x, y), (x - h, y + size), (x + h, y + size)]
        } else {
            [(x, y), (x - h, y - size), (x + h, y - size)]
        }
    }
}

/// Everything the overlay draws.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LimitsPx {
    pub breakdown: Option<BreakdownPx>,
    pub snap: Option<JumpPx>,
    pub ret: Option<JumpPx>,
}

/// The limits' pixels on a `size` px θ–V chart with `axes` and `window`.
/// A jump whose V is off the window is left out; a breakdown right of the
/// window too, but one left of it shades the whole plot (the window lies
/// wholly past breakdown).
pub fn limits_px(
    marks: &LimitMarks,
    axes: Axes,
    window: &Window,
    size: (u32, u32),
    sc: Scale,
) -> Option<LimitsPx> {
    if !window.is_usable() {
        return None;
    }
    let area = super::record::frame_area(size);
    Some(match axes {
        Axes::Linear => {
            let chart = theta_v::frame(&area, window, sc).ok()?;
            build(&chart, marks, window)
        }
        Axes::LogLog => {
            let chart = theta_v::log_frame(&area, window, sc).ok()?;
            build(&chart, marks, window)
        }
    })
}

fn build<DB, X, Y>(
    chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
    marks: &LimitMarks,
    w: &Window,
) -> LimitsPx
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let plot = layout::plot_rect(chart);
    let breakdown = marks
        .breakdown
        .filter(|(v, _)| v.is_finite() && *v <= w.v.1)
        .map(|(v, _)| {
            let line = w.has_v(v);
            BreakdownPx {
                x: if line {
                    chart.backend_coord(&(v, w.theta.0)).0
                } else {
                    plot.x0
                },
                plot,
                line,
            }
        });
    // θ clamped to the window (log axes cannot map θ ≤ 0).
    let y_of = |t: f64| -> (i32, bool) {
        let c = t.clamp(w.theta.0, w.theta.1);
        let y = chart.backend_coord(&(w.v.0, c)).1;
        (y, !w.has_theta(t))
    };
    let jump = |j: Option<((f64, f64), f64)>| {
        let ((v, from), to) = j?;
        if !(v.is_finite() && from.is_finite() && to.is_finite() && w.has_v(v)) {
            return None;
        }
        let x = chart.backend_coord(&(v, w.theta.0)).0;
        let (y_from, from_clipped) = y_of(from);
        let (y_to, to_clipped) = y_of(to);
        (y_from != y_to).then_some(JumpPx {
            x,
            y_from,
            y_to,
            to_clipped,
            from_clipped,
        })
    };
    LimitsPx {
        breakdown,
        snap: jump(marks.snap),
        ret: jump(marks.ret),
    }
}

impl BreakdownPx {
    /// Where the breakdown label `text` goes, one [`layout::Label`] a
    /// line, starting at height `y` (device px), inside the plotting area:
    /// left of the line on one line if it fits between the y axis and the
    /// line; else split after its first word into two lines right-aligned to
    /// the line (a phone's narrow plot: "breakdown" over "9.775 kV"); else
    /// right of the line, in the shade, on one line or two. It was drawn
    /// right-aligned to the line whatever its width, and on a 390 px
    /// phone ran out of the plot over the θ axis's tick labels.
    pub fn label(&self, text: &str, y: i32, font_px: f64, gap: i32) -> Vec<layout::Label> {
        let p = self.plot;
        let one = vec![text.to_string()];
        // Split before the number: "breakdown" over "9.775 kV", "←
        // breakdown" over "9.775 kV".
        let cut = text
            .char_indices()
            .find(|&(i, c)| c.is_ascii_digit() && text[..i].ends_with(' '))
            .map(|(i, _)| i - 1);
        let two: Vec<String> = match cut.map(|i| text.split_at(i)) {
            Some((a, b)) => vec![a.to_string(), b.trim_start().to_string()],
            None => one.clone(),
        };
        let widest = |lines: &[String]| {
            lines
                .iter()
                .map(|l| layout::text_width(l, font_px))
                .max()
                .unwrap_or(0)
        };
        let lh = layout::text_height(font_px);
        // Lines that would run below the plot move up (log–log axes put
        // the label at the bottom).
        let y = y.min(p.y1 - lh * 2).max(p.y0);
        let put = |lines: &[String], left: bool| {
            lines
                .iter()
                .enumerate()
                .map(|(i, l)| layout::Label {
                    text: l.clone(),
                    x: if left {
                        self.x - gap - layout::text_width(l, font_px)
                    } else {
                        self.x + gap
                    },
                    y: y + lh * i as i32,
                    font_px,
                })
                .collect::<Vec<_>>()
        };
        for (lines, left) in [(&one, true), (&two, true), (&one, false), (&two, false)] {
            let w = widest(lines);
            let fits = if left {
                self.x - gap - w >= p.x0
            } else {
                self.x + gap + w <= p.x1
            };
            if fits {
                return put(lines, left);
            }
        }
        // Nothing fits: two lines from the plot's left edge.
        put(&two, false)
            .into_iter()
            .map(|l| layout::Label { x: p.x0, ..l })
            .collect()
    }
}

/// A jump's label: its text, ending at `x` (right-aligned), its top at `y`,
/// device px.
#[derive(Clone, Debug, PartialEq)]
pub struct JumpLabel {
    pub text: String,
    pub x: i32,
    pub y: i32,
}

impl LimitsPx {
    /// The breakdown label's lines ([`BreakdownPx::label`]) where the page
    /// and the exports put them: linear axes at the top, left of the line
    /// (the curve is low there); log–log, or a window wholly past
    /// breakdown, at the bottom, clear of the fold's labels and the
    /// state's off-scale mark at the top.
    pub fn breakdown_lines(&self, marks: &LimitMarks, axes: Axes, sc: Scale) -> Vec<layout::Label> {
        let Some(b) = self.breakdown else {
            return Vec::new();
        };
        let Some(text) = marks.breakdown_text(&b) else {
            return Vec::new();
        };
        // Wholly past breakdown (no line) it goes to the bottom too: the
        // state's off-scale arrow and value are at the top then (the
        // state lies above a zoomed window), and sat on it.
        let y = if axes == Axes::LogLog || !b.line {
            b.plot.y1 - sc.i(20)
        } else {
            b.plot.y0 + sc.i(4)
        };
        b.label(&text, y, sc.font(LIMITS_FONT_PX), sc.i(4))
    }

    /// The label of the snap (`snap`) or the return jump: "snap" or
    /// "return", with the angles when an end is off the chart; left of the
    /// arrow, the snap's under the breakdown label at the top, the
    /// return's just above its head. None on log–log axes, where the
    /// jumps' ends crowd the fold's labels (the note under the chart has
    /// them).
    pub fn jump_label(
        &self,
        marks: &LimitMarks,
        snap: bool,
        axes: Axes,
        sc: Scale,
    ) -> Option<(JumpPx, JumpLabel)> {
        if axes == Axes::LogLog {
            return None;
        }
        let (j, ((_, from), to)) = if snap {
            (self.snap?, marks.snap?)
        } else {
            (self.ret?, marks.ret?)
        };
        let name = if snap { "snap" } else { "return" };
        let text = if j.to_clipped || j.from_clipped {
            format!("{name}: {} → {}", deg(from), deg(to))
        } else {
            name.to_string()
        };
        let y = if snap {
            j.y_to.min(j.y_from) + sc.i(22)
        } else {
            j.y_to - sc.i(30)
        };
        Some((
            j,
            JumpLabel {
                text,
                x: j.x - sc.i(6),
                y,
            },
        ))
    }
}

/// Degrees as the limits' labels show them: whole degrees from 100°, else
/// 3 figures.
pub fn deg(t: f64) -> String {
    if t.abs() >= 100.0 {
        format!("{t:.0}°")
    } else {
        format!("{}°", sig(t, 3))
    }
}

/// Draws the limits as the page's overlay shows them (the shade past
/// breakdown, its line and label, the snapped branch `upper` clipped to
/// the plot, the jumps with their labels), for the exports: `px` from
/// [`limits_px`] and `upper` from [`polyline_px`] on the same frame.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    marks: &LimitMarks,
    px: &LimitsPx,
    upper: Option<&(Vec<(i32, i32)>, Rect)>,
    axes: Axes,
    sc: Scale,
) -> DrawResult<DB> {
    let font_px = sc.font(LIMITS_FONT_PX);
    let text = |colour: RGBColor, right: bool| {
        let h = if right { HPos::Right } else { HPos::Left };
        (FONT, font_px)
            .into_font()
            .color(&colour)
            .pos(Pos::new(h, VPos::Top))
    };
    if let Some(b) = px.breakdown {
        let p = b.plot;
        area.draw(&Rectangle::new(
            [(b.x, p.y0), (p.x1, p.y1)],
            BREAKDOWN_COLOUR.mix(BREAKDOWN_SHADE_ALPHA).filled(),
        ))?;
        if b.line {
            area.draw(&PathElement::new(
                vec![(b.x, p.y0), (b.x, p.y1)],
                BREAKDOWN_COLOUR.stroke_width(sc.u(2)),
            ))?;
        }
        for l in px.breakdown_lines(marks, axes, sc) {
            // Left of the line: right-aligned to it, as on the page (the
            // real text is narrower than its estimated box).
            if l.x < b.x {
                area.draw(&Text::new(
                    l.text,
                    (b.x - sc.i(4), l.y),
                    text(BREAKDOWN_COLOUR, true),
                ))?;
            } else {
                area.draw(&Text::new(
                    l.text,
                    (l.x, l.y),
                    text(BREAKDOWN_COLOUR, false),
                ))?;
            }
        }
    }
    if let Some((pts, r)) = upper {
        let pts: Vec<(f64, f64)> = pts
            .iter()
            .map(|&(x, y)| (f64::from(x), f64::from(y)))
            .collect();
        let xr = (f64::from(r.x0), f64::from(r.x1));
        let yr = (f64::from(r.y0), f64::from(r.y1));
        for piece in layout::clip_polyline(&pts, xr, yr) {
            let piece: Vec<(i32, i32)> = piece
                .iter()
                .map(|&(x, y)| (x.round() as i32, y.round() as i32))
                .collect();
            area.draw(&DashedPathElement::new(
                piece,
                sc.u(6),
                sc.u(3),
                JUMP_COLOUR.stroke_width(sc.u(2)),
            ))?;
        }
    }
    for snap in [true, false] {
        let Some(j) = (if snap { px.snap } else { px.ret }) else {
            continue;
        };
        area.draw(&DashedPathElement::new(
            vec![(j.x, j.y_from), (j.x, j.y_to)],
            sc.u(2),
            sc.u(3),
            JUMP_COLOUR.stroke_width(sc.u(2)),
        ))?;
        area.draw(&Polygon::new(
            j.head(sc.i(9)).to_vec(),
            JUMP_COLOUR.filled(),
        ))?;
        if let Some((_, l)) = px.jump_label(marks, snap, axes, sc) {
            area.draw(&Text::new(l.text, (l.x, l.y), text(JUMP_COLOUR, true)))?;
        }
    }
    Ok(())
}

/// A polyline of (V kV, θ deg) points in device px on the θ–V chart, with
/// the plotting area to clip it to. Points off the window map beyond the
/// plot (the overlay clips them); on log axes, points with V or θ ≤ 0 are
/// left out.
pub fn polyline_px(
    points: &[(f64, f64)],
    axes: Axes,
    window: &Window,
    size: (u32, u32),
    sc: Scale,
) -> Option<(Vec<(i32, i32)>, Rect)> {
    if !window.is_usable() {
        return None;
    }
    let area = super::record::frame_area(size);
    let ok = |&&(v, t): &&(f64, f64)| {
        v.is_finite() && t.is_finite() && (axes == Axes::Linear || (v > 0.0 && t > 0.0))
    };
    Some(match axes {
        Axes::Linear => {
            let chart = theta_v::frame(&area, window, sc).ok()?;
            let px = points
                .iter()
                .filter(ok)
                .map(|p| chart.backend_coord(p))
                .collect();
            (px, layout::plot_rect(&chart))
        }
        Axes::LogLog => {
            let chart = theta_v::log_frame(&area, window, sc).ok()?;
            let px = points
                .iter()
                .filter(ok)
                .map(|p| chart.backend_coord(p))
                .collect();
            (px, layout::plot_rect(&chart))
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn breakdown_line_is_where_the_axis_puts_its_voltage() {
        let w = Window {
            v: (0.0, 20.0),
            theta: (0.0, 100.0),
        };
        let marks = LimitMarks {
            breakdown: Some((10.0, 50.0)),
            ..Default::default()
        };
        let px = limits_px(&marks, Axes::Linear, &w, (600, 400), Scale::ONE).unwrap();
        let b = px.breakdown.unwrap();
        let mid = (b.plot.x0 + b.plot.x1) / 2;
        assert!((b.x - mid).abs() <= 1, "{b:?}");
        // Off the window: nothing.
        let marks = LimitMarks {
            breakdown: Some((30.0, 50.0)),
            ..Default::default()
        };
        let px = limits_px(&marks, Axes::Linear, &w, (600, 400), Scale::ONE).unwrap();
        assert!(px.breakdown.is_none());
    }

    #[test]
    fn jumps_are_clamped_to_the_plot() {
        let w = Window {
            v: (0.0, 25.0),
            theta: (0.0, 4000.0),
        };
        let marks = LimitMarks {
            snap: Some(((20.0, 3100.0), 17800.0)),
            ret: Some(((17.7, 12000.0), 1000.0)),
            ..Default::default()
        };
        let px = limits_px(&marks, Axes::Linear, &w, (600, 400), Scale::ONE).unwrap();
        let s = px.snap.unwrap();
        assert!(s.to_clipped && !s.from_clipped && s.y_to < s.y_from);
        let r = px.ret.unwrap();
        assert!(r.from_clipped && !r.to_clipped && r.y_to > r.y_from);
    }

    #[test]
    fn the_breakdown_label_stays_inside_the_plot() {
        let plot = Rect {
            x0: 50,
            y0: 10,
            x1: 370,
            y1: 200,
        };
        let font = 12.0;
        let text = "breakdown 9.775 kV";
        let w = layout::text_width(text, font);
        let inside = |ls: &[layout::Label]| {
            ls.iter().all(|l| plot.contains(&l.rect()))
                && !(layout::Layout {
                    labels: ls.to_vec(),
                    ..Default::default()
                })
                .any_overlap()
        };
        // Room on the left: one line, ending 4 px before the line.
        let wide = BreakdownPx {
            x: 50 + w + 30,
            plot,
            line: true,
        };
        let l = wide.label(text, 14, font, 4);
        assert_eq!(l.len(), 1);
        assert_eq!(l[0].x + w, wide.x - 4);
        // A phone: 125 px to the left, two lines still fit there.
        let phone = BreakdownPx {
            x: 175,
            plot,
            line: true,
        };
        let l = phone.label(text, 14, font, 4);
        assert_eq!(
            l.iter().map(|l| l.text.as_str()).collect::<Vec<_>>(),
            ["breakdown", "9.775 kV"]
        );
        assert!(inside(&l), "{l:?}");
        // Breakdown near the y axis: right of the line.
        let near = BreakdownPx {
            x: 60,
            plot,
            line: true,
        };
        let l = near.label(text, 14, font, 4);
        assert!(l[0].x > near.x && inside(&l), "{l:?}");
    }

    /// The exports draw the limits as the page's overlay does (issue 20
    /// #3): the shade, the line and its label; a window wholly past
    /// breakdown is shaded all over, its label pointing left.
    #[test]
    fn the_exports_draw_the_breakdown() {
        let marks = LimitMarks {
            breakdown: Some((10.0, 100.0)),
            ..LimitMarks::default()
        };
        let size = (800, 500);
        for (v, line, text) in [
            ((0.0, 20.0), true, "breakdown 10.00 kV"),
            ((12.0, 20.0), false, "← breakdown 10.00 kV"),
        ] {
            let w = Window {
                v,
                theta: (0.0, 250.0),
            };
            let px = limits_px(&marks, Axes::Linear, &w, size, Scale::ONE).unwrap();
            let b = px.breakdown.unwrap();
            assert_eq!(b.line, line);
            if !line {
                assert_eq!(b.x, b.plot.x0, "the whole plot shaded");
            }
            let svg = super::super::test_util::svg(size.0, size.1, |a| {
                draw(a, &marks, &px, None, Axes::Linear, Scale::ONE).unwrap();
            });
            assert!(svg.contains(text), "{text}: {svg}");
            assert!(svg.contains("fill=\"#D55E00\""), "the shade");
            assert_eq!(
                svg.contains("stroke=\"#D55E00\""),
                line,
                "the line only on the window"
            );
        }
        // Right of the window: nothing.
        let w = Window {
            v: (0.0, 8.0),
            theta: (0.0, 250.0),
        };
        assert!(limits_px(&marks, Axes::Linear, &w, size, Scale::ONE)
            .unwrap()
            .breakdown
            .is_none());
    }
}
