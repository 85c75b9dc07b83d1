//! The link is the state. At startup the page URL is decoded once (through
//! [`crate::share`], the same parser as the CLI) and seeds the signals;
//! after that the state writes to the URL. The browser's history is the
//! undo stack: the first change after a pause pushes a history entry
//! (`pushState`), further changes while the edit goes on (a slider drag)
//! rewrite that entry (`replaceState`, debounced), and once edits have
//! paused for [`SETTLE_MS`] the next change pushes again. So Back, Undo
//! (Ctrl+Z) and Redo (Ctrl+Shift+Z) step through designs; only a history
//! navigation (popstate) sets the state from the URL again. What a link
//! (or an imported file) could not apply is listed in the notice area, as
//! text.

use std::time::Duration;

use leptos::prelude::*;

use crate::ui::erased::effect;
use wasm_bindgen::JsValue;
use wasm_bindgen_futures::JsFuture;

use super::state::{Debounce, LinkSignals};
use crate::share::{self, Decoded, LinkState};

/// Wait after the last change before the URL is rewritten, ms. Long enough
/// that dragging a slider writes once, short enough that a copied address
/// bar is current.
const URL_DEBOUNCE_MS: u64 = 250;

/// Quiet time after which an edit counts as settled, ms: the next change
/// starts a new history entry (one undo step). Longer than the pauses
/// within one slider drag, shorter than the time between two decisions.
pub const SETTLE_MS: u64 = 1000;

/// Key of the app's index in `history.state`.
const HISTORY_KEY: &str = "dea_index";

/// The browser history as undo stack, in context: which of the app's
/// entries is shown, and how many there are after it (redo steps).
#[derive(Clone, Copy)]
pub struct UndoHistory {
    /// Index of the current entry among the app's entries (0: the entry
    /// the page was opened on).
    pub index: RwSignal<u32>,
    /// Highest index known to exist (entries past `index` can be redone).
    pub top: RwSignal<u32>,
}

impl UndoHistory {
    /// Whether there is an earlier design to go back to.
    pub fn can_undo(&self) -> bool {
        self.index.get() > 0
    }

    /// Whether there is a later design to go forward to.
    pub fn can_redo(&self) -> bool {
        self.index.get() < self.top.get()
    }

    /// One design back (the popstate handler applies it).
    pub fn undo(&self) {
        if self.index.get_untracked() > 0 {
            if let Some(h) = web_sys::window().and_then(|w| w.history().ok()) {
                let _ = h.back();
            }
        }
    }

    /// One design forward.
    pub fn redo(&self) {
        if self.index.get_untracked() < self.top.get_untracked() {
            if let Some(h) = web_sys::window().and_then(|w| w.history().ok()) {
                let _ = h.forward();
            }
        }
    }
}

/// `history.state` for the entry with app index `i`.
fn history_state(i: u32) -> JsValue {
    let o = js_sys::Object::new();
    let _ = js_sys::Reflect::set(&o, &JsValue::from_str(HISTORY_KEY), &JsValue::from(i));
    o.into()
}

/// The app index stored in a history state, if it is one of ours.
fn index_of(state: &JsValue) -> Option<u32> {
    if !state.is_object() {
        return None;
    }
    js_sys::Reflect::get(state, &JsValue::from_str(HISTORY_KEY))
        .ok()?
        .as_f64()
        .filter(|i| i.is_finite() && *i >= 0.0 && *i <= f64::from(u32::MAX))
        .map(|i| i as u32)
}

/// Problems with the last link or imported file, shown until dismissed.
#[derive(Clone, Debug, PartialEq)]
pub struct NoticeList {
    /// Where the values came from, as a sentence.
    pub source: String,
    /// One line per value not applied as given (plain text).
    pub items: Vec<String>,
}

/// The notice area's content, in context (None: hidden).
#[derive(Clone, Copy)]
pub struct Notices(pub RwSignal<Option<NoticeList>>);

impl Notices {
    /// Shows the notices of a decoded link or file (hides the area if
    /// there are none).
    pub fn show(&self, source: String, decoded: &Decoded) {
        let items: Vec<String> = decoded.notices.iter().map(|n| n.to_string()).collect();
        self.0
            .set((!items.is_empty()).then_some(NoticeList { source, items }));
    }
}

/// The page's address, decoded: the state to start from and its notices.
pub fn initial() -> Decoded {
    let href = web_sys::window()
        .and_then(|w| w.location().href().ok())
        .unwrap_or_default();
    share::decode(&href)
}

/// The shareable address of `state`: this page's origin and path with the
/// encoded query (any fragment dropped).
pub fn full_url(state: &LinkState) -> String {
    let loc = web_sys::window().map(|w| w.location());
    let origin = loc
        .as_ref()
        .and_then(|l| l.origin().ok())
        .unwrap_or_default();
    let path = loc
        .as_ref()
        .and_then(|l| l.pathname().ok())
        .unwrap_or_else(|| "/".into());
    format!("{origin}{path}?{}", share::encode(state))
}

