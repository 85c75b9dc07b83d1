//! The "Design tools" section, one component a tool: the voltage for a
//! target, the ±σ band, the sensitivities at the current state and the
//! SI's Table 1. Each tool's memos live in its own component, so a closed
//! section computes nothing.

use leptos::html::{Canvas, Details};
use leptos::prelude::*;

use crate::ui::erased::memo;

use super::state::{bump, count, Tools, BANDS, TABLE1S, TORNADOS};
use super::targets::TargetField;
use crate::design::optimize::{objective, scene_for};
use crate::design::sensitivity::default_uncertainty;
use crate::model::params::SPECS;
use crate::model::{Model, Params};
use crate::plot;
use crate::plot::format::sig;
use crate::plot::table1::Table1Chart;
use crate::plot::tornado::Tornado;
use crate::ui::paint::keep_painted;
use crate::ui::state::{now_ms, Accuracy, Derived, Design, DesignNoV, Effects, LinkSignals, Timed};

/// The "Design tools" section: targets, sensitivities and the band, and
/// the SI's Table 1.
#[component]
pub fn ToolsPanel() -> impl IntoView {
    view! {
        <section class="tools" data-testid="tools" aria-label="Design tools">
            <h2>"Design tools"</h2>
            <InverseTool />
            <BandTool />
            <SensitivityTool />
            <Table1Tool />
        </section>
    }
}

/// The voltage for a target θ or tip displacement, marked on the θ–V chart.
#[component]
fn InverseTool() -> impl IntoView {
    let tools = expect_context::<Tools>();
    view! {
        <div class="tool" role="group" aria-label="Inverse design">
            <h3>"Voltage for a target"</h3>
            <TargetField
                id="target-theta"
                label="target θ"
                unit="°"
                answer_id="target-v"
                signed=true
                target=tools.theta_target
                answer=tools.theta_inverse
            />
            <TargetField
                id="target-tip"
                label="target tip displacement"
                unit="mm"
                answer_id="target-tip-v"
                signed=false
                target=tools.tip_target
                answer=tools.tip_inverse
            />
            <p class="note">
                "Exact on the stable branch, V² = −F′(θ)/P′(θ) (one evaluation, no search); "
                "refused past the fold, below the rest state or, with breakdown in the scene, above it. "
                "Marked on the θ–V chart (dashed, ◆). The same as "
                <code>"dea inverse 'theta_deg=…&…'"</code>"."
            </p>
        </div>
    }
}

/// The ±σ band's switch, what it assumes, and where it ends.
#[component]
fn BandTool() -> impl IntoView {
    let d = expect_context::<Derived>();
    let tools = expect_context::<Tools>();
    let DesignNoV(no_v) = expect_context::<DesignNoV>();
    let statement = move || {
        d.model.with(|m| {
            m.as_ref()
                .ok()
                .map(|m| no_v.with(|p| uncertainty_statement(p, m)))
                .unwrap_or_default()
        })
    };
    // Where the band ends (σ_θ no longer small against θ), in words.
    let band_end_at = move || {
        tools.band.with(|b| {
            let b = b.as_ref()?;
            let n = crate::design::sensitivity::band_trusted(&b.value);
            b.value.get(n).map(|&(v, _, _)| (n, v))
        })
    };
    let band_end_v = move || band_end_at().map(|(_, v)| v.to_string());
    let band_end = move || {
        band_end_at().map(|(n, v)| {
            let last = if n == 0 {
                "from the start".to_string()
            } else {
                format!("after {} kV", sig(tools.band.with(|b| b.as_ref().map_or(0.0, |b| b.value[n - 1].0)), 4))
            };
            format!(
                "The band ends {last}: at {} kV σ_θ exceeds a third of θ, where the first-order estimate is no longer small against the angle (it grows without bound towards the fold), so no band is drawn beyond.",
                sig(v, 4)
            )
        })
    };
    let band_ms = move || {
        tools
            .band
            .with(|b| b.as_ref().map(|b| format!("{:.1}", b.ms)))
    };
    view! {
        <div class="tool" role="group" aria-label="Uncertainty band">
            <label class="check">
                <input
                    type="checkbox"
                    data-testid="band-toggle"
                    prop:checked=move || tools.band_on.get()
                    on:change=move |ev| tools.band_on.set(event_target_checked(&ev))
                />
                "Show the ±σ uncertainty band on the θ–V chart"
            </label>
            <p
                class="note"
                data-testid="band-note"
                data-computes=move || {
                    tools.band.track();
                    count(&BANDS)
                }
                data-ms=move || band_ms()
            >
                "First-order propagation σ_θ² = J Σ Jᵀ (J = dθ/dp from the implicit function theorem, "
                "parameters independent), with the default relative standard uncertainties: "
                {move || statement()}
                ". Valid while θ is near-linear over ±σ; it widens towards the fold, where dθ/dp grows without bound. "
                "Computed once per design, not when only V moves."
            </p>
            <p class="note" data-testid="band-end" data-v=move || band_end_v() hidden=move || band_end().is_none()>
                {move || band_end().unwrap_or_default()}
            </p>
        </div>
    }
}

