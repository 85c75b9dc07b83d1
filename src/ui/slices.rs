//! When the page's time slices run: long computations on the main
//! thread (the design tools must not freeze the page) are run by
//! [`super::job`] in slices of at most [`CHUNK_MS`], each in a task of its
//! own ([`next_slice`]), cut to end before the next frame
//! ([`slice_budget`]).
//!
//! **Slices keep out of the frames, and out of the way.** A slice still
//! running when the next frame is due holds that frame back: a V drag
//! while a map computed had an input → painted p95 of 43 ms, against the
//! web designer's 33 ms. So while sliced work runs, the page notes when
//! each frame begins (an animation-frame callback), and a slice is cut to
//! end before the next one ([`crate::frames`]); with too little time
//! left, the next slice waits until that frame is painted
//! ([`next_slice`]). Slices are posted at background priority
//! (`scheduler.postTask`, or a message channel where it is missing), so
//! an input's task or anything else the page queued runs first; from
//! `setTimeout` they queued ahead of it.

use std::cell::Cell;

use leptos::prelude::request_animation_frame;
use wasm_bindgen::prelude::*;

use super::state::now_ms;
use crate::frames::{Frames, MIN_SLICE_MS};

pub use crate::frames::CHUNK_MS;

thread_local! {
    static FRAMES: Cell<Frames> = const { Cell::new(Frames::NONE) };
}

/// The frame watch stops this long after the last slice asked, ms.
const WATCH_FOR_MS: f64 = 100.0;

/// How long a slice starting now may run, ms ([`Frames::budget_ms`]).
fn budget_ms() -> f64 {
    let now = now_ms();
    FRAMES.with(|c| c.get().budget_ms(now))
}

/// How long the slice starting now may run, ms, at most `cap`; None when
/// a frame came due since it was queued (queue it again with
/// [`next_slice`]: it then runs after that frame).
pub fn slice_budget(cap: f64) -> Option<f64> {
    let b = budget_ms().min(cap);
    (b >= MIN_SLICE_MS).then_some(b)
}

/// Keeps frame times while sliced work runs.
fn watch_frames() {
    let now = now_ms();
    let start = FRAMES.with(|c| {
        let mut f = c.get();
        f.used_ms = now;
        let start = !f.watching;
        f.watching = true;
        c.set(f);
        start
    });
    if start {
        request_animation_frame(tick);
    }
}

fn tick() {
    let t = now_ms();
    let more = FRAMES.with(|c| {
        let mut f = c.get();
        f.began(t);
        let more = t - f.used_ms < WATCH_FOR_MS;
        f.watching = more;
        c.set(f);
        more
    });
    if more {
        request_animation_frame(tick);
    }
}

#[wasm_bindgen(inline_js = r#"
const ch = new MessageChannel();
const queue = [];
ch.port1.onmessage = () => { const f = queue.shift(); if (f) f(); };
export function dea_post_task(f) {
  if (globalThis.scheduler && scheduler.postTask) scheduler.postTask(f, { priority: 'background' });
  else { queue.push(f); ch.port2.postMessage(0); }
}
"#)]
extern "C" {
    /// Runs `f` (a function, called once) in a task of its own, at
    /// background priority.
    fn dea_post_task(f: &JsValue);
}

/// Runs `f` in a task of its own: as soon as nothing else is waiting
/// when a useful slice fits before the next frame, else after that frame
/// is painted.
pub fn next_slice(f: impl FnOnce() + 'static) {
    watch_frames();
    if budget_ms() >= MIN_SLICE_MS {
        dea_post_task(&Closure::once_into_js(f));
    } else {
        request_animation_frame(move || dea_post_task(&Closure::once_into_js(f)));
    }
}

/// Slice durations seen, as a histogram of 0.5 ms bins (the last bin
/// holds everything from 63.5 ms up), for a percentile that one
/// preempted slice on a loaded machine does not decide.
#[derive(Clone, Debug, PartialEq)]
pub struct ChunkStats {
    bins: [u32; 128],
    pub count: u32,
    pub longest_ms: f64,
}

impl Default for ChunkStats {
    fn default() -> Self {
        ChunkStats {
            bins: [0; 128],
            count: 0,
            longest_ms: 0.0,
        }
    }
}

impl ChunkStats {
    const BIN_MS: f64 = 0.5;

    pub fn add(&mut self, ms: f64) {
        let i = ((ms / Self::BIN_MS).max(0.0) as usize).min(self.bins.len() - 1);
        self.bins[i] += 1;
        self.count += 1;
        self.longest_ms = self.longest_ms.max(ms);
    }

    /// The 95th percentile, ms (the upper edge of its bin; 0 with none).
    pub fn p95_ms(&self) -> f64 {
        let want = (0.95 * f64::from(self.count)).ceil() as u32;
        let mut seen = 0;
        for (i, &n) in self.bins.iter().enumerate() {
            seen += n;
            if n > 0 && seen >= want {
                return ((i + 1) as f64 * Self::BIN_MS).min(self.longest_ms);
            }
        }
        0.0
    }
}
