//! The link is the state. At startup the page URL is decoded once (through
//! [`crate::share`], the same parser as the CLI) and seeds the signals;
//! after that the state writes to the URL, never the reverse, debounced,
//! with `history.replaceState` so Back is not flooded. What a link (or an
//! imported file) could not apply is listed in the notice area, as text.

use std::time::Duration;

use leptos::prelude::*;
use wasm_bindgen::JsValue;
use wasm_bindgen_futures::JsFuture;

use super::state::LinkSignals;
use crate::share::{self, Decoded, LinkState};

/// Wait after the last change before the URL is rewritten, ms. Long enough
/// that dragging a slider writes once, short enough that a copied address
/// bar is current.
const URL_DEBOUNCE_MS: u64 = 250;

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

/// Rewrites the address bar to `state`, unless it already says that.
fn write_url(state: &LinkState) {
    let Some(w) = web_sys::window() else { return };
    let loc = w.location();
    let search = format!("?{}", share::encode(state));
    if loc.search().ok().as_deref() == Some(search.as_str()) {
        return;
    }
    let url = format!(
        "{}{search}{}",
        loc.pathname().unwrap_or_default(),
        loc.hash().unwrap_or_default()
    );
    if let Ok(h) = w.history() {
        let _ = h.replace_state_with_url(&JsValue::NULL, "", Some(&url));
    }
}

/// State → URL: on every change, (re)arms a timer that writes the URL once
/// the edits pause. The effect itself only copies the state (a few hundred
/// bytes) and swaps a timer, so it costs nothing measurable per input.
pub fn sync_url(link: LinkSignals) {
    let pending = StoredValue::new(None::<TimeoutHandle>);
    Effect::new(move |_| {
        let state = link.get();
        if let Some(h) = pending.get_value() {
            h.clear();
        }
        let h = set_timeout_with_handle(
            move || write_url(&state),
            Duration::from_millis(URL_DEBOUNCE_MS),
        )
        .ok();
        pending.set_value(h);
    });
}

/// The list of notices from a link or an imported file, each as text, with
/// a Dismiss button. Hidden while there is nothing to say.
#[component]
pub fn NoticeArea() -> impl IntoView {
    let Notices(notices) = expect_context::<Notices>();
    let hidden = move || notices.with(Option::is_none);
    view! {
        <section class="notices" data-testid="link-notices" role="status" hidden=hidden>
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
    /// No clipboard: the link, to copy by hand.
    Manual(String),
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
    let status = RwSignal::new(ShareStatus::Idle);
    let reset = StoredValue::new(None::<TimeoutHandle>);
    let on_click = move |_| {
        let state = link.get_untracked();
        // The address bar may lag by the debounce: bring it up to date.
        write_url(&state);
        let url = full_url(&state);
        let Some(cb) = clipboard() else {
            status.set(ShareStatus::Manual(url));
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
                Err(_) => status.set(ShareStatus::Manual(url)),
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
                    ShareStatus::Manual(_) => "Copy this link:".to_string(),
                    ShareStatus::Idle => String::new(),
                }}
            </span>
            {move || match status.get() {
                ShareStatus::Manual(url) => {
                    Some(
                        view! {
                            <input
                                type="text"
                                readonly
                                class="share-link"
                                data-testid="share-link"
                                aria-label="Link to this design"
                                prop:value=url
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
