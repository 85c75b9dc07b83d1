//! Design optimisation: maximise θ at the design's
//! limit voltage over chosen parameters within their valid ranges.
//!
//! **Objective.** θ at V_use = min(V_lim, cap), where V_lim =
//! min(V_breakdown, V_pull-in) from [`Model::limits`](crate::model::Model::limits) (so the scene must
//! have `breakdown`; [`scene_for`] takes `limits` otherwise). Uncapped (or
//! cap ≥ V_lim) it is [`Limits::limit_theta`](crate::analysis::Limits::limit_theta); with the cap below the limit
//! it is the equilibrium at the cap ([`Model::solve`](crate::model::Model::solve)).
//!
//! **Why finite differences, not [`super::sensitivity`].** The
//! implicit-function sensitivities there give dθ/dp at a *fixed* V. Here V
//! itself moves with p (V_lim(p) is a breakdown root or a fold), so
//! dθ*/dp = ∂θ/∂p + ∂θ/∂V · dV_lim/dp, and dV_lim/dp needs the limit
//! search differentiated too. Central differences of the whole objective
//! in y = ln p, g_i ≈ (f(y + h e_i) − f(y − h e_i)) / 2h with h = 1e-4,
//! include all of it. The objective is smooth where the limiting mechanism
//! does not switch (breakdown ↔ pull-in ↔ cap); at a switch it has a kink
//! and the optimum may sit on it (then the status is `stalled` and the
//! projected gradient is reported as it is).
//!
//! **Box.** Each key moves in [lo, hi], its valid range ([`ParamSpec`]
//! min/max) inset by 1e-3 relative (lo = min·(1 + 1e-3), or 1e-3 of the
//! slider's upper end for min = 0; hi = max·(1 − 1e-3)), so that the
//! difference steps (1e-4 relative) stay valid even at a bound. Keys must
//! be positive (ln p): negative-range keys (`c2`, `c3`) and `V` (the load,
//! which the objective sets) are refused.
//!
//! **Iteration.** Projected gradient ascent in y with Armijo backtracking:
//! y⁺ = P(y + t g), accepted when f(y⁺) ≥ f(y) + 1e-4 · g·(y⁺ − y), t
//! halved otherwise (up to 50 times), doubled after a step accepted at the
//! first try. A trial whose objective does not exist (no equilibrium at
//! the cap, no limit) is rejected like a decrease. It stops when the
//! projected gradient (g_i zeroed where it points out of the box at a
//! bound) has |g|_∞ ≤ `g_tol` · θ (status `ok`), when backtracking fails
//! or the step moves no coordinate by more than 1e-12 (`stalled`), or at
//! `max_iter` (`max_iterations`).
//!
//! **In pieces.** [`Optimizer`] does one objective evaluation per
//! [`Optimizer::step`]; [`optimize`] runs it to the end (the same
//! evaluations in the same order, the same bits: tests/steppers.rs).

use crate::analysis::equilibrium::Solution;
use crate::analysis::limits::LimitedBy;
use crate::model::params::{spec, ParamSpec, Params};
use crate::model::scene::Scene;
use crate::model::Effect;
use crate::numerics::{boxed, solver};

/// What sets the voltage the objective is taken at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limiter {
    Breakdown,
    PullIn,
    /// The supply cap, below the design's limit.
    Cap,
}

impl Limiter {
    pub fn key(self) -> &'static str {
        match self {
            Limiter::Breakdown => "breakdown",
            Limiter::PullIn => "pull_in",
            Limiter::Cap => "cap",
        }
    }
}

/// One objective evaluation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Objective {
    /// θ at the voltage used, rad.
    pub theta_rad: f64,
    /// The design's limit voltage min(V_breakdown, V_pull-in), kV.
    pub limit_kv: f64,
    /// The voltage θ is taken at, min(limit, cap), kV.
    pub v_kv: f64,
    pub by: Limiter,
}

