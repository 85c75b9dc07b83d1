//! The integrators' accuracy table: every method and tolerance (or RK4
//! step) on the step response, against a dopri5 reference at tol 1e-12
//! ([`AccuracyJob`] a simulation at a time, [`accuracy_table`] at once).

use serde::Serialize;

use super::response::RunEnd;
use super::system::{err, fastest_time, DynError, DynOptions, Dynamics};
use crate::model::Model;
use crate::numerics::ode::Method;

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