/// The address (path, query, fragment) of `state` on this page.
fn local_url(state: &LinkState) -> Option<String> {
    let loc = web_sys::window()?.location();
    Some(format!(
        "{}?{}{}",
        loc.pathname().unwrap_or_default(),
        share::encode(state),
        loc.hash().unwrap_or_default()
    ))
}

/// Rewrites the current history entry (app index `index`) to `state`.
fn write_url(state: &LinkState, index: u32) {
    let Some(w) = web_sys::window() else { return };
    let (Some(url), Ok(h)) = (local_url(state), w.history()) else {
        return;
    };
    let same_url = w.location().search().ok() == Some(format!("?{}", share::encode(state)));
    let same_index = h.state().ok().and_then(|s| index_of(&s)) == Some(index);
    if !(same_url && same_index) {
        let _ = h.replace_state_with_url(&history_state(index), "", Some(&url));
    }
}

/// Adds a history entry (app index `index`) for `state`.
fn push_url(state: &LinkState, index: u32) {
    let Some(w) = web_sys::window() else { return };
    if let (Some(url), Ok(h)) = (local_url(state), w.history()) {
        let _ = h.push_state_with_url(&history_state(index), "", Some(&url));
    }
}

/// State → URL and history (see the module doc). Per input the effect
/// copies the state (a few hundred bytes) and swaps two timers; a history
/// entry is pushed at most once per settled edit. Returns the undo
/// history, also put in context.
pub fn sync_url(link: LinkSignals) -> UndoHistory {
    let start = web_sys::window()
        .and_then(|w| w.history().ok())
        .and_then(|h| h.state().ok())
        .and_then(|s| index_of(&s))
        .unwrap_or(0);
    let hist = UndoHistory {
        index: RwSignal::new(start),
        top: RwSignal::new(start),
    };
    provide_context(hist);
    // What the current entry shows (or will, once the debounce writes).
    let entry = StoredValue::new(link.get_untracked());
    let settled = StoredValue::new(true);
    let debounce = Debounce::new(URL_DEBOUNCE_MS);
    let settle = Debounce::new(SETTLE_MS);
    effect(move |first: Option<()>| {
        let state = link.get();
        if first.is_none() {
            // The opening link, rewritten to the state actually shown, in
            // its own entry: if an edit has pushed a new entry first (within
            // the debounce of loading), replaceState would write the opening
            // state over that edit's entry, so it is skipped.
            let opening = hist.index.get_untracked();
            debounce.call(move || {
                if hist.index.get_untracked() == opening {
                    write_url(&state, opening);
                }
            });
            return;
        }
        if entry.with_value(|e| *e == state) {
            // A history navigation applied this entry's own state.
            return;
        }
        entry.set_value(state);
        if settled.get_value() {
            settled.set_value(false);
            let i = hist.index.get_untracked() + 1;
            hist.index.set(i);
            hist.top.set(i);
            // After the edit's frame is painted, in a task of its own:
            // inside the input's task pushState took 28-67 ms of wall time
            // in headless Chromium (2-3 ms after the frame), which made the
            // first move of every drag a long task. Skipped if Back or
            // Forward came first.
            super::later::after_paint(move || {
                if hist.index.get_untracked() == i {
                    push_url(&state, i);
                }
            });
        } else {
            debounce.call(move || write_url(&state, hist.index.get_untracked()));
        }
        settle.call(move || {
            write_url(&state, hist.index.get_untracked());
            settled.set_value(true);
        });
    });
    // Back/forward (and Undo/Redo, which call them): the entry's URL is
    // the state to show.
    let pop = window_event_listener(leptos::ev::popstate, move |ev| {
        debounce.cancel();
        settle.cancel();
        let decoded = initial();
        entry.set_value(decoded.state);
        settled.set_value(true);
        let i = index_of(&ev.state()).unwrap_or(0);
        hist.index.set(i);
        if i > hist.top.get_untracked() {
            hist.top.set(i);
        }
        link.set(&decoded.state);
    });
    on_cleanup(move || pop.remove());
    hist
}

