//! The θ–V chart's axes and windows: the automatic window, zoom and pan
//! maths, the log–log view and the note on what the window shows.

use crate::analysis::curves::ThetaVCurve;
use crate::analysis::BranchEnd;
use crate::plot::format::sig;
use crate::plot::{nice_ceil, tick};

/// The θ axis of a curve (pure view maths on the analysis's data).
impl ThetaVCurve {
    /// Bottom of the θ axis: 0, or a round number below the smallest
    /// angle when a load bends the actuator backwards (θ < 0).
    pub fn theta_axis_min(&self) -> f64 {
        let m = self
            .points
            .iter()
            .map(|p| p.1)
            .filter(|t| t.is_finite())
            .fold(0.0, f64::min);
        if m < 0.0 {
            -nice_ceil(-m * 1.05)
        } else {
            0.0
        }
    }

    /// Top of the θ axis: a round number above the largest angle, ≥ 10°.
    pub fn theta_axis_max(&self) -> f64 {
        let m = self.points.iter().map(|p| p.1).fold(0.0, f64::max);
        nice_ceil((m * 1.05).max(10.0))
    }
}

/// The θ–V chart's axes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Axes {
    /// V from 0 and θ from 0, linear: the whole branch up to the fold.
    #[default]
    Linear,
    /// Both axes logarithmic, V from [`LOG_V_MIN_FRACTION`] · V_max: the
    /// low-voltage part becomes a straight line of slope 2 (θ ∝ V²).
    LogLog,
}

impl Axes {
    /// Log–log if `loglog`, else linear (the link's `loglog` flag).
    pub fn from_loglog(loglog: bool) -> Self {
        if loglog {
            Axes::LogLog
        } else {
            Axes::Linear
        }
    }
}

/// Left end of the log–log V axis as a fraction of V_max: two decades.
pub const LOG_V_MIN_FRACTION: f64 = 0.01;

/// The caption of the slope-2 reference line on log–log axes.
pub const QUADRATIC_CAPTION: &str = "θ ∝ V² at low voltage";

/// The log–log view of a curve: its axis ranges and the points that fall
/// on them (V ≥ V_lo and θ > 0; log axes cannot show θ = 0).
#[derive(Clone, Debug, PartialEq)]
pub struct LogView {
    /// V axis, kV: V_max/100 to V_max.
    pub v: (f64, f64),
    /// θ axis, degrees: a power of ten at or below the smallest angle
    /// shown, to the linear chart's top.
    pub theta: (f64, f64),
    /// The points drawn, (kV, deg).
    pub points: Vec<(f64, f64)>,
}

impl LogView {
    /// The log–log view of `curve`.
    pub fn of(curve: &ThetaVCurve) -> Self {
        let v_hi = curve.v_max_kv;
        let v_lo = v_hi * LOG_V_MIN_FRACTION;
        let points: Vec<(f64, f64)> = curve
            .points
            .iter()
            .copied()
            .filter(|&(v, t)| v >= v_lo && t > 0.0 && t.is_finite())
            .collect();
        let theta_hi = curve.theta_axis_max();
        let theta_lo = points.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
        let theta_lo = if theta_lo.is_finite() {
            10f64.powf(theta_lo.log10().floor()).min(theta_hi / 10.0)
        } else {
            theta_hi / 100.0
        };
        LogView {
            v: (v_lo, v_hi),
            theta: (theta_lo, theta_hi),
            points,
        }
    }

    /// The slope-2 reference line θ = θ₁ (V/V₁)² through the lowest-V point
    /// (V₁, θ₁), clipped to the axes: its two ends, if there is a point.
    pub fn quadratic_reference(&self) -> Option<[(f64, f64); 2]> {
        let &(v1, t1) = self.points.first()?;
        let v_at = |t: f64| v1 * (t / t1).sqrt();
        let v_start = self.v.0.max(v_at(self.theta.0));
        let v_end = self.v.1.min(v_at(self.theta.1));
        let t_at = |v: f64| t1 * (v / v1).powi(2);
        (v_end > v_start).then(|| [(v_start, t_at(v_start)), (v_end, t_at(v_end))])
    }
}

