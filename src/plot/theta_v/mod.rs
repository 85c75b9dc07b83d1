//! Bending angle θ against voltage V along the stable branch from V = 0:
//! the chart of [`ThetaVCurve`] (its data from
//! [`theta_v_curve`](crate::analysis::curves::theta_v_curve), which ends
//! where the branch ends, approaching a fold so its steep final rise
//! θ ∝ θ_f − c√(V_f − V) is drawn, not cut off at the last grid voltage).

//!
//! One job a file: the axis windows and zoom maths ([`window`]), the
//! labels at the branch's end ([`labels`]), the marker that follows the
//! slider ([`marker`]); the frames and the drawing here. The ghost and
//! pinned styles every chart shares are in [`super::ghost`].

pub mod frame;
pub mod labels;
pub mod marker;
pub mod window;

pub use frame::{frame, log_frame};
use frame::{inset, tick_counts, y_area, FONT_PX};
use labels::{end_geometry, end_labels};
pub use marker::{draw_marker, marker_px, Edge, MarkerPx, OffScale};
pub use window::{
    branch_note, Axes, LogView, Window, LIMIT_HEADROOM, LOG_V_MIN_FRACTION, QUADRATIC_CAPTION,
    WORKING_THETA_DEG,
};

use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::format::sig;
use super::ghost::{draw_pinned, GHOST};
use super::layout::{
    clip_polyline, place, plot_rect, text_height, text_width, Label, Layout, Rect,
};
use super::palette::{BLUE, VERMILLION};
use super::{tick, DrawResult, Scale, FONT, GRID, INK};
use crate::analysis::curves::ThetaVCurve;

/// What the chart shows besides the curve: a faded copy of another curve
/// (the design before an effect was switched off), and the curve of the
/// design pinned as A in an A/B comparison (dashed, labelled A).
#[derive(Clone, Copy, Debug, Default)]
pub struct Extras<'a> {
    pub ghost: Option<&'a ThetaVCurve>,
    pub pinned: Option<&'a ThetaVCurve>,
}

/// Draws the whole chart: [`draw_base`] then [`draw_marker`].
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    curve: &ThetaVCurve,
    axes: Axes,
    window: &Window,
    current_v_kv: f64,
    current_theta_deg: Option<f64>,
) -> DrawResult<DB> {
    draw_base(area, curve, axes, window, Extras::default(), Scale::ONE)?;
    draw_marker(
        area,
        curve,
        axes,
        window,
        Scale::ONE,
        current_v_kv,
        current_theta_deg,
    )
}

/// The layer that depends only on the curve and the window: axes, the
/// branch, the fold and the region without equilibrium; on log–log axes
/// also the slope-2 reference line and its caption. Returns where its
/// text went.
pub fn draw_base<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    curve: &ThetaVCurve,
    axes: Axes,
    window: &Window,
    extras: Extras<'_>,
    sc: Scale,
) -> Result<Layout, DrawingAreaErrorKind<DB::ErrorType>> {
    area.fill(&WHITE)?;
    let w = *window;
    let (y_w, widest) = y_area(&w, axes);
    let mut layout = Layout {
        y_area: sc.i(y_w.max(46)),
        y_tick_widest: widest,
        ..Layout::default()
    };
    let on = On {
        curve,
        axes,
        w: &w,
        extras,
        sc,
    };
    match axes {
        Axes::Linear => axes_then_branch(area, frame(area, &w, sc)?, on, &mut layout)?,
        Axes::LogLog => axes_then_branch(area, log_frame(area, &w, sc)?, on, &mut layout)?,
    }
    Ok(layout)
}

/// What the layers over the frame draw: the curve on its axes and
/// window, with the extras, at a scale.
#[derive(Clone, Copy)]
struct On<'a> {
    curve: &'a ThetaVCurve,
    axes: Axes,
    w: &'a Window,
    extras: Extras<'a>,
    sc: Scale,
}

