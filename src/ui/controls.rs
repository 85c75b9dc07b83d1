//! The parameter controls: one slider + number field per schema entry,
//! grouped; the `bend_len` choice; the V-axis range; the effects; presets.

use leptos::prelude::*;

use super::presets::PRESETS;
use super::state::{Design, Effects, LinkSignals, VMax};
use crate::model::params::{fmt_num, BendLength, Group, ParamSpec, SPECS};
use crate::model::Effect as PhysEffect;
use crate::share::V1_DEFAULTS;

/// Accessible label of a parameter: "V (kV)", or the bare key if unitless.
pub fn field_label(spec: &ParamSpec) -> String {
    if spec.unit.is_empty() {
        spec.key.to_string()
    } else {
        format!("{} ({})", spec.key, spec.unit)
    }
}

/// One numeric parameter: a labelled slider and a number field with its
/// unit, both built from the schema. Text that does not parse or is out of
/// range is flagged on the field (aria-invalid and a message naming the
/// range) and not applied; Escape restores the applied value.
#[component]
pub fn ParamField(
    /// The parameter's schema entry (key, unit, ranges, accessors).
    spec: &'static ParamSpec,
) -> impl IntoView {
    let Design(design) = expect_context::<Design>();
    let value = Memo::new(move |_| design.with(|p| (spec.get)(p)));
    let text = RwSignal::new(fmt_num(value.get_untracked()));
    let error = RwSignal::new(None::<String>);
    // A change from elsewhere (slider, preset) rewrites the text, unless
    // the text already reads as that value (the user is typing it).
    Effect::new(move |_| {
        let v = value.get();
        if text.with_untracked(|t| spec.parse(t).ok()) != Some(v) {
            text.set(fmt_num(v));
        }
        error.set(None);
    });
    let apply = move |v: f64| {
        if value.get_untracked() != v {
            design.update(|p| (spec.set)(p, v));
        }
    };
    let on_text = move |ev: leptos::ev::Event| {
        let t = event_target_value(&ev);
        match spec.parse(&t) {
            Ok(v) => {
                error.set(None);
                text.set(t);
                apply(v);
            }
            Err(e) => {
                text.set(t);
                error.set(Some(e.to_string()));
            }
        }
    };
    let on_key = move |ev: leptos::ev::KeyboardEvent| {
        if ev.key() == "Escape" {
            text.set(fmt_num(value.get_untracked()));
            error.set(None);
        }
    };
    let on_slider = move |ev: leptos::ev::Event| {
        if let Ok(v) = event_target_value(&ev).parse::<f64>() {
            if let Ok(v) = spec.check(v) {
                apply(v);
            }
        }
    };
    let label = field_label(spec);
    let id = format!("param-{}", spec.key);
    let err_id = format!("err-{}", spec.key);
    let invalid = move || error.with(Option::is_some);
    view! {
        <div class="field" class:invalid=invalid>
            <div class="field-head">
                <label for=id.clone()>
                    <span class="key">{spec.key}</span>
                    {(!spec.unit.is_empty()).then(|| view! { <span class="unit">" ("{spec.unit}")"</span> })}
                </label>
                <span class="desc">{spec.label}</span>
            </div>
            <div class="field-row">
                <input
                    type="range"
                    data-testid=format!("slider-{}", spec.key)
                    aria-label=label.clone()
                    min=fmt_num(spec.slider_min)
                    max=fmt_num(spec.slider_max)
                    step=fmt_num(spec.step)
                    prop:value=move || fmt_num(value.get())
                    on:input=on_slider
                />
                <input
                    type="text"
                    inputmode="decimal"
                    autocomplete="off"
                    spellcheck="false"
                    id=id
                    data-testid=format!("param-{}", spec.key)
                    aria-label=label
                    aria-invalid=move || if invalid() { "true" } else { "false" }
                    aria-describedby=err_id
                    prop:value=move || text.get()
                    on:input=on_text
                    on:keydown=on_key
                />
            </div>
            <FieldError key=spec.key.to_string() error=error />
        </div>
    }
}

/// The message under a field whose text was rejected: `id="err-KEY"` (the
/// field's `aria-describedby` points here), `data-testid="error-KEY"`,
/// hidden while the text is valid.
#[component]
pub fn FieldError(
    /// The field's key.
    key: String,
    /// The rejection message, None while the text is valid.
    error: RwSignal<Option<String>>,
) -> impl IntoView {
    view! {
        <p
            class="error"
            id=format!("err-{key}")
            data-testid=format!("error-{key}")
            aria-live="polite"
            hidden=move || error.with(Option::is_none)
        >
            {move || error.get().unwrap_or_default()}
        </p>
    }
}

/// A titled group of parameter fields, in schema order, followed by any
/// extra controls given as children.
#[component]
pub fn ParamGroup(
    /// Which schema group to show.
    group: Group,
    /// Heading of the group.
    title: &'static str,
    /// Extra controls after the schema fields.
    #[prop(optional)]
    children: Option<Children>,
) -> impl IntoView {
    let fields = SPECS
        .iter()
        .filter(|s| s.group == group)
        .map(|s| view! { <ParamField spec=s /> })
        .collect_view();
    view! {
        <fieldset class="group">
            <legend>{title}</legend>
            {fields}
            {children.map(|c| c())}
        </fieldset>
    }
}