/// How far above the design's limit θ the automatic linear axis reaches
/// (before rounding up): the limit sits at 80 % of the height or lower.
pub const LIMIT_HEADROOM: f64 = 1.25;

/// Half a turn, deg: the tip points back along the clamp. A scene with no
/// limit (breakdown or pull-in) of its own gets this as the automatic θ
/// axis's working limit ([`Window::fit_limit`]: the top at 1.25 × 180° →
/// 250°). Table 2's branch runs on to 3100° at pull-in, and the state at
/// 5 kV (41°) sat on a 0–4000° axis; now it is at 17 % of the height.
/// The axis does not depend on V, so a V drag redraws no curve and the
/// state goes off the top (an arrow with its value) only past 250°.
pub const WORKING_THETA_DEG: f64 = 180.0;

/// What the window shows of the branch, in words: when part of it lies
/// above the top, what (the fold, or the largest angle drawn) and how to
/// see it, and `true`; else that the whole branch is in view, and
/// `false`. The page shows one or the other under the automatic view (a
/// design change that brings the whole branch into view swaps a
/// sentence, not the layout). None without points.
pub fn branch_note(curve: &ThetaVCurve, w: &Window) -> Option<(String, bool)> {
    let top = w.theta.1;
    let max = curve
        .points
        .iter()
        .map(|p| p.1)
        .fold(f64::NEG_INFINITY, f64::max);
    if !max.is_finite() {
        return None;
    }
    let end = curve.end.map(|(v, t)| {
        let (v, t) = (sig(v, 4), sig(t, 4));
        match curve.branch_end {
            BranchEnd::Fold { .. } => format!("the pull-in at {v} kV (θ = {t}°)"),
            BranchEnd::Locking { .. } => {
                format!("the branch's end at {v} kV (θ = {t}°), where the elastomer locks")
            }
            _ => format!("the branch's end at {v} kV (θ = {t}°), where λ1 reaches its limit"),
        }
    });
    if !(max > top) {
        return Some((
            match end {
                Some(e) => format!("The whole branch is in view, up to {e}."),
                None => format!(
                    "The whole branch is in view, to {} kV.",
                    sig(curve.v_max_kv, 4)
                ),
            },
            false,
        ));
    }
    let what = end.unwrap_or_else(|| {
        format!(
            "the branch rise to {}° at {} kV",
            sig(max, 4),
            sig(curve.v_max_kv, 4)
        )
    });
    Some((
        format!(
            "The θ axis ends at {}°: zoom out (− or “Show the whole branch”) to see {what}.",
            tick(top)
        ),
        true,
    ))
}

/// The part of the (V, θ) plane the chart shows: V in kV, θ in degrees.
/// On log–log axes both ranges are positive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Window {
    pub v: (f64, f64),
    pub theta: (f64, f64),
}

impl Window {
    /// The whole branch (and the ghost's, if any): linear from 0 to V_max
    /// and to a round θ above the largest angle; log–log as [`LogView`].
    /// `theta_max` (the θ-range control, degrees) replaces the top.
    pub fn auto(
        curve: &ThetaVCurve,
        ghost: Option<&ThetaVCurve>,
        axes: Axes,
        theta_max: Option<f64>,
    ) -> Self {
        let top = ghost.map_or(0.0, ThetaVCurve::theta_axis_max);
        let top = curve.theta_axis_max().max(top);
        let theta_max = theta_max.filter(|t| t.is_finite() && *t > 0.0);
        match axes {
            Axes::Linear => Window {
                v: (0.0, curve.v_max_kv),
                theta: (
                    curve
                        .theta_axis_min()
                        .min(ghost.map_or(0.0, ThetaVCurve::theta_axis_min)),
                    theta_max.unwrap_or(top),
                ),
            },
            Axes::LogLog => {
                let lv = LogView::of(curve);
                let lo = ghost.map_or(lv.theta.0, |g| lv.theta.0.min(LogView::of(g).theta.0));
                let hi = theta_max.unwrap_or(top);
                Window {
                    v: lv.v,
                    theta: (lo.min(hi / 10.0), hi),
                }
            }
        }
    }

