//! A target field and its answer: the voltage for a target θ or tip
//! displacement ([`crate::model::Model::inverse`]), or why there is none.

use leptos::prelude::*;

use crate::design::inverse::{Inverse, Refusal};
use crate::plot::format::{clip, sig};
use crate::ui::controls::FieldError;
use crate::ui::state::Derived;

/// Reads a target field: empty is no target; else a finite number, ≥ 0
/// unless `signed`.
fn parse_target(t: &str, what: &str, signed: bool) -> Result<Option<f64>, String> {
    let t = t.trim();
    if t.is_empty() {
        return Ok(None);
    }
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() && (signed || v >= 0.0) && v.abs() <= 1e7 => Ok(Some(v)),
        _ => Err(format!(
            "{what} = {}: must be a number{}, up to 1e7, or empty for none",
            clip(t, 24),
            if signed { "" } else { " ≥ 0" }
        )),
    }
}

/// What a target's answer says, in words.
fn answer_text(r: &Inverse, limit_kv: Option<f64>) -> String {
    match (r.refusal, r.v_kv) {
        (None, Some(v)) => {
            let t = r.theta_rad.map(f64::to_degrees);
            match t {
                Some(t) => format!("V = {} kV (θ = {}°)", sig(v, 5), sig(t, 5)),
                None => format!("V = {} kV", sig(v, 5)),
            }
        }
        (Some(Refusal::Breakdown), Some(v)) => format!(
            "Impossible: {} (it needs {} kV{}).",
            Refusal::Breakdown.message(),
            sig(v, 4),
            limit_kv
                .map(|b| format!(", breakdown at {} kV", sig(b, 4)))
                .unwrap_or_default()
        ),
        (Some(why), _) => format!("Impossible: {}.", why.message()),
        (None, None) => "—".into(),
    }
}

/// The refusal's key as the CLI prints it (`pull_in`, …).
fn reason_key(r: Refusal) -> String {
    serde_json::to_value(r)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default()
}

/// One target field and its answer.
#[component]
pub(super) fn TargetField(
    /// Test id and key of the field (`target-theta`, `target-tip`).
    id: &'static str,
    /// The label ("target θ").
    label: &'static str,
    /// Unit shown after the field.
    unit: &'static str,
    /// Test id of the answer (`target-v`, `target-tip-v`).
    answer_id: &'static str,
    /// Whether negative values are allowed.
    signed: bool,
    /// The target signal and its answer.
    target: RwSignal<Option<f64>>,
    answer: Memo<Option<Inverse>>,
) -> impl IntoView {
    let d = expect_context::<Derived>();
    let text = RwSignal::new(String::new());
    let error = RwSignal::new(None::<String>);
    let on_input = move |ev: leptos::ev::Event| {
        let t = event_target_value(&ev);
        match parse_target(&t, label, signed) {
            Ok(v) => {
                error.set(None);
                target.set(v);
            }
            // Not a target: no answer either (the previous one would be
            // read as this text's).
            Err(e) => {
                error.set(Some(e));
                target.set(None);
            }
        }
        text.set(t);
    };
    let breakdown_kv = move || {
        d.limits
            .with(|l| l.as_ref().and_then(|l| l.breakdown.and_then(|b| b.v_kv)))
    };
    let shown = move || answer.get().map(|r| answer_text(&r, breakdown_kv()));
    let ok = move || answer.with(|r| r.as_ref().is_some_and(|r| r.refusal.is_none()));
    view! {
        <div class="target-row">
            <label for=id class="tool-label">{label}</label>
            <input
                type="text"
                inputmode="decimal"
                id=id
                data-testid=id
                class="target-field"
                autocomplete="off"
                placeholder="none"
                aria-invalid=move || if error.with(Option::is_some) { "true" } else { "false" }
                aria-describedby=format!("err-{id} {answer_id}")
                prop:value=move || text.get()
                on:input=on_input
            />
            <span class="unit">{unit}</span>
            <output
                id=answer_id
                data-testid=answer_id
                class="target-answer"
                class:warn=move || answer.with(|r| r.as_ref().is_some_and(|r| r.refusal.is_some()))
                data-value=move || {
                    answer.get().filter(|_| ok()).and_then(|r| r.v_kv).map(|v| format!("{v}"))
                }
                data-reason=move || answer.get().and_then(|r| r.refusal).map(reason_key)
                aria-live="polite"
            >
                {move || shown()}
            </output>
        </div>
        <FieldError key=id.to_string() error=error />
    }
}
