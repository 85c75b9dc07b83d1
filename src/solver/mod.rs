//! One-dimensional bracketed root finding. Knows nothing of actuators.
//!
//! [`find_root`] solves f(x) = 0 on a bracket [lo, hi] with f(lo) < 0 < f(hi).
//! Each step tries Newton's step and falls back to bisection when Newton
//! would leave the bracket or is not shrinking it fast enough, so it always
//! converges and never produces a point outside the bracket (hence never NaN
//! from a finite bracket). Convergence is judged on the residual against a
//! scale supplied by the caller: |f(x)| ≤ tol · scale(x).

use serde::{Deserialize, Serialize};

/// How the next iterate is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Newton's step, safeguarded by bisection (default): quadratic
    /// convergence, a handful of iterations.
    #[default]
    Newton,
    /// Bisection only: one bit per iteration, about log2(bracket/tol)
    /// iterations. Slow but derivative-free; here for comparison.
    Bisection,
}

impl Method {
    pub fn key(self) -> &'static str {
        match self {
            Method::Newton => "newton",
            Method::Bisection => "bisection",
        }
    }
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "newton" => Some(Method::Newton),
            "bisection" => Some(Method::Bisection),
            _ => None,
        }
    }
}

/// Solver options.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Options {
    /// Relative residual tolerance: stop when |f| ≤ tol · scale. Default
    /// 1e-12. Each factor of 10 tighter costs Newton well under one extra
    /// iteration near convergence, bisection about 3.3 iterations. Below
    /// ~1e-14 rounding in f itself can prevent convergence; the solver then
    /// stops when the bracket has collapsed to adjacent floats.
    pub tol: f64,
    /// Iteration cap. Default 200, far above what either method needs on a
    /// valid bracket (bisection needs ≤ 64 per factor-2^64 of range).
    pub max_iter: u32,
    /// Step rule. Default [`Method::Newton`].
    pub method: Method,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            tol: 1e-12,
            max_iter: 200,
            method: Method::Newton,
        }
    }
}

impl Options {
    /// Lowest and highest tolerance accepted from users.
    pub const TOL_RANGE: (f64, f64) = (1e-15, 1e-1);
}

/// The function value, slope and scale at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Probe {
    pub f: f64,
    pub df: f64,
    /// Magnitude against which |f| is judged (e.g. the sum of absolute
    /// contributions to f). Must be ≥ 0.
    pub scale: f64,
}

/// Why the solver stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stop {
    /// |f| ≤ tol · scale.
    Converged,
    /// The bracket shrank to a few ulps before the residual test passed:
    /// the answer is as good as f64 allows.
    BracketCollapsed,
    /// `max_iter` reached.
    MaxIterations,
}

impl Stop {
    /// Words for a UI.
    pub fn describe(self) -> &'static str {
        match self {
            Stop::Converged => "converged: residual within tolerance",
            Stop::BracketCollapsed => "bracket collapsed to machine precision",
            Stop::MaxIterations => "stopped at the iteration cap",
        }
    }
}

/// Result of a root solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Report {
    pub x: f64,
    /// The probe at `x`.
    pub at: Probe,
    /// Steps taken (Newton or bisection).
    pub iterations: u32,
    /// Calls of f.
    pub evaluations: u32,
    pub stop: Stop,
}

/// Solves f(x) = 0 for x in [lo, hi], given f(lo) < 0 < f(hi) (the caller
/// guarantees the signs; they are not re-evaluated). `x0` is a starting
/// guess, clamped into the bracket.
pub fn find_root(
    mut f: impl FnMut(f64) -> Probe,
    mut lo: f64,
    mut hi: f64,
    x0: f64,
    opts: &Options,
) -> Report {
    debug_assert!(lo < hi, "bracket [{lo}, {hi}]");
    let mut x = if x0 > lo && x0 < hi {
        x0
    } else {
        midpoint(lo, hi)
    };
    let mut evaluations = 0;
    let mut iterations = 0;
    // Step before last, as in Numerical Recipes' rtsafe: Newton is accepted
    // only while its steps at least halve every two iterations.
    let mut dx_old = hi - lo;
    let mut dx = dx_old;
    loop {
        let p = f(x);
        evaluations += 1;
        if p.f.abs() <= opts.tol * p.scale {
            return Report {
                x,
                at: p,
                iterations,
                evaluations,
                stop: Stop::Converged,
            };
        }
        if p.f < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        if hi - lo <= 4.0 * f64::EPSILON * hi.abs().max(lo.abs()) || hi - lo <= f64::MIN_POSITIVE {
            return Report {
                x,
                at: p,
                iterations,
                evaluations,
                stop: Stop::BracketCollapsed,
            };
        }
        if iterations >= opts.max_iter {
            return Report {
                x,
                at: p,
                iterations,
                evaluations,
                stop: Stop::MaxIterations,
            };
        }
        iterations += 1;
        let step = match opts.method {
            Method::Newton if p.df > 0.0 && p.df.is_finite() => Some(p.f / p.df),
            _ => None,
        };
        let next = match step {
            Some(st) if x - st > lo && x - st < hi && 2.0 * st.abs() <= dx_old.abs() => x - st,
            _ => midpoint(lo, hi),
        };
        dx_old = dx;
        dx = x - next;
        x = next;
    }
}