    /// The automatic window fitted to the design's limit (breakdown or
    /// pull-in, whichever comes first) at `limit_theta_deg`: on linear
    /// axes θ runs to a round number above 1.25× the limit's θ, so the
    /// working range fills the chart instead of sitting on the axis. The
    /// top only ever comes down (a branch that stays below it keeps its
    /// own), and log–log axes, a missing or non-positive limit, or a top
    /// that would not clear the bottom leave the window as it is. A scene
    /// without a limit is fitted to [`WORKING_THETA_DEG`].
    pub fn fit_limit(self, axes: Axes, limit_theta_deg: Option<f64>) -> Self {
        let Some(t) = limit_theta_deg.filter(|t| t.is_finite() && *t > 0.0) else {
            return self;
        };
        if axes != Axes::Linear {
            return self;
        }
        let top = nice_ceil(t * LIMIT_HEADROOM);
        if top < self.theta.1 && top > self.theta.0 {
            Window {
                theta: (self.theta.0, top),
                ..self
            }
        } else {
            self
        }
    }

    /// A value on `axes` in the coordinate zoom and pan work in (log10 on
    /// log axes).
    fn fwd(axes: Axes, x: f64) -> f64 {
        match axes {
            Axes::Linear => x,
            Axes::LogLog => x.log10(),
        }
    }

    fn back(axes: Axes, u: f64) -> f64 {
        match axes {
            Axes::Linear => u,
            Axes::LogLog => 10f64.powf(u),
        }
    }

    /// Both ranges in the working coordinate.
    fn fwd_ranges(&self, axes: Axes) -> [(f64, f64); 2] {
        [self.v, self.theta].map(|(a, b)| (Self::fwd(axes, a), Self::fwd(axes, b)))
    }

    /// `theta_floor` (deg, ≤ 0): the lowest θ a linear window may show:
    /// 0, or the bottom of a window that already reaches below zero (a
    /// load bending the actuator backwards).
    fn from_ranges(axes: Axes, [v, t]: [(f64, f64); 2], theta_floor: f64) -> Self {
        let w = Window {
            v: (Self::back(axes, v.0), Self::back(axes, v.1)),
            theta: (Self::back(axes, t.0), Self::back(axes, t.1)),
        };
        match axes {
            // Nothing lies below V = 0 or the floor: slide the window up.
            Axes::Linear => {
                let lift =
                    |(a, b): (f64, f64), lo: f64| if a < lo { (lo, b - a + lo) } else { (a, b) };
                Window {
                    v: lift(w.v, 0.0),
                    theta: lift(w.theta, theta_floor.min(0.0)),
                }
            }
            Axes::LogLog => w,
        }
    }

    /// Zoomed by `factor` (< 1 zooms in) about `at`, a point given as
    /// fractions of the plotting area (x from the left, y from the
    /// bottom). A window narrower than 1e-6 of its value is not zoomed.
    pub fn zoomed(&self, axes: Axes, factor: f64, at: (f64, f64)) -> Self {
        let f = factor.clamp(0.05, 20.0);
        let [v, t] = self.fwd_ranges(axes);
        let z = |(a, b): (f64, f64), frac: f64| {
            let c = a + (b - a) * frac.clamp(0.0, 1.0);
            ((c - (c - a) * f), (c + (b - c) * f))
        };
        let next = Self::from_ranges(axes, [z(v, at.0), z(t, at.1)], self.theta.0);
        if next.is_usable() {
            next
        } else {
            *self
        }
    }

