//! Replays a recorded chart ([`Picture`]) onto a `<canvas>` 2D context,
//! with as few calls into the browser as the picture allows: runs of
//! strokes of one colour and width become one `Path2D` (built from a path
//! string in one call, instead of a `moveTo`/`lineTo` call per point), the
//! colour, width, font and alignment are set only when they change, and a
//! polyline is decimated to the pixel grid (a point in the same device
//! pixel as the one before it adds nothing). Pixels match plotters' own
//! canvas backend: horizontal and vertical lines sit on pixel centres.
//!
//! A canvas remembers the last picture replayed onto it; replaying the same
//! picture again on an untouched canvas does nothing ([`replay`] returns
//! false): a chart whose drawing did not change is not repainted.

use std::cell::RefCell;

use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement, Path2d};

use crate::plot::record::{Align, Baseline, Font, Op, Picture, Rgba};

/// How many canvases' last pictures are kept (the page has ~6 charts; a
/// chart that left the page drops out as new ones come).
const REMEMBERED: usize = 16;

thread_local! {
    /// The last picture replayed on each canvas, newest last.
    static LAST: RefCell<Vec<(HtmlCanvasElement, Picture)>> = const { RefCell::new(Vec::new()) };
}

/// Paints `pic` on `canvas` (sized to the picture first), unless the canvas
/// already shows exactly this picture. True if it painted.
pub fn replay(canvas: &HtmlCanvasElement, pic: &Picture) -> bool {
    // What this canvas showed last (its backing store's size included:
    // reading the size back from the element is a call into the browser).
    let last = LAST.with(|l| {
        l.borrow()
            .iter()
            .rev()
            .find(|(c, _)| c == canvas)
            .map(|(_, p)| (p.size, p == pic))
    });
    match last {
        Some((_, true)) => return false,
        Some((size, false)) if size == pic.size => {}
        _ => {
            let (w, h) = pic.size;
            if canvas.width() != w {
                canvas.set_width(w);
            }
            if canvas.height() != h {
                canvas.set_height(h);
            }
        }
    }
    let Some(ctx) = context(canvas) else {
        return false;
    };
    draw(&ctx, pic);
    LAST.with(|l| {
        let mut l = l.borrow_mut();
        l.retain(|(c, _)| c != canvas);
        if l.len() >= REMEMBERED {
            l.remove(0);
        }
        l.push((canvas.clone(), pic.clone()));
    });
    true
}

/// Paints `pic` on `canvas` whatever it showed (a detached canvas, e.g.
/// for a PNG export).
pub fn draw_on(canvas: &HtmlCanvasElement, pic: &Picture) {
    canvas.set_width(pic.size.0);
    canvas.set_height(pic.size.1);
    if let Some(ctx) = context(canvas) {
        draw(&ctx, pic);
    }
}

fn context(canvas: &HtmlCanvasElement) -> Option<CanvasRenderingContext2d> {
    canvas.get_context("2d").ok()??.dyn_into().ok()
}

/// `rgba(r,g,b,a)`, as plotters' canvas backend writes it.
fn css(c: Rgba) -> String {
    format!("rgba({},{},{},{})", c.rgb.0, c.rgb.1, c.rgb.2, c.alpha)
}

/// The context's style, as last set by this replay (`None`: not yet set).
#[derive(Default)]
struct State {
    stroke: Option<Rgba>,
    width: Option<u32>,
    fill: Option<Rgba>,
    font: Option<Font>,
    align: Option<Align>,
    baseline: Option<Baseline>,
}

impl State {
    fn stroke(&mut self, ctx: &CanvasRenderingContext2d, c: Rgba, w: u32) {
        if self.stroke != Some(c) {
            ctx.set_stroke_style_str(&css(c));
            self.stroke = Some(c);
        }
        if self.width != Some(w) {
            ctx.set_line_width(f64::from(w));
            self.width = Some(w);
        }
    }

    fn fill(&mut self, ctx: &CanvasRenderingContext2d, c: Rgba) {
        if self.fill != Some(c) {
            ctx.set_fill_style_str(&css(c));
            self.fill = Some(c);
        }
    }
}

