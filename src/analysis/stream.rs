//! Sweeps that stream: each point goes to a callback as soon as it is
//! solved, so a sweep of any length runs in constant memory, and any
//! contiguous range of the grid can be solved on its own (cold-started at
//! its first point, then continued serially), so fixed chunks can run on
//! several threads and still give the same numbers whatever the thread
//! count.
//!
//! [`Model::sweep_each_filled`] is the one continuation loop:
//! [`Model::sweep_each`] is it with every field filled, and
//! [`Model::sweep`] collects that over the whole grid (so the two are the
//! same states, bit for bit; the golden sweeps in tests/golden pin them).
//! `dea sweep` runs it with [`Fill::Row`], the fields a CSV row prints.

use std::ops::Range;

use super::equilibrium::{BranchEnd, Cost, Fill, Solution, State, Sweep};
use crate::model::energy::Model;
use crate::numerics::solver;

/// The voltages of a sweep: `steps` points from `from_kv` to `to_kv` (kV),
/// both ends included, in either direction, evenly spaced.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    pub from_kv: f64,
    pub to_kv: f64,
    pub steps: usize,
}

impl Grid {
    /// Voltage of point `i` (kV): the double nearest the exact grid point
    /// `from + (to − from)·i/(steps − 1)` of the decimals `from` and `to`
    /// stand for, so a grid asked for in decimals prints as those decimals
    /// (0..30 kV in 301 points gives 0.7, not 0.7000000000000001).
    ///
    /// `from` and `to` are read as the decimals m·10⁻ᵏ with the fewest
    /// digits after the point that round to them (what the user typed),
    /// the grid point is formed in integers, (A·(n − i) + B·i) / (n·10ᵏ)
    /// with n = steps − 1, and rounded once. Both ends come back exactly.
    /// [`Model::sweep`] and the hysteresis sweep use this too, so every
    /// sweep's grid is the same bits. A value with no such decimal (more
    /// than 22 decimals or 16 digits) or a grid too large for 128-bit
    /// integers falls back to `from + (to − from)·(i/n)`, within a few
    /// ulps of the same point.
    pub fn voltage(&self, i: usize) -> f64 {
        if self.steps <= 1 {
            return self.from_kv;
        }
        let n = self.steps - 1;
        exact_grid_point(self.from_kv, self.to_kv, i, n)
            .unwrap_or_else(|| self.from_kv + (self.to_kv - self.from_kv) * (i as f64 / n as f64))
    }
}

/// Powers of ten that are exact doubles (5²² < 2⁵³).
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// 2⁵³: integers up to it are exact doubles.
const EXACT_INT: f64 = 9_007_199_254_740_992.0;

/// `x` as m·10⁻ᵏ with the fewest decimals k ≤ 22 such that m is an
/// integer below 2⁵³ and m/10ᵏ rounds to `x` (m and 10ᵏ are exact, so
/// the one division is correctly rounded and the test is exact).
fn short_decimal(x: f64) -> Option<(i128, u32)> {
    if !x.is_finite() {
        return None;
    }
    for (k, p) in POW10.iter().enumerate() {
        let m = (x * p).round();
        if m.abs() >= EXACT_INT {
            return None;
        }
        if m / p == x {
            return Some((m as i128, k as u32));
        }
    }
    None
}

/// `from` and `to` as integers over one power of ten, (A, B, 10ᵏ); None
/// if either has no short decimal or they overflow.
fn grid_decimals(from: f64, to: f64) -> Option<(i128, i128, i128)> {
    let (a, ka) = short_decimal(from)?;
    let (b, kb) = short_decimal(to)?;
    let k = ka.max(kb);
    let a = a.checked_mul(10i128.checked_pow(k - ka)?)?;
    let b = b.checked_mul(10i128.checked_pow(k - kb)?)?;
    Some((a, b, 10i128.checked_pow(k)?))
}

/// A grid's decimals as found (see `LAST_DECIMALS`), keyed by the bits
/// of (from, to).
type GridDecimals = Option<((u64, u64), Option<(i128, i128, i128)>)>;

std::thread_local! {
    /// The last grid's decimals, keyed by the bits of (from, to): a sweep
    /// asks for every point of one grid, and finding the decimals (up to
    /// 23 trial divisions each) would cost more than the rest of a point.
    static LAST_DECIMALS: std::cell::Cell<GridDecimals> = const { std::cell::Cell::new(None) };
}

