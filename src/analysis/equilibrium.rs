//! The equilibrium the actuator reaches, followed from θ = 0 at V = 0.
//!
//! With U = F(θ) + s P(θ) and s = V² (see [`crate::model::energy`]), and P' < 0
//! for θ ≥ 0 (capacitance grows as the layer stretches), the equilibria
//! dU/dθ = 0 form one curve parametrised by θ:
//!
//!   s(θ) = −F'(θ) / P'(θ).
//!
//! Along it, d²U/dθ² = F'' + s P'' = −P' · ds/dθ, so an equilibrium is
//! stable exactly where s(θ) rises. The branch that starts at θ = 0, V = 0
//! is therefore the interval [0, θ_end) on which s increases; it ends at the
//! first fold ds/dθ = 0 (pull-in, V_pull = √s(θ_fold)). On the branch each
//! V < V_pull has exactly one θ, and it is found in a bracket where s is
//! monotone, so the solver cannot land on another branch (a lower minimum
//! past the fold, say, which the actuator never reaches).
//!
//! The branch is located by marching θ outwards in ratio-1.25 steps while
//! s rises, refining any step whose end slopes could hide a dip (the
//! Fritsch–Carlson monotonicity test on the cubic through both ends). A
//! fold is then pinned by Newton–bisection on ds/dθ, with third derivatives
//! from num-dual. The march stops at λ1 = [`LAMBDA1_MAX`], or earlier where
//! an effect bounds θ ([`crate::model::effects::EffectDef::theta_max`]).
//!
//! In every scene but the SI's own the march is careful: it also refines a
//! step whose cubic model of ds/dθ changes sign inside (a fold pair
//! narrower than one step), using third derivatives. The SI scene keeps
//! the plain march, so its numbers stay what the tool has always printed.

use num_dual::Dual3_64;
use serde::Serialize;

use crate::model::effects::{Check, Effect, N_EFFECTS};
use crate::model::energy::{count, Model, RestAtBound, Slope, ThetaBound, LAMBDA1_MAX};
use crate::model::kinematics::{theta_at_stretch, tip, Kinematics};
use crate::model::params::Geometry;
use crate::numerics::solver::{self, find_root, Probe};

/// Where the branch from θ = 0 ends.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum BranchEnd {
    /// A fold (pull-in / snap-through): dU/dθ = d²U/dθ² = 0 at θ, V.
    Fold { theta_rad: f64, v_kv: f64 },
    /// Nothing restores θ = 0 (no stiffness): the branch ends at V = 0.
    Unrestrained,
    /// At V = 0 the V-independent force (a tip load, weight) pushes the
    /// actuator to the end of the θ range it is followed in without
    /// anything holding it: no rest state, so no branch.
    RestAtBound(RestAtBound),
    /// s(θ) still rises at λ1 = LAMBDA1_MAX; V approached there.
    StretchLimit { theta_rad: f64, v_kv: f64 },
    /// s(θ) still rises where the material locks (Gent: I1 − 3 → J_m);
    /// the branch ends there.
    Locking { theta_rad: f64, v_kv: f64 },
    /// No effect depends on V (the electric term is off): the branch is
    /// θ = 0 for every V.
    NoLoad,
}

impl BranchEnd {
    /// Voltage where the branch ends, kV (∞ for [`BranchEnd::NoLoad`]).
    pub fn v_kv(&self) -> f64 {
        match *self {
            BranchEnd::Fold { v_kv, .. }
            | BranchEnd::StretchLimit { v_kv, .. }
            | BranchEnd::Locking { v_kv, .. } => v_kv,
            BranchEnd::Unrestrained | BranchEnd::RestAtBound(_) => 0.0,
            BranchEnd::NoLoad => f64::INFINITY,
        }
    }

    /// Angle at the end, rad.
    pub fn theta_rad(&self) -> f64 {
        match *self {
            BranchEnd::Fold { theta_rad, .. }
            | BranchEnd::StretchLimit { theta_rad, .. }
            | BranchEnd::Locking { theta_rad, .. } => theta_rad,
            BranchEnd::RestAtBound(r) => r.theta_rad,
            BranchEnd::Unrestrained | BranchEnd::NoLoad => 0.0,
        }
    }

