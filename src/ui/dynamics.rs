//! The Dynamics panel (`dynamics` scene, or any scene with `inertia`):
//! θ(t) for the chosen drive with the static θ as a guide; a play control
//! that animates the side view in real time or slowed; the frequency
//! response (θ_pp and speed against f, log axes), computed in slices off
//! the input's task; the readouts `f-natural`, `rise-time`, `overshoot`,
//! `speed-max`, `added-mass`; and the lesson in words, with the current
//! numbers. Every number comes from [`crate::analysis::dynamics`].

use leptos::html::Canvas;
use leptos::prelude::*;

use crate::ui::erased::{effect, memo};

use super::job::drive;
use super::paint::keep_painted;
use super::state::{now_ms, Derived, Effects, Timed};
use crate::analysis::dynamics::{
    frequency_summary, log_space, static_theta, unwrap_phase, DynOptions, Dynamics, FreqRow,
    FreqSummary, PeriodicJob, Response, ResponseJob, RunEnd,
};
use crate::model::effects::Effect as PhysEffect;
use crate::model::motion::arc_points;
use crate::model::Model;
use crate::plot::dynamics::{
    draw_frequency, draw_response, draw_side, FrequencyChart, ResponseChart, SideView,
};
use crate::plot::format::sig;
use crate::plot::table1::Table1Chart;

/// Output points of the response on the page.
const OUTPUTS: f64 = 300.0;
/// The page's step budget for one response: ~0.1 s of work in the
/// browser at the worst (a stiff setting); the run says where it stopped.
const MAX_STEPS: u64 = 30_000;
/// Frequencies of the page's frequency response: f_natural/30 … ×30.
const FREQS: usize = 21;

/// The step (or sine, square) response and what the readouts need.
#[derive(Clone, Debug, PartialEq)]
struct Dyn {
    response: Response,
    f_natural_hz: f64,
    f_dry_hz: f64,
    added_mass: f64,
    glassy: f64,
    tau_max_s: Option<f64>,
    t_end_s: f64,
    l_opp_m: f64,
    drive: &'static str,
}

/// The response job the page runs in slices: the model's
/// [`ResponseJob`], built in its first slice (its static solve and branch
/// end are work too), one window of t per slice after that.
struct RespJob {
    model: Model,
    v_kv: f64,
    job: Option<ResponseJob>,
    failed: bool,
    generation: u64,
}

fn resp_step(j: &mut RespJob) -> bool {
    match &mut j.job {
        Some(job) => job.step(),
        None => {
            let t_end = j.model.design.effects.supply.t_end_s;
            let opts = DynOptions {
                dt_out: Some(t_end / OUTPUTS),
                max_steps: MAX_STEPS,
                ..DynOptions::default()
            };
            match ResponseJob::new(&j.model, j.v_kv, None, &opts) {
                Ok(job) => {
                    j.job = Some(job);
                    true
                }
                Err(_) => {
                    j.failed = true;
                    false
                }
            }
        }
    }
}

/// The readouts' numbers around a finished response, from the job's own
/// equation of motion.
fn finish(job: ResponseJob) -> Dyn {
    let dy = *job.dynamics();
    let response = job.finish();
    Dyn {
        response,
        f_natural_hz: dy.f_natural_hz(),
        f_dry_hz: dy.f_natural_dry_hz(),
        added_mass: dy.added_mass_ratio(),
        glassy: dy.glassy_ratio(),
        tau_max_s: dy.tau_max_s(),
        t_end_s: dy.model.design.effects.supply.t_end_s,
        l_opp_m: dy.model.design.geometry.l_opp,
        drive: crate::model::effects::Options::key(dy.drive),
    }
}

/// The frequency response job the page runs in slices.
struct FreqJob {
    dy: Dynamics,
    freqs: Vec<f64>,
    scale: [f64; 6],
    current: Option<PeriodicJob>,
    rows: Vec<FreqRow>,
    generation: u64,
}

fn freq_step(j: &mut FreqJob) -> bool {
    let i = j.rows.len();
    if i >= j.freqs.len() {
        return false;
    }
    let opts = DynOptions {
        tol: 1e-6,
        ..DynOptions::default()
    };
    let job = j
        .current
        .get_or_insert_with(|| PeriodicJob::new(j.dy, j.freqs[i], opts, j.scale));
    if !job.step() {
        if let Some(r) = job.row() {
            j.rows.push(r);
        }
        j.current = None;
    }
    j.rows.len() < j.freqs.len()
}