/// On either axes' frame: the mesh (linear axes: as many ticks as fit;
/// log–log: 7 and 8), on log–log axes the slope-2 reference line and its
/// caption ([`log_reference`]), then the branch ([`draw_branch`]).
fn axes_then_branch<DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    mut chart: ChartContext<'_, DB, Cartesian2d<X, Y>>,
    on: On<'_>,
    layout: &mut Layout,
) -> DrawResult<DB>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let On {
        curve,
        axes,
        w,
        extras,
        sc,
    } = on;
    let ((nx, ny), (x_desc, y_desc)) = match axes {
        Axes::Linear => (tick_counts(w, plot_rect(&chart), sc), ("V (kV)", "θ (deg)")),
        Axes::LogLog => ((7, 8), ("V (kV, log)", "θ (deg, log)")),
    };
    let label_style = (FONT, sc.font(FONT_PX)).into_font().color(&INK);
    let desc_style = (FONT, sc.font(14.0)).into_font().color(&INK);
    chart
        .configure_mesh()
        .light_line_style(TRANSPARENT)
        .bold_line_style(GRID)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .axis_style(INK)
        .x_labels(nx)
        .y_labels(ny)
        .label_style(label_style)
        .axis_desc_style(desc_style)
        .x_desc(x_desc)
        .y_desc(y_desc)
        .draw()?;
    let plot = plot_rect(&chart);
    layout.plot = Some(plot);
    if axes == Axes::LogLog {
        log_reference(area, &mut chart, curve, w, plot, sc, layout)?;
    }
    draw_branch(area, &mut chart, curve, axes, w, extras, plot, sc, layout)
}

/// On log–log axes: the slope-2 reference line with "slope 2" beside it
/// and its caption, or a note where the branch has nothing to show on
/// log axes; the labels into `layout`, and drawn.
#[allow(clippy::too_many_arguments)]
fn log_reference<DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    chart: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    curve: &ThetaVCurve,
    w: &Window,
    plot: Rect,
    sc: Scale,
    layout: &mut Layout,
) -> DrawResult<DB>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let font_px = sc.font(FONT_PX);
    let font = (FONT, font_px).into_font().color(&INK);
    let caption_at = (plot.x0 + sc.i(8), plot.y0 + sc.i(6));
    let view = LogView::of(curve);
    match view.quadratic_reference() {
        Some(line) => {
            let mapped: Vec<(f64, f64)> =
                line.iter().map(|&(v, t)| (v.log10(), t.log10())).collect();
            for piece in clip_polyline(&mapped, log_range(w.v), log_range(w.theta)) {
                let piece: Vec<(f64, f64)> = piece
                    .into_iter()
                    .map(|(a, b)| (10f64.powf(a), 10f64.powf(b)))
                    .collect();
                chart.draw_series(std::iter::once(DashedPathElement::new(
                    piece,
                    sc.u(6),
                    sc.u(4),
                    VERMILLION.stroke_width(sc.u(2)),
                )))?;
            }
            let caption = Label {
                text: QUADRATIC_CAPTION.to_string(),
                x: caption_at.0,
                y: caption_at.1,
                font_px,
            };
            // "slope 2" just above the line's middle, clear of the caption.
            let mid = (
                (line[0].0 * line[1].0).sqrt(),
                (line[0].1 * line[1].1).sqrt(),
            );
            if w.has_v(mid.0) && w.has_theta(mid.1) {
                let (mx, my) = chart.backend_coord(&mid);
                let size = (text_width("slope 2", font_px), text_height(font_px));
                let at = place(
                    &[
                        (mx - size.0 - sc.i(8), my - size.1 - sc.i(4)),
                        (mx + sc.i(8), my + sc.i(4)),
                    ],
                    size,
                    inset(plot, sc.i(2)),
                    &[caption.rect()],
                );
                layout.labels.push(Label {
                    text: "slope 2".into(),
                    x: at.0,
                    y: at.1,
                    font_px,
                });
            }
            layout.labels.push(caption);
        }
        None => layout.labels.push(Label {
            text: match curve.end {
                Some((v_end, _)) if v_end < w.v.0 => {
                    format!("the branch ends at {} kV, left of this axis", sig(v_end, 4))
                }
                _ => "θ = 0 at every V: nothing to show on log axes".into(),
            },
            x: caption_at.0,
            y: caption_at.1,
            font_px,
        }),
    }
    for l in &layout.labels {
        area.draw(&Text::new(l.text.clone(), (l.x, l.y), font.clone()))?;
    }
    Ok(())
}

/// log10 of both ends.
fn log_range((a, b): (f64, f64)) -> (f64, f64) {
    (a.log10(), b.log10())
}

