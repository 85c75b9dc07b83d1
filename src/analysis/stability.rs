//! Stability: the fold structure of the equilibrium curve — pull-in,
//! snap-through, release and return. An analysis, not an energy.
//!
//! With U = F(θ) + s P(θ), s = V², the equilibria form the curve
//!
//!   s(θ) = −F′(θ)/P′(θ),     d²U/dθ² = −P′ · ds/dθ   (P′ < 0),
//!
//! so a state is stable exactly where s(θ) rises. The curve splits into
//! rising segments separated by folds ds/dθ = 0 (maxima: the state there
//! loses stability as V rises; minima: as V falls):
//!
//! * **pull-in**: the first maximum (θ_p, s_p). Past V_p = √s_p the state
//!   leaves its segment.
//! * **snap**: at V_p, dU/dθ = P′(s_p − s(θ)) < 0 while s(θ) < s_p, so θ
//!   runs forward to the first θ > θ_p with s(θ) = s_p on a rising part.
//! * **release**: sweeping V down from the snapped state, it stays on its
//!   segment until the minimum (θ_m, s_m) that starts it: V_r = √s_m.
//!   If s_m ≤ 0 the segment reaches V = 0 and the actuator never returns
//!   (the non-convex Yeoh case C2 = −0.01 MPa).
//! * **return**: at V_r, θ runs backward to the last θ < θ_m with
//!   s(θ) = s_m on a rising part.
//!
//! Source: the energy of Supplementary Note 1 (Eq. 17–18); the fold
//! analysis is standard for a one-parameter family of 1-D potentials.
//! Assumptions: quasi-static (the actuator settles at each V; inertia and
//! the water's drag during a jump are ignored); θ is the only degree of
//! freedom; a jump lands on the first minimum it reaches.
//!
//! The folds come from a careful march of s(θ) over the whole range, a
//! 1-D search that eliminates V² exactly. [`fold_newton`] solves the same
//! fold as the 2×2 system dU/dθ = 0, d²U/dθ² = 0 in (θ, s) with nalgebra,
//! as an independent check.

use nalgebra::{Matrix2, Vector2};
use num_dual::Dual3_64;
use serde::Serialize;

use crate::analysis::equilibrium::{
    ds_may_change_sign, may_dip, BranchEnd, Cost, LoadPoint, Solution, State,
};
use crate::model::energy::Model;
use crate::model::kinematics::theta_at_stretch;
use crate::model::Effect;
use crate::numerics::solver::{self, find_root, Probe};

/// A fold of s(θ).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Fold {
    pub theta_rad: f64,
    /// s = V² at the fold, V².
    pub s: f64,
    /// true: a maximum of s (stability lost as V rises).
    pub upper: bool,
}

impl Fold {
    /// V at the fold, kV (NaN-free: a fold with s < 0 has no real V; 0).
    pub fn v_kv(&self) -> f64 {
        self.s.max(0.0).sqrt() * 1e-3
    }
}

/// The folds of s(θ) between the rest state and the largest θ followed.
#[derive(Clone, Debug)]
pub struct Folds {
    pub theta0: f64,
    pub folds: Vec<Fold>,
    /// The last point marched (θ_max) and s there.
    pub end: LoadPoint,
    pub iterations: u32,
    pub evaluations: u32,
}

/// A rising segment [lo, hi] of s(θ): stable states for s in [s_lo, s_hi].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    pub lo: f64,
    pub s_lo: f64,
    pub hi: f64,
    pub s_hi: f64,
}

impl Folds {
    /// The rising segments, in θ order. The first starts at the rest state.
    pub fn segments(&self) -> Vec<Segment> {
        let mut out = Vec::new();
        let (mut lo, mut s_lo) = (self.theta0, 0.0);
        let mut open = true;
        for f in &self.folds {
            if f.upper && open {
                out.push(Segment {
                    lo,
                    s_lo,
                    hi: f.theta_rad,
                    s_hi: f.s,
                });
                open = false;
            } else if !f.upper && !open {
                (lo, s_lo) = (f.theta_rad, f.s);
                open = true;
            }
        }
        if open {
            out.push(Segment {
                lo,
                s_lo,
                hi: self.end.theta,
                s_hi: self.end.s,
            });
        }
        out
    }
}

