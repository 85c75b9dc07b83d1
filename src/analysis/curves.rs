//! The data of the page's curves, computed on a [`Model`]: the θ–V curve
//! with its approach to the branch's end ([`theta_v_curve`]), the energy
//! terms against θ at one voltage ([`energy_curves`]), the gripper's
//! force–angle work curve ([`force_curve`]) and the θ–V curve of every
//! material preset ([`materials_overlay`]).
//!
//! Plain data in the units the charts and `dea curve` show (kV, degrees,
//! J, mN), with the solver's cost where a curve has one. `plot/` draws
//! these and only chooses windows, ticks and labels; `dea curve` prints
//! them (CSV or JSON, `serde::Serialize`).

use serde::Serialize;

use super::blocked_force::{lever_arm_falls_to, tip_rise_end};
use super::{BranchEnd, LimitedBy, Solution, State};
use crate::model::effects::weight::Medium;
use crate::model::materials::MATERIALS;
use crate::model::{Effect, Model, Params, Scene};
use crate::numerics::solver::Options;

// ---------------------------------------------------------------------
// θ–V

/// Points of the θ–V curve, in the units shown (kV, degrees).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ThetaVCurve {
    /// Right end of the V axis, kV.
    #[serde(rename = "V_max_kV")]
    pub v_max_kv: f64,
    /// (V, θ) along the stable branch, in increasing V, kV and degrees.
    pub points: Vec<(f64, f64)>,
    /// Where the branch ends, if that is inside 0..=v_max: (V kV, θ deg).
    pub end: Option<(f64, f64)>,
    /// How the branch ends (whether inside the range or not).
    pub branch_end: BranchEnd,
    /// Solver cost of the whole curve.
    pub iterations: u32,
    pub evaluations: u32,
}

/// Points the θ–V curve closes in on the branch's end with (a fold's
/// θ_f − c√(V_f − V) rise is drawn, not cut at the last grid voltage).
pub const APPROACH_POINTS: u32 = 24;

/// The θ–V curve of `model`: `steps` voltages (≥ 2) over 0..=v_max_kv (a
/// non-positive or non-finite `v_max_kv` is 1 kV) along the stable branch
/// ([`Model::sweep`]) and, if the branch ends inside (a fold or the
/// stretch limit), [`APPROACH_POINTS`] warm-started solves closing in on
/// the end ([`Model::approach_end`]) and the end itself.
pub fn theta_v_curve(model: &Model, v_max_kv: f64, steps: usize, opts: &Options) -> ThetaVCurve {
    let v_max_kv = if v_max_kv.is_finite() && v_max_kv > 0.0 {
        v_max_kv
    } else {
        1.0
    };
    let sweep = model.sweep(0.0, v_max_kv, steps.max(2), opts);
    let mut iterations = sweep.iterations;
    let mut evaluations = sweep.evaluations;
    let mut points: Vec<(f64, f64)> = sweep
        .points
        .iter()
        .map_while(|(v, st)| st.as_ref().map(|s| (*v, s.theta_deg)))
        .collect();
    let v_end = sweep.end.v_kv();
    let end_in_range = match sweep.end {
        BranchEnd::Fold { .. } | BranchEnd::StretchLimit { .. } => v_end <= v_max_kv,
        _ => false,
    };
    let end = if end_in_range {
        let theta_end = sweep.end.theta_rad().to_degrees();
        let close = model.approach_end(&sweep, APPROACH_POINTS, opts);
        iterations += close.iterations;
        evaluations += close.evaluations;
        points.extend(close.states.iter().map(|(v, st)| (*v, st.theta_deg)));
        points.push((v_end, theta_end));
        Some((v_end, theta_end))
    } else {
        None
    };
    ThetaVCurve {
        v_max_kv,
        points,
        end,
        branch_end: sweep.end,
        iterations,
        evaluations,
    }
}

// ---------------------------------------------------------------------
// Energy

/// One energy series.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EnergySeries {
    /// The effect, or None for the total.
    pub effect: Option<Effect>,
    /// ΔU at each θ sample, J.
    #[serde(rename = "dU_J")]
    pub values_j: Vec<f64>,
}

