//! Progressive start-up. The page's first task builds what the first
//! readout and a V drag need (the controls, readouts and charts); the
//! panels further down (accuracy, export, dynamics, tools, A/B, fit, map,
//! the lessons) are each wrapped in [`Later`] and built after the first
//! frame is painted, one per task, so the θ readout does not wait for
//! them and no start-up task holds the page for all of them at once.
//!
//! Each panel's code is a chunk of the bundle of its own: [`Later`] takes
//! the panel's `#[lazy]` builder (in `ui/mod.rs`), which the web build
//! (`scripts/build-web.sh`, wasm-split) moves with all the code only that
//! panel reaches into a module fetched when the builder is first called.
//! The first download is the designer alone. When the last panel is
//! built, `<body>`'s `data-ready` turns from "0" to "1" (the browser
//! tests wait for it).

use std::cell::Cell;
use std::future::Future;
use std::pin::Pin;
use std::time::Duration;

use leptos::__reexports::send_wrapper::SendWrapper;
use leptos::prelude::*;
use leptos::wasm_split::SplitLoaderError;

use crate::ui::erased::memo;

thread_local! {
    /// How many `Later` blocks the page has (their build order).
    static COUNT: Cell<u32> = const { Cell::new(0) };
    /// How many of them have been built (their chunk fetched).
    static BUILT: Cell<u32> = const { Cell::new(0) };
}

/// A panel's builder: the split function (`ui/mod.rs`) that fetches the
/// panel's chunk on its first call and returns the panel's view, or the
/// load's failure (a network error), which a later call retries.
pub type Build = fn() -> Pin<Box<dyn Future<Output = Result<AnyView, SplitLoaderError>>>>;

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
        }
    }
}

/// Counts one more panel built; marks `<body>` ready after the last.
fn built() {
    let n = BUILT.with(|b| {
        b.set(b.get() + 1);
        b.get()
    });
    if n == COUNT.with(Cell::get) {
        set_ready("1");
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

/// Builds its panel in a later task, fetching the panel's chunk first
/// (see the module docs); until then it renders nothing. If the chunk
/// cannot be fetched, it says so in the panel's place, with a button
/// that tries again; the rest of the page works on.
#[component]
pub fn Later(
    /// The panel's builder (its split function).
    panel: Build,
    /// What the panel is, for the notice if it cannot be loaded.
    name: &'static str,
) -> impl IntoView {
    let Stage(stage) = expect_context::<Stage>();
    let mine = COUNT.with(|c| {
        let k = c.get();
        c.set(k + 1);
        k
    });
    let shown = memo(move |_| stage.get() > mine);
    let attempt = RwSignal::new(0u32);
    let counted = StoredValue::new(false);
    // Built once per attempt: the builder's own reads are untracked, so
    // the panel is not rebuilt when a signal it reads while being built
    // changes.
    let build = move || {
        attempt.track();
        let first = !counted.get_value();
        counted.set_value(true);
        // The page is one thread: the future need not be Send.
        Suspend::new(SendWrapper::new(async move {
            let view = match panel().await {
                Ok(view) => view,
                Err(_) => view! {
                    <p class="panel-load-error" data-testid="panel-load-error" role="alert">
                        {name}
                        " could not be loaded (its part of the page did not arrive). "
                        <button on:click=move |_| attempt.update(|a| *a += 1)>"Try again"</button>
                    </p>
                }
                .into_any(),
            };
            if first {
                built();
            }
            view
        }))
    };
    view! { <Show when=move || shown.get()>{move || build()}</Show> }
}
