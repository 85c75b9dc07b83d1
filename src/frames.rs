//! Frame pacing for work done in slices on the page's main thread (the
//! design map, the fit, the optimiser: `ui::job`, paced by
//! `ui::slices`). A slice still running when a frame is due holds the
//! frame back, so a slice is cut to
//! end [`MARGIN_MS`] before the next frame, from the times the page saw
//! frames begin. Plain arithmetic on those times, so it is tested
//! natively; the page feeds it from animation-frame callbacks.

/// Longest slice, ms (shorter when a frame is due sooner).
pub const CHUNK_MS: f64 = 4.0;

/// A slice ends this long before the next frame is due, ms: the frame's
/// own work (input, animation callbacks) starts on time.
pub const MARGIN_MS: f64 = 1.0;

/// A slice shorter than this is not started, ms: the work waits until
/// the frame is painted instead.
pub const MIN_SLICE_MS: f64 = 1.0;

/// How long a frame may be late before slices yield to it, ms (it is
/// waiting for the main thread).
pub const OVERDUE_MS: f64 = 1.0;

/// With no frame seen for this long, ms, none is coming soon (a hidden
/// page has none, and an idle page needs none): slices run at full length.
pub const STALE_MS: f64 = 50.0;

/// 60 Hz until a gap between two frames has been seen, ms.
pub const DEFAULT_GAP_MS: f64 = 1000.0 / 60.0;

/// Gaps outside this range, ms, are not a frame rate (a page in the
/// background, or a thread held by something else) and are not kept.
const GAPS_MS: std::ops::RangeInclusive<f64> = 5.0..=40.0;

/// What the page knows of its frames.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frames {
    /// When the last frame began, ms (0: none seen).
    pub last_ms: f64,
    /// The last few gaps between frames, ms (0: not seen). Their minimum
    /// is the frame interval: a missed frame makes a gap longer, never
    /// shorter.
    gaps: [f64; 4],
    /// An animation-frame callback is pending (the page is watching).
    pub watching: bool,
    /// When sliced work last asked, ms (the watch ends after a quiet spell).
    pub used_ms: f64,
}

impl Frames {
    pub const NONE: Frames = Frames {
        last_ms: 0.0,
        gaps: [0.0; 4],
        watching: false,
        used_ms: 0.0,
    };

    /// A frame began at `t`, ms.
    pub fn began(&mut self, t: f64) {
        let gap = t - self.last_ms;
        if self.last_ms > 0.0 && GAPS_MS.contains(&gap) {
            self.gaps.rotate_right(1);
            self.gaps[0] = gap;
        }
        self.last_ms = t;
    }

    /// The frame interval, ms.
    pub fn gap_ms(&self) -> f64 {
        let g = self
            .gaps
            .iter()
            .copied()
            .filter(|g| *g > 0.0)
            .fold(f64::INFINITY, f64::min);
        if g.is_finite() {
            g
        } else {
            DEFAULT_GAP_MS
        }
    }

    /// How long a slice starting at `now` (ms) may run: [`CHUNK_MS`], cut
    /// to end [`MARGIN_MS`] before the next frame is due; 0 while a frame
    /// is overdue. With no frame times, or stale ones, [`CHUNK_MS`].
    pub fn budget_ms(&self, now: f64) -> f64 {
        if self.last_ms <= 0.0 {
            return CHUNK_MS;
        }
        let since = now - self.last_ms;
        if !(since < STALE_MS) {
            return CHUNK_MS;
        }
        let gap = self.gap_ms();
        if since > gap + OVERDUE_MS {
            return 0.0;
        }
        (gap - since - MARGIN_MS).clamp(0.0, CHUNK_MS)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Frames every `gap` ms from `t0`, `n` of them.
    fn seen(t0: f64, gap: f64, n: usize) -> Frames {
        let mut f = Frames::NONE;
        for k in 0..n {
            f.began(t0 + gap * k as f64);
        }
        f
    }

    #[test]
    fn without_frames_a_slice_is_full_length() {
        assert_eq!(Frames::NONE.budget_ms(1234.0), CHUNK_MS);
        // One frame gives no interval yet: 60 Hz is assumed.
        let f = seen(1000.0, 16.0, 1);
        assert_eq!(f.gap_ms(), DEFAULT_GAP_MS);
    }

    #[test]
    fn a_slice_ends_a_margin_before_the_next_frame() {
        let f = seen(1000.0, 16.0, 3); // last at 1032, next due 1048
        assert_eq!(f.gap_ms(), 16.0);
        // Early in the frame: the whole chunk fits.
        assert_eq!(f.budget_ms(1034.0), CHUNK_MS);
        // Late: cut to end MARGIN_MS before 1048 (1044 + 3 = 1047).
        assert_eq!(f.budget_ms(1044.0), 16.0 - 12.0 - MARGIN_MS);
        // Within the margin: nothing (the next slice waits for the frame).
        assert_eq!(f.budget_ms(1047.5), 0.0);
        assert!(f.budget_ms(1047.5) < MIN_SLICE_MS);
    }

    #[test]
    fn an_overdue_frame_is_waited_for_and_a_stale_one_is_not() {
        let f = seen(1000.0, 16.0, 3); // next due 1048
                                       // The frame is late: the main thread held it; yield to it.
        assert_eq!(f.budget_ms(1048.0 + OVERDUE_MS + 0.5), 0.0);
        // No frame for STALE_MS: none is coming (a hidden page).
        assert_eq!(f.budget_ms(1032.0 + STALE_MS), CHUNK_MS);
        assert_eq!(f.budget_ms(f64::NAN), CHUNK_MS);
    }

    #[test]
    fn a_missed_frame_does_not_stretch_the_interval() {
        let mut f = seen(1000.0, 16.0, 3);
        f.began(1032.0 + 32.0); // one frame missed: a 32 ms gap
        assert_eq!(f.gap_ms(), 16.0);
        // A page in the background (a 1 s gap) is not a frame rate.
        f.began(2064.0);
        assert_eq!(f.gap_ms(), 16.0);
        assert_eq!(f.last_ms, 2064.0);
    }

    proptest! {
        /// For any frame rate from 25 to 144 Hz and any moment: the budget
        /// is within [0, CHUNK_MS], and a slice given it ends at least
        /// MARGIN_MS before the next frame is due (floating-point slack
        /// 1e-9 ms on times of ~1e3–1e6 ms).
        #[test]
        fn a_slice_never_runs_into_the_next_frame(
            t0 in 1.0f64..1e6,
            gap in 1000.0f64 / 144.0..40.0,
            n in 2usize..8,
            into in 0.0f64..1.0,
        ) {
            let f = seen(t0, gap, n);
            let last = f.last_ms;
            let now = last + into * (gap + OVERDUE_MS);
            let b = f.budget_ms(now);
            prop_assert!((0.0..=CHUNK_MS).contains(&b));
            if b > 0.0 {
                prop_assert!(now + b <= last + gap - MARGIN_MS + 1e-9);
            }
        }
    }
}
