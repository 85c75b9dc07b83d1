//! `dea dynamics QUERY [--drive step|sine|square] [--f_Hz F] [--t_end_s T]
//! [--dt_out DT] [--method M] [--tol TOL] [--dt DT] [--format json|csv]`:
//! the time response from rest; and `dea frequency QUERY --from F0 --to F1
//! --n N [--format json|csv]`: the unipolar sine's periodic steady state at
//! N log-spaced frequencies. Both need a scene with `inertia`
//! (`scene=dynamics`); the flags override the query's `drive`, `f_Hz`,
//! `t_end_s`.

use std::process::ExitCode;

use dea::analysis::dynamics::{log_space, DynOptions};
use dea::model::params::fmt_num;
use dea::numerics::ode::Method;
use dea::share::LinkState;
use serde_json::{json, Value};

use super::cli::{emit_invalid, invalid, read_query, Flags};

/// A positive finite number.
fn positive(v: &str) -> Result<f64, String> {
    dea::share::parse_f64_in(v, (f64::MIN_POSITIVE, f64::MAX), "")
}

/// `--method`, `--tol`, `--dt`, `--dt_out` into options.
fn dyn_options(f: &Flags) -> Result<DynOptions, Value> {
    let mut o = DynOptions::default();
    if let Some(m) = f.value("--method", |v| {
        Method::from_key(v).ok_or_else(|| "must be `dopri5`, `rk4` or `sdirk2`".to_string())
    })? {
        o.method = m;
    }
    let (lo, hi) = DynOptions::TOL_RANGE;
    if let Some(t) = f.value("--tol", |v| dea::share::parse_f64_in(v, (lo, hi), ""))? {
        o.tol = t;
    }
    o.dt = f.value("--dt", positive)?;
    o.dt_out = f.value("--dt_out", positive)?;
    Ok(o)
}

/// The query with the flags that override its settings.
fn state_with(f: &Flags, keys: &[&str]) -> Result<LinkState, Value> {
    let mut state = read_query(f.query)?;
    for &k in keys {
        let flag = format!("--{k}");
        if let Some(v) = f.get(&flag) {
            let r = if k == "drive" {
                state.params.set_choice(k, v)
            } else {
                match dea::model::params::spec(k).map(|sp| sp.parse(v)) {
                    Some(Ok(x)) => state.params.set(k, x),
                    Some(Err(e)) => Err(e),
                    None => unreachable!("{k} is a supply setting"),
                }
            };
            r.map_err(|e| invalid(&flag, &format!("{flag}: {e}")))?;
        }
    }
    Ok(state)
}

pub fn run(args: &[String]) -> ExitCode {
    let flags = [
        "--drive",
        "--f_Hz",
        "--t_end_s",
        "--dt_out",
        "--method",
        "--tol",
        "--dt",
        "--format",
    ];
    let parsed = Flags::parse(args, &flags, &[]).and_then(|f| {
        let csv = f.csv_format()?;
        let opts = dyn_options(&f)?;
        let state = state_with(&f, &["drive", "f_Hz", "t_end_s"])?;
        Ok((state, opts, csv))
    });
    let (state, opts, csv) = match parsed {
        Ok(p) => p,
        Err(v) => return emit_invalid(v),
    };
    let model = match state.params.model(state.scene) {
        Ok(m) => m,
        Err(e) => return emit_invalid(invalid(&e.key, &e.to_string())),
    };
    dea::model::effects::reset_counts();
    let r = match model.response(state.params.v_kv, None, &opts) {
        Ok(r) => r,
        Err(e) => return emit_invalid(invalid(e.key, &e.message)),
    };
    let counts = dea::model::effects::counts();
    if csv {
        let mut s = String::from("t_s,theta_deg,omega_deg_s,V_kV\n");
        for i in 0..r.t_s.len() {
            s.push_str(&format!(
                "{},{},{},{}\n",
                fmt_num(r.t_s[i]),
                fmt_num(r.theta_deg[i]),
                fmt_num(r.omega_deg_s[i]),
                fmt_num(r.v_kv[i])
            ));
        }
        print!("{s}");
        eprintln!(
            "dea dynamics: {} steps, {} evaluations, method {}, end {:?}",
            r.steps,
            r.evaluations,
            opts.method.key(),
            r.end
        );
    } else {
        let by: serde_json::Map<String, Value> = model
            .scene
            .effects()
            .map(|e| (e.key().to_string(), json!(counts[e as usize])))
            .collect();
        let out = json!({
            "status": "ok",
            "t_s": r.t_s,
            "theta_deg": r.theta_deg,
            "omega_deg_s": r.omega_deg_s,
            "V_kV": r.v_kv,
            "summary": r.summary,
            "end": r.end,
            "t_stop_s": r.t_stop_s,
            "steps": r.steps,
            "rejected": r.rejected,
            "evaluations": r.evaluations,
            "evaluations_by_effect": by,
            "method": opts.method.key(),
            "tol": opts.tol,
        });
        outln!("{out}");
    }
    ExitCode::SUCCESS
}

