//! How fast the actuator bends: the time response of a model whose scene
//! has `inertia` (the `dynamics` scene), and its periodic steady state
//! under a unipolar sine (the frequency response).
//!
//! Equation of motion, one degree of freedom θ (the SI's constant-curvature
//! arc, Lagrange's equation with T = ½M(θ)θ̇²):
//!
//!   M(θ) θ̈ + ½ M′(θ) θ̇² + ∂U/∂θ(θ, V_c) + Σ q_k = Q_drag(θ, θ̇)
//!
//! U is the scene's static energy, every enabled energy effect at the
//! capacitor voltage V_c. The state is y = (θ, θ̇, q₁, q₂, q₃, V_c); the
//! internal forces q_k evolve only with `viscoelastic`, V_c only with a
//! series resistance in `supply` (else V_c is the drive V_s(t)). Each
//! term comes from its effect's file: M from [`inertia`], Q_drag from
//! [`drag`], the Prony spectrum from [`viscoelastic`], the drive and R_s
//! from [`supply`]; an effect not in the scene is neither evaluated nor
//! counted.
//!
//! Start: the rest state at V = 0 (θ₀, at rest, q = 0, V_c = 0). Along the
//! path the breakdown check (if the scene has `breakdown`) and the static
//! pull-in angle (if it has `stability`) are watched, and the first time
//! each is reached is reported.

use num_dual::{Dual2_64, Dual64};
use serde::Serialize;

use crate::model::effects::supply::Drive;
use crate::model::effects::{count, drag, inertia, viscoelastic, Effect};
use crate::model::kinematics::Kinematics;
use crate::model::Model;
use crate::numerics::ode::{self, End, Method, Step};
use crate::numerics::solver;

use super::{BranchEnd, Solution};

/// State size: θ, ω, q₁, q₂, q₃, V_c.
pub const N: usize = 6;

/// How to integrate a response.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynOptions {
    pub method: Method,
    /// Relative tolerance of the adaptive methods (against each state
    /// component's own scale, see [`Dynamics::scale`]).
    pub tol: f64,
    /// Fixed step of RK4, s (None: 1/200 of the shortest time scale).
    pub dt: Option<f64>,
    /// Output spacing, s (None: t_end/400).
    pub dt_out: Option<f64>,
    /// Steps (accepted + rejected) allowed.
    pub max_steps: u64,
}

impl Default for DynOptions {
    fn default() -> Self {
        DynOptions {
            method: Method::Dopri5,
            tol: 1e-6,
            dt: None,
            dt_out: None,
            max_steps: 2_000_000,
        }
    }
}

impl DynOptions {
    /// The tolerances a user may ask for.
    pub const TOL_RANGE: (f64, f64) = (1e-13, 1e-1);
}

/// Why a dynamic run cannot start.
#[derive(Clone, Debug, PartialEq)]
pub struct DynError {
    /// The key at fault (`effects`, `V`, `t_end_s`, …).
    pub key: &'static str,
    pub message: String,
}

impl std::fmt::Display for DynError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

fn err(key: &'static str, message: impl Into<String>) -> DynError {
    DynError {
        key,
        message: message.into(),
    }
}

/// The equation of motion of one model at one drive amplitude.
#[derive(Clone, Copy, Debug)]
pub struct Dynamics {
    pub model: Model,
    /// Drive amplitude, V.
    pub v: f64,
    pub drive: Drive,
    pub f_hz: f64,
    drag: bool,
    prony: Option<[(f64, f64); 3]>,
    /// Series resistance, Ω (0: ideal supply).
    r_s: f64,
    /// Square wave: the half period being integrated (see [`Drive::at`]).
    half: Option<bool>,
    /// The θ range a run stays in, rad: the model's, narrowed to three
    /// times the end of the static branch (a run past it is a run-away
    /// past pull-in: every static state lies inside, and the quadrature's
    /// cost grows with θ).
    range: (f64, f64),
    /// The static pull-in (V kV, θ rad), when the scene has `stability`
    /// and the branch has a fold.
    pub pull_in: Option<(f64, f64)>,
}

/// The farthest a run may bend, rad, whatever the branch: 64 turns.
pub const RUNAWAY_RAD: f64 = 400.0;

impl Dynamics {
    /// The dynamics of `model` driven at `v_kv`; an error if the scene has
    /// no `inertia` (no mass, no time scale) or no rest state.
    pub fn new(model: &Model, v_kv: f64) -> Result<Self, DynError> {
        let sc = &model.scene;
        if !sc.has(Effect::Inertia) {
            return Err(err(
                "effects",
                "effects: the time response needs `inertia` (use scene=dynamics)",
            ));
        }
        if !model.rest_theta().is_finite() {
            return Err(err(
                "effects",
                "effects: no rest state at V = 0 to start from",
            ));
        }
        let d = &model.design;
        let (drive, f_hz, r_s) = if sc.has(Effect::Supply) {
            (
                d.effects.supply.drive,
                d.effects.supply.f_hz,
                d.effects.supply.r_s,
            )
        } else {
            (Drive::Step, 1.0, 0.0)
        };
        let end = model.branch_end(&solver::Options::default());
        let pull_in = match end {
            BranchEnd::Fold { theta_rad, v_kv } if sc.has(Effect::Stability) => {
                Some((v_kv, theta_rad))
            }
            _ => None,
        };
        let reach = if end.theta_rad().is_finite() && end.theta_rad() != 0.0 {
            (3.0 * end.theta_rad().abs()).clamp(1.0, RUNAWAY_RAD)
        } else {
            RUNAWAY_RAD
        };
        let range = (model.theta_min().max(-reach), model.theta_max().min(reach));
        Ok(Dynamics {
            range,
            pull_in,
            model: *model,
            v: v_kv * 1e3,
            drive,
            f_hz,
            drag: sc.has(Effect::Drag),
            prony: sc
                .has(Effect::Viscoelastic)
                .then(|| viscoelastic::prony(&d.effects.viscoelastic)),
            r_s,
            half: None,
        })
    }