/// Bisection point. For a positive bracket spanning more than a factor of 4
/// it bisects in log space, so a root near 1e-9 in [1e-12, 100] is found in
/// tens rather than hundreds of steps.
fn midpoint(lo: f64, hi: f64) -> f64 {
    if lo > 0.0 && hi > 4.0 * lo {
        (lo.sqrt() * hi.sqrt()).clamp(lo, hi)
    } else {
        lo + 0.5 * (hi - lo)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cubic(x: f64) -> Probe {
        // f = x³ − 2, root 2^(1/3); scale = |x³| + 2.
        Probe {
            f: x * x * x - 2.0,
            df: 3.0 * x * x,
            scale: x * x * x + 2.0,
        }
    }

    #[test]
    fn newton_converges_fast_and_bisection_slowly() {
        let root = 2f64.powf(1.0 / 3.0);
        let o = Options::default();
        let n = find_root(cubic, 0.0, 10.0, 1.0, &o);
        assert_eq!(n.stop, Stop::Converged);
        assert!((n.x - root).abs() < 1e-12 * root);
        let b = find_root(
            cubic,
            0.0,
            10.0,
            1.0,
            &Options {
                method: Method::Bisection,
                ..o
            },
        );
        assert!((b.x - root).abs() < 1e-11 * root);
        // Pinned costs: a slowdown fails here as surely as a wrong answer.
        assert!(n.evaluations <= 8, "newton took {}", n.evaluations);
        assert!(b.evaluations >= 30, "bisection took {}", b.evaluations);
    }

    #[test]
    fn bad_derivative_falls_back_to_bisection() {
        // Zero and wrong-signed slopes must not send the iterate outside.
        let f = |x: f64| Probe {
            f: x - 0.3,
            df: if x < 0.5 { 0.0 } else { -1.0 },
            scale: 1.0,
        };
        let r = find_root(f, 0.0, 1.0, 0.9, &Options::default());
        assert!((r.x - 0.3).abs() <= 1e-12);
    }

    #[test]
    fn tolerance_trades_iterations() {
        let loose = find_root(
            cubic,
            0.0,
            10.0,
            5.0,
            &Options {
                tol: 1e-3,
                method: Method::Bisection,
                ..Options::default()
            },
        );
        let tight = find_root(
            cubic,
            0.0,
            10.0,
            5.0,
            &Options {
                tol: 1e-12,
                method: Method::Bisection,
                ..Options::default()
            },
        );
        assert!(tight.iterations > loose.iterations + 20);
    }

    #[test]
    fn impossible_tolerance_stops_at_machine_precision() {
        let r = find_root(
            cubic,
            0.0,
            10.0,
            1.0,
            &Options {
                tol: 0.0,
                ..Options::default()
            },
        );
        assert_ne!(r.stop, Stop::MaxIterations);
        assert!((r.x - 2f64.powf(1.0 / 3.0)).abs() < 1e-15);
    }

    #[test]
    fn log_bisection_for_wide_positive_brackets() {
        let f = |x: f64| Probe {
            f: x - 1e-9,
            df: 1.0,
            scale: 1e-9,
        };
        let o = Options {
            method: Method::Bisection,
            tol: 1e-6,
            ..Options::default()
        };
        let r = find_root(f, 1e-12, 100.0, 50.0, &o);
        assert!((r.x - 1e-9).abs() < 1e-14);
        assert!(r.iterations < 60, "{}", r.iterations);
    }
}
