//! `dea table1 [QUERY]`: Supplementary Table 1 (the nine cited underwater
//! DEAs' bending angles and speeds, labelled and marked `~` as the SI
//! prints them) as JSON rows, with this design's θ at its limit voltage,
//! min(V_breakdown, V_pull-in), as the last row ("this design").

use std::process::ExitCode;

use dea::design::optimize::{objective, scene_for};
use dea::design::table1::{TABLE1, THIS_DESIGN};
use serde_json::{json, Value};

use super::cli::{emit_invalid, invalid, read_query};

pub fn run(args: &[String]) -> ExitCode {
    if args.len() > 1 {
        return emit_invalid(invalid("args", "table1 takes at most one QUERY"));
    }
    let state = match read_query(args.first()) {
        Ok(s) => s,
        Err(v) => return emit_invalid(v),
    };
    if let Err(e) = state.params.validate() {
        return emit_invalid(invalid(&e.key, &e.to_string()));
    }
    let mut rows: Vec<Value> = TABLE1
        .iter()
        .map(|r| {
            json!({
                "label": r.label,
                "source": "SI Table 1",
                "reference": r.reference,
                "bending_angle_deg": r.bending_angle_deg,
                "bending_angle_text": r.bending_angle_text,
                "bending_angle_estimated": r.bending_angle_estimated,
                "speed_pct_per_s": r.speed_pct_per_s,
                "speed_text": r.speed_text,
                "speed_estimated": r.speed_estimated,
                "note": r.note,
                "citation": r.citation,
            })
        })
        .collect();
    let scene = scene_for(state.scene);
    let o = objective(&state.params, scene, None, &state.solver_options());
    let deg = o.map(|o| o.theta_rad.to_degrees());
    rows.push(json!({
        "label": THIS_DESIGN,
        "source": "model",
        "bending_angle_deg": deg,
        "bending_angle_text": deg.map(|d| format!("{d:.1}")),
        "bending_angle_estimated": false,
        "limit_kV": o.map(|o| o.limit_kv),
        "limited_by": o.map(|o| o.by.key()),
        "scene": scene.def().key,
    }));
    outln!("{}", json!({ "status": "ok", "rows": rows }));
    ExitCode::SUCCESS
}