    /// This drive with another waveform and frequency (the frequency
    /// response's unipolar sine).
    pub fn with_drive(mut self, drive: Drive, f_hz: f64) -> Self {
        self.drive = drive;
        self.f_hz = f_hz;
        self
    }

    /// Whether θ is inside the range a run may reach.
    pub fn in_range(&self, theta: f64) -> bool {
        theta > self.range.0 && theta < self.range.1
    }

    /// Whether V_c is a state (a series resistance).
    pub fn rc(&self) -> bool {
        self.r_s > 0.0
    }

    /// The start: rest at V = 0.
    pub fn start(&self) -> [f64; N] {
        [self.model.rest_theta(), 0.0, 0.0, 0.0, 0.0, 0.0]
    }

    /// M(θ), kg·m².
    pub fn mass(&self, theta: f64) -> f64 {
        count(Effect::Inertia, 1);
        let d = &self.model.design;
        inertia::mass(d, &d.effects.weight, &d.effects.inertia, theta)
    }

    /// U″ at the rest state with V = 0, J/rad².
    pub fn stiffness_at_rest(&self) -> f64 {
        self.model.slope(self.model.rest_theta()).d2(0.0)
    }

    /// The small-signal natural frequency about the rest state,
    /// √(U″/M)/2π, Hz (no damping; the viscoelastic processes at their
    /// long-term stiffness). NaN if U″ ≤ 0.
    pub fn f_natural_hz(&self) -> f64 {
        let th = self.model.rest_theta();
        let k = self.stiffness_at_rest();
        if !(k > 0.0) {
            return f64::NAN;
        }
        (k / self.mass(th)).sqrt() / (2.0 * std::f64::consts::PI)
    }

    /// f_natural without the added mass (in vacuum), Hz: how much the
    /// carried fluid slows it, √(1 + added-mass ratio) at θ₀ = 0.
    pub fn f_natural_dry_hz(&self) -> f64 {
        let k = self.stiffness_at_rest();
        if !(k > 0.0) {
            return f64::NAN;
        }
        let q = crate::model::motion::integrals(
            self.model.design.geometry.l_opp,
            self.model.rest_theta(),
            false,
        );
        let d = &self.model.design;
        (k / (inertia::line_masses(d, &d.effects.weight, &d.effects.inertia).0 * (q.a2 + q.b2)))
            .sqrt()
            / (2.0 * std::f64::consts::PI)
    }

    /// 1 + Σβ_k: the instantaneous over the long-term stiffness (1
    /// without `viscoelastic`).
    pub fn glassy_ratio(&self) -> f64 {
        1.0 + self.prony.map_or(0.0, |p| p.iter().map(|(b, _)| b).sum())
    }

    /// The longest relaxation time with β > 0, s.
    pub fn tau_max_s(&self) -> Option<f64> {
        self.prony?
            .iter()
            .filter(|(b, _)| *b > 0.0)
            .map(|(_, t)| *t)
            .reduce(f64::max)
    }

    /// Added over structural mass at the rest state.
    pub fn added_mass_ratio(&self) -> f64 {
        let d = &self.model.design;
        inertia::added_mass_ratio(
            d,
            &d.effects.weight,
            &d.effects.inertia,
            self.model.rest_theta(),
        )
    }

    /// Drive voltage V_s at t, V.
    pub fn v_s(&self, t: f64) -> f64 {
        self.drive.at(self.v, self.f_hz, t, self.half)
    }

    /// Capacitor voltage of state `y` at t, V.
    pub fn v_c(&self, t: f64, y: &[f64; N]) -> f64 {
        if self.rc() {
            y[5]
        } else {
            self.v_s(t)
        }
    }

    /// Natural scales of the state components, for the error norm and
    /// finite differences: θ_ref (the static swing, at least 1 mrad), its
    /// rate at the natural frequency, the force U″θ_ref, and V.
    pub fn scale(&self, theta_ref: f64) -> [f64; N] {
        let th = theta_ref.abs().max(1e-3);
        let wn = 2.0 * std::f64::consts::PI * self.f_natural_hz();
        let wn = if wn.is_finite() { wn } else { 1.0 };
        let k = self.stiffness_at_rest().abs().max(1e-12);
        let f = k * th;
        [th, th * wn, f, f, f, self.v.abs().max(1.0)]
    }

    /// y′ at (t, y).
    pub fn rhs(&self, t: f64, y: &[f64; N]) -> [f64; N] {
        let d = &self.model.design;
        let (theta, omega) = (y[0], y[1]);
        let vc = self.v_c(t, y);
        let s = vc * vc;
        let ev = self.model.evaluate(Dual2_64::from_re(theta).derivative());
        let (mut du, mut fm2, mut c, mut dc) = (0.0, 0.0, 0.0, 0.0);
        for e in Effect::ALL {
            if let Some(term) = ev.terms[e as usize] {
                du += term.fixed.v1 + s * term.per_v2.v1;
                if matches!(e, Effect::Strain | Effect::Bending) {
                    fm2 += term.fixed.v2 + s * term.per_v2.v2;
                }
                c -= 2.0 * term.per_v2.re;
                dc -= 2.0 * term.per_v2.v1;
            }
        }
        count(Effect::Inertia, 1);
        let m = inertia::mass(
            d,
            &d.effects.weight,
            &d.effects.inertia,
            Dual64::from_re(theta).derivative(),
        );
        let q_drag = if self.drag {
            count(Effect::Drag, 1);
            drag::force(d, &d.effects.weight, &d.effects.drag, theta, omega)
        } else {
            0.0
        };
        let mut out = [0.0; N];
        let mut q_sum = 0.0;
        if let Some(p) = self.prony {
            count(Effect::Viscoelastic, 1);
            for (k, (beta, tau)) in p.iter().enumerate() {
                q_sum += y[2 + k];
                out[2 + k] = beta * fm2 * omega - y[2 + k] / tau;
            }
        }
        out[0] = omega;
        out[1] = (q_drag - 0.5 * m.eps * omega * omega - du - q_sum) / m.re;
        if self.rc() {
            count(Effect::Supply, 1);
            let vs = self.v_s(t);
            out[5] = ((vs - vc) / self.r_s - dc * omega * vc) / c;
        }
        out
    }