/// A readout with `data-value` (absent when there is no value).
fn readout(
    testid: &'static str,
    label: &'static str,
    value: impl Fn() -> Option<(f64, String)> + Send + Sync + Copy + 'static,
) -> impl IntoView {
    view! {
        <div class="readout">
            <dt>{label}</dt>
            <dd data-testid=testid data-value=move || value().map(|v| v.0.to_string())>
                {move || value().map_or_else(|| "—".to_string(), |v| v.1)}
            </dd>
        </div>
    }
}

/// Rows, summary and frequency window of the frequency response, and its
/// total work, ms.
type FreqState = (Vec<FreqRow>, Option<FreqSummary>, (f64, f64));

/// Runs the frequency response in slices whenever the design or V
/// changes while the panel is shown; a newer change drops the job.
fn frequency_in_slices(
    d: Derived,
    shown: Memo<bool>,
) -> (RwSignal<Option<FreqState>>, RwSignal<Option<f64>>) {
    let generation = StoredValue::new(0u64);
    let freq = RwSignal::new(None::<FreqState>);
    let freq_ms = RwSignal::new(None::<f64>);
    effect(move |_| {
        if !shown.get() {
            return;
        }
        let v = d.v_kv.get();
        let Some(model) = d.model.with(|m| m.as_ref().ok().copied()) else {
            freq.set(None);
            return;
        };
        let Ok(dy) = Dynamics::new(&model, v) else {
            freq.set(None);
            return;
        };
        let fn_hz = dy.f_natural_hz();
        if !fn_hz.is_finite() {
            freq.set(None);
            return;
        }
        let range = (fn_hz / 30.0, fn_hz * 30.0);
        let freqs = log_space(range.0, range.1, FREQS);
        let theta0 = model.rest_theta();
        let theta_s = static_theta(&model, v);
        let scale = dy.scale(theta_s.map_or(1e-3, |t| t - theta0));
        let static_pp = theta_s.map(|t| (t - theta0).abs().to_degrees());
        let gen = generation.get_value() + 1;
        generation.set_value(gen);
        freq.set(Some((Vec::new(), None, range)));
        freq_ms.set(None);
        let job = FreqJob {
            dy,
            freqs,
            scale,
            current: None,
            rows: Vec::new(),
            generation: gen,
        };
        drive(
            job,
            freq_step,
            move || generation.get_value() == gen,
            move |j: &FreqJob, _| {
                if j.generation == generation.get_value() {
                    let mut rows = j.rows.clone();
                    unwrap_phase(&mut rows);
                    freq.set(Some((rows, None, range)));
                }
            },
            move |j: FreqJob, total| {
                if j.generation != generation.get_value() {
                    return;
                }
                let mut rows = j.rows;
                unwrap_phase(&mut rows);
                let summary = frequency_summary(&j.dy, &rows, static_pp);
                freq.set(Some((rows, Some(summary), range)));
                freq_ms.set(Some(total.work_ms));
            },
        );
    });
    (freq, freq_ms)
}

/// The response to the drive, run in slices: a newer design or V drops
/// the running job. None while it runs, or without inertia.
fn response_in_slices(d: Derived, shown: Memo<bool>) -> RwSignal<Option<Timed<Dyn>>> {
    let timed = RwSignal::new(None::<Timed<Dyn>>);
    let generation = StoredValue::new(0u64);
    effect(move |_| {
        if !shown.get() {
            timed.set(None);
            return;
        }
        let v = d.v_kv.get();
        let Some(model) = d.model.with(|m| m.as_ref().ok().copied()) else {
            timed.set(None);
            return;
        };
        generation.update_value(|g| *g += 1);
        let gen = generation.get_value();
        let job = RespJob {
            model,
            v_kv: v,
            job: None,
            failed: false,
            generation: gen,
        };
        drive(
            job,
            resp_step,
            move || generation.get_value() == gen,
            |_, _| {},
            move |j: RespJob, total| {
                if j.generation != generation.get_value() {
                    return;
                }
                let Some(job) = j.job.filter(|_| !j.failed) else {
                    timed.set(None);
                    return;
                };
                timed.set(Some(Timed {
                    value: finish(job),
                    ms: total.work_ms,
                }));
            },
        );
    });
    timed
}