/// Most frequencies `--n` accepts.
const MAX_FREQS: usize = 10_000;

pub fn frequency(args: &[String]) -> ExitCode {
    let flags = [
        "--from", "--to", "--n", "--method", "--tol", "--dt", "--format",
    ];
    let parsed = Flags::parse(args, &flags, &[]).and_then(|f| {
        let csv = f.csv_format()?;
        let mut opts = dyn_options(&f)?;
        if f.get("--tol").is_none() {
            opts.tol = 1e-8;
        }
        let from = f.value("--from", positive)?;
        let to = f.value("--to", positive)?;
        let n = f.count("--n", 1..=MAX_FREQS)?;
        let (Some(from), Some(to), Some(n)) = (from, to, n) else {
            let missing = [
                ("--from", from.is_none()),
                ("--to", to.is_none()),
                ("--n", n.is_none()),
            ]
            .into_iter()
            .find(|m| m.1)
            .map_or("--n", |m| m.0);
            return Err(invalid(missing, "--from F0 --to F1 --n N are required"));
        };
        if to < from {
            return Err(invalid(
                "--to",
                &format!(
                    "--to {} must not be below --from {}",
                    fmt_num(to),
                    fmt_num(from)
                ),
            ));
        }
        if n == 1 && to != from {
            return Err(invalid("--n", "--n 1 needs --from = --to"));
        }
        let state = read_query(f.query)?;
        Ok((state, opts, csv, log_space(from, to, n)))
    });
    let (state, opts, csv, freqs) = match parsed {
        Ok(p) => p,
        Err(v) => return emit_invalid(v),
    };
    let model = match state.params.model(state.scene) {
        Ok(m) => m,
        Err(e) => return emit_invalid(invalid(&e.key, &e.to_string())),
    };
    let (rows, summary) = match model.frequency_response(state.params.v_kv, &freqs, &opts) {
        Ok(r) => r,
        Err(e) => return emit_invalid(invalid(e.key, &e.message)),
    };
    if csv {
        let mut s = String::from("f_Hz,theta_pp_deg,phase_deg,speed_deg_s\n");
        for r in &rows {
            s.push_str(&format!(
                "{},{},{},{}\n",
                fmt_num(r.f_hz),
                fmt_num(r.theta_pp_deg),
                fmt_num(r.phase_deg),
                fmt_num(r.speed_deg_s)
            ));
        }
        print!("{s}");
        eprintln!(
            "dea frequency: f_natural_Hz {}, f_3dB_Hz {}, speed_max_deg_s {}, added_mass_ratio {}",
            fmt_num(summary.f_natural_hz),
            summary.f_3db_hz.map_or("none".into(), fmt_num),
            fmt_num(summary.speed_max_deg_s),
            fmt_num(summary.added_mass_ratio)
        );
    } else {
        let rows: Vec<Value> = rows
            .iter()
            .map(|r| {
                json!({
                    "f_Hz": r.f_hz,
                    "theta_pp_deg": r.theta_pp_deg,
                    "phase_deg": r.phase_deg,
                    "speed_deg_s": r.speed_deg_s,
                    "periods": r.periods,
                    "converged": r.converged,
                    "steps": r.steps,
                    "evaluations": r.evaluations,
                })
            })
            .collect();
        let out = json!({
            "status": "ok",
            "rows": rows,
            "summary": {
                "f_natural_Hz": summary.f_natural_hz,
                "f_3dB_Hz": summary.f_3db_hz,
                "speed_max_deg_s": summary.speed_max_deg_s,
                "added_mass_ratio": summary.added_mass_ratio,
                "theta_pp_static_deg": summary.theta_pp_static_deg,
            },
            "method": opts.method.key(),
            "tol": opts.tol,
        });
        outln!("{out}");
    }
    ExitCode::SUCCESS
}