    /// ½Mθ̇² + U at state y and t: conserved without drag, viscosity and
    /// a resistive supply under a constant drive.
    pub fn energy(&self, t: f64, y: &[f64; N]) -> f64 {
        let vc = self.v_c(t, y);
        let u = self.model.split_at(y[0]).at(vc * vc);
        0.5 * self.mass(y[0]) * y[1] * y[1] + u
    }
}

/// The summary of a response (degrees, seconds).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Summary {
    pub theta_final_deg: f64,
    /// The static θ at V the step heads for (None: no equilibrium at V).
    pub theta_static_deg: Option<f64>,
    /// 10 → 90 % of the way from θ₀ to the static θ.
    pub rise_time_s: Option<f64>,
    /// Peak past the static θ, % of the swing (0: none).
    pub overshoot_pct: Option<f64>,
    /// Last entry into ±2 % of the swing about the static θ.
    pub settling_time_s: Option<f64>,
    pub peak_theta_deg: f64,
    /// First time the field reaches the breakdown field (scene has
    /// `breakdown`).
    pub breakdown_time_s: Option<f64>,
    /// First time θ passes the static pull-in angle (scene has
    /// `stability` and the branch has a fold).
    pub pull_in_time_s: Option<f64>,
}

/// Why a response stopped early.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RunEnd {
    /// Reached t_end.
    Done,
    /// θ left the range the model is valid in (a run-away past pull-in).
    ThetaBound,
    /// The integrator's step budget ran out.
    MaxSteps,
    /// The step collapsed (the right-hand side stopped being finite).
    StepTooSmall,
}

/// A time response.
#[derive(Clone, Debug, PartialEq)]
pub struct Response {
    pub t_s: Vec<f64>,
    pub theta_deg: Vec<f64>,
    pub omega_deg_s: Vec<f64>,
    /// Capacitor voltage V_c, kV.
    pub v_kv: Vec<f64>,
    pub summary: Summary,
    pub steps: u64,
    pub rejected: u64,
    pub evaluations: u64,
    pub end: RunEnd,
    /// Where it stopped, s.
    pub t_stop_s: f64,
}

impl Response {
    /// θ at t, deg, linear between the output times (for drawing between
    /// outputs: the side view while playing). Clamped to the run.
    pub fn theta_deg_at(&self, t: f64) -> f64 {
        let i = self.t_s.partition_point(|&x| x <= t);
        match (i, self.t_s.len()) {
            (_, 0) => f64::NAN,
            (0, _) => self.theta_deg[0],
            (i, n) if i >= n => self.theta_deg[n - 1],
            (i, _) => {
                let (t0, t1) = (self.t_s[i - 1], self.t_s[i]);
                let w = (t - t0) / (t1 - t0);
                self.theta_deg[i - 1] + w * (self.theta_deg[i] - self.theta_deg[i - 1])
            }
        }
    }
}

/// The ODE as a [`ode::System`].
struct Sys<'b>(&'b Dynamics);

impl ode::System<N> for Sys<'_> {
    fn rhs(&mut self, t: f64, y: &[f64; N]) -> [f64; N] {
        self.0.rhs(t, y)
    }
}