/// The `bend_len` choice: which length divides K in Eq. 16.
#[component]
pub fn BendLenField() -> impl IntoView {
    let Design(design) = expect_context::<Design>();
    let current = move || design.with(|p| p.bend_len.key());
    let on_change = move |ev: leptos::ev::Event| {
        if let Ok(b) = BendLength::parse(&event_target_value(&ev)) {
            design.update(|p| p.bend_len = b);
        }
    };
    view! {
        <div class="field">
            <div class="field-head">
                <label for="param-bend_len"><span class="key">"bend_len"</span></label>
                <span class="desc">"Length in K = Y·I_U / L (Eq. 16)"</span>
            </div>
            <select
                id="param-bend_len"
                data-testid="param-bend_len"
                aria-label="bend_len"
                prop:value=current
                on:change=on_change
            >
                <option value="deformed" selected=move || current() == "deformed">
                    "deformed: L = l(θ), as printed"
                </option>
                <option value="opp" selected=move || current() == "opp">
                    "opp: L = l_opp (fixed)"
                </option>
            </select>
        </div>
    }
}

/// Right end of the θ–V chart, kV: a number field (1–100 kV).
#[component]
pub fn VMaxField() -> impl IntoView {
    let VMax(v_max) = expect_context::<VMax>();
    let text = RwSignal::new(fmt_num(v_max.get_untracked()));
    let error = RwSignal::new(None::<String>);
    Effect::new(move |_| {
        let v = v_max.get();
        if text.with_untracked(|t| t.trim().parse::<f64>().ok()) != Some(v) {
            text.set(fmt_num(v));
        }
    });
    let on_input = move |ev: leptos::ev::Event| {
        let t = event_target_value(&ev);
        // The same range a link may set (one schema for both).
        let (lo, hi) = crate::share::VMAX_RANGE;
        match t.trim().parse::<f64>() {
            Ok(v) if (lo..=hi).contains(&v) => {
                error.set(None);
                v_max.set(v);
            }
            _ => error.set(Some(format!(
                "V_max = {}: must be ≥ {} and ≤ {} kV",
                t.trim(),
                fmt_num(lo),
                fmt_num(hi)
            ))),
        }
        text.set(t);
    };
    let invalid = move || error.with(Option::is_some);
    view! {
        <div class="field" class:invalid=invalid>
            <div class="field-head">
                <label for="param-V_max">
                    <span class="key">"V_max"</span>
                    <span class="unit">" (kV)"</span>
                </label>
                <span class="desc">"Right end of the θ–V chart"</span>
            </div>
            <div class="field-row">
                <input
                    type="text"
                    inputmode="decimal"
                    id="param-V_max"
                    data-testid="param-V_max"
                    aria-label="V_max (kV)"
                    aria-invalid=move || if invalid() { "true" } else { "false" }
                    aria-describedby="err-V_max"
                    prop:value=move || text.get()
                    on:input=on_input
                />
            </div>
            <FieldError key="V_max".to_string() error=error />
        </div>
    }
}

/// One checkbox per physical effect: switch one off to see its role.
#[component]
pub fn EffectsPanel() -> impl IntoView {
    let Effects(scene) = expect_context::<Effects>();
    let boxes = PhysEffect::ALL
        .into_iter()
        .map(|e| {
            let on_change = move |ev: leptos::ev::Event| {
                let on = event_target_checked(&ev);
                scene.update(|s| s.set(e, on));
            };
            view! {
                <label class="check">
                    <input
                        type="checkbox"
                        data-testid=format!("effect-{}", e.key())
                        prop:checked=move || scene.with(|s| s.has(e))
                        on:change=on_change
                    />
                    {e.label()}
                </label>
            }
        })
        .collect_view();
    view! {
        <fieldset class="group">
            <legend>"Effects (Eq. 17 terms)"</legend>
            {boxes}
        </fieldset>
    }
}

/// Preset menu and Reset. Choosing a preset replaces the design; Reset
/// restores everything a link holds (design, effects, solver options, V_max
/// and the plot resolutions) to the link format's defaults.
#[component]
pub fn PresetBar() -> impl IntoView {
    let Design(design) = expect_context::<Design>();
    let link = expect_context::<LinkSignals>();
    let chosen = RwSignal::new(String::new());
    let on_change = move |ev: leptos::ev::Event| {
        let key = event_target_value(&ev);
        if let Some(p) = PRESETS.iter().find(|p| p.key == key) {
            design.set(p.params);
        }
        // Back to the placeholder, so the same preset can be chosen again.
        chosen.set(String::new());
    };
    let reset = move |_| link.set(&V1_DEFAULTS);
    view! {
        <div class="presets">
            <label for="preset" class="visually-hidden">"Preset"</label>
            <select id="preset" data-testid="preset" prop:value=move || chosen.get() on:change=on_change>
                <option value="">"Load a preset…"</option>
                {PRESETS
                    .iter()
                    .map(|p| view! { <option value=p.key>{p.label}</option> })
                    .collect_view()}
            </select>
            <button type="button" data-testid="reset" on:click=reset>"Reset"</button>
        </div>
    }
}
