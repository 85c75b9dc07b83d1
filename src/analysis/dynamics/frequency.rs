//! The frequency response: the periodic steady state under the unipolar
//! sine at one frequency ([`PeriodicJob`], shooting a period at a time),
//! its [`FreqRow`] at each frequency of [`Model::frequency_response`],
//! the phase unwrapped along them and their [`FreqSummary`].

use serde::Serialize;

use super::system::{run_span, static_theta, DynError, DynOptions, Dynamics, N};
use crate::model::effects::supply::Drive;
use crate::model::Model;
use crate::numerics::ode::{End, Step};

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
