//! Replays a recorded chart ([`Picture`]) onto a `<canvas>` 2D context in
//! one call into JavaScript: the picture is encoded as numbers and one
//! string of texts, and a small JavaScript loop makes the context calls
//! (a call from wasm crosses the boundary each time, and strings are
//! decoded per call). Runs of strokes of one colour and width become one
//! path, the colour, width, font and alignment are set only when they
//! change, and a polyline is decimated to the pixel grid (a point in the
//! same device pixel as the one before it adds nothing). Pixels match
//! plotters' own canvas backend: horizontal and vertical lines sit on
//! pixel centres.
//!
//! A canvas remembers the last picture replayed onto it; replaying the same
//! picture again on an untouched canvas does nothing ([`replay`] returns
//! false): a chart whose drawing did not change is not repainted. A page
//! canvas is drawn by a worker off the main thread (see [`dea_replay`]'s
//! notes); an export's detached canvas is drawn here.

use std::cell::RefCell;

use wasm_bindgen::prelude::wasm_bindgen;
use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

use crate::plot::record::{Align, Baseline, Font, Op, Picture, Rgba};

/// How many canvases' last pictures are kept (the page has ~6 charts; a
/// chart that left the page drops out as new ones come).
const REMEMBERED: usize = 16;

/// Where a canvas's pictures go.
#[derive(Clone)]
enum Target {
    /// Drawn on this thread, on its 2D context (asking the element for it
    /// is a call into the browser, so it is kept).
    Here(CanvasRenderingContext2d),
    /// Drawn by the worker, canvas id.
    Worker(u32),
}

thread_local! {
    /// The last picture replayed on each canvas and where it is drawn,
    /// newest last.
    static LAST: RefCell<Vec<(HtmlCanvasElement, Picture, Target)>> =
        const { RefCell::new(Vec::new()) };
}

/// Paints `pic` on `canvas` (sized to the picture first), unless the canvas
/// already shows exactly this picture. True if it painted. The picture is
/// kept (moved, not copied) to compare the next one with.
pub fn replay(canvas: &HtmlCanvasElement, pic: Picture) -> bool {
    // What this canvas showed last (its backing store's size included:
    // reading the size back from the element is a call into the browser).
    let last = LAST.with(|l| {
        l.borrow()
            .iter()
            .rev()
            .find(|(c, _, _)| c == canvas)
            .map(|(_, p, t)| (p.size, *p == pic, t.clone(), p.axes))
    });
    let (w, h) = pic.size;
    let resize = || {
        if canvas.width() != w {
            canvas.set_width(w);
        }
        if canvas.height() != h {
            canvas.set_height(h);
        }
    };
    if last.as_ref().is_some_and(|l| l.1) {
        return false;
    }
    // The chart's axis window (`data-x-range`/`data-y-range`, in the
    // units its axes show), written with each new picture whose window
    // changed: scripts and tests read what the axes show.
    if last.as_ref().is_none_or(|l| l.3 != pic.axes) {
        write_axes(canvas, pic.axes);
    }
    let target = match last.map(|l| (l.0, l.1, l.2)) {
        Some((_, true, _)) => return false,
        Some((size, false, t)) => {
            if matches!(t, Target::Here(_)) && size != pic.size {
                resize();
            }
            t
        }
        // First seen (or forgotten): hand it to the worker if it can be.
        None => match dea_adopt(canvas) {
            0 => {
                resize();
                match context(canvas) {
                    Some(ctx) => Target::Here(ctx),
                    None => return false,
                }
            }
            id => Target::Worker(id),
        },
    };
    match &target {
        Target::Here(ctx) => draw(ctx, &pic),
        Target::Worker(id) => {
            let e = encode(&pic);
            dea_post(*id, w, h, &e.c, &e.text);
        }
    }
    LAST.with(|l| {
        let mut l = l.borrow_mut();
        l.retain(|(c, _, _)| c != canvas);
        if l.len() >= REMEMBERED {
            l.remove(0);
        }
        l.push((canvas.clone(), pic, target));
    });
    true
}

