//! Long computations on the main thread in time slices (the
//! design tools must not freeze the page). A job is a resumable stepper
//! ([`crate::design::fit::Fitter`], [`crate::design::optimize::Optimizer`])
//! whose single step is a small, bounded piece of work; [`drive`] runs
//! steps for at most [`CHUNK_MS`] per task and then yields, so an input
//! waits for at most one slice plus one step. The map's engine
//! ([`super::map`]) is paced the same way.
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

use std::cell::{Cell, RefCell};
use std::rc::Rc;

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

/// What one slice did, ms.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Slice {
    /// The slice's whole duration (its steps and the timing around them).
    pub chunk_ms: f64,
    /// Its longest single step.
    pub longest_step_ms: f64,
    /// The job's work so far: every slice's duration added up.
    pub work_ms: f64,
    /// Slices so far.
    pub slices: u32,
    /// The 95th percentile of the job's slices so far.
    pub chunk_p95_ms: f64,
    /// Steps so far, and those that took over [`SLOW_STEP_MS`] (a step's
    /// own work is ~0.1 ms: a slow one was interrupted, by the garbage
    /// collector or another process).
    pub steps: u64,
    pub slow_steps: u32,
}

/// A step longer than this, ms, is counted as slow ([`Slice::slow_steps`]).
pub const SLOW_STEP_MS: f64 = 1.0;

type OnSlice<S> = Box<dyn FnMut(&S, Slice)>;
type Done<S> = Box<dyn FnOnce(S, Slice)>;

struct Drive<S> {
    job: S,
    step: fn(&mut S) -> bool,
    alive: Box<dyn Fn() -> bool>,
    on_slice: OnSlice<S>,
    done: Option<Done<S>>,
    total: Slice,
    chunks: ChunkStats,
}

/// Runs `step` on `job` in slices of at most [`CHUNK_MS`], one task each
/// ([`next_slice`]), until it returns false; then `done(job, totals)` (totals:
/// the longest chunk and the longest step of the job, its work and slices). Before
/// each slice `alive()` is asked: false drops the job (a newer input
/// replaced it). After each slice `on_slice(job, slice)` may show
/// progress (outside the slice's timing). The first slice runs in a task
/// of its own too, so the caller's task (a click) ends at once.
pub fn drive<S: 'static>(
    job: S,
    step: fn(&mut S) -> bool,
    alive: impl Fn() -> bool + 'static,
    on_slice: impl FnMut(&S, Slice) + 'static,
    done: impl FnOnce(S, Slice) + 'static,
) {
    let d = Rc::new(RefCell::new(Some(Drive {
        job,
        step,
        alive: Box::new(alive),
        on_slice: Box::new(on_slice),
        done: Some(Box::new(done)),
        total: Slice::default(),
        chunks: ChunkStats::default(),
    })));
    schedule(d);
}

fn schedule<S: 'static>(d: Rc<RefCell<Option<Drive<S>>>>) {
    next_slice(move || slice(d));
}

fn slice<S: 'static>(d: Rc<RefCell<Option<Drive<S>>>>) {
    let Some(mut dr) = d.borrow_mut().take() else {
        return;
    };
    if !(dr.alive)() {
        return;
    }
    let Some(budget) = slice_budget(CHUNK_MS) else {
        *d.borrow_mut() = Some(dr);
        schedule(d);
        return;
    };
    let t0 = now_ms();
    let mut longest = 0.0f64;
    let mut more = true;
    while more {
        let s0 = now_ms();
        more = (dr.step)(&mut dr.job);
        let s1 = now_ms();
        longest = longest.max(s1 - s0);
        dr.total.steps += 1;
        if s1 - s0 > SLOW_STEP_MS {
            dr.total.slow_steps += 1;
        }
        if s1 - t0 >= budget {
            break;
        }
    }
    let chunk = now_ms() - t0;
    dr.total.chunk_ms = dr.total.chunk_ms.max(chunk);
    dr.total.longest_step_ms = dr.total.longest_step_ms.max(longest);
    dr.total.work_ms += chunk;
    dr.total.slices += 1;
    dr.chunks.add(chunk);
    dr.total.chunk_p95_ms = dr.chunks.p95_ms();
    let this = Slice {
        chunk_ms: chunk,
        longest_step_ms: longest,
        work_ms: dr.total.work_ms,
        slices: dr.total.slices,
        chunk_p95_ms: dr.total.chunk_p95_ms,
        steps: dr.total.steps,
        slow_steps: dr.total.slow_steps,
    };
    (dr.on_slice)(&dr.job, this);
    if more {
        *d.borrow_mut() = Some(dr);
        schedule(d);
    } else if let Some(done) = dr.done.take() {
        let total = dr.total;
        done(dr.job, total);
    }
}
