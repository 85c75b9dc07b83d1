//! The Export group: parameters as JSON (and its import), the sweep and
//! the energy curves as CSV, and each chart as SVG or PNG. The texts come
//! from [`crate::share`] and [`crate::export`] (shared with the CLI), the
//! drawings from [`crate::plot`] (shared with the canvas charts): this
//! module only renders them into a file and hands it to the browser.

use std::time::Duration;

use leptos::prelude::*;
use plotters::coord::Shift;
use plotters::prelude::*;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_futures::JsFuture;

use super::link::{NoticeList, Notices};
use super::state::{Derived, LinkSignals};
use crate::plot::meta;
use crate::plot::record::{self, Picture};
use crate::{export, plot, share};

/// Largest JSON file read, bytes (a parameter file is ~600 bytes).
const MAX_IMPORT_BYTES: f64 = 256.0 * 1024.0;

/// The charts that can be exported.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Chart {
    ThetaV,
    Energy,
    Shape,
}

impl Chart {
    /// File name stem and test-id suffix.
    fn key(self) -> &'static str {
        match self {
            Chart::ThetaV => "theta",
            Chart::Energy => "energy",
            Chart::Shape => "shape",
        }
    }

    fn label(self) -> &'static str {
        match self {
            Chart::ThetaV => "θ–V chart",
            Chart::Energy => "Energy chart",
            Chart::Shape => "Actuator shape",
        }
    }

    /// Size of the exported image, px: the on-page aspect ratios (16:10,
    /// 21:8), fixed so that an export does not depend on the window.
    fn size(self) -> (u32, u32) {
        match self {
            Chart::ThetaV | Chart::Energy => (800, 500),
            Chart::Shape => (1050, 400),
        }
    }
}

/// How the θ–V chart is drawn as the page shows it (its window and
/// overlays), put in context by the chart's view
/// (`theta_view::ThetaVView::provide`): the exports draw through it, so
/// this module needs nothing of the view (the view's tools import the
/// export buttons).
#[derive(Clone, Copy)]
pub struct ThetaVDrawing(pub StoredValue<DrawFn, LocalStorage>);

/// Draws a chart on an export's recording at a scale; false if there is
/// nothing to draw.
pub type DrawFn = Box<dyn Fn(&DrawingArea<record::Recorder, Shift>, crate::plot::Scale) -> bool>;

/// Draws `chart` from the current memos (untracked) on `area`, complete
/// with the marker, legend and note that the page shows in HTML. False if
/// there is nothing to draw (invalid design).
fn draw_chart(chart: Chart, d: &Derived, area: &DrawingArea<record::Recorder, Shift>) -> bool {
    match chart {
        // As the page shows it: its window (automatic or zoomed), the
        // limits, the σ band and the targets (`ThetaVView::draw`).
        Chart::ThetaV => use_context::<ThetaVDrawing>()
            .is_some_and(|f| f.0.with_value(|f| f(area, crate::plot::Scale::ONE))),
        Chart::Energy => d.energy.with_untracked(|e| match e {
            Some(e) => {
                let _ = plot::energy::draw(area, &e.value);
                true
            }
            None => false,
        }),
        Chart::Shape => d.shape.with_untracked(|s| match s {
            Some(s) => {
                let _ = plot::shape::draw(area, s);
                true
            }
            None => false,
        }),
    }
}

/// The share link of the current state (what every export records).
pub(crate) fn design_link(link: &LinkSignals) -> String {
    super::link::full_url(&link.get_untracked())
}

/// The chart recorded at its export size (the one drawing both the SVG
/// and the PNG are made from); None if there is nothing to draw.
fn chart_picture(chart: Chart, d: &Derived) -> Option<Picture> {
    let (pic, drawn) = record::record(chart.size(), |root| draw_chart(chart, d, root));
    drawn.then_some(pic)
}

/// The chart as an SVG document.
fn chart_svg(chart: Chart, d: &Derived) -> Option<String> {
    chart_picture(chart, d).map(|p| p.to_svg())
}

/// The chart drawn on a detached canvas, as a PNG data URL.
fn chart_png(chart: Chart, d: &Derived) -> Option<String> {
    let pic = chart_picture(chart, d)?;
    let doc = web_sys::window()?.document()?;
    let canvas: web_sys::HtmlCanvasElement = doc.create_element("canvas").ok()?.dyn_into().ok()?;
    super::canvas::draw_on(&canvas, &pic);
    canvas.to_data_url_with_type("image/png").ok()
}

