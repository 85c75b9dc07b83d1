//! The map's axes: the key, output and grid selects with the progress,
//! and the ranges' fields (as `dea map --x KEY:FROM:TO:N` takes them).

use leptos::prelude::*;

use crate::ui::erased::{effect, memo};

use super::super::export::SaveButton;
use super::super::state::{Design, DesignNoV, Effects};
use super::engine::{axis_sel, map_keys, AxisSel};
use super::sel::MapSel;
use crate::design::map::MapOut;
use crate::model::params::{clip_echo, fmt_num, spec};
use crate::share::MAP_SIZES;

/// The x and y keys, the output and the grid, and the progress.
#[component]
pub(super) fn MapControls(
    /// The panel's shared signals.
    sel: MapSel,
    /// Share of the cells done, %.
    progress: RwSignal<f64>,
) -> impl IntoView {
    let Design(design) = expect_context::<Design>();
    let Effects(effects) = expect_context::<Effects>();
    let MapSel {
        x,
        y,
        out,
        n,
        path,
        optimum,
        ..
    } = sel;
    // The keys offered, as a memo: the options are rebuilt only when the
    // list changes, not on every change of the design (dragging V rebuilt
    // both selects' 18 options per input).
    let DesignNoV(no_v) = expect_context::<DesignNoV>();
    let keys = memo(move |_| {
        map_keys(&no_v.get(), effects.get())
            .into_iter()
            .map(|s| s.key)
            .collect::<Vec<&'static str>>()
    });
    let key_select = move |which: RwSignal<AxisSel>, id: &'static str, label: &'static str| {
        let on_change = move |ev: leptos::ev::Event| {
            let v = event_target_value(&ev);
            if let Some(sp) = spec(&v) {
                which.set(axis_sel(sp.key, &design.get_untracked()));
                path.set(Vec::new());
                optimum.set(None);
            }
        };
        // The scene's keys, plus this axis's own if the scene does not use
        // it (a link may name one): the select shows what is mapped.
        let offered = memo(move |_| {
            let mut k = keys.get();
            let own = which.with(|a| a.key);
            if !k.contains(&own) {
                k.push(own);
            }
            k
        });
        view! {
            <label class="map-field">
                {label}
                <select data-testid=id prop:value=move || which.get().key on:change=on_change>
                    {move || {
                        offered
                            .get()
                            .into_iter()
                            .map(|k| view! { <option value=k>{k}</option> })
                            .collect_view()
                    }}
                </select>
            </label>
        }
    };
    view! {
        <div class="map-controls">
            {key_select(x, "map-x", "x ")}
            {key_select(y, "map-y", "y ")}
            <label class="map-field">
                "output "
                <select
                    data-testid="map-out"
                    prop:value=move || out.get().key()
                    on:change=move |ev| {
                        if let Some(o) = MapOut::parse(&event_target_value(&ev)) {
                            out.set(o);
                        }
                    }
                >
                    {MapOut::ALL
                        .into_iter()
                        .map(|o| view! { <option value=o.key()>{o.key()}</option> })
                        .collect_view()}
                </select>
            </label>
            <label class="map-field">
                "grid "
                <select
                    data-testid="map-n"
                    prop:value=move || n.get().to_string()
                    on:change=move |ev| {
                        if let Ok(v) = event_target_value(&ev).parse::<usize>() {
                            if MAP_SIZES.contains(&v) {
                                n.set(v);
                            }
                        }
                    }
                >
                    {MAP_SIZES
                        .into_iter()
                        .map(|s| view! { <option value=s.to_string()>{format!("{s} × {s}")}</option> })
                        .collect_view()}
                </select>
            </label>
            <span
                class="map-progress"
                data-testid="map-progress"
                data-value=move || progress.get().to_string()
                role="progressbar"
                aria-valuemin="0"
                aria-valuemax="100"
                aria-valuenow=move || progress.get().to_string()
            >
                {move || format!("{} %", progress.get())}
            </span>
        </div>
    }
}

