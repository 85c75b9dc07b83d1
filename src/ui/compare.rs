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
//! The outputs come from the model as everywhere: θ from
//! [`Model::solve`] in each design's own scene; the limits from
//! [`Model::limits`] in that scene with `breakdown` added (a check, not an
//! energy: it changes no θ), so V_breakdown is listed even where the scene
//! does not show it. They are computed only while something is pinned.

use leptos::prelude::*;

use super::state::{Accuracy, Design, Effects, PinnedDesign};
use crate::analysis::Solution;
use crate::model::params::{fmt_num, BendLength, CHOICES, SPECS};
use crate::model::{Effect as PhysEffect, Params, Scene};
use crate::numerics::solver::Options;
use crate::plot::format::sig;
use crate::share::Pinned;

/// One row of the difference table.
#[derive(Clone, Debug, PartialEq)]
struct Row {
    key: String,
    /// What the key means, in words (the schema's label), shown under it:
    /// a teacher or reviewer reading the table need not know the keys.
    label: &'static str,
    unit: &'static str,
    a: Value,
    b: Value,
}

#[derive(Clone, Debug, PartialEq)]
enum Value {
    Num(f64),
    Text(String),
    /// No value (no equilibrium, no fold, no breakdown on the branch).
    None,
}

impl Value {
    fn num(x: Option<f64>) -> Self {
        x.filter(|x| x.is_finite()).map_or(Value::None, Value::Num)
    }

    fn data(&self) -> Option<String> {
        match self {
            Value::Num(x) => Some(fmt_num(*x)),
            Value::Text(t) => Some(t.clone()),
            Value::None => None,
        }
    }

    fn shown(&self) -> String {
        match self {
            Value::Num(x) => sig(*x, 5),
            Value::Text(t) => t.clone(),
            Value::None => "—".into(),
        }
    }
}

/// Every parameter, choice, material, `bend_len` and scene in which `a`
/// and `b` differ (numbers bit for bit, so a link's digits count).
fn param_rows(a: &Pinned, b: &Pinned) -> Vec<Row> {
    let mut rows = Vec::new();
    let (pa, pb) = (&a.params, &b.params);
    if pa.material != pb.material {
        rows.push(Row {
            key: "material".into(),
            label: "Material preset",
            unit: "",
            a: Value::Text(pa.material().key.into()),
            b: Value::Text(pb.material().key.into()),
        });
    }
    for c in CHOICES {
        if c.value(pa) != c.value(pb) {
            rows.push(Row {
                key: c.key.into(),
                label: c.label,
                unit: "",
                a: Value::Text(c.value(pa).into()),
                b: Value::Text(c.value(pb).into()),
            });
        }
    }
    for sp in SPECS {
        let (x, y) = (sp.value(pa), sp.value(pb));
        // A key neither design uses (mu under Yeoh) is not a difference.
        if x.to_bits() != y.to_bits() && (pa.uses(sp) || pb.uses(sp)) {
            rows.push(Row {
                key: sp.key.into(),
                label: sp.label,
                unit: sp.unit,
                a: Value::Num(x),
                b: Value::Num(y),
            });
        }
    }
    if pa.bend_len != pb.bend_len {
        rows.push(Row {
            key: "bend_len".into(),
            label: BendLength::LABEL,
            unit: "",
            a: Value::Text(pa.bend_len.key().into()),
            b: Value::Text(pb.bend_len.key().into()),
        });
    }
    if a.scene != b.scene {
        let name = |s: &Scene| match s.kind() {
            crate::model::SceneKind::Custom => format!("custom: {}", s.keys()),
            _ => s.def().key.to_string(),
        };
        rows.push(Row {
            key: "scene".into(),
            label: "Scene (effects simulated)",
            unit: "",
            a: Value::Text(name(&a.scene)),
            b: Value::Text(name(&b.scene)),
        });
    }
    rows
}

/// The key outputs of one design: θ at its V (deg), limit voltage,
/// V_breakdown and pull-in (kV).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Outputs {
    theta_deg: Option<f64>,
    limit_kv: Option<f64>,
    breakdown_kv: Option<f64>,
    pull_in_kv: Option<f64>,
}