/// The first time after `t_from` at which f(t, y(t)) rises through 0 on
/// the dense path of `steps` (bisected to the time's resolution).
fn crossing(steps: &[Step<N>], f: impl Fn(f64, &[f64; N]) -> f64, t_from: f64) -> Option<f64> {
    for s in steps.iter().filter(|s| s.t1 > t_from) {
        // Four sub-intervals per step: the dense path is a quartic.
        let mut ta = s.t0.max(t_from);
        let mut fa = f(ta, &s.at(ta));
        for j in 1..=4 {
            let tb = s.t0.max(t_from) + (s.t1 - s.t0.max(t_from)) * j as f64 / 4.0;
            let fb = f(tb, &s.at(tb));
            if fa < 0.0 && fb >= 0.0 {
                let (mut lo, mut hi) = (ta, tb);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if f(mid, &s.at(mid)) >= 0.0 {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                return Some(hi);
            }
            ta = tb;
            fa = fb;
        }
    }
    None
}

/// The shortest time scale of a run, s: 1/ω_n, the shortest relaxation
/// time in use, the drive's 1/(2πf) (t_end if none is finite).
fn fastest_time(dy: &Dynamics, t_end: f64) -> f64 {
    {
        let wn = 2.0 * std::f64::consts::PI * dy.f_natural_hz();
        let mut t = if wn.is_finite() && wn > 0.0 {
            1.0 / wn
        } else {
            t_end
        };
        if let Some(p) = dy.prony {
            for (b, tau) in p {
                if b > 0.0 {
                    t = t.min(tau);
                }
            }
        }
        if dy.drive != Drive::Step {
            t = t.min(1.0 / (2.0 * std::f64::consts::PI * dy.f_hz));
        }
        t
    }
}

/// Options of the ODE integrator for one response.
fn ode_options(dy: &Dynamics, opts: &DynOptions, scale: [f64; N], t_end: f64) -> ode::Options<N> {
    let fastest = fastest_time(dy, t_end);
    ode::Options {
        method: opts.method,
        tol: opts.tol,
        scale,
        h0: match opts.method {
            Method::Rk4 => opts.dt.unwrap_or(fastest / 200.0),
            _ => 1e-3 * fastest,
        },
        h_max: t_end,
        max_steps: opts.max_steps,
    }
}

/// Integrates `dy` from `y0` at t0 to t1, splitting a square drive at its
/// switches so no step straddles one; every accepted step goes to
/// `observe` (false: stop). Returns the last state, the counters and how
/// it ended.
pub fn run_span(
    dy: &Dynamics,
    y0: [f64; N],
    (t0, t1): (f64, f64),
    opts: &DynOptions,
    scale: [f64; N],
    h_start: Option<f64>,
    mut observe: impl FnMut(&Step<N>) -> bool,
) -> (ode::Report<N>, u64, u64, u64) {
    let mut breaks = vec![t0];
    if dy.drive == Drive::Square {
        let half = 0.5 / dy.f_hz;
        let mut k = (t0 / half).floor() + 1.0;
        while k * half < t1 {
            breaks.push(k * half);
            k += 1.0;
        }
    }
    breaks.push(t1);
    let (mut acc, mut rej, mut evals) = (0, 0, 0);
    let mut y = y0;
    let o = ode_options(dy, opts, scale, t1 - t0);
    // RK4 keeps its fixed step; an adaptive run continues with its last.
    let mut h = match (opts.method, h_start) {
        (Method::Rk4, _) | (_, None) => o.h0,
        (_, Some(h)) => h,
    };
    let mut last = None;
    for w in breaks.windows(2) {
        let mut seg = *dy;
        if dy.drive == Drive::Square {
            seg.half = Some((dy.f_hz * 0.5 * (w[0] + w[1])).fract() < 0.5);
        }
        let mut o = o;
        o.h0 = h.min(w[1] - w[0]);
        o.max_steps = opts.max_steps.saturating_sub(acc + rej);
        let mut stopped = false;
        let rep = ode::integrate(&mut Sys(&seg), w[0], y, w[1], &o, |s| {
            // A step that leaves the range is handed on, then the run stops.
            let go = observe(s) && dy.in_range(s.y1[0]);
            stopped = !go;
            go
        });
        acc += rep.accepted;
        rej += rep.rejected;
        evals += rep.evaluations;
        y = rep.y;
        h = if rep.h > 0.0 { rep.h } else { o.h0 };
        let end = rep.end;
        last = Some(rep);
        if end != End::Done || stopped {
            break;
        }
    }
    (last.expect("at least one span"), acc, rej, evals)
}

/// The static θ at V (rad), if the branch reaches V.
pub fn static_theta(model: &Model, v_kv: f64) -> Option<f64> {
    match model.solve(v_kv, &solver::Options::default()) {
        Solution::Ok(s) => Some(s.theta_rad),
        _ => None,
    }
}

/// Windows a response is integrated in (one per [`ResponseJob::step`]):
/// each a few hundred steps at most, so the page runs it in slices. A
/// window ends after the first step past its end and the next continues
/// with the proposed step, so the steps are those of one uninterrupted
/// run (plus one evaluation per window to restart).
pub const WINDOWS: u32 = 20;

/// A time response being computed, one window of t per
/// [`ResponseJob::step`]; [`ResponseJob::finish`] gives the [`Response`].
#[derive(Clone, Debug)]
pub struct ResponseJob {
    dy: Dynamics,
    opts: DynOptions,
    scale: [f64; N],
    t_end: f64,
    dt_out: f64,
    n_out: usize,
    next_out: usize,
    theta0: f64,
    theta_s: Option<f64>,
    breakdown: bool,
    y: [f64; N],
    t: f64,
    /// The step to continue with.
    h: Option<f64>,
    steps: Vec<Step<N>>,
    out: Response,
    peak: f64,
    bound_hit: bool,
    end: End,
    window: u32,
}

impl ResponseJob {
    /// The response at `v_kv` from rest to the supply's `t_end_s` (or
    /// `t_end`), not yet integrated.
    pub fn new(
        model: &Model,
        v_kv: f64,
        t_end: Option<f64>,
        opts: &DynOptions,
    ) -> Result<Self, DynError> {
        let dy = Dynamics::new(model, v_kv)?;
        let t_end = t_end.unwrap_or(model.design.effects.supply.t_end_s);
        if !(t_end > 0.0 && t_end.is_finite()) {
            return Err(err(
                "t_end_s",
                "t_end_s: must be a positive number of seconds",
            ));
        }
        let dt_out = opts.dt_out.unwrap_or(t_end / 400.0);
        if !(dt_out > 0.0) || t_end / dt_out > 1e6 {
            return Err(err(
                "dt_out",
                "dt_out: must be positive and give at most 10⁶ output times",
            ));
        }
        let theta0 = model.rest_theta();
        let theta_s = static_theta(model, v_kv);
        let scale = dy.scale(theta_s.map_or(1e-3, |t| t - theta0));
        let n_out = (t_end / dt_out).floor() as usize;
        let y = dy.start();
        let mut job = ResponseJob {
            dy,
            opts: *opts,
            scale,
            t_end,
            dt_out,
            n_out,
            next_out: 1,
            theta0,
            theta_s,
            breakdown: model.scene.has(Effect::Breakdown),
            y,
            t: 0.0,
            h: None,
            steps: Vec::new(),
            out: Response {
                t_s: Vec::with_capacity(n_out + 2),
                theta_deg: Vec::with_capacity(n_out + 2),
                omega_deg_s: Vec::with_capacity(n_out + 2),
                v_kv: Vec::with_capacity(n_out + 2),
                summary: Summary {
                    theta_final_deg: f64::NAN,
                    theta_static_deg: theta_s.map(f64::to_degrees),
                    rise_time_s: None,
                    overshoot_pct: None,
                    settling_time_s: None,
                    peak_theta_deg: theta0.to_degrees(),
                    breakdown_time_s: None,
                    pull_in_time_s: None,
                },
                steps: 0,
                rejected: 0,
                evaluations: 0,
                end: RunEnd::Done,
                t_stop_s: 0.0,
            },
            peak: theta0,
            bound_hit: false,
            end: End::Done,
            window: 0,
        };
        job.push(0.0, &y);
        Ok(job)
    }

    fn push(&mut self, t: f64, y: &[f64; N]) {
        self.out.t_s.push(t);
        self.out.theta_deg.push(y[0].to_degrees());
        self.out.omega_deg_s.push(y[1].to_degrees());
        self.out.v_kv.push(self.dy.v_c(t, y) * 1e-3);
    }

    /// The field over the breakdown field, minus 1, at (t, y).
    fn field(&self, t: f64, y: &[f64; N]) -> f64 {
        let k = Kinematics::at(&self.dy.model.design.geometry, y[0]);
        Effect::Breakdown
            .check(
                &self.dy.model.design,
                &self.dy.model.design.effects,
                &k,
                self.dy.v_c(t, y),
            )
            .map_or(f64::NEG_INFINITY, |c| c.value - 1.0)
    }

    /// Integrates the next window; false when the run is over.
    pub fn step(&mut self) -> bool {
        if self.t >= self.t_end || self.bound_hit || self.end != End::Done {
            return false;
        }
        self.window += 1;
        // The window ends with the first step past its end: the steps are
        // those of one run to t_end (the next window continues with the
        // step size this one proposed), not clipped to the windows.
        let w_end = if self.window == WINDOWS {
            self.t_end
        } else {
            self.t_end * f64::from(self.window) / f64::from(WINDOWS)
        };
        let mut opts = self.opts;
        opts.max_steps = opts
            .max_steps
            .saturating_sub(self.out.steps + self.out.rejected);
        let dy = self.dy;
        let mut kept: Vec<Step<N>> = Vec::new();
        let (rep, acc, rej, evals) = run_span(
            &dy,
            self.y,
            (self.t, self.t_end),
            &opts,
            self.scale,
            self.h,
            |s| {
                kept.push(*s);
                dy.in_range(s.y1[0]) && s.t1 < w_end
            },
        );
        for s in &kept {
            while self.next_out <= self.n_out && self.next_out as f64 * self.dt_out <= s.t1 {
                let t = self.next_out as f64 * self.dt_out;
                self.push(t, &s.at(t));
                self.next_out += 1;
            }
            self.peak = self.peak.max(s.y1[0]).max(s.at(0.5 * (s.t0 + s.t1))[0]);
            if self.breakdown
                && self.out.summary.breakdown_time_s.is_none()
                && self.field(s.t1, &s.y1) >= 0.0
            {
                // Already past it where the step starts (a step drive above
                // the breakdown voltage at t = 0): then.
                self.out.summary.breakdown_time_s = if self.field(s.t0, &s.y0) >= 0.0 {
                    Some(s.t0)
                } else {
                    crossing(std::slice::from_ref(s), |t, y| self.field(t, y), s.t0).or(Some(s.t1))
                };
            }
            if !self.dy.in_range(s.y1[0]) {
                self.bound_hit = true;
            }
        }
        self.steps.extend(kept);
        self.out.steps += acc;
        self.out.rejected += rej;
        self.out.evaluations += evals;
        self.y = rep.y;
        self.t = rep.t;
        self.h = Some(rep.h).filter(|h| *h > 0.0);
        self.end = match rep.end {
            End::Stopped => End::Done,
            e => e,
        };
        !self.bound_hit && self.end == End::Done && self.t < self.t_end
    }

    /// The equation of motion it integrates (for the readouts around it:
    /// f_natural, the added mass, without building it again).
    pub fn dynamics(&self) -> &Dynamics {
        &self.dy
    }

    /// The response (after the last step; earlier: the run so far).
    pub fn finish(mut self) -> Response {
        let t_stop = self.t;
        let y = self.y;
        if self.out.t_s.last() != Some(&t_stop) && !(self.bound_hit && t_stop > self.t_end) {
            self.push(t_stop, &y);
        }
        let out = &mut self.out;
        out.end = if self.bound_hit {
            RunEnd::ThetaBound
        } else {
            match self.end {
                End::Done | End::Stopped => RunEnd::Done,
                End::MaxSteps => RunEnd::MaxSteps,
                End::StepTooSmall => RunEnd::StepTooSmall,
            }
        };
        out.t_stop_s = t_stop;
        let steps = &self.steps;
        let (theta0, peak, t_end) = (self.theta0, self.peak, self.t_end);
        let sm = &mut out.summary;
        sm.theta_final_deg = y[0].to_degrees();
        sm.peak_theta_deg = peak.to_degrees();
        if let Some((_, th)) = self.dy.pull_in {
            sm.pull_in_time_s = crossing(steps, |_, y| y[0] - th, 0.0);
        }
        if let Some(ts) = self.theta_s {
            let swing = ts - theta0;
            if swing.abs() > 0.0 {
                let sg = swing.signum();
                let at = |frac: f64| {
                    crossing(steps, |_, y| sg * (y[0] - theta0) - frac * swing.abs(), 0.0)
                };
                sm.rise_time_s = at(0.1).zip(at(0.9)).map(|(a, b)| b - a);
                sm.overshoot_pct =
                    Some((100.0 * (sg * (peak - ts)).max(0.0) / swing.abs()).max(0.0));
                // Settling: the last entry into ±2 % of the swing, if the
                // path ends inside it.
                let band = 0.02 * swing.abs();
                if (y[0] - ts).abs() <= band && out.end == RunEnd::Done {
                    let mut t_from = 0.0;
                    let mut entry = None;
                    while let Some(t) = crossing(steps, |_, y| band - (y[0] - ts).abs(), t_from) {
                        entry = Some(t);
                        t_from = t + 1e-12 * t_end;
                    }
                    sm.settling_time_s = entry;
                }
            }
        }
        self.out
    }
}

impl Model {
    /// The time response at `v_kv` from rest, to the supply's `t_end_s`
    /// (or `t_end` if given): every window of a [`ResponseJob`].
    pub fn response(
        &self,
        v_kv: f64,
        t_end: Option<f64>,
        opts: &DynOptions,
    ) -> Result<Response, DynError> {
        let mut job = ResponseJob::new(self, v_kv, t_end, opts)?;
        while job.step() {}
        Ok(job.finish())
    }
}

/// One frequency of the frequency response: the periodic steady state
/// under the unipolar sine V(1 − cos 2πft)/2.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FreqRow {
    pub f_hz: f64,
    /// Peak-to-peak θ over one period of the steady state.
    pub theta_pp_deg: f64,
    /// Phase of θ's fundamental against the drive's, degrees (negative: θ
    /// lags; 0 quasi-statically). The first row is in (−180, 180], the
    /// others continue it ([`unwrap_phase`]).
    pub phase_deg: f64,
    /// θ_pp · f: the speed Table 1 quotes from the driving frequency.
    pub speed_deg_s: f64,
    /// Periods integrated (transient, shooting and the measured one).
    pub periods: u32,
    /// Whether the shooting met its tolerance (else: the last iterate).
    pub converged: bool,
    pub steps: u64,
    pub evaluations: u64,
}