    /// Words for a user: "the branch ends at 20.05 kV: pull-in".
    pub fn describe(&self) -> String {
        match *self {
            BranchEnd::Fold { v_kv, theta_rad } => format!(
                "the branch ends at {v_kv:.2} kV (θ = {:.1}°): pull-in",
                theta_rad.to_degrees()
            ),
            BranchEnd::Unrestrained => {
                "nothing restores the actuator at θ = 0 (no positive stiffness): no equilibrium"
                    .into()
            }
            BranchEnd::RestAtBound(r) => format!(
                "at 0 kV the load bends the actuator {} with nothing to hold it before \
                 θ = {:.1}°, where {}: no equilibrium",
                if r.theta_rad < 0.0 {
                    "backwards"
                } else {
                    "forwards"
                },
                r.theta_rad.to_degrees(),
                r.bound.describe(r.lambda1)
            ),
            BranchEnd::StretchLimit { v_kv, .. } => format!(
                "the branch runs away towards {v_kv:.2} kV: λ1 reaches {LAMBDA1_MAX} without a fold"
            ),
            BranchEnd::Locking { v_kv, theta_rad } => format!(
                "the branch ends at {v_kv:.2} kV (θ = {:.1}°): the elastomer locks (Gent limit)",
                theta_rad.to_degrees()
            ),
            BranchEnd::NoLoad => {
                "no V-dependent effect is enabled: the actuator stays at rest at every V".into()
            }
        }
    }
}

/// One equilibrium state, everything a user sees.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct State {
    /// Voltage, kV.
    pub v_kv: f64,
    /// Bending angle θ, rad and degrees.
    pub theta_rad: f64,
    pub theta_deg: f64,
    /// θ > 360°: the actuator would coil (the model has no self-contact).
    pub coiled: bool,
    /// Longitudinal stretch λ1.
    pub lambda1: f64,
    /// Deformed active-layer length l, m.
    pub l_m: f64,
    /// Curvature 1/R of the OPP film, 1/m (0 when flat).
    pub curvature_per_m: f64,
    /// Radius R = l_opp/θ, m; None when flat (θ = 0).
    pub radius_m: Option<f64>,
    /// Tip of the OPP film, m (clamped end at origin, flat along +x).
    pub tip_x_m: f64,
    pub tip_y_m: f64,
    /// Distance of the tip from its flat position, m.
    pub tip_displacement_m: f64,
    /// Energy of each effect, J, indexed by [`Effect`] (None when the
    /// effect is off or has no energy). See [`State::energy`].
    pub energies: [Option<f64>; N_EFFECTS],
    pub u_total_j: f64,
    /// Each enabled effect's check (e.g. field over breakdown field).
    pub checks: [Option<Check>; N_EFFECTS],
    /// Capacitance of the active layer, F.
    pub capacitance_f: f64,
    /// Field in the active layer V/h_a = V λ1/h_a0, V/m.
    pub field_v_per_m: f64,
    /// dU/dθ at the solution, J/rad, and the force scale Σ|dU_i/dθ|.
    pub residual: f64,
    pub residual_scale: f64,
    /// d²U/dθ², J/rad² (> 0: stable).
    pub stiffness: f64,
    pub iterations: u32,
    pub evaluations: u32,
    pub stop: solver::Stop,
}

impl State {
    /// Energy of effect `e`, J (None when off or without energy).
    pub fn energy(&self, e: Effect) -> Option<f64> {
        self.energies[e as usize]
    }

    /// Effect `e`'s check at this state.
    pub fn check(&self, e: Effect) -> Option<Check> {
        self.checks[e as usize]
    }
}

/// Outcome of a solve.
// `Ok` carries the whole state (~430 bytes) by value: a solve is the hot
// path of sweeps and batches, and boxing it would allocate per solve.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
pub enum Solution {
    Ok(State),
    /// V is past the end of the branch.
    NoEquilibrium {
        end: BranchEnd,
        iterations: u32,
        evaluations: u32,
    },
}

impl Solution {
    /// The angle (rad) and stretch λ1 to draw the actuator at: the
    /// state's, or past the end of the branch the end's angle with its
    /// stretch from Eq. 4.
    pub fn drawn_at(&self, g: &Geometry) -> (f64, f64) {
        match self {
            Solution::Ok(st) => (st.theta_rad, st.lambda1),
            Solution::NoEquilibrium { end, .. } => {
                let t = end.theta_rad();
                (t, Kinematics::at(g, t).lambda1)
            }
        }
    }

