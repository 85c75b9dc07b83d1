//! Inverse design: the voltage that gives a target.
//!
//! On the branch the equilibria are explicit, V²(θ) = s(θ) = −F′(θ)/P′(θ),
//! so the voltage for a target angle is one evaluation, not a search. It
//! is valid only where θ is on the stable branch: between the rest state
//! and the end of the branch (pull-in, a locking stretch, the stretch
//! guard). A target past the end, or below the rest state (voltage only
//! bends the actuator forwards), is refused with the reason; with
//! `breakdown` in the scene a target needing more than V_breakdown is
//! refused with `breakdown` (and the voltage it would need).
//!
//! Other targets reduce to an angle: a tip displacement is solved for θ on
//! the branch (it rises with θ up to its largest value), and a blocked
//! force (scenes with the tip load) is explicit in V²:
//! F_b y′(0) + F′(0) + V² P′(0) = 0.

use num_dual::Dual2_64;
use serde::Serialize;

use crate::analysis::equilibrium::BranchEnd;
use crate::model::effects::Effect;
use crate::model::energy::Model;
use crate::model::kinematics::tip;
use crate::numerics::solver::{self, find_root, Probe};

/// What to reach.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Target {
    /// Bending angle, degrees.
    ThetaDeg(f64),
    /// Distance of the tip from its flat position, mm.
    TipMm(f64),
    /// The tip force that holds θ = 0, mN (scenes with `tip_load`).
    BlockedForceMn(f64),
}

/// Why a target cannot be reached.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Refusal {
    /// Below the rest state: voltage only bends forwards.
    BelowRest,
    /// Past the fold: the actuator snaps before it gets there.
    PullIn,
    /// Past the locking stretch of the material.
    Locking,
    /// Past the stretch guard λ1 = 1000.
    StretchLimit,
    /// Nothing holds the actuator, or nothing depends on V.
    Unrestrained,
    NoLoad,
    /// Reachable in the model, but above the breakdown voltage.
    Breakdown,
    /// A tip displacement larger than the branch ever reaches.
    OutOfReach,
    /// A blocked-force target in a scene without the tip load.
    NoTipLoad,
}

impl Refusal {
    /// Why, in words (the CLI's `message` and the page's).
    pub fn message(self) -> &'static str {
        match self {
            Refusal::BelowRest => "below the rest state: voltage only bends the actuator forwards",
            Refusal::PullIn => {
                "past the fold: the actuator snaps through (pull-in) before it gets there"
            }
            Refusal::Locking => "past the material's locking stretch",
            Refusal::StretchLimit => "past the largest stretch followed (λ1 = 1000)",
            Refusal::Unrestrained => "nothing holds the actuator: no equilibrium",
            Refusal::NoLoad => "no V-dependent effect in the scene",
            Refusal::Breakdown => "the voltage it needs is above breakdown",
            Refusal::OutOfReach => "no angle on the branch puts the tip that far",
            Refusal::NoTipLoad => {
                "a blocked-force target needs the tip_load effect (scene=gripper)"
            }
        }
    }
}

/// The answer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inverse {
    /// The voltage, kV (also given with `Breakdown`: what it would need).
    pub v_kv: Option<f64>,
    /// The angle it gives, rad.
    pub theta_rad: Option<f64>,
    pub refusal: Option<Refusal>,
}

impl Model {
    /// s(θ) = −F′/P′ at θ (one evaluation).
    fn load_at(&self, theta: f64) -> f64 {
        let sl = self.slope(theta);
        -sl.fixed_d1 / sl.per_v2_d1
    }