/// The points of a curve that can be drawn on `axes` (θ > 0 and V > 0 on
/// log axes), cut to the window; in data units.
fn visible(points: &[(f64, f64)], axes: Axes, w: &Window) -> Vec<Vec<(f64, f64)>> {
    match axes {
        Axes::Linear => clip_polyline(points, w.v, w.theta),
        Axes::LogLog => {
            let mapped: Vec<(f64, f64)> = points
                .iter()
                .filter(|p| p.0 > 0.0 && p.1 > 0.0 && p.1.is_finite())
                .map(|&(v, t)| (v.log10(), t.log10()))
                .collect();
            clip_polyline(&mapped, log_range(w.v), log_range(w.theta))
                .into_iter()
                .map(|p| {
                    p.into_iter()
                        .map(|(a, b)| (10f64.powf(a), 10f64.powf(b)))
                        .collect()
                })
                .collect()
        }
    }
}

/// The branch on either axes: the ghost, the shaded region past its end
/// with the pull-in (or runaway) label, the curve, and the end point.
#[allow(clippy::too_many_arguments)]
fn draw_branch<DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    chart: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    curve: &ThetaVCurve,
    axes: Axes,
    w: &Window,
    extras: Extras<'_>,
    plot: Rect,
    sc: Scale,
    layout: &mut Layout,
) -> DrawResult<DB>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let font = (FONT, sc.font(FONT_PX)).into_font().color(&INK);
    if let Some(g) = extras.ghost {
        for piece in visible(&g.points, axes, w) {
            chart.draw_series(std::iter::once(PathElement::new(
                piece,
                GHOST.stroke_width(sc.u(3)),
            )))?;
        }
    }
    if let Some(p) = extras.pinned {
        draw_pinned(
            area,
            chart.plotting_area(),
            &visible(&p.points, axes, w),
            None,
            sc,
        )?;
    }
    if let Some((v_end, _)) = curve.end {
        if v_end < w.v.1 {
            // Past the end: no equilibrium. Shade it.
            chart.draw_series(std::iter::once(Rectangle::new(
                [(v_end.max(w.v.0), w.theta.0), (w.v.1, w.theta.1)],
                RGBColor(0xf3, 0xf0, 0xec).filled(),
            )))?;
        }
        let (end_px, band) = end_geometry(chart, curve, w);
        let avoid: Vec<Rect> = layout.labels.iter().map(Label::rect).collect();
        for l in end_labels(curve, plot, end_px, band, &avoid, sc) {
            area.draw(&Text::new(l.text.clone(), (l.x, l.y), font.clone()))?;
            layout.labels.push(l);
        }
    }
    for piece in visible(&curve.points, axes, w) {
        chart.draw_series(std::iter::once(PathElement::new(
            piece,
            BLUE.stroke_width(sc.u(2)),
        )))?;
    }
    if let Some((v, t)) = curve.end {
        if w.has_v(v) && w.has_theta(t) {
            chart.draw_series(std::iter::once(Circle::new(
                (v, t),
                sc.u(5),
                VERMILLION.filled(),
            )))?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::curves::theta_v_curve;
    use crate::model::{Params, Scene};
    use crate::numerics::solver::Options;
    use crate::plot::test_util::svg;

    fn curve(v_max: f64) -> ThetaVCurve {
        let m = Params::default().model(Scene::default()).unwrap();
        theta_v_curve(&m, v_max, 241, &Options::default())
    }

    fn auto(c: &ThetaVCurve, axes: Axes) -> Window {
        Window::auto(c, None, axes, None)
    }

    fn layout(c: &ThetaVCurve, axes: Axes, w: &Window, size: (u32, u32)) -> Layout {
        let mut out = None;
        svg(size.0, size.1, |a| {
            out = Some(draw_base(a, c, axes, w, Extras::default(), Scale::ONE).unwrap())
        });
        out.unwrap()
    }

    #[test]
    fn ends_at_the_fold() {
        let c = curve(25.0);
        let (v_end, theta_end) = c.end.expect("fold at 20.05 kV is inside 0..25");
        assert!((v_end - 20.05).abs() < 0.01, "{v_end}");
        assert!(theta_end > 3000.0 && theta_end < 3200.0, "{theta_end}");
        assert_eq!(*c.points.last().unwrap(), (v_end, theta_end));
        assert!(c.points.len() >= 200, "{}", c.points.len());
        for w in c.points.windows(2) {
            assert!(w[1].0 > w[0].0 && w[1].1 >= w[0].1, "{w:?}");
        }
        let p = c.points.iter().find(|p| (p.0 - 5.0).abs() < 1e-9).unwrap();
        assert!((p.1 - 41.333).abs() < 0.01);
        let before = c.points[c.points.len() - 2];
        assert!(before.1 > 0.9 * theta_end, "{before:?}");
    }

    #[test]
    fn below_the_fold_no_end_is_drawn() {
        let c = curve(10.0);
        assert!(c.end.is_none());
        assert_eq!(c.points.len(), 241);
        assert_eq!(c.theta_axis_max(), 200.0);
    }

    #[test]
    fn no_electric_term_gives_a_flat_line() {
        let m = Params::default()
            .model(Scene::of(&[
                crate::model::Effect::Strain,
                crate::model::Effect::Bending,
            ]))
            .unwrap();
        let c = theta_v_curve(&m, 25.0, 200, &Options::default());
        assert!(c.end.is_none());
        assert!(c.points.iter().all(|p| p.1 == 0.0));
    }

    #[test]
    fn marker_on_the_chart_is_a_ring_on_the_state() {
        let c = curve(25.0);
        let w = auto(&c, Axes::Linear);
        let m = marker_px(&c, Axes::Linear, &w, (640, 360), Scale::ONE, 0.0, Some(0.0)).unwrap();
        let plot = layout(&c, Axes::Linear, &w, (640, 360)).plot.unwrap();
        // V = 0 is the left edge of the plotting area, θ = 0 its bottom.
        // (The pixel range's end is exclusive: the last row is y1 − 1.)
        let (rx, ry) = m.ring.unwrap();
        assert!(rx == plot.x0 && (plot.y1 - ry).abs() <= 1, "{m:?} {plot:?}");
        assert!(m.off.is_none());
        let m5 = marker_px(
            &c,
            Axes::Linear,
            &w,
            (640, 360),
            Scale::ONE,
            5.0,
            Some(41.3),
        )
        .unwrap();
        let (x, y) = m5.ring.unwrap();
        assert!(x > plot.x0 && y < plot.y1 && y > plot.y0);
        // The dashed line runs from the axis up to the ring, not above it.
        let (lx, top, bottom) = m5.line.unwrap();
        assert!(lx == x && (plot.y1 - bottom).abs() <= 1);
        assert!(top > y);
    }

    #[test]
    fn off_the_chart_the_marker_is_an_arrow_with_the_value() {
        // ?vmax=1: V = 5 kV is right of the chart.
        let c = curve(1.0);
        let w = auto(&c, Axes::Linear);
        let m = marker_px(
            &c,
            Axes::Linear,
            &w,
            (640, 360),
            Scale::ONE,
            5.0,
            Some(41.33),
        )
        .unwrap();
        assert!(m.ring.is_none() && m.line.is_none(), "{m:?}");
        let off = m.off.unwrap();
        assert_eq!(off.edge, Edge::Right);
        assert_eq!(off.label.text, "V = 5.000 kV, θ = 41.33° →");
        // ?loglog=1&V=0.1 and V=0: left of the log axis (which starts at 0.25 kV).
        let c = curve(25.0);
        let w = auto(&c, Axes::LogLog);
        for v in [0.1, 0.0] {
            let t = if v == 0.0 { 0.0 } else { 0.0165 };
            let m = marker_px(&c, Axes::LogLog, &w, (640, 360), Scale::ONE, v, Some(t)).unwrap();
            assert!(m.ring.is_none(), "{v}: {m:?}");
            let off = m.off.unwrap();
            assert_eq!(off.edge, Edge::Left);
            assert!(
                off.label
                    .text
                    .starts_with(&format!("← V = {} kV", sig(v, 4))),
                "{}",
                off.label.text
            );
        }
        // θ above a θ range cut by hand: an arrow at the top, the line stays.
        let w = Window::auto(&c, None, Axes::Linear, Some(20.0));
        let m = marker_px(
            &c,
            Axes::Linear,
            &w,
            (640, 360),
            Scale::ONE,
            5.0,
            Some(41.33),
        )
        .unwrap();
        assert_eq!(m.off.as_ref().unwrap().edge, Edge::Top);
        assert!(m.line.is_some() && m.ring.is_none());
        // The drawn marker (exports): the arrow and text are in the SVG.
        let s = svg(640, 360, |a| {
            draw(a, &c, Axes::Linear, &w, 5.0, Some(41.33)).unwrap()
        });
        assert!(s.contains("θ = 41.33° ↑"), "{s}");
    }

    #[test]
    fn labels_avoid_the_axes_each_other_and_the_edges() {
        // The links: a fold at low V (label would cross the y
        // ticks), at h_a0 = 0.25, and 5-digit θ ticks.
        let cases: Vec<Params> = vec![
            Params {
                c3: -100.0,
                ..Params::default()
            },
            Params {
                c2: -100.0,
                ..Params::default()
            },
            Params {
                h_a0: 0.001,
                ..Params::default()
            },
            Params {
                h_a0: 0.25,
                ..Params::default()
            },
            Params {
                bend_len: crate::model::params::BendLength::Opp,
                ..Params::default()
            },
        ];
        for p in cases {
            let m = p.model(Scene::default()).unwrap();
            let c = theta_v_curve(&m, 100.0, 301, &Options::default());
            for axes in [Axes::Linear, Axes::LogLog] {
                let w = auto(&c, axes);
                let l = layout(&c, axes, &w, (640, 400));
                let plot = l.plot.unwrap();
                assert!(!l.any_overlap(), "{p:?} {axes:?} {l:?}");
                for lab in &l.labels {
                    assert!(
                        plot.contains(&lab.rect()),
                        "{p:?} {axes:?} {lab:?} outside {plot:?}"
                    );
                }
                // The y label area holds the widest tick and the title.
                let need = text_width(&l.y_tick_widest, 13.0) + text_height(13.0);
                assert!(l.y_area >= need, "{l:?}");
                // Past the fold, the V line starts below the band labels.
                if let Some((v_end, _)) = c.end {
                    let v = (v_end + 100.0) / 2.0;
                    let mk = marker_px(&c, axes, &w, (640, 400), Scale::ONE, v, None).unwrap();
                    if let Some((x, top, _)) = mk.line {
                        for lab in &l.labels {
                            let r = lab.rect();
                            assert!(
                                !(x >= r.x0 && x <= r.x1 && top < r.y1),
                                "{p:?} {axes:?} line through {lab:?}"
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn zoom_and_pan_keep_the_window_sane() {
        let c = curve(25.0);
        let w = auto(&c, Axes::Linear);
        let z = w.zoomed(Axes::Linear, 0.5, (0.2, 0.0));
        assert!((z.v.1 - z.v.0 - 12.5).abs() < 1e-9);
        assert!(
            (z.v.0 - 2.5).abs() < 1e-9,
            "zoom about 20 % of the width: {z:?}"
        );
        assert_eq!(z.theta.0, 0.0);
        // Panning below zero slides the window back to zero.
        let p = z.panned(Axes::Linear, (-1.0, -1.0));
        assert_eq!(p.v.0, 0.0);
        assert_eq!(p.theta.0, 0.0);
        assert!((p.v.1 - 12.5).abs() < 1e-9);
        // A window reaching below zero (θ < 0 under a tip load) keeps its
        // floor: panning down stops there, not at 0.
        let neg = Window {
            v: (0.0, 10.0),
            theta: (-50.0, 50.0),
        };
        let pn = neg.panned(Axes::Linear, (0.0, -1.0));
        assert_eq!(pn.theta, (-50.0, 50.0));
        let zn = neg.zoomed(Axes::Linear, 0.5, (0.5, 0.25));
        assert!(
            zn.theta.0 < 0.0,
            "zooming about a negative θ keeps it: {zn:?}"
        );
        // Log axes zoom in decades.
        let lw = auto(&c, Axes::LogLog);
        let lz = lw.zoomed(Axes::LogLog, 0.5, (0.5, 0.5));
        let decades = |(a, b): (f64, f64)| (b / a).log10();
        assert!((decades(lz.v) - decades(lw.v) / 2.0).abs() < 1e-9);
        // Degenerate zooms are refused.
        let mut tiny = w;
        for _ in 0..200 {
            tiny = tiny.zoomed(Axes::Linear, 0.05, (0.5, 0.5));
        }
        assert!(tiny.is_usable());
        // A zoomed chart does not draw the curve over its axes.
        let s = svg(640, 360, |a| {
            draw_base(a, &c, Axes::Linear, &z, Extras::default(), Scale::ONE).unwrap();
        });
        assert!(!s.contains("NaN"));
    }

    /// Issue 20 #7: "−" ×30 then "+" ×60 ended at 409 600 kV. Kept within
    /// the data, zooming out stops at the bounds and zooming back in
    /// about the state keeps the state in view.
    #[test]
    fn zoom_is_kept_within_the_data() {
        let c = curve(25.0);
        let b = auto(&c, Axes::Linear);
        let state = (5.0, 41.0);
        let mut w = b.fit_limit(Axes::Linear, Some(WORKING_THETA_DEG));
        for _ in 0..30 {
            let at = w.fraction_of(Axes::Linear, state).unwrap_or((0.5, 0.5));
            w = w.zoomed(Axes::Linear, 2.0, at).kept_in(Axes::Linear, &b);
            assert!(
                w.v.0 >= 0.0 && w.v.1 <= 25.0,
                "V stays in [0, V_max]: {w:?}"
            );
            assert!(w.theta.1 <= b.theta.1, "θ stays on the data: {w:?}");
        }
        assert_eq!(w, b, "zooming out stops at the whole branch");
        for i in 0..60 {
            let at = w.fraction_of(Axes::Linear, state);
            assert!(
                at.is_some(),
                "zoom {i} about the state keeps it in view: {w:?}"
            );
            let next = w
                .zoomed(Axes::Linear, 0.5, at.unwrap())
                .kept_in(Axes::Linear, &b);
            assert!(next.is_usable());
            w = next;
        }
        // Panning past the data slides back onto it.
        let p = w.panned(Axes::Linear, (1e6, 1e6)).kept_in(Axes::Linear, &b);
        assert!(p.v.1 <= 25.0 && p.theta.1 <= b.theta.1, "{p:?}");
        // Log axes, in decades.
        let lb = auto(&c, Axes::LogLog);
        let big = lb
            .zoomed(Axes::LogLog, 20.0, (0.5, 0.5))
            .kept_in(Axes::LogLog, &lb);
        assert!(
            (big.v.0 / lb.v.0 - 1.0).abs() < 1e-9 && (big.v.1 / lb.v.1 - 1.0).abs() < 1e-9,
            "{big:?}"
        );
        assert_eq!(
            b.fraction_of(Axes::Linear, (30.0, 10.0)),
            None,
            "off the window"
        );
    }

    #[test]
    fn draws_svg() {
        let c = curve(25.0);
        let w = auto(&c, Axes::Linear);
        let s = svg(640, 360, |a| {
            draw(a, &c, Axes::Linear, &w, 5.0, Some(41.3)).unwrap()
        });
        assert!(s.contains("pull-in 20.05 kV"), "{s}");
        assert!(s.contains("θ (deg)"));
        assert!(s.contains("<polyline"));
        assert!(!s.contains("NaN"));
        let s = svg(640, 360, |a| {
            draw(a, &c, Axes::Linear, &w, 22.0, None).unwrap()
        });
        assert!(s.contains("no equilibrium"));
        assert!(!s.contains(QUADRATIC_CAPTION));
    }

    #[test]
    fn the_pinned_design_is_drawn_dashed_and_labelled_a() {
        let c = curve(25.0);
        let stiffer = Params {
            y: 0.5,
            ..Params::default()
        };
        let m = stiffer.model(Scene::default()).unwrap();
        let a = theta_v_curve(&m, 25.0, 241, &Options::default());
        let w = Window::auto(&c, Some(&a), Axes::Linear, None);
        let hex = crate::plot::css_hex(crate::plot::ghost::PINNED).to_uppercase();
        for axes in [Axes::Linear, Axes::LogLog] {
            let w = if axes == Axes::Linear {
                w
            } else {
                Window::auto(&c, Some(&a), axes, None)
            };
            let with = svg(640, 360, |ar| {
                let ex = Extras {
                    pinned: Some(&a),
                    ..Extras::default()
                };
                draw_base(ar, &c, axes, &w, ex, Scale::ONE).unwrap();
            });
            let without = svg(640, 360, |ar| {
                draw_base(ar, &c, axes, &w, Extras::default(), Scale::ONE).unwrap();
            });
            // Dashed: many short segments in A's colour; and the label.
            let dashes = with.matches(&format!("stroke=\"{hex}\"")).count();
            assert!(dashes > 10, "{axes:?}: {dashes} dashes");
            assert!(with.contains(">\nA\n</text>"), "{axes:?}: label A");
            assert!(!without.contains(&hex) && !without.contains(">\nA\n</text>"));
        }
    }

    #[test]
    fn ghost_is_drawn_under_the_curve() {
        let c = curve(25.0);
        let m = Params::default()
            .model(Scene::of(&[
                crate::model::Effect::Strain,
                crate::model::Effect::Electric,
            ]))
            .unwrap();
        let without_bending = theta_v_curve(&m, 25.0, 241, &Options::default());
        let w = Window::auto(&without_bending, Some(&c), Axes::Linear, None);
        let s = svg(640, 360, |a| {
            draw_base(
                a,
                &without_bending,
                Axes::Linear,
                &w,
                Extras {
                    ghost: Some(&c),
                    ..Extras::default()
                },
                Scale::ONE,
            )
            .unwrap();
        });
        assert!(s.contains("#B4B8C0"), "ghost colour");
        let plain = svg(640, 360, |a| {
            draw_base(
                a,
                &without_bending,
                Axes::Linear,
                &w,
                Extras::default(),
                Scale::ONE,
            )
            .unwrap();
        });
        assert!(!plain.contains("#B4B8C0"));
    }

    #[test]
    fn without_a_limit_the_automatic_view_works_to_half_a_turn() {
        // Table 2 at 25 kV: the whole branch to 4000° (fold at 3100°).
        let c = curve(25.0);
        let w = auto(&c, Axes::Linear);
        assert_eq!(w.theta, (0.0, 4000.0));
        // 1.25 × 180° = 225° → 250°: the state at 5 kV (41.3°) at 17 %.
        let f = w.fit_limit(Axes::Linear, Some(WORKING_THETA_DEG));
        assert_eq!((f.v, f.theta), (w.v, (0.0, 250.0)));
        assert!(41.33 / f.theta.1 > 0.1);
        // The words: what lies above the top and how to see it.
        let (text, beyond) = branch_note(&c, &f).unwrap();
        assert!(beyond);
        assert_eq!(
            text,
            "The θ axis ends at 250°: zoom out (− or “Show the whole branch”) to see the pull-in at 20.05 kV (θ = 3100°)."
        );
        let (text, beyond) = branch_note(&c, &w).unwrap();
        assert!(
            !beyond && text.contains("whole branch is in view"),
            "{text}"
        );
    }

    #[test]
    fn limit_sets_the_automatic_theta_top() {
        let w = Window {
            v: (0.0, 25.0),
            theta: (0.0, 4000.0),
        };
        // 177° × 1.25 = 221° → 250°; V untouched.
        let f = w.fit_limit(Axes::Linear, Some(177.0));
        assert_eq!(
            f,
            Window {
                v: (0.0, 25.0),
                theta: (0.0, 250.0)
            }
        );
        // No limit, a bad one, log axes, or a branch below the top: unchanged.
        assert_eq!(w.fit_limit(Axes::Linear, None), w);
        assert_eq!(w.fit_limit(Axes::Linear, Some(f64::NAN)), w);
        assert_eq!(w.fit_limit(Axes::Linear, Some(-3.0)), w);
        assert_eq!(w.fit_limit(Axes::LogLog, Some(177.0)), w);
        let low = Window {
            v: (0.0, 25.0),
            theta: (0.0, 200.0),
        };
        assert_eq!(low.fit_limit(Axes::Linear, Some(177.0)), low);
        // A window reaching below zero keeps its bottom.
        let neg = Window {
            v: (0.0, 25.0),
            theta: (-50.0, 4000.0),
        };
        assert_eq!(neg.fit_limit(Axes::Linear, Some(40.0)).theta, (-50.0, 50.0));
    }

    #[test]
    fn log_view_is_quadratic_at_low_voltage() {
        let c = curve(25.0);
        let v = LogView::of(&c);
        assert_eq!(v.v, (0.25, 25.0));
        let (v1, t1) = v.points[0];
        assert_eq!(v1, 0.3125);
        assert!((t1 - 0.1557).abs() < 1e-4, "{t1}");
        assert_eq!(v.theta, (0.1, 4000.0));
        let slope = |a: (f64, f64), b: (f64, f64)| (b.1 / a.1).ln() / (b.0 / a.0).ln();
        assert!((slope(v.points[0], v.points[1]) - 2.0).abs() < 0.01);
        let i5 = v.points.iter().position(|p| p.0 >= 15.0).unwrap();
        assert!(slope(v.points[i5], v.points[i5 + 1]) > 2.5);
        let [a, b] = v.quadratic_reference().unwrap();
        assert!((slope(a, (v1, t1)) - 2.0).abs() < 1e-9);
        assert!((slope(a, b) - 2.0).abs() < 1e-9);
        assert!(
            a.0 >= 0.25 && a.0 < v1 && (a.1 - 0.1).abs() < 1e-12,
            "{a:?}"
        );
        assert!(b.0 <= 25.0 && b.1 <= 4000.0 * (1.0 + 1e-12));
    }

    #[test]
    fn draws_svg_on_log_axes() {
        let c = curve(25.0);
        let lw = auto(&c, Axes::LogLog);
        let s = svg(640, 360, |a| {
            draw(a, &c, Axes::LogLog, &lw, 5.0, Some(41.3)).unwrap()
        });
        // Each label once (drawn by the log layer only, not again with
        // the branch).
        assert_eq!(s.matches(QUADRATIC_CAPTION).count(), 1, "{s}");
        assert_eq!(s.matches("slope 2").count(), 1, "{s}");
        assert!(s.contains("θ (deg, log)"));
        assert!(s.contains("V (kV, log)"));
        assert!(s.contains("pull-in 20.05 kV"));
        assert!(!s.contains("NaN") && !s.contains("inf"));
        for t in ["\n1\n<", "\n10\n<", "\n100\n<", "\n1000\n<"] {
            assert!(s.contains(t), "tick {t}");
        }
        let m5 = marker_px(
            &c,
            Axes::LogLog,
            &lw,
            (640, 360),
            Scale::ONE,
            5.0,
            Some(41.3),
        )
        .unwrap();
        assert!(m5.ring.is_some() && m5.off.is_none());
        let m0 = Params::default()
            .model(Scene::of(&[
                crate::model::Effect::Strain,
                crate::model::Effect::Bending,
            ]))
            .unwrap();
        let flat = theta_v_curve(&m0, 25.0, 50, &Options::default());
        let fw = auto(&flat, Axes::LogLog);
        let s = svg(640, 360, |a| {
            draw(a, &flat, Axes::LogLog, &fw, 5.0, Some(0.0)).unwrap()
        });
        assert!(s.contains("nothing to show on log axes"));
        assert!(!s.contains("NaN"));
    }

    #[test]
    fn scale_two_draws_the_same_chart_at_twice_the_pixels() {
        let c = curve(25.0);
        let two = Scale(2.0);
        for axes in [Axes::Linear, Axes::LogLog] {
            let w = auto(&c, axes);
            let s = svg(1280, 720, |a| {
                draw_base(a, &c, axes, &w, Extras::default(), two).unwrap();
            });
            assert!(s.contains("font-size=\"20.9677"), "{axes:?}");
            for (v, t) in [(1.0, Some(0.5)), (5.0, Some(41.3)), (22.0, None)] {
                let m1 = marker_px(&c, axes, &w, (640, 360), Scale::ONE, v, t).unwrap();
                let m2 = marker_px(&c, axes, &w, (1280, 720), two, v, t).unwrap();
                let near = |a: i32, b: i32| (2 * a - b).abs() <= 2;
                match (m1.ring, m2.ring) {
                    (Some(a), Some(b)) => assert!(near(a.0, b.0) && near(a.1, b.1), "{a:?} {b:?}"),
                    (None, None) => {}
                    other => panic!("{other:?}"),
                }
                if let (Some(a), Some(b)) = (m1.line, m2.line) {
                    assert!(near(a.0, b.0) && near(a.2, b.2), "{a:?} {b:?}");
                }
            }
        }
    }
}