    pub fn state(&self) -> Option<&State> {
        match self {
            Solution::Ok(s) => Some(s),
            Solution::NoEquilibrium { .. } => None,
        }
    }
}

/// s(θ) = V² on the equilibrium curve and ds/dθ at one θ; `dds` = d²s/dθ²
/// in a careful march (NaN otherwise).
#[derive(Clone, Copy, Debug)]
pub struct LoadPoint {
    pub theta: f64,
    pub s: f64,
    pub ds: f64,
    pub dds: f64,
}

/// Result of marching out along the branch.
pub(crate) enum March {
    /// s(lo) < target ≤ s(hi), s rising on [0, hi].
    Bracket {
        lo: LoadPoint,
        hi: LoadPoint,
    },
    End(BranchEnd),
}

/// Counters shared by the pieces of one solve.
#[derive(Default, Clone, Copy, Debug)]
pub(crate) struct Cost {
    pub iterations: u32,
    pub evaluations: u32,
}

impl Cost {
    pub fn add(&mut self, r: &solver::Report) {
        self.iterations += r.iterations;
        self.evaluations += r.evaluations;
    }
}

impl Model {
    /// s(θ) = −F′/P′ and ds/dθ = −(F″P′ − F′P″)/P′²; in a careful march
    /// (stability in the scene) also d²s/dθ² from third derivatives.
    pub(crate) fn load_point(&self, theta: f64, cost: &mut Cost) -> LoadPoint {
        cost.evaluations += 1;
        if self.careful() {
            return self.load_point3(theta);
        }
        let sl = self.slope(theta);
        let p1 = sl.per_v2_d1;
        LoadPoint {
            theta,
            s: -sl.fixed_d1 / p1,
            ds: -(sl.fixed_d2 * p1 - sl.fixed_d1 * sl.per_v2_d2) / (p1 * p1),
            dds: f64::NAN,
        }
    }

    /// [`Model::load_point`] with d²s/dθ² = −(ψ′P′ − 2ψP″)/P′³, where
    /// ψ = F″P′ − F′P″ and ψ′ = F‴P′ − F′P‴.
    pub(crate) fn load_point3(&self, theta: f64) -> LoadPoint {
        if self.scene.has(Effect::Stability) {
            count(Effect::Stability, 1);
        }
        let t = self.split_at(Dual3_64::from_re(theta).derivative());
        let (f1, f2, f3) = (t.fixed.v1, t.fixed.v2, t.fixed.v3);
        let (p1, p2, p3) = (t.per_v2.v1, t.per_v2.v2, t.per_v2.v3);
        let psi = f2 * p1 - f1 * p2;
        let dpsi = f3 * p1 - f1 * p3;
        LoadPoint {
            theta,
            s: -f1 / p1,
            ds: -psi / (p1 * p1),
            dds: -(dpsi * p1 - 2.0 * psi * p2) / (p1 * p1 * p1),
        }
    }

    /// Whether the march looks for fold pairs inside a step (third
    /// derivatives at every march point): in every scene but the SI's own,
    /// whose numbers are frozen to what the tool has always printed
    /// (tests/golden). Without it a fold pair narrower than one march step
    /// can be stepped over.
    fn careful(&self) -> bool {
        self.scene != crate::model::Scene::SI
    }

    /// Whether [`Model::theta_max`] is an effect's bound (a locking
    /// stretch) rather than the kinematic guard.
    fn bound_is_locking(&self) -> bool {
        self.theta_max_bound().1 == ThetaBound::Locking
    }

    /// Why the branch has no start when there is no rest state: the
    /// search ran into a bound of the θ range, or nothing restores θ = 0.
    fn no_rest_end(&self) -> BranchEnd {
        match self.rest_at_bound() {
            Some(r) => BranchEnd::RestAtBound(r),
            None => BranchEnd::Unrestrained,
        }
    }

    /// Marches from the rest state until s ≥ `target` or the branch ends.
    fn march(&self, target: f64, opts: &solver::Options, cost: &mut Cost) -> March {
        self.march_recording(target, opts, cost, None)
    }

