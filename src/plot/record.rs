//! One drawing path for every chart: a plotters [`DrawingBackend`] that
//! records what a chart draws as a display list ([`Picture`]), which is
//! then replayed onto a `<canvas>` (the page, `crate::ui::canvas`) or
//! written as an SVG document ([`Picture::to_svg`]: exports and the native
//! tests).
//!
//! Why: each chart's drawing code is generic over the backend, so with a
//! canvas backend and an SVG backend it was compiled twice into the page;
//! now every chart is compiled once, for [`Recorder`]. A picture is plain
//! data, so a chart whose picture did not change is not painted again.
//!
//! Text is never measured: [`Recorder::estimate_text_size`] is plotters'
//! own fixed estimate (the one its SVG backend uses natively), so a chart
//! lays out the same in the page, in an export and in a test, and the
//! browser is never made to lay out the page to measure a label.

use std::cell::RefCell;
use std::convert::Infallible;
use std::rc::Rc;

use plotters::coord::Shift;
use plotters::prelude::{DrawingArea, IntoDrawingArea};
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
    FontStyle, FontTransform,
};

/// A colour with its opacity (0–1), as plotters hands it to a backend.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rgba {
    pub rgb: (u8, u8, u8),
    pub alpha: f64,
}

impl From<BackendColor> for Rgba {
    fn from(c: BackendColor) -> Self {
        Rgba {
            rgb: c.rgb,
            alpha: c.alpha,
        }
    }
}

/// Horizontal anchor of a text: where `at` is on the text's box.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Align {
    Left,
    Center,
    Right,
}

/// Vertical anchor of a text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Baseline {
    Top,
    Middle,
    Bottom,
}

/// A font: family, size (px, as plotters gives it), style and rotation.
#[derive(Clone, Debug, PartialEq)]
pub struct Font {
    pub family: String,
    pub size: f64,
    /// CSS font style: "normal", "bold", "italic" or "oblique".
    pub style: &'static str,
    /// Clockwise rotation about the anchor, degrees (0, 90, 180 or 270).
    pub rotate: u16,
}

/// One drawing operation, in device pixels.
#[derive(Clone, Debug, PartialEq)]
pub enum Op {
    Pixel {
        at: BackendCoord,
        color: Rgba,
    },
    Line {
        from: BackendCoord,
        to: BackendCoord,
        color: Rgba,
        width: u32,
    },
    Rect {
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        color: Rgba,
        width: u32,
        fill: bool,
    },
    /// An open polyline.
    Path {
        points: Vec<BackendCoord>,
        color: Rgba,
        width: u32,
    },
    /// A filled polygon.
    Polygon {
        points: Vec<BackendCoord>,
        color: Rgba,
    },
    Circle {
        center: BackendCoord,
        radius: u32,
        color: Rgba,
        width: u32,
        fill: bool,
    },
    Text {
        text: String,
        at: BackendCoord,
        font: Font,
        color: Rgba,
        align: Align,
        baseline: Baseline,
    },
}

/// What a chart drew: its size and its operations in order. Invisible
/// operations (opacity 0) are not kept.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Picture {
    /// Device px.
    pub size: (u32, u32),
    pub ops: Vec<Op>,
    /// The axis window of the chart's (first) plot, in the units its axes
    /// show, as noted by [`note_axes`]; None for a picture without axes.
    pub axes: Option<AxisWindow>,
}

/// A chart's axis window: x from `x.0` to `x.1`, y from `y.0` to `y.1`,
/// in the units the axes are labelled in (kV, °, mN, nJ, …).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisWindow {
    pub x: (f64, f64),
    pub y: (f64, f64),
}

impl AxisWindow {
    /// The x range as `lo,hi` (shortest round-trip decimals), for the
    /// page's `data-x-range`.
    pub fn x_text(&self) -> String {
        format!("{},{}", self.x.0, self.x.1)
    }

    /// The y range as `lo,hi`, for `data-y-range`.
    pub fn y_text(&self) -> String {
        format!("{},{}", self.y.0, self.y.1)
    }
}

thread_local! {
    /// The axis window noted while [`record`] runs (first plot wins).
    static AXES: std::cell::Cell<Option<AxisWindow>> = const { std::cell::Cell::new(None) };
}

