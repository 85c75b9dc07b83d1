//! The time response from rest to a step, sine or square drive: the
//! [`Response`] (θ, ω and V_c at the output times, with its [`Summary`]),
//! computed a window at a time by a [`ResponseJob`], or at once by
//! [`Model::response`].

use serde::Serialize;

use super::system::{crossing, err, run_span, static_theta, DynError, DynOptions, Dynamics, N};
use crate::model::effects::Effect;
use crate::model::kinematics::Kinematics;
use crate::model::Model;
use crate::numerics::ode::{End, Step};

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
