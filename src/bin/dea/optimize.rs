//! `dea optimize QUERY --vary h_a0,h_p0 [--cap KV] [--max-iter N]`:
//! maximises θ at the design's limit voltage, min(V_breakdown, V_pull-in)
//! (and the cap, if given), over the listed parameters within their valid
//! ranges (`dea::design::optimize`). One JSON object on stdout: `status`,
//! `optimum`, `theta_deg`, `limit_kV`, `V_kV`, `limited_by`, `iterations`,
//! `projected_gradient`, `at_bound`, the start's θ and the optimum's
//! `query`; bad input is an `invalid` object naming the `key` (exit 2).

use std::process::ExitCode;

use dea::design::optimize::{optimize, scene_for, OptimizeOptions};
use dea::share::{encode, LinkState};
use serde_json::{json, Map, Value};

use super::cli::{emit_invalid, invalid, read_query, Flags};

pub fn run(args: &[String]) -> ExitCode {
    let parsed = Flags::parse(args, &["--vary", "--cap", "--max-iter"], &[]).and_then(|f| {
        let mut oo = OptimizeOptions::default();
        if let Some(n) = f.count("--max-iter", 1..=100_000)? {
            oo.max_iter = n;
        }
        let cap = f.value("--cap", |v| {
            v.parse::<f64>()
                .ok()
                .filter(|c| c.is_finite() && *c > 0.0)
                .ok_or_else(|| "must be a voltage > 0 kV".to_string())
        })?;
        let keys = f.required("--vary", "--vary KEY,KEY,…")?;
        Ok((f.query, keys, cap, oo))
    });
    let (query, keys, cap, oo) = match parsed {
        Ok(p) => p,
        Err(v) => return emit_invalid(v),
    };
    let state = match read_query(query) {
        Ok(s) => s,
        Err(v) => return emit_invalid(v),
    };
    let keys: Vec<&str> = keys
        .split(',')
        .map(str::trim)
        .filter(|k| !k.is_empty())
        .collect();
    let opts = state.solver_options();
    let o = match optimize(&state.params, state.scene, &keys, cap, &opts, &oo) {
        Ok(o) => o,
        Err(e) => return emit_invalid(invalid(&e.key, &e.message)),
    };
    let by_key = |xs: &[f64], f: &dyn Fn(f64) -> f64| -> Value {
        Value::Object(
            o.keys
                .iter()
                .zip(xs)
                .map(|(k, &x)| (k.to_string(), json!(f(x))))
                .collect::<Map<_, _>>(),
        )
    };
    let at_bound: Map<String, Value> = o
        .keys
        .iter()
        .zip(&o.at_bound)
        .filter_map(|(k, b)| b.map(|b| (k.to_string(), json!(b.key()))))
        .collect();
    let bounds: Map<String, Value> = o
        .keys
        .iter()
        .zip(o.lower.iter().zip(&o.upper))
        .map(|(k, (l, u))| (k.to_string(), json!([l, u])))
        .collect();
    let opt_state = LinkState {
        params: o.params,
        scene: scene_for(state.scene),
        ..state
    };
    let deg = |x: f64| x.to_degrees();
    let out = json!({
        "status": o.status.key(),
        "optimum": by_key(&o.values, &|x| x),
        "theta_deg": o.objective.theta_rad.to_degrees(),
        "limit_kV": o.objective.limit_kv,
        "V_kV": o.objective.v_kv,
        "limited_by": o.objective.by.key(),
        "cap_kV": cap,
        "iterations": o.iterations,
        "evaluations": o.evaluations,
        "projected_gradient": by_key(&o.projected_gradient, &deg),
        "gradient": by_key(&o.gradient, &deg),
        "gradient_unit": "deg per unit ln p",
        "at_bound": Value::Object(at_bound),
        "bounds": Value::Object(bounds),
        "start_theta_deg": o.start.theta_rad.to_degrees(),
        "start_limited_by": o.start.by.key(),
        "query": encode(&opt_state),
    });
    outln!("{out}");
    ExitCode::SUCCESS
}
