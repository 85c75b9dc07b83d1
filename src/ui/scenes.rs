//! Scenes on the page: the scene picker, the design-limit readouts
//! (breakdown, pull-in, release and what limits the design, in words), the
//! limits drawn over the θ–V chart, and the teaching text on pull-in and
//! snap-through. Every number is the model's ([`crate::analysis::Limits`],
//! computed once per design); nothing here depends on V except the
//! past-the-limit warning.

use leptos::prelude::*;

use crate::ui::erased::memo;

use super::scene_charts::{scene_shows, Chart};
use super::state::{Derived, Effects};
use crate::analysis::stability::Hysteresis;
use crate::analysis::{LimitedBy, Limits};
use crate::model::scene::{SceneKind, SCENES};
use crate::model::{Effect as PhysEffect, Scene};
use crate::plot::format::sig;
use crate::plot::limits::{limits_px, polyline_px, LimitMarks, BREAKDOWN_SHADE_ALPHA};
use crate::plot::theta_v::{Axes, Window};
use crate::plot::Scale;

/// Degrees as shown in sentences: whole degrees from 100°, else 3 figures.
pub fn deg(t: f64) -> String {
    if t.abs() >= 100.0 {
        format!("{t:.0}°")
    } else {
        format!("{}°", sig(t, 3))
    }
}

/// kV, 4 significant figures.
pub fn kv(v: f64) -> String {
    format!("{} kV", sig(v, 4))
}

/// What limits the design, in words: "limited by breakdown at 16.14 kV,
/// θ = 698°".
pub fn limit_sentence(l: &Limits) -> String {
    match l.limit() {
        Some((v, by)) => {
            let what = match by {
                LimitedBy::Breakdown => "breakdown",
                LimitedBy::PullIn => "pull-in",
            };
            let theta = l
                .limit_theta()
                .map(|t| format!(", θ = {}", deg(t.to_degrees())))
                .unwrap_or_default();
            format!("limited by {what} at {}{theta}", kv(v))
        }
        None => "no limit on the branch: neither breakdown nor pull-in".to_string(),
    }
}

/// The warning when V is at or past the limit (None below it).
pub fn past_limit(l: &Limits, v_kv: f64) -> Option<String> {
    let (lim, _) = l.limit()?;
    (v_kv >= lim).then(|| {
        format!(
            "V = {} is past the limit: the design is {}.",
            kv(v_kv),
            limit_sentence(l)
        )
    })
}

/// Whether the scene shows `chart` (in context: the page's charts).
pub fn shows(
    scene: RwSignal<Scene>,
    chart: Chart,
) -> impl Fn() -> bool + Send + Sync + Copy + 'static {
    move || scene.with(|s| scene_shows(s, chart))
}

/// The scene picker: every built-in scene, with its description. Choosing
/// one sets its effects; the values (in the design) are kept, so settings
/// the scenes share carry over. Choosing "custom" keeps the current
/// effects, to be edited with the checkboxes.
#[component]
pub fn ScenePicker() -> impl IntoView {
    let Effects(scene) = expect_context::<Effects>();
    let current = move || scene.with(|s| s.def().key);
    let on_change = move |ev: leptos::ev::Event| {
        let Ok(next) = Scene::from_key(&event_target_value(&ev)) else {
            return;
        };
        let before = scene.get_untracked();
        let next = if next.kind() == SceneKind::Custom {
            Scene::of(&before.effects().collect::<Vec<_>>())
        } else {
            next
        };
        if next != before {
            scene.set(next);
        }
    };
    view! {
        <fieldset class="group scene-group">
            <legend>"Scene"</legend>
            <div class="field">
                <label for="scene" class="visually-hidden">"Scene"</label>
                <select
                    id="scene"
                    data-testid="scene"
                    aria-describedby="scene-about"
                    prop:value=move || current()
                    on:change=on_change
                >
                    {SCENES
                        .iter()
                        .map(|d| {
                            let key = d.key;
                            view! {
                                <option value=key selected=move || current() == key>
                                    {d.label}
                                </option>
                            }
                        })
                        .collect_view()}
                </select>
                <p class="note" id="scene-about" data-testid="scene-about">
                    {move || scene.with(|s| s.def().about)}
                </p>
            </div>
        </fieldset>
    }
}

/// One limit readout: label, text and the exact number in `data-value`.
#[component]
fn LimitRow(
    testid: &'static str,
    label: &'static str,
    /// Shown at all (the scene has the effect).
    shown: Signal<bool>,
    /// (text, exact value) from the limits.
    value: Signal<(String, Option<f64>)>,
) -> impl IntoView {
    view! {
        <div class="readout" hidden=move || !shown.get()>
            <dt>{label}</dt>
            <dd
                data-testid=testid
                data-value=move || value.with(|v| v.1.map(|x| format!("{x}")))
            >
                {move || value.with(|v| v.0.clone())}
            </dd>
        </div>
    }
}

