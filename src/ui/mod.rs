//! The web designer (Leptos, client-side rendered). Start here: [`App`]
//! puts the editable state and the derived memos ([`state`]) in context;
//! the controls write the state, the readouts, charts and teaching panel
//! read the memos. Nothing here computes physics: numbers come from
//! [`crate::model`], drawings from [`crate::plot`].

// In `view!`, a reactive value written as a closure (`{move || f()}`,
// `attr=move || f()`) is boxed by the macro (Leptos's
// `erase_components`), so its rendering code is compiled once per output
// type; a closure passed by name (`{f}`) is not, and compiles its own.
// The page writes the closure out, which clippy calls redundant.
#![allow(clippy::redundant_closure)]

pub mod accuracy;
pub mod canvas;
pub mod charts;
pub mod compare;
pub mod controls;
pub mod dynamics;
pub mod dynamics_accuracy;
pub mod erased;
pub mod export;
pub mod fit;
pub mod ghost;
pub mod job;
pub mod later;
pub mod link;
pub mod loads;
pub mod map;
pub mod paint;
pub mod presets;
pub mod readouts;
pub mod scene_charts;
pub mod scenes;
pub mod slices;
pub mod state;
pub mod teach;
pub mod theta_p;
pub mod theta_view;
pub mod tools;

use leptos::prelude::*;

use crate::ui::erased::effect;

use crate::model::params::Group;
use accuracy::AccuracyPanel;
use charts::{EnergyChart, ForceChart, MaterialsChart, Presentation, ShapeChart, ThetaVChart};
use controls::{
    BendLenField, ChoiceFields, EffectsPanel, MaterialPicker, ParamGroup, PresetBar, VMaxField,
};
use export::ExportPanel;
use later::{Later, Stage};
use link::{NoticeArea, Notices, ShareButton, UndoButtons};
use loads::{LoadReadouts, WeightLesson};
use readouts::Readouts;
use scene_charts::Chart;
use scenes::{LimitReadouts, ScenePicker, StabilityLesson};
use state::{Derived, LinkSignals, Viewport};
use teach::TeachingPanel;
use tools::ToolsPanel;

/// Mounts the app on `<body>`.
pub fn mount() {
    console_error_panic_hook::set_once();
    leptos::mount::mount_to_body(App);
}

/// The whole page: header with presets, controls on the left, results
/// (readouts, charts, teaching panel) on the right.
#[component]
pub fn App() -> impl IntoView {
    // The link seeds the state once; from then on the state writes the link.
    let seed = link::initial();
    let state = LinkSignals::new(&seed.state);
    state.provide();
    let notices = Notices(RwSignal::new(None));
    notices.show(
        "Some values in the link could not be applied as given:".into(),
        &seed,
    );
    provide_context(notices);
    link::sync_url(state);
    let viewport = Viewport(RwSignal::new(0));
    provide_context(viewport);
    let derived = Derived::new(state);
    provide_context(derived);
    let stage = Stage::provide();
    ghost::provide(derived);
    tools::provide(derived);
    theta_view::ThetaVView::provide(derived);
    let present = Presentation(RwSignal::new(false));
    provide_context(present);
    // Presentation mode is a flag on <body> (larger type, fewer panels,
    // in CSS); the charts re-measure, as their width changes.
    effect(move |_| {
        let on = present.0.get();
        if let Some(body) = web_sys::window()
            .and_then(|w| w.document())
            .and_then(|d| d.body())
        {
            let _ = body.set_attribute("data-mode", if on { "present" } else { "design" });
        }
        viewport.0.update(|n| *n += 1);
    });
    let resize = window_event_listener(leptos::ev::resize, move |_| viewport.0.update(|n| *n += 1));
    on_cleanup(move || resize.remove());
    // The panels in `Later` are built after the first frame.
    stage.start();

    view! {
        <nav class="skip-links" aria-label="Skip links">
            <a href="#results" data-testid="skip-results">"Skip to the results"</a>
            <a href="#chart-theta-v" data-testid="skip-charts">"Skip to the θ–V chart"</a>
            <a href="#controls" data-testid="skip-controls">"Skip to the design parameters"</a>
        </nav>
        <header class="top">
            <div>
                <h1>"Underwater DEA designer"</h1>
                <p class="sub">
                    "Bending of a dielectric elastomer actuator with a water chamber: "
                    "the energy model of Supplementary Note 1, solved live."
                </p>
            </div>
            <div class="actions">
                <PresetBar />
                <UndoButtons />
                <ShareButton />
                <button
                    type="button"
                    class="present-toggle"
                    data-testid="present"
                    aria-pressed=move || if present.0.get() { "true" } else { "false" }
                    on:click=move |_| present.0.update(|p| *p = !*p)
                >
                    // Says how to leave once on (it looked the same either way).
                    {move || if present.0.get() { "Exit presentation" } else { "Presentation mode" }}
                </button>
            </div>
        </header>
        <NoticeArea />
        <main class="layout" id="main">
            <aside class="controls" id="controls" tabindex="-1" aria-label="Design parameters">
                <ScenePicker />
                <ParamGroup group=Group::Drive title="Drive">
                    <VMaxField />
                </ParamGroup>
                <ParamGroup group=Group::Geometry title="Geometry" />
                <ParamGroup
                    group=Group::Material
                    title="Material"
                    lead=Box::new(|| view! { <MaterialPicker /><ChoiceFields /> }.into_any())
                >
                    <BendLenField />
                </ParamGroup>
                <ParamGroup group=Group::Limits title="Limits" />
                <ParamGroup group=Group::Dynamics title="Dynamics" />
                <EffectsPanel />
                <Later><AccuracyPanel /></Later>
                <Later><ExportPanel /></Later>
            </aside>
            <section class="results" id="results" tabindex="-1" aria-label="Results">
                // One screen in presentation mode: the readouts and the
                // three charts (CSS); elsewhere the wrapper is transparent.
                <div class="first-screen">
                <Readouts />
                <LimitReadouts />
                <LoadReadouts />
                <div class="charts" role="region" aria-label="Charts">
                    <Show when=scenes::shows(state.effects.0, Chart::ThetaV)><ThetaVChart /></Show>
                    <Show when=scenes::shows(state.effects.0, Chart::ThetaV)><theta_p::ThetaPChart /></Show>
                    <Show when=scenes::shows(state.effects.0, Chart::Force)><ForceChart /></Show>
                    <Show when=scenes::shows(state.effects.0, Chart::MaterialsOverlay)><MaterialsChart /></Show>
                    <Show when=scenes::shows(state.effects.0, Chart::Energy)><EnergyChart /></Show>
                    <Show when=scenes::shows(state.effects.0, Chart::Shape)><ShapeChart /></Show>
                </div>
                </div>
                <dynamics::DynamicsPanel />
                <Later><ToolsPanel /></Later>
                <Later><compare::ComparePanel /></Later>
                <Later><fit::FitPanel /></Later>
                <Later><map::MapPanel /></Later>
                <Later><TeachingPanel /></Later>
                <Later><WeightLesson /></Later>
                <Later><StabilityLesson /></Later>
            </section>
        </main>
    }
}
