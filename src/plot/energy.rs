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

use super::palette::{BLACK, BLUE, BLUISH_GREEN, VERMILLION};
use super::{energy_unit, legend, tick, DrawResult, Scale, FONT, GRID, INK};
use crate::model::{BranchEnd, Effect, Model, State};

/// One plotted energy series.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// The effect, or None for the total.
    pub effect: Option<Effect>,
    /// ΔU at each θ sample, J.
    pub values_j: Vec<f64>,
}

/// Sampled energy curves at one voltage.
#[derive(Clone, Debug, PartialEq)]
pub struct EnergyCurves {
    /// θ samples, degrees, from 0.
    pub theta_deg: Vec<f64>,
    /// One series per enabled effect, in summation order, then the total.
    pub series: Vec<Series>,
    /// The equilibrium (θ deg, ΔU_total J), if there is one.
    pub equilibrium: Option<(f64, f64)>,
    /// Voltage, kV.
    pub v_kv: f64,
}

/// Style of a series: colour (Okabe–Ito) and width. The total is black and
/// heavier so it reads as the sum.
pub fn series_style(effect: Option<Effect>) -> ShapeStyle {
    match effect {
        Some(Effect::Strain) => BLUE.stroke_width(2),
        Some(Effect::Electric) => VERMILLION.stroke_width(2),
        Some(Effect::Bending) => BLUISH_GREEN.stroke_width(2),
        None => BLACK.stroke_width(3),
    }
}

/// Legend text of a series.
pub fn series_label(effect: Option<Effect>) -> &'static str {
    match effect {
        Some(Effect::Strain) => "ΔU_strain",
        Some(Effect::Electric) => "ΔU_electric",
        Some(Effect::Bending) => "ΔU_bend",
        None => "ΔU_total",
    }
}

impl EnergyCurves {
    /// The θ range worth showing, rad: 1.6 θ_eq around an equilibrium, or
    /// 1.3 θ_end past the end of the branch (U_total then only falls), or
    /// 60° when both are zero.
    pub fn range_rad(state: Option<&State>, end: &BranchEnd) -> f64 {
        let fallback = 60f64.to_radians();
        let r = match state {
            Some(st) => 1.6 * st.theta_rad,
            None => 1.3 * end.theta_rad(),
        };
        if r.is_finite() && r > 1e-6 {
            r
        } else {
            fallback
        }
    }

    /// Samples `n` ≥ 2 angles on 0..=theta_hi_rad at the model's voltage.
    /// `equilibrium_rad` is the solved θ (marked on the total).
    pub fn compute(
        model: &Model,
        theta_hi_rad: f64,
        n: usize,
        equilibrium_rad: Option<f64>,
    ) -> Self {
        let n = n.max(2);
        let v = model.design.voltage;
        let s = v * v;
        let effects: Vec<Effect> = model.scene.effects().collect();
        let base = model.evaluate(0.0);
        let base_terms: Vec<f64> = effects
            .iter()
            .map(|&e| base.term(e, s).unwrap_or(0.0))
            .collect();
        let base_total = base.total(s);
        let mut theta_deg = Vec::with_capacity(n);
        let mut series: Vec<Series> = effects
            .iter()
            .map(|&e| Series {
                effect: Some(e),
                values_j: Vec::with_capacity(n),
            })
            .chain(std::iter::once(Series {
                effect: None,
                values_j: Vec::with_capacity(n),
            }))
            .collect();
        for i in 0..n {
            let theta = theta_hi_rad * i as f64 / (n - 1) as f64;
            let ev = model.evaluate(theta);
            theta_deg.push(theta.to_degrees());
            for (k, &e) in effects.iter().enumerate() {
                series[k]
                    .values_j
                    .push(ev.term(e, s).unwrap_or(0.0) - base_terms[k]);
            }
            series[effects.len()]
                .values_j
                .push(ev.total(s) - base_total);
        }
        let equilibrium = equilibrium_rad
            .filter(|t| t.is_finite())
            .map(|t| (t.to_degrees(), model.evaluate(t).total(s) - base_total));
        EnergyCurves {
            theta_deg,
            series,
            equilibrium,
            v_kv: v * 1e-3,
        }
    }

    /// The total series (always present, last).
    pub fn total(&self) -> &Series {
        self.series.last().expect("the total is always present")
    }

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
pub fn draw<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, c: &EnergyCurves) -> DrawResult<DB> {
    draw_with(area, c, true, Scale::ONE)
}