/// Text and value of an optional (V, θ rad) pair.
fn v_theta(p: Option<(f64, f64)>, none: &str) -> (String, Option<f64>) {
    match p {
        Some((v, t)) => (format!("{} (θ = {})", kv(v), deg(t.to_degrees())), Some(v)),
        None => (none.to_string(), None),
    }
}

/// The release readout: V_release with the jump, or the reason there is none.
fn release_text(h: &Hysteresis) -> (String, Option<f64>) {
    match (&h.release, &h.ret) {
        (Ok((v, t)), Ok(r)) => (
            format!(
                "{} (θ {} → {})",
                kv(*v),
                deg(t.to_degrees()),
                deg(r.theta_deg)
            ),
            Some(*v),
        ),
        (Ok((v, t)), Err(_)) => (
            format!("{} (θ = {})", kv(*v), deg(t.to_degrees())),
            Some(*v),
        ),
        (Err(why), _) => (format!("none ({})", why.short()), None),
    }
}

/// The design limits: V_breakdown, pull-in, release and the limit, each
/// with its exact number in `data-value`, and a sentence saying what limits
/// the design. Shown only when the scene has `breakdown` or `stability`.
#[component]
pub fn LimitReadouts() -> impl IntoView {
    let d = expect_context::<Derived>();
    let Effects(scene) = expect_context::<Effects>();
    let has = move |e: PhysEffect| scene.with(|s| s.has(e));
    let any = Signal::derive(move || d.limits.with(Option::is_some));
    let with_limits = move |f: fn(&Limits) -> (String, Option<f64>)| {
        Signal::derive(move || {
            d.limits
                .with(|l| l.as_ref().map(f).unwrap_or_else(|| (String::new(), None)))
        })
    };
    let breakdown = with_limits(|l| {
        v_theta(
            l.breakdown.and_then(|b| Some((b.v_kv?, b.theta_rad?))),
            "none (the branch ends first)",
        )
    });
    let pull_in = with_limits(|l| v_theta(l.pull_in(), "none (no fold on this branch)"));
    let release = with_limits(|l| {
        l.hysteresis
            .as_ref()
            .map(release_text)
            .unwrap_or_else(|| (String::new(), None))
    });
    let limit = with_limits(|l| match l.limit() {
        Some((v, by)) => (
            format!(
                "{} ({})",
                kv(v),
                match by {
                    LimitedBy::Breakdown => "breakdown",
                    LimitedBy::PullIn => "pull-in",
                }
            ),
            Some(v),
        ),
        None => ("none".to_string(), None),
    });
    let limited_by = move || {
        d.limits
            .with(|l| l.as_ref().and_then(|l| l.limit()).map(|(_, by)| by.key()))
    };
    let sentence = move || {
        d.limits.with(|l| {
            l.as_ref()
                .map(|l| {
                    let mut s = limit_sentence(l);
                    if let Some(c) = s.get_mut(0..1) {
                        c.make_ascii_uppercase();
                    }
                    format!("{s}.")
                })
                .unwrap_or_default()
        })
    };
    view! {
        <section
            class="readouts limits-readouts"
            aria-label="Design limits"
            data-testid="limits"
            hidden=move || !any.get()
        >
            <p class="status" data-testid="limit-summary" data-limited-by=move || limited_by()>
                {move || sentence()}
            </p>
            <dl class="readout-grid">
                <LimitRow
                    testid="v-breakdown"
                    label="V_breakdown"
                    shown=Signal::derive(move || has(PhysEffect::Breakdown))
                    value=breakdown
                />
                <LimitRow
                    testid="pull-in"
                    label="pull-in"
                    shown=Signal::derive(move || has(PhysEffect::Stability))
                    value=pull_in
                />
                <LimitRow
                    testid="release"
                    label="release"
                    shown=Signal::derive(move || has(PhysEffect::Stability))
                    value=release
                />
                <LimitRow testid="limit" label="limit" shown=any value=limit />
            </dl>
        </section>
    }
}

/// Vermillion (Okabe–Ito) for breakdown, blue for the jumps.
const BREAKDOWN_CSS: &str = "#d55e00";
const JUMP_CSS: &str = "#0072b2";
const _: () = assert!(
    crate::plot::limits::BREAKDOWN_COLOUR.0 == 0xd5 && crate::plot::limits::JUMP_COLOUR.2 == 0xb2,
    "the overlay's CSS colours are the exports' colours"
);

