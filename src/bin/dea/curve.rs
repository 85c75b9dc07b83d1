//! `dea curve theta-v|energy|force|materials [QUERY] [--format json|csv]`:
//! the data of one of the page's charts, from the same analysis functions
//! the page draws ([`dea::analysis::curves`]), for the link's design,
//! scene and view (`vmax`, `npts`, `nth`, `tol`, `method`):
//!
//! * `theta-v`: θ against V over 0..=vmax at npts voltages, with the
//!   approach to the branch's end ([`theta_v_curve`]);
//! * `energy`: the energy terms ΔU against θ at the query's V, nth angles
//!   over the range the page's energy chart opens on ([`energy_curves`]);
//! * `force`: the tip force F(θ) that holds each angle at V, the work
//!   curve (a scene with `tip_load`; [`force_curve_of`]);
//! * `materials`: the θ–V curve of every material preset, each to its own
//!   limit ([`materials_overlay`]).
//!
//! JSON (the default) is the whole curve with `status` and `curve`; CSV
//! its points (`export::theta_v_csv`, `energy_csv`, `force_csv`,
//! `materials_csv`).

use std::process::ExitCode;

use dea::analysis::curves::{
    energy_curves, force_curve_of, materials_overlay, theta_v_curve, MATERIALS_MAX_STEPS,
};
use dea::analysis::{BranchEnd, Solution};
use dea::model::effects::Effect;
use dea::share::LinkState;
use serde::Serialize;
use serde_json::Value;

use super::cli::{invalid, print_or_invalid, read_query, Flags};

/// The curves `dea curve` prints, by name.
pub const CURVES: &[&str] = &["theta-v", "energy", "force", "materials"];

pub fn run(args: &[String]) -> ExitCode {
    print_or_invalid(go(args))
}

fn go(args: &[String]) -> Result<String, Value> {
    let which = args.first().map(String::as_str).unwrap_or("");
    if !CURVES.contains(&which) {
        return Err(invalid(
            "curve",
            &format!(
                "dea curve needs one of {} first (got `{which}`)",
                CURVES.join(", ")
            ),
        ));
    }
    let f = Flags::parse(&args[1..], &["--format"], &[])?;
    let csv = f.csv_format()?;
    let state = read_query(f.query)?;
    curve(which, &state, csv)
}

/// The text `dea curve <which> --format json|csv` prints for `state`.
pub fn curve(which: &str, state: &LinkState, csv: bool) -> Result<String, Value> {
    let (p, scene, view) = (&state.params, state.scene, &state.view);
    let opts = state.solver_options();
    let model = p
        .model(scene)
        .map_err(|e| invalid(&e.key, &e.to_string()))?;
    match which {
        "theta-v" => {
            let c = theta_v_curve(&model, view.vmax, view.npts, &opts);
            Ok(if csv {
                dea::export::theta_v_csv(&c)
            } else {
                json(which, &c)
            })
        }
        "energy" => {
            // The range the page's energy chart opens on: around the
            // equilibrium at V, or past the branch's end without one.
            let sol = model.solve(p.v_kv, &opts);
            let (st, end) = match &sol {
                Solution::Ok(st) => (Some(st), BranchEnd::NoLoad),
                Solution::NoEquilibrium { end, .. } => (None, *end),
            };
            let hi = dea::plot::energy::held_range_rad(None, st, &end);
            let c = energy_curves(&model, p.v_kv, hi, view.nth, st.map(|s| s.theta_rad));
            Ok(if csv {
                dea::export::energy_csv(&c)
            } else {
                json(which, &c)
            })
        }
        "force" => {
            if !scene.has(Effect::TipLoad) {
                return Err(invalid(
                    "scene",
                    "the force curve needs the tip load (scene=gripper, or tip_load in effects)",
                ));
            }
            let c = force_curve_of(p, scene, &opts).ok_or_else(|| {
                invalid(
                    "V",
                    "no finite blocked force at this voltage: no force curve",
                )
            })?;
            Ok(if csv {
                dea::export::force_csv(&c)
            } else {
                json(which, &c)
            })
        }
        _ => {
            let steps = view.npts.min(MATERIALS_MAX_STEPS);
            let o = materials_overlay(p, scene, view.vmax, steps, &opts);
            Ok(if csv {
                dea::export::materials_csv(&o)
            } else {
                json(which, &o)
            })
        }
    }
}

/// `{"status":"ok","curve":<which>, …the curve's fields}` and a newline.
fn json(which: &str, data: &impl Serialize) -> String {
    let mut v = serde_json::to_value(data).expect("curve data serialises");
    if let Value::Object(m) = &mut v {
        m.insert("status".into(), "ok".into());
        m.insert("curve".into(), which.into());
    }
    format!("{v}\n")
}