#[component]
pub fn DynamicsPanel() -> impl IntoView {
    let d = expect_context::<Derived>();
    let Effects(effects) = expect_context::<Effects>();
    let shown = memo(move |_| effects.with(|s| s.has(PhysEffect::Inertia)));
    let timed = response_in_slices(d, shown);
    let data = memo(move |_| timed.with(|t| t.as_ref().map(|t| t.value.clone())));
    let (freq, freq_ms) = frequency_in_slices(d, shown);
    view! {
        <Show when=move || shown.get()>
            <section class="panel dynamics" data-testid="dynamics" aria-label="Dynamics">
                <h2>"Dynamics: how fast it bends"</h2>
                <DynamicsReadouts data freq />
                <ResponseFigure data timed />
                <FrequencyFigures data freq freq_ms />
                <DynamicsLesson data />
            </section>
        </Show>
    }
}

/// The readouts of a response and its frequency sweep, with what stopped
/// the run.
#[component]
fn DynamicsReadouts(data: Memo<Option<Dyn>>, freq: RwSignal<Option<FreqState>>) -> impl IntoView {
    let f_natural = move || {
        data.with(|x| {
            x.as_ref()
                .map(|x| (x.f_natural_hz, format!("{} Hz", sig(x.f_natural_hz, 3))))
        })
        .filter(|v| v.0.is_finite())
    };
    let rise = move || {
        data.with(|x| {
            let x = x.as_ref()?;
            let r = x.response.summary.rise_time_s?;
            Some((r, format!("{} s", sig(r, 3))))
        })
    };
    let overshoot = move || {
        data.with(|x| {
            let o = x.as_ref()?.response.summary.overshoot_pct?;
            Some((o, format!("{} %", sig(o, 3))))
        })
    };
    let speed_max = move || {
        freq.with(|f| {
            let s = f.as_ref()?.1?.speed_max_deg_s;
            Some((s, format!("{} °/s", sig(s, 3))))
        })
    };
    let added = move || {
        data.with(|x| {
            x.as_ref()
                .map(|x| (x.added_mass, format!("{}×", sig(x.added_mass, 3))))
        })
    };
    let rise_note = move || {
        data.with(|x| {
            let x = x.as_ref()?;
            let s = &x.response.summary;
            if s.rise_time_s.is_some() {
                return None;
            }
            Some(match s.theta_static_deg {
                Some(st) => format!(
                    "Rise time: 90 % of the static {}° is not reached in {} s (θ ends at {}°).",
                    sig(st, 4),
                    sig(x.t_end_s, 3),
                    sig(s.theta_final_deg, 4)
                ),
                None => "Rise time: no static θ at this V (past pull-in).".to_string(),
            })
        })
    };
    let events = move || {
        data.with(|x| {
            let s = &x.as_ref()?.response.summary;
            let mut out = Vec::new();
            if let Some(t) = s.breakdown_time_s {
                out.push(format!(
                    "The field reaches breakdown at t = {} s.",
                    sig(t, 3)
                ));
            }
            if let Some(t) = s.pull_in_time_s {
                out.push(format!(
                    "θ passes the static pull-in angle at t = {} s.",
                    sig(t, 3)
                ));
            }
            let r = &x.as_ref()?.response;
            let stop = sig(r.t_stop_s, 3);
            match r.end {
                RunEnd::Done => {}
                RunEnd::ThetaBound => out.push(format!(
                    "The run stops at t = {stop} s: θ ran away past three times the end of the static branch (past pull-in nothing holds it)."
                )),
                RunEnd::MaxSteps => out.push(format!(
                    "The run stops at t = {stop} s: the page's budget of {MAX_STEPS} steps is used up (a stiff setting; dea dynamics --method sdirk2 runs it to the end)."
                )),
                RunEnd::StepTooSmall => out.push(format!(
                    "The run stops at t = {stop} s: the integrator's step collapsed."
                )),
            }
            (!out.is_empty()).then(|| out.join(" "))
        })
    };
    view! {
        <dl class="readout-grid dynamics-readouts">
            {readout("f-natural", "f_natural (small signal)", f_natural)}
            {readout("rise-time", "rise time 10→90 %", rise)}
            {readout("overshoot", "overshoot", overshoot)}
            {readout("speed-max", "speed_max (θ_pp·f)", speed_max)}
            {readout("added-mass", "added mass / own mass", added)}
        </dl>
        <p class="note" data-testid="rise-note">{move || rise_note()}</p>
        <p class="note warn" data-testid="dynamics-events">{move || events()}</p>
    }
}