/// Writes a chart's axis window onto its element as `data-x-range` and
/// `data-y-range` ("lo,hi"); a picture without axes removes them.
pub fn write_axes(el: &web_sys::Element, axes: Option<crate::plot::record::AxisWindow>) {
    match axes {
        Some(a) => {
            let _ = el.set_attribute("data-x-range", &a.x_text());
            let _ = el.set_attribute("data-y-range", &a.y_text());
        }
        None => {
            let _ = el.remove_attribute("data-x-range");
            let _ = el.remove_attribute("data-y-range");
        }
    }
}

/// Paints `pic` on `canvas` whatever it showed (a detached canvas, e.g.
/// for a PNG export), on this thread.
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

/// The replayer: one call into JavaScript per picture. The picture is
/// encoded ([`encode`]) as numbers (a `Float64Array` view of wasm memory)
/// and one string of texts and fonts (decoded once), and this loop makes
/// the 2D context calls from JavaScript, where a call into the canvas
/// costs a few tens of nanoseconds; from wasm each call crosses the
/// boundary, and a path went through a string the browser parsed.
///
/// A page canvas is drawn off the main thread: at its first picture its
/// drawing is handed to a worker (`transferControlToOffscreen`), and each
/// picture after that is posted there, a copy of the commands and the
/// texts (`dea_post`). The worker runs the same replay function (its
/// source is built from it) and its frames reach the page on their own,
/// so the main thread no longer spends the replay's calls nor the
/// canvas's rasterisation (together ~2 ms of a V move). Where workers or
/// offscreen canvases are missing the canvas is drawn here as before.
/// `window.deaCanvasIdle()` resolves once every posted picture is drawn
/// and shown (the browser tests wait for it before reading pixels).
#[wasm_bindgen(inline_js = r#"
function replay(ctx, c, text) {
  const t = text.split('\u0000');
  const rgba = (i) => `rgba(${c[i]},${c[i + 1]},${c[i + 2]},${c[i + 3]})`;
  const n = c.length;
  let i = 0;
  while (i < n) {
    switch (c[i]) {
      case 1: ctx.strokeStyle = rgba(i + 1); i += 5; break;
      case 2: ctx.lineWidth = c[i + 1]; i += 2; break;
      case 3: ctx.fillStyle = rgba(i + 1); i += 5; break;
      case 4: ctx.font = t[c[i + 1]]; i += 2; break;
      case 5: ctx.textAlign = c[i + 1] === 0 ? 'start' : c[i + 1] === 1 ? 'center' : 'end'; i += 2; break;
      case 6: ctx.textBaseline = c[i + 1] === 0 ? 'top' : c[i + 1] === 1 ? 'middle' : 'bottom'; i += 2; break;
      case 7: ctx.beginPath(); i += 1; break;
      case 8: ctx.moveTo(c[i + 1], c[i + 2]); i += 3; break;
      case 9: ctx.lineTo(c[i + 1], c[i + 2]); i += 3; break;
      case 10: ctx.closePath(); i += 1; break;
      case 11: ctx.stroke(); i += 1; break;
      case 12: ctx.fill(); i += 1; break;
      case 13: ctx.fillRect(c[i + 1], c[i + 2], c[i + 3], c[i + 4]); i += 5; break;
      case 14: ctx.beginPath(); ctx.arc(c[i + 1], c[i + 2], c[i + 3], 0, 2 * Math.PI); i += 4; break;
      case 15: ctx.fillText(t[c[i + 1]], c[i + 2], c[i + 3]); i += 4; break;
      case 16:
        ctx.save(); ctx.translate(c[i + 2], c[i + 3]); ctx.rotate(c[i + 4] * Math.PI / 180);
        ctx.fillText(t[c[i + 1]], 0, 0); ctx.restore(); i += 5; break;
      case 17: {
        // A polyline: count, then x y pairs.
        const m = c[i + 1];
        let k = i + 2;
        ctx.moveTo(c[k], c[k + 1]);
        for (let e = k + 2 * m, k2 = k + 2; k2 < e; k2 += 2) ctx.lineTo(c[k2], c[k2 + 1]);
        i = k + 2 * m; break;
      }
      default: return i;
    }
  }
  return -1;
}
export function dea_replay(ctx, c, text) { return replay(ctx, c, text); }