/// Sampled energy curves at one voltage. Each enabled term of Eq. 17
/// relative to the flat state, ΔU_i(θ) = U_i(θ) − U_i(0): only differences
/// matter for the equilibrium, and U_electric(0) = −½C₀V² is a large
/// constant that would squash the minimum of U_total into a flat line.
/// The minimum of ΔU_total on the branch is the equilibrium θ.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EnergyCurves {
    /// Voltage, kV.
    #[serde(rename = "V_kV")]
    pub v_kv: f64,
    /// θ samples, degrees, from 0.
    pub theta_deg: Vec<f64>,
    /// One series per enabled effect, in summation order, then the total.
    pub series: Vec<EnergySeries>,
    /// The equilibrium (θ deg, ΔU_total J), if there is one.
    pub equilibrium: Option<(f64, f64)>,
    /// ΔU_total sampled finely around the equilibrium (θ deg, J): 49
    /// points over ±2 grid steps, so the drawn minimum is smooth even where
    /// it is shallow (near the fold).
    pub total_detail: Vec<(f64, f64)>,
    /// Model evaluations the curves took (one per θ sample, the flat
    /// state, the equilibrium and the fine samples).
    pub evaluations: u32,
}

/// The θ range worth showing, rad: 1.6 θ_eq around an equilibrium, or 1.3
/// θ_end past the end of the branch (U_total then only falls), or 60° when
/// both are zero. Signed: a tip load bending the actuator backwards
/// (θ < 0) is shown on 1.6 θ..0.
pub fn energy_range_rad(state: Option<&State>, end: &BranchEnd) -> f64 {
    let fallback = 60f64.to_radians();
    let r = match state {
        Some(st) => 1.6 * st.theta_rad,
        None => 1.3 * end.theta_rad(),
    };
    if r.is_finite() && r.abs() > 1e-6 {
        r
    } else {
        fallback
    }
}

/// The energy terms of `model` at voltage `v_kv`: `n` ≥ 2 angles on
/// 0..=theta_hi_rad; `equilibrium_rad` is the solved θ (marked on the
/// total, with fine samples around it).
pub fn energy_curves(
    model: &Model,
    v_kv: f64,
    theta_hi_rad: f64,
    n: usize,
    equilibrium_rad: Option<f64>,
) -> EnergyCurves {
    let n = n.max(2);
    let v = v_kv * 1e3;
    let s = v * v;
    let effects: Vec<Effect> = model.scene.energies().collect();
    let base = model.evaluate(0.0);
    let base_terms: Vec<f64> = effects
        .iter()
        .map(|&e| base.term(e, s).unwrap_or(0.0))
        .collect();
    let base_total = base.total(s);
    let mut theta_deg = Vec::with_capacity(n);
    let mut series: Vec<EnergySeries> = effects
        .iter()
        .map(|&e| EnergySeries {
            effect: Some(e),
            values_j: Vec::with_capacity(n),
        })
        .chain(std::iter::once(EnergySeries {
            effect: None,
            values_j: Vec::with_capacity(n),
        }))
        .collect();
    for i in 0..n {
        let theta = theta_hi_rad * i as f64 / (n - 1) as f64;
        let ev = model.evaluate(theta);
        theta_deg.push(theta.to_degrees());
        for (k, &e) in effects.iter().enumerate() {
            series[k]
                .values_j
                .push(ev.term(e, s).unwrap_or(0.0) - base_terms[k]);
        }
        series[effects.len()]
            .values_j
            .push(ev.total(s) - base_total);
    }
    let equilibrium = equilibrium_rad
        .filter(|t| t.is_finite())
        .map(|t| (t.to_degrees(), model.evaluate(t).total(s) - base_total));
    let step = theta_hi_rad / (n - 1) as f64;
    let total_detail: Vec<(f64, f64)> = match equilibrium_rad.filter(|t| t.is_finite()) {
        Some(t) => (0..=48)
            .map(|i| (t - 2.0 * step) + 4.0 * step * f64::from(i) / 48.0)
            .filter(|th| *th >= 0.0 && *th <= theta_hi_rad)
            .map(|th| (th.to_degrees(), model.evaluate(th).total(s) - base_total))
            .collect(),
        None => Vec::new(),
    };
    // The flat state, the grid, the equilibrium and the fine samples.
    let evaluations = (1 + n + usize::from(equilibrium.is_some()) + total_detail.len())
        .try_into()
        .unwrap_or(u32::MAX);
    EnergyCurves {
        v_kv: v * 1e-3,
        theta_deg,
        series,
        equilibrium,
        total_detail,
        evaluations,
    }
}

impl EnergyCurves {
    /// The far end of the θ samples, rad.
    pub fn reach_rad(&self) -> f64 {
        self.theta_deg.last().copied().unwrap_or(0.0).to_radians()
    }

    /// The total series (always present, last).
    pub fn total(&self) -> &EnergySeries {
        self.series.last().expect("the total is always present")
    }
}

