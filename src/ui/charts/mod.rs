//! The three charts on `<canvas>`, each redrawn by its own effect, so only
//! a chart whose data changed is drawn again. The drawing itself is
//! [`crate::plot`]'s, shared with the SVG tests. The θ–V chart, with its
//! zoom, marker and notes, is in [`theta_v`].

mod theta_v;

use leptos::html::Canvas;
use leptos::prelude::*;

use crate::ui::erased::memo;
use plotters::prelude::*;

use super::ghost::{GhostCurves, PinnedCurves};
use super::paint::keep_painted;
pub use super::paint::Presentation;
use super::state::{Derived, Effects};
use crate::analysis::Solution;
use crate::plot;
pub use theta_v::ThetaVChart;

/// The energy terms against θ at the current V.
#[component]
pub fn EnergyChart() -> impl IntoView {
    let d = expect_context::<Derived>();
    let node = NodeRef::<Canvas>::new();
    let ghosts = expect_context::<GhostCurves>();
    let pinned = expect_context::<PinnedCurves>();
    // The ghost (and A) are read inside the drawing effect, so they redraw
    // the chart too (no copy of the curves per V step).
    keep_painted(node, d.energy, move |a, e, scale| {
        ghosts.energy.with(|g| {
            pinned.energy.with(|p| {
                plot::energy::draw_compare(a, &e.value, g.as_ref(), p.as_ref(), false, scale).ok()
            })
        })
    });
    let has_ghost = move || ghosts.energy.with(Option::is_some);
    let has_pinned = move || pinned.energy.with(Option::is_some).then_some("1");
    view! {
        <figure class="chart chart-energy" data-ghost=move || has_ghost().then_some("1") data-pinned=move || has_pinned()>
            <figcaption>"Energy terms against θ at the current V, relative to the flat state"</figcaption>
            <canvas
                node_ref=node
                data-testid="chart-energy"
                role="img"
                aria-label="Strain, electric, bending and total energy against bending angle, equilibrium marked"
            ></canvas>
            <EnergyLegend />
        </figure>
    }
}

/// The actuator to scale in its bent state.
#[component]
pub fn ShapeChart() -> impl IntoView {
    let d = expect_context::<Derived>();
    let node = NodeRef::<Canvas>::new();
    let pinned = expect_context::<PinnedCurves>();
    keep_painted(node, d.shape, move |a, s, scale| {
        pinned.shape.with(|p| {
            let _ = plot::shape::draw_compare(a, s, p.as_ref(), false, scale);
        });
        None
    });
    let caption = move || {
        let past = d
            .solution
            .with(|s| matches!(s, Ok(Solution::NoEquilibrium { .. })));
        let note = d.shape.with(|s| s.map(|s| s.note()).unwrap_or_default());
        if past {
            format!("No equilibrium: drawn at the end of the branch. {note}")
        } else {
            note
        }
    };
    view! {
        <figure class="chart chart-shape" data-pinned=move || pinned.shape.with(Option::is_some).then_some("1")>
            <figcaption>"The actuator, side view"</figcaption>
            <canvas
                node_ref=node
                data-testid="chart-shape"
                role="img"
                aria-label="Side view of the bent actuator, drawn to scale"
            ></canvas>
            <ul class="legend" aria-label="Layers">
                {plot::shape::LAYERS
                    .iter()
                    .map(|(c, name)| {
                        view! {
                            <li>
                                <span class="swatch" style=format!("background:{}", plot::css_hex(*c))></span>
                                {*name}
                            </li>
                        }
                    })
                    .collect_view()}
            </ul>
            <p class="note" data-testid="shape-note">{move || caption()}</p>
        </figure>
    }
}

/// The energy chart's legend in HTML: one entry per enabled effect and the
/// total, in the series' colours.
#[component]
fn EnergyLegend() -> impl IntoView {
    let Effects(scene) = expect_context::<Effects>();
    let d = expect_context::<Derived>();
    let ghosts = expect_context::<GhostCurves>();
    let own = memo(move |_| {
        d.energy
            .with(|e| e.as_ref().is_some_and(|e| e.value.total_on_own_axis()))
    });
    let ghost_item = move || {
        ghosts.energy.with(Option::is_some).then(|| {
            let css = format!(
                "background:{};height:2px",
                plot::css_hex(plot::ghost::GHOST)
            );
            view! {
                <li data-testid="legend-ghost">
                    <span class="line" style=css></span>
                    "before the switch-off"
                </li>
            }
        })
    };
    let items = move || {
        let scene = scene.get();
        let own = own.get();
        scene
            .energies()
            .map(Some)
            .chain(std::iter::once(None))
            .map(|e| {
                let style = plot::energy::series_style(e);
                let (r, g, b) = style.color.rgb();
                let css = format!(
                    "background:{};height:{}px",
                    plot::css_hex(RGBColor(r, g, b)),
                    style.stroke_width
                );
                let note = (e.is_none() && own).then_some(" (right axis)");
                view! {
                    <li>
                        <span class="line" style=css></span>
                        {plot::energy::series_label(e)}
                        {note}
                    </li>
                }
            })
            .collect_view()
    };
    view! { <ul class="legend" aria-label="Series">{move || items()}{move || ghost_item()}</ul> }
}