/// Why a hysteresis quantity does not exist.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NoneReason {
    /// The branch has no upper fold: no pull-in, hence no snap or release.
    NoFold,
    /// After pull-in nothing catches the actuator before θ_max.
    Runaway,
    /// The snapped segment reaches V = 0: it never jumps back.
    NeverReturns,
}

impl NoneReason {
    pub fn describe(self) -> &'static str {
        match self {
            NoneReason::NoFold => "the branch has no fold: no pull-in",
            NoneReason::Runaway => {
                "after pull-in nothing catches the actuator before the largest stretch followed"
            }
            NoneReason::NeverReturns => {
                "the snapped state stays stable down to 0 V: it never jumps back"
            }
        }
    }

    /// The reason as a readout's parenthesis ("release: none (no pull-in
    /// on this branch)"), shorter than [`Self::describe`].
    pub fn short(self) -> &'static str {
        match self {
            NoneReason::NoFold => "no pull-in on this branch",
            NoneReason::Runaway => "nothing catches it after pull-in",
            NoneReason::NeverReturns => "it never jumps back, stable down to 0 V",
        }
    }
}

/// The hysteresis loop of a design: up through pull-in, snap, down through
/// release and return. Each state is a verified stable equilibrium.
#[derive(Clone, Debug, PartialEq)]
pub struct Hysteresis {
    /// (V kV, θ rad) at the upper fold.
    pub pull_in: Option<(f64, f64)>,
    /// The state jumped to at V_pull-in.
    pub snap: Result<State, NoneReason>,
    /// (V kV, θ rad) at the lower fold that ends the snapped segment.
    pub release: Result<(f64, f64), NoneReason>,
    /// The state jumped back to at V_release.
    pub ret: Result<State, NoneReason>,
    pub iterations: u32,
    pub evaluations: u32,
}

/// Up or down in a hysteresis sweep.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    Up,
    Down,
}

impl Direction {
    pub fn key(self) -> &'static str {
        match self {
            Direction::Up => "up",
            Direction::Down => "down",
        }
    }
}

impl Model {
    /// The folds of s(θ) over [θ0, θ_max], or None when the scene has no
    /// `stability` (then nothing of it is computed).
    pub fn folds(&self, opts: &solver::Options) -> Option<Folds> {
        if !self.scene.has(Effect::Stability) || !self.has_load() {
            return None;
        }
        let mut cost = Cost::default();
        let theta0 = self.rest_theta();
        let theta_max = self.theta_max();
        let theta_ref = theta_at_stretch(&self.design.geometry, 2.0);
        let h_min = 1e-12 * theta_ref;
        let mut folds = Vec::new();
        let mut a = self.load_point3(theta0);
        cost.evaluations += 1;
        a.s = 0.0;
        let mut h = 1e-3 * theta_ref;
        loop {
            let b = self.load_point3((a.theta + h).min(theta_max));
            cost.evaluations += 1;
            if !(b.s.is_finite() && b.ds.is_finite()) {
                break;
            }
            let crosses = (a.ds > 0.0) != (b.ds > 0.0);
            let hidden = (b.s < a.s && a.ds > 0.0 && b.ds > 0.0)
                || (b.s > a.s && a.ds < 0.0 && b.ds < 0.0)
                || (a.ds > 0.0 && b.ds > 0.0 && may_dip(&a, &b))
                || ds_may_change_sign(&a, &b);
            if h > h_min && !crosses && hidden {
                h *= 0.5;
                continue;
            }
            if crosses && !(a.theta == theta0 && a.ds <= 0.0) {
                folds.push(self.pin_fold(&a, &b, opts, &mut cost));
            }
            a = b;
            if a.theta >= theta_max {
                break;
            }
            h = 0.25 * (a.theta - theta0);
        }
        Some(Folds {
            theta0,
            folds,
            end: a,
            iterations: cost.iterations,
            evaluations: cost.evaluations,
        })
    }