/// The frequency response's summary.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FreqSummary {
    /// √(U″/M)/2π about the rest state, no damping.
    pub f_natural_hz: f64,
    /// Where θ_pp falls below 1/√2 of its quasi-static value (the long-term
    /// static swing θ(V) − θ₀), log-interpolated; None outside the range.
    pub f_3db_hz: Option<f64>,
    /// The largest θ_pp · f of the rows.
    pub speed_max_deg_s: f64,
    /// Added over structural mass at the rest state.
    pub added_mass_ratio: f64,
    /// The quasi-static swing θ(V) − θ₀ (None: no equilibrium at V).
    pub theta_pp_static_deg: Option<f64>,
}

/// Samples per period for θ_pp and the phase: the trapezoid rule on a
/// periodic function converges spectrally, and θ_pp from 256 samples is
/// within (π/256)²/2 ≈ 8e-5 of the peak of a sinusoid.
const SAMPLES: usize = 256;

impl Dynamics {
    /// The active state components (θ, ω always; q_k with β_k > 0; V_c
    /// with a resistor).
    fn active(&self) -> Vec<usize> {
        let mut a = vec![0, 1];
        if let Some(p) = self.prony {
            for (k, (b, _)) in p.iter().enumerate() {
                if *b > 0.0 {
                    a.push(2 + k);
                }
            }
        }
        if self.rc() {
            a.push(5);
        }
        a
    }

