//! One-dimensional bracketed solvers. Knows nothing of actuators.
//!
//! [`find_root`] solves f(x) = 0 on a bracket [lo, hi] with f(lo) < 0 < f(hi)
//! by the chosen [`Method`]; every method keeps its iterates inside the
//! bracket, so it always ends and never produces a point outside it (hence
//! never NaN from a finite bracket). The root methods stop on the residual
//! against a scale supplied by the caller, |f(x)| ≤ tol · scale(x), or when
//! the bracket has collapsed to adjacent floats. [`Method::Golden`] instead
//! minimises the function's *value* u(x) (the energy, whose slope f is) and
//! stops when the bracket is below tol·|x|: it never sees f, and comparing
//! values near a minimum it cannot resolve x better than about √ε
//! relative — the lesson it is here for.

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
    /// Brent–Dekker on f: inverse quadratic interpolation and secant steps,
    /// bisection when they stall. Superlinear without derivatives.
    Brent,
    /// Secant steps on f from the last two iterates (bisection when the
    /// step leaves the bracket): order 1.618, no derivative.
    Secant,
    /// Golden-section minimisation of the value u(x) alone. Its floor is
    /// about √ε relative in x: near a minimum u changes by u″δ²/2, which is
    /// lost under ε|u| once δ < √(2ε|u|/u″).
    Golden,
}

impl Method {
    /// Every method, in the order tables list them.
    pub const ALL: [Method; 5] = [
        Method::Newton,
        Method::Brent,
        Method::Secant,
        Method::Bisection,
        Method::Golden,
    ];

    pub fn key(self) -> &'static str {
        match self {
            Method::Newton => "newton",
            Method::Bisection => "bisection",
            Method::Brent => "brent",
            Method::Secant => "secant",
            Method::Golden => "golden",
        }
    }
    pub fn parse(s: &str) -> Option<Self> {
        Method::ALL.into_iter().find(|m| m.key() == s)
    }
    /// "must be `newton`, `brent`, …": for error messages.
    pub fn choices() -> String {
        let k: Vec<_> = Method::ALL
            .iter()
            .map(|m| format!("`{}`", m.key()))
            .collect();
        format!("must be one of {}", k.join(", "))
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
    /// The value u(x) whose slope f is (an energy), for [`Method::Golden`];
    /// NaN where the caller has none (then Golden falls back to bisection
    /// on f).
    pub u: f64,
}

impl Probe {
    /// A probe without a value u.
    pub fn root(f: f64, df: f64, scale: f64) -> Self {
        Probe {
            f,
            df,
            scale,
            u: f64::NAN,
        }
    }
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
    lo: f64,
    hi: f64,
    x0: f64,
    opts: &Options,
) -> Report {
    // One body for every caller's f: the solvers below are compiled once
    // (for the page's size), and f is called through its vtable, which is
    // nothing beside an energy evaluation.
    find_root_dyn(&mut f, lo, hi, x0, opts)
}

