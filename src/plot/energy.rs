//! The energy terms against θ at one voltage: why the actuator stops where
//! it does.
//!
//! Each enabled term of Eq. 17 is plotted relative to the flat state,
//! ΔU_i(θ) = U_i(θ) − U_i(0). Only differences in energy matter for the
//! equilibrium, and U_electric(0) = −½C₀V² is a large constant that would
//! otherwise squash the minimum of U_total into a flat line. The minimum
//! of ΔU_total on the branch is the equilibrium θ.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::format::sig;
use super::layout::{place, plot_rect, text_height, text_width, y_label_area, Label, Layout, Rect};
use super::palette::{BLACK, BLUE, BLUISH_GREEN, VERMILLION};
use super::{energy_unit, legend, steady, tick, Scale, FONT, GRID, INK};
use crate::analysis::curves::{energy_range_rad, EnergyCurves};
use crate::analysis::{BranchEnd, State};
use crate::model::Effect;
use plotters::style::RGBColor;

/// The energy chart: the curves ([`energy_curves`](crate::analysis::curves::energy_curves))
/// and the axes they are drawn on (held steady along a drag: [`EnergyChart::new`]).
#[derive(Clone, Debug, PartialEq)]
pub struct EnergyChart {
    pub curves: EnergyCurves,
    pub axes: EnergyAxes,
}

/// The energy chart's y axes, J: the shared one and, when the total is
/// small beside the other terms, the total's own (right) axis. Kept from
/// one voltage to the next while the curves fit them ([`steady`]), so a
/// slow drag shows the curves and the minimum move on still axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnergyAxes {
    /// The shared axis, J.
    pub y: (f64, f64),
    /// Whether the total is on its own right axis.
    pub own: bool,
    /// The total's own axis, J (used when `own`).
    pub total_y: (f64, f64),
}

/// Style of a series: colour (Okabe–Ito) and width. The total is black and
/// heavier so it reads as the sum.
/// Series colours, by effect in registry order (Okabe–Ito; black is the
/// total's).
const SERIES_COLOURS: [RGBColor; 6] = [
    BLUE,
    VERMILLION,
    BLUISH_GREEN,
    super::palette::REDDISH_PURPLE,
    super::palette::ORANGE,
    super::palette::SKY_BLUE,
];

pub fn series_style(effect: Option<Effect>) -> ShapeStyle {
    match effect {
        Some(e) => SERIES_COLOURS[e as usize % SERIES_COLOURS.len()].stroke_width(2),
        None => BLACK.stroke_width(3),
    }
}

/// Legend text of a series: the effect's own legend.
pub fn series_label(effect: Option<Effect>) -> &'static str {
    match effect {
        Some(e) => e.legend(),
        None => "ΔU_total",
    }
}

/// [`energy_range_rad`] held steady along a drag: the previous reach
/// `prev` (rad) while the equilibrium (or the branch's end) lies
/// between a quarter and 1/1.25 of it, else the wanted range rounded
/// up to 1, 1.5, 2, 3, 5 or 7.5 × 10ᵏ degrees ([`steady::reach`]).
pub fn held_range_rad(prev: Option<f64>, state: Option<&State>, end: &BranchEnd) -> f64 {
    let want = energy_range_rad(state, end);
    let at = match state {
        Some(st) => st.theta_rad,
        None => end.theta_rad(),
    };
    if !(at.is_finite() && at.abs() > 1e-6) {
        return want;
    }
    steady::reach(
        prev.map(f64::to_degrees),
        at.to_degrees(),
        want.to_degrees(),
    )
    .to_radians()
}

impl EnergyChart {
    /// The curves on axes kept from `prev` (the axes they were drawn on at
    /// the previous input) where they still fit ([`steady`]); fresh axes
    /// without `prev`.
    pub fn new(curves: EnergyCurves, prev: Option<&EnergyAxes>) -> Self {
        let axes = axes_after(&curves, prev);
        EnergyChart { curves, axes }
    }