fn outputs(p: &Params, scene: Scene, opts: &Options) -> Option<Outputs> {
    let m = p.model(scene).ok()?;
    let theta_deg = match m.solve(p.v_kv, opts) {
        Solution::Ok(st) => Some(st.theta_deg),
        Solution::NoEquilibrium { .. } => None,
    };
    let mut with_b = scene;
    with_b.set(PhysEffect::Breakdown, true);
    let lim = p.model(with_b).ok()?.limits(opts);
    Some(Outputs {
        theta_deg,
        limit_kv: lim.limit().map(|l| l.0),
        breakdown_kv: lim.breakdown.and_then(|b| b.v_kv),
        pull_in_kv: lim.pull_in().map(|p| p.0),
    })
}

fn output_rows(a: Option<Outputs>, b: Option<Outputs>) -> Vec<Row> {
    let pick =
        |o: Option<Outputs>, f: fn(&Outputs) -> Option<f64>| Value::num(o.as_ref().and_then(f));
    vec![
        Row {
            key: "theta_deg".into(),
            label: "Bending angle, each at its own V",
            unit: "°",
            a: pick(a, |o| o.theta_deg),
            b: pick(b, |o| o.theta_deg),
        },
        Row {
            key: "limit_kV".into(),
            label: "Limit voltage: the lower of breakdown and pull-in",
            unit: "kV",
            a: pick(a, |o| o.limit_kv),
            b: pick(b, |o| o.limit_kv),
        },
        Row {
            key: "V_breakdown_kV".into(),
            label: "Breakdown voltage",
            unit: "kV",
            a: pick(a, |o| o.breakdown_kv),
            b: pick(b, |o| o.breakdown_kv),
        },
        Row {
            key: "pull_in_kV".into(),
            label: "Pull-in voltage",
            unit: "kV",
            a: pick(a, |o| o.pull_in_kv),
            b: pick(b, |o| o.pull_in_kv),
        },
    ]
}

/// One table row: key, A, B, Δ = B − A, Δ/|A| in %, each number in
/// `data-value`.
fn row_view(r: Row, prefix: &'static str) -> impl IntoView {
    let (delta, pct) = match (&r.a, &r.b) {
        (Value::Num(a), Value::Num(b)) => {
            let d = b - a;
            // Relative to A; none where that overflows (A subnormal,
            // e.g. a.V=1e-320, gave "—%").
            let pct = (*a != 0.0)
                .then(|| 100.0 * d / a.abs())
                .filter(|p| p.is_finite());
            (Some(d), pct)
        }
        _ => (None, None),
    };
    let k = r.key.clone();
    let key_text = if r.unit.is_empty() {
        r.key.clone()
    } else {
        format!("{} ({})", r.key, r.unit)
    };
    view! {
        <tr data-testid=format!("{prefix}-{k}")>
            <th scope="row">{key_text}<span class="row-label">{r.label}</span></th>
            <td data-testid=format!("{prefix}-a-{k}") data-value=r.a.data()>{r.a.shown()}</td>
            <td data-testid=format!("{prefix}-b-{k}") data-value=r.b.data()>{r.b.shown()}</td>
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
    let live = Memo::new(move |_| Pinned {
        params: design.get(),
        scene: scene.get(),
    });
    let a_out = Memo::new(move |_| {
        let opts = acc.get();
        pinned.with(|p| p.as_ref().and_then(|p| outputs(&p.params, p.scene, &opts)))
    });
    let b_out = Memo::new(move |_| {
        if pinned.with(Option::is_none) {
            return None;
        }
        let opts = acc.get();
        live.with(|b| outputs(&b.params, b.scene, &opts))
    });
    let params =
        Memo::new(move |_| pinned.with(|a| a.as_ref().map(|a| live.with(|b| param_rows(a, b)))));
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
        let outs = output_rows(a_out.get(), b_out.get());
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
            {table}
        </section>
    }
}
