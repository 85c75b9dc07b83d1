//! The styles every chart draws the other designs in: the ghost (the
//! design before an effect was switched off, faded) and the pinned
//! design A (dashed, labelled A).

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::{DrawResult, Scale, FONT};

/// The label A's text size, px at scale 1 (the charts' tick size).
const FONT_PX: f64 = 13.0;

/// Colour of the ghost curve (the design before an effect was switched
/// off): light grey, under everything else.
pub const GHOST: RGBColor = RGBColor(0xb4, 0xb8, 0xc0);

/// Colour of the pinned design's (A's) curves on every chart: dark grey,
/// dashed, apart from the live design's colours and the ghost's.
pub const PINNED: RGBColor = RGBColor(0x4a, 0x4a, 0x55);

/// Whether an SVG shows the pinned design: A's dashed colour (many dash
/// segments) and the label A.
#[cfg(test)]
pub(crate) fn shows_pinned(svg: &str) -> bool {
    let hex = crate::plot::css_hex(PINNED).to_uppercase();
    svg.matches(&format!("stroke=\"{hex}\"")).count() > 5 && svg.contains(">\nA\n</text>")
}

/// Draws A's curve (`pieces`, in the chart's coordinates) dashed, with
/// the label "A" at `label_at` or else its last visible point. Shared by
/// every chart that shows the pinned design. (`plot` is the chart's
/// plotting area, primary or secondary.)
pub fn draw_pinned<DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    plot: &DrawingArea<DB, Cartesian2d<X, Y>>,
    pieces: &[Vec<(f64, f64)>],
    label_at: Option<(f64, f64)>,
    sc: Scale,
) -> DrawResult<DB>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for piece in pieces.iter().filter(|p| p.len() >= 2) {
        plot.draw(&DashedPathElement::new(
            piece.clone(),
            sc.u(7),
            sc.u(4),
            PINNED.stroke_width(sc.u(2)),
        ))?;
    }
    if let Some(end) = label_at.or_else(|| pieces.iter().rev().find_map(|p| p.last().copied())) {
        let (x, y) = plot.map_coordinate(&end);
        let font = (FONT, sc.font(FONT_PX)).into_font().color(&PINNED);
        area.draw(&Text::new(
            "A".to_string(),
            (x + sc.i(5), y - sc.i(18)),
            font,
        ))?;
    }
    Ok(())
}