/// The scene the optimiser uses: the query's if it has `breakdown`,
/// `limits` otherwise.
pub fn scene_for(scene: Scene) -> Scene {
    if scene.has(Effect::Breakdown) {
        scene
    } else {
        Scene::LIMITS
    }
}

/// θ at the limit voltage (capped at `cap_kv`) of design `p` in `scene`;
/// None if the design is invalid, has no limit and no cap, or no
/// equilibrium at the voltage used.
pub fn objective(
    p: &Params,
    scene: Scene,
    cap_kv: Option<f64>,
    opts: &solver::Options,
) -> Option<Objective> {
    let m = p.model(scene).ok()?;
    // Stability adds only the hysteresis loop, which the objective does
    // not use (pull-in is the branch end, found anyway): leave it out.
    let mut lean = scene;
    if !Effect::Stability.has_energy() {
        lean.set(Effect::Stability, false);
    }
    let m = if lean != scene {
        p.model(lean).ok()?
    } else {
        m
    };
    let l = m.limits(opts);
    let lim = l.limit();
    let (limit_kv, by) = match lim {
        Some((v, b)) => (
            v,
            match b {
                LimitedBy::Breakdown => Limiter::Breakdown,
                LimitedBy::PullIn => Limiter::PullIn,
            },
        ),
        None => (f64::INFINITY, Limiter::Cap),
    };
    match cap_kv {
        Some(c) if c < limit_kv => match m.solve(c, opts) {
            Solution::Ok(st) => Some(Objective {
                theta_rad: st.theta_rad,
                limit_kv,
                v_kv: c,
                by: Limiter::Cap,
            }),
            _ => None,
        },
        _ if lim.is_none() => None,
        _ => {
            let theta = match l.limit_theta() {
                Some(t) => t,
                // Just below the limit, where the state exists.
                None => m.solve(limit_kv * (1.0 - 1e-9), opts).state()?.theta_rad,
            };
            Some(Objective {
                theta_rad: theta,
                limit_kv,
                v_kv: limit_kv,
                by,
            })
        }
    }
}

/// Settings of [`optimize`].
#[derive(Clone, Copy, Debug)]
pub struct OptimizeOptions {
    pub max_iter: u32,
    /// Stop when |projected ∂θ/∂ln p|_∞ ≤ g_tol · θ.
    pub g_tol: f64,
    /// Central-difference step in ln p.
    pub fd_h: f64,
    /// Relative inset of the box from the valid range.
    pub inset: f64,
}

impl Default for OptimizeOptions {
    fn default() -> Self {
        OptimizeOptions {
            max_iter: 500,
            g_tol: 1e-6,
            fd_h: 1e-4,
            inset: 1e-3,
        }
    }
}

/// How the iteration ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OptStatus {
    /// Projected gradient below tolerance.
    Ok,
    /// No ascent step found any more (noise floor or a kink).
    Stalled,
    MaxIterations,
}

impl OptStatus {
    pub fn key(self) -> &'static str {
        match self {
            OptStatus::Ok => "ok",
            OptStatus::Stalled => "stalled",
            OptStatus::MaxIterations => "max_iterations",
        }
    }
}

/// Which bound of the box a coordinate ends on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bound {
    Lower,
    Upper,
}

impl Bound {
    pub fn key(self) -> &'static str {
        match self {
            Bound::Lower => "lower",
            Bound::Upper => "upper",
        }
    }
}

/// Why an optimisation could not run; names the key at fault.
#[derive(Clone, Debug, PartialEq)]
pub struct OptError {
    pub key: String,
    pub message: String,
}

impl std::fmt::Display for OptError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for OptError {}

fn err(key: &str, message: String) -> OptError {
    OptError {
        key: key.into(),
        message,
    }
}