/// The double nearest (A·(n − i) + B·i)/(n·10ᵏ) for `from` = A·10⁻ᵏ and
/// `to` = B·10⁻ᵏ; None if either has no short decimal or the integers
/// overflow.
fn exact_grid_point(from: f64, to: f64, i: usize, n: usize) -> Option<f64> {
    let key = (from.to_bits(), to.to_bits());
    let (a, b, p10) = LAST_DECIMALS.with(|c| match c.get() {
        Some((k, d)) if k == key => d,
        _ => {
            let d = grid_decimals(from, to);
            c.set(Some((key, d)));
            d
        }
    })?;
    let (i, n) = (i128::try_from(i).ok()?, i128::try_from(n).ok()?);
    // Usually A·n, B·n and n·10ᵏ are all below 2⁵³: then the numerator
    // and the denominator are exact doubles and one division rounds
    // correctly. (The bounds are checked in u128, where A, B, 10ᵏ and n
    // below 2⁶⁴ cannot overflow; checked i128 products are slow calls.)
    let exact = 1u128 << 53;
    let big = a.unsigned_abs().max(b.unsigned_abs());
    let (nu, pu) = (n.unsigned_abs(), p10.unsigned_abs());
    if big >> 64 == 0 && pu >> 64 == 0 && nu >> 64 == 0 && big * nu <= exact && pu * nu <= exact {
        // Both below 2⁵³ in magnitude: exact as i64 and as f64 (an i128
        // to f64 conversion is a slow library call).
        let num = (a * (n - i) + b * i) as i64;
        return Some(num as f64 / (n * p10) as i64 as f64);
    }
    let num = a.checked_mul(n - i)?.checked_add(b.checked_mul(i)?)?;
    let den = n.checked_mul(p10)?;
    let q = div_nearest(num.unsigned_abs(), den.unsigned_abs());
    Some(if num < 0 { -q } else { q })
}

/// a/b rounded to the nearest double (ties to even), b > 0, b < 2¹²⁷.
/// Exact operands below 2⁵³ take one IEEE division, which is correctly
/// rounded; larger ones a binary long division to 55 bits plus a sticky
/// bit. The quotients met here (≥ 10⁻⁴⁵, < 2¹²⁸) are normal doubles.
fn div_nearest(a: u128, b: u128) -> f64 {
    const EXACT: u128 = 1 << 53;
    if a <= EXACT && b <= EXACT {
        return a as f64 / b as f64;
    }
    if a == 0 {
        return 0.0;
    }
    let (q, mut r) = (a / b, a % b);
    // mant holds the quotient's leading 55 bits, times 2^-exp.
    let (mut mant, mut exp, sticky);
    let bits = 128 - q.leading_zeros() as i32;
    if bits >= 55 {
        let shift = bits - 55;
        mant = q >> shift;
        exp = shift;
        sticky = (q & ((1u128 << shift) - 1)) != 0 || r != 0;
    } else {
        mant = q;
        exp = 0;
        while mant < (1u128 << 54) {
            r <<= 1;
            mant <<= 1;
            if r >= b {
                r -= b;
                mant |= 1;
            }
            exp -= 1;
        }
        sticky = r != 0;
    }
    let mut m53 = mant >> 2;
    let half = mant & 2 != 0;
    let rest = mant & 1 != 0 || sticky;
    if half && (rest || m53 & 1 == 1) {
        m53 += 1;
    }
    // m53 ≤ 2⁵³ and a power of two: both exact, so the product is too.
    m53 as f64 * 2f64.powi(exp + 2)
}

/// What a streamed range cost: solver iterations and dU/dθ evaluations.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SweepCost {
    pub iterations: u64,
    pub evaluations: u64,
}

impl SweepCost {
    /// Adds another range's cost.
    pub fn add(&mut self, other: SweepCost) {
        self.iterations += other.iterations;
        self.evaluations += other.evaluations;
    }
}

