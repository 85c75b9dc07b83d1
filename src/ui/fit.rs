//! Fitting to measurements on the page (issue 10, item 3): paste or upload
//! measured points (CSV `V_kV,theta_deg[,sigma_deg]`, the same reader as
//! `dea fit --data`), tick the parameters to fit, and Fit runs
//! [`crate::model::fit::fit`] (Levenberg–Marquardt, the CLI's function)
//! on the current design and scene. The results table gives each fitted
//! value with its standard error, the residual RMS and the iterations
//! (each with its exact number in `data-value`), the residual plot shows
//! θ_model − θ_measured against V, and Apply makes the fitted design the
//! current one (so the link follows). Errors are the model's own text,
//! naming the data line or the parameter.
//!
//! The fit runs on the main thread in one piece, after a timer so the
//! "Fitting…" state is painted first. One LM step costs (2k + 1)·n cold
//! solves (central-difference Jacobian and the trial point; k keys, n
//! points); a cold solve is a few µs, so a typical fit (tens of points,
//! one to three keys, under 20 steps) takes a few ms; the time of every
//! fit is shown (`data-ms`) and the browser test bounds it. Data are
//! capped at [`MAX_POINTS`] points so the worst fit stays short.

use leptos::html::Canvas;
use leptos::prelude::*;
use wasm_bindgen_futures::JsFuture;

use super::charts::keep_painted;
use super::state::{now_ms, Accuracy, Design, Effects, Viewport};
use crate::model::fit::{fit, parse_csv, Fit, FitOptions};
use crate::model::params::{fmt_num, Group, SPECS};
use crate::plot;
use crate::plot::residuals::Residuals;

/// Most data points a fit on the page takes (a `dea sweep` export of the
/// default 301 voltages fits; larger sets go to `dea fit`).
pub const MAX_POINTS: usize = 400;

/// Largest file read, bytes (400 lines of three numbers are ~10 kB; a
/// full `dea sweep` export with every column is ~60 kB).
const MAX_FILE_BYTES: f64 = 256.0 * 1024.0;

/// A finished fit, with what the residual plot and the table need.
#[derive(Clone, Debug)]
struct Done {
    fit: Fit,
    v_kv: Vec<f64>,
    sigma_deg: Vec<Option<f64>>,
    ignored: Vec<String>,
    /// Wall time of the fit, ms.
    ms: f64,
}

