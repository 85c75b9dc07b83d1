//! The loads on the page (gripper scene): the blocked-force readout, and
//! the teaching block on weight and buoyancy with θ underwater and in air
//! for the current design. Numbers come from the model
//! ([`crate::model::Model::blocked_force`], and the model rebuilt with
//! `medium` = water and = air, in [`super::state::Derived::media`]).

use leptos::prelude::*;

use super::scenes::deg;
use super::state::{Derived, Effects};
use crate::model::Effect as PhysEffect;
use crate::plot::format::sig;

/// The blocked force at the current V (the tip force that holds θ = 0),
/// with the exact value in `data-value` (mN). Shown while the scene has
/// `tip_load`.
#[component]
pub fn LoadReadouts() -> impl IntoView {
    let d = expect_context::<Derived>();
    let Effects(scene) = expect_context::<Effects>();
    let shown = move || scene.with(|s| s.has(PhysEffect::TipLoad));
    let text = move || match d.blocked.get() {
        Some(f) => format!("{} mN at {} kV", sig(f, 4), sig(d.v_kv.get(), 4)),
        None => "not defined for this design".to_string(),
    };
    view! {
        <section class="readouts loads-readouts" aria-label="Tip load" hidden=move || !shown()>
            <dl class="readout-grid">
                <div class="readout">
                    <dt>"blocked force"</dt>
                    <dd
                        data-testid="blocked-force"
                        data-value=move || d.blocked.get().map(|f| format!("{f}"))
                    >
                        {move || text()}
                    </dd>
                </div>
            </dl>
        </section>
    }
}

/// Weight and buoyancy, for the teaching panel: θ of this design
/// underwater and in air, both numbers (`data-value`, degrees).
#[component]
pub fn WeightLesson() -> impl IntoView {
    let d = expect_context::<Derived>();
    let shown = move || d.media.with(Option::is_some);
    // (θ underwater, θ in air), degrees.
    type Media = (Option<f64>, Option<f64>);
    let one =
        move |pick: fn(&Media) -> Option<f64>| move || d.media.with(|m| m.as_ref().and_then(pick));
    let water = one(|m| m.0);
    let air = one(|m| m.1);
    let show = |t: Option<f64>| t.map_or_else(|| "no equilibrium".to_string(), deg);
    let exact = |t: Option<f64>| t.map(|t| format!("{t}"));
    let diff = move || {
        match (water(), air()) {
        // Said in words, not as a signed difference ("changes by -158°").
        (Some(w), Some(a)) if deg(a) == deg(w) => {
            "In air θ is the same as underwater at the shown precision.".to_string()
        }
        (Some(w), Some(a)) => format!(
            "In air the actuator's weight is not carried by the water around it: θ is {} {} than underwater.",
            deg((a - w).abs()),
            if a < w { "smaller" } else { "larger" }
        ),
        _ => String::new(),
    }
    };
    view! {
        <section class="teach teach-weight" aria-labelledby="teach-weight-h" data-testid="teach-weight" hidden=move || !shown()>
            <h2 id="teach-weight-h">"Weight and buoyancy"</h2>
            <p>
                "Gravity pulls on the laminate along the film's arc (a line mass), perpendicular to the "
                "undeformed actuator and against the bending; the surrounding medium pushes back with its "
                "density, so what acts is the difference. Underwater the elastomer (≈ 0.96–1.1 g/cm³) and "
                "the water in the chamber nearly float: the net load is a few per cent of the weight, and a "
                "laminate lighter than water (VHB 4905, 0.96 g/cm³) is lifted: it bends with no voltage at "
                "all (Table 2's design by about 9°). In air the whole weight acts."
            </p>
            <dl class="readout-grid">
                <div class="readout">
                    <dt>"θ underwater"</dt>
                    <dd data-testid="theta-water" data-value=move || exact(water())>{move || show(water())}</dd>
                </div>
                <div class="readout">
                    <dt>"θ in air"</dt>
                    <dd data-testid="theta-air" data-value=move || exact(air())>{move || show(air())}</dd>
                </div>
            </dl>
            <p data-testid="teach-weight-diff">{move || diff()}</p>
        </section>
    }
}