/// Notes `chart`'s axis window for the picture being recorded: every
/// chart calls it on its plot right after building it. The first plot a
/// chart builds is its main one (a secondary axis or an inset comes
/// later), so a second note does not replace the first.
pub fn note_axes<DB, X, Y>(
    chart: &plotters::chart::ChartContext<'_, DB, plotters::coord::cartesian::Cartesian2d<X, Y>>,
) where
    DB: DrawingBackend,
    X: plotters::coord::ranged1d::Ranged<ValueType = f64>,
    Y: plotters::coord::ranged1d::Ranged<ValueType = f64>,
{
    let (x, y) = (chart.x_range(), chart.y_range());
    AXES.with(|a| {
        if a.get().is_none() {
            a.set(Some(AxisWindow {
                x: (x.start, x.end),
                y: (y.start, y.end),
            }));
        }
    });
}

/// The recording backend. Cloning shares the picture being recorded
/// (a drawing area owns its backend, so the caller keeps a clone to take
/// the picture out afterwards: see [`record`]).
#[derive(Clone)]
pub struct Recorder {
    size: (u32, u32),
    ops: Rc<RefCell<Vec<Op>>>,
}

impl Recorder {
    /// A recorder for a `size` px picture, nothing recorded yet.
    pub fn new(size: (u32, u32)) -> Self {
        Recorder {
            size,
            ops: Rc::new(RefCell::new(Vec::new())),
        }
    }

    /// The picture recorded so far.
    pub fn picture(&self) -> Picture {
        Picture {
            size: self.size,
            ops: self.ops.borrow().clone(),
            axes: AXES.with(std::cell::Cell::get),
        }
    }

    /// The picture recorded so far, leaving the recorder empty.
    pub fn take(&self) -> Picture {
        Picture {
            size: self.size,
            ops: std::mem::take(&mut *self.ops.borrow_mut()),
            axes: AXES.with(std::cell::Cell::get),
        }
    }

    fn push(&self, op: Op) {
        self.ops.borrow_mut().push(op);
    }
}

/// Draws with `f` on a fresh `size` px recording area; returns the
/// picture and what `f` returned.
pub fn record<R>(
    size: (u32, u32),
    f: impl FnOnce(&DrawingArea<Recorder, Shift>) -> R,
) -> (Picture, R) {
    let rec = Recorder::new(size);
    AXES.with(|a| a.set(None));
    let r = {
        let root = rec.clone().into_drawing_area();
        let r = f(&root);
        let _ = root.present();
        r
    };
    let pic = rec.take();
    AXES.with(|a| a.set(None));
    (pic, r)
}

/// A drawing area on which nothing is kept, for code that only needs a
/// chart's pixel mapping (overlays placed with the chart's own frame).
pub fn frame_area(size: (u32, u32)) -> DrawingArea<Recorder, Shift> {
    Recorder::new(size).into_drawing_area()
}

impl DrawingBackend for Recorder {
    type ErrorType = Infallible;