/// A stroke run's key: consecutive strokes with the same colour and width
/// go into one path.
fn stroke_key(op: &Op) -> Option<(Rgba, u32)> {
    match op {
        Op::Line { color, width, .. } | Op::Path { color, width, .. } => Some((*color, *width)),
        Op::Rect {
            color,
            width,
            fill: false,
            ..
        } => Some((*color, *width)),
        _ => None,
    }
}

/// Appends `v` to a path string: coordinates are whole device pixels, or
/// halves for a line on pixel centres (written by hand: `format!` per
/// number costs more than the stroke).
fn num(s: &mut String, v: f64) {
    if !v.is_finite() {
        s.push('0');
        return;
    }
    if v < 0.0 {
        s.push('-');
    }
    let a = v.abs();
    let whole = a.floor();
    int(s, whole as u64);
    if a - whole >= 0.25 {
        s.push_str(".5");
    }
}

/// Appends the decimal digits of `n`.
fn int(s: &mut String, mut n: u64) {
    let mut buf = [0u8; 20];
    let mut i = buf.len();
    loop {
        i -= 1;
        buf[i] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            break;
        }
    }
    for &b in &buf[i..] {
        s.push(b as char);
    }
}

fn move_to(s: &mut String, (x, y): (f64, f64)) {
    s.push('M');
    num(s, x);
    s.push(' ');
    num(s, y);
}

fn line_to(s: &mut String, (x, y): (f64, f64)) {
    s.push('L');
    num(s, x);
    s.push(' ');
    num(s, y);
}

/// Adds one stroke operation to a path string.
fn add_stroke(s: &mut String, op: &Op) {
    match op {
        Op::Line { from, to, .. } => {
            // plotters-canvas: a horizontal or vertical line on pixel centres.
            let (mut a, mut b) = (
                (f64::from(from.0), f64::from(from.1)),
                (f64::from(to.0), f64::from(to.1)),
            );
            if a.0 == b.0 {
                a.0 -= 0.5;
                b.0 -= 0.5;
            }
            if a.1 == b.1 {
                a.1 -= 0.5;
                b.1 -= 0.5;
            }
            move_to(s, a);
            line_to(s, b);
        }
        Op::Path { points, .. } => {
            let mut it = points.iter();
            let Some(&first) = it.next() else { return };
            move_to(s, (f64::from(first.0), f64::from(first.1)));
            let mut last = first;
            let mut drawn = false;
            for &p in it {
                // Decimated to the pixel grid: the same device pixel again
                // adds nothing to the stroke.
                if p != last {
                    line_to(s, (f64::from(p.0), f64::from(p.1)));
                    last = p;
                    drawn = true;
                }
            }
            if !drawn && points.len() > 1 {
                // A path that stays in one pixel still paints its caps.
                line_to(s, (f64::from(first.0), f64::from(first.1)));
            }
        }
        Op::Rect {
            upper_left: (x0, y0),
            bottom_right: (x1, y1),
            ..
        } => {
            move_to(s, (f64::from(*x0), f64::from(*y0)));
            s.push('H');
            num(s, f64::from(*x1));
            s.push('V');
            num(s, f64::from(*y1));
            s.push('H');
            num(s, f64::from(*x0));
            s.push('Z');
        }
        _ => {}
    }
}

/// Strokes a path string in one call (`moveTo`/`lineTo` one by one if the
/// browser refuses the string, which it never should).
fn stroke_path(ctx: &CanvasRenderingContext2d, s: &str) {
    if let Ok(p) = Path2d::new_with_path_string(s) {
        ctx.stroke_with_path(&p);
    }
}

