//! Chart drawing as pure functions over any plotters [`DrawingBackend`].
//!
//! Start here: each chart is one module with a *data* type, computed from
//! the model and cheap to compare (the UI keeps it in a memo), and a `draw`
//! function that paints it onto a drawing area:
//!
//! * [`theta_v`]: bending angle against voltage along the stable branch,
//!   ending at the fold (pull-in);
//! * [`energy`]: the energy terms against θ at one voltage, with the
//!   equilibrium marked;
//! * [`shape`]: the actuator drawn to scale in its bent state;
//! * [`force`]: the gripper's tip force against θ at one voltage (the
//!   work curve), with the blocked force and the current load;
//! * [`materials`]: the θ–V curves of every material preset overlaid;
//! * [`residuals`]: a fit's residuals against the measured voltage;
//! * [`tornado`]: ∂ln θ/∂ln p per parameter, sorted by magnitude;
//! * [`table1`]: the SI's Table 1 bending angles beside this design's.
//!
//! Nothing here knows the DOM. Every chart draws on one backend,
//! [`record::Recorder`], into a display list ([`record::Picture`]) that the
//! web UI replays on a `<canvas>` and that exports and the tests write as
//! SVG ([`record::Picture::to_svg`]): each chart is compiled once, and a
//! chart whose picture did not change is not repainted. Text is laid out
//! without measuring it (fixed offsets, and the recorder's fixed text
//! estimate), because the browser measures text by forcing a page layout,
//! which is slow.
//!
//! [`DrawingBackend`]: plotters::prelude::DrawingBackend

pub mod accuracy;
pub mod dynamics;
pub mod energy;
pub mod force;
pub mod format;
pub mod ghost;
pub mod layout;
pub mod limits;
pub mod map;
pub mod materials;
pub mod meta;
pub mod record;
pub mod residuals;
pub mod shape;
pub mod steady;
pub mod table1;
pub mod theta_p;
pub mod theta_v;
pub mod tools_overlay;
pub mod tornado;

use plotters::prelude::*;
use plotters::style::RGBColor;

/// The Okabe–Ito palette: distinguishable with every common colour-vision
/// deficiency.
pub mod palette {
    use plotters::style::RGBColor;
    pub const ORANGE: RGBColor = RGBColor(0xE6, 0x9F, 0x00);
    pub const SKY_BLUE: RGBColor = RGBColor(0x56, 0xB4, 0xE9);
    pub const BLUISH_GREEN: RGBColor = RGBColor(0x00, 0x9E, 0x73);
    pub const YELLOW: RGBColor = RGBColor(0xF0, 0xE4, 0x42);
    pub const BLUE: RGBColor = RGBColor(0x00, 0x72, 0xB2);
    pub const VERMILLION: RGBColor = RGBColor(0xD5, 0x5E, 0x00);
    pub const REDDISH_PURPLE: RGBColor = RGBColor(0xCC, 0x79, 0xA7);
    pub const BLACK: RGBColor = RGBColor(0x00, 0x00, 0x00);
}

/// A colour as CSS hex, `#rrggbb` (for legends drawn in HTML).
pub fn css_hex(c: RGBColor) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

/// Text colour and the light grid colour shared by every chart.
pub(crate) const INK: RGBColor = RGBColor(0x22, 0x22, 0x2a);
pub(crate) const GRID: RGBColor = RGBColor(0xe4, 0xe6, 0xea);
/// Font family used for all chart text.
pub(crate) const FONT: &str = "sans-serif";

/// Device pixels per CSS pixel (`devicePixelRatio`). Every size a chart
/// uses (fonts, line widths, margins, offsets) is written in CSS px and
/// scaled by this, and the canvas holds css size × scale pixels, so a
/// high-density screen gets a sharp chart laid out as at scale 1 (plotters
/// rounds to whole device pixels, so scaling a 1× drawing would blur or
/// stair-step instead). Exports draw at [`Scale::ONE`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scale(pub f64);

impl Scale {
    /// One device pixel per CSS pixel.
    pub const ONE: Scale = Scale(1.0);

    /// A scale from `devicePixelRatio`, kept to 1–4 (a bad value reads as 1).
    pub fn from_ratio(r: f64) -> Self {
        if r.is_finite() && r > 0.0 {
            Scale(r.clamp(1.0, 4.0))
        } else {
            Scale::ONE
        }
    }

    /// A length or offset, px.
    pub fn i(self, css_px: i32) -> i32 {
        (f64::from(css_px) * self.0).round() as i32
    }

    /// A size (margin, label area, radius, line width), px, at least 1.
    pub fn u(self, css_px: u32) -> u32 {
        ((f64::from(css_px) * self.0).round() as u32).max(1)
    }

    /// A font size, px.
    pub fn font(self, css_px: f64) -> f64 {
        css_px * self.0
    }

    /// A CSS size in device pixels.
    pub fn size(self, (w, h): (u32, u32)) -> (u32, u32) {
        (
            (f64::from(w) * self.0).round() as u32,
            (f64::from(h) * self.0).round() as u32,
        )
    }
}

/// The error a chart's `draw` returns: whatever the backend reports.
pub type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// A "nice" upper axis limit ≥ `v`: 1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6 or 8
/// times a power of ten.
pub fn nice_ceil(v: f64) -> f64 {
    if !(v.is_finite() && v > 0.0) {
        return 1.0;
    }
    ceil_on(&[1.0, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0], v)
}

