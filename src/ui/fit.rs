//! Fitting to measurements on the page: paste or upload
//! measured points (CSV `V_kV,theta_deg[,sigma_deg]`, the same reader as
//! `dea fit --data`), tick the parameters to fit, and Fit runs
//! [`crate::design::fit::fit`] (Levenberg–Marquardt, the CLI's function)
//! on the current design and scene. The results table gives each fitted
//! value with its standard error, the residual RMS and the iterations
//! (each with its exact number in `data-value`), the residual plot shows
//! θ_model − θ_measured against V, and Apply makes the fitted design the
//! current one (so the link follows). Errors are the model's own text,
//! naming the data line or the parameter.
//!
//! The fit runs on the main thread in time slices ([`super::slices`]):
//! [`Fitter`] steps (a block of at most
//! [`FIT_BLOCK`](crate::design::fit::FIT_BLOCK) solves each) for
//! about 4 ms per `setTimeout` task, so the page stays responsive while a
//! long fit runs (the 301-point, three-key fit is ~30 000 solves, ~100 ms
//! of work). While it runs the button says "Fitting…" and
//! `data-testid="fit-progress"` shows the iterations and solves so far;
//! it also publishes `data-state` (`idle`, `running`, `done`),
//! `data-longest-chunk` and `data-longest-step` (ms, the longest slice and
//! the longest single step of any fit on this page) and `data-chunk-p95`
//! (the last fit's 95th-percentile slice) for the browser tests.
//! A change of the design, the scene or the accuracy while a fit runs
//! restarts it from the new design (the same data and keys); V alone does
//! not (the points carry their own V), and Apply keeps the current V.
//! `data-ms` is the fit's work (its slices added up), the wall time is
//! shown beside it. Data are capped at [`MAX_POINTS`] points so the worst
//! fit stays short.

use leptos::html::Canvas;
use leptos::prelude::*;

use crate::ui::erased::{effect, memo};
use wasm_bindgen_futures::JsFuture;

use super::job::{drive, Slice};
use super::paint::keep_painted;
use super::state::{now_ms, Accuracy, Design, DesignNoV, Effects, Viewport};
use crate::design::fit::{parse_csv, Data, Fit, FitOptions, FitProgress, Fitter};
use crate::model::params::{fmt_num, Group, Params, SPECS};
use crate::model::Scene;
use crate::numerics::solver::Options;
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
    /// The fit's work (its slices added up), ms.
    ms: f64,
    /// Wall time from the click (or the restart) to the result, ms.
    wall_ms: f64,
    /// Whether it was restarted by a change of the design.
    restarted: bool,
}

/// What a fit depends on besides the data and keys: the design without V
/// (each point has its own), the scene and the accuracy.
fn fit_key(p: &Params, scene: Scene, acc: Options) -> (Params, Scene, Options) {
    let mut p = *p;
    p.v_kv = 0.0;
    (p, scene, acc)
}

