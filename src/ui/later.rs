//! Progressive start-up. The page's first task builds what the first
//! readout and a V drag need (the controls, readouts and charts); the
//! panels further down (accuracy, export, tools, A/B, fit, map, teaching)
//! are each wrapped in [`Later`] and built after the first frame is
//! painted, one per task, so the θ readout does not wait for them and no
//! start-up task holds the page for all of them at once. When the last
//! one is built, `<body>`'s `data-ready` turns from "0" to "1" (the
//! browser tests wait for it).

use std::cell::Cell;
use std::time::Duration;

use leptos::prelude::*;

use crate::ui::erased::memo;

thread_local! {
    /// How many `Later` blocks the page has (their build order).
    static COUNT: Cell<u32> = const { Cell::new(0) };
}

/// How many `Later` blocks have been built so far, in context.
/// Runs `f` in a task of its own after the next frame is painted (a
/// timer set from the frame's animation callback).
pub fn after_paint(f: impl FnOnce() + 'static) {
    request_animation_frame(move || set_timeout(f, Duration::ZERO));
}

#[derive(Clone, Copy)]
pub struct Stage(RwSignal<u32>);

impl Stage {
    /// Puts the stage in context (call in `App` before any [`Later`]).
    pub fn provide() -> Self {
        let s = Stage(RwSignal::new(0));
        provide_context(s);
        set_ready("0");
        s
    }

    /// Builds the waiting blocks one per task, starting after the first
    /// painted frame; marks `<body>` ready after the last.
    pub fn start(self) {
        after_paint(move || self.step());
    }

    fn step(self) {
        let total = COUNT.with(Cell::get);
        let next = self.0.get_untracked() + 1;
        if next <= total {
            self.0.set(next);
        }
        if next < total {
            set_timeout(move || self.step(), Duration::ZERO);
        } else {
            set_ready("1");
        }
    }
}

fn set_ready(v: &str) {
    if let Some(body) = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.body())
    {
        let _ = body.set_attribute("data-ready", v);
    }
}

/// Builds its children in a later task (see the module docs); until then
/// it renders nothing.
#[component]
pub fn Later(children: ChildrenFn) -> impl IntoView {
    let Stage(stage) = expect_context::<Stage>();
    let mine = COUNT.with(|c| {
        let k = c.get();
        c.set(k + 1);
        k
    });
    let shown = memo(move |_| stage.get() > mine);
    view! { <Show when=move || shown.get()>{children()}</Show> }
}