impl Model {
    /// Solves the points `range` of `grid` and hands each to `each` as
    /// (V kV, state or None past the end of the branch), in order.
    ///
    /// The first point of the range starts cold ([`Model::solve`]); each
    /// later one starts from the one before (tangent predictor, bracket
    /// towards `end`). `end` is [`Model::branch_end`] for these `opts`:
    /// found once by the caller and shared by every range of one sweep.
    /// Over `0..grid.steps` this is [`Model::sweep`]; a range starting later
    /// agrees with it to the solver tolerance (its first point is a cold
    /// solve instead of a warm one). The state is lent to `each` (clone it
    /// to keep it).
    pub fn sweep_each(
        &self,
        grid: Grid,
        range: Range<usize>,
        end: BranchEnd,
        opts: &solver::Options,
        each: impl FnMut(f64, Option<&State>),
    ) -> SweepCost {
        self.sweep_each_filled(grid, range, end, opts, Fill::All, each)
    }

    /// [`Model::sweep_each`] with the warm points' states filled as `fill`
    /// says: [`Fill::Row`] for a CSV of the sweep (`dea sweep`), which
    /// prints neither the tip nor the capacitance; every field it fills
    /// has the bits [`Model::sweep_each`] gives. (A range's cold-started
    /// first point is filled whole.)
    pub fn sweep_each_filled(
        &self,
        grid: Grid,
        range: Range<usize>,
        end: BranchEnd,
        opts: &solver::Options,
        fill: Fill,
        mut each: impl FnMut(f64, Option<&State>),
    ) -> SweepCost {
        let mut cost = SweepCost::default();
        let end_theta = end.theta_rad();
        let has_load = !matches!(end, BranchEnd::NoLoad);
        let theta0 = self.rest_theta();
        let end_s = {
            let v = end.v_kv() * 1e3;
            v * v
        };
        // Previous equilibrium: θ, s, dθ/ds.
        let mut prev: Option<(f64, f64, f64)> = None;
        for i in range.start..range.end.min(grid.steps) {
            let v_kv = grid.voltage(i);
            let v = v_kv * 1e3;
            let s = v * v;
            let (sol, slope) = if s == 0.0 || !has_load {
                // θ = 0 (solve goes straight to the rest state here).
                (self.solve(v_kv, opts), None)
            } else if s >= end_s {
                (
                    Solution::NoEquilibrium {
                        end,
                        iterations: 0,
                        evaluations: 0,
                    },
                    None,
                )
            } else {
                match prev {
                    Some((t, sp, dtds)) if t > theta0 || s > sp => {
                        let (lo, hi) = if s > sp { (t, end_theta) } else { (theta0, t) };
                        let x0 = t + dtds * (s - sp);
                        self.root_in_filled(v, lo, hi, x0, opts, Cost::default(), fill)
                    }
                    _ => (self.solve(v_kv, opts), None),
                }
            };
            // Matched by reference: a State is ~0.5 KB, and moving it out
            // of the Solution was a memcpy per point.
            match &sol {
                Solution::Ok(st) => {
                    cost.iterations += u64::from(st.iterations);
                    cost.evaluations += u64::from(st.evaluations);
                    let sl = slope.unwrap_or_else(|| self.slope(st.theta_rad));
                    let dtds = -sl.per_v2_d1 / st.stiffness;
                    prev = Some((st.theta_rad, s, dtds));
                    // By reference: moving it into the callback was
                    // another memcpy per point.
                    each(v_kv, Some(st));
                }
                Solution::NoEquilibrium {
                    iterations,
                    evaluations,
                    ..
                } => {
                    cost.iterations += u64::from(*iterations);
                    cost.evaluations += u64::from(*evaluations);
                    each(v_kv, None);
                }
            }
        }
        cost
    }
}