    /// [`Model::march`], pushing every accepted point to `trail`.
    pub(crate) fn march_recording(
        &self,
        target: f64,
        opts: &solver::Options,
        cost: &mut Cost,
        mut trail: Option<&mut Vec<LoadPoint>>,
    ) -> March {
        let theta_max = self.theta_max();
        let theta0 = self.rest_theta();
        if !theta0.is_finite() {
            return March::End(self.no_rest_end());
        }
        // Natural angle scale: θ at which λ1 = 2.
        let theta_ref = theta_at_stretch(&self.design.geometry, 2.0);
        let mut a = self.load_point(theta0, cost);
        a.s = 0.0; // the rest state is at V = 0 exactly; avoid −0/x noise.
        if let Some(t) = trail.as_deref_mut() {
            t.push(a);
        }
        // First step: half the linear estimate θ ≈ s/s'(0), kept within
        // [1e-9, 0.05]·θ_ref so neither tiny nor huge V wastes steps.
        let mut h = if a.ds > 0.0 && target.is_finite() {
            (0.5 * target / a.ds).clamp(1e-9 * theta_ref, 0.05 * theta_ref)
        } else {
            1e-3 * theta_ref
        };
        let h_min = 1e-12 * theta_ref;
        loop {
            let b = self.load_point((a.theta + h).min(theta_max), cost);
            let rising = b.ds > 0.0 && b.s > a.s && b.s.is_finite();
            if !rising {
                if a.theta == theta0 && a.ds <= 0.0 && b.s <= 0.0 {
                    return March::End(BranchEnd::Unrestrained);
                }
                if h > h_min && b.ds > 0.0 && a.theta > theta0 {
                    // s fell but both slopes are positive: a dip inside; refine.
                    h *= 0.5;
                    continue;
                }
                let (end, fold) = self.locate_fold(a, b, opts, cost);
                if target < fold.s && fold.theta > a.theta {
                    // The target lies between the last sample and the fold.
                    return March::Bracket { lo: a, hi: fold };
                }
                return March::End(end);
            }
            if h > h_min && (may_dip(&a, &b) || ds_may_change_sign(&a, &b)) {
                h *= 0.5;
                continue;
            }
            if let Some(t) = trail.as_deref_mut() {
                t.push(b);
            }
            if target <= b.s {
                return March::Bracket { lo: a, hi: b };
            }
            if b.theta >= theta_max {
                let (theta_rad, v_kv) = (b.theta, b.s.sqrt() * 1e-3);
                return March::End(if self.bound_is_locking() {
                    BranchEnd::Locking { theta_rad, v_kv }
                } else {
                    BranchEnd::StretchLimit { theta_rad, v_kv }
                });
            }
            a = b;
            h = 0.25 * (a.theta - theta0);
        }
    }

    /// Pins the fold between `a` (s rising) and `b` (s not rising) by
    /// solving ψ = F''P' − F'P'' = 0 (ψ < 0 while s rises).
    pub(crate) fn locate_fold(
        &self,
        a: LoadPoint,
        b: LoadPoint,
        opts: &solver::Options,
        cost: &mut Cost,
    ) -> (BranchEnd, LoadPoint) {
        let psi = |theta: f64| -> Probe {
            let t = self.split_at(Dual3_64::from_re(theta).derivative());
            let (f1, f2, f3) = (t.fixed.v1, t.fixed.v2, t.fixed.v3);
            let (p1, p2, p3) = (t.per_v2.v1, t.per_v2.v2, t.per_v2.v3);
            Probe {
                f: f2 * p1 - f1 * p2,
                df: f3 * p1 - f1 * p3,
                scale: (f2 * p1).abs() + (f1 * p2).abs(),
                u: f64::NAN,
            }
        };
        let theta = if a.theta == self.rest_theta() && a.ds <= 0.0 {
            a.theta
        } else {
            // Start at the zero of the secant through the two ds values.
            let x0 = a.theta + (b.theta - a.theta) * (a.ds / (a.ds - b.ds)).clamp(0.0, 1.0);
            let r = find_root(psi, a.theta, b.theta, x0, opts);
            cost.iterations += r.iterations;
            cost.evaluations += r.evaluations;
            r.x
        };
        let mut at = self.load_point(theta, cost);
        // The fold voltage is the largest s on the branch: guard against a
        // rounding-level dip of the located point below the last rising one.
        at.s = at.s.max(a.s).max(0.0);
        let end = BranchEnd::Fold {
            theta_rad: theta,
            v_kv: at.s.sqrt() * 1e-3,
        };
        (end, at)
    }

