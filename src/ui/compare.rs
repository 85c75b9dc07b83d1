//! A/B comparison. "Pin as A" copies the current design
//! and scene into [`PinnedDesign`]; the live design is B and stays
//! editable. Every chart then shows A too, dashed and labelled A (the
//! curves are derived in [`super::ghost`], like the ghost's), and this
//! panel lists the differences: every parameter, choice and scene that
//! differs, and the key outputs θ (each design at its own V), the limit
//! voltage, V_breakdown and pull-in, as A, B, Δ = B − A and Δ/A in %.
//! Both designs live in the link (`ab=1` and A's keys prefixed `a.`, see
//! [`crate::share`]); Unpin removes them.
//!
//! The rows and their numbers (the differences, each design's outputs,
//! Δ and Δ/A) come from [`crate::analysis::compare`]; this panel only
//! formats and draws them. The outputs are computed only while something
//! is pinned, A's again only when A or the accuracy changes.

use leptos::prelude::*;

use crate::ui::erased::memo;

use super::state::{Accuracy, Design, Effects, PinnedDesign};
use crate::analysis::compare::{differences, output_rows, outputs, Row, Value, Which};
use crate::model::params::fmt_num;
use crate::plot::format::sig;
use crate::share::Pinned;

/// A value as `data-value` holds it: every digit, none for no value.
fn data(v: &Value) -> Option<String> {
    match v {
        Value::Num(x) => Some(fmt_num(*x)),
        Value::Text(t) => Some(t.clone()),
        Value::None => None,
    }
}

/// A value as the cell shows it.
fn shown(v: &Value) -> String {
    match v {
        Value::Num(x) => sig(*x, 5),
        Value::Text(t) => t.clone(),
        Value::None => "—".into(),
    }
}

/// One table row: key, A, B, Δ = B − A, Δ/|A| in %, each number in
/// `data-value`.
fn row_view(r: Row, prefix: &'static str) -> impl IntoView {
    let (delta, pct) = (r.delta, r.delta_pct);
    let k = r.key;
    let key_text = if r.unit.is_empty() {
        r.key.to_string()
    } else {
        format!("{} ({})", r.key, r.unit)
    };
    view! {
        <tr data-testid=format!("{prefix}-{k}")>
            <th scope="row">{key_text}<span class="row-label">{r.label}</span></th>
            <td data-testid=format!("{prefix}-a-{k}") data-value=data(&r.a)>{shown(&r.a)}</td>
            <td data-testid=format!("{prefix}-b-{k}") data-value=data(&r.b)>{shown(&r.b)}</td>
            <td data-testid=format!("{prefix}-d-{k}") data-value=delta.map(fmt_num)>
                {delta.map_or("—".into(), |d| sig(d, 4))}
            </td>
            <td data-testid=format!("{prefix}-p-{k}") data-value=pct.map(fmt_num)>
                {pct.map_or("—".into(), |p| format!("{}%", sig(p, 3)))}
            </td>
        </tr>
    }
}

/// The A/B panel: Pin as A, Unpin, and the difference table.
#[component]
pub fn ComparePanel() -> impl IntoView {
    let Design(design) = expect_context::<Design>();
    let Effects(scene) = expect_context::<Effects>();
    let Accuracy(acc) = expect_context::<Accuracy>();
    let PinnedDesign(pinned) = expect_context::<PinnedDesign>();
    let live = memo(move |_| Pinned {
        params: design.get(),
        scene: scene.get(),
    });
    let a_out = memo(move |_| {
        let opts = acc.get();
        pinned.with(|p| {
            p.as_ref()
                .and_then(|p| outputs(Which::A, &p.params, p.scene, &opts).ok())
        })
    });
    let b_out = memo(move |_| {
        if pinned.with(Option::is_none) {
            return None;
        }
        let opts = acc.get();
        live.with(|b| outputs(Which::B, &b.params, b.scene, &opts).ok())
    });
    let params = memo(move |_| {
        pinned.with(|a| {
            a.as_ref()
                .map(|a| live.with(|b| differences(&a.params, a.scene, &b.params, b.scene)))
        })
    });
    let pin = move |_| {
        pinned.set(Some(Pinned {
            params: design.get_untracked(),
            scene: scene.get_untracked(),
        }))
    };
    let table = move || {
        let rows = params.get()?;
        let n = rows.len();
        let same = (n == 0).then(|| {
            view! {
                <tr data-testid="ab-same"><td colspan="5">"No parameter differs yet: change the design (B)."</td></tr>
            }
        });
        let outs = output_rows(a_out.get().as_ref(), b_out.get().as_ref());
        Some(view! {
            <table class="ab-table" data-testid="ab-table" data-diffs=n.to_string()>
                <thead>
                    <tr>
                        <th scope="col">""</th>
                        <th scope="col">"A (pinned)"</th>
                        <th scope="col">"B (live)"</th>
                        <th scope="col">"Δ = B − A"</th>
                        <th scope="col">"Δ/A"</th>
                    </tr>
                </thead>
                <tbody data-testid="ab-params">
                    {rows.into_iter().map(|r| row_view(r, "ab-row")).collect_view()}
                    {same}
                </tbody>
                <tbody data-testid="ab-outputs" class="ab-outputs">
                    {outs.into_iter().map(|r| row_view(r, "ab-out")).collect_view()}
                </tbody>
            </table>
        })
    };
    view! {
        <section class="panel compare" data-testid="compare-panel" aria-labelledby="compare-title">
            <h2 id="compare-title">"A/B comparison"</h2>
            <div class="fit-row">
                <button
                    type="button"
                    data-testid="pin-a"
                    title="Pin the current design and scene as A; then change the design (B) and compare"
                    on:click=pin
                >
                    {move || if pinned.with(Option::is_some) { "Pin current as A" } else { "Pin as A" }}
                </button>
                <button
                    type="button"
                    data-testid="unpin-a"
                    disabled=move || pinned.with(Option::is_none)
                    on:click=move |_| pinned.set(None)
                >
                    "Unpin"
                </button>
            </div>
            <p class="note" hidden=move || pinned.with(Option::is_some)>
                "Pin a design as A, then change it: every chart shows A dashed, and the table lists what differs."
            </p>
            <p class="note" hidden=move || pinned.with(Option::is_none)>
                "A is dashed and labelled A on every chart; B is the live design. Outputs: θ at each design's own V; limits with breakdown checked."
            </p>
            {move || table()}
        </section>
    }
}