/// A finished optimisation. Vectors follow the order of the keys.
#[derive(Clone, Debug)]
pub struct Optimum {
    pub status: OptStatus,
    pub keys: Vec<&'static str>,
    pub values: Vec<f64>,
    /// The box, in the parameters' units.
    pub lower: Vec<f64>,
    pub upper: Vec<f64>,
    /// The start design with the optimum set.
    pub params: Params,
    pub objective: Objective,
    /// The start's objective.
    pub start: Objective,
    /// ∂θ/∂ln p (rad) at the optimum, and its projection on the box.
    pub gradient: Vec<f64>,
    pub projected_gradient: Vec<f64>,
    pub at_bound: Vec<Option<Bound>>,
    /// Accepted steps.
    pub iterations: u32,
    /// Objective evaluations.
    pub evaluations: u64,
    /// (values, θ rad) after each accepted step, the start first.
    pub path: Vec<(Vec<f64>, f64)>,
}

/// The box [lo, hi] of a key, inset from its valid range.
pub fn bounds(sp: &ParamSpec, inset: f64) -> (f64, f64) {
    let lo = if sp.min > 0.0 {
        sp.min * (1.0 + inset)
    } else {
        inset * sp.slider_max.max(sp.step)
    };
    (lo, sp.max * (1.0 - inset))
}

/// Checks the keys: numeric, positive range, not V, used, not twice.
pub fn check_keys(start: &Params, keys: &[&str]) -> Result<Vec<&'static ParamSpec>, OptError> {
    if keys.is_empty() {
        return Err(err("vary", "no parameter to vary".into()));
    }
    let mut specs: Vec<&'static ParamSpec> = Vec::new();
    for (i, &key) in keys.iter().enumerate() {
        let sp = spec(key).ok_or_else(|| {
            err(
                key,
                format!("{key} is not a numeric parameter (see `dea params`)"),
            )
        })?;
        if key == "V" {
            return Err(err(
                key,
                "V is not a design parameter: the optimum is taken at the limit voltage".into(),
            ));
        }
        if sp.min < 0.0 {
            return Err(err(
                key,
                format!("{key} can be negative: only positive parameters are varied (in ln p)"),
            ));
        }
        if keys[..i].contains(&key) {
            return Err(err(key, format!("{key} is listed twice")));
        }
        if !start.uses(sp) {
            let (c, _) = sp.when.expect("unused means conditional");
            return Err(err(
                key,
                format!(
                    "{key} cannot be varied: it is not used with {c}={}",
                    start.choice(c).unwrap_or("?")
                ),
            ));
        }
        specs.push(sp);
    }
    Ok(specs)
}

/// The working problem: keys, box, start (in ln p).
#[derive(Clone, Debug)]
struct Problem {
    start: Params,
    scene: Scene,
    cap_kv: Option<f64>,
    opts: solver::Options,
    specs: Vec<&'static ParamSpec>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    ylo: Vec<f64>,
    yhi: Vec<f64>,
    evals: u64,
}

impl Problem {
    fn project(&self, y: &mut [f64]) {
        boxed::project(y, &self.ylo, &self.yhi);
    }

    /// The objective at y (and the design there).
    fn eval(&mut self, y: &[f64]) -> (Option<Objective>, Params) {
        let mut p = self.start;
        for (i, (sp, &yi)) in self.specs.iter().zip(y).enumerate() {
            // At a bound, the bound itself (exp ∘ ln is not the identity).
            let x = if yi <= self.ylo[i] {
                self.lo[i]
            } else if yi >= self.yhi[i] {
                self.hi[i]
            } else {
                yi.exp()
            };
            sp.put(&mut p, x);
        }
        self.evals += 1;
        (objective(&p, self.scene, self.cap_kv, &self.opts), p)
    }

    fn projected(&self, y: &[f64], g: &[f64]) -> Vec<f64> {
        boxed::projected_gradient(y, g, &self.ylo, &self.yhi)
    }

    fn values(&self, p: &Params) -> Vec<f64> {
        self.specs.iter().map(|s| s.value(p)).collect()
    }
}