/// The running fit, for restarts.
#[derive(Clone)]
struct Job {
    data: Data,
    keys: Vec<&'static str>,
    key: (Params, Scene, Options),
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
    // The design Apply set; the note says so only while the design is
    // still that one (at any V): an Undo or an edit afterwards left it
    // claiming "the fitted design is now the current design".
    let applied = RwSignal::new(None::<Params>);
    // What ignores V reads the design without it (one memo for all).
    let DesignNoV(no_v) = expect_context::<DesignNoV>();
    let still_applied = memo(move |_| {
        applied.with(|a| {
            (*a).is_some_and(|mut a| {
                a.v_kv = 0.0;
                no_v.with(|d| a == *d)
            })
        })
    });
    // The keys offered: every numeric design key the current model uses,
    // except V (the load of each point) and the geometry's.
    let offered = memo(move |_| {
        no_v.with(|p| {
            SPECS
                .iter()
                .filter(|sp| matches!(sp.group, Group::Material | Group::Limits | Group::Geometry))
                .filter(|sp| p.uses(sp))
                .map(|sp| (sp.key, sp.label, sp.unit, sp.group))
                .collect::<Vec<_>>()
        })
    });
    // The running fit: its generation (a newer start makes older slices
    // stop), its inputs, its progress; the longest slice and step seen.
    let generation = StoredValue::new(0u64);
    let job = StoredValue::new(None::<Job>);
    let progress = RwSignal::new(None::<FitProgress>);
    let state = RwSignal::new("idle");
    let longest_chunk = RwSignal::new(0.0f64);
    let longest_step = RwSignal::new(0.0f64);
    let restarts = RwSignal::new(0u32);
    let chunk_p95 = RwSignal::new(0.0f64);
    let steps = RwSignal::new((0u64, 0u32));
    let Viewport(viewport) = expect_context::<Viewport>();
    let show_error = move |key: String, message: String| {
        error.set(Some((key, message)));
        result.set(None);
    };
    // Starts (or restarts) the fit of `j` from the current design.
    let start = move |j: Job, restarted: bool| {
        generation.update_value(|g| *g += 1);
        let me = generation.get_value();
        let p = design.get_untracked();
        let f = Fitter::new(
            &p,
            scene.get_untracked(),
            &j.keys,
            &j.data.points,
            &acc.get_untracked(),
            &FitOptions::default(),
        );
        let f = match f {
            Ok(f) => f,
            Err(e) => {
                show_error(e.key.clone(), e.message);
                job.set_value(None);
                busy.set(false);
                state.set("done");
                return;
            }
        };
        let mut j = j;
        j.key = fit_key(&p, scene.get_untracked(), acc.get_untracked());
        job.set_value(Some(j.clone()));
        result.set(None);
        restarts.set(if restarted {
            restarts.get_untracked() + 1
        } else {
            0
        });
        busy.set(true);
        state.set("running");
        progress.set(None);
        let t0 = now_ms();
        let note = move |s: Slice| {
            if s.chunk_ms > longest_chunk.get_untracked() {
                longest_chunk.set(s.chunk_ms);
            }
            if s.longest_step_ms > longest_step.get_untracked() {
                longest_step.set(s.longest_step_ms);
            }
            chunk_p95.set(s.chunk_p95_ms);
            steps.set((s.steps, s.slow_steps));
        };
        drive(
            f,
            Fitter::step,
            move || generation.get_value() == me,
            move |f: &Fitter, s| {
                note(s);
                progress.set(Some(f.progress()));
            },
            move |mut f, total| {
                let wall_ms = now_ms() - t0;
                job.set_value(None);
                progress.set(None);
                match f.take_result() {
                    Some(Ok(fit)) => result.set(Some(Done {
                        v_kv: j.data.points.iter().map(|p| p.v_kv).collect(),
                        sigma_deg: j.data.points.iter().map(|p| p.sigma_deg).collect(),
                        ignored: j.data.ignored_columns,
                        fit,
                        ms: total.work_ms,
                        wall_ms,
                        restarted,
                    })),
                    Some(Err(e)) => show_error(e.key.clone(), e.message),
                    None => {}
                }
                busy.set(false);
                state.set("done");
                // The residual chart was hidden until now: let it measure
                // its canvas once it is laid out.
                set_timeout(
                    move || viewport.update(|n| *n += 1),
                    std::time::Duration::from_millis(0),
                );
            },
        );
    };
    let on_fit = move |_| {
        error.set(None);
        applied.set(None);
        let data = match text.with_untracked(|t| parse_csv(t)) {
            Ok(d) => d,
            Err(e) => return show_error(e.key.clone(), e.message),
        };
        if data.points.len() > MAX_POINTS {
            return show_error(
                "data".into(),
                format!(
                    "{} points: the page fits at most {MAX_POINTS} (use `dea fit` for more)",
                    data.points.len()
                ),
            );
        }
        // Keys in the order offered, whatever the order they were ticked.
        let keys: Vec<&'static str> = offered.with_untracked(|o| {
            chosen.with_untracked(|c| o.iter().map(|x| x.0).filter(|k| c.contains(k)).collect())
        });
        let key = fit_key(
            &design.get_untracked(),
            scene.get_untracked(),
            acc.get_untracked(),
        );
        start(Job { data, keys, key }, false);
    };
    // A new design (not V alone), scene or accuracy while a fit runs:
    // restart it from there.
    effect(move |_| {
        let key = fit_key(&no_v.get(), scene.get(), acc.get());
        if let Some(j) = job.get_value() {
            if j.key != key {
                error.set(None);
                start(j, true);
            }
        }
    });
    let on_file = move |ev: leptos::ev::Event| read_file(&ev, text, error);
    let apply = move |_| {
        if let Some(mut p) = result.with_untracked(|r| r.as_ref().map(|r| r.fit.params)) {
            // The fitted design at the current V (a drag during the fit
            // does not restart it: the points carry their own V).
            p.v_kv = design.get_untracked().v_kv;
            design.set(p);
            applied.set(Some(p));
        }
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
            <FitKeys offered chosen />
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
                <FitProgressNote state progress restarts longest_chunk longest_step chunk_p95 steps />
                <span class="note" data-testid="fit-applied" role="status">
                    {move || still_applied.get().then_some("Applied: the fitted design is now the current design.")}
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
            <FitResults result />
        </section>
    }
}