    /// Whether the total is on its own (right) axis: when its span is under
    /// [`OWN_AXIS_FRACTION`] of the shared axis its minimum would be a few
    /// pixels deep there (ΔU_electric sets the scale near the fold). Held
    /// with the axes ([`EnergyAxes`]).
    pub fn total_on_own_axis(&self) -> bool {
        self.axes.own
    }
}

/// The axes after `prev` for curves `c`. The total gets its own axis when
/// its span falls under [`OWN_AXIS_FRACTION`] of the shared span, and
/// leaves it above twice that (hysteresis: no flip back and forth at one
/// voltage).
fn axes_after(c: &EnergyCurves, prev: Option<&EnergyAxes>) -> EnergyAxes {
    let (lo, hi) = c.value_range();
    let (tlo, thi) = c.total_range();
    let ratio = (thi - tlo) / (hi - lo);
    let own = match prev {
        Some(p) if p.own => ratio < 2.0 * OWN_AXIS_FRACTION,
        _ => ratio < OWN_AXIS_FRACTION,
    };
    let total_y = if own {
        steady::window(prev.filter(|p| p.own).map(|p| p.total_y), (tlo, thi))
    } else {
        (0.0, 0.0)
    };
    EnergyAxes {
        y: steady::window(prev.map(|p| p.y), (lo, hi)),
        own,
        total_y,
    }
}

/// The view's ranges and points of the analysis's curves.
impl EnergyCurves {
    /// Smallest and largest plotted value, J (finite values only).
    pub fn value_range(&self) -> (f64, f64) {
        let mut lo = 0.0f64;
        let mut hi = 0.0f64;
        for v in self.series.iter().flat_map(|s| s.values_j.iter()) {
            if v.is_finite() {
                lo = lo.min(*v);
                hi = hi.max(*v);
            }
        }
        (lo, hi)
    }
}

/// Draws every series, a legend, and the equilibrium on the total.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    c: &EnergyChart,
) -> Result<Layout, DrawingAreaErrorKind<DB::ErrorType>> {
    draw_with(area, c, None, true, Scale::ONE)
}

/// Chart text size, px at scale 1.
const FONT_PX: f64 = 13.0;

/// Below this fraction of the shared axis the total gets its own axis
/// (1/8: a total spanning 40 px of a 320 px plot is still readable).
pub const OWN_AXIS_FRACTION: f64 = 0.125;

/// Smallest and largest of the finite values, and 0.
fn range_of<'a>(values: impl Iterator<Item = &'a f64>) -> (f64, f64) {
    let mut lo = 0.0f64;
    let mut hi = 0.0f64;
    for v in values {
        if v.is_finite() {
            lo = lo.min(*v);
            hi = hi.max(*v);
        }
    }
    (lo, hi)
}

impl EnergyCurves {
    /// Smallest and largest value of the total, J.
    pub fn total_range(&self) -> (f64, f64) {
        range_of(
            self.total()
                .values_j
                .iter()
                .chain(self.total_detail.iter().map(|p| &p.1)),
        )
    }

    /// The total's points to draw: the grid and the fine samples around
    /// the equilibrium, in θ order.
    pub fn total_points(&self) -> Vec<(f64, f64)> {
        let mut pts: Vec<(f64, f64)> = self
            .theta_deg
            .iter()
            .copied()
            .zip(self.total().values_j.iter().copied())
            .chain(self.total_detail.iter().copied())
            .filter(|p| p.1.is_finite())
            .collect();
        crate::numerics::order::sort_by(&mut pts, |a, b| a.0.total_cmp(&b.0));
        pts
    }
}

/// [`draw`], with the legend only if `legend_on` (the web page shows it
/// in HTML instead, which screen readers read and which costs no redraw),
/// and a faded `ghost` (the curves before an effect was switched off).
/// The total is drawn on its own right axis when it is small beside the
/// other terms ([`EnergyChart::total_on_own_axis`]). Returns where its
/// text went.
pub fn draw_with<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    c: &EnergyChart,
    ghost: Option<&EnergyCurves>,
    legend_on: bool,
    sc: Scale,
) -> Result<Layout, DrawingAreaErrorKind<DB::ErrorType>> {
    draw_compare(area, c, ghost, None, legend_on, sc)
}