// ---------------------------------------------------------------------
// Force–angle

/// Points on the work curve on each side of θ = 0.
const FORCE_POINTS: usize = 96;

/// The F axis holds the curve where the tip's lever arm y_tip′(θ) is at
/// least this share of y_tip′(0) (|θ| ≤ 110°): there F is within about
/// four times what the same actuator slope needs at θ = 0; nearer the
/// pole F grows as 1/y_tip′ without bound.
pub const USEFUL_LEVER_ARM: f64 = 0.25;

/// The gripper's work curve: θ in degrees, F in mN.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ForceCurve {
    /// The voltage, kV.
    #[serde(rename = "V_kV")]
    pub v_kv: f64,
    /// (θ deg, F mN), θ increasing; only finite points.
    pub points: Vec<(f64, f64)>,
    /// The blocked force, mN (F at θ = 0).
    #[serde(rename = "blocked_force_mN")]
    pub blocked_mn: f64,
    /// The free angle (F = 0), deg; None without an equilibrium at F = 0.
    pub theta_free_deg: Option<f64>,
    /// The current state (θ deg, F_tip mN), if in equilibrium.
    pub current: Option<(f64, f64)>,
    /// The pole of the curve, deg (+ or −), when the curve was ended
    /// short of it (the free or current angle lies past it).
    pub pole_deg: Option<f64>,
    /// |θ| (deg) up to which the F axis holds the curve
    /// ([`USEFUL_LEVER_ARM`]).
    pub useful_deg: f64,
}

/// The work curve of `m` at `v_kv` ([`Model::work_curve`]), from θ = 0 to
/// the free angle `theta_free` (rad, the equilibrium without the tip
/// load), extended below zero to the current angle `theta_now` (rad) when
/// the load bends the actuator backwards; `f_tip` (mN) marks the current
/// load. F = −(F′ + V² P′)/y_tip′ has a pole where the tip stops rising
/// ([`tip_rise_end`]): the curve ends short of it.
pub fn force_curve(
    m: &Model,
    v_kv: f64,
    blocked_mn: f64,
    theta_free: Option<f64>,
    theta_now: Option<f64>,
    f_tip: f64,
) -> ForceCurve {
    let deg = |(f, t): (f64, f64)| (t.to_degrees(), f);
    let mut points = Vec::with_capacity(2 * FORCE_POINTS);
    let mut pole_deg = None;
    // Below zero: from the current (negative) angle, a little past it.
    if let Some(t) = theta_now.filter(|t| *t < 0.0 && t.is_finite()) {
        let (neg, cut) = m.work_curve(v_kv, 1.15 * t, FORCE_POINTS);
        if cut {
            pole_deg = Some(-tip_rise_end().to_degrees());
        }
        let mut neg: Vec<_> = neg.into_iter().map(deg).collect();
        neg.reverse();
        neg.pop(); // θ = 0 comes from the positive side (or is added below).
        points.extend(neg);
    }
    match theta_free.filter(|t| *t > 0.0 && t.is_finite()) {
        Some(tf) => {
            let (pos, cut) = m.work_curve(v_kv, tf, FORCE_POINTS);
            if cut {
                pole_deg = Some(tip_rise_end().to_degrees());
            }
            points.extend(pos.into_iter().map(deg));
        }
        None => points.push((0.0, blocked_mn)),
    }
    points.retain(|p| p.0.is_finite() && p.1.is_finite());
    ForceCurve {
        v_kv,
        points,
        blocked_mn,
        theta_free_deg: theta_free.filter(|t| t.is_finite()).map(f64::to_degrees),
        current: theta_now
            .filter(|t| t.is_finite())
            .map(|t| (t.to_degrees(), f_tip)),
        pole_deg,
        useful_deg: lever_arm_falls_to(USEFUL_LEVER_ARM).to_degrees(),
    }
}

/// The free angle of `p` in `scene` at `v_kv`, rad: the equilibrium with
/// the tip load set to 0 (None if there is none).
pub fn free_angle_rad(p: &Params, scene: Scene, v_kv: f64, opts: &Options) -> Option<f64> {
    let mut q = *p;
    q.effects.tip_load.f_tip = 0.0;
    match q.model(scene).ok()?.solve(v_kv, opts) {
        Solution::Ok(st) => Some(st.theta_rad),
        Solution::NoEquilibrium { .. } => None,
    }
}