    /// The steady state at frequency f (all of [`PeriodicJob`]'s steps).
    pub fn periodic(&self, f_hz: f64, opts: &DynOptions, scale: [f64; N]) -> FreqRow {
        let mut job = PeriodicJob::new(*self, f_hz, *opts, scale);
        while job.step() {}
        job.row().unwrap_or(FreqRow {
            f_hz,
            theta_pp_deg: f64::NAN,
            phase_deg: f64::NAN,
            speed_deg_s: f64::NAN,
            periods: 0,
            converged: false,
            steps: 0,
            evaluations: 0,
        })
    }
}

/// Where a [`PeriodicJob`] is.
#[derive(Clone, Debug)]
enum Phase {
    /// Transient periods from rest, still to run.
    Transient(u32),
    /// A Newton iteration: P(y) is being evaluated.
    Base(u32),
    /// The Jacobian's column `col` of iteration `iter`, with P(y) known.
    Column {
        iter: u32,
        col: usize,
        py: [f64; N],
        jac: Vec<f64>,
    },
    /// The measured period.
    Measure,
    Done,
}

/// The periodic steady state at one frequency, one period integration
/// per [`PeriodicJob::step`] (a few milliseconds at most), so the page
/// can run it in slices: three transient periods from rest, then Newton
/// on y = P(y) (P: one period; forward-difference Jacobian over the
/// active components), then one measured period for θ_pp and the phase.
#[derive(Clone, Debug)]
pub struct PeriodicJob {
    dy: Dynamics,
    opts: DynOptions,
    scale: [f64; N],
    f_hz: f64,
    period: f64,
    act: Vec<usize>,
    y: [f64; N],
    phase: Phase,
    converged: bool,
    periods: u32,
    steps: u64,
    evals: u64,
    row: Option<FreqRow>,
}

/// Newton iterations of the shooting at most.
const SHOOTING_ITERS: u32 = 8;

impl PeriodicJob {
    pub fn new(dy: Dynamics, f_hz: f64, opts: DynOptions, scale: [f64; N]) -> Self {
        let dy = dy.with_drive(Drive::Sine, f_hz);
        PeriodicJob {
            act: dy.active(),
            y: dy.start(),
            dy,
            opts,
            scale,
            f_hz,
            period: 1.0 / f_hz,
            phase: Phase::Transient(3),
            converged: false,
            periods: 0,
            steps: 0,
            evals: 0,
            row: None,
        }
    }

    /// One period from y; the end state, and whether it got there.
    fn map(&mut self, y: [f64; N], keep: Option<&mut Vec<Step<N>>>) -> ([f64; N], bool) {
        self.periods += 1;
        let mut keep = keep;
        let (rep, a, r, e) = run_span(
            &self.dy,
            y,
            (0.0, self.period),
            &self.opts,
            self.scale,
            None,
            |s| {
                if let Some(k) = keep.as_deref_mut() {
                    k.push(*s);
                }
                true
            },
        );
        self.steps += a + r;
        self.evals += e;
        (rep.y, rep.end == End::Done)
    }