    /// Moved by `by`, fractions of the plotting area (x right, y up).
    pub fn panned(&self, axes: Axes, by: (f64, f64)) -> Self {
        let [v, t] = self.fwd_ranges(axes);
        let p = |(a, b): (f64, f64), d: f64| (a + (b - a) * d, b + (b - a) * d);
        let next = Self::from_ranges(axes, [p(v, by.0), p(t, by.1)], self.theta.0);
        if next.is_usable() {
            next
        } else {
            *self
        }
    }

    /// The window as the chart's axis window (V kV across, θ degrees up).
    pub fn axis_window(&self) -> crate::plot::record::AxisWindow {
        crate::plot::record::AxisWindow {
            x: self.v,
            y: self.theta,
        }
    }

    /// Finite, ordered, and wide enough to draw ticks on.
    pub fn is_usable(&self) -> bool {
        [self.v, self.theta].iter().all(|&(a, b)| {
            a.is_finite() && b.is_finite() && b > a && (b - a) > 1e-6 * a.abs().max(b.abs())
        })
    }

    /// The smallest window holding both.
    pub fn union(&self, o: &Window) -> Window {
        Window {
            v: (self.v.0.min(o.v.0), self.v.1.max(o.v.1)),
            theta: (self.theta.0.min(o.theta.0), self.theta.1.max(o.theta.1)),
        }
    }

    /// Kept within `bounds` (the data and V's range): each range no wider
    /// than the bounds' (in the working coordinate, log10 on log axes),
    /// then slid back inside them. Zooming out thus stops at the whole
    /// branch, and a pan or a zoom about an edge never leaves the data.
    pub fn kept_in(&self, axes: Axes, bounds: &Window) -> Window {
        if !bounds.is_usable()
            || (axes == Axes::LogLog && !(bounds.v.0 > 0.0 && bounds.theta.0 > 0.0))
        {
            return *self;
        }
        let [v, t] = self.fwd_ranges(axes);
        let [bv, bt] = bounds.fwd_ranges(axes);
        let keep = |(a, b): (f64, f64), (lo, hi): (f64, f64)| {
            if b - a >= hi - lo {
                (lo, hi)
            } else if a < lo {
                (lo, lo + (b - a))
            } else if b > hi {
                (hi - (b - a), hi)
            } else {
                (a, b)
            }
        };
        let [v, t] = [keep(v, bv), keep(t, bt)];
        let w = Window {
            v: (Self::back(axes, v.0), Self::back(axes, v.1)),
            theta: (Self::back(axes, t.0), Self::back(axes, t.1)),
        };
        if w.is_usable() {
            w
        } else {
            *self
        }
    }

    /// Where (V kV, θ deg) lies on the window, as fractions of the
    /// plotting area (x from the left, y from the bottom); None if it is
    /// off the window (or cannot be shown on log axes).
    pub fn fraction_of(&self, axes: Axes, (v, t): (f64, f64)) -> Option<(f64, f64)> {
        if !(self.has_v(v) && self.has_theta(t)) {
            return None;
        }
        if axes == Axes::LogLog && !(v > 0.0 && t > 0.0) {
            return None;
        }
        let [rv, rt] = self.fwd_ranges(axes);
        let f = |(a, b): (f64, f64), x: f64| (Self::fwd(axes, x) - a) / (b - a);
        let at = (f(rv, v), f(rt, t));
        (at.0.is_finite() && at.1.is_finite()).then_some(at)
    }

    /// Whether V (kV) is on the chart.
    pub fn has_v(&self, v: f64) -> bool {
        v >= self.v.0 && v <= self.v.1
    }

    /// Whether θ (degrees) is on the chart.
    pub fn has_theta(&self, t: f64) -> bool {
        t >= self.theta.0 && t <= self.theta.1
    }
}