/// The parameters offered for fitting, as checkboxes.
#[component]
fn FitKeys(
    /// (key, label, unit, group) of each parameter offered.
    offered: Memo<Vec<(&'static str, &'static str, &'static str, Group)>>,
    /// The keys ticked.
    chosen: RwSignal<Vec<&'static str>>,
) -> impl IntoView {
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
                            prop:checked=move || on()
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
    view! {
        <fieldset class="fit-keys">
            <legend>"Parameters to fit"</legend>
            {move || checkboxes()}
        </fieldset>
    }
}

/// The fitted values with their standard errors, the fit's summary and
/// the residual chart.
#[component]
fn FitResults(
    /// The finished fit, if any.
    result: RwSignal<Option<Done>>,
) -> impl IntoView {
    let residuals = memo(move |_| {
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
                        " ms of work ("
                        {format!("{:.0}", r.wall_ms)}
                        " ms on the clock, in slices"
                        {r.restarted.then_some("; restarted when the design changed")}
                        "). "
                        {ignored}
                    </p>
                }
            })
        })
    };
    view! {
        {move || table()}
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
    }
}

/// The running fit's progress, with its slices' timings for the tests.
#[component]
fn FitProgressNote(
    state: RwSignal<&'static str>,
    progress: RwSignal<Option<FitProgress>>,
    restarts: RwSignal<u32>,
    longest_chunk: RwSignal<f64>,
    longest_step: RwSignal<f64>,
    chunk_p95: RwSignal<f64>,
    /// Steps so far, and the slow ones.
    steps: RwSignal<(u64, u32)>,
) -> impl IntoView {
    view! {
        <span
            class="note"
            data-testid="fit-progress"
            role="status"
            data-state=move || state.get()
            data-longest-chunk=move || format!("{:.1}", longest_chunk.get())
            data-longest-step=move || format!("{:.2}", longest_step.get())
            data-chunk-p95=move || format!("{:.1}", chunk_p95.get())
            data-steps=move || steps.get().0.to_string()
            data-slow-steps=move || steps.get().1.to_string()
            data-restarts=move || restarts.get().to_string()
        >
            {move || {
                progress
                    .get()
                    .map(|p| {
                        format!(
                            "iteration {}, {} solves{}",
                            p.iterations,
                            p.solves,
                            if restarts.get() > 0 { " (restarted: the design changed)" } else { "" }
                        )
                    })
            }}
        </span>
    }
}

/// Reads the file a file input picked into `text` (an error names why
/// not: too large, unreadable).
fn read_file(
    ev: &leptos::ev::Event,
    text: RwSignal<String>,
    error: RwSignal<Option<(String, String)>>,
) {
    let input = event_target::<web_sys::HtmlInputElement>(ev);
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
}