/// The axes' ranges, the map's CSV and what is wrong with a range.
#[component]
pub(super) fn MapRanges(
    /// The panel's shared signals.
    sel: MapSel,
    /// Share of the cells done, %: the CSV is there at 100.
    progress: RwSignal<f64>,
    /// The finished map as `dea map`'s CSV (or why not).
    save: impl Fn() -> String + 'static,
) -> impl IntoView {
    let MapSel {
        x,
        y,
        path,
        optimum,
        custom,
        range_error,
        ..
    } = sel;
    // The axes' ranges, as `dea map --x KEY:FROM:TO:N` takes them: each
    // end a value of the key (its range check), FROM below TO. Applied when
    // the text is committed (Enter or leaving the field), not per keystroke:
    // each change restarts the map.
    let range_field = move |which: RwSignal<AxisSel>,
                            is_from: bool,
                            id: &'static str,
                            axis: &'static str| {
        let on_change = move |ev: leptos::ev::Event| {
            let text = event_target_value(&ev);
            let a = which.get_untracked();
            let sp = spec(a.key).expect("a map key");
            let end = if is_from { "from" } else { "to" };
            let v = match sp.parse(&text) {
                Ok(v) => v,
                Err(e) => {
                    let msg = format!(
                        "{axis} {end} ({}): `{}` {}",
                        a.key,
                        clip_echo(&e.value),
                        e.message
                    );
                    range_error.set(Some((id, msg)));
                    return;
                }
            };
            let (from, to) = if is_from { (v, a.to) } else { (a.from, v) };
            if !(from < to) {
                let msg = format!(
                    "{axis} {end} ({}): {} must be below {} (the {} end)",
                    a.key,
                    fmt_num(from),
                    fmt_num(to),
                    if is_from { "to" } else { "from" }
                );
                range_error.set(Some((id, msg)));
                return;
            }
            range_error.set(None);
            custom.set(true);
            which.set(AxisSel {
                key: a.key,
                from,
                to,
            });
            path.set(Vec::new());
            optimum.set(None);
        };
        view! {
            <label class="map-field map-range-field">
                {if is_from { "from " } else { "to " }}
                <input
                    type="text"
                    inputmode="decimal"
                    size="7"
                    aria-label=format!("{axis} {}", if is_from { "from" } else { "to" })
                    data-testid=id
                    aria-invalid=move || range_error.with(|e| e.as_ref().is_some_and(|(f, _)| *f == id)).to_string()
                    prop:value=move || {
                        let a = which.get();
                        fmt_num(if is_from { a.from } else { a.to })
                    }
                    on:change=on_change
                />
            </label>
        }
    };
    // A new key resets its range, and with it any complaint about it.
    effect(move |_| {
        x.track();
        y.track();
        range_error.set(None);
    });
    view! {
        <p class="note map-range" data-testid="map-range">
            <span class="map-range-key">{move || x.get().key}</span>
            {range_field(x, true, "map-x-from", "x")}
            {range_field(x, false, "map-x-to", "x")}
            <span class="map-range-key">{move || y.get().key}</span>
            {range_field(y, true, "map-y-from", "y")}
            {range_field(y, false, "map-y-to", "y")}
            " "
            <SaveButton
                testid="map-csv"
                label="CSV"
                what="Download the map's cells as CSV (as dea map prints them)"
                disabled=Signal::derive(move || progress.get() < 100.0)
                save=save
            />
        </p>
        <p
            class="error"
            data-testid="map-range-error"
            data-field=move || range_error.with(|e| e.as_ref().map(|(f, _)| *f).unwrap_or(""))
            aria-live="polite"
            hidden=move || range_error.with(Option::is_none)
        >
            {move || range_error.with(|e| e.as_ref().map(|(_, m)| m.clone()).unwrap_or_default())}
        </p>
    }
}
