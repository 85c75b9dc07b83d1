//! The equation of motion of one model at one drive amplitude
//! ([`Dynamics`]: the state, its right-hand side and its scales), the
//! options and errors of a dynamic run, and the integration over a span
//! ([`run_span`]) that the time response, the frequency response and the
//! accuracy table all build on.

use num_dual::{Dual2_64, Dual64};

use crate::analysis::{BranchEnd, Solution};
use crate::model::effects::supply::Drive;
use crate::model::effects::{count, drag, inertia, viscoelastic, Effect};
use crate::model::Model;
use crate::numerics::ode::{self, End, Method, Step};
use crate::numerics::solver;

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

pub(super) fn err(key: &'static str, message: impl Into<String>) -> DynError {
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
    pub(super) prony: Option<[(f64, f64); 3]>,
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

/// The ODE as a [`ode::System`].
struct Sys<'b>(&'b Dynamics);

impl ode::System<N> for Sys<'_> {
    fn rhs(&mut self, t: f64, y: &[f64; N]) -> [f64; N] {
        self.0.rhs(t, y)
    }
}

/// The first time after `t_from` at which f(t, y(t)) rises through 0 on
/// the dense path of `steps` (bisected to the time's resolution).
pub(super) fn crossing(
    steps: &[Step<N>],
    f: impl Fn(f64, &[f64; N]) -> f64,
    t_from: f64,
) -> Option<f64> {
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
pub(super) fn fastest_time(dy: &Dynamics, t_end: f64) -> f64 {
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
