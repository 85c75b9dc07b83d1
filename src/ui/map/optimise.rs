//! "Optimise θ at the limit" over the map's two parameters: an
//! [`Optimizer`] run in slices by the page's runner
//! ([`super::super::job::drive`]), restarted by a new design, scene,
//! accuracy or axis, and "Use the optimum".

use leptos::prelude::*;

use crate::ui::erased::effect;

use super::super::job::drive;
use super::super::state::{now_ms, Accuracy, Design, DesignNoV, Effects};
use super::engine::AxisSel;
use super::sel::{MapSel, OptView};
use crate::design::optimize::{
    check_keys, voltage_within_limit, OptProgress, OptimizeOptions, Optimizer,
};
use crate::model::params::{fmt_num, spec, Params};
use crate::model::Scene;
use crate::numerics::solver::Options;
use crate::plot::format::sig;

/// What an optimisation depends on: the design without V (the objective
/// is taken at the limit voltage), the scene, the accuracy, the keys.
#[derive(Clone, Copy, Debug, PartialEq)]
struct OptKey {
    base: Params,
    scene: Scene,
    opts: Options,
    keys: [&'static str; 2],
    /// The map's ranges the optimum is searched within.
    ranges: [(f64, f64); 2],
}

impl OptKey {
    fn of(p: &Params, scene: Scene, opts: Options, axes: [AxisSel; 2]) -> OptKey {
        let mut base = *p;
        base.v_kv = 0.0;
        OptKey {
            base,
            scene,
            opts,
            keys: axes.map(|a| a.key),
            ranges: axes.map(|a| (a.from, a.to)),
        }
    }
}

/// The optimiser's button, its result and "Use the optimum".
#[component]
pub(super) fn MapOptimiser(
    /// The panel's shared signals.
    sel: MapSel,
) -> impl IntoView {
    let Design(design) = expect_context::<Design>();
    let Effects(effects) = expect_context::<Effects>();
    let Accuracy(opts) = expect_context::<Accuracy>();
    let DesignNoV(no_v) = expect_context::<DesignNoV>();
    let MapSel {
        x,
        y,
        path,
        optimum,
        ..
    } = sel;
    // What "Use the optimum" did to V, if anything.
    let apply_note = RwSignal::new(None::<String>);
    // The optimiser over the map's two parameters.
    let can_optimise = move || {
        let (a, b) = (x.get().key, y.get().key);
        check_keys(&no_v.get(), &[a, b]).is_ok()
    };
    let busy = RwSignal::new(false);
    // The running optimisation: its generation (a newer start makes older
    // slices stop), what it depends on, its progress; the longest slice
    // and step seen.
    let generation = StoredValue::new(0u64);
    let opt_key = StoredValue::new(None::<OptKey>);
    let opt_progress = RwSignal::new(None::<OptProgress>);
    let opt_state = RwSignal::new("idle");
    let opt_chunk = RwSignal::new(0.0f64);
    let opt_step = RwSignal::new(0.0f64);
    let opt_restarts = RwSignal::new(0u32);
    let opt_p95 = RwSignal::new(0.0f64);
    let opt_steps = RwSignal::new((0u64, 0u32));
    let current_key = move || {
        OptKey::of(
            &design.get_untracked(),
            effects.get_untracked(),
            opts.get_untracked(),
            [x.get_untracked(), y.get_untracked()],
        )
    };
    let start_opt = move |restarted: bool| {
        generation.update_value(|g| *g += 1);
        let me = generation.get_value();
        let key = current_key();
        let [a, b] = key.keys;
        optimum.set(None);
        path.set(Vec::new());
        apply_note.set(None);
        opt_restarts.set(if restarted {
            opt_restarts.get_untracked() + 1
        } else {
            0
        });
        // Within the map's ranges, so that the optimum is on the map.
        let o = Optimizer::new(
            &design.get_untracked(),
            key.scene,
            &[a, b],
            None,
            &key.opts,
            &OptimizeOptions::default(),
        )
        .and_then(|o| o.within(&key.ranges));
        let o = match o {
            Ok(o) => o,
            Err(e) => {
                opt_key.set_value(None);
                optimum.set(Some(Err(e.to_string())));
                busy.set(false);
                opt_state.set("done");
                return;
            }
        };
        opt_key.set_value(Some(key));
        busy.set(true);
        opt_state.set("running");
        opt_progress.set(None);
        let t0 = now_ms();
        drive(
            o,
            Optimizer::step,
            move || generation.get_value() == me,
            move |o: &Optimizer, s| {
                if s.chunk_ms > opt_chunk.get_untracked() {
                    opt_chunk.set(s.chunk_ms);
                }
                if s.longest_step_ms > opt_step.get_untracked() {
                    opt_step.set(s.longest_step_ms);
                }
                opt_p95.set(s.chunk_p95_ms);
                opt_steps.set((s.steps, s.slow_steps));
                opt_progress.set(Some(o.progress()));
            },
            move |mut o, total| {
                let wall_ms = now_ms() - t0;
                opt_key.set_value(None);
                opt_progress.set(None);
                if let Some(r) = o.take_result() {
                    let v = r.map(|o| OptView {
                        ranges: key.ranges,
                        edges: o
                            .keys
                            .iter()
                            .zip(&o.at_bound)
                            .filter_map(|(k, b)| b.map(|b| format!("{k} at its {} end", b.key())))
                            .collect(),
                        keys: [a, b],
                        values: [o.values[0], o.values[1]],
                        theta_deg: o.objective.theta_rad.to_degrees(),
                        limit_kv: o.objective.limit_kv,
                        by: o.objective.by.key(),
                        iterations: o.iterations,
                        status: o.status.key(),
                        ms: total.work_ms,
                        wall_ms,
                        path: o.path.iter().map(|(v, _)| (v[0], v[1])).collect(),
                    });
                    path.set(v.as_ref().map(|v| v.path.clone()).unwrap_or_default());
                    optimum.set(Some(v.map_err(|e| e.to_string())));
                }
                busy.set(false);
                opt_state.set("done");
            },
        );
    };
    let on_optimise = move |_| start_opt(false);
    // A new design (not V alone), scene, accuracy or axis while the
    // optimiser runs: restart it from there (or stop, if the axes cannot
    // be optimised).
    effect(move |_| {
        let key = OptKey::of(&design.get(), effects.get(), opts.get(), [x.get(), y.get()]);
        if let Some(k) = opt_key.get_value() {
            if k != key {
                if check_keys(&design.get_untracked(), &key.keys).is_ok() {
                    start_opt(true);
                } else {
                    generation.update_value(|g| *g += 1);
                    opt_key.set_value(None);
                    opt_progress.set(None);
                    busy.set(false);
                    opt_state.set("done");
                }
            }
        }
    });
    // The optimum into the design, and V below the optimum's limit when
    // it was past it (breakdown or pull-in of the new design), said so.
    let apply = move |_| {
        if let Some(Ok(v)) = optimum.get_untracked() {
            let mut p = design.get_untracked();
            for (k, val) in v.keys.iter().zip(v.values) {
                let _ = p.set(k, val);
            }
            let step = spec("V").map_or(0.01, |s| s.step);
            let old = p.v_kv;
            let (new_v, lowered) = voltage_within_limit(old, v.limit_kv, step);
            if lowered && p.set("V", new_v).is_ok() {
                apply_note.set(Some(format!(
                    "V lowered from {} to {} kV: the optimum's limit ({}) is {} kV.",
                    fmt_num(old),
                    fmt_num(new_v),
                    v.by.replace('_', "-"),
                    sig(v.limit_kv, 4)
                )));
            } else {
                apply_note.set(None);
            }
            design.set(p);
        }
    };
    let optimum_text = move || match optimum.get() {
        None if busy.get() => match opt_progress.get() {
            Some(p) => format!(
                "optimising… iteration {}, {} evaluations, θ = {}°{}",
                p.iterations,
                p.evaluations,
                sig(p.theta_rad.to_degrees(), 5),
                if opt_restarts.get() > 0 {
                    " (restarted: the design changed)"
                } else {
                    ""
                }
            ),
            None => "optimising…".to_string(),
        },
        None => String::new(),
        Some(Err(e)) => e,
        Some(Ok(v)) => result_text(&v),
    };
    let optimum_value = move || match optimum.get() {
        Some(Ok(v)) => Some(format!("{}", v.theta_deg)),
        _ => None,
    };
    let optimum_limit = move || match optimum.get() {
        Some(Ok(v)) => Some(format!("{}", v.limit_kv)),
        _ => None,
    };
    let optimum_at = move || match optimum.get() {
        Some(Ok(v)) => Some(format!("{},{}", v.values[0], v.values[1])),
        _ => None,
    };
    view! {
        <div class="map-opt">
            <button
                type="button"
                data-testid="map-optimize"
                prop:disabled=move || !can_optimise() || busy.get()
                on:click=on_optimise
            >
                "Optimise θ at the limit"
            </button>
            <span
                class="note"
                data-testid="map-optimum"
                data-value=move || optimum_value()
                data-limit-kv=move || optimum_limit()
                data-at=move || optimum_at()
                data-state=move || opt_state.get()
                data-longest-chunk=move || format!("{:.1}", opt_chunk.get())
                data-longest-step=move || format!("{:.2}", opt_step.get())
                data-chunk-p95=move || format!("{:.1}", opt_p95.get())
                data-steps=move || opt_steps.get().0.to_string()
                data-slow-steps=move || opt_steps.get().1.to_string()
                data-restarts=move || opt_restarts.get().to_string()
            >
                {move || optimum_text()}
            </span>
            <Show when=move || matches!(optimum.get(), Some(Ok(_)))>
                <button type="button" data-testid="map-apply" on:click=apply>
                    "Use the optimum"
                </button>
            </Show>
            <span
                class="note"
                data-testid="map-apply-note"
                hidden=move || apply_note.with(Option::is_none)
            >
                {move || apply_note.get().unwrap_or_default()}
            </span>
        </div>
    }
}

/// An optimum in words: where, θ and the limit, the ranges searched (and
/// the keys at their ends), the iterations and the time.
fn result_text(v: &OptView) -> String {
    format!(
        "{} = {}, {} = {}: θ = {}° at {} kV (limited by {}), the best within the map's ranges ({} {}–{}, {} {}–{}){}; {} iterations ({}), {} ms of work ({} ms on the clock, in slices)",
        v.keys[0],
        sig(v.values[0], 5),
        v.keys[1],
        sig(v.values[1], 5),
        sig(v.theta_deg, 5),
        sig(v.limit_kv, 4),
        v.by,
        v.keys[0],
        fmt_num(v.ranges[0].0),
        fmt_num(v.ranges[0].1),
        v.keys[1],
        fmt_num(v.ranges[1].0),
        fmt_num(v.ranges[1].1),
        if v.edges.is_empty() {
            String::new()
        } else {
            format!(
                "; on the map's edge ({}): a wider range may do better",
                v.edges.join(", ")
            )
        },
        v.iterations,
        v.status,
        sig(v.ms, 3),
        sig(v.wall_ms, 3)
    )
}
