//! `dea sensitivity QUERY`: ∂ln θ/∂ln p for every parameter in use at the
//! query's state (implicit function theorem), dθ/dp, and the first-order
//! σ_θ for the default relative uncertainties.

use std::process::ExitCode;

use dea::analysis::Solution;

use super::cli::{emit_invalid, invalid, read_query};

pub fn run(args: &[String]) -> ExitCode {
    if args.len() > 1 {
        return emit_invalid(invalid("args", "sensitivity takes at most one QUERY"));
    }
    let state = match read_query(args.first()) {
        Ok(s) => s,
        Err(v) => return emit_invalid(v),
    };
    let model = match state.params.model(state.scene) {
        Ok(m) => m,
        Err(e) => return emit_invalid(invalid(&e.key, &e.to_string())),
    };
    let v = state.params.v_kv;
    let Solution::Ok(st) = model.solve(v, &state.solver_options()) else {
        return emit_invalid(invalid(
            "V",
            "no equilibrium at this voltage: no sensitivities",
        ));
    };
    let sens = model.sensitivities(&state.params, v, st.theta_rad);
    let out = dea::export::sensitivity_json(st.theta_deg, &sens);
    outln!("{out}");
    ExitCode::SUCCESS
}
