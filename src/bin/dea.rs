//! `dea`: the actuator model from the command line.
//!
//! ```text
//! dea solve [QUERY]                                  one equilibrium as JSON
//! dea sweep [QUERY] --from KV --to KV --steps N      branch as CSV
//! dea params                                         keys, units, ranges, defaults
//! ```
//!
//! QUERY is a share link or its query string (`V=5&h_a0=0.5&bend_len=opp`),
//! read by the same parser as the browser. Missing keys take the defaults.
//! Exit codes: 0 ok / no equilibrium, 2 invalid input.

use std::io::{self, BufWriter, Write};
use std::process::ExitCode;

use dea::model::params::{fmt_num, SPECS};
use dea::model::{Solution, State};
use dea::share::{decode, Decoded, LinkState, Notice};
use serde_json::{json, Map, Value};

const USAGE: &str = "usage:
  dea solve [QUERY]                               equilibrium at the query's V, JSON on stdout
  dea sweep [QUERY] --from KV --to KV --steps N   N voltages, both ends included, CSV on stdout
  dea params                                      parameter keys, units, ranges and defaults

QUERY: a share link (https://…/?V=5&h_a0=0.4) or its query string (V=5&bend_len=opp).
Exit code 0 for ok and no_equilibrium, 2 for invalid input.";

/// Largest sweep the CLI runs: 10 million points is ~10 s and ~1 GB of CSV.
const MAX_STEPS: usize = 10_000_000;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("solve") => solve(&args[1..]),
        Some("sweep") => sweep(&args[1..]),
        Some("params") => params(),
        Some("-h" | "--help" | "help") => {
            println!("{USAGE}");
            ExitCode::SUCCESS
        }
        _ => {
            eprintln!("{USAGE}");
            ExitCode::from(2)
        }
    }
}

/// Reads the query; prints non-fatal notices on stderr, fails on bad values.
fn read_query(q: Option<&String>) -> Result<LinkState, Value> {
    let Decoded { state, notices } = decode(q.map(String::as_str).unwrap_or(""));
    for n in &notices {
        if let Notice::Invalid {
            key,
            value,
            message,
            ..
        } = n
        {
            return Err(invalid(key, &format!("{key} = {value}: {message}")));
        }
        if let Notice::TooLong { .. } = n {
            return Err(invalid("query", &n.to_string()));
        }
        eprintln!("dea: warning: {n}");
    }
    Ok(state)
}

fn invalid(key: &str, message: &str) -> Value {
    json!({ "status": "invalid", "key": key, "message": message })
}

fn emit_invalid(v: Value) -> ExitCode {
    println!("{v}");
    ExitCode::from(2)
}

fn solve(args: &[String]) -> ExitCode {
    if args.len() > 1 {
        return emit_invalid(invalid("args", "solve takes at most one QUERY argument"));
    }
    let state = match read_query(args.first()) {
        Ok(s) => s,
        Err(v) => return emit_invalid(v),
    };
    let model = match state.params.model(state.scene) {
        Ok(m) => m,
        Err(e) => return emit_invalid(invalid(&e.key, &e.to_string())),
    };
    let out = match model.solve(&state.solver_options()) {
        Solution::Ok(s) => state_json(&s),
        Solution::NoEquilibrium {
            end,
            iterations,
            evaluations,
        } => json!({
            "status": "no_equilibrium",
            "pull_in_kV": finite_or_null(end.v_kv()),
            "reason": end,
            "message": end.describe(),
            "iterations": iterations,
            "evaluations": evaluations,
        }),
    };
    println!("{out}");
    ExitCode::SUCCESS
}