// The worker: canvases by id; messages in order: 0 adopt, 1 draw, 2 drop,
// 3 ping (answered after everything before it is drawn), 4 several draws.
const WORKER = `${replay.toString()}
const canvases = new Map();
onmessage = (e) => {
  const m = e.data;
  if (m.t === 0) { canvases.set(m.id, { c: m.canvas, x: m.canvas.getContext('2d') }); return; }
  if (m.t === 2) { canvases.delete(m.id); return; }
  if (m.t === 3) { postMessage({ pong: m.seq }); return; }
  if (m.t === 4) { m.all.forEach(draw); return; }
  draw(m);
};
function draw(m) {
  const k = canvases.get(m.id);
  if (!k) return;
  if (k.c.width !== m.w) k.c.width = m.w;
  if (k.c.height !== m.h) k.c.height = m.h;
  const stopped = replay(k.x, m.c, m.text);
  if (stopped >= 0) postMessage({ stopped });
}`;
let worker = null;
let broken = false;
let nextId = 1;
let posted = 0;
let pings = 0;
const waiting = new Map();
const adopted = new Map();
// Canvases gone from the page are dropped from the worker once many are
// held (panels that open and close make new canvases).
const KEEP = 32;

function start() {
  if (worker || broken) return worker;
  try {
    if (typeof OffscreenCanvas === 'undefined' || !HTMLCanvasElement.prototype.transferControlToOffscreen) throw 0;
    worker = new Worker(URL.createObjectURL(new Blob([WORKER], { type: 'text/javascript' })));
    // A worker that cannot run (e.g. a host's CSP without blob: workers)
    // leaves its canvases blank: say so where the tests and users look.
    worker.onerror = (e) => console.error(`chart worker failed: ${e.message ?? 'no message'}`);
    worker.onmessage = (e) => {
      const m = e.data;
      if (m.stopped !== undefined) { console.error(`canvas replay stopped at command ${m.stopped}`); return; }
      const ok = waiting.get(m.pong);
      waiting.delete(m.pong);
      // The worker's frame reaches the page's canvas a frame or so later.
      if (ok) requestAnimationFrame(() => requestAnimationFrame(() => requestAnimationFrame(ok)));
    };
    window.deaCanvasIdle = () => new Promise((ok) => {
      if (posted === 0) return ok();
      posted = 0;
      if (batch.length) flush();
      waiting.set(++pings, ok);
      worker.postMessage({ t: 3, seq: pings });
    });
  } catch (_) {
    broken = true;
    worker = null;
  }
  return worker;
}

// The canvas's id in the worker (handing it over the first time), or 0:
// draw it on this thread.
export function dea_adopt(canvas) {
  if (canvas.__deaOffscreen !== undefined) return canvas.__deaOffscreen;
  let id = 0;
  if (start()) {
    try {
      const off = canvas.transferControlToOffscreen();
      id = nextId++;
      if (adopted.size >= KEEP) {
        for (const [k, el] of adopted) {
          if (!el.isConnected) { adopted.delete(k); worker.postMessage({ t: 2, id: k }); }
        }
      }
      adopted.set(id, canvas);
      worker.postMessage({ t: 0, id, canvas: off }, [off]);
    } catch (_) {
      id = 0;
    }
  }
  canvas.__deaOffscreen = id;
  return id;
}

// The pictures of one task's effects go in one message: waking the
// worker's thread is most of a post's cost.
let batch = [];
function flush() {
  const all = batch;
  batch = [];
  if (all.length === 1) worker.postMessage(all[0], [all[0].c.buffer]);
  else worker.postMessage({ t: 4, all }, all.map((m) => m.c.buffer));
}
export function dea_post(id, w, h, c, text) {
  if (batch.length === 0) queueMicrotask(flush);
  posted++;
  batch.push({ t: 1, id, w, h, c: c.slice(), text });
}
"#)]
extern "C" {
    /// Replays encoded commands on `ctx`; −1 when all were understood,
    /// else the index of the first one that was not (a bug in [`encode`]).
    fn dea_replay(ctx: &CanvasRenderingContext2d, commands: &[f64], text: &str) -> f64;
    /// The canvas's id in the drawing worker, handing it over at the first
    /// call; 0 if it is drawn on this thread.
    fn dea_adopt(canvas: &HtmlCanvasElement) -> u32;
    /// Posts a picture (backing store `w`×`h` device px) to the worker's
    /// canvas `id`.
    fn dea_post(id: u32, w: u32, h: u32, commands: &[f64], text: &str);
}

