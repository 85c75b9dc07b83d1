//! `dea inverse 'theta_deg=90&…'` (or `tip_mm=…`, `blocked_force_mN=…`):
//! the voltage that reaches a target, from the explicit branch
//! V²(θ) = −F′/P′; JSON with `status` (`ok` | `impossible` | `invalid`),
//! `V_kV`, `theta_deg` and, when impossible, `reason`.

use std::process::ExitCode;

use dea::design::inverse::Target;
use serde_json::{json, Value};

use super::cli::{emit_invalid, invalid, read_query};

/// The target keys, which are not link keys: taken out of the query.
const TARGETS: [&str; 3] = ["theta_deg", "tip_mm", "blocked_force_mN"];

pub fn run(args: &[String]) -> ExitCode {
    if args.len() != 1 {
        return emit_invalid(invalid(
            "args",
            "inverse takes one QUERY with a target: theta_deg, tip_mm or blocked_force_mN",
        ));
    }
    let q = dea::share::query_of(&args[0]).to_string();
    let mut target = None;
    let mut rest = Vec::new();
    for pair in q.split('&').filter(|p| !p.is_empty()) {
        let (k, v) = pair.split_once('=').unwrap_or((pair, ""));
        if TARGETS.contains(&k) {
            let Ok(x) = v.trim().parse::<f64>() else {
                return emit_invalid(invalid(k, &format!("{k} = {v}: not a number")));
            };
            if !x.is_finite() || (k != "theta_deg" && x < 0.0) {
                return emit_invalid(invalid(
                    k,
                    &format!(
                        "{k} = {v}: must be a finite number{}",
                        if k == "theta_deg" { "" } else { " ≥ 0" }
                    ),
                ));
            }
            target = Some(match k {
                "theta_deg" => Target::ThetaDeg(x),
                "tip_mm" => Target::TipMm(x),
                _ => Target::BlockedForceMn(x),
            });
        } else {
            rest.push(pair);
        }
    }
    let Some(target) = target else {
        return emit_invalid(invalid(
            "target",
            "give one of theta_deg, tip_mm, blocked_force_mN",
        ));
    };
    let state = match read_query(Some(&rest.join("&"))) {
        Ok(s) => s,
        Err(v) => return emit_invalid(v),
    };
    let model = match state.params.model(state.scene) {
        Ok(m) => m,
        Err(e) => return emit_invalid(invalid(&e.key, &e.to_string())),
    };
    let r = model.inverse(target, &state.solver_options());
    let deg = r.theta_rad.map(f64::to_degrees);
    let out = match r.refusal {
        None => json!({ "status": "ok", "V_kV": r.v_kv, "theta_deg": deg }),
        Some(reason) => {
            let why = reason.message();
            json!({ "status": "impossible", "V_kV": r.v_kv.map_or(Value::Null, |v| json!(v)), "theta_deg": deg, "reason": reason, "message": why })
        }
    };
    outln!("{out}");
    ExitCode::SUCCESS
}
