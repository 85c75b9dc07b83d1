//! What the integrators' accuracy costs in time, on the Accuracy panel in
//! a scene with `inertia` (`dynamics-accuracy`): on "Measure", every method × tolerance (or RK4
//! step) runs the step response to 1 s in slices
//! ([`crate::analysis::dynamics::AccuracyJob`], one simulation per step),
//! each timed with the page's clock, and the table shows its error of θ(1 s)
//! against a dopri5 run at 1e-12, its steps, evaluations and ms per run —
//! what `dea accuracy --dynamics` prints.

use leptos::prelude::*;

use crate::ui::erased::effect;

use super::job::drive;
use super::state::{now_ms, Derived};
use crate::analysis::dynamics::{AccuracyJob, AccuracyRow};
use crate::plot::format::sig;

/// Simulated time of each measured run, s.
const T_END: f64 = 1.0;

fn step(job: &mut AccuracyJob) -> bool {
    let mut clock = |f: &mut dyn FnMut()| {
        let t0 = now_ms();
        f();
        (now_ms() - t0) * 1e6
    };
    job.step(&mut clock)
}

fn row_view(r: &AccuracyRow) -> impl IntoView {
    let setting = match (r.tol, r.dt_s) {
        (Some(t), _) => format!("tol {t:e}"),
        (_, Some(dt)) => format!("h = {} s", sig(dt, 2)),
        _ => String::new(),
    };
    let err = r
        .error_deg
        .map_or("did not finish".to_string(), |e| format!("{e:.1e}°"));
    view! {
        <tr data-method=r.method.key() data-error=r.error_deg.map(|e| e.to_string())>
            <td>{r.method.key()}</td>
            <td>{setting}</td>
            <td>{err}</td>
            <td>{r.steps}</td>
            <td>{r.evaluations}</td>
            <td>{format!("{:.2}", r.ns_per_run * 1e-6)}</td>
        </tr>
    }
}

#[component]
pub fn DynamicsAccuracy() -> impl IntoView {
    let d = expect_context::<Derived>();
    let rows = RwSignal::new(Vec::<AccuracyRow>::new());
    let reference = RwSignal::new(None::<f64>);
    let running = RwSignal::new(false);
    let error = RwSignal::new(None::<String>);
    let generation = StoredValue::new(0u64);
    // A new design or V makes a shown table stale: clear it.
    effect(move |_| {
        d.model.track();
        d.v_kv.track();
        generation.update_value(|g| *g += 1);
        rows.set(Vec::new());
        reference.set(None);
        running.set(false);
    });
    let measure = move |_| {
        let v = d.v_kv.get_untracked();
        let job = d.model.with_untracked(|m| {
            m.as_ref()
                .map_err(|e| e.clone())
                .and_then(|m| AccuracyJob::new(m, v, T_END).map_err(|e| e.message))
        });
        let job = match job {
            Ok(j) => j,
            Err(e) => {
                error.set(Some(e));
                return;
            }
        };
        error.set(None);
        generation.update_value(|g| *g += 1);
        let gen = generation.get_value();
        running.set(true);
        rows.set(Vec::new());
        drive(
            job,
            step,
            move || generation.get_value() == gen,
            move |j: &AccuracyJob, _| {
                rows.set(j.rows().to_vec());
                reference.set(j.reference_deg());
            },
            move |j: AccuracyJob, _| {
                rows.set(j.rows().to_vec());
                reference.set(j.reference_deg());
                running.set(false);
            },
        );
    };
    view! {
        <details class="dynamics-accuracy" data-testid="dynamics-accuracy">
            <summary>"Accuracy vs time of the integrators"</summary>
            <p class="note">
                {format!(
                    "Each integrator and tolerance runs the step response to {T_END} s; the error is |θ({T_END} s) − θ_ref| against dopri5 at tol 1e-12. Times are this browser's, one run each (dea accuracy --dynamics gives medians)."
                )}
            </p>
            <button
                type="button"
                data-testid="dynamics-accuracy-run"
                prop:disabled=move || running.get()
                on:click=measure
            >
                {move || if running.get() { "Measuring…" } else { "Measure" }}
            </button>
            <p class="note" data-testid="dynamics-accuracy-ref">
                {move || reference.get().map(|r| format!("reference θ({T_END} s) = {}°", sig(r, 10)))}
                {move || error.get()}
            </p>
            <table data-testid="dynamics-accuracy-table" data-rows=move || rows.with(Vec::len).to_string() data-done=move || (!running.get() && rows.with(|r| !r.is_empty())).to_string()>
                <thead>
                    <tr><th>"method"</th><th>"setting"</th><th>"error"</th><th>"steps"</th><th>"evaluations"</th><th>"ms per run"</th></tr>
                </thead>
                <tbody>{move || rows.with(|r| r.iter().map(row_view).collect_view())}</tbody>
            </table>
        </details>
    }
}