fn find_root_dyn(
    f: &mut dyn FnMut(f64) -> Probe,
    mut lo: f64,
    mut hi: f64,
    x0: f64,
    opts: &Options,
) -> Report {
    debug_assert!(lo < hi, "bracket [{lo}, {hi}]");
    match opts.method {
        Method::Brent => return brent(f, lo, hi, opts),
        Method::Secant => return secant(f, lo, hi, x0, opts),
        Method::Golden => return golden(f, lo, hi, opts),
        Method::Newton | Method::Bisection => {}
    }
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

/// Whether the bracket [lo, hi] has collapsed to a few ulps.
fn collapsed(lo: f64, hi: f64) -> bool {
    hi - lo <= 4.0 * f64::EPSILON * hi.abs().max(lo.abs()) || hi - lo <= f64::MIN_POSITIVE
}

/// Brent–Dekker root finding on f alone (f(lo) < 0 < f(hi) assumed, as for
/// every method), in the structure of Numerical Recipes' `zbrent`, with the
/// caller's residual test. b is the best estimate, c the contrapoint (f(b)
/// and f(c) of opposite signs), a the previous b.
fn brent(f: &mut dyn FnMut(f64) -> Probe, lo: f64, hi: f64, opts: &Options) -> Report {
    // Brent needs values at the ends, not only their signs.
    let (mut a, mut b) = (lo, hi);
    let mut pa = f(a);
    let mut pb = f(b);
    let (mut c, mut pc) = (b, pb);
    let (mut d, mut e) = (b - a, b - a);
    let mut evaluations = 2;
    let mut iterations = 0;
    loop {
        if (pb.f > 0.0) == (pc.f > 0.0) {
            c = a;
            pc = pa;
            d = b - a;
            e = d;
        }
        if pc.f.abs() < pb.f.abs() {
            // Keep b the best estimate.
            a = b;
            pa = pb;
            b = c;
            pb = pc;
            c = a;
            pc = pa;
        }
        if pb.f.abs() <= opts.tol * pb.scale {
            return Report {
                x: b,
                at: pb,
                iterations,
                evaluations,
                stop: Stop::Converged,
            };
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs();
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || pb.f == 0.0 {
            return Report {
                x: b,
                at: pb,
                iterations,
                evaluations,
                stop: Stop::BracketCollapsed,
            };
        }
        if iterations >= opts.max_iter {
            return Report {
                x: b,
                at: pb,
                iterations,
                evaluations,
                stop: Stop::MaxIterations,
            };
        }
        iterations += 1;
        let (fa, fb, fc) = (pa.f, pb.f, pc.f);
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q) = if a == c {
                // Secant.
                (2.0 * xm * s, 1.0 - s)
            } else {
                // Inverse quadratic interpolation.
                let q = fa / fc;
                let r = fb / fc;
                (
                    s * (2.0 * xm * q * (q - r) - (b - a) * (r - 1.0)),
                    (q - 1.0) * (r - 1.0) * (s - 1.0),
                )
            };
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            let min1 = 3.0 * xm * q - (tol1 * q).abs();
            let min2 = (e * q).abs();
            if 2.0 * p < min1.min(min2) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        pa = pb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        pb = f(b);
        evaluations += 1;
    }
}

/// Secant steps from the last two iterates, kept inside the bracket (a
/// step outside it, or one that does not halve the bracket every two
/// steps, is replaced by bisection).
fn secant(
    f: &mut dyn FnMut(f64) -> Probe,
    mut lo: f64,
    mut hi: f64,
    x0: f64,
    opts: &Options,
) -> Report {
    let mut x = if x0 > lo && x0 < hi {
        x0
    } else {
        midpoint(lo, hi)
    };
    let mut prev: Option<(f64, f64)> = None;
    let (mut evaluations, mut iterations) = (0, 0);
    let mut width_old = hi - lo;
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
        if collapsed(lo, hi) {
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
        let step = prev.and_then(|(xp, fp)| {
            let s = x - p.f * (x - xp) / (p.f - fp);
            (s.is_finite() && s > lo && s < hi).then_some(s)
        });
        let width = hi - lo;
        let next = match step {
            Some(s) if width <= 0.5 * width_old || prev.is_some() && iterations % 3 != 0 => s,
            _ => midpoint(lo, hi),
        };
        width_old = width;
        prev = Some((x, p.f));
        x = next;
    }
}

/// Golden-section search for the minimum of u on [lo, hi], by values only;
/// stops when the bracket is below tol·|x| (or adjacent floats).
fn golden(f: &mut dyn FnMut(f64) -> Probe, mut lo: f64, mut hi: f64, opts: &Options) -> Report {
    const R: f64 = 0.618_033_988_749_894_9; // (√5 − 1)/2
    let mut x1 = hi - R * (hi - lo);
    let mut x2 = lo + R * (hi - lo);
    let (mut p1, mut p2) = (f(x1), f(x2));
    let mut evaluations = 2;
    let mut iterations = 0;
    loop {
        let (x, p) = if p1.u <= p2.u { (x1, p1) } else { (x2, p2) };
        if p.u.is_nan() {
            // No values to compare: bisection on f instead.
            return find_root(
                f,
                lo,
                hi,
                x,
                &Options {
                    method: Method::Bisection,
                    ..*opts
                },
            );
        }
        if hi - lo <= opts.tol * x.abs() || collapsed(lo, hi) {
            let stop = if hi - lo <= opts.tol * x.abs() {
                Stop::Converged
            } else {
                Stop::BracketCollapsed
            };
            return Report {
                x,
                at: p,
                iterations,
                evaluations,
                stop,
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
        if p1.u <= p2.u {
            hi = x2;
            x2 = x1;
            p2 = p1;
            x1 = hi - R * (hi - lo);
            p1 = f(x1);
        } else {
            lo = x1;
            x1 = x2;
            p1 = p2;
            x2 = lo + R * (hi - lo);
            p2 = f(x2);
        }
        evaluations += 1;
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
        // f = x³ − 2, root 2^(1/3); scale = |x³| + 2; u = x⁴/4 − 2x, the
        // value whose slope f is (for golden).
        Probe {
            f: x * x * x - 2.0,
            df: 3.0 * x * x,
            scale: x * x * x + 2.0,
            u: 0.25 * x * x * x * x - 2.0 * x,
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
            u: f64::NAN,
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

    /// Every method reaches its tolerance on the cubic, with pinned costs:
    /// a slowdown fails as surely as a wrong answer. Golden stops on its
    /// bracket, so its error is judged in x (tol·x, as documented).
    #[test]
    fn every_method_converges_at_its_pinned_cost() {
        let root = 2f64.powf(1.0 / 3.0);
        // Golden at 1e-6: 1e-10 is below its √ε floor (about 1.3e-8 here).
        for (method, tol, evals) in [
            (Method::Newton, 1e-10, 6),
            (Method::Brent, 1e-10, 14),
            (Method::Secant, 1e-10, 20),
            (Method::Bisection, 1e-10, 36),
            (Method::Golden, 1e-6, 36),
        ] {
            let o = Options {
                method,
                tol,
                ..Options::default()
            };
            let r = find_root(cubic, 0.0, 10.0, 1.0, &o);
            assert_ne!(r.stop, Stop::MaxIterations, "{method:?}");
            assert_eq!(r.evaluations, evals, "{method:?}: cost changed");
            if method == Method::Golden {
                assert!((r.x - root).abs() <= 2e-6 * root, "{method:?}: {}", r.x);
            } else {
                assert!(r.at.f.abs() <= 1e-10 * r.at.scale, "{method:?}: {:?}", r.at);
                assert!((r.x - root).abs() <= 1e-9, "{method:?}: {}", r.x);
            }
        }
    }

    /// Golden compares values: below ~√ε relative in x it cannot tell
    /// which side is lower, so asking for 1e-14 leaves an error near
    /// √ε ≈ 1.5e-8 — far above what root methods reach (~1e-16).
    #[test]
    fn golden_has_a_square_root_of_epsilon_floor() {
        let root = 2f64.powf(1.0 / 3.0);
        let o = Options {
            method: Method::Golden,
            tol: 1e-14,
            ..Options::default()
        };
        let r = find_root(cubic, 0.0, 10.0, 1.0, &o);
        let err = (r.x - root).abs() / root;
        assert!(err > 1e-12 && err < 1e-6, "golden error {err:e}");
        let n = find_root(
            cubic,
            0.0,
            10.0,
            1.0,
            &Options {
                tol: 1e-14,
                ..Options::default()
            },
        );
        assert!((n.x - root).abs() / root < 1e-15);
    }

    #[test]
    fn method_keys_round_trip() {
        for m in Method::ALL {
            assert_eq!(Method::parse(m.key()), Some(m));
        }
        assert_eq!(Method::parse("simplex"), None);
        assert!(Method::choices().contains("`golden`"));
    }

    #[test]
    fn log_bisection_for_wide_positive_brackets() {
        let f = |x: f64| Probe {
            f: x - 1e-9,
            df: 1.0,
            scale: 1e-9,
            u: f64::NAN,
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
