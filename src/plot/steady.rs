//! Axis windows that hold still while a control is dragged.
//!
//! A chart that rescales to its data on every input never shows its data
//! move: the minimum of the energy stays where it is and the axes slide
//! under it. These windows change in steps instead: a window is kept while
//! the data stay inside it and fill enough of it ([`KEEP_FILL`]); when it
//! must change, the new one leaves room ([`ROOM`]) so the next inputs fit
//! too, and its ends are rounded to a tick step. Growing and shrinking
//! thresholds differ by a factor of about 2 (hysteresis), so a drag back
//! and forth over one value does not flip between two windows.

use super::layout::nice_step;

/// A window is kept while the data span at least this fraction of it.
pub const KEEP_FILL: f64 = 0.25;

/// Room a new window leaves on each side, as a fraction of that side's
/// extent from 0 (the data of these charts include 0).
pub const ROOM: f64 = 0.6;

/// The window for data `lo..hi` (lo ≤ 0 ≤ hi, as ΔU relative to the flat
/// state), kept from `prev` when the data fit it and fill at least
/// [`KEEP_FILL`] of it, else a new one: the data with [`ROOM`] on each
/// side and 6 % of their span, ends rounded outwards to a tick step
/// (about five ticks).
pub fn window(prev: Option<(f64, f64)>, (lo, hi): (f64, f64)) -> (f64, f64) {
    let (lo, hi) = (lo.min(0.0), hi.max(0.0));
    if let Some((a, b)) = prev {
        let fits = a <= lo && hi <= b && b > a;
        if fits && hi - lo >= KEEP_FILL * (b - a) {
            return (a, b);
        }
    }
    fresh((lo, hi))
}

/// A new window for `lo..hi` (see [`window`]).
pub fn fresh((lo, hi): (f64, f64)) -> (f64, f64) {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        // Flat data (V = 0 with no load): a unit window about 0, in J
        // scaled to the data's own size if it has one.
        let s = lo.abs().max(hi.abs());
        let s = if s.is_finite() && s > 0.0 { s } else { 1e-9 };
        return (-s, s);
    }
    let a = lo - 0.06 * span + ROOM * lo;
    let b = hi + 0.06 * span + ROOM * hi;
    let step = nice_step((b - a) / 5.0);
    let a = (a / step).floor() * step;
    let b = (b / step).ceil() * step;
    // −0 prints as "-0": the end at zero is +0.
    (a + 0.0, b + 0.0)
}

/// The ladder a steady reach (an x window from 0) is rounded up to:
/// 1, 1.5, 2, 3, 5, 7.5 × 10ᵏ, at most 1.67 apart.
const LADDER: [f64; 6] = [1.0, 1.5, 2.0, 3.0, 5.0, 7.5];

/// The smallest ladder value ≥ `x` > 0.
pub(crate) fn ladder_up(x: f64) -> f64 {
    super::ceil_on(&LADDER, x)
}

/// A marker is kept in a window `0..reach` while it lies between
/// `reach / REACH_SHRINK` and `reach / REACH_GROW` (signed alike).
pub const REACH_GROW: f64 = 1.25;
pub const REACH_SHRINK: f64 = 4.0;