/// Undo and Redo buttons, and their keys: Ctrl+Z (⌘Z), Ctrl+Shift+Z or
/// Ctrl+Y. Keys typed into a text field are left to the field's own undo.
#[component]
pub fn UndoButtons() -> impl IntoView {
    let hist = expect_context::<UndoHistory>();
    let keys = window_event_listener(leptos::ev::keydown, move |ev| {
        if !(ev.ctrl_key() || ev.meta_key()) || ev.alt_key() {
            return;
        }
        let in_text = ev
            .target()
            .and_then(|t| wasm_bindgen::JsCast::dyn_into::<web_sys::HtmlInputElement>(t).ok())
            .is_some_and(|i| i.type_() == "text");
        if in_text {
            return;
        }
        match (ev.key().to_ascii_lowercase().as_str(), ev.shift_key()) {
            ("z", false) => {
                ev.prevent_default();
                hist.undo();
            }
            ("z", true) | ("y", false) => {
                ev.prevent_default();
                hist.redo();
            }
            _ => {}
        }
    });
    on_cleanup(move || keys.remove());
    view! {
        <div class="undo" role="group" aria-label="History">
            <button
                type="button"
                data-testid="undo"
                aria-keyshortcuts="Control+Z"
                title="Undo (Ctrl+Z): the previous design"
                disabled=move || !hist.can_undo()
                on:click=move |_| hist.undo()
            >
                "Undo"
            </button>
            <button
                type="button"
                data-testid="redo"
                aria-keyshortcuts="Control+Shift+Z"
                title="Redo (Ctrl+Shift+Z)"
                disabled=move || !hist.can_redo()
                on:click=move |_| hist.redo()
            >
                "Redo"
            </button>
        </div>
    }
}

/// The list of notices from a link or an imported file, each as text, with
/// a Dismiss button. Hidden while there is nothing to say.
#[component]
pub fn NoticeArea() -> impl IntoView {
    let Notices(notices) = expect_context::<Notices>();
    let hidden = move || notices.with(Option::is_none);
    view! {
        <section class="notices" data-testid="link-notices" role="status" hidden=move || hidden()>
            {move || {
                notices
                    .get()
                    .map(|n| {
                        view! {
                            <p class="notices-head">{n.source}</p>
                            <ul>
                                {n
                                    .items
                                    .into_iter()
                                    .map(|t| view! { <li data-testid="link-notice">{t}</li> })
                                    .collect_view()}
                            </ul>
                        }
                    })
            }}
            <button
                type="button"
                class="dismiss"
                data-testid="dismiss-notices"
                aria-label="Dismiss notices"
                on:click=move |_| notices.set(None)
            >
                "Dismiss"
            </button>
        </section>
    }
}

/// What the Share button last did.
#[derive(Clone, Debug, PartialEq)]
enum ShareStatus {
    Idle,
    Copied,
    /// No clipboard: the link is shown to copy by hand (always the
    /// current one).
    Manual,
}

/// Navigator's clipboard, if this page may use it (it is undefined outside
/// secure contexts, and calling into undefined would throw).
fn clipboard() -> Option<web_sys::Clipboard> {
    let nav = web_sys::window()?.navigator();
    let cb = js_sys::Reflect::get(&nav, &JsValue::from_str("clipboard")).ok()?;
    (!cb.is_undefined() && !cb.is_null()).then(|| nav.clipboard())
}

/// Copies the current link and says so; without a clipboard, shows the
/// link in a read-only field to copy by hand.
#[component]
pub fn ShareButton() -> impl IntoView {
    let link = expect_context::<LinkSignals>();
    let hist = expect_context::<UndoHistory>();
    let status = RwSignal::new(ShareStatus::Idle);
    let reset = StoredValue::new(None::<TimeoutHandle>);
    let on_click = move |_| {
        let state = link.get_untracked();
        // The address bar may lag by the debounce: bring it up to date.
        write_url(&state, hist.index.get_untracked());
        let url = full_url(&state);
        let Some(cb) = clipboard() else {
            status.set(ShareStatus::Manual);
            return;
        };
        let promise = cb.write_text(&url);
        leptos::task::spawn_local(async move {
            match JsFuture::from(promise).await {
                Ok(_) => {
                    status.set(ShareStatus::Copied);
                    if let Some(h) = reset.get_value() {
                        h.clear();
                    }
                    let h = set_timeout_with_handle(
                        move || {
                            if status.get_untracked() == ShareStatus::Copied {
                                status.set(ShareStatus::Idle);
                            }
                        },
                        Duration::from_secs(6),
                    )
                    .ok();
                    reset.set_value(h);
                }
                Err(_) => status.set(ShareStatus::Manual),
            }
        });
    };
    view! {
        <div class="share">
            <button type="button" data-testid="share" on:click=on_click>
                "Share link"
            </button>
            <span class="share-status" data-testid="share-status" role="status">
                {move || match status.get() {
                    ShareStatus::Copied => "Link copied".to_string(),
                    ShareStatus::Manual => "Copy this link:".to_string(),
                    ShareStatus::Idle => String::new(),
                }}
            </span>
            {move || match status.get() {
                ShareStatus::Manual => {
                    // Follows the state, so it never shows a stale link.
                    let url = move || full_url(&link.get());
                    Some(
                        view! {
                            <input
                                type="text"
                                readonly
                                class="share-link"
                                data-testid="share-link"
                                aria-label="Link to this design"
                                prop:value=move || url()
                                on:focus=move |ev| {
                                    let el = event_target::<web_sys::HtmlInputElement>(&ev);
                                    el.select();
                                }
                            />
                        },
                    )
                }
                _ => None,
            }}
        </div>
    }
}