    /// Runs one period; false when the row is ready.
    pub fn step(&mut self) -> bool {
        let fd = self.opts.tol.sqrt().max(1e-7);
        match std::mem::replace(&mut self.phase, Phase::Done) {
            Phase::Transient(k) => {
                self.y = self.map(self.y, None).0;
                self.phase = if k > 1 {
                    Phase::Transient(k - 1)
                } else {
                    Phase::Base(0)
                };
            }
            Phase::Base(iter) => {
                let (py, ok) = self.map(self.y, None);
                let size = self
                    .act
                    .iter()
                    .map(|&i| ((py[i] - self.y[i]) / self.scale[i]).abs())
                    .fold(0.0, f64::max);
                if !ok || iter >= SHOOTING_ITERS {
                    self.phase = Phase::Measure;
                } else if size < 10.0 * self.opts.tol {
                    self.converged = true;
                    self.y = py;
                    self.phase = Phase::Measure;
                } else {
                    self.phase = Phase::Column {
                        iter,
                        col: 0,
                        py,
                        jac: Vec::new(),
                    };
                }
            }
            Phase::Column {
                iter,
                col,
                py,
                mut jac,
            } => {
                let ic = self.act[col];
                let mut yp = self.y;
                let h = fd * self.scale[ic];
                yp[ic] += h;
                let (pp, _) = self.map(yp, None);
                for (rr, &ir) in self.act.iter().enumerate() {
                    jac.push((pp[ir] - py[ir]) / h - if rr == col { 1.0 } else { 0.0 });
                }
                if col + 1 < self.act.len() {
                    self.phase = Phase::Column {
                        iter,
                        col: col + 1,
                        py,
                        jac,
                    };
                } else {
                    let n = self.act.len();
                    // `jac` holds columns one after another: column-major.
                    let j = nalgebra::DMatrix::from_column_slice(n, n, &jac);
                    let rhs = nalgebra::DVector::from_iterator(
                        n,
                        self.act.iter().map(|&i| self.y[i] - py[i]),
                    );
                    match j.lu().solve(&rhs) {
                        Some(dx) => {
                            for (c, &ic) in self.act.iter().enumerate() {
                                self.y[ic] += dx[c];
                            }
                            self.phase = Phase::Base(iter + 1);
                        }
                        None => {
                            self.y = py;
                            self.phase = Phase::Measure;
                        }
                    }
                }
            }
            Phase::Measure => {
                let mut kept = Vec::new();
                let y = self.y;
                self.map(y, Some(&mut kept));
                self.row = Some(self.measure(&kept));
                return false;
            }
            Phase::Done => return false,
        }
        true
    }

    /// θ_pp and the phase of the period in `kept`.
    fn measure(&self, kept: &[Step<N>]) -> FreqRow {
        let period = self.period;
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let (mut re, mut im) = (0.0, 0.0);
        let mut idx = 0;
        for jx in 0..SAMPLES {
            let t = period * jx as f64 / SAMPLES as f64;
            while idx + 1 < kept.len() && kept[idx].t1 < t {
                idx += 1;
            }
            let th = kept.get(idx).map_or(self.y[0], |s| s.at(t)[0]);
            lo = lo.min(th);
            hi = hi.max(th);
            let ph = 2.0 * std::f64::consts::PI * jx as f64 / SAMPLES as f64;
            re += th * ph.cos();
            im -= th * ph.sin();
        }
        for s in kept {
            lo = lo.min(s.y1[0]);
            hi = hi.max(s.y1[0]);
        }
        // The drive's fundamental is −(V/2) cos ωt: phase π.
        let mut phase = im.atan2(re).to_degrees() - 180.0;
        while phase <= -180.0 {
            phase += 360.0;
        }
        while phase > 180.0 {
            phase -= 360.0;
        }
        let pp = (hi - lo).to_degrees();
        let f_hz = self.f_hz;
        FreqRow {
            f_hz,
            theta_pp_deg: pp,
            phase_deg: phase,
            speed_deg_s: pp * f_hz,
            periods: self.periods,
            converged: self.converged,
            steps: self.steps,
            evaluations: self.evals,
        }
    }

    /// The row, once [`PeriodicJob::step`] has returned false.
    pub fn row(&self) -> Option<FreqRow> {
        self.row
    }
}

/// N log-spaced frequencies from f0 to f1 (N = 1: f0).
pub fn log_space(f0: f64, f1: f64, n: usize) -> Vec<f64> {
    if n <= 1 {
        return vec![f0];
    }
    let (a, b) = (f0.ln(), f1.ln());
    (0..n)
        .map(|i| {
            if i == 0 {
                f0
            } else if i + 1 == n {
                f1
            } else {
                (a + (b - a) * i as f64 / (n - 1) as f64).exp()
            }
        })
        .collect()
}

impl Model {
    /// The frequency response at `v_kv` over `freqs` (Hz, ascending).
    pub fn frequency_response(
        &self,
        v_kv: f64,
        freqs: &[f64],
        opts: &DynOptions,
    ) -> Result<(Vec<FreqRow>, FreqSummary), DynError> {
        let dy = Dynamics::new(self, v_kv)?;
        let theta0 = self.rest_theta();
        let theta_s = static_theta(self, v_kv);
        let scale = dy.scale(theta_s.map_or(1e-3, |t| t - theta0));
        let mut rows: Vec<FreqRow> = freqs.iter().map(|&f| dy.periodic(f, opts, scale)).collect();
        unwrap_phase(&mut rows);
        let summary =
            frequency_summary(&dy, &rows, theta_s.map(|t| (t - theta0).abs().to_degrees()));
        Ok((rows, summary))
    }
}

/// Makes the phase continuous along the rows (each within 180° of the one
/// before), as a Bode plot draws it: a lag growing past 180° stays a lag.
pub fn unwrap_phase(rows: &mut [FreqRow]) {
    for i in 1..rows.len() {
        let prev = rows[i - 1].phase_deg;
        let p = &mut rows[i].phase_deg;
        while *p - prev > 180.0 {
            *p -= 360.0;
        }
        while *p - prev < -180.0 {
            *p += 360.0;
        }
    }
}