fn draw(ctx: &CanvasRenderingContext2d, pic: &Picture) {
    let mut st = State::default();
    let ops = &pic.ops;
    let mut i = 0;
    let mut path = String::new();
    while i < ops.len() {
        if let Some(key) = stroke_key(&ops[i]) {
            path.clear();
            let mut j = i;
            while j < ops.len() && stroke_key(&ops[j]) == Some(key) {
                add_stroke(&mut path, &ops[j]);
                j += 1;
            }
            st.stroke(ctx, key.0, key.1);
            stroke_path(ctx, &path);
            i = j;
            continue;
        }
        if matches!(ops[i], Op::Text { .. }) {
            // A run of texts (axis labels, legends) is drawn grouped by
            // font: setting the font is the dearest style change (the
            // browser parses it), and texts of one run do not overlap.
            let mut j = i;
            while j < ops.len() && matches!(ops[j], Op::Text { .. }) {
                j += 1;
            }
            let mut run: Vec<&Op> = ops[i..j].iter().collect();
            run.sort_by(|a, b| {
                let (fa, fb) = (font_key(a), font_key(b));
                fa.0.total_cmp(&fb.0)
                    .then(fa.1.cmp(&fb.1))
                    .then(fa.2.cmp(fb.2))
                    .then(fa.3.cmp(fb.3))
            });
            for op in run {
                text(ctx, &mut st, op);
            }
            i = j;
            continue;
        }
        match &ops[i] {
            Op::Pixel { at, color } => {
                st.fill(ctx, *color);
                ctx.fill_rect(f64::from(at.0), f64::from(at.1), 1.0, 1.0);
            }
            Op::Rect {
                upper_left: (x0, y0),
                bottom_right: (x1, y1),
                color,
                ..
            } => {
                // Filled (a stroked one is a stroke run above).
                st.fill(ctx, *color);
                ctx.fill_rect(
                    f64::from(*x0),
                    f64::from(*y0),
                    f64::from(x1 - x0),
                    f64::from(y1 - y0),
                );
            }
            Op::Polygon { points, color } => {
                let mut it = points.iter();
                if let Some(&first) = it.next() {
                    path.clear();
                    move_to(&mut path, (f64::from(first.0), f64::from(first.1)));
                    let mut last = first;
                    for &p in it {
                        if p != last {
                            line_to(&mut path, (f64::from(p.0), f64::from(p.1)));
                            last = p;
                        }
                    }
                    path.push('Z');
                    st.fill(ctx, *color);
                    if let Ok(p) = Path2d::new_with_path_string(&path) {
                        ctx.fill_with_path_2d(&p);
                    }
                }
            }
            Op::Circle {
                center,
                radius,
                color,
                width,
                fill,
            } => {
                if *fill {
                    st.fill(ctx, *color);
                } else {
                    st.stroke(ctx, *color, *width);
                }
                ctx.begin_path();
                let _ = ctx.arc(
                    f64::from(center.0),
                    f64::from(center.1),
                    f64::from(*radius),
                    0.0,
                    std::f64::consts::TAU,
                );
                if *fill {
                    ctx.fill();
                } else {
                    ctx.stroke();
                }
            }
            Op::Text { .. } | Op::Line { .. } | Op::Path { .. } => {}
        }
        i += 1;
    }
}

/// Draws one text op (style set only where it changes).
fn text(ctx: &CanvasRenderingContext2d, st: &mut State, op: &Op) {
    let Op::Text {
        text,
        at,
        font,
        color,
        align,
        baseline,
    } = op
    else {
        return;
    };

    if st.font.as_ref() != Some(font) {
        ctx.set_font(&format!("{} {}px {}", font.style, font.size, font.family));
        st.font = Some(font.clone());
    }
    if st.align != Some(*align) {
        ctx.set_text_align(match align {
            Align::Left => "start",
            Align::Center => "center",
            Align::Right => "end",
        });
        st.align = Some(*align);
    }
    if st.baseline != Some(*baseline) {
        ctx.set_text_baseline(match baseline {
            Baseline::Top => "top",
            Baseline::Middle => "middle",
            Baseline::Bottom => "bottom",
        });
        st.baseline = Some(*baseline);
    }
    st.fill(ctx, *color);
    let (x, y) = (f64::from(at.0), f64::from(at.1));
    if font.rotate == 0 {
        let _ = ctx.fill_text(text, x, y);
    } else {
        // save/restore keeps the style set above.
        ctx.save();
        let _ = ctx.translate(x, y);
        let _ = ctx.rotate(f64::from(font.rotate).to_radians());
        let _ = ctx.fill_text(text, 0.0, 0.0);
        ctx.restore();
    }
}

/// What a text run is grouped by: size, rotation, style, family.
fn font_key(o: &Op) -> (f64, u16, &'static str, &str) {
    match o {
        Op::Text { font, .. } => (font.size, font.rotate, font.style, font.family.as_str()),
        _ => (0.0, 0, "", ""),
    }
}
