//! The actuator drawn to scale in its bent state (side view).
//!
//! The OPP film (inextensible, length l_opp) is clamped at the origin,
//! flat along +x, and bends towards +y into an arc of radius R = l_opp/θ
//! about (0, R). The layers lie on the convex side, at depth d below the
//! film: top layer [0, h_p0], chamber layer [h_p0, h_B0] (water in the
//! chamber), active layer [h_B0, h_B0 + h_a] with h_a = h_a0/λ1 (Eq. 3).
//! A point at arc length s and depth d is (0, R) + (R + d)(sin φ, −cos φ),
//! φ = s/R, so the mid-plane of the active layer has length
//! (R + h_B0 + h_a/2)θ = l, as in Eq. 4.
//!
//! Past one turn (θ > 360°) the arc would lie on itself; the model has no
//! self-contact. It is then drawn as a coil: each turn is moved outwards
//! by the laminate thickness so the turns can be counted, with a note.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::format::{eng, sig};
use super::layout::{place, text_height, text_width, Rect};
use super::palette::{ORANGE, SKY_BLUE};
use super::{nice_ceil, DrawResult, Scale, FONT, INK};
use crate::model::kinematics::active_thickness;
use crate::model::params::Geometry;

const MM: f64 = 1e3;
const PASSIVE: RGBColor = RGBColor(0xc9, 0xcd, 0xd4);
const FILM: RGBColor = RGBColor(0x2b, 0x2d, 0x42);
const CLAMP: RGBColor = RGBColor(0x6b, 0x6f, 0x7a);

/// What the drawing needs, in millimetres and radians.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shape {
    /// Bending angle θ, rad (negative: bent backwards, towards −y).
    pub theta_rad: f64,
    /// Film length l_opp, mm.
    pub l_opp: f64,
    /// Top and chamber layer thickness, mm.
    pub h_p0: f64,
    pub h_c0: f64,
    /// Deformed active-layer thickness h_a = h_a0/λ1, mm.
    pub h_a: f64,
}

impl Shape {
    /// The shape at angle θ with stretch λ1 (from the model's state).
    pub fn new(g: &Geometry, theta_rad: f64, lambda1: f64) -> Self {
        // θ < 0 (a tip load bending it backwards) is drawn bent the other
        // way: R = l_opp/θ is negative, the arc's centre below the film.
        let theta_rad = if theta_rad.is_finite() {
            theta_rad
        } else {
            0.0
        };
        let lambda1 = if lambda1.is_finite() && lambda1 > 0.0 {
            lambda1
        } else {
            1.0
        };
        Shape {
            theta_rad,
            l_opp: g.l_opp * MM,
            h_p0: g.h_p0 * MM,
            h_c0: g.h_c0 * MM,
            h_a: active_thickness(g, lambda1) * MM,
        }
    }

    /// The flat, unpowered actuator.
    pub fn flat(g: &Geometry) -> Self {
        Shape::new(g, 0.0, 1.0)
    }

    /// Total laminate thickness, mm.
    pub fn thickness(&self) -> f64 {
        self.h_p0 + self.h_c0 + self.h_a
    }

    /// Number of full turns, θ/2π.
    pub fn turns(&self) -> f64 {
        self.theta_rad.abs() / std::f64::consts::TAU
    }

    /// Whether the drawing is a coil (θ > 360°).
    pub fn coiled(&self) -> bool {
        self.theta_rad.abs() > std::f64::consts::TAU
    }

    /// Radius of the film arc, mm, signed as θ; None when flat.
    pub fn radius(&self) -> Option<f64> {
        (self.theta_rad.abs() > 1e-9).then(|| self.l_opp / self.theta_rad)
    }

    /// The point at arc length `s` (mm, along the film) and depth `d` (mm,
    /// below the film), including the coil offset when coiled.
    pub fn point(&self, s: f64, d: f64) -> (f64, f64) {
        match self.radius() {
            None => (s, -d),
            Some(r) => {
                let phi = s / r;
                let coil = if self.coiled() {
                    self.thickness() * phi / std::f64::consts::TAU
                } else {
                    0.0
                };
                let rr = r + d + coil;
                (rr * phi.sin(), r - rr * phi.cos())
            }
        }
    }

