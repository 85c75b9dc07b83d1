//! The limits a design must respect, computed once per design (none of
//! them depends on V): the end of the branch (pull-in), breakdown if the
//! scene has `breakdown`, the hysteresis loop if it has `stability`.
//! Nothing the scene does not call for is computed.

use serde::Serialize;

use super::equilibrium::{BranchEnd, Cost, March};
use super::stability::Hysteresis;
use crate::analysis::breakdown::BreakdownLimit;
use crate::model::effects::Effect;
use crate::model::energy::Model;
use crate::numerics::solver;

/// What limits a design first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LimitedBy {
    Breakdown,
    PullIn,
}

impl LimitedBy {
    pub fn key(self) -> &'static str {
        match self {
            LimitedBy::Breakdown => "breakdown",
            LimitedBy::PullIn => "pull_in",
        }
    }
}

/// A design's limits.
#[derive(Clone, Debug, PartialEq)]
pub struct Limits {
    /// Where the branch from rest ends.
    pub end: BranchEnd,
    /// Breakdown along the branch (scene has `breakdown`).
    pub breakdown: Option<BreakdownLimit>,
    /// The hysteresis loop (scene has `stability`).
    pub hysteresis: Option<Hysteresis>,
    pub iterations: u32,
    pub evaluations: u32,
}

impl Limits {
    /// Pull-in (V kV, θ rad): the branch's end if it is a fold.
    pub fn pull_in(&self) -> Option<(f64, f64)> {
        match self.end {
            BranchEnd::Fold { theta_rad, v_kv } => Some((v_kv, theta_rad)),
            _ => None,
        }
    }

    /// min(V_breakdown, V_pull-in), kV, and which one it is.
    pub fn limit(&self) -> Option<(f64, LimitedBy)> {
        let b = self
            .breakdown
            .and_then(|b| b.v_kv)
            .map(|v| (v, LimitedBy::Breakdown));
        let p = self.pull_in().map(|(v, _)| (v, LimitedBy::PullIn));
        match (b, p) {
            (Some(b), Some(p)) => Some(if b.0 <= p.0 { b } else { p }),
            (b, p) => b.or(p),
        }
    }

    /// θ at the limit, rad.
    pub fn limit_theta(&self) -> Option<f64> {
        match self.limit()? {
            (_, LimitedBy::Breakdown) => self.breakdown.and_then(|b| b.theta_rad),
            (_, LimitedBy::PullIn) => self.pull_in().map(|p| p.1),
        }
    }
}

impl Model {
    /// The branch end and the limits the scene calls for.
    pub fn limits(&self, opts: &solver::Options) -> Limits {
        self.limits_with(opts, true)
    }

    /// [`Model::limits`] without the hysteresis loop (`hysteresis` is
    /// None): the branch end and breakdown, all that [`Limits::limit`] and
    /// [`Limits::limit_theta`] need (`dea map --out limit_kV`). The same
    /// numbers as [`Model::limits`] gives them, at the cost of the march
    /// and the breakdown search only.
    pub fn limit_only(&self, opts: &solver::Options) -> Limits {
        self.limits_with(opts, false)
    }

    fn limits_with(&self, opts: &solver::Options, with_hysteresis: bool) -> Limits {
        let mut cost = Cost::default();
        let (end, trail) = if !self.has_load() {
            (BranchEnd::NoLoad, Vec::new())
        } else {
            let mut trail = Vec::new();
            let want_trail = self.scene.has(Effect::Breakdown);
            let m = self.march_recording(
                f64::INFINITY,
                opts,
                &mut cost,
                want_trail.then_some(&mut trail),
            );
            match m {
                March::End(e) => (e, trail),
                March::Bracket { .. } => unreachable!("an infinite target cannot be bracketed"),
            }
        };
        let breakdown = self.breakdown_on(&trail, &end, opts, Cost::default());
        let hysteresis = if with_hysteresis {
            self.hysteresis(opts)
        } else {
            None
        };
        let mut total = cost;
        if let Some(b) = &breakdown {
            total.iterations += b.iterations;
            total.evaluations += b.evaluations;
        }
        if let Some(h) = &hysteresis {
            total.iterations += h.iterations;
            total.evaluations += h.evaluations;
        }
        Limits {
            end,
            breakdown,
            hysteresis,
            iterations: total.iterations,
            evaluations: total.evaluations,
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::model::{Params, Scene};
    use crate::numerics::solver::Options;

    /// The limits-only entry gives the same limit, bit for bit, as the
    /// full one, without the hysteresis loop, and costs less (the loop's
    /// fold scan is skipped), over designs limited by breakdown and by
    /// pull-in.
    #[test]
    fn limit_only_is_the_limit_without_the_hysteresis_loop() {
        let o = Options::default();
        let scene = Scene::from_key("limits").unwrap();
        for q in [(0.5, 0.26), (0.2, 0.1), (1.0, 0.6), (0.3, 2.0)] {
            let mut p = Params::default();
            (p.h_a0, p.y) = q;
            let m = p.model(scene).unwrap();
            let (full, only) = (m.limits(&o), m.limit_only(&o));
            assert!(full.hysteresis.is_some() && only.hysteresis.is_none());
            assert_eq!(only.limit(), full.limit(), "{q:?}");
            assert_eq!(only.limit_theta(), full.limit_theta(), "{q:?}");
            assert_eq!((only.end, only.breakdown), (full.end, full.breakdown));
            assert!(only.evaluations < full.evaluations, "{q:?}");
        }
    }
}