/// The tornado chart of ∂ln θ/∂ln p and σ_θ at the current state, only
/// while the section is open.
#[component]
fn SensitivityTool() -> impl IntoView {
    let d = expect_context::<Derived>();
    let Design(design) = expect_context::<Design>();
    // Sensitivities: at the current state, only while the section is open.
    let sens_details = NodeRef::<Details>::new();
    let sens_open = RwSignal::new(false);
    let sens = memo(move |_| {
        if !sens_open.get() {
            return None;
        }
        let v = d.v_kv.get();
        let theta = d
            .solution
            .with(|s| s.as_ref().ok()?.state().map(|st| st.theta_rad))?;
        bump(&TORNADOS);
        let t0 = now_ms();
        let s = d.model.with(|m| {
            let m = m.as_ref().ok()?;
            design.with(|p| Some(m.sensitivities(p, v, theta)))
        })?;
        let sigma = Model::theta_sigma(&s, default_uncertainty).to_degrees();
        Some(Timed {
            value: (Tornado::new(&s), sigma, theta.to_degrees(), s),
            ms: now_ms() - t0,
        })
    });
    // Open without an equilibrium: no bars (the chart says so), never the
    // last state's bars left standing.
    let tornado = memo(move |_| {
        if !sens_open.get() {
            return None;
        }
        Some(sens.with(|s| {
            s.as_ref()
                .map_or(Tornado { bars: Vec::new() }, |s| s.value.0.clone())
        }))
    });
    let tornado_node = NodeRef::<Canvas>::new();
    keep_painted(tornado_node, tornado, |a, t, scale| {
        let _ = plot::tornado::draw(a, t, scale);
        None
    });
    // The bars in drawing order, as [key, ∂ln θ/∂ln p] pairs (tests).
    let tornado_json = move || {
        tornado.with(|t| {
            t.as_ref().map(|t| {
                let pairs: Vec<serde_json::Value> = t
                    .bars
                    .iter()
                    .map(|b| serde_json::json!([b.key, b.relative]))
                    .collect();
                serde_json::Value::Array(pairs).to_string()
            })
        })
    };
    let sigma_text = move || {
        sens.with(|s| match s {
            Some(s) => {
                let (_, sigma, theta, _) = &s.value;
                let (sigma, theta) = (*sigma, *theta);
                format!("θ = {}° ± {}° (1σ)", sig(theta, 4), sig(sigma, 2))
            }
            None => "No equilibrium at this voltage: no sensitivities.".to_string(),
        })
    };
    // The numbers behind the tornado as a file: `dea sensitivity`'s JSON
    // at this state, with the design's link (`design`) added.
    let link = expect_context::<LinkSignals>();
    let save_sens = move || {
        let out = sens.with_untracked(|s| {
            s.as_ref()
                .map(|s| crate::export::sensitivity_json(s.value.2, &s.value.3))
        });
        match out {
            Some(mut o) => {
                o["design"] = serde_json::Value::from(crate::ui::export::design_link(&link));
                crate::ui::export::save_text(
                    "dea-sensitivity.json",
                    "application/json",
                    &o.to_string(),
                )
            }
            None => "No equilibrium at this voltage: nothing to save".into(),
        }
    };
    view! {
        <details
            class="tool"
            open=false
            node_ref=sens_details
            data-testid="sensitivity-details"
            on:toggle=move |_| {
                sens_open.set(sens_details.get_untracked().is_some_and(|e| e.open()))
            }
        >
            <summary>"Sensitivities at the current state"</summary>
            <Show when=move || sens_open.get()>
                <figure class="chart chart-tornado">
                    <canvas
                        node_ref=tornado_node
                        data-testid="chart-tornado"
                        data-bars=move || tornado_json()
                        data-computes=move || {
                            sens.track();
                            count(&TORNADOS)
                        }
                        data-ms=move || sens.with(|s| s.as_ref().map(|s| format!("{:.2}", s.ms)))
                        role="img"
                        aria-label="Tornado chart: relative sensitivity of the bending angle to each parameter, largest first"
                    ></canvas>
                </figure>
                <p class="note" data-testid="theta-sigma" data-value=move || {
                    sens.with(|s| s.as_ref().map(|s| format!("{}", s.value.1)))
                }>
                    {move || sigma_text()}
                    " with the uncertainties above. A bar is ∂ln θ/∂ln p: +1 means θ rises 1 % per 1 % of p "
                    "(blue raises θ, vermillion lowers it). As "<code>"dea sensitivity"</code>" prints. "
                    <crate::ui::export::SaveButton
                        testid="sensitivity-json"
                        label="JSON"
                        what="Download these sensitivities as JSON (as dea sensitivity prints them, with the design's link)"
                        save=save_sens
                    />
                </p>
            </Show>
        </details>
    }
}

