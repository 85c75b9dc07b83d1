//! The web designer (Leptos, client-side rendered). Start here: [`App`]
//! puts the editable state and the derived memos ([`state`]) in context;
//! the controls write the state, the readouts, charts and teaching panel
//! read the memos. Nothing here computes physics: numbers come from
//! [`crate::model`], drawings from [`crate::plot`].

pub mod accuracy;
pub mod charts;
pub mod controls;
pub mod export;
pub mod link;
pub mod presets;
pub mod readouts;
pub mod state;
pub mod teach;

use leptos::prelude::*;

use crate::model::params::Group;
use accuracy::AccuracyPanel;
use charts::{EnergyChart, ShapeChart, ThetaVChart};
use controls::{BendLenField, EffectsPanel, ParamGroup, PresetBar, VMaxField};
use export::ExportPanel;
use link::{NoticeArea, Notices, ShareButton};
use readouts::Readouts;
use state::{Derived, LinkSignals, Viewport};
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
    provide_context(Derived::new(state));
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
            <div class="actions">
                <PresetBar />
                <ShareButton />
            </div>
        </header>
        <NoticeArea />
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
                <ExportPanel />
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