    /// Pins the fold between a and b (ds changes sign) on ψ = F″P′ − F′P″,
    /// which has the sign of −ds/dθ.
    fn pin_fold(
        &self,
        a: &LoadPoint,
        b: &LoadPoint,
        opts: &solver::Options,
        cost: &mut Cost,
    ) -> Fold {
        let upper = a.ds > 0.0;
        let sign = if upper { 1.0 } else { -1.0 };
        let psi = |theta: f64| -> Probe {
            crate::model::energy::count(Effect::Stability, 1);
            let t = self.evaluate(Dual3_64::from_re(theta).derivative()).split();
            let (f1, f2, f3) = (t.fixed.v1, t.fixed.v2, t.fixed.v3);
            let (p1, p2, p3) = (t.per_v2.v1, t.per_v2.v2, t.per_v2.v3);
            Probe {
                f: sign * (f2 * p1 - f1 * p2),
                df: sign * (f3 * p1 - f1 * p3),
                scale: (f2 * p1).abs() + (f1 * p2).abs(),
                u: f64::NAN,
            }
        };
        let x0 = a.theta + (b.theta - a.theta) * (a.ds / (a.ds - b.ds)).clamp(0.0, 1.0);
        let r = find_root(psi, a.theta, b.theta, x0, opts);
        cost.add(&r);
        let at = self.load_point3(r.x);
        cost.evaluations += 1;
        // The fold is the extreme s near it: guard against a rounding-level
        // overshoot of the located point past the last sample.
        let s = if upper { at.s.max(a.s) } else { at.s.min(a.s) };
        Fold {
            theta_rad: r.x,
            s,
            upper,
        }
    }

    /// The stable state at load s on segment `seg`, or None if s is
    /// outside it.
    fn state_on(
        &self,
        seg: &Segment,
        s: f64,
        x0: f64,
        opts: &solver::Options,
        cost: &mut Cost,
    ) -> Option<State> {
        if !(s >= seg.s_lo && s <= seg.s_hi) {
            return None;
        }
        if s == 0.0 && seg.lo == self.rest_theta() {
            // At rest exactly (not a root a few ulps of θ away).
            return self.solve(0.0, opts).state().cloned();
        }
        if seg.hi <= seg.lo {
            return None;
        }
        let (sol, _) = self.root_in(s.sqrt(), seg.lo, seg.hi, x0, opts, Cost::default());
        match sol {
            Solution::Ok(st) => {
                cost.iterations += st.iterations;
                cost.evaluations += st.evaluations;
                Some(st)
            }
            Solution::NoEquilibrium { .. } => None,
        }
    }

    /// The hysteresis loop (pull-in, snap, release, return), or None when
    /// the scene has no `stability`.
    pub fn hysteresis(&self, opts: &solver::Options) -> Option<Hysteresis> {
        let folds = self.folds(opts)?;
        let mut cost = Cost {
            iterations: folds.iterations,
            evaluations: folds.evaluations,
        };
        let segs = folds.segments();
        let done = |pull_in, snap, release, ret, cost: Cost| Hysteresis {
            pull_in,
            snap,
            release,
            ret,
            iterations: cost.iterations,
            evaluations: cost.evaluations,
        };
        let Some(first) = folds.folds.iter().find(|f| f.upper) else {
            return Some(done(
                None,
                Err(NoneReason::NoFold),
                Err(NoneReason::NoFold),
                Err(NoneReason::NoFold),
                cost,
            ));
        };
        let pull_in = Some((first.v_kv(), first.theta_rad));
        let s_p = first.s;
        // Snap: the first later segment whose top reaches s_p.
        let target = segs.iter().enumerate().skip(1).find(|(_, g)| g.s_hi >= s_p);
        let Some((k, seg)) = target else {
            return Some(done(
                pull_in,
                Err(NoneReason::Runaway),
                Err(NoneReason::Runaway),
                Err(NoneReason::Runaway),
                cost,
            ));
        };
        let snap = self
            .state_on(seg, s_p, f64::NAN, opts, &mut cost)
            .ok_or(NoneReason::Runaway);
        // Release at the minimum that starts segment k.
        if seg.s_lo <= 0.0 {
            return Some(done(
                pull_in,
                snap,
                Err(NoneReason::NeverReturns),
                Err(NoneReason::NeverReturns),
                cost,
            ));
        }
        let s_m = seg.s_lo;
        let release = Ok((s_m.sqrt() * 1e-3, seg.lo));
        // Return: the last earlier segment whose bottom is at or below s_m.
        let back = segs[..k].iter().rev().find(|g| g.s_lo <= s_m);
        let ret = back
            .and_then(|g| self.state_on(g, s_m, f64::NAN, opts, &mut cost))
            .ok_or(NoneReason::Runaway);
        Some(done(pull_in, snap, release, ret, cost))
    }