    /// Samples along the length: one per 5° of arc (the chord strays from
    /// the arc by R(1 − cos 2.5°) < 0.1 % of R, under a pixel at any scale
    /// this view uses), at least 32, at most 720, so drawing stays fast.
    /// A coil keeps one per 5°, 72 per turn (its turns are small circles:
    /// at 5 per turn, as a 720 cap gave 130 turns, it drew a star), up to
    /// 12 000. (It had at least 720: a coil just past one turn drew ten
    /// times the points of the arc just before it, and the few-turn coils
    /// of 13–20 kV were the page's slowest V moves.)
    fn samples(&self) -> usize {
        if self.coiled() {
            ((self.turns() * 72.0).ceil() as usize).clamp(72, 12_000)
        } else {
            ((self.theta_rad.abs().to_degrees() / 5.0) as usize).clamp(32, 720)
        }
    }

    /// Outline of the band between depths `d0` < `d1`, as a closed polygon.
    pub fn band(&self, d0: f64, d1: f64) -> Vec<(f64, f64)> {
        let n = self.samples();
        let mut pts = Vec::with_capacity(2 * n + 2);
        for i in 0..=n {
            pts.push(self.point(self.l_opp * i as f64 / n as f64, d0));
        }
        for i in (0..=n).rev() {
            pts.push(self.point(self.l_opp * i as f64 / n as f64, d1));
        }
        pts
    }

    /// The tip of the film, mm.
    pub fn tip(&self) -> (f64, f64) {
        self.point(self.l_opp, 0.0)
    }

    /// Words under the drawing: the angle, radius and, when coiled, how
    /// it is drawn.
    /// The angle and the radius are formatted as the readouts format
    /// them (θ to 4 figures, R with an SI prefix), so the two agree.
    pub fn note(&self) -> String {
        let deg = sig(self.theta_rad.to_degrees(), 4);
        match self.radius() {
            None => "flat (θ = 0), drawn to scale".to_string(),
            Some(r) if self.coiled() => {
                // The outermost turn: the arc radius plus one laminate
                // thickness per turn.
                let across = 2.0 * (r + self.thickness() * (self.turns() + 1.0));
                format!(
                    "θ = {deg}° ≈ {} turns; the film's arc radius is R = {}. The model has no \
                     self-contact: drawn as a coil, each turn moved out by the laminate \
                     thickness ({}), about {} across",
                    sig(self.turns(), 4),
                    eng(r * 1e-3, "m", 4),
                    eng(self.thickness() * 1e-3, "m", 3),
                    eng(across * 1e-3, "m", 3)
                )
            }
            Some(r) if r < 0.0 => format!(
                "θ = {deg}°: bent backwards by the load, R = {}, drawn to scale",
                eng(-r * 1e-3, "m", 4)
            ),
            Some(r) => format!("θ = {deg}°, R = {}, drawn to scale", eng(r * 1e-3, "m", 4)),
        }
    }
}

/// The layers' colours and names, film first, as the legend shows them.
pub const LAYERS: [(RGBColor, &str); 4] = [
    (FILM, "OPP film"),
    (PASSIVE, "passive elastomer"),
    (SKY_BLUE, "chamber (water)"),
    (ORANGE, "active layer"),
];

/// Draws the clamp, the flat outline, the layers, the film and the tip, a
/// scale bar, and the legend and note.
pub fn draw<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, shape: &Shape) -> DrawResult<DB> {
    draw_with(area, shape, true, Scale::ONE)
}

/// [`draw`], with the legend and note only if `annotate` (the web page
/// shows both in HTML).
pub fn draw_with<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    shape: &Shape,
    annotate: bool,
    sc: Scale,
) -> DrawResult<DB> {
    draw_compare(area, shape, None, annotate, sc)
}