/// The summary of frequency rows (`static_pp`: the quasi-static swing).
pub fn frequency_summary(dy: &Dynamics, rows: &[FreqRow], static_pp: Option<f64>) -> FreqSummary {
    let f_3db_hz = static_pp.and_then(|pp0| {
        let lim = pp0 / std::f64::consts::SQRT_2;
        rows.windows(2).find_map(|w| {
            let (a, b) = (w[0], w[1]);
            (a.theta_pp_deg >= lim && b.theta_pp_deg < lim).then(|| {
                let (la, lb) = (a.theta_pp_deg.ln(), b.theta_pp_deg.ln());
                let x = (lim.ln() - la) / (lb - la);
                (a.f_hz.ln() + x * (b.f_hz.ln() - a.f_hz.ln())).exp()
            })
        })
    });
    FreqSummary {
        f_natural_hz: dy.f_natural_hz(),
        f_3db_hz,
        speed_max_deg_s: rows.iter().map(|r| r.speed_deg_s).fold(0.0, f64::max),
        added_mass_ratio: dy.added_mass_ratio(),
        theta_pp_static_deg: static_pp,
    }
}

/// One row of the integrators' accuracy table.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct AccuracyRow {
    pub method: Method,
    /// The tolerance (adaptive methods) or None (RK4).
    pub tol: Option<f64>,
    /// RK4's step, s (None for the adaptive methods).
    pub dt_s: Option<f64>,
    /// θ at t_end, degrees (None: the run did not reach it).
    pub theta_deg: Option<f64>,
    /// |θ − θ_ref| at t_end, degrees.
    pub error_deg: Option<f64>,
    pub steps: u64,
    pub evaluations: u64,
    /// Median wall time of one simulation, ns (from the caller's clock).
    pub ns_per_run: f64,
}

/// The tolerances of the adaptive methods in the table.
pub const DYN_TOLS: [f64; 5] = [1e-3, 1e-5, 1e-7, 1e-9, 1e-11];
/// RK4's steps, as fractions of the shortest time scale.
pub const RK4_FRACTIONS: [f64; 4] = [0.5, 0.1, 0.02, 0.004];

/// The integrators' accuracy table as a job, one simulation per
/// [`AccuracyJob::step`] (the reference first), so the page can run it
/// in slices. Each integrator × tolerance (or RK4 step) runs the step
/// response at V to t_end and is compared with a dopri5 run at tol 1e-12.
#[derive(Clone, Debug)]
pub struct AccuracyJob {
    model: Model,
    v_kv: f64,
    t_end: f64,
    cases: Vec<DynOptions>,
    theta_ref: Option<f64>,
    rows: Vec<AccuracyRow>,
}

impl AccuracyJob {
    pub fn new(model: &Model, v_kv: f64, t_end: f64) -> Result<Self, DynError> {
        let dy = Dynamics::new(model, v_kv)?;
        let base = DynOptions {
            dt_out: Some(t_end),
            ..DynOptions::default()
        };
        let fastest = fastest_time(&dy, t_end);
        let mut cases = vec![DynOptions { tol: 1e-12, ..base }];
        for m in [Method::Dopri5, Method::Sdirk2] {
            for tol in DYN_TOLS {
                // SDIRK2 is second order: each factor 100 of tol costs 10×
                // the steps (20 000 at 1e-9, 0.4 s a run natively).
                if m == Method::Sdirk2 && tol < 1e-7 {
                    continue;
                }
                cases.push(DynOptions {
                    method: m,
                    tol,
                    ..base
                });
            }
        }
        for fr in RK4_FRACTIONS {
            cases.push(DynOptions {
                method: Method::Rk4,
                dt: Some(fr * fastest),
                ..base
            });
        }
        Ok(AccuracyJob {
            model: *model,
            v_kv,
            t_end,
            cases,
            theta_ref: None,
            rows: Vec::new(),
        })
    }

    /// Simulations in the job (the reference included).
    pub fn len(&self) -> usize {
        self.cases.len()
    }

    /// Whether it has no simulation to run (never: the reference).
    pub fn is_empty(&self) -> bool {
        self.cases.is_empty()
    }

    /// Runs the next simulation, `time` measuring it (ns per run); false
    /// when the table is complete.
    pub fn step(&mut self, time: &mut dyn FnMut(&mut dyn FnMut()) -> f64) -> bool {
        let done = self.rows.len() + usize::from(self.theta_ref.is_some());
        let Some(o) = self.cases.get(done).copied() else {
            return false;
        };
        let run = self.model.response(self.v_kv, Some(self.t_end), &o);
        let Some(theta_ref) = self.theta_ref else {
            self.theta_ref = Some(run.as_ref().map_or(f64::NAN, |r| r.summary.theta_final_deg));
            return true;
        };
        let ns = time(&mut || {
            std::hint::black_box(self.model.response(self.v_kv, Some(self.t_end), &o).ok());
        });
        let reached = run.as_ref().ok().filter(|r| r.end == RunEnd::Done);
        self.rows.push(AccuracyRow {
            method: o.method,
            tol: o.method.adaptive().then_some(o.tol),
            dt_s: o.dt.filter(|_| !o.method.adaptive()),
            theta_deg: reached.map(|r| r.summary.theta_final_deg),
            error_deg: reached.map(|r| (r.summary.theta_final_deg - theta_ref).abs()),
            steps: run.as_ref().map_or(0, |r| r.steps),
            evaluations: run.as_ref().map_or(0, |r| r.evaluations),
            ns_per_run: ns,
        });
        self.rows.len() + 1 < self.cases.len()
    }

    pub fn rows(&self) -> &[AccuracyRow] {
        &self.rows
    }

    /// θ(t_end) of the reference run, deg.
    pub fn reference_deg(&self) -> Option<f64> {
        self.theta_ref
    }
}

/// The whole [`AccuracyJob`] at once: (θ_ref, rows).
pub fn accuracy_table(
    model: &Model,
    v_kv: f64,
    t_end: f64,
    mut time: impl FnMut(&mut dyn FnMut()) -> f64,
) -> Result<(f64, Vec<AccuracyRow>), DynError> {
    let mut job = AccuracyJob::new(model, v_kv, t_end)?;
    while job.step(&mut time) {}
    let theta_ref = job.reference_deg().unwrap_or(f64::NAN);
    if !theta_ref.is_finite() {
        return Err(err("V", "V: the reference run did not reach t_end"));
    }
    Ok((theta_ref, job.rows))
}