/// What the Optimizer evaluates next.
#[derive(Clone, Debug)]
enum Phase {
    /// The start.
    Start,
    /// ∂θ/∂y_i by central differences: f(y + h e_i) (`plus` None), then
    /// f(y − h e_i).
    Gradient {
        i: usize,
        plus: Option<Option<Objective>>,
        g: Vec<f64>,
    },
    /// Backtracking along the gradient: the `tries`-th trial.
    Line {
        tries: u32,
    },
    Done,
}

/// Where a running optimisation is, for a progress display.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OptProgress {
    pub iterations: u32,
    pub evaluations: u64,
    /// θ at the current point, rad (NaN before the start's).
    pub theta_rad: f64,
}

/// The projected-gradient ascent of [`optimize`], one objective
/// evaluation per [`Optimizer::step`] (one limit search: a march and a
/// breakdown root, ~0.1 ms), so a page can yield between evaluations.
/// [`optimize`] is this run to the end: the same evaluations in the same
/// order, the same bits.
#[derive(Clone, Debug)]
pub struct Optimizer {
    pb: Problem,
    oo: OptimizeOptions,
    y: Vec<f64>,
    p: Params,
    first: Option<Objective>,
    cur: Option<Objective>,
    g: Vec<f64>,
    t: f64,
    iterations: u32,
    path: Vec<(Vec<f64>, f64)>,
    phase: Phase,
    result: Option<Result<Optimum, OptError>>,
}

impl Optimizer {
    /// Checks the inputs and sets up the optimisation; nothing is
    /// evaluated yet. Errors name the key (or `cap`, or the design).
    pub fn new(
        start: &Params,
        scene: Scene,
        keys: &[&str],
        cap_kv: Option<f64>,
        opts: &solver::Options,
        oo: &OptimizeOptions,
    ) -> Result<Optimizer, OptError> {
        if let Some(c) = cap_kv {
            if !(c.is_finite() && c > 0.0) {
                return Err(err("cap", format!("cap = {c}: must be > 0 kV")));
            }
        }
        let specs = check_keys(start, keys)?;
        start
            .validate()
            .map_err(|e| err(&e.key, format!("start design: {e}")))?;
        let scene = scene_for(scene);
        let (lo, hi): (Vec<f64>, Vec<f64>) = specs.iter().map(|s| bounds(s, oo.inset)).unzip();
        let (ylo, yhi): (Vec<f64>, Vec<f64>) =
            lo.iter().zip(&hi).map(|(a, b)| (a.ln(), b.ln())).unzip();
        let pb = Problem {
            start: *start,
            scene,
            cap_kv,
            opts: *opts,
            specs,
            lo,
            hi,
            ylo,
            yhi,
            evals: 0,
        };
        let mut y: Vec<f64> = pb
            .specs
            .iter()
            .map(|s| s.value(start).max(f64::MIN_POSITIVE).ln())
            .collect();
        pb.project(&mut y);
        Ok(Optimizer {
            pb,
            oo: *oo,
            y,
            p: *start,
            first: None,
            cur: None,
            g: Vec::new(),
            t: 1.0,
            iterations: 0,
            path: Vec::new(),
            phase: Phase::Start,
            result: None,
        })
    }

    /// Narrows the box to `ranges` (one (from, to) a key, in the keys'
    /// order and units), as the page's map does: the optimum is then
    /// searched within the map's ranges, and the start is moved into them
    /// (projected) if it lies outside. Call before the first step. Errors
    /// name the key whose range does not meet its valid box.
    pub fn within(mut self, ranges: &[(f64, f64)]) -> Result<Optimizer, OptError> {
        let pb = &mut self.pb;
        if ranges.len() != pb.specs.len() {
            return Err(err(
                "vary",
                format!("{} ranges for {} keys", ranges.len(), pb.specs.len()),
            ));
        }
        for (i, &(from, to)) in ranges.iter().enumerate() {
            let key = pb.specs[i].key;
            let (lo, hi) = (pb.lo[i].max(from), pb.hi[i].min(to));
            if !(lo < hi && lo > 0.0 && hi.is_finite()) {
                return Err(err(
                    key,
                    format!(
                        "{key}: the range {from}…{to} leaves nothing to vary within {}…{}",
                        pb.lo[i], pb.hi[i]
                    ),
                ));
            }
            pb.lo[i] = lo;
            pb.hi[i] = hi;
            pb.ylo[i] = lo.ln();
            pb.yhi[i] = hi.ln();
        }
        let mut y = std::mem::take(&mut self.y);
        self.pb.project(&mut y);
        self.y = y;
        Ok(self)
    }