/// The SI's Table 1 beside this design's θ at its limit voltage.
#[component]
fn Table1Tool() -> impl IntoView {
    let Effects(scene) = expect_context::<Effects>();
    let Accuracy(acc) = expect_context::<Accuracy>();
    // Table 1: once per design (not V), only while the section is open.
    let t1_details = NodeRef::<Details>::new();
    let t1_open = RwSignal::new(false);
    let DesignNoV(design_no_v) = expect_context::<DesignNoV>();
    let table1 = memo(move |_| {
        if !t1_open.get() {
            return None;
        }
        let opts = acc.get();
        let sc = scene_for(scene.get());
        bump(&TABLE1S);
        let t0 = now_ms();
        let o = design_no_v.with(|p| objective(p, sc, None, &opts));
        Some(Timed {
            value: Table1Chart::new(o.as_ref()),
            ms: now_ms() - t0,
        })
    });
    let table1_chart = memo(move |_| table1.with(|t| t.as_ref().map(|t| t.value.clone())));
    let t1_node = NodeRef::<Canvas>::new();
    keep_painted(t1_node, table1_chart, |a, t, scale| {
        let _ = plot::table1::draw(a, t, scale);
        None
    });
    let this_deg = move || {
        table1_chart.with(|t| {
            t.as_ref()
                .and_then(|t| t.entries.last().and_then(|e| e.deg))
                .map(|d| format!("{d}"))
        })
    };
    view! {
        <details
            class="tool"
            open=false
            node_ref=t1_details
            data-testid="table1-details"
            on:toggle=move |_| t1_open.set(t1_details.get_untracked().is_some_and(|e| e.open()))
        >
            <summary>"The SI's Table 1 beside this design"</summary>
            <Show when=move || t1_open.get()>
                <figure class="chart chart-table1">
                    <canvas
                        node_ref=t1_node
                        data-testid="chart-table1"
                        data-this=move || this_deg()
                        data-computes=move || {
                            table1.track();
                            count(&TABLE1S)
                        }
                        role="img"
                        aria-label="Bending angles of the nine underwater DEAs cited in the SI's Table 1, and this design's at its limit voltage"
                    ></canvas>
                </figure>
                <p class="note">
                    "Bending angles of the underwater DEA robots in Supplementary Table 1, labelled as the SI labels them; "
                    "hatched: estimated from the tip deflection (“~” in the SI); Cheng et al. [2]: N/A. "
                    "This design (vermillion): θ at its limit voltage min(V_breakdown, V_pull-in), as "
                    <code>"dea table1"</code>" prints."
                </p>
            </Show>
        </details>
    }
}

/// The default relative uncertainties of the parameters in use, grouped
/// ("±5 %: h_p0, h_c0, h_a0, eps_r"), largest first.
fn uncertainty_statement(p: &Params, m: &Model) -> String {
    let mut groups: Vec<(f64, Vec<&'static str>)> = Vec::new();
    for sp in SPECS {
        let u = default_uncertainty(sp.key);
        if !sp.applies(p, &m.scene) || u == 0.0 {
            continue;
        }
        match groups.iter_mut().find(|g| g.0 == u) {
            Some(g) => g.1.push(sp.key),
            None => groups.push((u, vec![sp.key])),
        }
    }
    crate::numerics::order::sort_by(&mut groups, |a, b| b.0.total_cmp(&a.0));
    groups
        .iter()
        .map(|(u, keys)| format!("±{} %: {}", plot::tick(u * 100.0), keys.join(", ")))
        .collect::<Vec<_>>()
        .join("; ")
}
