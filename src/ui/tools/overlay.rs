//! The target marks and the ±σ band on the θ–V chart.

use leptos::prelude::*;

use crate::ui::erased::memo;

use super::state::Tools;
use crate::design::inverse::Inverse;
use crate::plot::layout::Rect;
use crate::plot::limits::polyline_px;
use crate::plot::theta_v::{Axes, Window};
use crate::plot::Scale;
use crate::ui::scenes::{svg_points, ThetaVOverlay};

/// A target's mark on the θ–V chart: its guide lines (px), the plot area it
/// is clipped to, and the voltage it stands for (kV).
type Mark = (Vec<(i32, i32)>, Rect, f64);

/// The target marks and the band on the θ–V chart, as an SVG overlay in
/// the chart's own pixel mapping (moves with the window, redraws no
/// canvas, and nothing here depends on V).
#[component]
pub fn ThetaVToolsOverlay(
    /// The canvas's backing-store size, device px.
    size: Signal<(u32, u32)>,
    /// The scale the chart is drawn at.
    scale: Signal<Scale>,
    /// The chart's window (None: nothing drawn yet).
    window: Memo<Option<Window>>,
    /// The chart's axes.
    axes: Memo<Axes>,
) -> impl IntoView {
    let tools = expect_context::<Tools>();
    // The band as one closed outline: θ + σ going up in V, θ − σ back
    // (on log axes the lower edge stops at the axis floor).
    let band_px = memo(move |_| {
        let w = window.get()?;
        let ax = axes.get();
        tools.band.with(|b| {
            // The part where σ is small against θ, as the exports draw it.
            let outline = crate::plot::tools_overlay::band_outline(&b.as_ref()?.value, ax, &w);
            (!outline.is_empty())
                .then(|| polyline_px(&outline, ax, &w, size.get(), scale.get()))
                .flatten()
        })
    });
    // A target: the dashed lines from both axes to (V, θ) and the point.
    let mark_px = move |r: Memo<Option<Inverse>>| {
        memo(move |_| {
            let w = window.get()?;
            let r = r.get()?;
            if r.refusal.is_some() {
                return None;
            }
            let (v, t) = (r.v_kv?, r.theta_rad?.to_degrees());
            let (px, clip) = crate::plot::tools_overlay::target_px(
                (v, t),
                axes.get(),
                &w,
                size.get(),
                scale.get(),
            )?;
            Some((px, clip, v))
        })
    };
    let theta_mark = mark_px(tools.theta_inverse);
    let tip_mark = mark_px(tools.tip_inverse);
    let sc = move || scale.get();
    let clip_rect = memo(move |_| {
        band_px
            .with(|b| b.as_ref().map(|(_, r)| *r))
            .or_else(|| theta_mark.with(|m| m.as_ref().map(|m| m.1)))
            .or_else(|| tip_mark.with(|m| m.as_ref().map(|m| m.1)))
    });
    let clip_of = move |f: fn(Rect) -> i32| move || clip_rect.get().map_or(0, f).to_string();
    let mark = move |m: Memo<Option<Mark>>, testid: &'static str, what: &'static str| {
        let pts = move || {
            m.with(|m| {
                m.as_ref()
                    .map(|(p, _, _)| svg_points(p))
                    .unwrap_or_default()
            })
        };
        let corner = move || m.with(|m| m.as_ref().map(|(p, _, _)| p[1]));
        let diamond = move || {
            corner()
                .map(|(x, y)| {
                    let r = sc().i(6);
                    format!(
                        "{},{} {},{} {},{} {},{}",
                        x,
                        y - r,
                        x + r,
                        y,
                        x,
                        y + r,
                        x - r,
                        y
                    )
                })
                .unwrap_or_default()
        };
        let label = move || {
            m.with(|m| {
                m.as_ref()
                    .map(|(_, _, v)| crate::plot::tools_overlay::target_label(what, *v))
            })
            .unwrap_or_default()
        };
        view! {
            <g
                data-testid=testid
                data-v=move || m.with(|m| m.as_ref().map(|(_, _, v)| format!("{v}")))
                display=move || if m.with(Option::is_none) { "none" } else { "inline" }
            >
                <polyline
                    points=move || pts()
                    fill="none"
                    stroke=TARGET_CSS
                    stroke-width=move || sc().u(2).to_string()
                    stroke-dasharray=move || format!("{} {}", sc().u(4), sc().u(3))
                ></polyline>
                <polygon points=move || diamond() fill=TARGET_CSS></polygon>
                <text
                    x=move || corner().map_or(-1000, |c| c.0 + sc().i(9)).to_string()
                    y=move || corner().map_or(-1000, |c| c.1 + sc().i(6)).to_string()
                    font-size=move || sc().font(12.0).to_string()
                    font-family="sans-serif"
                    dominant-baseline="hanging"
                    fill=TARGET_CSS
                >
                    {move || label()}
                </text>
            </g>
        }
    };
    view! {
        <ThetaVOverlay testid="chart-theta-v-tools" size=size window=window>
            <svg
                x=clip_of(|r| r.x0)
                y=clip_of(|r| r.y0)
                width=clip_of(|r| (r.x1 - r.x0).max(0))
                height=clip_of(|r| (r.y1 - r.y0).max(0))
                viewBox=move || {
                    clip_rect
                        .get()
                        .map(|r| format!("{} {} {} {}", r.x0, r.y0, (r.x1 - r.x0).max(1), (r.y1 - r.y0).max(1)))
                        .unwrap_or_else(|| "0 0 1 1".to_string())
                }
                overflow="hidden"
            >
                <polygon
                    data-testid="theta-v-band"
                    data-points=move || band_px.with(|b| b.as_ref().map(|(p, _)| p.len().to_string()))
                    fill=BAND_CSS
                    fill-opacity="0.22"
                    stroke=BAND_CSS
                    stroke-opacity="0.5"
                    stroke-width=move || sc().u(1).to_string()
                    points=move || {
                        band_px
                            .with(|b| {
                                b.as_ref().map(|(p, _)| {
                                    svg_points(p)
                                })
                            })
                            .unwrap_or_default()
                    }
                ></polygon>
                {mark(theta_mark, "theta-v-target", "target θ:")}
                {mark(tip_mark, "theta-v-target-tip", "target tip:")}
            </svg>
        </ThetaVOverlay>
    }
}

/// The targets' colour (Okabe–Ito reddish purple).
const TARGET_CSS: &str = "#cc79a7";
/// The band's colour (Okabe–Ito sky blue).
const BAND_CSS: &str = "#56b4e9";