/// The smallest `m × 10ᵏ` ≥ `v` > 0 with `m` from `ladder` (ascending,
/// in [1, 10)); a hair of tolerance keeps a `v` on a rung on it.
pub(crate) fn ceil_on(ladder: &[f64], v: f64) -> f64 {
    let p = 10f64.powf(v.log10().floor());
    ladder
        .iter()
        .map(|m| m * p)
        .find(|&x| x >= v * (1.0 - 1e-12))
        .unwrap_or(10.0 * p)
}

/// An axis tick label: the value without trailing zeros ("2.5", "4000").
pub fn tick(v: f64) -> String {
    let r = (v * 1e6).round() / 1e6;
    if r == 0.0 {
        "0".into()
    } else {
        format!("{r}")
    }
}

/// An energy unit chosen so that `max_abs` (J) reads between 1 and 1000.
pub fn energy_unit(max_abs: f64) -> (&'static str, f64) {
    if max_abs >= 1.0 {
        ("J", 1.0)
    } else if max_abs >= 1e-3 {
        ("mJ", 1e3)
    } else if max_abs >= 1e-6 {
        ("µJ", 1e6)
    } else if max_abs >= 1e-9 {
        ("nJ", 1e9)
    } else if max_abs >= 1e-12 {
        // V of a few tens of volts: the energies are picojoules.
        ("pJ", 1e12)
    } else {
        ("fJ", 1e15)
    }
}

/// Draws a legend at the top-left corner of the plotting area: one short
/// line sample and label per row, at fixed offsets (no text measuring).
pub(crate) fn legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    origin: (i32, i32),
    rows: &[(String, ShapeStyle)],
    s: Scale,
) -> DrawResult<DB> {
    let font = (FONT, s.font(13.0)).into_font().color(&INK);
    let row_h = s.i(18);
    // The box holds the longest label at the charts' text estimate
    // (layout::TEXT_EM); 7 px a character (0.54 em) was narrower than the
    // page's font, so "breakdown = V" ran out of the map's legend box.
    let longest = rows
        .iter()
        .map(|r| layout::text_width(&r.0, s.font(13.0)))
        .max()
        .unwrap_or(0);
    let w = s.i(34 + 8) + longest;
    let (x0, y0) = origin;
    area.draw(&Rectangle::new(
        [(x0, y0), (x0 + w, y0 + s.i(6) + row_h * rows.len() as i32)],
        WHITE.mix(0.85).filled(),
    ))?;
    for (i, (label, style)) in rows.iter().enumerate() {
        let y = y0 + s.i(12) + row_h * i as i32;
        area.draw(&PathElement::new(
            vec![(x0 + s.i(6), y), (x0 + s.i(28), y)],
            *style,
        ))?;
        area.draw(&Text::new(
            label.clone(),
            (x0 + s.i(34), y - s.i(7)),
            font.clone(),
        ))?;
    }
    Ok(())
}

#[cfg(test)]
pub(crate) mod test_util {
    use plotters::prelude::*;

    /// Renders with `f` into an SVG string of the given size: recorded
    /// and written as SVG, the path every export takes.
    pub fn svg(
        w: u32,
        h: u32,
        f: impl FnOnce(&DrawingArea<super::record::Recorder, plotters::coord::Shift>),
    ) -> String {
        super::record::record((w, h), f).0.to_svg()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_legend_box_holds_its_longest_label() {
        for zoom in [1.0, 2.0, 1.75] {
            let sc = Scale(zoom);
            let rows = vec![("breakdown = V".to_string(), BLACK.stroke_width(2))];
            let svg = test_util::svg(400, 200, |a| legend(a, (10, 10), &rows, sc).unwrap());
            let w: i32 = svg
                .split("<rect ")
                .nth(1)
                .and_then(|r| r.split("width=\"").nth(1))
                .and_then(|r| r.split('"').next())
                .and_then(|v| v.parse().ok())
                .expect("the legend's box");
            // The text starts 34 px in; it must end inside the box.
            let text = layout::text_width("breakdown = V", sc.font(13.0));
            assert!(
                w >= sc.i(34) + text,
                "zoom {zoom}: box {w} px for text {text} px"
            );
        }
    }

    #[test]
    fn nice_limits() {
        assert_eq!(nice_ceil(41.3), 50.0);
        assert_eq!(nice_ceil(3100.0), 4000.0);
        assert_eq!(nice_ceil(1.0), 1.0);
        assert_eq!(nice_ceil(0.0), 1.0);
        assert_eq!(nice_ceil(f64::NAN), 1.0);
        assert_eq!(css_hex(palette::VERMILLION), "#d55e00");
        assert_eq!(tick(4000.0), "4000");
        assert_eq!(tick(2.5000000001), "2.5");
        assert_eq!(tick(-0.0), "0");
        assert_eq!(energy_unit(2e-5), ("µJ", 1e6));
        assert_eq!(energy_unit(8e-4), ("µJ", 1e6));
        assert_eq!(energy_unit(2e-3), ("mJ", 1e3));
        // Tick labels stay under five characters down to V → 0.
        assert_eq!(energy_unit(8e-10), ("pJ", 1e12));
        assert_eq!(energy_unit(8e-13), ("fJ", 1e15));
        let s = Scale::from_ratio(2.0);
        assert_eq!((s.i(13), s.u(1), s.font(13.0)), (26, 2, 26.0));
        assert_eq!(Scale(1.5).size((801, 500)), (1202, 750));
        assert_eq!(Scale::from_ratio(f64::NAN), Scale::ONE);
        assert_eq!(Scale::from_ratio(0.5), Scale::ONE);
    }
}