    /// The end of the branch from the rest state (marches all the way).
    pub fn branch_end(&self, opts: &solver::Options) -> BranchEnd {
        if !self.has_load() {
            return BranchEnd::NoLoad;
        }
        let mut cost = Cost::default();
        match self.march(f64::INFINITY, opts, &mut cost) {
            March::End(e) => e,
            March::Bracket { .. } => unreachable!("an infinite target cannot be bracketed"),
        }
    }

    /// The equilibrium at voltage `v_kv` (kV), from a cold start.
    pub fn solve(&self, v_kv: f64, opts: &solver::Options) -> Solution {
        let v = v_kv * 1e3;
        let s = v * v;
        let mut cost = Cost::default();
        if !self.has_load() || s == 0.0 {
            return self.at_rest(v, &mut cost);
        }
        match self.march(s, opts, &mut cost) {
            March::End(end) => Solution::NoEquilibrium {
                end,
                iterations: cost.iterations,
                evaluations: cost.evaluations,
            },
            March::Bracket { lo, hi } => {
                let x0 = lo.theta + (hi.theta - lo.theta) * (s - lo.s) / (hi.s - lo.s);
                self.root_in(v, lo.theta, hi.theta, x0, opts, cost).0
            }
        }
    }

    /// θ = 0: the equilibrium when V = 0 or nothing depends on V. Stable
    /// only if the energy curves up there.
    fn at_rest(&self, v: f64, cost: &mut Cost) -> Solution {
        let theta0 = self.rest_theta();
        if !theta0.is_finite() {
            return Solution::NoEquilibrium {
                end: self.no_rest_end(),
                iterations: cost.iterations,
                evaluations: cost.evaluations,
            };
        }
        cost.evaluations += 1;
        let sl = self.slope(theta0);
        if sl.d2(v * v) > 0.0 {
            Solution::Ok(self.state(v, theta0, &sl, *cost, self.rest_stop()))
        } else {
            Solution::NoEquilibrium {
                end: BranchEnd::Unrestrained,
                iterations: cost.iterations,
                evaluations: cost.evaluations,
            }
        }
    }

    /// Solves dU/dθ = 0 at voltage `v` in [lo, hi], where dU/dθ < 0 at lo
    /// and > 0 at hi.
    pub(crate) fn root_in(
        &self,
        v: f64,
        lo: f64,
        hi: f64,
        x0: f64,
        opts: &solver::Options,
        cost: Cost,
    ) -> (Solution, Option<Slope>) {
        self.root_in_filled(v, lo, hi, x0, opts, cost, Fill::All)
    }

