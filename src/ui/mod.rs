//! The web designer (Leptos, client-side rendered). Start here: [`App`]
//! puts the editable state and the derived memos ([`state`]) in context;
//! the controls write the state, the readouts, charts and teaching panel
//! read the memos. Nothing here computes physics: numbers come from
//! [`crate::model`], drawings from [`crate::plot`].

pub mod accuracy;
pub mod charts;
pub mod controls;
pub mod presets;
pub mod readouts;
pub mod state;
pub mod teach;

use leptos::prelude::*;

use crate::model::params::Group;
use crate::model::{Params, Scene};
use crate::solver::Options;
use accuracy::AccuracyPanel;
use charts::{EnergyChart, ShapeChart, ThetaVChart};
use controls::{BendLenField, EffectsPanel, ParamGroup, PresetBar, VMaxField};
use readouts::Readouts;
use state::{Accuracy, Derived, Design, Effects, VMax, Viewport, V_MAX_DEFAULT};
use teach::TeachingPanel;

/// Mounts the app on `<body>`.
pub fn mount() {
    console_error_panic_hook::set_once();
    leptos::mount::mount_to_body(App);
}

/// The whole page: header with presets, controls on the left, results
/// (readouts, charts, teaching panel) on the right.
#[component]
pub fn App() -> impl IntoView {
    let design = Design(RwSignal::new(Params::default()));
    let effects = Effects(RwSignal::new(Scene::default()));
    let accuracy = Accuracy(RwSignal::new(Options::default()));
    let v_max = VMax(RwSignal::new(V_MAX_DEFAULT));
    let viewport = Viewport(RwSignal::new(0));
    provide_context(design);
    provide_context(effects);
    provide_context(accuracy);
    provide_context(v_max);
    provide_context(viewport);
    provide_context(Derived::new(design, effects, accuracy, v_max));
    let resize = window_event_listener(leptos::ev::resize, move |_| viewport.0.update(|n| *n += 1));
    on_cleanup(move || resize.remove());

    view! {
        <header class="top">
            <div>
                <h1>"Underwater DEA designer"</h1>
                <p class="sub">
                    "Bending of a dielectric elastomer actuator with a water chamber: "
                    "the energy model of Supplementary Note 1, solved live."
                </p>
            </div>
            <PresetBar />
        </header>
        <main class="layout">
            <aside class="controls" aria-label="Design parameters">
                <ParamGroup group=Group::Drive title="Drive">
                    <VMaxField />
                </ParamGroup>
                <ParamGroup group=Group::Geometry title="Geometry" />
                <ParamGroup group=Group::Material title="Material">
                    <BendLenField />
                </ParamGroup>
                <EffectsPanel />
                <AccuracyPanel />
            </aside>
            <div class="results">
                <Readouts />
                <div class="charts">
                    <ThetaVChart />
                    <EnergyChart />
                    <ShapeChart />
                </div>
                <TeachingPanel />
            </div>
        </main>
    }
}