/// The fit panel.
#[component]
pub fn FitPanel() -> impl IntoView {
    let Design(design) = expect_context::<Design>();
    let Effects(scene) = expect_context::<Effects>();
    let Accuracy(acc) = expect_context::<Accuracy>();
    let text = RwSignal::new(String::new());
    let chosen = RwSignal::new(vec!["c1"]);
    let result = RwSignal::new(None::<Done>);
    let error = RwSignal::new(None::<(String, String)>);
    let busy = RwSignal::new(false);
    let applied = RwSignal::new(false);
    // The keys offered: every numeric design key the current model uses,
    // except V (the load of each point) and the geometry's.
    let offered = Memo::new(move |_| {
        design.with(|p| {
            SPECS
                .iter()
                .filter(|sp| matches!(sp.group, Group::Material | Group::Limits | Group::Geometry))
                .filter(|sp| p.uses(sp))
                .map(|sp| (sp.key, sp.label, sp.unit, sp.group))
                .collect::<Vec<_>>()
        })
    });
    let run = move || {
        error.set(None);
        applied.set(false);
        let data = match text.with_untracked(|t| parse_csv(t)) {
            Ok(d) => d,
            Err(e) => {
                error.set(Some((e.key.clone(), e.message)));
                result.set(None);
                return;
            }
        };
        if data.points.len() > MAX_POINTS {
            error.set(Some((
                "data".into(),
                format!(
                    "{} points: the page fits at most {MAX_POINTS} (use `dea fit` for more)",
                    data.points.len()
                ),
            )));
            result.set(None);
            return;
        }
        // Keys in the order offered, whatever the order they were ticked.
        let keys: Vec<&str> = offered.with_untracked(|o| {
            chosen.with_untracked(|c| o.iter().map(|x| x.0).filter(|k| c.contains(k)).collect())
        });
        let start = design.get_untracked();
        let t0 = now_ms();
        let r = fit(
            &start,
            scene.get_untracked(),
            &keys,
            &data.points,
            &acc.get_untracked(),
            &FitOptions::default(),
        );
        let ms = now_ms() - t0;
        match r {
            Ok(f) => result.set(Some(Done {
                v_kv: data.points.iter().map(|p| p.v_kv).collect(),
                sigma_deg: data.points.iter().map(|p| p.sigma_deg).collect(),
                ignored: data.ignored_columns,
                fit: f,
                ms,
            })),
            Err(e) => {
                error.set(Some((e.key.clone(), e.message)));
                result.set(None);
            }
        }
    };
    let Viewport(viewport) = expect_context::<Viewport>();
    let on_fit = move |_| {
        busy.set(true);
        // After a timer: the button shows "Fitting…" before the fit runs.
        set_timeout(
            move || {
                run();
                busy.set(false);
                // The residual chart was hidden until now: let it measure
                // its canvas once it is laid out.
                set_timeout(
                    move || viewport.update(|n| *n += 1),
                    std::time::Duration::from_millis(0),
                );
            },
            std::time::Duration::from_millis(0),
        );
    };
    let on_file = move |ev: leptos::ev::Event| {
        let input = event_target::<web_sys::HtmlInputElement>(&ev);
        let Some(file) = input.files().and_then(|f| f.get(0)) else {
            return;
        };
        input.set_value("");
        let name = file.name();
        if file.size() > MAX_FILE_BYTES {
            error.set(Some((
                "data".into(),
                format!("{name}: file too large ({} bytes)", file.size()),
            )));
            return;
        }
        let promise = file.text();
        leptos::task::spawn_local(async move {
            match JsFuture::from(promise)
                .await
                .ok()
                .and_then(|v| v.as_string())
            {
                Some(t) => {
                    error.set(None);
                    text.set(t);
                }
                None => error.set(Some(("data".into(), format!("{name} could not be read")))),
            }
        });
    };
    let apply = move |_| {
        if let Some(p) = result.with_untracked(|r| r.as_ref().map(|r| r.fit.params)) {
            design.set(p);
            applied.set(true);
        }
    };
    let residuals = Memo::new(move |_| {
        result.with(|r| {
            r.as_ref().map(|r| Residuals {
                v_kv: r.v_kv.clone(),
                r_deg: r.fit.residuals_deg.clone(),
                sigma_deg: r.sigma_deg.clone(),
                rms_deg: r.fit.residual_rms_deg,
            })
        })
    });
    let node = NodeRef::<Canvas>::new();
    keep_painted(node, residuals, |a, r, scale| {
        let _ = plot::residuals::draw_with(a, r, scale);
        None
    });
    let checkboxes = move || {
        offered
            .get()
            .into_iter()
            .map(|(key, label, unit, _)| {
                let on = move || chosen.with(|c| c.contains(&key));
                let unit = if unit.is_empty() {
                    String::new()
                } else {
                    format!(" ({unit})")
                };
                view! {
                    <label class="check" title=format!("{label}{unit}")>
                        <input
                            type="checkbox"
                            data-testid=format!("fit-key-{key}")
                            prop:checked=on
                            on:change=move |ev| {
                                let yes = event_target_checked(&ev);
                                chosen.update(|c| {
                                    c.retain(|k| *k != key);
                                    if yes {
                                        c.push(key);
                                    }
                                });
                            }
                        />
                        {key}
                    </label>
                }
            })
            .collect_view()
    };
    let table = move || {
        result.with(|r| {
            r.as_ref().map(|r| {
                let f = &r.fit;
                let rows = f
                    .keys
                    .iter()
                    .zip(&f.values)
                    .zip(&f.std_error)
                    .map(|((k, v), se)| {
                        let se_text = if se.is_finite() {
                            plot::format::sig(*se, 3)
                        } else {
                            "—".into()
                        };
                        let se_val = se.is_finite().then(|| fmt_num(*se));
                        view! {
                            <tr data-testid=format!("fit-row-{k}")>
                                <th scope="row">{*k}</th>
                                <td data-testid=format!("fit-value-{k}") data-value=fmt_num(*v)>
                                    {plot::format::sig(*v, 6)}
                                </td>
                                <td data-testid=format!("fit-se-{k}") data-value=se_val>
                                    {se_text}
                                </td>
                            </tr>
                        }
                    })
                    .collect_view();
                let ignored = (!r.ignored.is_empty())
                    .then(|| format!("Columns ignored: {}.", r.ignored.join(", ")));
                view! {
                    <table class="fit-results" data-testid="fit-results" data-ms=format!("{:.2}", r.ms)>
                        <thead>
                            <tr><th scope="col">"key"</th><th scope="col">"fitted"</th><th scope="col">"std. error"</th></tr>
                        </thead>
                        <tbody>{rows}</tbody>
                    </table>
                    <p class="fit-summary">
                        "Residual RMS "
                        <span data-testid="fit-rms" data-value=fmt_num(f.residual_rms_deg)>
                            {plot::format::sig(f.residual_rms_deg, 3)}
                        </span>
                        "°, "
                        <span data-testid="fit-iterations" data-value=f.iterations.to_string()>
                            {f.iterations.to_string()}
                        </span>
                        " iterations ("
                        <span data-testid="fit-status">{f.status.key()}</span>
                        "), "
                        {f.solves.to_string()}
                        " solves in "
                        <span data-testid="fit-ms" data-value=format!("{}", r.ms)>{format!("{:.1}", r.ms)}</span>
                        " ms. "
                        {ignored}
                    </p>
                }
            })
        })
    };
    view! {
        <section class="panel fit" data-testid="fit-panel" aria-labelledby="fit-title">
            <h2 id="fit-title">"Fit to measurements"</h2>
            <p class="note">
                "Paste CSV with a header "
                <code>"V_kV,theta_deg"</code>
                " (optional "
                <code>"sigma_deg"</code>
                "), or a "
                <code>"dea sweep"</code>
                " export; the ticked parameters of the current design are fitted by Levenberg–Marquardt, as "
                <code>"dea fit"</code>
                " does."
            </p>
            <textarea
                data-testid="fit-data"
                class="fit-data"
                rows="6"
                spellcheck="false"
                aria-label="Measured points as CSV: V_kV,theta_deg[,sigma_deg]"
                placeholder="V_kV,theta_deg,sigma_deg\n2,6.9,0.2\n4,27.1,0.2"
                prop:value=move || text.get()
                on:input=move |ev| text.set(event_target_value(&ev))
            ></textarea>
            <div class="fit-row">
                <label class="button file">
                    "Load CSV…"
                    <input
                        type="file"
                        class="visually-hidden"
                        accept=".csv,text/csv,text/plain"
                        data-testid="fit-file"
                        aria-label="Load measured points from a CSV file"
                        on:change=on_file
                    />
                </label>
            </div>
            <fieldset class="fit-keys">
                <legend>"Parameters to fit"</legend>
                {checkboxes}
            </fieldset>
            <div class="fit-row">
                <button
                    type="button"
                    data-testid="fit-run"
                    disabled=move || busy.get()
                    aria-busy=move || if busy.get() { "true" } else { "false" }
                    on:click=on_fit
                >
                    {move || if busy.get() { "Fitting…" } else { "Fit" }}
                </button>
                <button
                    type="button"
                    data-testid="fit-apply"
                    disabled=move || result.with(Option::is_none)
                    title="Make the fitted design the current design"
                    on:click=apply
                >
                    "Apply"
                </button>
                <span class="note" data-testid="fit-applied" role="status">
                    {move || applied.get().then_some("Applied: the fitted design is now the current design.")}
                </span>
            </div>
            <p
                class="error"
                role="alert"
                data-testid="fit-error"
                data-key=move || error.with(|e| e.as_ref().map(|e| e.0.clone()))
                hidden=move || error.with(Option::is_none)
            >
                {move || error.with(|e| e.as_ref().map(|e| e.1.clone()))}
            </p>
            {table}
            <figure class="chart chart-residuals" hidden=move || result.with(Option::is_none)>
                <figcaption>"Residuals: θ model − measured against V"</figcaption>
                <canvas
                    node_ref=node
                    data-testid="chart-residuals"
                    data-points=move || result.with(|r| r.as_ref().map(|r| r.v_kv.len().to_string()))
                    role="img"
                    aria-label="Fit residuals in degrees against the measured voltage"
                ></canvas>
            </figure>
        </section>
    }
}