/// θ(t) with its play cursor, and the film's side view at that time.
#[component]
fn ResponseFigure(data: Memo<Option<Dyn>>, timed: RwSignal<Option<Timed<Dyn>>>) -> impl IntoView {
    // Play: the time shown, and the animation's speed.
    let cursor = RwSignal::new(None::<f64>);
    let slow = RwSignal::new(false);
    let playing = RwSignal::new(false);
    let frame = move || {
        fn tick(
            start_ms: f64,
            cursor: RwSignal<Option<f64>>,
            slow: RwSignal<bool>,
            playing: RwSignal<bool>,
            t_end: f64,
        ) {
            if !playing.get_untracked() {
                return;
            }
            let rate = if slow.get_untracked() { 0.1 } else { 1.0 };
            let t = (now_ms() - start_ms) * 1e-3 * rate;
            if t >= t_end {
                cursor.set(Some(t_end));
                playing.set(false);
                return;
            }
            cursor.set(Some(t));
            request_animation_frame(move || tick(start_ms, cursor, slow, playing, t_end));
        }
        let Some(t_end) = data.with_untracked(|x| x.as_ref().map(|x| x.t_end_s)) else {
            return;
        };
        playing.set(true);
        let start = now_ms();
        request_animation_frame(move || tick(start, cursor, slow, playing, t_end));
    };
    // A new response resets the cursor.
    effect(move |_| {
        data.track();
        playing.set(false);
        cursor.set(None);
    });

    let response_node = NodeRef::<Canvas>::new();
    let chart = memo(move |_| {
        let c = cursor.get();
        data.with(|x| {
            x.as_ref().map(|x| ResponseChart {
                t_s: x.response.t_s.clone(),
                theta_deg: x.response.theta_deg.clone(),
                static_deg: x.response.summary.theta_static_deg,
                cursor_s: c,
            })
        })
    });
    keep_painted(response_node, chart, |a, c, scale| {
        let _ = draw_response(a, c, scale);
        None
    });
    let side_node = NodeRef::<Canvas>::new();
    let side = memo(move |_| {
        let c = cursor.get();
        data.with(|x| {
            let x = x.as_ref()?;
            let t = c.unwrap_or(x.response.t_stop_s);
            let th = x.response.theta_deg_at(t);
            Some(SideView {
                points: arc_points(x.l_opp_m, th.to_radians(), 48),
                half_m: x.l_opp_m,
                t_s: t,
                theta_deg: th,
            })
        })
    });
    keep_painted(side_node, side, |a, c, scale| {
        let _ = draw_side(a, c, scale);
        None
    });

    view! {
        <figure class="chart">
            <figcaption class="chart-head">
                <span>{move || data.with(|x| x.as_ref().map(|x| format!("θ(t), {} drive, from rest", x.drive)))}</span>
                <button type="button" data-testid="dynamics-play" on:click=move |_| frame()>
                    {move || if playing.get() { "Playing…" } else { "Play" }}
                </button>
                <label class="check">
                    <input type="checkbox" data-testid="dynamics-slow" prop:checked=move || slow.get() on:change=move |ev| slow.set(event_target_checked(&ev)) />
                    "10× slower"
                </label>
            </figcaption>
            <canvas
                node_ref=response_node
                data-testid="chart-response"
                data-ms=move || timed.with(|t| t.as_ref().map(|t| format!("{:.2}", t.ms)))
                data-steps=move || data.with(|x| x.as_ref().map(|x| x.response.steps.to_string()))
                data-evaluations=move || data.with(|x| x.as_ref().map(|x| x.response.evaluations.to_string()))
                role="img"
                aria-label="Bending angle against time from rest, with the static angle dashed"
            ></canvas>
            <canvas
                node_ref=side_node
                class="side-view"
                data-testid="chart-side"
                data-t=move || side.with(|s| s.as_ref().map(|s| s.t_s.to_string()))
                role="img"
                aria-label="Side view of the film at the time shown"
            ></canvas>
        </figure>
    }
}

