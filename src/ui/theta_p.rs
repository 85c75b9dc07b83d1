//! θ against one design parameter at the current V (`chart-theta-p`):
//! a chart option under the θ–V chart. Choose the parameter (the
//! geometry, the material and limit settings the scene uses); its whole
//! slider range is swept, each point a cold solve of that design at V
//! ([`crate::design::param_sweep`], the same numbers as `dea solve`), gaps
//! shaded and named, the current design marked.
//!
//! Hidden, it computes nothing and does not depend on V; shown, it
//! depends on V (and the design, the scene and the solver options) and
//! reruns on each change: [`POINTS`] cold solves, well under a
//! millisecond natively (`tests/param_sweep.rs`); `data-ms` shows the
//! time in the page and `data-computes` counts the sweeps.

use std::sync::atomic::{AtomicU32, Ordering};

use leptos::html::Canvas;
use leptos::prelude::*;

use crate::ui::erased::{effect, memo};

use super::paint::keep_painted;
use super::state::{now_ms, Accuracy, Derived, Design, DesignNoV, Effects, ThetaPView, Timed};
use crate::design::param_sweep::theta_over;
use crate::model::params::{spec, Group, SPECS};
use crate::plot;
use crate::plot::theta_p::ThetaP;

/// Parameter values per sweep: enough for a smooth curve on a chart
/// ~560 px wide (one point per 7 px), few enough to redo on every V input.
pub const POINTS: usize = 81;

/// θ–p sweeps since the page loaded (`data-computes`: a V change while
/// the chart is hidden must not add one).
pub static THETA_P_SWEEPS: AtomicU32 = AtomicU32::new(0);