/// The gripper's force–angle chart at the current V: the work curve from
/// the blocked force (θ = 0) to the free angle (F = 0), extended below
/// θ = 0 when the load bends the actuator backwards, with the current
/// state (F_tip, θ) marked.
#[component]
pub fn ForceChart() -> impl IntoView {
    let d = expect_context::<Derived>();
    let node = NodeRef::<Canvas>::new();
    let pinned = expect_context::<PinnedCurves>();
    let both = memo(move |_| Some((d.force.get()?, pinned.force.get())));
    keep_painted(node, both, |a, (c, pa), scale| {
        plot::force::draw_ab(a, c, pa.as_ref(), scale).ok()
    });
    let points = move || {
        d.force
            .with(|c| c.as_ref().map(|c| c.points.len().to_string()))
    };
    let current = move || {
        d.force.with(|c| {
            c.as_ref()
                .and_then(|c| c.current)
                .map(|(t, f)| format!("{f},{t}"))
        })
    };
    // Where the curve was ended at its pole (the free or current angle
    // lies past 133.6°), deg.
    let pole = move || d.force.with(|c| c.as_ref().and_then(|c| c.pole_deg));
    let span = move || {
        d.force.with(|c| {
            c.as_ref()
                .and_then(|c| c.theta_span())
                .map(|(a, b)| format!("{a},{b}"))
        })
    };
    // Past pull-in there is no F = 0 state: say why the curve is a point.
    let no_free = move || {
        d.force
            .with(|c| c.as_ref().is_some_and(|c| c.theta_free_deg.is_none()))
    };
    // What the dashed curve is, said only as it is: A's work curve when
    // one is drawn, why not when A is pinned without one.
    let ab_note = move || {
        if pinned.force.with(Option::is_some) {
            "Dashed: A's work curve at A's V."
        } else if pinned.model.with(Option::is_none) {
            "Pin a design with a tip load (A/B) to compare its work curve, dashed."
        } else if pinned.model.with(|m| {
            m.as_ref()
                .is_some_and(|m| !m.scene.has(crate::model::Effect::TipLoad))
        }) {
            "A's scene has no tip load: A has no work curve to compare."
        } else {
            "A has no work curve at A's V (no finite blocked force)."
        }
    };
    view! {
        <figure class="chart chart-force" data-pinned=move || pinned.force.with(Option::is_some).then_some("1")>
            <figcaption>"Tip force against θ at the current V (work curve)"</figcaption>
            <canvas
                node_ref=node
                data-testid="chart-force"
                data-points=move || points()
                data-current=move || current()
                data-pole=move || pole().map(|p| p.to_string())
                data-theta-span=move || span()
                role="img"
                aria-label="Tip force that holds each bending angle at the current voltage, from the blocked force at zero angle to zero force at the free angle; the current load marked"
            ></canvas>
            <p class="note">
                "Blue: the force that holds each θ at this V. Ring: the current load F_tip and its θ. "
                <span data-testid="force-ab-note">{move || ab_note()}</span>
            </p>
            <p class="note" data-testid="force-pole-note" hidden=move || pole().is_none()>
                {move || {
                    pole()
                        .map(|p| {
                            let p = plot::format::sig(p.abs(), 4);
                            format!(
                                "Past {p}° the tip stops rising (y_tip = l(1 − cos θ)/θ peaks where tan(θ/2) = θ): \
                                 a push on the tip has no lever arm at {p}° and helps the bending beyond it, \
                                 so no tip force holds a larger angle. The work curve ends at the dashed line; \
                                 near it F grows without bound and leaves the axis, which is kept on the part a gripper uses."
                            )
                        })
                        .unwrap_or_default()
                }}
            </p>
            <p class="note warn" data-testid="force-no-free" hidden=move || !no_free()>
                "No free angle at this V: without a tip load the actuator has no equilibrium (past pull-in), "
                "so the work curve has only its blocked-force end. Lower V to see the curve."
            </p>
        </figure>
    }
}

/// The materials overlay: the θ–V curve of every preset at this geometry,
/// each to its own limit (a dot), with an HTML legend. `data-curves` says
/// how many curves are drawn, `data-computes` how often the overlay was
/// computed (a change of V must not add one).
#[component]
pub fn MaterialsChart() -> impl IntoView {
    let d = expect_context::<Derived>();
    let node = NodeRef::<Canvas>::new();
    let data = memo(move |_| d.overlay.with(|o| o.as_ref().map(|o| o.value.clone())));
    let pinned = expect_context::<PinnedCurves>();
    keep_painted(node, data, move |a, o, scale| {
        pinned.theta_v.with(|p| {
            let _ = plot::materials::draw_compare(a, o, p.as_ref(), false, scale);
        });
        None
    });
    let curves = move || data.with(|o| o.as_ref().map(|o| o.drawn().to_string()));
    let computes = move || {
        d.overlay.track();
        super::state::OVERLAYS
            .load(std::sync::atomic::Ordering::Relaxed)
            .to_string()
    };
    let items = move || {
        data.with(|o| {
            o.as_ref().map(|o| {
                o.curves
                    .iter()
                    .enumerate()
                    .map(|(i, c)| {
                        let css = format!(
                            "background:{};height:2px",
                            plot::css_hex(plot::materials::colour(i))
                        );
                        view! {
                            <li data-testid=format!("legend-material-{}", c.key)>
                                <span class="line" style=css></span>
                                {plot::materials::legend_text(c)}
                            </li>
                        }
                    })
                    .collect_view()
            })
        })
    };
    view! {
        <figure class="chart chart-materials" data-pinned=move || pinned.theta_v.with(Option::is_some).then_some("1")>
            <figcaption>"θ against V for every material preset at this geometry"</figcaption>
            <canvas
                node_ref=node
                data-testid="chart-materials"
                data-curves=move || curves()
                data-computes=move || computes()
                data-ms=move || d.overlay.with(|o| o.as_ref().map(|o| format!("{:.1}", o.ms)))
                role="img"
                aria-label="Bending angle against voltage for each material preset, each curve ending at its own limit"
            ></canvas>
            <ul class="legend" aria-label="Material presets" data-testid="materials-legend">{move || items()}</ul>
            <p class="note">"A dot ends a curve at its limit (breakdown or pull-in)."</p>
        </figure>
    }
}