/// The frequency response and the SI's Table 1 speed column.
#[component]
fn FrequencyFigures(
    data: Memo<Option<Dyn>>,
    freq: RwSignal<Option<FreqState>>,
    freq_ms: RwSignal<Option<f64>>,
) -> impl IntoView {
    let freq_node = NodeRef::<Canvas>::new();
    let freq_chart = memo(move |_| {
        let fnat = data.with(|x| x.as_ref().map(|x| x.f_natural_hz));
        freq.with(|f| {
            f.as_ref().map(|(rows, _, range)| FrequencyChart {
                rows: rows
                    .iter()
                    .map(|r| (r.f_hz, r.theta_pp_deg, r.speed_deg_s))
                    .collect(),
                f_range: *range,
                f_natural_hz: fnat,
            })
        })
    });
    keep_painted(freq_node, freq_chart, |a, c, scale| {
        let _ = draw_frequency(a, c, scale);
        None
    });

    let table_node = NodeRef::<Canvas>::new();
    let table = memo(move |_| {
        freq.with(|f| {
            let (rows, summary, _) = f.as_ref()?;
            summary.as_ref()?;
            let best = rows
                .iter()
                .max_by(|a, b| a.speed_deg_s.total_cmp(&b.speed_deg_s));
            Some(Table1Chart::speeds(best.map(|r| (r.speed_deg_s, r.f_hz))))
        })
    });
    keep_painted(table_node, table, |a, t, scale| {
        let _ = crate::plot::table1::draw(a, t, scale);
        None
    });
    view! {
        <figure class="chart">
            <figcaption class="chart-head">
                <span>"Frequency response: unipolar sine V(1 − cos 2πft)/2, steady state"</span>
            </figcaption>
            <canvas
                node_ref=freq_node
                data-testid="chart-frequency"
                data-rows=move || freq.with(|f| f.as_ref().map(|f| f.0.len().to_string()))
                data-done=move || freq.with(|f| f.as_ref().map(|f| f.1.is_some().to_string()))
                data-ms=move || freq_ms.get().map(|m| format!("{m:.1}"))
                role="img"
                aria-label="Peak-to-peak angle and speed against drive frequency, log axes, natural frequency dashed"
            ></canvas>
        </figure>
        <figure class="chart">
            <figcaption class="chart-head">
                <span>"The SI's Table 1, speed column: this design's speed_max beside the cited actuators"</span>
            </figcaption>
            <canvas
                node_ref=table_node
                class="table1"
                data-testid="chart-table1-speed"
                data-this=move || table.with(|t| t.as_ref().and_then(|t| t.entries.last().and_then(|e| e.deg)).map(|v| v.to_string()))
                role="img"
                aria-label="Actuation speeds of the nine underwater DEA robots of the SI's Table 1 and this design's"
            ></canvas>
        </figure>
    }
}

/// What the numbers mean, and what the model leaves out.
#[component]
fn DynamicsLesson(data: Memo<Option<Dyn>>) -> impl IntoView {
    let lesson = move || {
        data.with(|x| {
            let x = x.as_ref()?;
            let mut t = format!(
                "Water slows the actuator twice. It carries the water around it: {}× its own mass (added mass), so it would ring at {} Hz with no fluid but rings at {} Hz underwater (f ∝ 1/√mass). And the water resists motion with a drag that grows with the square of the speed, so the faster it moves the harder it is held back.",
                sig(x.added_mass, 3),
                sig(x.f_dry_hz, 3),
                sig(x.f_natural_hz, 3)
            );
            if x.glassy > 1.0 {
                t.push_str(&format!(
                    " VHB is viscoelastic: a sudden bend first meets {}× the long-term stiffness, so a step first reaches only part of the static angle and then creeps towards it over the relaxation times (the longest here {} s). The static model is this creep's end.",
                    sig(x.glassy, 3),
                    x.tau_max_s.map_or("–".into(), |t| sig(t, 3))
                ));
            }
            Some(t)
        })
    };
    view! {
        <p class="lesson" data-testid="dynamics-lesson">{move || lesson()}</p>
        <p class="note" data-testid="dynamics-limits">
            "One mode: the film keeps the SI's constant-curvature arc in motion, so f_natural is the Rayleigh estimate of that shape (27 % above a uniform cantilever's first bending mode). Higher modes, tangential friction and the flow's memory (vortex shedding) are not modelled. f_natural uses the long-term stiffness; speed is θ_pp·f, as Table 1 of the SI estimates it from the driving frequency."
        </p>
    }
}