    fn cur(&self) -> Objective {
        self.cur.expect("the start was evaluated")
    }

    /// The loop's head, at a new gradient: the end, or the first trial.
    fn head(&mut self) -> Phase {
        let pg = self.pb.projected(&self.y, &self.g);
        let pgmax = pg.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        if pgmax <= self.oo.g_tol * self.cur().theta_rad.abs().max(1e-300) {
            return self.finish(OptStatus::Ok);
        }
        if self.iterations >= self.oo.max_iter {
            return self.finish(OptStatus::MaxIterations);
        }
        Phase::Line { tries: 0 }
    }

    /// The trial point at step t, or None if it does not move.
    fn trial(&self) -> Option<(Vec<f64>, f64)> {
        boxed::projected_step(&self.y, &self.g, self.t, &self.pb.ylo, &self.pb.yhi)
    }

    fn finish(&mut self, status: OptStatus) -> Phase {
        let (y, pb) = (&self.y, &self.pb);
        let k = y.len();
        let pg = pb.projected(y, &self.g);
        let at_bound = (0..k)
            .map(|i| {
                if y[i] <= pb.ylo[i] {
                    Some(Bound::Lower)
                } else if y[i] >= pb.yhi[i] {
                    Some(Bound::Upper)
                } else {
                    None
                }
            })
            .collect();
        self.result = Some(Ok(Optimum {
            status,
            keys: pb.specs.iter().map(|s| s.key).collect(),
            values: pb.values(&self.p),
            lower: pb.lo.clone(),
            upper: pb.hi.clone(),
            params: self.p,
            objective: self.cur(),
            start: self.first.expect("the start was evaluated"),
            gradient: std::mem::take(&mut self.g),
            projected_gradient: pg,
            at_bound,
            iterations: self.iterations,
            evaluations: pb.evals,
            path: std::mem::take(&mut self.path),
        }));
        Phase::Done
    }

    /// The gradient at y, from coordinate 0.
    fn gradient(&self) -> Phase {
        Phase::Gradient {
            i: 0,
            plus: None,
            g: Vec::with_capacity(self.y.len()),
        }
    }