fn finite_or_null(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

fn state_json(s: &State) -> Value {
    let mut m = Map::new();
    let mut put = |k: &str, v: Value| {
        m.insert(k.to_string(), v);
    };
    put("status", json!("ok"));
    put("V_kV", json!(s.v_kv));
    put("theta_rad", json!(s.theta_rad));
    put("theta_deg", json!(s.theta_deg));
    put("coiled", json!(s.coiled));
    put("lambda1", json!(s.lambda1));
    put("l_m", json!(s.l_m));
    put("radius_m", json!(s.radius_m));
    put("curvature_per_m", json!(s.curvature_per_m));
    put("tip_x_m", json!(s.tip_x_m));
    put("tip_y_m", json!(s.tip_y_m));
    put("tip_displacement_m", json!(s.tip_displacement_m));
    put("U_strain_J", json!(s.u_strain_j));
    put("U_electric_J", json!(s.u_electric_j));
    put("U_bending_J", json!(s.u_bending_j));
    put("U_total_J", json!(s.u_total_j));
    put("field_V_per_m", json!(s.field_v_per_m));
    put("capacitance_F", json!(s.capacitance_f));
    put("residual_J_per_rad", json!(s.residual));
    put("stiffness_J_per_rad2", json!(s.stiffness));
    put("iterations", json!(s.iterations));
    put("evaluations", json!(s.evaluations));
    put("stop", json!(s.stop));
    Value::Object(m)
}

/// Parses `--from KV --to KV --steps N` around an optional QUERY.
fn sweep_args(args: &[String]) -> Result<(Option<&String>, f64, f64, usize), Value> {
    let (mut query, mut from, mut to, mut steps) = (None, None, None, None);
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut value = |flag: &str| {
            it.next()
                .ok_or_else(|| invalid(flag, &format!("{flag} needs a value")))
        };
        match a.as_str() {
            "--from" => from = Some(number("--from", value("--from")?)?),
            "--to" => to = Some(number("--to", value("--to")?)?),
            "--steps" => {
                let v = value("--steps")?;
                let n = v
                    .parse::<usize>()
                    .ok()
                    .filter(|n| (1..=MAX_STEPS).contains(n));
                steps = Some(n.ok_or_else(|| {
                    invalid(
                        "--steps",
                        &format!("--steps = {v}: must be a whole number ≥ 1 and ≤ {MAX_STEPS}"),
                    )
                })?);
            }
            _ if query.is_none() && !a.starts_with("--") => query = Some(a),
            _ => return Err(invalid("args", &format!("unexpected argument `{a}`"))),
        }
    }
    let need =
        |x: Option<f64>, flag: &str| x.ok_or_else(|| invalid(flag, &format!("{flag} is required")));
    Ok((
        query,
        need(from, "--from")?,
        need(to, "--to")?,
        steps.ok_or_else(|| invalid("--steps", "--steps is required"))?,
    ))
}

/// A voltage flag: the same range as the `V` parameter.
fn number(flag: &str, text: &str) -> Result<f64, Value> {
    let spec = SPECS
        .iter()
        .find(|s| s.key == "V")
        .expect("V is a parameter");
    spec.parse(text)
        .map_err(|e| invalid(flag, &format!("{flag} = {}: {}", e.value, e.message)))
}

fn sweep(args: &[String]) -> ExitCode {
    let (query, from, to, steps) = match sweep_args(args) {
        Ok(a) => a,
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
    let sw = model.sweep(from, to, steps, &state.solver_options());
    let csv = dea::export::sweep_csv(&sw);
    let mut w = BufWriter::new(io::stdout().lock());
    if let Err(e) = w.write_all(csv.as_bytes()).and_then(|_| w.flush()) {
        if e.kind() != io::ErrorKind::BrokenPipe {
            eprintln!("dea: {e}");
            return ExitCode::FAILURE;
        }
    }
    eprintln!(
        "dea: {} points, {} iterations, {} evaluations; {}",
        steps,
        sw.iterations,
        sw.evaluations,
        sw.end.describe()
    );
    ExitCode::SUCCESS
}

fn params() -> ExitCode {
    println!("key\tunit\tmin\tmax\tdefault\tlabel");
    for s in SPECS {
        let lo = if s.min_exclusive { ">" } else { "" };
        println!(
            "{}\t{}\t{lo}{}\t{}\t{}\t{}",
            s.key,
            s.unit,
            fmt_num(s.min),
            fmt_num(s.max),
            fmt_num(s.default_value()),
            s.label
        );
    }
    println!("bend_len\t\t\t\tdeformed\tdeformed | opp: length in K = Y·I_U/l (Eq. 16)");
    println!("effects\t\t\t\tstrain,electric,bending\tcomma-separated effects to simulate");
    ExitCode::SUCCESS
}
