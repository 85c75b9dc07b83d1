//! The numbers of the current equilibrium. Every value comes from the
//! model's [`State`]; without an equilibrium the branch end is described
//! in words instead.

use leptos::prelude::*;

use super::state::{Derived, Effects};
use crate::analysis::{Solution, State};
use crate::model::Effect;
use crate::plot::format::{eng, sig};

/// One readout: test id, label, and how to show it from a state.
struct Row {
    testid: &'static str,
    label: &'static str,
    show: fn(&State) -> String,
}

fn energy(u: Option<f64>) -> String {
    u.map_or_else(|| "off".to_string(), |u| eng(u, "J", 4))
}

const ROWS: &[Row] = &[
    Row {
        testid: "theta-deg",
        label: "θ",
        show: |s| format!("{}°", sig(s.theta_deg, 4)),
    },
    Row {
        testid: "lambda1",
        label: "λ1",
        show: |s| sig(s.lambda1, 5),
    },
    Row {
        testid: "radius",
        label: "R",
        show: |s| {
            s.radius_m
                .map_or("∞ (flat)".to_string(), |r| eng(r, "m", 4))
        },
    },
    Row {
        testid: "tip",
        label: "tip displacement",
        show: |s| eng(s.tip_displacement_m, "m", 4),
    },
    Row {
        testid: "field",
        label: "field V/h_a",
        show: |s| format!("{} V/µm", sig(s.field_v_per_m * 1e-6, 4)),
    },
    Row {
        testid: "capacitance",
        label: "C",
        show: |s| eng(s.capacitance_f, "F", 4),
    },
    Row {
        testid: "u-strain",
        label: "U_strain",
        show: |s| energy(s.energy(Effect::Strain)),
    },
    Row {
        testid: "u-electric",
        label: "U_electric",
        show: |s| energy(s.energy(Effect::Electric)),
    },
    Row {
        testid: "u-bend",
        label: "U_bend",
        show: |s| energy(s.energy(Effect::Bending)),
    },
    Row {
        testid: "u-total",
        label: "U_total",
        show: |s| eng(s.u_total_j, "J", 4),
    },
];

/// The effect an energy readout belongs to: shown only while it is on.
fn owner(testid: &str) -> Option<Effect> {
    match testid {
        "u-strain" => Some(Effect::Strain),
        "u-electric" => Some(Effect::Electric),
        "u-bend" => Some(Effect::Bending),
        _ => None,
    }
}

/// The status line and the grid of readouts.
#[component]
pub fn Readouts() -> impl IntoView {
    let derived = expect_context::<Derived>();
    let sol = derived.solution;
    let status = move || {
        sol.with(|s| match s {
            Ok(Solution::Ok(st)) => {
                let coil = if st.coiled {
                    format!(" The film coils {:.1} turns.", st.theta_deg / 360.0)
                } else {
                    String::new()
                };
                format!(
                    "Stable equilibrium at {} kV ({}).{coil}",
                    sig(st.v_kv, 4),
                    st.stop.describe()
                )
            }
            Ok(Solution::NoEquilibrium { end, .. }) => {
                let mut t = end.describe();
                if let Some(c) = t.get_mut(0..1) {
                    c.make_ascii_uppercase();
                }
                format!("No equilibrium: {t}.")
            }
            Err(e) => format!("Invalid design: {e}"),
        })
    };
    let ok = move || sol.with(|s| matches!(s, Ok(Solution::Ok(_))));
    // At or past the design's limit (breakdown or pull-in), the status warns.
    let past = move || {
        let v = derived.v_kv.get();
        derived
            .limits
            .with(|l| l.as_ref().and_then(|l| super::scenes::past_limit(l, v)))
    };
    let status = move || match past() {
        Some(w) => format!("{} {w}", status()),
        None => status(),
    };
    let rows = ROWS
        .iter()
        .map(|r| {
            let show = r.show;
            let value = move || {
                sol.with(|s| match s {
                    Ok(Solution::Ok(st)) => show(st),
                    _ => "no equilibrium".to_string(),
                })
            };
            // θ also carries its exact value (shortest round-trip form),
            // so tests can compare it digit for digit with the CLI.
            let exact = (r.testid == "theta-deg").then_some(move || {
                sol.with(|s| match s {
                    Ok(Solution::Ok(st)) => Some(format!("{}", st.theta_deg)),
                    _ => None,
                })
            });
            let Effects(scene) = expect_context::<Effects>();
            let owner = owner(r.testid);
            let off = move || owner.is_some_and(|e| scene.with(|s| !s.has(e)));
            view! {
                <div class="readout" hidden=off>
                    <dt>{r.label}</dt>
                    <dd data-testid=r.testid data-value=exact>{value}</dd>
                </div>
            }
        })
        .collect_view();
    view! {
        <section class="readouts" aria-label="Equilibrium">
            <p class="status" class:warn=move || !ok() || past().is_some() data-testid="status" data-past-limit=move || past().is_some().then_some("1") role="status">
                {status}
            </p>
            <dl class="readout-grid">{rows}</dl>
        </section>
    }
}
