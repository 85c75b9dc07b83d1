//! What the θ–V chart shows, in one place for the chart and its exports:
//! the window (automatic, fitted to the design's limit, or the user's
//! zoom and pan kept within the data), the marker's state, the snapped
//! branch of the limits overlay, and the whole chart drawn as the page
//! shows it (the canvas and its overlays) for the SVG and PNG exports.

use leptos::prelude::*;

use crate::ui::erased::memo;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::ghost::{GhostCurves, PinnedCurves};
use super::state::{Accuracy, Derived, Design, ThetaMax, ThetaVZoom, VMax};
use super::tools::Tools;
use crate::analysis::stability::Direction;
use crate::analysis::Solution;
use crate::plot;
use crate::plot::limits::{limits_px, polyline_px, LimitMarks};
use crate::plot::theta_v::{Axes, Extras, Window};
use crate::plot::Scale;
use crate::share;

/// The θ–V chart's view, in context (built once in `App`).
#[derive(Clone, Copy)]
pub struct ThetaVView {
    d: Derived,
    ghosts: GhostCurves,
    pinned: PinnedCurves,
    tools: Tools,
    zoom_link: RwSignal<Option<[f64; 4]>>,
    /// The user's zoom/pan as the link holds it (None: automatic).
    pub zoomed: Signal<Option<Window>>,
    /// The whole branch ("Show the whole branch").
    pub whole: Memo<Option<Window>>,
    /// The window zoom and pan stay in: the whole branch, V from 0 to
    /// V_max, and the automatic window (a typed θ range, the pinned
    /// design's curve).
    pub bounds: Memo<Option<Window>>,
    /// The window shown.
    pub window: Memo<Option<Window>>,
    /// The current V and its θ (None: no equilibrium).
    pub marker: Memo<Option<(f64, Option<f64>)>>,
    /// The snapped branch, followed down from V_max to release (once per
    /// design and V_max, never per V), deg.
    pub upper: Memo<Option<Vec<(f64, f64)>>>,
}

impl ThetaVView {
    /// Builds the view's memos and puts it in context.
    pub fn provide(d: Derived) {
        let ghosts = expect_context::<GhostCurves>();
        let pinned = expect_context::<PinnedCurves>();
        let tools = expect_context::<Tools>();
        let Design(design) = expect_context::<Design>();
        let ThetaVZoom(zoom_link) = expect_context::<ThetaVZoom>();
        let ThetaMax(theta_max) = expect_context::<ThetaMax>();
        let Accuracy(acc) = expect_context::<Accuracy>();
        let VMax(v_max) = expect_context::<VMax>();
        let zoomed = Signal::derive(move || {
            zoom_link.get().map(|[v0, v1, t0, t1]| Window {
                v: (v0, v1),
                theta: (t0, t1),
            })
        });
        let whole = memo(move |_| {
            let axes = d.axes.get();
            d.curve.with(|c| {
                let c = c.as_ref()?;
                ghosts
                    .theta_v
                    .with(|g| Some(Window::auto(&c.value, g.as_ref(), axes, None)))
            })
        });
        // The automatic window: with a limit in the scene (and no θ range
        // set), the axis is chosen from the limit's θ, not the whole
        // branch; without one, from half a turn (the working range; not
        // V's state, so a V drag redraws no curve).
        let auto = memo(move |_| {
            let axes = d.axes.get();
            let tmax = theta_max.get();
            let limit_deg = if tmax.is_none() {
                d.limits
                    .with(|l| l.as_ref().and_then(|l| l.limit_theta()))
                    .map(f64::to_degrees)
                    .or(Some(plot::theta_v::WORKING_THETA_DEG))
            } else {
                None
            };
            d.curve.with(|c| {
                let c = c.as_ref()?;
                ghosts.theta_v.with(|g| {
                    let w = Window::auto(&c.value, g.as_ref(), axes, tmax);
                    // The pinned design (A) widens the θ axis to hold its curve too.
                    let w = pinned.theta_v.with(|a| {
                        a.as_ref().map_or(w, |a| {
                            let wa = Window::auto(&c.value, Some(a), axes, tmax);
                            Window {
                                theta: (w.theta.0.min(wa.theta.0), w.theta.1.max(wa.theta.1)),
                                ..w
                            }
                        })
                    });
                    Some(w.fit_limit(axes, limit_deg))
                })
            })
        });
        let bounds = memo(move |_| {
            let a = auto.get()?;
            let w = whole.get()?;
            Some(w.union(&a))
        });
        let window = memo(move |_| {
            let axes = d.axes.get();
            let auto = auto.get()?;
            // A window the axes cannot show (log–log needs positive
            // ranges) falls back to the automatic one; a zoom is kept
            // within the data (a link's too).
            let fits = |w: &Window| {
                w.is_usable() && (axes == Axes::Linear || (w.v.0 > 0.0 && w.theta.0 > 0.0))
            };
            let b = bounds.get().unwrap_or(auto);
            Some(
                zoomed
                    .get()
                    .filter(fits)
                    .map(|z| z.kept_in(axes, &b))
                    .unwrap_or(auto),
            )
        });
        let marker = memo(move |_| {
            d.solution.with(|s| match s {
                Ok(Solution::Ok(st)) => Some((st.v_kv, Some(st.theta_deg))),
                Ok(Solution::NoEquilibrium { .. }) => Some((design.with(|p| p.v_kv), None)),
                Err(_) => None,
            })
        });
        let upper = memo(move |_| {
            let (v_rel, t_rel, v_pull, t_pull) = d.limits.with(|l| {
                let h = l.as_ref()?.hysteresis.as_ref()?;
                let (v, t) = *h.release.as_ref().ok()?;
                let (vp, tp) = h.pull_in?;
                Some((v, t, vp, tp))
            })?;
            let top = v_max.get().max(v_pull);
            let opts = acc.get();
            d.model.with(|m| {
                let rows = m.as_ref().ok()?.hysteresis_sweep(v_rel, top, 48, &opts)?;
                let mut pts: Vec<(f64, f64)> = rows
                    .iter()
                    .filter(|(_, dir, _)| *dir == Direction::Down)
                    .filter_map(|(v, _, st)| st.as_ref().map(|s| (*v, s.theta_rad)))
                    .filter(|&(_, t)| t > t_pull)
                    .map(|(v, t)| (v, t.to_degrees()))
                    .collect();
                pts.push((v_rel, t_rel.to_degrees()));
                crate::numerics::order::sort_by(&mut pts, |a, b| a.0.total_cmp(&b.0));
                Some(pts)
            })
        });
        let view = ThetaVView {
            d,
            ghosts,
            pinned,
            tools,
            zoom_link,
            zoomed,
            whole,
            bounds,
            window,
            marker,
            upper,
        };
        provide_context(view);
        provide_context(super::export::ThetaVDrawing(StoredValue::new_local(
            Box::new(
                move |area: &DrawingArea<crate::plot::record::Recorder, Shift>, sc| {
                    view.draw(area, sc)
                },
            ),
        )));
    }