/// An SVG `points` attribute ("x,y x,y …") from device-pixel points,
/// for the polygons and polylines of the θ–V chart's overlays.
pub fn svg_points(p: &[(i32, i32)]) -> String {
    p.iter()
        .map(|(x, y)| format!("{x},{y}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The shell of an SVG layer over the θ–V chart: in the canvas's device
/// pixels (`viewBox` from its size), with the window it is drawn for in
/// `data-x-range` and `data-y-range` (the browser tests read them), and
/// the layer's content as its children; `aria-hidden` (a drawing).
#[component]
pub fn ThetaVOverlay(
    /// The layer's `data-testid`.
    testid: &'static str,
    /// The canvas's backing-store size, device px.
    size: Signal<(u32, u32)>,
    /// The chart's window (None: nothing drawn yet).
    window: Memo<Option<Window>>,
    children: Children,
) -> impl IntoView {
    view! {
        <svg
            class="overlay"
            data-testid=testid
            data-x-range=move || window.get().map(|w| w.axis_window().x_text())
            data-y-range=move || window.get().map(|w| w.axis_window().y_text())
            aria-hidden="true"
            viewBox=move || {
                let (w, h) = size.get();
                format!("0 0 {} {}", w.max(1), h.max(1))
            }
        >
            {children()}
        </svg>
    }
}

/// The limits over the θ–V chart: a line at V_breakdown with the region
/// beyond it shaded, and the jumps of the hysteresis loop as arrows (an
/// arrow whose end is off the θ axis stops at the edge, labelled with the
/// angle it reaches). An SVG layer in the canvas's device pixels, built
/// from the chart's own mapping; it redraws only when the limits, the
/// window or the canvas change, never when V moves.
#[component]
pub fn LimitsOverlay(
    /// The canvas's backing-store size, device px.
    size: Signal<(u32, u32)>,
    /// The scale the chart is drawn at.
    scale: Signal<Scale>,
    /// The chart's window (None: nothing drawn yet).
    window: Memo<Option<Window>>,
    /// The chart's axes.
    axes: Memo<Axes>,
) -> impl IntoView {
    let d = expect_context::<Derived>();
    let marks = memo(move |_| d.limits.with(|l| l.as_ref().map(LimitMarks::of)));
    // The snapped branch (once per design and V_max, never per V), as
    // the exports draw it.
    let upper = expect_context::<super::theta_view::ThetaVView>().upper;
    let upper_px = memo(move |_| {
        let pts = upper.get()?;
        let w = window.get()?;
        polyline_px(&pts, axes.get(), &w, size.get(), scale.get())
    });
    let clip = move || upper_px.get().map(|(_, r)| r);
    let px = memo(move |_| {
        let m = marks.get()?;
        let w = window.get()?;
        limits_px(&m, axes.get(), &w, size.get(), scale.get())
    });
    let sc = move || scale.get();
    let font = move || format!("{}", sc().font(12.0));
    let b = move || px.get().and_then(|p| p.breakdown);
    let b_v = move || {
        marks
            .get()
            .and_then(|m| m.breakdown)
            .map(|(v, _)| format!("{v}"))
    };
    // The label's lines, placed inside the plot as the exports place
    // them (`LimitsPx::breakdown_lines`): with an arrow when the window
    // lies wholly past breakdown.
    let b_lines = memo(move |_| {
        let p = px.get()?;
        let m = marks.get()?;
        Some(p.breakdown_lines(&m, axes.get(), sc()))
    });
    let line = move |i: usize| {
        let l = move || b_lines.with(|l| l.as_ref().and_then(|l| l.get(i).cloned()));
        // Left of the line: right-aligned to it (the real text is narrower
        // than its estimated box, which ends at the same place).
        let left = move || l().zip(b()).is_some_and(|(l, b)| l.x < b.x);
        view! {
            <text
                data-testid=format!("breakdown-label-{i}")
                x=move || {
                    l().zip(b())
                        .map_or(-1000, |(l, b)| if l.x < b.x { b.x - sc().i(4) } else { l.x })
                        .to_string()
                }
                y=move || l().map_or(-1000, |l| l.y).to_string()
                font-size=move || font()
                font-family="sans-serif"
                dominant-baseline="hanging"
                text-anchor=move || if left() { "end" } else { "start" }
                fill=BREAKDOWN_CSS
            >
                {move || l().map(|l| l.text).unwrap_or_default()}
            </text>
        }
    };
    let jump = move |snap: bool| {
        move || {
            let p = px.get()?;
            if snap {
                p.snap
            } else {
                p.ret
            }
        }
    };
    // Placed as the exports place it (`LimitsPx::jump_label`); none on
    // log–log axes (the note under the chart has them).
    let jump_label = move |snap: bool| {
        move || {
            let m = marks.get()?;
            px.get()?.jump_label(&m, snap, axes.get(), sc())
        }
    };
    let arrow = move |snap: bool, testid: &'static str| {
        let j = jump(snap);
        let label = jump_label(snap);
        view! {
            <g data-testid=testid display=move || if j().is_none() { "none" } else { "inline" }>
                <line
                    x1=move || j().map_or(-100, |j| j.x).to_string()
                    x2=move || j().map_or(-100, |j| j.x).to_string()
                    y1=move || j().map_or(0, |j| j.y_from).to_string()
                    y2=move || j().map_or(0, |j| j.y_to).to_string()
                    stroke=JUMP_CSS
                    stroke-width=move || sc().u(2).to_string()
                    stroke-dasharray=move || format!("{} {}", sc().u(2), sc().u(3))
                ></line>
                <polygon
                    fill=JUMP_CSS
                    points=move || {
                        j().map(|j| {
                                svg_points(&j.head(sc().i(9)))
                            })
                            .unwrap_or_default()
                    }
                ></polygon>
                <text
                    x=move || label().map_or(-1000, |(_, l)| l.x).to_string()
                    y=move || label().map_or(-1000, |(_, l)| l.y).to_string()
                    font-size=move || font()
                    font-family="sans-serif"
                    dominant-baseline="hanging"
                    fill=JUMP_CSS
                    text-anchor="end"
                >
                    {move || label().map(|(_, l)| l.text).unwrap_or_default()}
                </text>
            </g>
        }
    };
    view! {
        <ThetaVOverlay testid="chart-theta-v-limits" size=size window=window>
            <g data-testid="breakdown-mark" data-v=move || b_v() display=move || if b().is_none() { "none" } else { "inline" }>
                <rect
                    data-testid="breakdown-shade"
                    x=move || b().map_or(-100, |b| b.x).to_string()
                    y=move || b().map_or(0, |b| b.plot.y0).to_string()
                    width=move || b().map_or(0, |b| (b.plot.x1 - b.x).max(0)).to_string()
                    height=move || b().map_or(0, |b| (b.plot.y1 - b.plot.y0).max(0)).to_string()
                    fill=BREAKDOWN_CSS
                    fill-opacity=BREAKDOWN_SHADE_ALPHA.to_string()
                ></rect>
                <line
                    data-testid="breakdown-line"
                    display=move || if b().is_some_and(|b| b.line) { "inline" } else { "none" }
                    x1=move || b().map_or(-100, |b| b.x).to_string()
                    x2=move || b().map_or(-100, |b| b.x).to_string()
                    y1=move || b().map_or(0, |b| b.plot.y0).to_string()
                    y2=move || b().map_or(0, |b| b.plot.y1).to_string()
                    stroke=BREAKDOWN_CSS
                    stroke-width=move || sc().u(2).to_string()
                ></line>
                {line(0)}
                {line(1)}
            </g>
            <svg
                x=move || clip().map_or(0, |r| r.x0).to_string()
                y=move || clip().map_or(0, |r| r.y0).to_string()
                width=move || clip().map_or(0, |r| (r.x1 - r.x0).max(0)).to_string()
                height=move || clip().map_or(0, |r| (r.y1 - r.y0).max(0)).to_string()
                viewBox=move || {
                    clip()
                        .map(|r| format!("{} {} {} {}", r.x0, r.y0, (r.x1 - r.x0).max(1), (r.y1 - r.y0).max(1)))
                        .unwrap_or_else(|| "0 0 1 1".to_string())
                }
                overflow="hidden"
            >
                <polyline
                    data-testid="upper-branch"
                    data-points=move || upper.with(|u| u.as_ref().map(|u| u.len().to_string()))
                    fill="none"
                    stroke=JUMP_CSS
                    stroke-width=move || sc().u(2).to_string()
                    stroke-dasharray=move || format!("{} {}", sc().u(6), sc().u(3))
                    points=move || {
                        upper_px
                            .get()
                            .map(|(p, _)| {
                                svg_points(&p)
                            })
                            .unwrap_or_default()
                    }
                ></polyline>
            </svg>
            {arrow(true, "jump-snap")}
            {arrow(false, "jump-return")}
        </ThetaVOverlay>
    }
}

/// The teaching text on the fold structure, with the current numbers:
/// pull-in, snap-through, release and the hysteresis between them. Shown
/// when the scene has `stability`.
#[component]
pub fn StabilityLesson() -> impl IntoView {
    let d = expect_context::<Derived>();
    let Effects(scene) = expect_context::<Effects>();
    let shown = move || scene.with(|s| s.has(PhysEffect::Stability));
    let paragraphs = move || {
        d.limits.with(|l| {
            let Some(l) = l.as_ref() else {
                return Vec::new();
            };
            let Some(h) = l.hysteresis.as_ref() else {
                return Vec::new();
            };
            let mut out = Vec::new();
            match h.pull_in {
                Some((v, t)) => out.push(format!(
                    "Pull-in. As V rises, the electric pressure squeezes the active layer, which \
                     stretches and thins, so the same voltage pulls harder still. Up to {} the \
                     elastomer's stiffness keeps up and every voltage has a stable angle. At {} \
                     (θ = {}) it no longer does: the equilibrium curve folds back, there is no \
                     stable state nearby, and the actuator cannot stay put.",
                    kv(v),
                    kv(v),
                    deg(t.to_degrees())
                )),
                None => out.push(
                    "Pull-in. This design's branch has no fold: θ grows smoothly with V, with \
                     no sudden jump."
                        .to_string(),
                ),
            }
            match &h.snap {
                Ok(s) => out.push(format!(
                    "Snap-through. At that same voltage it jumps, in one go, to the next stable \
                     state, θ = {}: far along the curve, where the strain stiffening of the \
                     elastomer (the Yeoh terms) catches it.",
                    deg(s.theta_deg)
                )),
                Err(why) => out.push(format!("Snap-through: none, {}.", why.describe())),
            }
            match (&h.release, &h.ret, h.pull_in) {
                (Ok((v, t)), Ok(r), Some((vp, _))) => out.push(format!(
                    "Release. Lowering V from there, the actuator stays on the snapped branch \
                     until {} (θ = {}), then jumps back to θ = {}. Between {} and {} both states \
                     are stable: which one you see depends on where you came from (hysteresis).",
                    kv(*v),
                    deg(t.to_degrees()),
                    deg(r.theta_deg),
                    kv(*v),
                    kv(vp)
                )),
                (Err(why), _, _) => out.push(format!("Release: none, {}.", why.describe())),
                _ => {}
            }
            if let Some((vb, LimitedBy::Breakdown)) = l.limit() {
                if h.pull_in.is_some() {
                    out.push(format!(
                        "In this design breakdown comes first, at {}: the film would fail \
                         electrically before it reached pull-in.",
                        kv(vb)
                    ));
                }
            }
            out
        })
    };
    view! {
        <section class="teach" data-testid="teach-stability" aria-label="Pull-in and snap-through" hidden=move || !shown()>
            <h2>"Pull-in and snap-through"</h2>
            {move || {
                paragraphs()
                    .into_iter()
                    .map(|p| view! { <p>{p}</p> })
                    .collect_view()
            }}
        </section>
    }
}

/// Under the θ–V chart: what the limit marks mean, with their numbers (the
/// snapped branch lies far above the angles the chart's θ axis holds).
#[component]
pub fn LimitsNote() -> impl IntoView {
    let d = expect_context::<Derived>();
    let text = move || {
        d.limits.with(|l| {
            let l = l.as_ref()?;
            let m = LimitMarks::of(l);
            let mut parts = Vec::new();
            if let Some((v, _)) = m.breakdown {
                parts.push(format!(
                    "Shaded: beyond breakdown ({}), where the film would fail.",
                    kv(v)
                ));
            }
            if let Some(((v, from), to)) = m.snap {
                parts.push(format!(
                    "Blue arrows: at pull-in ({}) θ jumps from {} to {};",
                    kv(v),
                    deg(from),
                    deg(to)
                ));
            }
            if let Some(((v, from), to)) = m.ret {
                parts.push(format!(
                    "coming down along the snapped branch (dashed), at release ({}) it jumps back from {} to {}.",
                    kv(v),
                    deg(from),
                    deg(to)
                ));
            }
            // The whole loop fits under a round angle above its top.
            let top = [m.snap.map(|s| s.1), m.ret.map(|r| r.0 .1)]
                .into_iter()
                .flatten()
                .fold(0.0, f64::max);
            if top > 0.0 {
                parts.push(format!(
                    "To see the whole loop, type {} in “θ axis to”.",
                    crate::plot::nice_ceil(top * 1.05)
                ));
            }
            (!parts.is_empty()).then(|| parts.join(" "))
        })
    };
    view! {
        <p class="note" data-testid="theta-v-limits-note" hidden=move || text().is_none()>
            {move || text().unwrap_or_default()}
        </p>
    }
}
