//! `dea fit QUERY --data FILE.csv --fit c1,Y [--max-iter N]`: fits the
//! listed parameters of the query's design to measured θ–V points
//! (`dea::design::fit`). One JSON object on stdout: `status`, `fitted`,
//! `std_error`, `residual_rms_deg`, `iterations`, and more; bad input is
//! an `invalid` object naming the `key` and, for data, the `line`
//! (exit code 2). `--data -` reads stdin.

use std::io::Read;
use std::process::ExitCode;

use dea::design::fit::{fit, parse_csv, FitError, FitOptions};
use dea::share::{encode, LinkState};
use serde_json::{json, Map, Value};

use super::cli::{emit_invalid, invalid, read_query, Flags};

fn fit_invalid(e: &FitError) -> Value {
    let mut v = invalid(&e.key, &e.message);
    if let Some(l) = e.line {
        v["line"] = json!(l);
    }
    v
}

fn num_or_null(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

pub fn run(args: &[String]) -> ExitCode {
    let parsed = Flags::parse(args, &["--data", "--fit", "--max-iter"], &[]).and_then(|f| {
        let mut fo = FitOptions::default();
        if let Some(n) = f.count("--max-iter", 1..=10_000)? {
            fo.max_iter = n;
        }
        let path = f.required("--data", "--data FILE.csv")?;
        let keys = f.required("--fit", "--fit KEY,KEY,…")?;
        Ok((f.query, path, keys, fo))
    });
    let (query, path, keys, fo) = match parsed {
        Ok(p) => p,
        Err(v) => return emit_invalid(v),
    };
    let state = match read_query(query) {
        Ok(s) => s,
        Err(v) => return emit_invalid(v),
    };
    let text = if path == "-" {
        let mut s = String::new();
        std::io::stdin().read_to_string(&mut s).map(|_| s)
    } else {
        std::fs::read_to_string(path)
    };
    let text = match text {
        Ok(t) => t,
        Err(e) => return emit_invalid(invalid("--data", &format!("{path}: {e}"))),
    };
    let data = match parse_csv(&text) {
        Ok(d) => d,
        Err(e) => return emit_invalid(fit_invalid(&e)),
    };
    for c in &data.ignored_columns {
        eprintln!("dea: warning: column `{c}` ignored");
    }
    let keys: Vec<&str> = keys
        .split(',')
        .map(str::trim)
        .filter(|k| !k.is_empty())
        .collect();
    let opts = state.solver_options();
    let f = match fit(&state.params, state.scene, &keys, &data.points, &opts, &fo) {
        Ok(f) => f,
        Err(e) => return emit_invalid(fit_invalid(&e)),
    };
    let by_key = |xs: &[f64]| -> Value {
        Value::Object(
            f.keys
                .iter()
                .zip(xs)
                .map(|(k, &x)| (k.to_string(), num_or_null(x)))
                .collect::<Map<_, _>>(),
        )
    };
    let fitted_state = LinkState {
        params: f.params,
        ..state
    };
    let out = json!({
        "status": f.status.key(),
        "fitted": by_key(&f.values),
        "std_error": by_key(&f.std_error),
        "residual_rms_deg": f.residual_rms_deg,
        "iterations": f.iterations,
        "points": data.points.len(),
        "dof": f.dof,
        "chi2": f.chi2,
        "residuals_deg": f.residuals_deg,
        "solves": f.solves,
        "query": encode(&fitted_state),
    });
    outln!("{out}");
    ExitCode::SUCCESS
}