    fn get_size(&self) -> (u32, u32) {
        self.size
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Infallible>> {
        Ok(())
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Infallible>> {
        Ok(())
    }

    fn draw_pixel(
        &mut self,
        at: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Infallible>> {
        if color.alpha != 0.0 {
            self.push(Op::Pixel {
                at,
                color: color.into(),
            });
        }
        Ok(())
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Infallible>> {
        if style.color().alpha != 0.0 {
            self.push(Op::Line {
                from,
                to,
                color: style.color().into(),
                width: style.stroke_width(),
            });
        }
        Ok(())
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Infallible>> {
        if style.color().alpha != 0.0 {
            self.push(Op::Rect {
                upper_left,
                bottom_right,
                color: style.color().into(),
                width: style.stroke_width(),
                fill,
            });
        }
        Ok(())
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Infallible>> {
        if style.color().alpha != 0.0 {
            self.push(Op::Path {
                points: path.into_iter().collect(),
                color: style.color().into(),
                width: style.stroke_width(),
            });
        }
        Ok(())
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Infallible>> {
        if style.color().alpha != 0.0 {
            self.push(Op::Polygon {
                points: path.into_iter().collect(),
                color: style.color().into(),
            });
        }
        Ok(())
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Infallible>> {
        if style.color().alpha != 0.0 {
            self.push(Op::Circle {
                center,
                radius,
                color: style.color().into(),
                width: style.stroke_width(),
                fill,
            });
        }
        Ok(())
    }

    fn estimate_text_size<TStyle: BackendTextStyle>(
        &self,
        text: &str,
        style: &TStyle,
    ) -> Result<(u32, u32), DrawingErrorKind<Infallible>> {
        Ok(estimate_text_size(style.size(), text))
    }

    fn draw_text<TStyle: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &TStyle,
        at: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Infallible>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let font_style = match style.style() {
            FontStyle::Normal => "normal",
            FontStyle::Bold => "bold",
            FontStyle::Italic => "italic",
            FontStyle::Oblique => "oblique",
        };
        let rotate = match style.transform() {
            FontTransform::None => 0,
            FontTransform::Rotate90 => 90,
            FontTransform::Rotate180 => 180,
            FontTransform::Rotate270 => 270,
        };
        let anchor = style.anchor();
        self.push(Op::Text {
            text: text.to_string(),
            at,
            font: Font {
                family: style.family().as_str().to_string(),
                size: style.size(),
                style: font_style,
                rotate,
            },
            color: color.into(),
            align: match anchor.h_pos {
                HPos::Left => Align::Left,
                HPos::Center => Align::Center,
                HPos::Right => Align::Right,
            },
            baseline: match anchor.v_pos {
                VPos::Top => Baseline::Top,
                VPos::Center => Baseline::Middle,
                VPos::Bottom => Baseline::Bottom,
            },
        });
        Ok(())
    }
}

/// A text's box, px: plotters' fixed estimate for fonts it cannot measure
/// (`plotters::style::font::naive`, what its SVG backend used natively):
/// em = size / 1.24², width 0.7 em per byte, height 1.24 em.
pub fn estimate_text_size(size: f64, text: &str) -> (u32, u32) {
    let em = size / 1.24 / 1.24;
    let w = (em * 0.7 * text.len() as f64).round() as i32;
    let h = (em * 0.24).round() as i32 + em.round() as i32;
    (w.max(0) as u32, h.max(0) as u32)
}

/// A text as drawn: what, its anchor point (device px), font size (px),
/// anchor and clockwise rotation about the anchor, degrees.
#[derive(Clone, Debug, PartialEq)]
pub struct TextAt {
    pub text: String,
    pub at: BackendCoord,
    pub size: f64,
    pub align: Align,
    pub baseline: Baseline,
    pub rotate: u16,
}

/// Texts as JSON for a chart's `data-texts` (see `TextAt`).
pub fn texts_json(texts: &[TextAt]) -> String {
    let v: Vec<serde_json::Value> = texts
        .iter()
        .map(|t| {
            serde_json::json!({
                "t": t.text,
                "x": t.at.0,
                "y": t.at.1,
                "f": t.size,
                "a": match t.align { Align::Left => "l", Align::Center => "c", Align::Right => "r" },
                "b": match t.baseline { Baseline::Top => "t", Baseline::Middle => "m", Baseline::Bottom => "b" },
                "r": t.rotate,
            })
        })
        .collect();
    serde_json::Value::Array(v).to_string()
}

impl Picture {
    /// Every text the picture draws, in order.
    pub fn texts(&self) -> Vec<TextAt> {
        self.ops
            .iter()
            .filter_map(|op| match op {
                Op::Text {
                    text,
                    at,
                    font,
                    align,
                    baseline,
                    ..
                } => Some(TextAt {
                    text: text.clone(),
                    at: *at,
                    size: font.size,
                    align: *align,
                    baseline: *baseline,
                    rotate: font.rotate,
                }),
                _ => None,
            })
            .collect()
    }

    /// The picture as an SVG document, written as plotters' SVG backend
    /// writes it (same elements, attributes and order), so exports and the
    /// tests read as before (a text's content on its own line, as
    /// `<text …>\nA\n</text>`).
    pub fn to_svg(&self) -> String {
        use std::fmt::Write as _;
        let mut s = String::with_capacity(256 + 96 * self.ops.len());
        let (w, h) = self.size;
        // The axis window, as the page's chart carries it
        // (`data-x-range`/`data-y-range`): an export says what it shows.
        let axes = self.axes.map_or(String::new(), |a| {
            format!(
                " data-x-range=\"{}\" data-y-range=\"{}\"",
                a.x_text(),
                a.y_text()
            )
        });
        let _ = writeln!(
            s,
            "<svg width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" xmlns=\"http://www.w3.org/2000/svg\"{axes}>"
        );
        let hex = |c: Rgba| format!("#{:02X}{:02X}{:02X}", c.rgb.0, c.rgb.1, c.rgb.2);
        let points = |p: &[BackendCoord]| {
            let mut t = String::with_capacity(p.len() * 8);
            for (x, y) in p {
                let _ = write!(t, "{x},{y} ");
            }
            t
        };
        for op in &self.ops {
            match op {
                Op::Pixel { at, color } => {
                    let _ = writeln!(
                        s,
                        "<rect x=\"{}\" y=\"{}\" width=\"1\" height=\"1\" stroke=\"none\" opacity=\"{}\" fill=\"{}\"/>",
                        at.0, at.1, color.alpha, hex(*color)
                    );
                }
                Op::Line {
                    from,
                    to,
                    color,
                    width,
                } => {
                    let _ = writeln!(
                        s,
                        "<line opacity=\"{}\" stroke=\"{}\" stroke-width=\"{width}\" x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"/>",
                        color.alpha, hex(*color), from.0, from.1, to.0, to.1
                    );
                }
                Op::Rect {
                    upper_left: (x0, y0),
                    bottom_right: (x1, y1),
                    color,
                    fill,
                    ..
                } => {
                    let (f, st) = if *fill {
                        (hex(*color), "none".to_string())
                    } else {
                        ("none".to_string(), hex(*color))
                    };
                    let _ = writeln!(
                        s,
                        "<rect x=\"{x0}\" y=\"{y0}\" width=\"{}\" height=\"{}\" opacity=\"{}\" fill=\"{f}\" stroke=\"{st}\"/>",
                        x1 - x0, y1 - y0, color.alpha
                    );
                }
                Op::Path {
                    points: p,
                    color,
                    width,
                } => {
                    let _ = writeln!(
                        s,
                        "<polyline fill=\"none\" opacity=\"{}\" stroke=\"{}\" stroke-width=\"{width}\" points=\"{}\"/>",
                        color.alpha, hex(*color), points(p)
                    );
                }
                Op::Polygon { points: p, color } => {
                    let _ = writeln!(
                        s,
                        "<polygon opacity=\"{}\" fill=\"{}\" points=\"{}\"/>",
                        color.alpha,
                        hex(*color),
                        points(p)
                    );
                }
                Op::Circle {
                    center,
                    radius,
                    color,
                    width,
                    fill,
                } => {
                    let (st, f) = if *fill {
                        ("none".to_string(), hex(*color))
                    } else {
                        (hex(*color), "none".to_string())
                    };
                    let _ = writeln!(
                        s,
                        "<circle cx=\"{}\" cy=\"{}\" r=\"{radius}\" opacity=\"{}\" fill=\"{f}\" stroke=\"{st}\" stroke-width=\"{width}\"/>",
                        center.0, center.1, color.alpha
                    );
                }
                Op::Text {
                    text,
                    at: (x, y),
                    font,
                    color,
                    align,
                    baseline,
                } => {
                    let anchor = match align {
                        Align::Left => "start",
                        Align::Center => "middle",
                        Align::Right => "end",
                    };
                    let dy = match baseline {
                        Baseline::Top => "0.76em",
                        Baseline::Middle => "0.5ex",
                        Baseline::Bottom => "-0.5ex",
                    };
                    let _ = write!(
                        s,
                        "<text x=\"{x}\" y=\"{y}\" dy=\"{dy}\" text-anchor=\"{anchor}\" font-family=\"{}\" font-size=\"{}\" opacity=\"{}\" fill=\"{}\"",
                        escape(&font.family),
                        font.size / 1.24,
                        color.alpha,
                        hex(*color)
                    );
                    match font.style {
                        "normal" => {}
                        "bold" => s.push_str(" font-weight=\"bold\""),
                        other => {
                            let _ = write!(s, " font-style=\"{other}\"");
                        }
                    }
                    if font.rotate != 0 {
                        let _ = write!(s, " transform=\"rotate({}, {x}, {y})\"", font.rotate);
                    }
                    s.push_str(">\n");
                    s.push_str(&escape(text));
                    s.push_str("\n</text>\n");
                }
            }
        }
        s.push_str("</svg>\n");
        s
    }
}

/// XML text and attribute escaping, as plotters' SVG backend does it.
fn escape(t: &str) -> String {
    let mut out = String::with_capacity(t.len());
    for c in t.chars() {
        match c {
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '&' => out.push_str("&amp;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::{estimate_text_size, record};
    use plotters::coord::Shift;
    use plotters::prelude::*;
    use plotters::style::text_anchor;

    /// Every kind of operation, drawn on both the recorder and plotters'
    /// own SVG backend: the written SVG must be the same, byte for byte.
    #[test]
    fn svg_matches_plotters_svg_backend() {
        fn scene<DB: DrawingBackend>(a: &DrawingArea<DB, Shift>) {
            a.fill(&WHITE).unwrap();
            a.draw(&PathElement::new(
                vec![(1, 2), (30, 40), (50, 10)],
                RED.stroke_width(3),
            ))
            .unwrap();
            a.draw(&Rectangle::new([(5, 5), (20, 30)], BLUE.mix(0.5).filled()))
                .unwrap();
            a.draw(&Rectangle::new([(6, 6), (21, 31)], BLACK)).unwrap();
            a.draw(&Circle::new((40, 40), 6, GREEN.filled())).unwrap();
            a.draw(&Circle::new((40, 40), 9, BLACK.stroke_width(2)))
                .unwrap();
            a.draw(&Polygon::new(vec![(0, 0), (10, 0), (5, 8)], CYAN.filled()))
                .unwrap();
            a.draw(&Pixel::new((3, 4), MAGENTA)).unwrap();
            a.draw(&Text::new(
                "a < b & \"c\"",
                (10, 20),
                ("sans-serif", 13.0).into_font(),
            ))
            .unwrap();
            let rot = ("serif", 20.0)
                .into_font()
                .style(FontStyle::Bold)
                .transform(FontTransform::Rotate270)
                .color(&RED)
                .pos(text_anchor::Pos::new(
                    text_anchor::HPos::Right,
                    text_anchor::VPos::Bottom,
                ));
            a.draw(&Text::new("θ (deg)", (60, 70), rot)).unwrap();
            a.draw(&Text::new(
                "it",
                (5, 5),
                ("sans-serif", 9.0).into_font().style(FontStyle::Italic),
            ))
            .unwrap();
            // Invisible: left out by both.
            a.draw(&PathElement::new(vec![(0, 0), (9, 9)], TRANSPARENT))
                .unwrap();
            let mut chart = ChartBuilder::on(a)
                .margin(5)
                .x_label_area_size(20)
                .y_label_area_size(30)
                .right_y_label_area_size(30)
                .build_cartesian_2d(0.0..10.0, 0.0..1.0)
                .unwrap()
                .set_secondary_coord(0.0..10.0, 0.0..100.0);
            chart.configure_mesh().draw().unwrap();
            chart.configure_secondary_axes().draw().unwrap();
            chart
                .draw_series(LineSeries::new(
                    (0..10).map(|i| (i as f64, 0.1 * i as f64)),
                    &BLUE,
                ))
                .unwrap();
        }
        let mut theirs = String::new();
        {
            let root = SVGBackend::with_string(&mut theirs, (120, 90)).into_drawing_area();
            scene(&root);
            root.present().unwrap();
        }
        let (pic, ()) = record((120, 90), scene);
        assert_eq!(pic.to_svg(), theirs);
        assert!(theirs.contains("<text") && theirs.contains("transform=\"rotate(270, 60, 70)\""));
        // Right-axis labels were placed with the fixed text estimate on both.
        assert!(pic.ops.len() > 20);
    }

    #[test]
    fn text_estimate_is_plotters_naive_one() {
        // em = 13/1.24² = 8.455: width 0.7 em × 4 bytes = 23.7 → 24,
        // height round(0.24 em) + round(em) = 2 + 8.
        assert_eq!(estimate_text_size(13.0, "12.5"), (24, 10));
        assert_eq!(estimate_text_size(13.0, ""), (0, 10));
    }

    #[test]
    fn pictures_compare_equal_when_the_drawing_is_the_same() {
        let draw = |x: i32| {
            record((50, 50), |a| {
                a.draw(&Circle::new((x, 10), 3, BLACK.filled())).unwrap();
            })
            .0
        };
        assert_eq!(draw(10), draw(10));
        assert_ne!(draw(10), draw(11));
        assert_eq!(draw(10).size, (50, 50));
    }
}