/// The equilibrium angle of `p` in `scene` at `v_kv` in water and in air,
/// degrees (each None if there is none): the weight effect's readout of
/// what the medium does.
pub fn theta_in_media(
    p: &Params,
    scene: Scene,
    v_kv: f64,
    opts: &Options,
) -> (Option<f64>, Option<f64>) {
    let in_medium = |medium: Medium| {
        let mut q = *p;
        q.effects.weight.medium = medium;
        match q.model(scene).ok()?.solve(v_kv, opts) {
            Solution::Ok(st) => Some(st.theta_deg),
            Solution::NoEquilibrium { .. } => None,
        }
    };
    (in_medium(Medium::Water), in_medium(Medium::Air))
}

/// The work curve of design `p` in `scene` at its own voltage, everything
/// from the design: the blocked force, the free angle ([`free_angle_rad`]),
/// the current equilibrium and its tip load. None unless the scene has
/// the tip load, the design is valid and the blocked force is finite.
pub fn force_curve_of(p: &Params, scene: Scene, opts: &Options) -> Option<ForceCurve> {
    let m = p.model(scene).ok()?;
    let v = p.v_kv;
    let blocked = m.blocked_force(v).filter(|f| f.is_finite())?;
    let free = free_angle_rad(p, scene, v, opts);
    let now = m.solve(v, opts).state().map(|st| st.theta_rad);
    Some(force_curve(
        &m,
        v,
        blocked,
        free,
        now,
        p.effects.tip_load.f_tip,
    ))
}

// ---------------------------------------------------------------------
// Materials

/// One material preset's θ–V curve.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PresetCurve {
    /// The preset's key ([`MATERIALS`]).
    pub key: &'static str,
    pub label: &'static str,
    /// (V kV, θ deg) along the branch, to the limit.
    pub points: Vec<(f64, f64)>,
    /// The limit it ends at: (V kV, what), None if the branch reaches
    /// V_max (or the design is invalid with this preset).
    pub limit: Option<(f64, LimitedBy)>,
    /// Why there is no curve (the preset gives an invalid design).
    pub error: Option<String>,
    /// Solver cost of its limits and its sweep.
    pub iterations: u32,
    pub evaluations: u32,
}

/// Every material preset's θ–V curve.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MaterialsOverlay {
    #[serde(rename = "V_max_kV")]
    pub v_max_kv: f64,
    pub curves: Vec<PresetCurve>,
}

/// Most voltages a preset's curve is swept at where the θ–V chart has more
/// (the page and `dea curve materials`): five presets at 151 voltages each
/// keep the overlay to tens of ms.
pub const MATERIALS_MAX_STEPS: usize = 151;

/// The presets applied over `p` (its geometry and other settings), each
/// swept in `scene` from 0 to the lower of its limit
/// ([`Model::limits`]: breakdown or pull-in) and `v_max_kv` with `steps`
/// voltages.
pub fn materials_overlay(
    p: &Params,
    scene: Scene,
    v_max_kv: f64,
    steps: usize,
    opts: &Options,
) -> MaterialsOverlay {
    let v_max_kv = if v_max_kv.is_finite() && v_max_kv > 0.0 {
        v_max_kv
    } else {
        1.0
    };
    let curves = MATERIALS
        .iter()
        .enumerate()
        .map(|(i, mat)| {
            let q = p.with_material(i);
            match q.model(scene) {
                Err(e) => PresetCurve {
                    key: mat.key,
                    label: mat.label,
                    points: Vec::new(),
                    limit: None,
                    error: Some(e.to_string()),
                    iterations: 0,
                    evaluations: 0,
                },
                Ok(m) => {
                    let limits = m.limits(opts);
                    let limit = limits.limit().filter(|l| l.0 <= v_max_kv);
                    let v_end = limit.map_or(v_max_kv, |l| l.0);
                    let sweep = m.sweep(0.0, v_end, steps.max(2), opts);
                    let points = sweep
                        .points
                        .iter()
                        .map_while(|(v, st)| st.as_ref().map(|s| (*v, s.theta_deg)))
                        .filter(|(v, t)| v.is_finite() && t.is_finite())
                        .collect();
                    PresetCurve {
                        key: mat.key,
                        label: mat.label,
                        points,
                        limit,
                        error: None,
                        iterations: limits.iterations.saturating_add(sweep.iterations),
                        evaluations: limits.evaluations.saturating_add(sweep.evaluations),
                    }
                }
            }
        })
        .collect();
    MaterialsOverlay { v_max_kv, curves }
}

impl MaterialsOverlay {
    /// Curves with at least two points (what the chart draws).
    pub fn drawn(&self) -> usize {
        self.curves.iter().filter(|c| c.points.len() >= 2).count()
    }
}
