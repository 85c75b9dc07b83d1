//! `dea accuracy [QUERY] [--format json|csv]`: every solver method at every
//! tolerance of the accuracy table, its error against the double-double
//! reference and its measured time per solve (median of repeated batches,
//! this process's clock, output not included). With `--dynamics`: every
//! integrator × tolerance (or RK4 step) on the step response to t_end_s,
//! its error of θ(t_end) against a dopri5 run at 1e-12, and its time per
//! simulation.

use std::process::ExitCode;
use std::time::Instant;

use dea::analysis::accuracy::{options, rel_error, TOLS};
use dea::analysis::Solution;
use dea::numerics::solver::Method;
use serde_json::{json, Value};

use super::cli::{emit_invalid, invalid, read_query, Flags};

/// Median of `batches` timings of `reps` calls, ns per call.
fn time_ns(mut f: impl FnMut(), reps: u32, batches: usize) -> f64 {
    let mut t: Vec<f64> = (0..batches)
        .map(|_| {
            let t0 = Instant::now();
            for _ in 0..reps {
                f();
            }
            t0.elapsed().as_nanos() as f64 / f64::from(reps)
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

pub fn run(args: &[String]) -> ExitCode {
    if args.iter().any(|a| a == "--dynamics") {
        return dynamics(args);
    }
    let parsed =
        Flags::parse(args, &["--format"], &[]).and_then(|f| Ok((f.query, f.csv_format()?)));
    let (query, csv) = match parsed {
        Ok(p) => p,
        Err(v) => return emit_invalid(v),
    };
    let state = match read_query(query) {
        Ok(s) => s,
        Err(v) => return emit_invalid(v),
    };
    let model = match state.params.model(state.scene) {
        Ok(m) => m,
        Err(e) => return emit_invalid(invalid(&e.key, &e.to_string())),
    };
    let v = state.params.v_kv;
    let Solution::Ok(near) = model.solve(v, &options(Method::Newton, 1e-14)) else {
        return emit_invalid(invalid(
            "V",
            "no equilibrium at this voltage: nothing to measure",
        ));
    };
    let Some(reference) = model.reference(v, near.theta_rad) else {
        return emit_invalid(invalid("V", "the double-double reference did not converge"));
    };
    let ref_ns = time_ns(
        || {
            std::hint::black_box(model.reference(v, near.theta_rad));
        },
        20,
        9,
    );
    let theta_ref = reference.theta_rad;
    let mut rows = Vec::new();
    for method in Method::ALL {
        for tol in TOLS {
            let o = options(method, tol);
            let sol = model.solve(v, &o);
            let ns = time_ns(
                || {
                    std::hint::black_box(model.solve(v, &o));
                },
                200,
                9,
            );
            let row = match sol {
                Solution::Ok(st) => json!({
                    "method": method.key(), "tol": tol,
                    "theta_deg": st.theta_deg,
                    "rel_error": rel_error(st.theta_rad, theta_ref),
                    "iterations": st.iterations, "evaluations": st.evaluations,
                    "ns_per_solve": ns, "stop": st.stop,
                }),
                Solution::NoEquilibrium {
                    iterations,
                    evaluations,
                    ..
                } => json!({
                    "method": method.key(), "tol": tol, "theta_deg": Value::Null,
                    "rel_error": Value::Null, "iterations": iterations,
                    "evaluations": evaluations, "ns_per_solve": ns,
                }),
            };
            rows.push(row);
        }
    }
    if csv {
        outln!("method,tol,theta_deg,rel_error,iterations,evaluations,ns_per_solve");
        for r in &rows {
            let f = |k: &str| match &r[k] {
                Value::Null => String::new(),
                Value::String(s) => s.clone(),
                x => x.to_string(),
            };
            outln!(
                "{},{},{},{},{},{},{}",
                f("method"),
                f("tol"),
                f("theta_deg"),
                f("rel_error"),
                f("iterations"),
                f("evaluations"),
                f("ns_per_solve")
            );
        }
        outln!(
            "# reference,double_double,{},{}",
            theta_ref.to_degrees(),
            ref_ns
        );
    } else {
        let out = json!({
            "reference": {
                "theta_deg": theta_ref.to_degrees(),
                "method": "double_double_newton",
                "ns": ref_ns,
                "iterations": reference.iterations,
                "evaluations": reference.evaluations,
            },
            "rows": rows,
        });
        outln!("{out}");
    }
    ExitCode::SUCCESS
}

/// `dea accuracy QUERY --dynamics [--t_end_s T] [--format json|csv]`.
fn dynamics(args: &[String]) -> ExitCode {
    let parsed = Flags::parse(args, &["--format", "--t_end_s"], &["--dynamics"]).and_then(|f| {
        let csv = f.csv_format()?;
        let t_end = f.value("--t_end_s", |v| {
            dea::share::parse_f64_in(v, (1e-6, 1e4), "s")
        })?;
        Ok((f.query, csv, t_end))
    });
    let (query, csv, t_end) = match parsed {
        Ok(p) => p,
        Err(v) => return emit_invalid(v),
    };
    let state = match read_query(query) {
        Ok(s) => s,
        Err(v) => return emit_invalid(v),
    };
    let model = match state.params.model(state.scene) {
        Ok(m) => m,
        Err(e) => return emit_invalid(invalid(&e.key, &e.to_string())),
    };
    let t_end = t_end.unwrap_or(1.0);
    // Wall clock: the median of 5 runs (one simulation is 0.1–100 ms).
    let clock = |f: &mut dyn FnMut()| {
        let mut t: Vec<f64> = (0..5)
            .map(|_| {
                let t0 = Instant::now();
                f();
                t0.elapsed().as_nanos() as f64
            })
            .collect();
        t.sort_by(f64::total_cmp);
        t[2]
    };
    let (theta_ref, rows) =
        match dea::analysis::dynamics::accuracy_table(&model, state.params.v_kv, t_end, clock) {
            Ok(r) => r,
            Err(e) => return emit_invalid(invalid(e.key, &e.message)),
        };
    if csv {
        outln!("method,tol,dt_s,theta_deg,error_deg,steps,evaluations,ns_per_run");
        let o = |x: Option<f64>| x.map_or(String::new(), |v| v.to_string());
        for r in &rows {
            outln!(
                "{},{},{},{},{},{},{},{}",
                r.method.key(),
                o(r.tol),
                o(r.dt_s),
                o(r.theta_deg),
                o(r.error_deg),
                r.steps,
                r.evaluations,
                r.ns_per_run
            );
        }
        outln!("# reference,dopri5,1e-12,{theta_ref},{t_end}");
    } else {
        let out = json!({
            "reference": {"method": "dopri5", "tol": 1e-12, "theta_deg": theta_ref, "t_end_s": t_end},
            "rows": rows,
        });
        outln!("{out}");
    }
    ExitCode::SUCCESS
}