/// [`draw`], with the legend only if `legend` (the web page shows it in
/// HTML instead, which screen readers read and which costs no redraw).
pub fn draw_with<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    c: &EnergyCurves,
    legend_on: bool,
    sc: Scale,
) -> DrawResult<DB> {
    let style = |e| {
        let st = series_style(e);
        ShapeStyle {
            stroke_width: sc.u(st.stroke_width),
            ..st
        }
    };
    area.fill(&WHITE)?;
    let (lo, hi) = c.value_range();
    let (unit, k) = energy_unit(lo.abs().max(hi.abs()));
    let span = (hi - lo).max(1e-30);
    let (y0, y1) = ((lo - 0.08 * span) * k, (hi + 0.08 * span) * k);
    let x1 = c.theta_deg.last().copied().unwrap_or(1.0).max(1e-9);
    let mut chart = ChartBuilder::on(area)
        .margin_top(sc.u(14))
        .margin_right(sc.u(18))
        .x_label_area_size(sc.u(40))
        .y_label_area_size(sc.u(64))
        .build_cartesian_2d(0.0..x1, y0..y1)?;
    let y_desc = format!("ΔU ({unit}), relative to θ = 0");
    chart
        .configure_mesh()
        .light_line_style(TRANSPARENT)
        .bold_line_style(GRID)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .axis_style(INK)
        .x_labels(6)
        .y_labels(5)
        .label_style((FONT, sc.font(13.0)).into_font().color(&INK))
        .axis_desc_style((FONT, sc.font(14.0)).into_font().color(&INK))
        .x_desc("θ (deg)")
        .y_desc(y_desc)
        .draw()?;
    // Zero line: the flat state's energy.
    chart.draw_series(std::iter::once(PathElement::new(
        vec![(0.0, 0.0), (x1, 0.0)],
        INK.mix(0.5).stroke_width(sc.u(1)),
    )))?;
    for s in &c.series {
        chart.draw_series(LineSeries::new(
            c.theta_deg
                .iter()
                .zip(&s.values_j)
                .filter(|(_, v)| v.is_finite())
                .map(|(t, v)| (*t, v * k)),
            style(s.effect),
        ))?;
    }
    if let Some((t, u)) = c.equilibrium {
        // Solid and light rather than dashed: one canvas path, not dozens.
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(t, y0), (t, y1)],
            INK.mix(0.45).stroke_width(sc.u(1)),
        )))?;
        chart.draw_series(std::iter::once(Circle::new(
            (t, u * k),
            sc.u(6),
            INK.filled(),
        )))?;
        let (px, py) = chart.backend_coord(&(t, u * k));
        area.draw(&Text::new(
            format!("equilibrium {t:.1}°"),
            (px + sc.i(8), py + sc.i(8)),
            (FONT, sc.font(13.0)).into_font().color(&INK),
        ))?;
    }
    if !legend_on {
        return Ok(());
    }
    let (ox, oy) = chart.backend_coord(&(0.0, y1));
    let rows: Vec<(String, ShapeStyle)> = c
        .series
        .iter()
        .map(|s| (series_label(s.effect).to_string(), style(s.effect)))
        .collect();
    legend(area, (ox + sc.i(8), oy + sc.i(6)), &rows, sc)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Params, Scene};
    use crate::plot::test_util::svg;
    use crate::solver::Options;

    fn at(v_kv: f64, scene: Scene) -> (Model, Option<State>, BranchEnd) {
        let p = Params {
            v_kv,
            ..Params::default()
        };
        let m = p.model(scene).unwrap();
        let o = Options::default();
        (m, m.solve(&o).state().cloned(), m.branch_end(&o))
    }

    #[test]
    fn total_is_the_sum_and_its_minimum_is_the_equilibrium() {
        let (m, st, end) = at(5.0, Scene::default());
        let st = st.unwrap();
        let hi = EnergyCurves::range_rad(Some(&st), &end);
        assert!((hi - 1.6 * st.theta_rad).abs() < 1e-15);
        let c = EnergyCurves::compute(&m, hi, 401, Some(st.theta_rad));
        assert_eq!(c.series.len(), 4);
        assert_eq!(c.theta_deg.len(), 401);
        for i in 0..401 {
            let sum: f64 = c.series[..3].iter().map(|s| s.values_j[i]).sum();
            let tot = c.total().values_j[i];
            assert!((sum - tot).abs() <= 1e-12 * tot.abs().max(1e-9), "{i}");
        }
        // Every term starts at 0 (relative to the flat state).
        assert!(c.series.iter().all(|s| s.values_j[0] == 0.0));
        // The sampled minimum of the total sits at the solved θ, within
        // one grid step (1.6 θ/400).
        let (imin, _) = c
            .total()
            .values_j
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))
            .unwrap();
        let step = c.theta_deg[1];
        assert!((c.theta_deg[imin] - st.theta_deg).abs() <= step);
        let (te, ue) = c.equilibrium.unwrap();
        assert_eq!(te, st.theta_deg);
        assert!(ue <= c.total().values_j[imin] + 1e-18);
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
        let c = EnergyCurves::compute(&m, EnergyCurves::range_rad(Some(&st), &end), 400, None);
        let effects: Vec<_> = c.series.iter().map(|s| s.effect).collect();
        assert_eq!(
            effects,
            [Some(Effect::Electric), Some(Effect::Bending), None]
        );
        let s = svg(640, 360, |a| draw(a, &c).unwrap());
        assert!(s.contains("ΔU_bend") && !s.contains("ΔU_strain"));
    }

    #[test]
    fn past_the_fold_the_range_covers_the_end() {
        let (m, st, end) = at(22.0, Scene::default());
        assert!(st.is_none());
        let hi = EnergyCurves::range_rad(None, &end);
        assert!((hi - 1.3 * end.theta_rad()).abs() < 1e-12);
        let c = EnergyCurves::compute(&m, hi, 400, None);
        let s = svg(640, 360, |a| draw(a, &c).unwrap());
        assert!(!s.contains("NaN") && !s.contains("equilibrium"));
    }

    #[test]
    fn draws_svg_with_legend_and_marker() {
        let (m, st, end) = at(5.0, Scene::default());
        let st = st.unwrap();
        let c = EnergyCurves::compute(
            &m,
            EnergyCurves::range_rad(Some(&st), &end),
            400,
            Some(st.theta_rad),
        );
        let s = svg(640, 360, |a| draw(a, &c).unwrap());
        for l in [
            "ΔU_strain",
            "ΔU_electric",
            "ΔU_bend",
            "ΔU_total",
            "equilibrium 41.3°",
            "µJ",
        ] {
            assert!(s.contains(l), "{l}");
        }
        assert!(!s.contains("NaN"));
    }
}