    /// [`Model::root_in`], the state filled as `fill` says.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn root_in_filled(
        &self,
        v: f64,
        lo: f64,
        hi: f64,
        x0: f64,
        opts: &solver::Options,
        mut cost: Cost,
        fill: Fill,
    ) -> (Solution, Option<Slope>) {
        let s = v * v;
        let mut last = None;
        let r = find_root(
            |theta| {
                let sl = self.slope(theta);
                last = Some((theta, sl));
                Probe {
                    f: sl.d1(s),
                    df: sl.d2(s),
                    scale: sl.scale(s),
                    u: sl.u(s),
                }
            },
            lo,
            hi,
            x0,
            opts,
        );
        cost.iterations += r.iterations;
        cost.evaluations += r.evaluations;
        let sl = match last {
            Some((t, sl)) if t == r.x => sl,
            _ => self.slope(r.x),
        };
        // Written so that a NaN curvature also counts as not stable.
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        let unstable = !(sl.d2(s) > 0.0);
        if unstable {
            // Within rounding of the fold: not a stable point.
            let sol = Solution::NoEquilibrium {
                end: BranchEnd::Fold {
                    theta_rad: r.x,
                    v_kv: v * 1e-3,
                },
                iterations: cost.iterations,
                evaluations: cost.evaluations,
            };
            return (sol, None);
        }
        (
            Solution::Ok(self.state_filled(v, r.x, &sl, cost, r.stop, fill)),
            Some(sl),
        )
    }

    /// Assembles the reported state at θ.
    pub(crate) fn state(
        &self,
        v: f64,
        theta: f64,
        sl: &Slope,
        cost: Cost,
        stop: solver::Stop,
    ) -> State {
        self.state_filled(v, theta, sl, cost, stop, Fill::All)
    }

    /// The tip (x, y, displacement; m) and the capacitance (F) at θ.
    /// Not inlined: inlined, LLVM hoisted the sines (intrinsics, free to
    /// speculate) out of [`Fill::All`]'s branch of [`Model::state_filled`].
    #[inline(never)]
    fn tip_and_capacitance(&self, theta: f64, k: &Kinematics<f64>) -> (f64, f64, f64, f64) {
        let (x, y, d) = tip(&self.design.geometry, theta);
        (x, y, d, crate::model::effects::capacitance(&self.design, k))
    }

    /// [`Model::state`], the fields filled as `fill` says (the same bits
    /// in every field filled).
    #[inline]
    pub(crate) fn state_filled(
        &self,
        v: f64,
        theta: f64,
        sl: &Slope,
        cost: Cost,
        stop: solver::Stop,
        fill: Fill,
    ) -> State {
        let s = v * v;
        let ev = self.evaluate(theta);
        let g = &self.design.geometry;
        let k = ev.kinematics;
        let mut energies = [None; N_EFFECTS];
        let mut checks = [None; N_EFFECTS];
        for e in self.scene.effects() {
            energies[e as usize] = ev.term(e, s);
            checks[e as usize] = e.check(&self.design, &self.design.effects, &k, v);
        }
        let (tip_x, tip_y, tip_d, capacitance) = match fill {
            Fill::All => self.tip_and_capacitance(theta, &k),
            Fill::Row => (f64::NAN, f64::NAN, f64::NAN, f64::NAN),
        };
        State {
            v_kv: v * 1e-3,
            theta_rad: theta,
            theta_deg: theta.to_degrees(),
            coiled: theta.abs() > std::f64::consts::TAU,
            lambda1: k.lambda1,
            l_m: k.l,
            curvature_per_m: theta / g.l_opp,
            radius_m: (theta != 0.0).then(|| g.l_opp / theta.abs()),
            tip_x_m: tip_x,
            tip_y_m: tip_y,
            tip_displacement_m: tip_d,
            energies,
            u_total_j: ev.total(s),
            checks,
            capacitance_f: capacitance,
            field_v_per_m: v * k.lambda1 / g.h_a0,
            residual: sl.d1(s),
            residual_scale: sl.scale(s),
            stiffness: sl.d2(s),
            iterations: cost.iterations,
            evaluations: cost.evaluations,
            stop,
        }
    }
}

/// Which fields of a [`State`] a solve fills.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fill {
    /// Every field: what a solve reports.
    All,
    /// What a sweep's CSV row prints ([`crate::export::sweep_row`]: V, θ,
    /// λ1, the energies, the field, the checks) and what continuation
    /// needs (θ, the stiffness); the tip position and displacement and
    /// the capacitance are NaN. Their sines and `hypot` were ~9 % of a
    /// `dea sweep` row, which never prints them.
    Row,
}

/// Fritsch–Carlson test: the cubic Hermite through (a, b) with these end
/// slopes is monotone if α² + β² ≤ 9, α, β the end slopes over the secant
/// slope. Otherwise the step might hide a dip in s and is refined.
pub(crate) fn may_dip(a: &LoadPoint, b: &LoadPoint) -> bool {
    let secant = (b.s - a.s) / (b.theta - a.theta);
    let alpha = a.ds / secant;
    let beta = b.ds / secant;
    alpha * alpha + beta * beta > 9.0
}

