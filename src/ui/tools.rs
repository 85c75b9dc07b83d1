//! Design tools on the page: the voltage for
//! a target θ or tip displacement ([`Model::inverse`]), marked on the θ–V
//! chart; the tornado chart of ∂ln θ/∂ln p ([`Model::sensitivities`]);
//! the first-order ±σ band on the θ–V curve
//! ([`Model::uncertainty_band`]); and the SI's Table 1 beside this
//! design's θ at its limit voltage.
//!
//! What each costs, and when it runs: the targets and the band depend on
//! the design, not on V (the model holds no voltage), so dragging V
//! recomputes neither; the band runs only while its checkbox is on. The
//! tornado is at the current state, so it follows V, and runs only while
//! its section is open; Table 1 runs once per design while its section is
//! open. `data-computes` on each says how often it ran (tests).
//!
//! [`Model::inverse`]: crate::model::Model::inverse
//! [`Model::sensitivities`]: crate::model::Model::sensitivities
//! [`Model::uncertainty_band`]: crate::model::Model::uncertainty_band

use leptos::html::{Canvas, Details};
use leptos::prelude::*;

use super::controls::FieldError;
use super::paint::keep_painted;
use super::state::{now_ms, Accuracy, Derived, Design, DesignNoV, Effects, Timed, VMax};
use crate::design::inverse::{Inverse, Refusal, Target};
use crate::design::optimize::{objective, scene_for};
use crate::design::sensitivity::default_uncertainty;
use crate::model::params::SPECS;
use crate::model::{Model, Params};
use crate::plot;
use crate::plot::format::{clip, sig};
use crate::plot::layout::Rect;
use crate::plot::limits::polyline_px;
use crate::plot::table1::Table1Chart;
use crate::plot::theta_v::{Axes, Window};
use crate::plot::tornado::Tornado;
use crate::plot::Scale;

/// Voltages on the band: enough for a smooth outline (σ varies slowly
/// except near the fold), few enough to stay a one-off cost.
const BAND_POINTS: usize = 61;

/// The tools' shared state, in context (the θ–V chart's overlay reads the
/// targets and the band).
#[derive(Clone, Copy)]
pub struct Tools {
    /// Target angle, deg (None: no target).
    pub theta_target: RwSignal<Option<f64>>,
    /// Target tip displacement, mm.
    pub tip_target: RwSignal<Option<f64>>,
    /// Whether the ±σ band is shown (and computed).
    pub band_on: RwSignal<bool>,
    /// The voltage for each target (None without a target or a model).
    pub theta_inverse: Memo<Option<Inverse>>,
    pub tip_inverse: Memo<Option<Inverse>>,
    /// (V kV, θ deg, σ_θ deg) along the branch, while shown.
    pub band: Memo<Option<Timed<Band>>>,
}

/// The ±σ band: (V kV, θ deg, σ_θ deg) along the branch.
pub type Band = Vec<(f64, f64, f64)>;

/// A target's mark on the θ–V chart: its guide lines (px), the plot area it
/// is clipped to, and the voltage it stands for (kV).
type Mark = (Vec<(i32, i32)>, Rect, f64);

/// Band computations since the page loaded (`data-computes`).
static BANDS: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);
/// Tornado and Table 1 computations since the page loaded.
static TORNADOS: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);
static TABLE1S: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);

fn count(c: &std::sync::atomic::AtomicU32) -> String {
    c.load(std::sync::atomic::Ordering::Relaxed).to_string()
}

fn bump(c: &std::sync::atomic::AtomicU32) {
    c.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
}

/// Builds the tools' state and puts it in context (call once in `App`).
pub fn provide(d: Derived) {
    let Accuracy(acc) = expect_context::<Accuracy>();
    let VMax(v_max) = expect_context::<VMax>();
    let theta_target = RwSignal::new(None::<f64>);
    let tip_target = RwSignal::new(None::<f64>);
    let band_on = RwSignal::new(false);
    let inverse = move |t: Option<Target>| {
        let t = t?;
        let opts = acc.get();
        d.model
            .with(|m| m.as_ref().ok().map(|m| m.inverse(t, &opts)))
    };
    let theta_inverse = Memo::new(move |_| inverse(theta_target.get().map(Target::ThetaDeg)));
    let tip_inverse = Memo::new(move |_| inverse(tip_target.get().map(Target::TipMm)));
    // The design without V: the band depends on this, never on V.
    let DesignNoV(design_no_v) = expect_context::<DesignNoV>();
    let band = Memo::new(move |_| {
        if !band_on.get() {
            return None;
        }
        let opts = acc.get();
        let top = v_max.get();
        let m = d.model.get().ok()?;
        bump(&BANDS);
        let t0 = now_ms();
        let value = design_no_v.with(|p| m.uncertainty_band(p, top, BAND_POINTS, &opts));
        Some(Timed {
            value,
            ms: now_ms() - t0,
        })
    });
    provide_context(Tools {
        theta_target,
        tip_target,
        band_on,
        theta_inverse,
        tip_inverse,
        band,
    });
}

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
fn TargetField(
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
                {shown}
            </output>
        </div>
        <FieldError key=id.to_string() error=error />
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
    groups.sort_by(|a, b| b.0.total_cmp(&a.0));
    groups
        .iter()
        .map(|(u, keys)| format!("±{} %: {}", plot::tick(u * 100.0), keys.join(", ")))
        .collect::<Vec<_>>()
        .join("; ")
}