/// The window (mm) for a drawing whose bounding box is `bx` × `by` on a
/// plot of `px` pixels: one scale on both axes, rounded up on the ladder
/// 1, 1.5, 2, 3, 5, 7.5 × 10ᵏ mm per px, and the window's corner on a
/// grid of a tenth of its size. So a drag redraws the actuator at one
/// scale (the scale bar keeps its length) and moves the view in steps,
/// not a little on every input, while the box stays inside.
fn steady_view(
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    (w_px, h_px): (f64, f64),
) -> ((f64, f64), (f64, f64)) {
    let need = ((x1 - x0) / w_px).max((y1 - y0) / h_px);
    if !(need.is_finite() && need > 0.0) {
        return ((x0, x1), (y0, y1));
    }
    let scale = super::steady::ladder_up(need);
    let place = |lo: f64, hi: f64, span: f64| {
        let q = span / 10.0;
        let a = ((0.5 * (lo + hi) - 0.5 * span) / q).floor() * q;
        // Snapping down may leave the top out: then the top sets it.
        let a = if a + span < hi { hi - span } else { a };
        (a, a + span)
    };
    (place(x0, x1, scale * w_px), place(y0, y1, scale * h_px))
}

/// [`draw_with`] and the outline of the design pinned as A (A/B
/// comparison), dashed, labelled A at its tip, on the same scale.
pub fn draw_compare<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    shape: &Shape,
    pinned: Option<&Shape>,
    annotate: bool,
    sc: Scale,
) -> DrawResult<DB> {
    area.fill(&WHITE)?;
    let t0 = shape.h_p0 + shape.h_c0 + shape.h_a;
    let clamp = [
        (-0.06 * shape.l_opp, 0.4 * t0 + 1.0),
        (0.0, -(1.4 * t0) - 1.0),
    ];
    let hb = shape.h_p0 + shape.h_c0;
    let layers = [
        (0.0, shape.h_p0, PASSIVE),
        (shape.h_p0, hb, SKY_BLUE),
        (hb, hb + shape.h_a, ORANGE),
    ];
    let polys: Vec<(Vec<(f64, f64)>, RGBColor)> = layers
        .iter()
        .map(|&(d0, d1, c)| (shape.band(d0, d1), c))
        .collect();
    // A's whole section as one closed outline.
    let outline_a: Option<Vec<(f64, f64)>> = pinned.map(|a| {
        let mut p = a.band(0.0, a.h_p0 + a.h_c0 + a.h_a);
        if let Some(&first) = p.first() {
            p.push(first);
        }
        p
    });

    // Bounding box of everything drawn, in mm.
    let (mut x0, mut x1, mut y0, mut y1) = (clamp[0].0, shape.l_opp, clamp[1].1, clamp[0].1);
    for p in polys.iter().map(|(p, _)| p).chain(outline_a.iter()) {
        for &(x, y) in p {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    // Room for the note and legend (top) and the scale bar (bottom).
    let (w_px, h_px) = area.dim_in_pixel();
    let top = sc.u(if annotate { 50 } else { 12 });
    let (w_px, h_px) = (
        (w_px as f64 - 2.0 * f64::from(sc.u(10))).max(10.0),
        (h_px as f64 - f64::from(sc.u(30)) - f64::from(top)).max(10.0),
    );
    let pad = 0.04 * (x1 - x0).max(y1 - y0);
    let (x0, x1, y0, y1) = (x0 - pad, x1 + pad, y0 - pad, y1 + pad);
    let ((x0, x1), (y0, y1)) = steady_view((x0, x1), (y0, y1), (w_px, h_px));

    let mut chart = ChartBuilder::on(area)
        .margin_left(sc.u(10))
        .margin_right(sc.u(10))
        .margin_top(top)
        .margin_bottom(sc.u(30))
        .build_cartesian_2d(x0..x1, y0..y1)?;
    super::record::note_axes(&chart);

    // The unpowered actuator, for comparison.
    // A solid hairline, not dashed: plotters strokes every dash as its own
    // path, which costs a hundred canvas calls per redraw.
    chart.draw_series(std::iter::once(PathElement::new(
        vec![
            (0.0, 0.0),
            (shape.l_opp, 0.0),
            (shape.l_opp, -t0),
            (0.0, -t0),
            (0.0, 0.0),
        ],
        INK.mix(0.3).stroke_width(sc.u(1)),
    )))?;
    if let (Some(a), Some(o)) = (pinned, &outline_a) {
        // Labelled at A's tip (the outline ends back at the base).
        let pieces = [o.clone()];
        super::ghost::draw_pinned(area, chart.plotting_area(), &pieces, Some(a.tip()), sc)?;
    }
    // The clamp first: a coil that winds back over the base is drawn on top.
    chart.draw_series(std::iter::once(Rectangle::new(clamp, CLAMP.filled())))?;
    for (p, c) in &polys {
        chart.draw_series(std::iter::once(Polygon::new(p.clone(), c.filled())))?;
    }
    // Film: a line on the concave side (its 20 µm thickness is neglected).
    let n = shape.samples();
    chart.draw_series(std::iter::once(PathElement::new(
        (0..=n)
            .map(|i| shape.point(shape.l_opp * i as f64 / n as f64, 0.0))
            .collect::<Vec<_>>(),
        FILM.stroke_width(sc.u(2)),
    )))?;
    let tip = shape.tip();
    chart.draw_series(std::iter::once(Circle::new(tip, sc.u(5), INK.filled())))?;
    let (tx, ty) = chart.backend_coord(&tip);
    let font = (FONT, sc.font(13.0)).into_font().color(&INK);
    // Beside the tip, on the first side clear of the clamp and the dot
    // (issue 20 #11: a coil's tip near the base put "tip" on the clamp).
    let (cx0, cy0) = chart.backend_coord(&clamp[0]);
    let (cx1, cy1) = chart.backend_coord(&clamp[1]);
    let r = sc.i(6);
    let avoid = [
        Rect {
            x0: cx0.min(cx1),
            y0: cy0.min(cy1),
            x1: cx0.max(cx1),
            y1: cy0.max(cy1),
        },
        Rect {
            x0: tx - r,
            y0: ty - r,
            x1: tx + r,
            y1: ty + r,
        },
    ];
    let size = (text_width("tip", sc.font(13.0)), text_height(sc.font(13.0)));
    let (aw, ah) = area.dim_in_pixel();
    let bounds = Rect {
        x0: sc.i(2),
        y0: sc.i(2),
        x1: aw as i32 - sc.i(2),
        y1: ah as i32 - sc.i(2),
    };
    let g = sc.i(8);
    // The usual spot first, then the four sides at growing distances
    // (a tip on the clamp's corner has no room at 8 px).
    let mut cands = vec![
        (tx + g, ty - sc.i(16)),
        (tx + g, ty + g),
        (tx - g - size.0, ty - sc.i(16)),
        (tx - g - size.0, ty + g),
    ];
    for d in [8, 16, 28, 44, 64].map(|d| sc.i(d)) {
        cands.extend([
            (tx - size.0 / 2, ty - d - size.1),
            (tx - size.0 / 2, ty + d),
            (tx + d, ty - size.1 / 2),
            (tx - d - size.0, ty - size.1 / 2),
        ]);
    }
    let at = place(&cands, size, bounds, &avoid);
    area.draw(&Text::new("tip".to_string(), at, font.clone()))?;

    // Scale bar: a round length near a fifth of the view width.
    let bar = {
        let target = 0.2 * (x1 - x0);
        let c = nice_ceil(target);
        if c > 1.5 * target {
            c / 2.0
        } else {
            c
        }
    };
    let (bx0, by) = chart.backend_coord(&(x1 - pad - bar, y0));
    let (bx1, _) = chart.backend_coord(&(x1 - pad, y0));
    let by = by + sc.i(14);
    area.draw(&PathElement::new(
        vec![(bx0, by), (bx1, by)],
        INK.stroke_width(sc.u(3)),
    ))?;
    area.draw(&Text::new(
        format!("{bar} mm"),
        (bx0, by - sc.i(18)),
        font.clone(),
    ))?;

    if !annotate {
        return Ok(());
    }
    // Legend swatches and the note, top-left, at fixed offsets.
    let mut x = sc.i(12);
    for (c, label) in LAYERS {
        area.draw(&Rectangle::new(
            [(x, sc.i(8)), (x + sc.i(14), sc.i(20))],
            c.filled(),
        ))?;
        area.draw(&Text::new(
            label.to_string(),
            (x + sc.i(19), sc.i(7)),
            font.clone(),
        ))?;
        x += sc.i(30 + 7 * label.chars().count() as i32);
    }
    let note = shape.note();
    // Split the note into lines of about 90 characters.
    let mut lines = vec![String::new()];
    for word in note.split(' ') {
        if lines.last().map_or(0, |l| l.chars().count()) + word.chars().count() > 90 {
            lines.push(String::new());
        }
        let l = lines.last_mut().expect("non-empty");
        if !l.is_empty() {
            l.push(' ');
        }
        l.push_str(word);
    }
    for (i, l) in lines.iter().take(2).enumerate() {
        area.draw(&Text::new(
            l.clone(),
            (sc.i(12), sc.i(27 + 15 * i as i32)),
            (FONT, sc.font(12.0)).into_font().color(&INK),
        ))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Params;
    use crate::plot::test_util::svg;

    fn geom() -> Geometry {
        Params::default().validate().unwrap().geometry
    }

    /// Issue 20 #11: "tip" sat on the clamp when the film coils back
    /// over its base. Over a turn and a half and two chart sizes, the
    /// label's box stays off the clamp's.
    #[test]
    fn the_tip_label_stays_off_the_clamp() {
        use crate::plot::record::{record, Op};
        let g = geom();
        for deg in (0..=540).step_by(5) {
            let s = Shape::new(&g, f64::from(deg).to_radians(), 1.2);
            for size in [(560, 300), (330, 200)] {
                let (pic, r) = record(size, |a| draw_with(a, &s, false, Scale::ONE));
                r.unwrap();
                let clamp = pic
                    .ops
                    .iter()
                    .find_map(|op| match op {
                        Op::Rect {
                            upper_left: (x0, y0),
                            bottom_right: (x1, y1),
                            color,
                            fill: true,
                            ..
                        } if color.rgb == (CLAMP.0, CLAMP.1, CLAMP.2) => Some(Rect {
                            x0: *x0,
                            y0: *y0,
                            x1: *x1,
                            y1: *y1,
                        }),
                        _ => None,
                    })
                    .unwrap();
                let t = pic.texts().into_iter().find(|t| t.text == "tip").unwrap();
                let b = Rect {
                    x0: t.at.0,
                    y0: t.at.1,
                    x1: t.at.0 + text_width("tip", t.size),
                    y1: t.at.1 + text_height(t.size),
                };
                assert!(
                    !b.overlaps(&clamp),
                    "{deg}°, {size:?}: {b:?} on the clamp {clamp:?}"
                );
            }
        }
    }

    #[test]
    fn a_slow_bend_is_drawn_at_a_few_scales_with_the_shape_inside() {
        // θ from 0 to 6 rad in 400 steps, as a V drag: the window's
        // scale changes only on the ladder's rungs (at most 1.67 apart),
        // and every window holds the whole drawing.
        let g = geom();
        let (mut scales, mut last) = (0, None);
        for i in 0..=400 {
            let sh = Shape::new(&g, 6.0 * f64::from(i) / 400.0, 1.0);
            let pts = sh.band(0.0, sh.thickness());
            let fold = |f: fn(f64, f64) -> f64, init: f64, k: usize| {
                pts.iter()
                    .map(|p| if k == 0 { p.0 } else { p.1 })
                    .fold(init, f)
            };
            let bx = (
                fold(f64::min, -0.06 * sh.l_opp, 0),
                fold(f64::max, sh.l_opp, 0),
            );
            let by = (fold(f64::min, -1.0, 1), fold(f64::max, 1.0, 1));
            let ((x0, x1), (y0, y1)) = steady_view(bx, by, (540.0, 240.0));
            assert!(x0 <= bx.0 && x1 >= bx.1 && y0 <= by.0 && y1 >= by.1, "{i}");
            // One scale on both axes.
            assert!(((x1 - x0) / 540.0 / ((y1 - y0) / 240.0) - 1.0).abs() < 1e-12);
            let s = (x1 - x0) / 540.0;
            if last != Some(s) {
                scales += 1;
            }
            last = Some(s);
        }
        // The box's size changes by a factor of about 3 over the bend:
        // a handful of rungs, against one change per input before.
        assert!(scales <= 8, "{scales} scales over 401 inputs");
    }

    #[test]
    fn the_pinned_designs_outline_is_drawn_dashed() {
        let b = Shape::new(&geom(), 0.7, 1.05);
        let a = Shape::new(&geom(), 1.6, 1.2);
        let with = svg(560, 300, |ar| {
            draw_compare(ar, &b, Some(&a), false, Scale::ONE).unwrap();
        });
        let without = svg(560, 300, |ar| {
            draw_with(ar, &b, false, Scale::ONE).unwrap();
        });
        assert!(crate::plot::ghost::shows_pinned(&with));
        assert!(!crate::plot::ghost::shows_pinned(&without));
    }

    #[test]
    fn film_keeps_its_length_and_the_tip_matches_the_model() {
        let g = geom();
        for theta in [0.0, 0.72, 3.0, 6.0] {
            let s = Shape::new(&g, theta, 1.0);
            let (x, y) = s.tip();
            let (mx, my, _) = crate::model::kinematics::tip(&g, theta);
            assert!(
                (x - mx * MM).abs() < 1e-9 && (y - my * MM).abs() < 1e-9,
                "θ={theta}"
            );
            // Polyline length of the film ≈ l_opp.
            let n = 2000;
            let len: f64 = (0..n)
                .map(|i| {
                    let a = s.point(s.l_opp * i as f64 / n as f64, 0.0);
                    let b = s.point(s.l_opp * (i + 1) as f64 / n as f64, 0.0);
                    (b.0 - a.0).hypot(b.1 - a.1)
                })
                .sum();
            assert!((len - 60.0).abs() < 1e-3, "{len}");
        }
    }

    #[test]
    fn active_midplane_length_is_eq4() {
        // At the equilibrium the drawn active mid-plane has length l(θ).
        let p = Params::default();
        let m = p.model(Default::default()).unwrap();
        let st = m
            .solve(p.v_kv, &Default::default())
            .state()
            .cloned()
            .unwrap();
        let s = Shape::new(&m.design.geometry, st.theta_rad, st.lambda1);
        let d = s.h_p0 + s.h_c0 + 0.5 * s.h_a;
        let arc = (s.radius().unwrap() + d) * st.theta_rad;
        assert!((arc - st.l_m * MM).abs() < 1e-9, "{arc} vs {}", st.l_m * MM);
    }

    #[test]
    fn coil_note_and_drawing() {
        let g = geom();
        let s = Shape::new(&g, 3100f64.to_radians(), 1.9);
        assert!(s.coiled());
        assert!(s.note().contains("8.611 turns"), "{}", s.note());
        assert!(s.note().contains("R = 1.109 mm"), "{}", s.note());
        // 130 turns (the opp/100 kV link): 72 samples a turn, so the
        // polyline's corners turn by 5°, not 65° (the star).
        let many = Shape::new(&g, 46734f64.to_radians(), 3.0);
        assert!(
            many.samples() as f64 >= 72.0 * many.turns(),
            "{}",
            many.samples()
        );
        let pts = many.band(0.0, 0.1);
        assert_eq!(pts.len(), 2 * many.samples() + 2);
        // One per 5° on both sides of one turn: no jump in cost (or look)
        // where the arc becomes a coil.
        let before = Shape::new(&g, 359f64.to_radians(), 1.5);
        let after = Shape::new(&g, 361f64.to_radians(), 1.5);
        assert!(!before.coiled() && after.coiled());
        assert!(
            after.samples() <= before.samples() + 2,
            "{} vs {}",
            after.samples(),
            before.samples()
        );
        assert_eq!(s.samples(), (8.611f64 * 72.0).ceil() as usize);
        let out = svg(640, 360, |a| draw(a, &s).unwrap());
        assert!(out.contains("self-contact") && out.contains("<polygon"));
        assert!(!out.contains("NaN"));
        let flat = svg(640, 360, |a| draw(a, &Shape::flat(&g)).unwrap());
        assert!(flat.contains("flat (θ = 0)"));
        assert!(!flat.contains("NaN"));
    }

    #[test]
    fn a_negative_angle_is_drawn_bent_the_other_way() {
        let g = crate::model::Params::default().validate().unwrap().geometry;
        let s = Shape::new(&g, -0.4, 0.98);
        let (x, y) = s.tip();
        assert!(s.radius().unwrap() < 0.0);
        // The inextensible film: the tip lies on an arc of length l_opp.
        let r = g.l_opp * MM / 0.4;
        assert!((x - r * 0.4f64.sin()).abs() < 1e-9 && (y + r * (1.0 - 0.4f64.cos())).abs() < 1e-9);
        assert!(s.note().contains("backwards"));
        let svg =
            super::super::test_util::svg(400, 300, |a| draw_with(a, &s, true, Scale::ONE).unwrap());
        assert!(!svg.contains("NaN"));
    }
}