/// The command codes [`dea_replay`] understands.
mod cmd {
    pub const STROKE_STYLE: f64 = 1.0;
    pub const LINE_WIDTH: f64 = 2.0;
    pub const FILL_STYLE: f64 = 3.0;
    pub const FONT: f64 = 4.0;
    pub const ALIGN: f64 = 5.0;
    pub const BASELINE: f64 = 6.0;
    pub const BEGIN: f64 = 7.0;
    pub const MOVE: f64 = 8.0;
    pub const LINE: f64 = 9.0;
    pub const CLOSE: f64 = 10.0;
    pub const STROKE: f64 = 11.0;
    pub const FILL: f64 = 12.0;
    pub const FILL_RECT: f64 = 13.0;
    pub const CIRCLE: f64 = 14.0;
    pub const TEXT: f64 = 15.0;
    pub const TEXT_ROTATED: f64 = 16.0;
    pub const POLYLINE: f64 = 17.0;
}

/// A picture as [`dea_replay`]'s commands and texts.
#[derive(Default)]
struct Encoded {
    c: Vec<f64>,
    text: String,
    texts: usize,
}

impl Encoded {
    fn op(&mut self, code: f64, args: &[f64]) {
        self.c.push(code);
        self.c.extend_from_slice(args);
    }

    fn rgba(&mut self, code: f64, c: Rgba) {
        let (r, g, b) = c.rgb;
        self.op(code, &[f64::from(r), f64::from(g), f64::from(b), c.alpha]);
    }

    /// Adds a string to the text table; its index.
    fn string(&mut self, s: &str) -> f64 {
        if self.texts > 0 {
            self.text.push('\0');
        }
        // A NUL inside a label would split it; labels never hold one.
        self.text.extend(s.chars().filter(|&ch| ch != '\0'));
        self.texts += 1;
        (self.texts - 1) as f64
    }

    /// A polyline decimated to the pixel grid (a point in the same device
    /// pixel as the one before it adds nothing); one that stays in one
    /// pixel still paints its caps.
    fn polyline(&mut self, points: &[(i32, i32)], close: bool) {
        let Some(&first) = points.first() else { return };
        let at = self.c.len();
        self.op(
            cmd::POLYLINE,
            &[0.0, f64::from(first.0), f64::from(first.1)],
        );
        let mut last = first;
        let mut m = 1usize;
        for &p in &points[1..] {
            if p != last {
                self.c.push(f64::from(p.0));
                self.c.push(f64::from(p.1));
                last = p;
                m += 1;
            }
        }
        if m == 1 && points.len() > 1 && !close {
            self.c.push(f64::from(first.0));
            self.c.push(f64::from(first.1));
            m += 1;
        }
        self.c[at + 1] = m as f64;
        if close {
            self.op(cmd::CLOSE, &[]);
        }
    }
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
    fn stroke(&mut self, e: &mut Encoded, c: Rgba, w: u32) {
        if self.stroke != Some(c) {
            e.rgba(cmd::STROKE_STYLE, c);
            self.stroke = Some(c);
        }
        if self.width != Some(w) {
            e.op(cmd::LINE_WIDTH, &[f64::from(w)]);
            self.width = Some(w);
        }
    }