/// Makes the browser download `href` as `name`.
fn click_download(name: &str, href: &str) -> Result<(), JsValue> {
    let doc = web_sys::window()
        .and_then(|w| w.document())
        .ok_or("no document")?;
    let a: web_sys::HtmlAnchorElement = doc.create_element("a")?.dyn_into()?;
    a.set_href(href);
    a.set_download(name);
    a.set_hidden(true);
    let body = doc.body().ok_or("no body")?;
    body.append_child(&a)?;
    a.click();
    a.remove();
    Ok(())
}

/// Downloads `text` as a file (Blob + object URL + `<a download>`).
fn download_text(name: &str, mime: &str, text: &str) -> Result<(), JsValue> {
    download_blob(name, mime, &JsValue::from_str(text))
}

/// Downloads `text` as `name`; what to tell the user.
pub(crate) fn save_text(name: &str, mime: &str, text: &str) -> String {
    saved(name, download_text(name, mime, text))
}

/// What to tell the user of a download.
fn saved(name: &str, r: Result<(), JsValue>) -> String {
    match r {
        Ok(()) => format!("Saved {name}"),
        Err(_) => format!("Could not save {name}: the browser refused the download"),
    }
}

/// A button that saves a file, with its status line beside it
/// (`{testid}-status`). `save` makes the file and says how it went.
#[component]
pub(crate) fn SaveButton(
    testid: &'static str,
    /// The button's text.
    label: &'static str,
    /// What it saves, in words (tooltip and accessible name).
    what: &'static str,
    /// True while there is nothing to save yet.
    #[prop(optional, into)]
    disabled: Option<Signal<bool>>,
    save: impl Fn() -> String + 'static,
) -> impl IntoView {
    let status = RwSignal::new(String::new());
    view! {
        <button
            type="button"
            data-testid=testid
            title=what
            aria-label=what
            prop:disabled=move || disabled.is_some_and(|d| d.get())
            on:click=move |_| status.set(save())
        >
            {label}
        </button>
        " "
        <span data-testid=format!("{testid}-status") role="status">{move || status.get()}</span>
    }
}

/// Downloads `bytes` as a file.
fn download_bytes(name: &str, mime: &str, bytes: &[u8]) -> Result<(), JsValue> {
    download_blob(name, mime, &js_sys::Uint8Array::from(bytes).into())
}

/// Downloads one Blob part (a string or a byte array) as a file.
fn download_blob(name: &str, mime: &str, part: &JsValue) -> Result<(), JsValue> {
    let parts = js_sys::Array::of1(part);
    let opts = web_sys::BlobPropertyBag::new();
    opts.set_type(mime);
    let blob = web_sys::Blob::new_with_str_sequence_and_options(&parts, &opts)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob)?;
    let res = click_download(name, &url);
    // Revoke later: the download reads the object URL after the click.
    set_timeout(
        move || {
            let _ = web_sys::Url::revoke_object_url(&url);
        },
        Duration::from_secs(30),
    );
    res
}

/// One export button.
#[component]
fn ExportButton(
    /// `data-testid` of the button.
    testid: String,
    /// Visible text.
    label: &'static str,
    /// Accessible name (what is exported, and as what).
    title: String,
    /// Runs on click; returns the status line to show.
    on_click: impl Fn() -> String + 'static,
    /// Where the status line goes.
    status: RwSignal<String>,
) -> impl IntoView {
    view! {
        <button
            type="button"
            data-testid=testid
            aria-label=title.clone()
            title=title
            on:click=move |_| status.set(on_click())
        >
            {label}
        </button>
    }
}

