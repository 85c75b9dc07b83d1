//! The parameter controls: one slider + number field per schema entry,
//! grouped; the `bend_len` choice; the V-axis range; the effects; presets.

use leptos::prelude::*;

use crate::ui::erased::{effect, memo};

use super::ghost::Ghost;
use super::presets::PRESETS;
use super::state::{Design, DesignNoV, Effects, FieldValues, LinkSignals, VMax};
use crate::model::materials::MATERIALS;
use crate::model::params::{fmt_num, BendLength, ChoiceSpec, Group, ParamSpec, CHOICES, SPECS};
use crate::model::Effect as PhysEffect;
use crate::plot::format::clip;
use crate::share::V1_DEFAULTS;

/// Accessible label of a parameter: "V (kV)", or the bare key if unitless.
pub fn field_label(spec: &ParamSpec) -> String {
    if spec.unit.is_empty() {
        spec.key.to_string()
    } else {
        format!("{} ({})", spec.key, spec.unit)
    }
}

/// Whether a parameter's slider is logarithmic: its range spans two
/// decades or more (thicknesses 0.001–5 mm, the chamber width 1–100 mm),
/// where a linear slider would give the lowest decade a few pixels.
pub fn log_slider(spec: &ParamSpec) -> bool {
    spec.slider_min > 0.0 && spec.slider_max / spec.slider_min >= 100.0
}

/// Steps of a log slider, in log10 units: 0.001 decade = 0.23 % per
/// arrow key, finer than the 4 significant figures a position is rounded to
/// over most of the range.
const LOG_STEP: f64 = 0.001;

/// A log slider's position for value `v` (log10, clamped to the slider).
fn log_position(spec: &ParamSpec, v: f64) -> f64 {
    v.clamp(spec.slider_min, spec.slider_max).log10()
}

/// The value at a log slider's position, to 4 significant figures, so a
/// drag gives 0.2512 mm rather than 0.25118864315095796 mm.
fn log_value(pos: f64) -> f64 {
    let v = 10f64.powf(pos);
    format!("{v:.3e}").parse().unwrap_or(v)
}

/// Whether `text`, which does not (yet) give a valid value of `spec`,
/// could become one by typing more at its end: digits or a decimal point
/// (so "0." and "0.00" for h_a0 ≥ 0.001 mm can, "150" for V ≤ 100 kV and
/// "-1" for V ≥ 0 cannot), or the digits of an exponent being typed. Such
/// text is flagged only when the field is left or Enter is pressed.
pub fn may_complete(text: &str, spec: &ParamSpec) -> bool {
    let t = text.trim();
    if t.is_empty() || matches!(t, "-" | "+" | "." | "-." | "+.") {
        return true;
    }
    if let Some(i) = t.find(['e', 'E']) {
        // An exponent being typed ("1e", "1e-", "1e-1"): the mantissa must
        // be a number; what the exponent becomes is open.
        let (m, e) = (&t[..i], &t[i + 1..]);
        let digits = e.trim_start_matches(['-', '+']);
        let Ok(mant) = m.parse::<f64>() else {
            return false;
        };
        if !digits.chars().all(|c| c.is_ascii_digit()) || digits.len() > 3 {
            return false;
        }
        if digits.is_empty() {
            return true;
        }
        // Exponents reachable by typing one or two more digits.
        let neg = e.starts_with('-');
        let e0: i32 = digits.parse().unwrap_or(0);
        let reachable = (0..10)
            .map(|d| e0 * 10 + d)
            .chain((0..100).map(|d| e0 * 100 + d));
        return reachable.filter(|x| *x <= 400).any(|x| {
            let v = mant * 10f64.powi(if neg { -x } else { x });
            v >= spec.min && v <= spec.max
        });
    }
    let neg = t.starts_with('-');
    let body = t.trim_start_matches(['-', '+']);
    if body.matches('.').count() > 1 || !body.chars().all(|c| c.is_ascii_digit() || c == '.') {
        return false;
    }
    let Ok(mag) = format!("{body}0").parse::<f64>() else {
        return false;
    };
    let mag = if body.contains('.') { mag } else { mag / 10.0 };
    // Magnitudes reachable by appending: with a point, [m, m + 10^-k]
    // (k decimals typed); without, [m·10ⁿ, (m + 1)·10ⁿ] for n more
    // digits (then a point and more). n ≤ 6 covers every range in SPECS.
    let intervals: Vec<(f64, f64)> = match body.split_once('.') {
        Some((_, dec)) => vec![(mag, mag + 10f64.powi(-(dec.len() as i32)))],
        None => (0..=6)
            .map(|n| (mag * 10f64.powi(n), (mag + 1.0) * 10f64.powi(n)))
            .collect(),
    };
    intervals.into_iter().any(|(a, b)| {
        let (lo, hi) = if neg { (-b, -a) } else { (a, b) };
        hi >= spec.min && lo <= spec.max
    })
}