/// The "Design tools" section: targets, sensitivities and the band, and
/// the SI's Table 1.
#[component]
pub fn ToolsPanel() -> impl IntoView {
    let d = expect_context::<Derived>();
    let tools = expect_context::<Tools>();
    let Design(design) = expect_context::<Design>();
    let DesignNoV(no_v) = expect_context::<DesignNoV>();
    let Effects(scene) = expect_context::<Effects>();
    let Accuracy(acc) = expect_context::<Accuracy>();

    // Sensitivities: at the current state, only while the section is open.
    let sens_details = NodeRef::<Details>::new();
    let sens_open = RwSignal::new(false);
    let sens = Memo::new(move |_| {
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
    let tornado = Memo::new(move |_| {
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
    let link = expect_context::<super::state::LinkSignals>();
    let save_sens = move || {
        let out = sens.with_untracked(|s| {
            s.as_ref()
                .map(|s| crate::export::sensitivity_json(s.value.2, &s.value.3))
        });
        match out {
            Some(mut o) => {
                o["design"] = serde_json::Value::from(super::export::design_link(&link));
                super::export::save_text("dea-sensitivity.json", "application/json", &o.to_string())
            }
            None => "No equilibrium at this voltage: nothing to save".into(),
        }
    };
    let statement = move || {
        d.model.with(|m| {
            m.as_ref()
                .ok()
                .map(|m| no_v.with(|p| uncertainty_statement(p, m)))
                .unwrap_or_default()
        })
    };

    // Table 1: once per design (not V), only while the section is open.
    let t1_details = NodeRef::<Details>::new();
    let t1_open = RwSignal::new(false);
    let DesignNoV(design_no_v) = expect_context::<DesignNoV>();
    let table1 = Memo::new(move |_| {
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
    let table1_chart = Memo::new(move |_| table1.with(|t| t.as_ref().map(|t| t.value.clone())));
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
        <section class="tools" data-testid="tools" aria-label="Design tools">
            <h2>"Design tools"</h2>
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
                    data-ms=band_ms
                >
                    "First-order propagation σ_θ² = J Σ Jᵀ (J = dθ/dp from the implicit function theorem, "
                    "parameters independent), with the default relative standard uncertainties: "
                    {statement}
                    ". Valid while θ is near-linear over ±σ; it widens towards the fold, where dθ/dp grows without bound. "
                    "Computed once per design, not when only V moves."
                </p>
                <p class="note" data-testid="band-end" data-v=band_end_v hidden=move || band_end().is_none()>
                    {move || band_end().unwrap_or_default()}
                </p>
            </div>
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
                            data-bars=tornado_json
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
                        {sigma_text}
                        " with the uncertainties above. A bar is ∂ln θ/∂ln p: +1 means θ rises 1 % per 1 % of p "
                        "(blue raises θ, vermillion lowers it). As "<code>"dea sensitivity"</code>" prints. "
                        <super::export::SaveButton
                            testid="sensitivity-json"
                            label="JSON"
                            what="Download these sensitivities as JSON (as dea sensitivity prints them, with the design's link)"
                            save=save_sens
                        />
                    </p>
                </Show>
            </details>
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
                            data-this=this_deg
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
        </section>
    }
}

/// The target marks and the band on the θ–V chart, as an SVG overlay in
/// the chart's own pixel mapping (moves with the window, redraws no
/// canvas, and nothing here depends on V).
#[component]
pub fn ThetaVToolsOverlay(
    /// The canvas's backing-store size, device px.
    size: Signal<(u32, u32)>,
    /// The scale the chart is drawn at.
    scale: Signal<Scale>,
    /// The chart's window (None: nothing drawn yet).
    window: Memo<Option<Window>>,
    /// The chart's axes.
    axes: Memo<Axes>,
) -> impl IntoView {
    let tools = expect_context::<Tools>();
    // The band as one closed outline: θ + σ going up in V, θ − σ back
    // (on log axes the lower edge stops at the axis floor).
    let band_px = Memo::new(move |_| {
        let w = window.get()?;
        let ax = axes.get();
        tools.band.with(|b| {
            // The part where σ is small against θ, as the exports draw it.
            let outline = crate::plot::tools_overlay::band_outline(&b.as_ref()?.value, ax, &w);
            (!outline.is_empty())
                .then(|| polyline_px(&outline, ax, &w, size.get(), scale.get()))
                .flatten()
        })
    });
    // A target: the dashed lines from both axes to (V, θ) and the point.
    let mark_px = move |r: Memo<Option<Inverse>>| {
        Memo::new(move |_| {
            let w = window.get()?;
            let r = r.get()?;
            if r.refusal.is_some() {
                return None;
            }
            let (v, t) = (r.v_kv?, r.theta_rad?.to_degrees());
            let (px, clip) = crate::plot::tools_overlay::target_px(
                (v, t),
                axes.get(),
                &w,
                size.get(),
                scale.get(),
            )?;
            Some((px, clip, v))
        })
    };
    let theta_mark = mark_px(tools.theta_inverse);
    let tip_mark = mark_px(tools.tip_inverse);
    let sc = move || scale.get();
    let clip_rect = Memo::new(move |_| {
        band_px
            .with(|b| b.as_ref().map(|(_, r)| *r))
            .or_else(|| theta_mark.with(|m| m.as_ref().map(|m| m.1)))
            .or_else(|| tip_mark.with(|m| m.as_ref().map(|m| m.1)))
    });
    let clip_of = move |f: fn(Rect) -> i32| move || clip_rect.get().map_or(0, f).to_string();
    let mark = move |m: Memo<Option<Mark>>, testid: &'static str, what: &'static str| {
        let pts = move || {
            m.with(|m| {
                m.as_ref()
                    .map(|(p, _, _)| {
                        p.iter()
                            .map(|(x, y)| format!("{x},{y}"))
                            .collect::<Vec<_>>()
                            .join(" ")
                    })
                    .unwrap_or_default()
            })
        };
        let corner = move || m.with(|m| m.as_ref().map(|(p, _, _)| p[1]));
        let diamond = move || {
            corner()
                .map(|(x, y)| {
                    let r = sc().i(6);
                    format!(
                        "{},{} {},{} {},{} {},{}",
                        x,
                        y - r,
                        x + r,
                        y,
                        x,
                        y + r,
                        x - r,
                        y
                    )
                })
                .unwrap_or_default()
        };
        let label = move || {
            m.with(|m| {
                m.as_ref()
                    .map(|(_, _, v)| crate::plot::tools_overlay::target_label(what, *v))
            })
            .unwrap_or_default()
        };
        view! {
            <g
                data-testid=testid
                data-v=move || m.with(|m| m.as_ref().map(|(_, _, v)| format!("{v}")))
                display=move || if m.with(Option::is_none) { "none" } else { "inline" }
            >
                <polyline
                    points=pts
                    fill="none"
                    stroke=TARGET_CSS
                    stroke-width=move || sc().u(2).to_string()
                    stroke-dasharray=move || format!("{} {}", sc().u(4), sc().u(3))
                ></polyline>
                <polygon points=diamond fill=TARGET_CSS></polygon>
                <text
                    x=move || corner().map_or(-1000, |c| c.0 + sc().i(9)).to_string()
                    y=move || corner().map_or(-1000, |c| c.1 + sc().i(6)).to_string()
                    font-size=move || sc().font(12.0).to_string()
                    font-family="sans-serif"
                    dominant-baseline="hanging"
                    fill=TARGET_CSS
                >
                    {label}
                </text>
            </g>
        }
    };
    view! {
        <svg
            class="overlay"
            data-testid="chart-theta-v-tools"
            data-x-range=move || window.get().map(|w| w.axis_window().x_text())
            data-y-range=move || window.get().map(|w| w.axis_window().y_text())
            aria-hidden="true"
            viewBox=move || {
                let (w, h) = size.get();
                format!("0 0 {} {}", w.max(1), h.max(1))
            }
        >
            <svg
                x=clip_of(|r| r.x0)
                y=clip_of(|r| r.y0)
                width=clip_of(|r| (r.x1 - r.x0).max(0))
                height=clip_of(|r| (r.y1 - r.y0).max(0))
                viewBox=move || {
                    clip_rect
                        .get()
                        .map(|r| format!("{} {} {} {}", r.x0, r.y0, (r.x1 - r.x0).max(1), (r.y1 - r.y0).max(1)))
                        .unwrap_or_else(|| "0 0 1 1".to_string())
                }
                overflow="hidden"
            >
                <polygon
                    data-testid="theta-v-band"
                    data-points=move || band_px.with(|b| b.as_ref().map(|(p, _)| p.len().to_string()))
                    fill=BAND_CSS
                    fill-opacity="0.22"
                    stroke=BAND_CSS
                    stroke-opacity="0.5"
                    stroke-width=move || sc().u(1).to_string()
                    points=move || {
                        band_px
                            .with(|b| {
                                b.as_ref().map(|(p, _)| {
                                    p.iter().map(|(x, y)| format!("{x},{y}")).collect::<Vec<_>>().join(" ")
                                })
                            })
                            .unwrap_or_default()
                    }
                ></polygon>
                {mark(theta_mark, "theta-v-target", "target θ:")}
                {mark(tip_mark, "theta-v-target-tip", "target tip:")}
            </svg>
        </svg>
    }
}

/// The targets' colour (Okabe–Ito reddish purple).
const TARGET_CSS: &str = "#cc79a7";
/// The band's colour (Okabe–Ito sky blue).
const BAND_CSS: &str = "#56b4e9";