/// [`draw_with`] and the total energy of the design pinned as A (A/B
/// comparison), dashed, labelled A, on the total's axis (`pinned` is
/// sampled on the same θ grid, at A's own voltage).
pub fn draw_compare<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &EnergyChart,
    ghost: Option<&EnergyCurves>,
    pinned: Option<&EnergyCurves>,
    legend_on: bool,
    sc: Scale,
) -> Result<Layout, DrawingAreaErrorKind<DB::ErrorType>> {
    let style = |e| {
        let st = series_style(e);
        ShapeStyle {
            stroke_width: sc.u(st.stroke_width),
            ..st
        }
    };
    area.fill(&WHITE)?;
    // The held axes (EnergyAxes), widened only when a ghost or A does
    // not fit them.
    let c = &chart.curves;
    let own = chart.axes.own;
    let (mut lo, mut hi) = chart.axes.y;
    let (mut tlo, mut thi) = chart.axes.total_y;
    let widen = |w: (f64, f64), d: (f64, f64)| {
        if d.0 < w.0 || d.1 > w.1 {
            steady::fresh((w.0.min(d.0), w.1.max(d.1)))
        } else {
            w
        }
    };
    if let Some(g) = ghost {
        (lo, hi) = widen((lo, hi), g.value_range());
    }
    if let Some(p) = pinned {
        // A's total shares the total's axis: the right one if the total
        // has its own, else the shared one.
        if own {
            (tlo, thi) = widen((tlo, thi), p.total_range());
        } else {
            (lo, hi) = widen((lo, hi), p.total_range());
        }
    }
    let (unit, k) = energy_unit(lo.abs().max(hi.abs()));
    let (y0, y1) = (lo * k, hi * k);
    let (t_unit, tk) = energy_unit(tlo.abs().max(thi.abs()));
    let (ty0, ty1) = if own { (tlo * tk, thi * tk) } else { (y0, y1) };
    let tk_draw = if own { tk } else { k };
    // θ from 0 to the far end of the samples, which lies below 0 when a
    // load bends the actuator backwards.
    let far = c
        .theta_deg
        .last()
        .copied()
        .filter(|t| t.is_finite())
        .unwrap_or(1.0);
    let (x0, x1) = if far < 0.0 {
        (far, 0.0)
    } else {
        (0.0, far.max(1e-9))
    };
    // Label areas of a fixed width (five characters of tick text, as
    // "−0.25" or "−1000": the held windows' ticks are no wider), and the
    // right one kept when the total is on the shared axis, so the plot
    // does not move or narrow as tick labels change along a drag.
    let (yw, widest) = y_label_area(y0, y1, 5, FONT_PX, tick);
    let (tyw, _) = y_label_area(ty0, ty1, 5, FONT_PX, tick);
    let fixed = y_label_area(-0.25, -0.25, 1, FONT_PX, |_| "−0.25".into()).0;
    let (yw, tyw) = (yw.max(fixed), if own { tyw.max(fixed) } else { fixed });
    let mut b = ChartBuilder::on(area);
    b.margin_top(sc.u(14))
        .margin_right(sc.u(6))
        .x_label_area_size(sc.u(40))
        .y_label_area_size(sc.u(yw as u32))
        .right_y_label_area_size(sc.u(tyw as u32));
    let primary = b.build_cartesian_2d(x0..x1, y0..y1)?;
    super::record::note_axes(&primary);
    let mut chart = primary.set_secondary_coord(x0..x1, ty0..ty1);
    let y_desc = format!("ΔU ({unit})");
    chart
        .configure_mesh()
        .light_line_style(TRANSPARENT)
        .bold_line_style(GRID)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .axis_style(INK)
        .x_labels(6)
        .y_labels(5)
        .label_style((FONT, sc.font(FONT_PX)).into_font().color(&INK))
        .axis_desc_style((FONT, sc.font(14.0)).into_font().color(&INK))
        .x_desc("θ (deg)")
        .y_desc(y_desc)
        .draw()?;
    if own {
        chart
            .configure_secondary_axes()
            .y_label_formatter(&|v| tick(*v))
            .axis_style(INK)
            .y_labels(5)
            .label_style((FONT, sc.font(FONT_PX)).into_font().color(&INK))
            .axis_desc_style((FONT, sc.font(14.0)).into_font().color(&INK))
            .y_desc(format!("ΔU_total ({t_unit}), right axis"))
            .draw()?;
    }
    let plot = plot_rect(&chart);
    let mut layout = Layout {
        plot: Some(plot),
        y_area: sc.i(yw),
        y_tick_widest: widest,
        labels: Vec::new(),
    };
    // Zero line: the flat state's energy.
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(x0, 0.0), (x1, 0.0)],
        INK.mix(0.5).stroke_width(sc.u(1)),
    )))?;
    if let Some(g) = ghost {
        // The curves before an effect was switched off, faded, on the
        // shared axis: each term's contribution is the gap.
        for s in &g.series {
            let pts: Vec<(f64, f64)> = g
                .theta_deg
                .iter()
                .zip(&s.values_j)
                .filter(|(t, v)| v.is_finite() && **t >= x0 && **t <= x1)
                .map(|(t, v)| (*t, v * k))
                .collect();
            chart.draw_series(std::iter::once(PathElement::new(
                pts,
                super::ghost::GHOST.stroke_width(sc.u(2)),
            )))?;
        }
    }
    for s in &c.series[..c.series.len() - 1] {
        chart.draw_series(LineSeries::new(
            c.theta_deg
                .iter()
                .zip(&s.values_j)
                .filter(|(_, v)| v.is_finite())
                .map(|(t, v)| (*t, v * k)),
            style(s.effect),
        ))?;
    }
    chart.draw_secondary_series(LineSeries::new(
        c.total_points().into_iter().map(|(t, v)| (t, v * tk_draw)),
        style(None),
    ))?;
    if let Some(p) = pinned {
        let pts: Vec<(f64, f64)> = p
            .total_points()
            .into_iter()
            .filter(|(t, v)| v.is_finite() && *t >= x0.min(x1) && *t <= x0.max(x1))
            .map(|(t, v)| (t, v * tk_draw))
            .collect();
        super::ghost::draw_pinned(area, chart.secondary_plotting_area(), &[pts], None, sc)?;
        if let Some((t, u)) = p.equilibrium {
            chart.draw_secondary_series(std::iter::once(Circle::new(
                (t, u * tk_draw),
                sc.u(5),
                super::ghost::PINNED.stroke_width(sc.u(2)),
            )))?;
        }
    }
    let font_px = sc.font(FONT_PX);
    if let Some((t, u)) = c.equilibrium {
        // Solid and light rather than dashed: one canvas path, not dozens.
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(t, y0), (t, y1)],
            INK.mix(0.45).stroke_width(sc.u(1)),
        )))?;
        chart.draw_secondary_series(std::iter::once(Circle::new(
            (t, u * tk_draw),
            sc.u(6),
            INK.filled(),
        )))?;
        let (px, py) = chart.borrow_secondary().backend_coord(&(t, u * tk_draw));
        let text = format!("equilibrium {}°", sig(t, 4));
        let size = (text_width(&text, font_px), text_height(font_px));
        let g = sc.i(8);
        let bounds = Rect {
            x0: plot.x0 + sc.i(3),
            y0: plot.y0 + sc.i(3),
            x1: plot.x1 - sc.i(3),
            y1: plot.y1 - sc.i(3),
        };
        // Right-below, right-above, left-below, left-above of the point:
        // the first inside the plot (never on the ticks or cut at an edge),
        // and never over the marker or its line (issue 20 #11: pushed in
        // from an edge, it sat under the marker).
        let r = sc.i(7);
        let avoid = [
            Rect {
                x0: px - r,
                y0: py - r,
                x1: px + r,
                y1: py + r,
            },
            Rect {
                x0: px - 1,
                y0: plot.y0,
                x1: px + 1,
                y1: plot.y1,
            },
        ];
        let beside = [
            (px + g, py + g),
            (px + g, py - g - size.1),
            (px - g - size.0, py + g),
            (px - g - size.0, py - g - size.1),
            (px + g, plot.y0 + sc.i(3)),
            (px - g - size.0, plot.y0 + sc.i(3)),
            (px + g, plot.y1 - sc.i(3) - size.1),
            (px - g - size.0, plot.y1 - sc.i(3) - size.1),
        ];
        let at = place(&beside, size, bounds, &avoid);
        let boxed = |(x, y): (i32, i32)| Rect {
            x0: x,
            y0: y,
            x1: x + size.0,
            y1: y + size.1,
        };
        // Too wide for either side of the line (a phone): across it,
        // above or below the marker, clear of the marker itself.
        let at = if avoid.iter().any(|a| a.overlaps(&boxed(at))) {
            let across = [
                (px - size.0 / 2, py + g),
                (px - size.0 / 2, py - g - size.1),
            ];
            place(&across, size, bounds, &avoid[..1])
        } else {
            at
        };
        area.draw(&Text::new(
            text.clone(),
            at,
            (FONT, font_px).into_font().color(&INK),
        ))?;
        layout.labels.push(Label {
            text,
            x: at.0,
            y: at.1,
            font_px,
        });
    }
    if !legend_on {
        return Ok(layout);
    }
    let rows: Vec<(String, ShapeStyle)> = c
        .series
        .iter()
        .map(|s| {
            let mut label = series_label(s.effect).to_string();
            if s.effect.is_none() && own {
                label.push_str(" (right axis)");
            }
            (label, style(s.effect))
        })
        .collect();
    legend(area, (plot.x0 + sc.i(8), plot.y0 + sc.i(6)), &rows, sc)?;
    Ok(layout)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::curves::energy_curves;
    use crate::model::{Model, Params, Scene};
    use crate::numerics::solver::Options;
    use crate::plot::test_util::svg;

    #[test]
    fn the_pinned_designs_total_is_drawn_dashed() {
        let (m, st, end) = at(5.0, Scene::default());
        let hi = energy_range_rad(st.as_ref(), &end);
        let c = EnergyChart::new(
            energy_curves(&m, 5.0, hi, 201, st.map(|s| s.theta_rad)),
            None,
        );
        // A: stiffer (Y doubled) at 6 kV, on the same θ grid.
        let pa = Params {
            y: 0.52,
            v_kv: 6.0,
            ..Params::default()
        };
        let ma = pa.model(Scene::default()).unwrap();
        let ta = ma
            .solve(6.0, &Options::default())
            .state()
            .map(|s| s.theta_rad);
        let a = energy_curves(&ma, 6.0, hi, 201, ta);
        let with = svg(560, 320, |ar| {
            draw_compare(ar, &c, None, Some(&a), false, Scale::ONE).unwrap();
        });
        let without = svg(560, 320, |ar| {
            draw_with(ar, &c, None, false, Scale::ONE).unwrap();
        });
        assert!(crate::plot::ghost::shows_pinned(&with));
        assert!(!crate::plot::ghost::shows_pinned(&without));
        assert!(!with.contains("NaN"));
    }

    fn at(v_kv: f64, scene: Scene) -> (Model, Option<State>, BranchEnd) {
        let p = Params {
            v_kv,
            ..Params::default()
        };
        let m = p.model(scene).unwrap();
        let o = Options::default();
        (m, m.solve(v_kv, &o).state().cloned(), m.branch_end(&o))
    }

    #[test]
    fn total_is_the_sum_and_its_minimum_is_the_equilibrium() {
        let (m, st, end) = at(5.0, Scene::default());
        let st = st.unwrap();
        let hi = energy_range_rad(Some(&st), &end);
        assert!((hi - 1.6 * st.theta_rad).abs() < 1e-15);
        let c = EnergyChart::new(energy_curves(&m, 5.0, hi, 401, Some(st.theta_rad)), None);
        assert_eq!(c.curves.series.len(), 4);
        assert_eq!(c.curves.theta_deg.len(), 401);
        for i in 0..401 {
            let sum: f64 = c.curves.series[..3].iter().map(|s| s.values_j[i]).sum();
            let tot = c.curves.total().values_j[i];
            assert!((sum - tot).abs() <= 1e-12 * tot.abs().max(1e-9), "{i}");
        }
        // Every term starts at 0 (relative to the flat state).
        assert!(c.curves.series.iter().all(|s| s.values_j[0] == 0.0));
        // The sampled minimum of the total sits at the solved θ, within
        // one grid step (1.6 θ/400).
        let (imin, _) = c
            .curves
            .total()
            .values_j
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))
            .unwrap();
        let step = c.curves.theta_deg[1];
        assert!((c.curves.theta_deg[imin] - st.theta_deg).abs() <= step);
        let (te, ue) = c.curves.equilibrium.unwrap();
        assert_eq!(te, st.theta_deg);
        assert!(ue <= c.curves.total().values_j[imin] + 1e-18);
    }

    #[test]
    fn disabled_terms_are_not_plotted() {
        let (m, st, end) = at(
            5.0,
            Scene::of(&[
                crate::model::Effect::Electric,
                crate::model::Effect::Bending,
            ]),
        );
        let st = st.unwrap();
        let c = EnergyChart::new(
            energy_curves(&m, 5.0, energy_range_rad(Some(&st), &end), 400, None),
            None,
        );
        let effects: Vec<_> = c.curves.series.iter().map(|s| s.effect).collect();
        assert_eq!(
            effects,
            [Some(Effect::Electric), Some(Effect::Bending), None]
        );
        let s = svg(640, 360, |a| {
            draw(a, &c).unwrap();
        });
        assert!(s.contains("ΔU_bend") && !s.contains("ΔU_strain"));
    }

    #[test]
    fn past_the_fold_the_range_covers_the_end() {
        let (m, st, end) = at(22.0, Scene::default());
        assert!(st.is_none());
        let hi = energy_range_rad(None, &end);
        assert!((hi - 1.3 * end.theta_rad()).abs() < 1e-12);
        let c = EnergyChart::new(energy_curves(&m, 22.0, hi, 400, None), None);
        let s = svg(640, 360, |a| {
            draw(a, &c).unwrap();
        });
        assert!(!s.contains("NaN") && !s.contains("equilibrium"));
    }

    /// Issue 20 #11: "equilibrium …°" under its marker. Over V and chart
    /// sizes (a phone's, a projector's strip), the label stays off the
    /// marker's vertical line (the marker is on it) and inside the plot.
    #[test]
    fn the_equilibrium_label_stays_off_its_marker() {
        for v in (1..=19).map(f64::from) {
            let (m, st, end) = at(v, Scene::default());
            let Some(st) = st else { continue };
            let c = EnergyChart::new(
                energy_curves(
                    &m,
                    v,
                    energy_range_rad(Some(&st), &end),
                    400,
                    Some(st.theta_rad),
                ),
                None,
            );
            for size in [(640, 360), (330, 240), (1200, 260), (300, 150)] {
                let (pic, l) = crate::plot::record::record(size, |a| {
                    draw_compare(a, &c, None, None, false, Scale::ONE)
                });
                let l = l.unwrap();
                let ax = pic.axes.unwrap();
                let p = l.plot.unwrap();
                let x = f64::from(p.x0)
                    + (st.theta_deg - ax.x.0) / (ax.x.1 - ax.x.0) * f64::from(p.x1 - p.x0);
                let lab = l
                    .labels
                    .iter()
                    .find(|l| l.text.starts_with("equilibrium"))
                    .unwrap();
                let r = lab.rect();
                // Where the label fits beside the line (gap 8 px, 3 px
                // from the plot's edge), it is beside it.
                let room = (x - f64::from(p.x0)).max(f64::from(p.x1) - x) - 11.0;
                if f64::from(r.x1 - r.x0) < room {
                    assert!(
                        f64::from(r.x1) < x - 1.0 || f64::from(r.x0) > x + 1.0,
                        "{v} kV, {size:?}: {r:?} on the marker at x = {x}"
                    );
                }
            }
        }
    }

    #[test]
    fn draws_svg_with_legend_and_marker() {
        let (m, st, end) = at(5.0, Scene::default());
        let st = st.unwrap();
        let c = EnergyChart::new(
            energy_curves(
                &m,
                5.0,
                energy_range_rad(Some(&st), &end),
                400,
                Some(st.theta_rad),
            ),
            None,
        );
        let s = svg(640, 360, |a| {
            draw(a, &c).unwrap();
        });
        for l in [
            "ΔU_strain",
            "ΔU_electric",
            "ΔU_bend",
            "ΔU_total",
            "equilibrium 41.33°",
            "µJ",
        ] {
            assert!(s.contains(l), "{l}");
        }
        assert!(!s.contains("NaN"));
    }

    #[test]
    fn near_the_fold_the_total_gets_its_own_axis_and_fine_samples() {
        // V = 20.04 kV, just below the 20.05 kV fold: ΔU_electric is
        // ~10⁴ times the depth of the total's minimum.
        let (m, st, end) = at(20.04, Scene::default());
        let st = st.unwrap();
        let c = EnergyChart::new(
            energy_curves(
                &m,
                20.04,
                energy_range_rad(Some(&st), &end),
                401,
                Some(st.theta_rad),
            ),
            None,
        );
        assert!(c.total_on_own_axis());
        assert_eq!(c.curves.total_detail.len(), 49);
        let s = svg(640, 360, |a| {
            draw(a, &c).unwrap();
        });
        assert!(s.contains("right axis"), "{s}");
        // At 5 kV the total is a third of the shared range: one axis.
        let (m, st, end) = at(5.0, Scene::default());
        let st = st.unwrap();
        let c = EnergyChart::new(
            energy_curves(
                &m,
                5.0,
                energy_range_rad(Some(&st), &end),
                401,
                Some(st.theta_rad),
            ),
            None,
        );
        assert!(!c.total_on_own_axis());
    }

    #[test]
    fn the_equilibrium_label_stays_inside_the_plot() {
        // V = 0: the equilibrium at θ = 0 sits on the x axis corner; at
        // the opp/100 kV link it sits at the right end.
        for (v, p) in [
            (0.0, Params::default()),
            (0.1, Params::default()),
            (
                100.0,
                Params {
                    bend_len: crate::model::params::BendLength::Opp,
                    ..Params::default()
                },
            ),
        ] {
            let m = Params { v_kv: v, ..p }.model(Scene::default()).unwrap();
            let o = Options::default();
            let Some(st) = m.solve(v, &o).state().cloned() else {
                continue;
            };
            let end = m.branch_end(&o);
            let c = EnergyChart::new(
                energy_curves(
                    &m,
                    v,
                    energy_range_rad(Some(&st), &end),
                    401,
                    Some(st.theta_rad),
                ),
                None,
            );
            let mut layout = None;
            svg(640, 360, |a| {
                layout = Some(draw_with(a, &c, None, false, Scale::ONE).unwrap())
            });
            let l = layout.unwrap();
            let plot = l.plot.unwrap();
            assert_eq!(l.labels.len(), 1);
            assert!(plot.contains(&l.labels[0].rect()), "V = {v}: {l:?}");
            let need = text_width(&l.y_tick_widest, 13.0) + text_height(13.0);
            assert!(l.y_area >= need, "V = {v}: {l:?}");
        }
    }
}