impl Model {
    /// Equilibria at `steps` voltages from `from_kv` to `to_kv` (both ends
    /// included; either direction). Each point starts from the previous one
    /// (tangent predictor dθ/ds = −P'/U'' and a bracket between it and the
    /// branch end), so a point costs a few Newton steps. The loop is
    /// [`Model::sweep_each`] over the whole grid, collected.
    pub fn sweep(&self, from_kv: f64, to_kv: f64, steps: usize, opts: &solver::Options) -> Sweep {
        let end = self.branch_end(opts);
        let grid = Grid {
            from_kv,
            to_kv,
            steps,
        };
        let mut points = Vec::with_capacity(steps);
        let cost = self.sweep_each(grid, 0..steps, end, opts, |v, st| {
            points.push((v, st.cloned()))
        });
        Sweep {
            scene: self.scene,
            points,
            end,
            // Counts of a sweep that fits in memory fit in u32.
            iterations: u32::try_from(cost.iterations).unwrap_or(u32::MAX),
            evaluations: u32::try_from(cost.evaluations).unwrap_or(u32::MAX),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Params, Scene};

    fn streamed(m: &Model, g: Grid, r: Range<usize>) -> Vec<(f64, Option<State>)> {
        let o = solver::Options::default();
        let mut pts = Vec::new();
        m.sweep_each(g, r, m.branch_end(&o), &o, |v, s| pts.push((v, s.cloned())));
        pts
    }

    /// `num`·10⁻ᵏ as a decimal, written from the integers (not through a
    /// float): what a grid point must print as.
    fn decimal(num: i64, k: u32) -> String {
        let p = 10i64.pow(k);
        let (sign, a) = (if num < 0 { "-" } else { "" }, num.unsigned_abs());
        let (int, frac) = (a / p as u64, a % p as u64);
        let frac = format!("{frac:0w$}", w = k as usize);
        let frac = frac.trim_end_matches('0');
        if frac.is_empty() {
            format!("{sign}{int}")
        } else {
            format!("{sign}{int}.{frac}")
        }
    }

    /// Every grid point prints as its exact decimal (0..30 kV in 301
    /// points once gave 0.7000000000000001 in 68 rows), up,
    /// down, from a non-zero start, and with a step of four decimals;
    /// both ends come back exactly.
    #[test]
    fn grid_points_print_as_their_decimals() {
        // (from, to, steps, from·10ᵏ, step·10ᵏ, k)
        for (from, to, steps, a, d, k) in [
            (0.0, 30.0, 301, 0, 1, 1),
            (30.0, 0.0, 301, 300, -1, 1),
            (0.0, 25.0, 101, 0, 25, 2),
            (0.1, 29.8, 298, 1, 1, 1),
            (0.1, 30.1, 100_001, 1000, 3, 4),
            (29.8, 0.7, 292, 298, -1, 1),
        ] {
            let g = Grid {
                from_kv: from,
                to_kv: to,
                steps,
            };
            for i in 0..steps {
                let want = decimal(a + d * i as i64, k);
                assert_eq!(format!("{}", g.voltage(i)), want, "{g:?} {i}");
            }
            assert_eq!(g.voltage(0), from);
            assert_eq!(g.voltage(steps - 1), to);
        }
    }

    /// A grid point with no short decimal (0..1 kV in 3 intervals) is the
    /// double nearest the exact quotient: 1/3 and 2/3 as Rust parses them
    /// (the parser rounds correctly), and ties round to even.
    #[test]
    fn grid_points_are_correctly_rounded_quotients() {
        let g = Grid {
            from_kv: 0.0,
            to_kv: 1.0,
            steps: 4,
        };
        assert_eq!(g.voltage(1), 1.0 / 3.0);
        assert_eq!(g.voltage(2), 2.0 / 3.0);
        // The long division (operands above 2⁵³) against exact cases:
        // a·2ˢ / b·2ˢ is a/b, which one IEEE division rounds correctly for
        // a, b < 2⁵³. Pseudo-random operands (xorshift, fixed seed).
        let mut x = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        for _ in 0..100_000 {
            let a = next() >> (11 + next() % 40);
            let b = (next() >> (11 + next() % 40)).max(1);
            let s = 1 + next() % 60;
            let want = a as f64 / b as f64;
            assert_eq!(div_nearest(u128::from(a) << s, u128::from(b) << s), want);
        }
        // Ties to even: 2⁵³ + 1 and 2⁵³ + 3 lie halfway between doubles.
        let two53 = 1u128 << 53;
        for (n, want) in [(two53 + 1, two53), (two53 + 3, two53 + 4)] {
            assert_eq!(div_nearest(n << 70, 1 << 70), want as f64);
        }
        // Just above a tie rounds up (the sticky bit).
        assert_eq!(
            div_nearest(((two53 + 1) << 70) + 1, 1 << 70),
            (two53 + 2) as f64
        );
    }

    /// Values with no short decimal (0.1 + 0.2 = 0.30000000000000004, 17
    /// digits) keep the old grid, `from + (to − from)·(i/n)`, which is
    /// within a few ulps of the exact point: both are then the same grid
    /// to the eye, and the old one costs nothing to explain.
    #[test]
    fn values_without_a_short_decimal_fall_back() {
        let from = 0.1 + 0.2;
        let g = Grid {
            from_kv: from,
            to_kv: 10.0,
            steps: 7,
        };
        for i in 0..7 {
            assert_eq!(g.voltage(i), from + (10.0 - from) * (i as f64 / 6.0), "{i}");
        }
        assert_eq!(short_decimal(from), None);
        assert_eq!(short_decimal(0.7), Some((7, 1)));
        assert_eq!(short_decimal(29.8), Some((298, 1)));
        assert_eq!(short_decimal(f64::NAN), None);
    }

    /// A warm point costs one Newton step: on a fine grid the tangent
    /// predictor lands so close that one step meets the tolerance, and the
    /// second evaluation only confirms it (2 evaluations per point, pinned:
    /// a slower continuation fails here). Only the cold first point and
    /// points in the steep last stretch before the fold at 20.05 kV take
    /// more; the sweep's total is the sum over its points, up and down.
    #[test]
    fn a_warm_point_costs_one_newton_step() {
        let o = solver::Options::default();
        let m = Params::default().model(Scene::SI).unwrap();
        for g in [
            Grid {
                from_kv: 0.0,
                to_kv: 20.0,
                steps: 20001,
            },
            Grid {
                from_kv: 20.0,
                to_kv: 0.0,
                steps: 20001,
            },
        ] {
            let mut hist = [0usize; 8];
            let (mut its, mut evs, mut first) = (0u64, 0u64, true);
            let cost = m.sweep_each(g, 0..g.steps, m.branch_end(&o), &o, |_, s| {
                let s = s.expect("on the branch");
                if !std::mem::take(&mut first) {
                    hist[(s.iterations as usize).min(7)] += 1;
                }
                its += u64::from(s.iterations);
                evs += u64::from(s.evaluations);
            });
            assert_eq!((cost.iterations, cost.evaluations), (its, evs), "{g:?}");
            // θ = 0 at 0 kV takes no step; 99 % of the warm points take
            // one (measured: all but 56, the last 0.1 kV before the fold,
            // which take two), none more than three.
            assert!(hist[1] >= g.steps * 99 / 100, "{g:?}: {hist:?}");
            assert!(hist[4..].iter().all(|&n| n == 0), "{g:?}: {hist:?}");
            assert!(evs <= 2 * g.steps as u64 + 200, "{g:?}: {evs} evaluations");
        }
    }

    /// A range cold-started in the middle agrees with the serial sweep to
    /// the solver tolerance: both are roots with |dU/dθ| ≤ tol·scale on a
    /// bracket where dU/dθ is monotone, so θ differs by at most about
    /// 2·tol·scale/U″ ~ 1e-12 relative (tol = 1e-12; 1e-10 leaves room for
    /// the condition number near the fold at 20.05 kV).
    #[test]
    fn a_cold_started_range_agrees_with_the_serial_sweep() {
        let m = Params::default().model(Scene::SI).unwrap();
        let g = Grid {
            from_kv: 0.0,
            to_kv: 20.0,
            steps: 2001,
        };
        let serial = streamed(&m, g, 0..g.steps);
        let mut joined = streamed(&m, g, 0..700);
        joined.extend(streamed(&m, g, 700..1400));
        joined.extend(streamed(&m, g, 1400..g.steps));
        assert_eq!(joined.len(), serial.len());
        for ((va, a), (vb, b)) in serial.iter().zip(&joined) {
            assert_eq!(va, vb);
            let (a, b) = (a.as_ref().unwrap(), b.as_ref().unwrap());
            let rel = (a.theta_rad - b.theta_rad).abs() / a.theta_rad.abs().max(1e-300);
            assert!(a.theta_rad == b.theta_rad || rel < 1e-10, "{va} kV: {rel}");
        }
        // The first point of each range is a cold solve: more evaluations.
        assert!(
            joined[700].1.as_ref().unwrap().evaluations
                > serial[700].1.as_ref().unwrap().evaluations
        );
    }
}
