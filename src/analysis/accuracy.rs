//! What accuracy costs, measured against a true reference: every solver
//! method at every tolerance, and the two charts' resolutions.
//!
//! Nothing here times anything (the model has no clock: the browser and
//! the CLI time the same calls with their own clocks); it computes the
//! answers and their errors. Errors are measured, never estimated:
//! |θ − θ_ref|/|θ_ref| against [`Model::reference`] (double-double), the
//! θ–V curve's interpolation error against exact solves at the midpoints,
//! the energy chart's plotted minimum against the solved equilibrium.

use super::equilibrium::{Cost, Solution};
use crate::model::energy::Model;
use crate::numerics::solver::{Method, Options};

/// Tolerances of the accuracy table: 1e-2, 1e-4, …, 1e-14.
pub const TOLS: [f64; 7] = [1e-2, 1e-4, 1e-6, 1e-8, 1e-10, 1e-12, 1e-14];

/// One method at one tolerance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    pub method: Method,
    pub tol: f64,
    /// θ found, rad (None without an equilibrium).
    pub theta_rad: Option<f64>,
    /// |θ − θ_ref| / |θ_ref| (0 when both are 0; None without one).
    pub rel_error: Option<f64>,
    pub iterations: u32,
    pub evaluations: u32,
}

/// Options for `method` at `tol`, the rest default.
pub fn options(method: Method, tol: f64) -> Options {
    Options {
        tol,
        method,
        ..Options::default()
    }
}

/// Relative error of `theta` against `reference` (absolute if the
/// reference is exactly 0).
pub fn rel_error(theta: f64, reference: f64) -> f64 {
    if reference == 0.0 {
        theta.abs()
    } else {
        (theta - reference).abs() / reference.abs()
    }
}

impl Model {
    /// One row per method × tolerance at voltage `v_kv`, errors against
    /// `theta_ref` (rad).
    pub fn accuracy_rows(
        &self,
        v_kv: f64,
        theta_ref: f64,
        methods: &[Method],
        tols: &[f64],
    ) -> Vec<Row> {
        let mut out = Vec::with_capacity(methods.len() * tols.len());
        for &method in methods {
            for &tol in tols {
                let sol = self.solve(v_kv, &options(method, tol));
                let (theta, iterations, evaluations) = match &sol {
                    Solution::Ok(st) => (Some(st.theta_rad), st.iterations, st.evaluations),
                    Solution::NoEquilibrium {
                        iterations,
                        evaluations,
                        ..
                    } => (None, *iterations, *evaluations),
                };
                out.push(Row {
                    method,
                    tol,
                    theta_rad: theta,
                    rel_error: theta.map(|t| rel_error(t, theta_ref)),
                    iterations,
                    evaluations,
                });
            }
        }
        out
    }
}

/// How well a θ–V sweep of `npts` voltages draws the curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurveError {
    /// Worst |θ_interp − θ_exact| at the midpoints between samples, deg.
    pub max_err_deg: f64,
    /// The voltage where it is worst, kV.
    pub at_kv: f64,
    /// Cost of the exact midpoint solves.
    pub evaluations: u32,
}

impl Model {
    /// The worst linear-interpolation error of the θ–V curve drawn from
    /// `npts` voltages on 0..=v_max_kv, against exact solves at the
    /// midpoints of every pair of samples on the branch (each warm-started
    /// in the bracket of its two neighbours: the branch is monotone).
    pub fn curve_error(&self, v_max_kv: f64, npts: usize, opts: &Options) -> CurveError {
        let sw = self.sweep(0.0, v_max_kv, npts.max(2), opts);
        let mut worst = CurveError {
            max_err_deg: 0.0,
            at_kv: 0.0,
            evaluations: 0,
        };
        for w in sw.points.windows(2) {
            let ((va, Some(a)), (vb, Some(b))) = (&w[0], &w[1]) else {
                continue;
            };
            if b.theta_rad <= a.theta_rad {
                continue;
            }
            let vm = 0.5 * (va + vb);
            let interp = 0.5 * (a.theta_deg + b.theta_deg);
            let (sol, _) = self.root_in(
                vm * 1e3,
                a.theta_rad,
                b.theta_rad,
                0.5 * (a.theta_rad + b.theta_rad),
                opts,
                Cost::default(),
            );
            if let Solution::Ok(st) = sol {
                worst.evaluations += st.evaluations;
                let e = (st.theta_deg - interp).abs();
                if e > worst.max_err_deg {
                    worst.max_err_deg = e;
                    worst.at_kv = vm;
                }
            }
        }
        worst
    }

    /// The error of the energy chart's plotted minimum, deg: the sampled
    /// minimum of U_total over `nth` angles on 0..=theta_hi_rad (as the
    /// chart samples it) against the solved equilibrium `theta_eq_rad`.
    pub fn energy_min_error(
        &self,
        v_kv: f64,
        theta_hi_rad: f64,
        nth: usize,
        theta_eq_rad: f64,
    ) -> f64 {
        let s = (v_kv * 1e3).powi(2);
        let n = nth.max(2);
        let (mut best, mut at) = (f64::INFINITY, 0.0);
        for i in 0..n {
            let theta = theta_hi_rad * i as f64 / (n - 1) as f64;
            let u = self.evaluate(theta).total(s);
            if u < best {
                best = u;
                at = theta;
            }
        }
        (at - theta_eq_rad).abs().to_degrees()
    }
}

/// The fewest of the `candidates` (ascending) for which `error(n)` × `px_per_unit`
/// is below one pixel; the largest candidate if none is.
pub fn auto_resolution(
    candidates: &[usize],
    px_per_unit: f64,
    mut error: impl FnMut(usize) -> f64,
) -> usize {
    for &n in candidates {
        if error(n) * px_per_unit < 1.0 {
            return n;
        }
    }
    *candidates.last().unwrap_or(&2)
}