    fn fill(&mut self, e: &mut Encoded, c: Rgba) {
        if self.fill != Some(c) {
            e.rgba(cmd::FILL_STYLE, c);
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

/// Adds one stroke operation to the current path.
fn add_stroke(e: &mut Encoded, op: &Op) {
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
            e.op(cmd::MOVE, &[a.0, a.1]);
            e.op(cmd::LINE, &[b.0, b.1]);
        }
        Op::Path { points, .. } => e.polyline(points, false),
        Op::Rect {
            upper_left: (x0, y0),
            bottom_right: (x1, y1),
            ..
        } => {
            let (x0, y0, x1, y1) = (
                f64::from(*x0),
                f64::from(*y0),
                f64::from(*x1),
                f64::from(*y1),
            );
            e.op(cmd::MOVE, &[x0, y0]);
            e.op(cmd::LINE, &[x1, y0]);
            e.op(cmd::LINE, &[x1, y1]);
            e.op(cmd::LINE, &[x0, y1]);
            e.op(cmd::CLOSE, &[]);
        }
        _ => {}
    }
}

/// The picture's operations as replay commands, style set only where it
/// changes.
fn encode(pic: &Picture) -> Encoded {
    let mut e = Encoded::default();
    let mut st = State::default();
    let ops = &pic.ops;
    let mut i = 0;
    while i < ops.len() {
        if let Some(key) = stroke_key(&ops[i]) {
            st.stroke(&mut e, key.0, key.1);
            e.op(cmd::BEGIN, &[]);
            let mut j = i;
            while j < ops.len() && stroke_key(&ops[j]) == Some(key) {
                add_stroke(&mut e, &ops[j]);
                j += 1;
            }
            e.op(cmd::STROKE, &[]);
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
            crate::numerics::order::sort_by(&mut run, |a, b| {
                let (fa, fb) = (font_key(a), font_key(b));
                fa.0.total_cmp(&fb.0)
                    .then(fa.1.cmp(&fb.1))
                    .then(fa.2.cmp(fb.2))
                    .then(fa.3.cmp(fb.3))
            });
            for op in run {
                text(&mut e, &mut st, op);
            }
            i = j;
            continue;
        }
        match &ops[i] {
            Op::Pixel { at, color } => {
                st.fill(&mut e, *color);
                e.op(
                    cmd::FILL_RECT,
                    &[f64::from(at.0), f64::from(at.1), 1.0, 1.0],
                );
            }
            Op::Rect {
                upper_left: (x0, y0),
                bottom_right: (x1, y1),
                color,
                ..
            } => {
                // Filled (a stroked one is a stroke run above).
                st.fill(&mut e, *color);
                e.op(
                    cmd::FILL_RECT,
                    &[
                        f64::from(*x0),
                        f64::from(*y0),
                        f64::from(x1 - x0),
                        f64::from(y1 - y0),
                    ],
                );
            }
            Op::Polygon { points, color } => {
                if !points.is_empty() {
                    st.fill(&mut e, *color);
                    e.op(cmd::BEGIN, &[]);
                    e.polyline(points, true);
                    e.op(cmd::FILL, &[]);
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
                    st.fill(&mut e, *color);
                } else {
                    st.stroke(&mut e, *color, *width);
                }
                e.op(
                    cmd::CIRCLE,
                    &[f64::from(center.0), f64::from(center.1), f64::from(*radius)],
                );
                e.op(if *fill { cmd::FILL } else { cmd::STROKE }, &[]);
            }
            Op::Text { .. } | Op::Line { .. } | Op::Path { .. } => {}
        }
        i += 1;
    }
    e
}

fn draw(ctx: &CanvasRenderingContext2d, pic: &Picture) {
    let e = encode(pic);
    let stopped = dea_replay(ctx, &e.c, &e.text);
    debug_assert!(stopped < 0.0, "replay stopped at command {stopped}");
}

/// Draws one text op (style set only where it changes).
fn text(e: &mut Encoded, st: &mut State, op: &Op) {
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
        let f = e.string(&format!("{} {}px {}", font.style, font.size, font.family));
        e.op(cmd::FONT, &[f]);
        st.font = Some(font.clone());
    }
    if st.align != Some(*align) {
        let k = match align {
            Align::Left => 0.0,
            Align::Center => 1.0,
            Align::Right => 2.0,
        };
        e.op(cmd::ALIGN, &[k]);
        st.align = Some(*align);
    }
    if st.baseline != Some(*baseline) {
        let k = match baseline {
            Baseline::Top => 0.0,
            Baseline::Middle => 1.0,
            Baseline::Bottom => 2.0,
        };
        e.op(cmd::BASELINE, &[k]);
        st.baseline = Some(*baseline);
    }
    st.fill(e, *color);
    let (x, y) = (f64::from(at.0), f64::from(at.1));
    let t = e.string(text);
    if font.rotate == 0 {
        e.op(cmd::TEXT, &[t, x, y]);
    } else {
        e.op(cmd::TEXT_ROTATED, &[t, x, y, f64::from(font.rotate)]);
    }
}

/// What a text run is grouped by: size, rotation, style, family.
fn font_key(o: &Op) -> (f64, u16, &'static str, &str) {
    match o {
        Op::Text { font, .. } => (font.size, font.rotate, font.style, font.family.as_str()),
        _ => (0.0, 0, "", ""),
    }
}
