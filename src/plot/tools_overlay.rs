//! The design tools over the θ–V chart: the ±σ band (only where σ is
//! small against θ, [`band_trusted`]) and the targets' guide lines, in
//! the chart's own pixels. The page draws them as an SVG overlay from
//! [`band_outline`] and [`polyline_px`]; the exports draw them with
//! [`draw`] from the same pixels.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::format::sig;
use super::layout::Rect;
use super::limits::polyline_px;
use super::palette::{REDDISH_PURPLE, SKY_BLUE};
use super::theta_v::{Axes, Window};
use super::{DrawResult, Scale, FONT};
use crate::design::sensitivity::band_trusted;

/// The targets' colour (Okabe–Ito reddish purple).
pub const TARGET_COLOUR: RGBColor = REDDISH_PURPLE;
/// The band's colour (Okabe–Ito sky blue), its fill and edge opacity.
pub const BAND_COLOUR: RGBColor = SKY_BLUE;
pub const BAND_FILL_ALPHA: f64 = 0.22;
pub const BAND_EDGE_ALPHA: f64 = 0.5;

/// The band as one closed outline, (V kV, θ deg): θ + σ going up in V,
/// θ − σ back (on log axes the lower edge stops at the axis floor); only
/// the part where σ is small against θ (near the fold σ grows without
/// bound: a full-height stripe). Empty if under 4 points remain.
pub fn band_outline(band: &[(f64, f64, f64)], axes: Axes, w: &Window) -> Vec<(f64, f64)> {
    let floor = if axes == Axes::LogLog {
        w.theta.0
    } else {
        f64::NEG_INFINITY
    };
    let trusted = band_trusted(band);
    let pts: Vec<(f64, f64, f64)> = band[..trusted]
        .iter()
        .copied()
        .filter(|&(v, t, s)| s.is_finite() && (axes == Axes::Linear || (v > 0.0 && t > 0.0)))
        .collect();
    let mut outline: Vec<(f64, f64)> = pts.iter().map(|&(v, t, s)| (v, t + s)).collect();
    outline.extend(pts.iter().rev().map(|&(v, t, s)| (v, (t - s).max(floor))));
    if outline.len() >= 4 {
        outline
    } else {
        Vec::new()
    }
}

/// A target's guide lines in px, from the θ axis to (V, θ) and down to
/// the V axis, with the plot they are clipped to; None if the target is
/// off the window.
pub fn target_px(
    (v, t): (f64, f64),
    axes: Axes,
    w: &Window,
    size: (u32, u32),
    sc: Scale,
) -> Option<(Vec<(i32, i32)>, Rect)> {
    if !(w.has_v(v) && w.has_theta(t)) {
        return None;
    }
    let (px, clip) = polyline_px(&[(w.v.0, t), (v, t), (v, w.theta.0)], axes, w, size, sc)?;
    (px.len() == 3).then_some((px, clip))
}

/// A target's label: "target θ: 12.3 kV".
pub fn target_label(what: &str, v: f64) -> String {
    format!("{what} {} kV", sig(v, 4))
}

/// The polygon `pts` clipped to `r` (Sutherland–Hodgman, one edge of the
/// rectangle at a time).
fn clip_polygon(pts: &[(f64, f64)], r: Rect) -> Vec<(f64, f64)> {
    let (x0, y0, x1, y1) = (
        f64::from(r.x0),
        f64::from(r.y0),
        f64::from(r.x1),
        f64::from(r.y1),
    );
    // (coordinate, edge, whether inside is at or above it)
    let edges = [(0, x0, true), (0, x1, false), (1, y0, true), (1, y1, false)];
    let mut out = pts.to_vec();
    for (axis, at, above) in edges {
        let inside = |p: (f64, f64)| {
            let c = if axis == 0 { p.0 } else { p.1 };
            if above {
                c >= at
            } else {
                c <= at
            }
        };
        let input = std::mem::take(&mut out);
        let Some(&last) = input.last() else { break };
        let cut = |a: (f64, f64), b: (f64, f64)| {
            let (ca, cb) = if axis == 0 { (a.0, b.0) } else { (a.1, b.1) };
            let f = (at - ca) / (cb - ca);
            (a.0 + (b.0 - a.0) * f, a.1 + (b.1 - a.1) * f)
        };
        let mut prev = last;
        for &p in &input {
            match (inside(p), inside(prev)) {
                (true, true) => out.push(p),
                (true, false) => {
                    out.push(cut(prev, p));
                    out.push(p);
                }
                (false, true) => out.push(cut(prev, p)),
                (false, false) => {}
            }
            prev = p;
        }
    }
    out
}

/// Draws the band (`band`: (V kV, θ deg, σ_θ deg) along the branch) and
/// the targets (each (V kV, θ deg) and its words, "target θ:") as the
/// page's overlay shows them, for the exports.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    band: Option<&[(f64, f64, f64)]>,
    targets: &[Option<((f64, f64), &str)>],
    axes: Axes,
    w: &Window,
    sc: Scale,
) -> DrawResult<DB> {
    let size = area.dim_in_pixel();
    if let Some(b) = band {
        let outline = band_outline(b, axes, w);
        if let Some((px, clip)) = (!outline.is_empty())
            .then(|| polyline_px(&outline, axes, w, size, sc))
            .flatten()
        {
            let f: Vec<(f64, f64)> = px
                .iter()
                .map(|&(x, y)| (f64::from(x), f64::from(y)))
                .collect();
            let poly: Vec<(i32, i32)> = clip_polygon(&f, clip)
                .iter()
                .map(|&(x, y)| (x.round() as i32, y.round() as i32))
                .collect();
            if poly.len() >= 3 {
                area.draw(&Polygon::new(
                    poly.clone(),
                    BAND_COLOUR.mix(BAND_FILL_ALPHA).filled(),
                ))?;
                let mut edge = poly;
                edge.push(edge[0]);
                area.draw(&PathElement::new(
                    edge,
                    BAND_COLOUR.mix(BAND_EDGE_ALPHA).stroke_width(sc.u(1)),
                ))?;
            }
        }
    }
    let font = (FONT, sc.font(12.0)).into_font().color(&TARGET_COLOUR);
    for &((v, t), what) in targets.iter().flatten() {
        let Some((px, _)) = target_px((v, t), axes, w, size, sc) else {
            continue;
        };
        area.draw(&DashedPathElement::new(
            px.clone(),
            sc.u(4),
            sc.u(3),
            TARGET_COLOUR.stroke_width(sc.u(2)),
        ))?;
        let (x, y) = px[1];
        let r = sc.i(6);
        area.draw(&Polygon::new(
            vec![(x, y - r), (x + r, y), (x, y + r), (x - r, y)],
            TARGET_COLOUR.filled(),
        ))?;
        area.draw(&Text::new(
            target_label(what, v),
            (x + sc.i(9), y + sc.i(6)),
            font.clone(),
        ))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_polygon_is_clipped_to_the_plot() {
        let r = Rect {
            x0: 0,
            y0: 0,
            x1: 10,
            y1: 10,
        };
        // A square twice the plot's size, centred on its corner.
        let c = clip_polygon(
            &[(-10.0, -10.0), (10.0, -10.0), (10.0, 10.0), (-10.0, 10.0)],
            r,
        );
        assert!(
            c.iter()
                .all(|&(x, y)| (0.0..=10.0).contains(&x) && (0.0..=10.0).contains(&y)),
            "{c:?}"
        );
        // Wholly outside: nothing.
        assert!(clip_polygon(&[(20.0, 20.0), (30.0, 20.0), (30.0, 30.0)], r).is_empty());
    }
}
