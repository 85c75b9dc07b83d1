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

/// An energy's symbol, as its effect's legend names its ΔU series
/// (`U_strain`, `U_bend`, `U_load`, …): the readout's label, and its test
/// id as `u-strain`, `u-bend`, `u-load`.
pub fn energy_symbol(e: Effect) -> &'static str {
    e.legend().trim_start_matches('Δ')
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
];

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
            view! {
                <div class="readout">
                    <dt>{r.label}</dt>
                    <dd data-testid=r.testid data-value=exact>{move || value()}</dd>
                </div>
            }
        })
        .collect_view();
    // One readout per energy of the registry (shown while its effect is
    // on), then the total: the terms on the page are the terms summed.
    let Effects(scene) = expect_context::<Effects>();
    let energy_row = move |testid: String, label: &'static str, of: Option<Effect>| {
        let u = move || {
            sol.with(|s| match s {
                Ok(Solution::Ok(st)) => Some(match of {
                    Some(e) => st.energy(e),
                    None => Some(st.u_total_j),
                }),
                _ => None,
            })
        };
        let value = move || match u() {
            Some(Some(u)) => eng(u, "J", 4),
            Some(None) => "off".to_string(),
            None => "no equilibrium".to_string(),
        };
        // The exact value in J (shortest round-trip form), as θ has.
        let exact = move || u().flatten().map(|u| format!("{u}"));
        let off = move || of.is_some_and(|e| scene.with(|s| !s.has(e)));
        view! {
            <div class="readout" hidden=move || off()>
                <dt>{label}</dt>
                <dd data-testid=testid data-value=move || exact()>{move || value()}</dd>
            </div>
        }
    };
    let energies = Effect::ALL
        .into_iter()
        .filter(|e| e.has_energy())
        .map(|e| {
            let symbol = energy_symbol(e);
            let id = format!("u-{}", symbol.trim_start_matches("U_"));
            energy_row(id, symbol, Some(e))
        })
        .chain(std::iter::once(energy_row(
            "u-total".into(),
            "U_total",
            None,
        )))
        .collect_view();
    view! {
        <section class="readouts" aria-label="Equilibrium">
            <p class="status" class:warn=move || !ok() || past().is_some() data-testid="status" data-past-limit=move || past().is_some().then_some("1") role="status">
                {move || status()}
            </p>
            <dl class="readout-grid">{rows} {energies}</dl>
        </section>
    }
}