/// The rejection message for `text` typed into `spec`'s field: the text
/// as typed (shortened, so a 309-digit number cannot widen the panel),
/// then what is allowed.
fn rejection(spec: &ParamSpec, text: &str, message: &str) -> String {
    format!("{} = {}: {}", spec.key, clip(text, 24), message)
}

/// One numeric parameter: a labelled slider and a number field with its
/// unit, both built from the schema. Text that does not parse or is out of
/// range is flagged on the field (aria-invalid and a message naming the
/// range) and not applied; text that could still become valid as typing
/// goes on ("0." on the way to 0.003) is flagged only when the field is
/// left. Escape restores the applied value.
#[component]
pub fn ParamField(
    /// The parameter's schema entry (key, unit, ranges, accessors).
    spec: &'static ParamSpec,
) -> impl IntoView {
    let Design(design) = expect_context::<Design>();
    let value = expect_context::<FieldValues>().value(spec);
    let text = RwSignal::new(fmt_num(value.get_untracked()));
    let error = RwSignal::new(None::<String>);
    // A message held back while the text may still become valid.
    let pending = StoredValue::new(None::<String>);
    // A change from elsewhere (slider, preset) rewrites the text, unless
    // the text already reads as that value (the user is typing it).
    effect(move |_| {
        let v = value.get();
        if text.with_untracked(|t| spec.parse(t).ok()) != Some(v) {
            text.set(fmt_num(v));
        }
        error.set(None);
        pending.set_value(None);
    });
    let apply = move |v: f64| {
        if value.get_untracked() != v {
            design.update(|p| spec.put(p, v));
        }
    };
    let on_text = move |ev: leptos::ev::Event| {
        let t = event_target_value(&ev);
        match spec.parse(&t) {
            Ok(v) => {
                error.set(None);
                pending.set_value(None);
                text.set(t);
                apply(v);
            }
            Err(e) => {
                let msg = rejection(spec, &t, &e.message);
                text.set(t.clone());
                if may_complete(&t, spec) {
                    error.set(None);
                    pending.set_value(Some(msg));
                } else {
                    pending.set_value(None);
                    error.set(Some(msg));
                }
            }
        }
    };
    // Leaving the field (or Enter) shows a held-back message.
    // A field hidden while it has the focus (its effect switched off, or
    // a choice that no longer uses it) is blurred after it is disposed:
    // then there is nothing to show.
    let flush = move || {
        if let Some(Some(m)) = pending.try_get_value() {
            pending.try_set_value(None);
            error.try_set(Some(m));
        }
    };
    let on_key = move |ev: leptos::ev::KeyboardEvent| match ev.key().as_str() {
        "Escape" => {
            text.set(fmt_num(value.get_untracked()));
            error.set(None);
            pending.set_value(None);
        }
        "Enter" => flush(),
        _ => {}
    };
    let log = log_slider(spec);
    let on_slider = move |ev: leptos::ev::Event| {
        if let Ok(pos) = event_target_value(&ev).parse::<f64>() {
            let v = if log { log_value(pos) } else { pos };
            if let Ok(v) = spec.check(v) {
                apply(v);
            }
        }
    };
    let (s_min, s_max, s_step) = if log {
        (
            fmt_num(spec.slider_min.log10()),
            fmt_num(spec.slider_max.log10()),
            fmt_num(LOG_STEP),
        )
    } else {
        (
            fmt_num(spec.slider_min),
            fmt_num(spec.slider_max),
            fmt_num(spec.step),
        )
    };
    // The slider's position follows the value, but is written only when
    // it would move: while the slider is dragged the browser already shows
    // the position, and rewriting it costs a style and layout pass per
    // input. Within half a step of the shown position, the browser would
    // snap a write back to where it is.
    let slider = NodeRef::<leptos::html::Input>::new();
    let half_step = 0.5 * if log { LOG_STEP } else { spec.step };
    effect(move |_| {
        let v = value.get();
        let pos = if log { log_position(spec, v) } else { v };
        let Some(el) = slider.get() else { return };
        let shown = el.value().parse::<f64>().ok();
        if shown.is_none_or(|s| !((s - pos).abs() < half_step)) {
            el.set_value(&fmt_num(pos));
        }
    });
    let unit = spec.unit;
    let value_text = move || {
        let v = fmt_num(value.get());
        if unit.is_empty() {
            v
        } else {
            format!("{v} {unit}")
        }
    };
    let label = field_label(spec);
    let id = format!("param-{}", spec.key);
    let err_id = format!("err-{}", spec.key);
    let invalid = move || error.with(Option::is_some);
    view! {
        <div class="field" class:invalid=move || invalid()>
            <div class="field-head">
                <label for=id.clone()>
                    <span class="key">{spec.key}</span>
                    {(!spec.unit.is_empty()).then(|| view! { <span class="unit">" ("{spec.unit}")"</span> })}
                </label>
                <span class="desc">
                    {spec.label}
                    {log.then(|| view! { <span class="scale-note">" · log slider"</span> })}
                </span>
            </div>
            <div class="field-row">
                <input
                    type="range"
                    data-testid=format!("slider-{}", spec.key)
                    data-scale=if log { "log" } else { "linear" }
                    aria-label=label.clone()
                    aria-valuetext=move || value_text()
                    min=s_min
                    max=s_max
                    step=s_step
                    node_ref=slider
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
                    on:change=move |_| flush()
                    on:blur=move |_| flush()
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
    /// Controls before the schema fields (the material preset picker and
    /// the choices that decide which fields apply).
    #[prop(optional)]
    lead: Option<Children>,
    /// Extra controls after the schema fields.
    #[prop(optional)]
    children: Option<Children>,
) -> impl IntoView {
    // Only the enabled effects' settings (V and the geometry: always).
    // and, of those, only the ones the current choices use (`mu` only
    // for neo_hookean and gent).
    let Effects(scene) = expect_context::<Effects>();
    let values = expect_context::<FieldValues>();
    // Each field with its `used` signal, looked up once.
    let specs: Vec<(&'static ParamSpec, ReadSignal<bool>)> = SPECS
        .iter()
        .filter(|s| s.group == group)
        .map(|s| (s, values.used(s)))
        .collect();
    let enabled = move |s: &ParamSpec, used: ReadSignal<bool>| {
        scene.with(|sc| s.owner().is_none_or(|e| sc.has(e))) && used.get()
    };
    let fields = specs
        .iter()
        .map(
            |&(s, used)| view! { <Show when=move || enabled(s, used)><ParamField spec=s /></Show> },
        )
        .collect_view();
    let has_extra = children.is_some() || lead.is_some();
    let empty = move || !has_extra && !specs.iter().any(|&(s, used)| enabled(s, used));
    view! {
        <fieldset class=format!("group group-{}", format!("{group:?}").to_lowercase()) hidden=move || empty()>
            <legend>{title}</legend>
            {lead.map(|c| c())}
            {fields}
            {children.map(|c| c())}
        </fieldset>
    }
}

/// One `<select>` per choice of the enabled effects (`model`, `medium`),
/// `data-testid="choice-KEY"`, options from the schema.
#[component]
pub fn ChoiceFields() -> impl IntoView {
    let Effects(scene) = expect_context::<Effects>();
    CHOICES
        .iter()
        .map(|c| {
            let on = move || scene.with(|sc| c.owner().is_none_or(|e| sc.has(e)));
            view! { <Show when=on><ChoiceField spec=c /></Show> }
        })
        .collect_view()
}

/// One choice: a labelled `<select>`.
#[component]
fn ChoiceField(spec: &'static ChoiceSpec) -> impl IntoView {
    let Design(design) = expect_context::<Design>();
    let DesignNoV(no_v) = expect_context::<DesignNoV>();
    let current = memo(move |_| no_v.with(|p| spec.value(p)));
    let on_change = move |ev: leptos::ev::Event| {
        let t = event_target_value(&ev);
        if design.with_untracked(|p| p.choice(spec.key)) != Some(t.as_str()) {
            design.update(|p| {
                // The options are the schema's own: this cannot fail.
                let _ = p.set_choice(spec.key, &t);
            });
        }
    };
    let id = format!("choice-{}", spec.key);
    view! {
        <div class="field">
            <div class="field-head">
                <label for=id.clone()><span class="key">{spec.key}</span></label>
                <span class="desc">{spec.label}</span>
            </div>
            <select
                id=id.clone()
                data-testid=id
                aria-label=spec.key
                prop:value=move || current.get()
                on:change=on_change
            >
                {spec
                    .options
                    .iter()
                    .map(|&(k, label)| {
                        view! { <option value=k selected=move || current.get() == k>{label}</option> }
                    })
                    .collect_view()}
            </select>
        </div>
    }
}

/// The material preset picker (`data-testid="material"`): choosing one
/// applies its model and values. Once any of them is edited, the picker
/// reads "… (modified)" and carries `data-modified="1"`; the link keeps
/// the preset plus the overrides ([`crate::share`]).
#[component]
pub fn MaterialPicker() -> impl IntoView {
    let Design(design) = expect_context::<Design>();
    let DesignNoV(no_v) = expect_context::<DesignNoV>();
    let chosen = memo(move |_| no_v.with(|p| p.material as usize));
    let modified = memo(move |_| no_v.with(|p| p.material().modified(p)));
    let on_change = move |ev: leptos::ev::Event| {
        let Ok(i) = event_target_value(&ev).parse::<usize>() else {
            return;
        };
        if let Some(m) = MATERIALS.get(i) {
            design.update(|p| m.apply(i, p));
        }
    };
    view! {
        <div class="field">
            <div class="field-head">
                <label for="material"><span class="key">"material"</span></label>
                <span class="desc">"Preset: model, constants, ε_r, E_b, density"</span>
            </div>
            <select
                id="material"
                data-testid="material"
                aria-label="material preset"
                data-key=move || MATERIALS[chosen.get().min(MATERIALS.len() - 1)].key
                data-modified=move || if modified.get() { "1" } else { "0" }
                prop:value=move || chosen.get().to_string()
                on:change=on_change
            >
                {MATERIALS
                    .iter()
                    .enumerate()
                    .map(|(i, m)| {
                        let label = move || {
                            if chosen.get() == i && modified.get() {
                                format!("{} (modified)", m.label)
                            } else {
                                m.label.to_string()
                            }
                        };
                        view! {
                            <option value=i.to_string() selected=move || chosen.get() == i>
                                {move || label()}
                            </option>
                        }
                    })
                    .collect_view()}
            </select>
            // Choosing the same option again fires no change: this puts
            // the preset's own values back.
            <button
                type="button"
                class="restore"
                data-testid="material-restore"
                hidden=move || !modified.get()
                on:click=move |_| {
                    let i = chosen.get_untracked();
                    if let Some(m) = MATERIALS.get(i) {
                        design.update(|p| m.apply(i, p));
                    }
                }
            >
                "Restore the preset's values"
            </button>
        </div>
    }
}

/// The `bend_len` choice: which length divides K in Eq. 16.
#[component]
pub fn BendLenField() -> impl IntoView {
    let Design(design) = expect_context::<Design>();
    // A memo: the select and its options are written only when bend_len
    // changes, not on every change of the design.
    let DesignNoV(no_v) = expect_context::<DesignNoV>();
    let current = memo(move |_| no_v.with(|p| p.bend_len.key()));
    let current = move || current.get();
    let on_change = move |ev: leptos::ev::Event| {
        if let Ok(b) = BendLength::parse(&event_target_value(&ev)) {
            design.update(|p| p.bend_len = b);
        }
    };
    view! {
        <div class="field">
            <div class="field-head">
                <label for="param-bend_len"><span class="key">"bend_len"</span></label>
                <span class="desc">{BendLength::LABEL}</span>
            </div>
            <select
                id="param-bend_len"
                data-testid="param-bend_len"
                aria-label="bend_len"
                prop:value=move || current()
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
    effect(move |_| {
        let v = v_max.get();
        if text.with_untracked(|t| t.trim().parse::<f64>().ok()) != Some(v) {
            text.set(fmt_num(v));
        }
    });
    let on_input = move |ev: leptos::ev::Event| {
        let t = event_target_value(&ev);
        // The same rule and words a link's vmax gets (one schema for both).
        match crate::share::parse_f64_in(&t, crate::share::VMAX_RANGE, "kV") {
            Ok(v) => {
                error.set(None);
                v_max.set(v);
            }
            Err(why) => error.set(Some(format!("V_max = {}: {why}", clip(&t, 24)))),
        }
        text.set(t);
    };
    let invalid = move || error.with(Option::is_some);
    view! {
        <div class="field" class:invalid=move || invalid()>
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
                let before = scene.get_untracked();
                let mut after = before;
                after.set(e, on);
                // Switching an effect off leaves a ghost of the curves with it.
                if let Some(g) = use_context::<Ghost>() {
                    g.on_scene_change(before, after);
                }
                scene.set(after);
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