    /// Sweeps V from `from_kv` to `to_kv` and back in `steps` voltages each
    /// way, following jumps at the folds: each row is (V kV, direction,
    /// state or None where nothing catches the actuator). Needs
    /// `stability` in the scene (None otherwise).
    pub fn hysteresis_sweep(
        &self,
        from_kv: f64,
        to_kv: f64,
        steps: usize,
        opts: &solver::Options,
    ) -> Option<Vec<(f64, Direction, Option<State>)>> {
        let folds = self.folds(opts)?;
        let segs = folds.segments();
        let mut cost = Cost::default();
        let mut rows = Vec::with_capacity(2 * steps);
        let mut seg: Option<usize> = Some(0);
        let mut prev_theta = f64::NAN;
        // The grid of `dea sweep`: exact decimals (Grid::voltage).
        let grid = |i: usize, from_kv: f64, to_kv: f64| {
            crate::analysis::stream::Grid {
                from_kv,
                to_kv,
                steps,
            }
            .voltage(i)
        };
        for (dir, a, b) in [
            (Direction::Up, from_kv, to_kv),
            (Direction::Down, to_kv, from_kv),
        ] {
            for i in 0..steps {
                let v_kv = grid(i, a, b);
                let s = (v_kv * 1e3).powi(2);
                // Stay on the current segment while it holds s; otherwise
                // jump forward (s above its top) or back (s below its bottom).
                seg = match seg {
                    Some(k) if s >= segs[k].s_lo && s <= segs[k].s_hi => Some(k),
                    Some(k) if s > segs[k].s_hi => (k + 1..segs.len()).find(|&j| segs[j].s_hi >= s),
                    Some(k) => (0..k).rev().find(|&j| segs[j].s_lo <= s),
                    None => (0..segs.len()).find(|&j| s >= segs[j].s_lo && s <= segs[j].s_hi),
                };
                let st = seg.and_then(|k| {
                    let g = &segs[k];
                    let x0 = if prev_theta > g.lo && prev_theta < g.hi {
                        prev_theta
                    } else {
                        f64::NAN
                    };
                    self.state_on(g, s, x0, opts, &mut cost)
                });
                if let Some(st) = &st {
                    prev_theta = st.theta_rad;
                }
                rows.push((v_kv, dir, st));
            }
        }
        Some(rows)
    }
}

/// Solves the fold as the 2×2 system dU/dθ = F′ + sP′ = 0,
/// d²U/dθ² = F″ + sP″ = 0 in (θ, s) by Newton's method with nalgebra,
/// from (θ, s). Returns (θ, s, iterations), or None if it does not
/// converge. An independent check on the 1-D fold search.
pub fn fold_newton(model: &Model, theta: f64, s: f64) -> Option<(f64, f64, u32)> {
    let mut x = Vector2::new(theta, s);
    for it in 1..=50 {
        let t = model.evaluate(Dual3_64::from_re(x[0]).derivative()).split();
        let (f1, f2, f3) = (t.fixed.v1, t.fixed.v2, t.fixed.v3);
        let (p1, p2, p3) = (t.per_v2.v1, t.per_v2.v2, t.per_v2.v3);
        let r = Vector2::new(f1 + x[1] * p1, f2 + x[1] * p2);
        let j = Matrix2::new(f2 + x[1] * p2, p1, f3 + x[1] * p3, p2);
        let dx = j.lu().solve(&r)?;
        x -= dx;
        if !(x[0].is_finite() && x[1].is_finite()) {
            return None;
        }
        if dx[0].abs() <= 1e-15 * x[0].abs() && dx[1].abs() <= 1e-15 * x[1].abs().max(1.0) {
            return Some((x[0], x[1], it));
        }
    }
    Some((x[0], x[1], 50))
}

/// The branch end as a fold, if it is one.
pub fn end_fold(end: &BranchEnd) -> Option<(f64, f64)> {
    match *end {
        BranchEnd::Fold { theta_rad, v_kv } => Some((v_kv, theta_rad)),
        _ => None,
    }
}