    /// Sets the user's window (None: automatic), kept within the data and
    /// to what a link can carry (a shared link always reads back).
    pub fn set_zoom(&self, w: Option<Window>) {
        let axes = self.d.axes.get_untracked();
        let w = w.map(|w| match self.bounds.get_untracked() {
            Some(b) => w.kept_in(axes, &b),
            None => w,
        });
        let z = w.map(|w| [w.v.0, w.v.1, w.theta.0, w.theta.1]);
        if z.as_ref().is_none_or(share::zoom_ok) {
            self.zoom_link.set(z);
        }
    }

    /// Zooms by `factor` (< 1 in) about `at` (fractions of the plot, x from
    /// the left, y from the bottom: the pointer), or, without one, about
    /// the state if it is in view (else the end of the branch, else the
    /// middle), so "+" keeps the state and its curve in the window.
    pub fn zoom_by(&self, factor: f64, at: Option<(f64, f64)>) {
        let axes = self.d.axes.get_untracked();
        let Some(w) = self.window.get_untracked() else {
            return;
        };
        let at = at.unwrap_or_else(|| {
            let state = self.marker.get_untracked().and_then(|(v, t)| Some((v, t?)));
            let end = self
                .d
                .curve
                .with_untracked(|c| c.as_ref().and_then(|c| c.value.end));
            state
                .and_then(|p| w.fraction_of(axes, p))
                .or_else(|| end.and_then(|p| w.fraction_of(axes, p)))
                .unwrap_or((0.5, 0.5))
        });
        self.set_zoom(Some(w.zoomed(axes, factor, at)));
    }

    /// Draws the chart as the page shows it, at `sc`: the canvas layer
    /// (curve, ghost, pinned design), the limits (shade, line and label
    /// past breakdown, the jumps and the snapped branch), the σ band and
    /// the targets, and the marker, in the page's window. False if there
    /// is nothing to draw.
    pub fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, sc: Scale) -> bool {
        let axes = self.d.axes.get_untracked();
        let Some(w) = self.window.get_untracked() else {
            return false;
        };
        let Some((v, theta)) = self.marker.get_untracked() else {
            return false;
        };
        let size = area.dim_in_pixel();
        self.d.curve.with_untracked(|c| {
            let Some(c) = c else { return false };
            let c = &c.value;
            self.ghosts.theta_v.with_untracked(|g| {
                self.pinned.theta_v.with_untracked(|a| {
                    let extras = Extras {
                        ghost: g.as_ref(),
                        pinned: a.as_ref(),
                    };
                    let _ = plot::theta_v::draw_base(area, c, axes, &w, extras, sc);
                });
            });
            let marks = self
                .d
                .limits
                .with_untracked(|l| l.as_ref().map(LimitMarks::of));
            if let Some(m) = marks {
                if let Some(px) = limits_px(&m, axes, &w, size, sc) {
                    let upper = self
                        .upper
                        .with_untracked(|u| u.as_ref().map(|u| polyline_px(u, axes, &w, size, sc)))
                        .flatten();
                    let _ = plot::limits::draw(area, &m, &px, upper.as_ref(), axes, sc);
                }
            }
            let band = self
                .tools
                .band
                .with_untracked(|b| b.as_ref().map(|b| b.value.clone()));
            let targets = [
                (self.tools.theta_inverse, "target θ:"),
                (self.tools.tip_inverse, "target tip:"),
            ]
            .map(|(r, what)| {
                r.with_untracked(|r| {
                    let r = r.as_ref()?;
                    if r.refusal.is_some() {
                        return None;
                    }
                    Some(((r.v_kv?, r.theta_rad?.to_degrees()), what))
                })
            });
            let _ = plot::tools_overlay::draw(area, band.as_deref(), &targets, axes, &w, sc);
            let _ = plot::theta_v::draw_marker(area, c, axes, &w, sc, v, theta);
            true
        })
    }
}