    /// One objective evaluation (and the bookkeeping it completes); false
    /// once the optimisation has ended ([`Optimizer::take_result`]).
    pub fn step(&mut self) -> bool {
        let phase = std::mem::replace(&mut self.phase, Phase::Done);
        let h = self.oo.fd_h;
        self.phase = match phase {
            Phase::Done => return false,
            Phase::Start => {
                let y = self.y.clone();
                let (f0, p) = self.pb.eval(&y);
                self.p = p;
                match f0 {
                    None => {
                        self.result = Some(Err(err(
                            "design",
                            "the start design has no θ at its limit voltage (no limit and no cap, or no equilibrium at the cap)"
                                .into(),
                        )));
                        Phase::Done
                    }
                    Some(f) => {
                        self.first = Some(f);
                        self.cur = Some(f);
                        self.path = vec![(self.pb.values(&self.p), f.theta_rad)];
                        self.gradient()
                    }
                }
            }
            Phase::Gradient { i, plus, mut g } => {
                let mut a = self.y.clone();
                a[i] += if plus.is_none() { h } else { -h };
                let f = self.pb.eval(&a).0;
                match plus {
                    None => Phase::Gradient {
                        i,
                        plus: Some(f),
                        g,
                    },
                    Some(fa) => {
                        g.push(match (fa, f) {
                            (Some(fa), Some(fb)) => (fa.theta_rad - fb.theta_rad) / (2.0 * h),
                            _ => 0.0,
                        });
                        if i + 1 < self.y.len() {
                            Phase::Gradient {
                                i: i + 1,
                                plus: None,
                                g,
                            }
                        } else {
                            self.g = g;
                            if self.iterations == 0 && self.path.len() == 1 {
                                // First step: move ln p by at most 0.2.
                                let gmax = self.g.iter().fold(0.0f64, |a, b| a.max(b.abs()));
                                self.t = if gmax > 0.0 { 0.2 / gmax } else { 1.0 };
                            }
                            self.head()
                        }
                    }
                }
            }
            Phase::Line { tries } => match self.trial() {
                None => self.finish(OptStatus::Stalled),
                Some((yn, dec)) => {
                    let (fnew, pn) = self.pb.eval(&yn);
                    let ok = fnew.filter(|f| f.theta_rad >= self.cur().theta_rad + 1e-4 * dec);
                    match ok {
                        Some(f) => {
                            if tries == 0 {
                                self.t *= 2.0;
                            }
                            self.y = yn;
                            self.cur = Some(f);
                            self.p = pn;
                            self.iterations += 1;
                            self.path.push((self.pb.values(&self.p), f.theta_rad));
                            self.gradient()
                        }
                        None => {
                            self.t *= 0.5;
                            if tries + 1 < 50 {
                                Phase::Line { tries: tries + 1 }
                            } else {
                                self.finish(OptStatus::Stalled)
                            }
                        }
                    }
                }
            },
        };
        !matches!(self.phase, Phase::Done)
    }

    /// Where the optimisation is.
    pub fn progress(&self) -> OptProgress {
        OptProgress {
            iterations: self.iterations,
            evaluations: self.pb.evals,
            theta_rad: self.cur.map_or(f64::NAN, |c| c.theta_rad),
        }
    }

    /// (values, θ rad) after each accepted step so far, the start first.
    pub fn path(&self) -> &[(Vec<f64>, f64)] {
        &self.path
    }

    /// The result once [`Optimizer::step`] has returned false (None
    /// before, and after it was taken).
    pub fn take_result(&mut self) -> Option<Result<Optimum, OptError>> {
        self.result.take()
    }

    /// Steps to the end and returns the result.
    pub fn run(mut self) -> Result<Optimum, OptError> {
        while self.step() {}
        self.result.expect("a finished optimisation has a result")
    }
}

/// Maximises θ at the limit voltage (capped at `cap_kv`) over `keys`,
/// from `start`, in `scene_for(scene)`: [`Optimizer`] run to the end.
pub fn optimize(
    start: &Params,
    scene: Scene,
    keys: &[&str],
    cap_kv: Option<f64>,
    opts: &solver::Options,
    oo: &OptimizeOptions,
) -> Result<Optimum, OptError> {
    Optimizer::new(start, scene, keys, cap_kv, opts, oo)?.run()
}

/// V after a design's limit has moved to `limit_kv`: V itself when it is
/// within the limit, otherwise the largest multiple of `step_kv` (the V
/// slider's step) below the limit, so that "Use the optimum" never leaves
/// V past the new design's breakdown or pull-in. Returns (V, lowered).
pub fn voltage_within_limit(v_kv: f64, limit_kv: f64, step_kv: f64) -> (f64, bool) {
    if !(limit_kv.is_finite() && limit_kv > 0.0) || v_kv < limit_kv {
        return (v_kv, false);
    }
    let step = if step_kv > 0.0 { step_kv } else { 0.01 };
    let digits = (-step.log10().floor()).max(0.0) as usize;
    let on_step = |k: f64| -> f64 {
        format!("{:.*}", digits, k * step)
            .parse()
            .unwrap_or(k * step)
    };
    let mut k = (limit_kv / step).floor();
    // At the limit itself there is no margin (a fold has no state past
    // it, breakdown is reached): one step below it.
    while k > 0.0 && on_step(k) >= limit_kv {
        k -= 1.0;
    }
    (on_step(k.max(0.0)), true)
}