/// A steady reach (signed; the window is 0..reach) for a marker at `at`,
/// where the chart wants `want` (same sign, |want| > |at|): the previous
/// reach while the marker is well inside it (between 1/4 and 1/1.25 of
/// it), else `want` rounded up on [`LADDER`]. Non-finite or zero inputs
/// give `want`.
pub fn reach(prev: Option<f64>, at: f64, want: f64) -> f64 {
    if !(want.is_finite() && want != 0.0) {
        return want;
    }
    if let Some(r) = prev.filter(|r| r.is_finite() && *r != 0.0) {
        let x = at / r;
        if (1.0 / REACH_SHRINK..=1.0 / REACH_GROW).contains(&x) {
            return r;
        }
    }
    want.signum() * ladder_up(want.abs())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_window_holds_while_the_data_fit_and_fill_it() {
        let w = window(None, (-1.0, 2.0));
        assert!(w.0 <= -1.0 && w.1 >= 2.0);
        // Room: the data fill about half of a new window.
        let fill = 3.0 / (w.1 - w.0);
        assert!((0.4..=0.75).contains(&fill), "{w:?}: {fill}");
        // Growing 20 % keeps it; shrinking to 60 % keeps it (a new
        // window is about half full, KEEP_FILL a quarter).
        assert_eq!(window(Some(w), (-1.2, 2.4)), w);
        assert_eq!(window(Some(w), (-0.6, 1.2)), w);
        // Out of it, or too empty: a new one that fits.
        let g = window(Some(w), (-1.0, 1.2 * w.1));
        assert!(g != w && g.1 >= 1.2 * w.1);
        let s = window(Some(w), (-0.1, 0.2));
        assert!(s != w && s.1 >= 0.2 && s.1 < w.1);
    }

    #[test]
    fn a_drag_over_four_decades_rescales_in_few_steps() {
        // ΔU ∝ V² from 0.05 to 20 kV in 0.05 kV steps: 400 inputs.
        let mut w = None;
        let mut changes = 0;
        for i in 1..=400 {
            let v = 0.05 * f64::from(i);
            let d = (-2.0 * v * v, 1.0 * v * v);
            let n = window(w, d);
            assert!(n.0 <= d.0 && n.1 >= d.1, "{v}: {n:?}");
            if w != Some(n) {
                changes += 1;
            }
            w = Some(n);
        }
        // Growth by the factor 1/KEEP_FILL-ish per window over a span
        // that grows 160 000 times: log(1.6e5)/log(≥1.7) ≈ 23 at most.
        assert!(changes <= 25, "{changes}");
        // And back down again.
        let mut back = 0;
        for i in (1..400).rev() {
            let v = 0.05 * f64::from(i);
            let n = window(w, (-2.0 * v * v, v * v));
            if w != Some(n) {
                back += 1;
            }
            w = Some(n);
        }
        assert!(back <= 25, "{back}");
    }

    #[test]
    fn one_value_dragged_back_and_forth_does_not_flip() {
        // Hysteresis: at the value where a window was just replaced,
        // a small step back keeps the new one.
        let w0 = window(None, (-1.0, 1.0));
        let mut v = 1.0;
        let mut w = w0;
        while window(Some(w), (-v, v)) == w {
            v *= 1.01;
        }
        let w1 = window(Some(w), (-v, v));
        w = w1;
        assert_eq!(window(Some(w), (-v / 1.02, v / 1.02)), w1);
    }

    #[test]
    fn flat_data_get_a_window_about_zero() {
        let w = window(None, (0.0, 0.0));
        assert!(w.0 < 0.0 && w.1 > 0.0 && w.1.is_finite());
    }

    #[test]
    fn a_reach_moves_up_the_ladder_with_hysteresis() {
        assert_eq!(ladder_up(1.0), 1.0);
        assert_eq!(ladder_up(1.01), 1.5);
        assert_eq!(ladder_up(80.0), 100.0);
        assert_eq!(ladder_up(0.016), 0.02);
        // θ growing from 10° to 100° with want = 1.6 θ: each reach holds
        // the marker between a quarter and 1/1.25 of it.
        let mut r = None;
        let mut changes = 0;
        let mut th = 10.0;
        while th < 100.0 {
            let n = reach(r, th, 1.6 * th);
            assert!(
                th <= n / REACH_GROW + 1e-9 && th >= n / REACH_SHRINK - 1e-9,
                "{th}: {n}"
            );
            if r != Some(n) {
                changes += 1;
            }
            r = Some(n);
            th *= 1.01;
        }
        // A decade of θ in rungs ≤ 1.67 apart, each held over ≥ 1.25×:
        // at most ln 10 / ln 1.25 ≈ 10.3 changes.
        assert!(changes <= 11, "{changes}");
        // Backwards bending: the sign is kept.
        assert_eq!(reach(None, -10.0, -16.0), -20.0);
        assert_eq!(reach(Some(-20.0), -12.0, -19.2), -20.0);
    }
}