/// The Export group.
#[component]
pub fn ExportPanel() -> impl IntoView {
    let link = expect_context::<LinkSignals>();
    let d = expect_context::<Derived>();
    let notices = expect_context::<Notices>();
    let status = RwSignal::new(String::new());
    let export_json = move || {
        let text = share::to_json(&link.get_untracked());
        save_text("dea-params.json", "application/json", &text)
    };
    let export_sweep = move || {
        let s = link.get_untracked();
        let Ok(m) = d.model.get_untracked() else {
            return "Nothing to export: the design is invalid".to_string();
        };
        // The θ–V chart's sweep.
        let steps = s.view.npts.max(2);
        // Its grid voltages are the doubles nearest the decimals asked for
        // (0.7, not 0.7000000000000001: `Grid::voltage`), and each row is
        // solved at the V it prints.
        let sweep = m.sweep(0.0, s.view.vmax, steps, &s.solver_options());
        let text = meta::csv_link_comment(&design_link(&link)) + &export::sweep_csv(&sweep);
        save_text("dea-sweep.csv", "text/csv", &text)
    };
    let export_energy = move || match d.energy.with_untracked(|e| {
        e.as_ref().map(|e| {
            meta::csv_link_comment(&design_link(&link)) + &export::energy_csv(&e.value.curves)
        })
    }) {
        Some(text) => save_text("dea-energy.csv", "text/csv", &text),
        None => "Nothing to export: the design is invalid".to_string(),
    };

    let on_import = move |ev: leptos::ev::Event| {
        let input = event_target::<web_sys::HtmlInputElement>(&ev);
        let Some(file) = input.files().and_then(|f| f.get(0)) else {
            return;
        };
        // Cleared, so choosing the same file again imports it again.
        input.set_value("");
        let name = file.name();
        status.set(String::new());
        if file.size() > MAX_IMPORT_BYTES {
            status.set(format!("{name} was not imported"));
            notices.0.set(Some(NoticeList {
                source: format!("{name} was not imported:"),
                items: vec![format!(
                    "file too large ({} bytes; a parameter file is under 1 kB)",
                    file.size()
                )],
            }));
            return;
        }
        let promise = file.text();
        leptos::task::spawn_local(async move {
            let text = JsFuture::from(promise)
                .await
                .ok()
                .and_then(|v| v.as_string());
            let Some(text) = text else {
                status.set(format!("{name} was not imported"));
                notices.0.set(Some(NoticeList {
                    source: format!("{name} was not imported:"),
                    items: vec!["the file could not be read".into()],
                }));
                return;
            };
            // Over the current state: a file with some keys changes only
            // those, and "kept" names the value shown before the import.
            match share::from_json_over(&text, &link.get_untracked()) {
                Ok(decoded) => {
                    link.set(&decoded.state);
                    notices.show(
                        format!("Imported {name}; these values were not applied as given:"),
                        &decoded,
                    );
                    status.set(format!("Imported {name}"));
                }
                Err(e) => {
                    status.set(format!("{name} was not imported"));
                    notices.0.set(Some(NoticeList {
                        source: format!("{name} was not imported:"),
                        items: vec![e],
                    }))
                }
            }
        });
    };

    let chart_row = move |chart: Chart| {
        let svg = move || match chart_svg(chart, &d) {
            Some(text) => {
                let name = format!("dea-{}.svg", chart.key());
                let text = meta::svg_with_link(&text, chart.label(), &design_link(&link));
                save_text(&name, "image/svg+xml", &text)
            }
            None => "Nothing to export: the design is invalid".to_string(),
        };
        let png = move || match chart_png(chart, &d) {
            Some(url) => {
                let name = format!("dea-{}.png", chart.key());
                // The design's link in a tEXt chunk ("Source" is a PNG
                // keyword readers show); the plain image if that fails.
                let bytes = url
                    .split_once("base64,")
                    .and_then(|(_, b64)| meta::base64_decode(b64))
                    .and_then(|png| meta::png_with_text(&png, "Source", &design_link(&link)));
                match bytes {
                    Some(b) => saved(&name, download_bytes(&name, "image/png", &b)),
                    None => saved(&name, click_download(&name, &url)),
                }
            }
            None => "Nothing to export: the design is invalid".to_string(),
        };
        view! {
            <div class="export-row">
                <span class="export-what">{chart.label()}</span>
                <ExportButton
                    testid=format!("export-svg-{}", chart.key())
                    label="SVG"
                    title=format!("{} as SVG", chart.label())
                    on_click=svg
                    status=status
                />
                <ExportButton
                    testid=format!("export-png-{}", chart.key())
                    label="PNG"
                    title=format!("{} as PNG", chart.label())
                    on_click=png
                    status=status
                />
            </div>
        }
    };

    view! {
        <fieldset class="group export">
            <legend>"Export"</legend>
            <div class="export-row">
                <span class="export-what">"Parameters"</span>
                <ExportButton
                    testid="export-json".into()
                    label="JSON"
                    title="Parameters as JSON".into()
                    on_click=export_json
                    status=status
                />
                <label class="button file">
                    "Import…"
                    <input
                        type="file"
                        class="visually-hidden"
                        accept=".json,application/json"
                        data-testid="import-json"
                        aria-label="Import parameters from a JSON file"
                        on:change=on_import
                    />
                </label>
            </div>
            <div class="export-row">
                <span class="export-what">"Data (CSV)"</span>
                <ExportButton
                    testid="export-sweep-csv".into()
                    label="Sweep"
                    title="θ–V sweep as CSV".into()
                    on_click=export_sweep
                    status=status
                />
                <ExportButton
                    testid="export-energy-csv".into()
                    label="Energy"
                    title="Energy curves at the current V as CSV".into()
                    on_click=export_energy
                    status=status
                />
            </div>
            {chart_row(Chart::ThetaV)}
            {chart_row(Chart::Energy)}
            {chart_row(Chart::Shape)}
            <p class="note" data-testid="export-status" role="status">{move || status.get()}</p>
        </fieldset>
    }
}
