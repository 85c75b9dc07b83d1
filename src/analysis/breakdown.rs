//! The breakdown limit along the branch: the lowest V at which the field
//! over the breakdown field ([`crate::model::effects::breakdown`]) reaches
//! 1, found as a 1-D root in θ bracketed by the branch march (the method is
//! described in that file).

use num_dual::Dual64;
use serde::Serialize;

use crate::analysis::equilibrium::{BranchEnd, Cost, LoadPoint};
use crate::model::effects::breakdown::ratio;
use crate::model::energy::{count, Model};
use crate::model::kinematics::Kinematics;
use crate::model::Effect;
use crate::numerics::solver::{self, find_root, Probe};

/// Where the branch reaches breakdown.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BreakdownLimit {
    /// Lowest V on the branch with E = E_b(λ1), kV; None if the branch ends
    /// first.
    pub v_kv: Option<f64>,
    /// θ there, rad.
    pub theta_rad: Option<f64>,
    /// The ratio at the end of the branch (≥ 1 if breakdown comes first).
    pub ratio_at_end: f64,
    pub iterations: u32,
    pub evaluations: u32,
}

impl Model {
    /// The breakdown limit along the branch, or None when the scene has no
    /// `breakdown` (then nothing of it is computed). `end` is the branch's
    /// end (from [`Model::branch_end`]), `trail` the march's points.
    pub(crate) fn breakdown_on(
        &self,
        trail: &[LoadPoint],
        end: &BranchEnd,
        opts: &solver::Options,
        mut cost: Cost,
    ) -> Option<BreakdownLimit> {
        if !self.scene.has(Effect::Breakdown) {
            return None;
        }
        let d = &self.design;
        let g = &d.geometry;
        let s = &d.effects.breakdown;
        let (eb, n) = (s.e_b, s.e_b_exp);
        let target = (g.h_a0 * eb).ln();
        let lam = |theta: f64| Kinematics::at(g, theta).lambda1;
        let phi_of = |p: &LoadPoint| 0.5 * p.s.ln() + (1.0 - n) * lam(p.theta).ln() - target;
        // The end of the branch as a point: at a fold or bound, s is the
        // end voltage squared.
        let end_point = match *end {
            BranchEnd::Fold { theta_rad, v_kv }
            | BranchEnd::StretchLimit { theta_rad, v_kv }
            | BranchEnd::Locking { theta_rad, v_kv } => Some(LoadPoint {
                theta: theta_rad,
                s: (v_kv * 1e3).powi(2),
                ds: f64::NAN,
                dds: f64::NAN,
            }),
            BranchEnd::NoLoad | BranchEnd::Unrestrained | BranchEnd::RestAtBound(_) => None,
        };
        let ratio_at_end = end_point.map_or(0.0, |p| ratio(d, s, lam(p.theta), p.s.sqrt()));
        let mut points: Vec<LoadPoint> = trail.to_vec();
        points.extend(end_point);
        count(Effect::Breakdown, points.len() as u64);
        // First sample at which φ ≥ 0 (the rest state has s = 0: φ = −∞).
        let Some(i) = points.iter().position(|p| p.s > 0.0 && phi_of(p) >= 0.0) else {
            return Some(BreakdownLimit {
                v_kv: None,
                theta_rad: None,
                ratio_at_end,
                iterations: cost.iterations,
                evaluations: cost.evaluations,
            });
        };
        let (lo, hi) = (points[i.saturating_sub(1)].theta, points[i].theta);
        // Start where s ≈ s'(rest)·Δθ reaches the nominal breakdown voltage
        // (right for roots below the first step), else mid-bracket.
        let x0 = if i == 1 && trail[0].ds > 0.0 {
            trail[0].theta + (g.h_a0 * eb).powi(2) / trail[0].ds
        } else {
            0.5 * (lo + hi)
        };
        let r = find_root(
            |theta| {
                count(Effect::Breakdown, 1);
                let sl = self.slope(theta);
                let p1 = sl.per_v2_d1;
                let s = -sl.fixed_d1 / p1;
                let ds = -(sl.fixed_d2 * p1 - sl.fixed_d1 * sl.per_v2_d2) / (p1 * p1);
                let k = Kinematics::at(g, Dual64::from_re(theta).derivative());
                let (l, dl) = (k.lambda1.re, k.lambda1.eps);
                Probe {
                    f: 0.5 * s.ln() + (1.0 - n) * l.ln() - target,
                    df: 0.5 * ds / s + (1.0 - n) * dl / l,
                    scale: 1.0,
                    u: f64::NAN,
                }
            },
            lo,
            hi,
            x0,
            opts,
        );
        cost.add(&r);
        let theta = r.x;
        let v = g.h_a0 * eb * lam(theta).powf(n - 1.0);
        Some(BreakdownLimit {
            v_kv: Some(v * 1e-3),
            theta_rad: Some(theta),
            ratio_at_end,
            iterations: cost.iterations,
            evaluations: cost.evaluations,
        })
    }
}