/// The chart option: a checkbox in the caption, then the parameter
/// picker, the chart and its gaps in words.
#[component]
pub fn ThetaPChart() -> impl IntoView {
    let d = expect_context::<Derived>();
    let Design(design) = expect_context::<Design>();
    let Effects(effects) = expect_context::<Effects>();
    let Accuracy(accuracy) = expect_context::<Accuracy>();
    // Shown, and against which key, is in the link (`theta_p`); the key
    // is remembered while hidden.
    let ThetaPView(view) = expect_context::<ThetaPView>();
    // The key follows the link signal; hidden, it is the last one shown.
    // A memo: showing the same key again does not rerun the sweep.
    let last = StoredValue::new(view.get_untracked().unwrap_or("h_a0"));
    let key = memo(move |_| match view.get() {
        Some(k) => {
            last.set_value(k);
            k
        }
        None => last.get_value(),
    });
    let shown = Signal::derive(move || view.with(Option::is_some));
    let show = move |on: bool| view.set(on.then(|| key.get_untracked()));
    let node = NodeRef::<Canvas>::new();
    // Numeric parameters the scene and its choices use, V excepted.
    let DesignNoV(no_v) = expect_context::<DesignNoV>();
    let keys = memo(move |_| {
        let scene = effects.get();
        no_v.with(|p| {
            SPECS
                .iter()
                .filter(|s| s.key != "V" && !matches!(s.group, Group::Drive))
                .filter(|s| s.applies(p, &scene))
                .map(|s| s.key)
                .collect::<Vec<&'static str>>()
        })
    });
    // A parameter the scene no longer uses falls back to h_a0 (geometry,
    // always listed). Set once: each set reruns this effect.
    effect(move |_| {
        if shown.get()
            && !keys.with(|k| k.contains(&key.get()))
            && view.get_untracked() != Some("h_a0")
        {
            view.set(Some("h_a0"));
        }
    });
    let timed = memo(move |_| {
        // Hidden: nothing is read but `shown`, so V and the design do
        // not rerun this.
        if !shown.get() {
            return None;
        }
        let key = key.get();
        let scene = effects.get();
        let opts = accuracy.get();
        let v = d.v_kv.get();
        let current_theta_deg = d.solution.with(|s| {
            s.as_ref()
                .ok()
                .and_then(|s| s.state())
                .map(|st| st.theta_deg)
        });
        design.with(|p| {
            let t0 = now_ms();
            let sweep = theta_over(p, scene, key, v, POINTS, &opts).ok()?;
            THETA_P_SWEEPS.fetch_add(1, Ordering::Relaxed);
            Some(Timed {
                value: ThetaP {
                    sweep,
                    current_value: p.get(key)?,
                    current_theta_deg,
                },
                ms: now_ms() - t0,
            })
        })
    });
    let data = memo(move |_| timed.with(|t| t.as_ref().map(|t| t.value.clone())));
    keep_painted(node, data, |a, c, scale| {
        let _ = plot::theta_p::draw_with(a, c, scale);
        None
    });
    let attr = move |f: fn(&ThetaP) -> String| move || data.with(|c| c.as_ref().map(f));
    let computes = move || {
        timed.track();
        THETA_P_SWEEPS.load(Ordering::Relaxed).to_string()
    };
    let options = move || {
        keys.get()
            .into_iter()
            .map(|k| {
                let s = spec(k).expect("a listed key has a spec");
                let unit = if s.unit.is_empty() {
                    String::new()
                } else {
                    format!(" ({})", s.unit)
                };
                view! {
                    <option value=k selected=move || key.get() == k>
                        {format!("{k}: {}{unit}", s.label)}
                    </option>
                }
            })
            .collect_view()
    };
    let gaps = move || {
        data.with(|c| {
            let c = c.as_ref()?;
            let pts = &c.sweep.points;
            let unit = c.sweep.unit;
            let items = c
                .sweep
                .gaps()
                .into_iter()
                .map(|(a, b, g)| {
                    // The values as swept (4 figures or exact decimals).
                    let range = if a == b {
                        pts[a].value.to_string()
                    } else {
                        format!("{}–{}", pts[a].value, pts[b].value)
                    };
                    view! {
                        <li data-from=pts[a].value.to_string() data-to=pts[b].value.to_string() data-reason=g.short()>
                            {format!("{} = {range} {unit}: {}", c.sweep.key, g.describe())}
                        </li>
                    }
                })
                .collect_view();
            Some(items)
        })
    };
    view! {
        <figure class="chart chart-theta-p" data-testid="theta-p" data-open=move || shown.get().then_some("1")>
            <figcaption class="chart-head">
                <span>"θ against a design parameter at the current V"</span>
                <label class="check">
                    <input
                        type="checkbox"
                        data-testid="theta-p-toggle"
                        prop:checked=move || shown.get()
                        on:change=move |ev| show(event_target_checked(&ev))
                    />
                    "show"
                </label>
            </figcaption>
            <Show when=move || !shown.get()>
                <p class="note" data-testid="theta-p-hint">
                    {format!(
                        "θ at {POINTS} values of one design parameter, the others held; solved again on every change while shown."
                    )}
                </p>
            </Show>
            <Show when=move || shown.get()>
                <label class="theta-p-pick">
                    "Parameter "
                    <select
                        data-testid="theta-p-param"
                        on:change=move |ev| {
                            if let Some(s) = spec(&event_target_value(&ev)) {
                                view.set(Some(s.key));
                            }
                        }
                    >
                        {move || options()}
                    </select>
                </label>
                <canvas
                    node_ref=node
                    data-testid="chart-theta-p"
                    data-key=move || key.get()
                    data-points=attr(|c| c.sweep.points.len().to_string())
                    data-solved=attr(|c| c.sweep.solved().to_string())
                    data-gaps=attr(|c| c.sweep.gaps().len().to_string())
                    data-v=attr(|c| c.sweep.v_kv.to_string())
                    data-values=attr(|c| {
                        c.sweep.points.iter().map(|p| p.value.to_string()).collect::<Vec<_>>().join(",")
                    })
                    data-thetas=attr(|c| {
                        c.sweep
                            .points
                            .iter()
                            .map(|p| p.theta_deg.as_ref().map_or("gap".to_string(), |t| t.to_string()))
                            .collect::<Vec<_>>()
                            .join(",")
                    })
                    data-current=attr(|c| {
                        format!(
                            "{},{}",
                            c.current_value,
                            c.current_theta_deg.map_or("none".to_string(), |t| t.to_string())
                        )
                    })
                    data-computes=move || computes()
                    data-ms=move || timed.with(|t| t.as_ref().map(|t| format!("{:.2}", t.ms)))
                    role="img"
                    aria-label="Bending angle at the current voltage against the chosen design parameter over its slider range; ranges without an equilibrium shaded and named; the current design marked"
                ></canvas>
                <ul class="theta-p-gaps" data-testid="theta-p-gaps" aria-label="Ranges without θ">
                    {move || gaps()}
                </ul>
                <p class="note">
                    "Each point is the design with this one value changed, solved cold at the current V (as "
                    <code>"dea solve"</code>
                    " would). Grey: no θ there, for the reason listed. Dashed line and ring: the current design."
                </p>
            </Show>
        </figure>
    }
}