/// Whether the cubic Hermite model of ds/dθ over the step (from ds and
/// d²s/dθ² at both ends) changes sign inside although both ends have the
/// same sign: a fold pair narrower than the step. Only in a careful march
/// (dds known); otherwise false.
pub(crate) fn ds_may_change_sign(a: &LoadPoint, b: &LoadPoint) -> bool {
    let sign = a.ds.signum();
    if !(a.dds.is_finite() && b.dds.is_finite()) || a.ds == 0.0 || b.ds.signum() != sign {
        return false;
    }
    let h = b.theta - a.theta;
    let (g0, g1, m0, m1) = (a.ds, b.ds, a.dds * h, b.dds * h);
    // p(t) = (2t³−3t²+1)g0 + (t³−2t²+t)m0 + (−2t³+3t²)g1 + (t³−t²)m1.
    let c3 = 2.0 * g0 + m0 - 2.0 * g1 + m1;
    let c2 = -3.0 * g0 - 2.0 * m0 + 3.0 * g1 - m1;
    let c1 = m0;
    let p = |t: f64| ((c3 * t + c2) * t + c1) * t + g0;
    // Interior critical points: p′(t) = 3c3 t² + 2c2 t + c1 = 0.
    let (qa, qb, qc) = (3.0 * c3, 2.0 * c2, c1);
    let mut roots = [f64::NAN; 2];
    if qa == 0.0 {
        if qb != 0.0 {
            roots[0] = -qc / qb;
        }
    } else {
        let disc = qb * qb - 4.0 * qa * qc;
        if disc >= 0.0 {
            let r = disc.sqrt();
            roots = [(-qb - r) / (2.0 * qa), (-qb + r) / (2.0 * qa)];
        }
    }
    roots
        .iter()
        .any(|&t| t > 0.0 && t < 1.0 && sign * p(t) <= 0.0)
}

/// A voltage sweep following the branch by continuation.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// The scene it was solved in (its columns).
    pub scene: crate::model::Scene,
    /// One entry per voltage; None past the end of the branch.
    pub points: Vec<(f64, Option<State>)>,
    /// Where the branch ends.
    pub end: BranchEnd,
    pub iterations: u32,
    pub evaluations: u32,
}

/// States closing in on the end of the branch, for drawing its steep last
/// rise θ ≈ θ_f − c√(V_f − V) instead of cutting it at the last grid point.
#[derive(Clone, Debug, PartialEq)]
pub struct Approach {
    /// (V kV, state), in increasing V.
    pub states: Vec<(f64, State)>,
    pub iterations: u32,
    pub evaluations: u32,
}

impl Model {
    /// Up to `n` states at V_k = V_end − (V_end − V_last)·2^−k after the last
    /// solved point of `sweep`, each warm-started from the one before (a
    /// bracket between it and the end, tangent predictor): a few
    /// evaluations each. Empty unless the branch ends at a fold or bound.
    pub fn approach_end(&self, sweep: &Sweep, n: u32, opts: &solver::Options) -> Approach {
        let mut out = Approach {
            states: Vec::new(),
            iterations: 0,
            evaluations: 0,
        };
        let (v_end, theta_end) = match sweep.end {
            BranchEnd::Fold { theta_rad, v_kv } | BranchEnd::StretchLimit { theta_rad, v_kv } => {
                (v_kv, theta_rad)
            }
            _ => return out,
        };
        let Some((v_last, Some(last))) = sweep.points.iter().rev().find(|p| p.1.is_some()) else {
            return out;
        };
        let (v_last, mut theta, mut s_prev) = (*v_last, last.theta_rad, (v_last * 1e3).powi(2));
        let sl = self.slope(theta);
        out.evaluations += 1;
        let mut dtds = -sl.per_v2_d1 / last.stiffness;
        let gap = v_end - v_last;
        for k in 1..=n as i32 {
            let v_kv = v_end - gap * 0.5f64.powi(k);
            if v_kv <= v_last || theta >= theta_end {
                continue;
            }
            let s = (v_kv * 1e3).powi(2);
            let x0 = theta + dtds * (s - s_prev);
            let (sol, slope) =
                self.root_in(v_kv * 1e3, theta, theta_end, x0, opts, Cost::default());
            match (sol, slope) {
                (Solution::Ok(st), Some(sl)) if st.theta_rad <= theta_end => {
                    out.iterations += st.iterations;
                    out.evaluations += st.evaluations;
                    theta = st.theta_rad;
                    s_prev = s;
                    dtds = -sl.per_v2_d1 / st.stiffness;
                    out.states.push((v_kv, st));
                }
                _ => break,
            }
        }
        out
    }
}