    /// The voltage that reaches `target`, or why not.
    pub fn inverse(&self, target: Target, opts: &solver::Options) -> Inverse {
        let refuse = |r, v: Option<f64>, t: Option<f64>| Inverse {
            v_kv: v,
            theta_rad: t,
            refusal: Some(r),
        };
        if let Target::BlockedForceMn(f) = target {
            if !self.scene.has(Effect::TipLoad) {
                return refuse(Refusal::NoTipLoad, None, None);
            }
            // F_b is affine in V²: F_b = a + V² b.
            let (a, b) = self.blocked_force_parts().unwrap_or((0.0, 0.0));
            let s = (f - a) / b;
            if !(s >= 0.0 && s.is_finite()) {
                return refuse(Refusal::BelowRest, None, None);
            }
            let v = s.sqrt() * 1e-3;
            return self.check_limits(v, 0.0, opts);
        }
        let end = self.branch_end(opts);
        let theta0 = self.rest_theta();
        let theta_end = match end {
            BranchEnd::Unrestrained | BranchEnd::RestAtBound(_) => {
                return refuse(Refusal::Unrestrained, None, None)
            }
            BranchEnd::NoLoad => return refuse(Refusal::NoLoad, None, None),
            e => e.theta_rad(),
        };
        let past = |end: &BranchEnd| match end {
            BranchEnd::Locking { .. } => Refusal::Locking,
            BranchEnd::StretchLimit { .. } => Refusal::StretchLimit,
            _ => Refusal::PullIn,
        };
        let theta = match target {
            Target::ThetaDeg(d) => d.to_radians(),
            Target::TipMm(mm) => {
                // The tip's distance rises with θ up to its largest value,
                // a little past a half turn (θ ≈ 4.1 rad, found here by
                // golden-section search on [π, 2π] where it is unimodal),
                // then falls: solve on the rising part of the branch.
                let g = self.design.geometry;
                let dist = |t: f64| tip(&g, t).2;
                let (mut a, mut b) = (std::f64::consts::PI, std::f64::consts::TAU);
                for _ in 0..80 {
                    let (c, d) = (
                        b - 0.618_033_988_749_895 * (b - a),
                        a + 0.618_033_988_749_895 * (b - a),
                    );
                    if dist(c) > dist(d) {
                        b = d;
                    } else {
                        a = c;
                    }
                }
                let hi = theta_end.min(0.5 * (a + b));
                let lo = theta0.max(0.0);
                let want = mm * 1e-3;
                if want <= dist(lo) {
                    return refuse(Refusal::BelowRest, None, None);
                }
                if want >= dist(hi) {
                    let r = if hi < theta_end {
                        Refusal::OutOfReach
                    } else {
                        past(&end)
                    };
                    return refuse(r, None, None);
                }
                let r = find_root(
                    |t| {
                        let h = 1e-7 * t.abs().max(1e-3);
                        Probe::root(
                            dist(t) - want,
                            (dist(t + h) - dist(t - h)) / (2.0 * h),
                            want,
                        )
                    },
                    lo,
                    hi,
                    0.5 * (lo + hi),
                    opts,
                );
                r.x
            }
            Target::BlockedForceMn(_) => unreachable!("handled above"),
        };
        if theta < theta0 {
            return refuse(Refusal::BelowRest, None, None);
        }
        if theta == theta0 {
            return self.check_limits(0.0, theta, opts);
        }
        if theta >= theta_end {
            return refuse(past(&end), None, None);
        }
        let s = self.load_at(theta);
        // On the branch s rises from 0: a negative or non-finite s means
        // θ is not on it (a fold hidden between march samples).
        let rising = {
            let t = self.evaluate(Dual2_64::from_re(theta).derivative()).split();
            let (f1, f2, p1, p2) = (t.fixed.v1, t.fixed.v2, t.per_v2.v1, t.per_v2.v2);
            -(f2 * p1 - f1 * p2) / (p1 * p1) > 0.0
        };
        if !(s >= 0.0 && s.is_finite() && rising) {
            return refuse(Refusal::PullIn, None, None);
        }
        self.check_limits(s.sqrt() * 1e-3, theta, opts)
    }

    /// Ok at `v_kv`, unless breakdown (in the scene) comes first.
    fn check_limits(&self, v_kv: f64, theta: f64, opts: &solver::Options) -> Inverse {
        if self.scene.has(Effect::Breakdown) {
            if let Some(vb) = self.limits(opts).breakdown.and_then(|b| b.v_kv) {
                if v_kv > vb {
                    return Inverse {
                        v_kv: Some(v_kv),
                        theta_rad: Some(theta),
                        refusal: Some(Refusal::Breakdown),
                    };
                }
            }
        }
        Inverse {
            v_kv: Some(v_kv),
            theta_rad: Some(theta),
            refusal: None,
        }
    }
}
