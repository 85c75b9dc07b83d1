//! The one runner of the page's long computations: a job is a
//! resumable stepper whose single step is a small, bounded piece of work
//! ([`crate::design::fit::Fitter`], [`crate::design::optimize::Optimizer`],
//! the dynamics' integrators, the design map's and the accuracy panel's
//! engines); [`drive`] runs steps for at most [`CHUNK_MS`] per task, cut
//! to end before the next frame ([`super::slices`]), and then yields, so
//! an input waits for at most one slice plus one step.
//!
//! Two kinds of job run on it: a **one-shot** job ([`drive`]: a fit, an
//! optimisation), which a newer start cancels (its `alive` turns false)
//! and which ends with its result; and a **panel job** ([`PanelJob`]: the
//! design map, the accuracy measurements), an engine that lives as long
//! as its panel, takes new inputs while it runs, runs only while the
//! panel is open and is started again ([`PanelJob::run`]) when new inputs
//! give it work.

use std::cell::{Cell, RefCell};
use std::rc::Rc;

use leptos::html::Details;
use leptos::prelude::*;

use super::slices::{next_slice, slice_budget, ChunkStats, CHUNK_MS};
use super::state::now_ms;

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
    /// Whether this slice finished the job (its `done` follows).
    pub done: bool,
}

/// A step longer than this, ms, is counted as slow ([`Slice::slow_steps`]).
pub const SLOW_STEP_MS: f64 = 1.0;

type OnSlice<S> = Box<dyn FnMut(&S, Slice)>;
type Done<S> = Box<dyn FnOnce(S, Slice)>;

struct Drive<S> {
    job: S,
    /// Longest slice, ms.
    cap_ms: f64,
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
    drive_capped(CHUNK_MS, job, step, alive, on_slice, done);
}

/// [`drive`] in slices of at most `cap_ms` (ms, below [`CHUNK_MS`]: a
/// panel whose steps are timed measurements keeps its slices shorter).
pub fn drive_capped<S: 'static>(
    cap_ms: f64,
    job: S,
    step: fn(&mut S) -> bool,
    alive: impl Fn() -> bool + 'static,
    on_slice: impl FnMut(&S, Slice) + 'static,
    done: impl FnOnce(S, Slice) + 'static,
) {
    let d = Rc::new(RefCell::new(Some(Drive {
        job,
        cap_ms,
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
    let Some(budget) = slice_budget(dr.cap_ms) else {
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
        done: !more,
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

/// A panel's engine: one bounded piece of work a step.
pub trait Stepper {
    /// Does one piece of work; false when there is nothing left to do
    /// (until new inputs).
    fn step(&mut self) -> bool;
}

/// Whether the `<details>` panel is open.
pub fn is_open(details: NodeRef<Details>) -> bool {
    details.get_untracked().is_some_and(|d| d.open())
}

/// What a panel job does around its slices.
pub struct Hooks {
    /// Longest slice, ms ([`drive_capped`]).
    pub cap_ms: f64,
    /// Whether the job may run (its panel is open), asked before each
    /// slice.
    pub open: Box<dyn Fn() -> bool>,
    /// A slice found the panel closed: the job stops until run again.
    pub paused: Box<dyn Fn()>,
    /// After each slice (the engine is not borrowed).
    pub on_slice: Box<dyn Fn(Slice)>,
}

/// An engine run in slices while its panel is open, shared with the
/// panel (which sets its inputs and reads its results between slices).
pub struct PanelJob<E> {
    pub engine: Rc<RefCell<E>>,
    running: Rc<Cell<bool>>,
    hooks: Rc<Hooks>,
}

impl<E> Clone for PanelJob<E> {
    fn clone(&self) -> Self {
        PanelJob {
            engine: self.engine.clone(),
            running: self.running.clone(),
            hooks: self.hooks.clone(),
        }
    }
}

fn step_shared<E: Stepper>(e: &mut Rc<RefCell<E>>) -> bool {
    e.borrow_mut().step()
}

impl<E: Stepper + 'static> PanelJob<E> {
    pub fn new(engine: Rc<RefCell<E>>, hooks: Hooks) -> Self {
        PanelJob {
            engine,
            running: Rc::new(Cell::new(false)),
            hooks: Rc::new(hooks),
        }
    }

    /// The job of a panel that is a `<details>` element: it runs while
    /// `details` is open, in slices of at most `cap_ms`, and sets `state`
    /// to "paused" when a slice finds it closed.
    pub fn while_open(
        engine: Rc<RefCell<E>>,
        details: NodeRef<Details>,
        state: RwSignal<&'static str>,
        cap_ms: f64,
        on_slice: impl Fn(Slice) + 'static,
    ) -> Self {
        PanelJob::new(
            engine,
            Hooks {
                cap_ms,
                open: Box::new(move || is_open(details)),
                paused: Box::new(move || state.set("paused")),
                on_slice: Box::new(on_slice),
            },
        )
    }

    /// Runs the engine in slices until it has nothing to do or the panel
    /// is closed; nothing if it is running already (it then takes the new
    /// inputs at its next step).
    pub fn run(&self) {
        if self.running.replace(true) {
            return;
        }
        let (running, hooks) = (self.running.clone(), self.hooks.clone());
        let alive = move || {
            let open = (hooks.open)();
            if !open {
                running.set(false);
                (hooks.paused)();
            }
            open
        };
        let hooks = self.hooks.clone();
        let running = self.running.clone();
        drive_capped(
            self.hooks.cap_ms,
            self.engine.clone(),
            step_shared::<E>,
            alive,
            move |_, s| (hooks.on_slice)(s),
            move |_, _| running.set(false),
        );
    }
}
