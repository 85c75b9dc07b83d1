//! Electrical breakdown of the active layer: a limit, not an energy.
//!
//!   E = V λ1 / h_a0                    true field (the layer thins to h_a0/λ1)
//!   E_b(λ1) = E_b λ1ⁿ                  breakdown field, stiffening with stretch
//!   E / E_b(λ1) = V λ1^(1−n) / (h_a0 E_b)   reaches 1 at breakdown
//!
//! Sources: the stretch law E_b ∝ λⁿ is the form fitted to VHB data by
//! Koh, Zhao & Suo (2011, n = 1.13, after Plante & Dubowsky 2006) and by
//! Huang, Shian, Diebold, Suo & Clarke (Appl. Phys. Lett. 101, 122905,
//! 2012: E_B = 51 h^−0.25 λ^0.63 MV/m, equal-biaxial stretch). The default
//! E_b = 20 V/µm is representative of unstretched millimetre-thick VHB
//! (Kofod et al., J. Intell. Mater. Syst. Struct. 14, 787, 2003, about
//! 20 MV/m for VHB 4910 without prestretch; Smirnov et al., Tech. Phys.
//! 2018, 35–70 kV/mm for VHB 4905 over 0–500 % uniaxial prestretch, quasi-
//! static); n = 0.63 is Huang et al.'s exponent. Both are representative:
//! the literature spreads by a factor of two or more, with rate, electrode
//! and thickness.
//!
//! Assumptions: the field is uniform across the active layer (parallel
//! plates, fringe fields neglected, as Eq. 7); breakdown is a sharp
//! threshold; only λ1 enters (λ2 = 1 by the PET frames). E_b's thickness
//! dependence is not modelled.
//!
//! The limit along the branch (`Model::breakdown_on`) is the lowest V at
//! which the ratio reaches 1. On the branch V²(θ) = s(θ) is explicit, so the
//! search is a 1-D root of
//!
//!   φ(θ) = ½ ln s(θ) + (1 − n) ln λ1(θ) − ln(h_a0 E_b) = 0
//!
//! in θ (log form: φ is then the relative error in V), bracketed by the
//! branch march. The voltage is reported as V_b = h_a0 E_b λ1(θ_b)^(n−1),
//! which for n = 1 is the nominal-field closed form h_a0 E_b exactly.

use num_dual::Dual64;
use serde::Serialize;

use super::{Check, Effect, EffectDef};
use crate::model::energy::{count, Model};
use crate::model::equilibrium::{BranchEnd, Cost, LoadPoint};
use crate::model::kinematics::Kinematics;
use crate::model::params::{slot_index, slot_spec, Design, ParamSpec};
use crate::solver::{self, find_root, Probe};

pub struct Breakdown;

/// Output key of the per-state check.
pub const RATIO_KEY: &str = "field_over_breakdown";

impl EffectDef for Breakdown {
    const KEY: &'static str = "breakdown";
    const LABEL: &'static str = "Breakdown (E = Vλ1/h_a0 ≤ E_b λ1ⁿ)";
    const CHECK_KEY: &'static str = RATIO_KEY;
    const SETTINGS: &'static [ParamSpec] = &[
        slot_spec!(
            0,
            "E_b",
            "Breakdown field, unstretched",
            "V/µm",
            Limits,
            0.0,
            true,
            10000.0,
            1.0,
            200.0,
            0.1,
            20.0
        ),
        slot_spec!(
            1,
            "E_b_exp",
            "Breakdown stretch exponent n",
            "",
            Limits,
            0.0,
            false,
            3.0,
            0.0,
            2.0,
            0.01,
            0.63
        ),
    ];

    fn check(d: &Design, k: &Kinematics<f64>, v: f64) -> Option<Check> {
        count(Effect::Breakdown, 1);
        Some(Check {
            key: RATIO_KEY,
            value: ratio(d, k.lambda1, v),
        })
    }
}

const E_B: usize = slot_index("E_b");
const E_B_EXP: usize = slot_index("E_b_exp");

/// E_b in V/m and n.
fn strength(d: &Design) -> (f64, f64) {
    (d.fx[E_B] * 1e6, d.fx[E_B_EXP])
}

/// E / E_b(λ1) at stretch λ1 and voltage v (V).
///
/// Not inlined: inlined into `Model::state`'s loop over the effects, its
/// `powf` (an LLVM intrinsic, free to speculate) was hoisted out of the
/// `breakdown` branch and called for every state of every scene (~3 % of
/// a `dea sweep` row).
#[inline(never)]
pub fn ratio(d: &Design, lambda1: f64, v: f64) -> f64 {
    let (eb, n) = strength(d);
    v * lambda1.powf(1.0 - n) / (d.geometry.h_a0 * eb)
}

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
        let (eb, n) = strength(d);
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
        let ratio_at_end = end_point.map_or(0.0, |p| ratio(d, lam(p.theta), p.s.sqrt()));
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
