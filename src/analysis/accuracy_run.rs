//! The accuracy panel's measurements, run a step at a time: every method
//! × tolerance of [`TOLS`] against the double-double reference, the
//! reference itself, the current setting, and the θ–V sweep and the
//! energy chart at each candidate resolution ([`NPTS_CANDIDATES`],
//! [`NTH_CANDIDATES`]), each error computed once ([`super::accuracy`])
//! and each time the median of [`ROUNDS`] batches of repeats of at least
//! [`BATCH_MS`].
//!
//! The clock is the caller's (the page's `performance.now()`; a fake one
//! in tests), and so are the charts whose cost is timed ([`ChartCost`]):
//! the engine knows their errors, the page how they are computed for
//! drawing. [`Measurements::step`] does one bounded piece of work (one
//! untimed computation or one timed batch), so the page can run it in
//! slices and give it new inputs between them; measurements the new
//! inputs do not change are kept.

use super::accuracy::{options, CurveError, Row, TOLS};
use super::reference::Reference;
use crate::model::Model;
use crate::numerics::solver::{Method, Options};

/// A clock, ms.
pub type Clock<'a> = &'a mut dyn FnMut() -> f64;

/// The charts whose cost the panel shows, computed as the page computes
/// them for drawing.
pub trait ChartCost {
    /// The θ–V sweep of `n` points up to `v_max` kV.
    fn sweep(&self, m: &Model, v_max: f64, n: usize, opts: &Options);
    /// The energy chart of `n` θ points over [0, `hi`] rad at `v` kV, with
    /// the equilibrium `eq` (rad) marked.
    fn energy(&self, m: &Model, v: f64, hi: f64, n: usize, eq: f64);
}

/// Shortest timed batch, ms (the page clock ticks in 0.1 ms).
pub const BATCH_MS: f64 = 1.0;
/// Batches per measured item (the time shown is their median).
pub const ROUNDS: usize = 9;
/// θ–V sweep resolutions measured (npts).
pub const NPTS_CANDIDATES: [usize; 9] = [11, 21, 41, 81, 161, 301, 601, 1201, 2401];
/// Energy chart resolutions measured (nth).
pub const NTH_CANDIDATES: [usize; 8] = [11, 21, 51, 101, 201, 401, 801, 1601];

/// Repeated timing of one computation: calibrated to batches of at least
/// [`BATCH_MS`], then one batch per visit.
#[derive(Clone, Debug, Default)]
pub struct Timer {
    /// Runs per batch.
    pub reps: u32,
    pub calibrated: bool,
    /// ms per run, one per batch.
    pub samples: Vec<f64>,
}

impl Timer {
    /// Times one batch of `run` on `clock` (ms).
    pub fn batch(&mut self, clock: Clock, mut run: impl FnMut()) {
        let reps = self.reps.max(1);
        let t0 = clock();
        for _ in 0..reps {
            run();
        }
        let dt = clock() - t0;
        if !self.calibrated {
            // The first long-enough batch is discarded too: it pays for
            // the browser's tier-up compilation of the hot code.
            if dt < BATCH_MS && reps < 1 << 20 {
                let grow = if dt < 0.2 {
                    8.0
                } else {
                    (1.3 * BATCH_MS / dt).ceil()
                };
                self.reps = ((f64::from(reps) * grow) as u32).min(1 << 20);
            } else {
                self.reps = reps;
                self.calibrated = true;
            }
            return;
        }
        if dt < 0.5 * BATCH_MS && reps < 1 << 20 {
            // Calibrated on a hiccup: the batch is too short for the
            // clock. Grow it, and keep nothing from this one.
            self.reps = (reps * 4).min(1 << 20);
            return;
        }
        self.samples.push(dt / f64::from(reps));
    }

    /// Median ms per run.
    pub fn median(&self) -> Option<f64> {
        if self.samples.is_empty() {
            return None;
        }
        let mut s = self.samples.clone();
        crate::numerics::order::sort_by(&mut s, f64::total_cmp);
        Some(s[s.len() / 2])
    }

    /// Samples so far (calibration counts as none).
    pub fn count(&self) -> usize {
        self.samples.len()
    }
}

/// What the measurements depend on.
#[derive(Clone, Debug, PartialEq)]
pub struct Inputs {
    pub model: Model,
    /// The design's V, kV.
    pub v_kv: f64,
    pub opts: Options,
    /// The θ–V chart's top, kV.
    pub v_max: f64,
    /// The energy chart's range and the solved θ, rad (None without an
    /// equilibrium).
    pub energy: Option<(f64, f64)>,
}

/// The method × tolerance table and the reference (per design and V).
#[derive(Clone, Debug)]
pub struct Grid {
    pub key: (Model, f64),
    /// Newton at 1e-14 (the reference's start), None without an
    /// equilibrium; None (outer) until solved.
    pub near: Option<Option<f64>>,
    /// The reference, None without one; None (outer) until solved.
    pub reference: Option<Option<Reference>>,
    pub ref_timer: Timer,
    pub rows: Vec<Row>,
    /// One per row.
    pub timers: Vec<Timer>,
}

/// The current setting (per design, V and options).
#[derive(Clone, Debug)]
pub struct Current {
    pub key: (Model, f64, Options),
    /// Index in the grid's rows, if the setting is one of them.
    pub in_grid: Option<usize>,
    pub row: Option<Row>,
    /// Its own timer when it is not in the grid.
    pub timer: Timer,
}

/// A resolution's errors and times per candidate.
#[derive(Clone, Debug)]
pub struct Resolution<K, E> {
    pub key: K,
    /// One per candidate, None until computed.
    pub errs: Vec<Option<E>>,
    pub timers: Vec<Timer>,
}

impl<K, E> Resolution<K, E> {
    fn new(key: K, n: usize) -> Self {
        Resolution {
            key,
            errs: (0..n).map(|_| None).collect(),
            timers: vec![Timer::default(); n],
        }
    }
}

pub type SweepKey = (Model, f64, Options);
pub type EnergyKey = (Model, f64, Options, Option<(f64, f64)>);

/// All measurements, and what to do next.
#[derive(Debug, Default)]
pub struct Measurements {
    pub inputs: Option<Inputs>,
    pub grid: Option<Grid>,
    pub current: Option<Current>,
    pub sweep: Option<Resolution<SweepKey, CurveError>>,
    pub energy: Option<Resolution<EnergyKey, f64>>,
    /// Timed batches run so far (the page's `data-measurements`).
    pub batches: u32,
    /// Batch sizes of the last table (a new design or V starts from them).
    prev_reps: Vec<u32>,
}

/// Which timer to visit next.
#[derive(Clone, Copy, Debug)]
enum Item {
    Row(usize),
    Reference,
    Current,
    Sweep(usize),
    Energy(usize),
}

impl Measurements {
    /// New inputs: keeps every measurement they do not change.
    pub fn set_inputs(&mut self, i: Inputs) {
        let gk = (i.model, i.v_kv);
        if self.grid.as_ref().is_none_or(|g| g.key != gk) {
            if let Some(g) = &self.grid {
                if g.timers.iter().all(|t| t.calibrated) && !g.timers.is_empty() {
                    self.prev_reps = g
                        .timers
                        .iter()
                        .map(|t| t.reps)
                        .chain([g.ref_timer.reps])
                        .collect();
                }
            }
            self.grid = Some(Grid {
                key: gk,
                near: None,
                reference: None,
                ref_timer: Timer::default(),
                rows: Vec::new(),
                timers: Vec::new(),
            });
        }
        let ck = (i.model, i.v_kv, i.opts);
        if self.current.as_ref().is_none_or(|c| c.key != ck) {
            self.current = Some(Current {
                key: ck,
                in_grid: None,
                row: None,
                timer: Timer::default(),
            });
        }
        let sk = (i.model, i.v_max, i.opts);
        if self.sweep.as_ref().is_none_or(|r| r.key != sk) {
            self.sweep = Some(Resolution::new(sk, NPTS_CANDIDATES.len()));
        }
        let ek = (i.model, i.v_kv, i.opts, i.energy);
        if self.energy.as_ref().is_none_or(|r| r.key != ek) {
            self.energy = Some(Resolution::new(ek, NTH_CANDIDATES.len()));
        }
        self.inputs = Some(i);
    }

    /// Does one unit of work (one untimed computation or one timed batch
    /// on `clock`, ms); false when everything is measured.
    pub fn step(&mut self, clock: Clock, charts: &dyn ChartCost) -> bool {
        let Some(i) = self.inputs.clone() else {
            return false;
        };
        let (Some(g), Some(cur), Some(sw), Some(en)) = (
            self.grid.as_mut(),
            self.current.as_mut(),
            self.sweep.as_mut(),
            self.energy.as_mut(),
        ) else {
            return false;
        };
        let m = &i.model;
        let v = i.v_kv;
        // Untimed first: the reference, then the table, then the setting.
        let Some(near) = g.near else {
            g.near = Some(
                m.solve(v, &options(Method::Newton, 1e-14))
                    .state()
                    .map(|s| s.theta_rad),
            );
            return true;
        };
        let Some(reference) = g.reference else {
            g.reference = Some(near.and_then(|t| m.reference(v, t)));
            return true;
        };
        if let (Some(r), true) = (reference, g.rows.is_empty()) {
            g.rows = m.accuracy_rows(v, r.theta_rad, &Method::ALL, &TOLS);
            g.timers = vec![Timer::default(); g.rows.len()];
            // Start from the last table's batch sizes (already past the
            // browser's tier-up: no calibration needed).
            if self.prev_reps.len() == g.rows.len() + 1 {
                for (t, &r) in g
                    .timers
                    .iter_mut()
                    .chain([&mut g.ref_timer])
                    .zip(&self.prev_reps)
                {
                    t.reps = r;
                    t.calibrated = true;
                }
            }
            return true;
        }
        if cur.row.is_none() {
            let o = i.opts;
            cur.in_grid = g
                .rows
                .iter()
                .position(|r| r.method == o.method && r.tol == o.tol);
            cur.row = Some(match cur.in_grid {
                Some(k) => g.rows[k],
                None => {
                    let mut r = m.accuracy_rows(
                        v,
                        reference.map_or(0.0, |r| r.theta_rad),
                        &[o.method],
                        &[o.tol],
                    )[0];
                    if reference.is_none() {
                        r.rel_error = None;
                    }
                    r
                }
            });
            return true;
        }
        // Then the timer with the fewest samples, in this order.
        let mut best: Option<(usize, Item)> = None;
        let mut consider = |n: usize, it: Item| {
            if n < ROUNDS && best.is_none_or(|(b, _)| n < b) {
                best = Some((n, it));
            }
        };
        for (k, (t, r)) in g.timers.iter().zip(&g.rows).enumerate() {
            if r.theta_rad.is_some() {
                consider(t.count(), Item::Row(k));
            }
        }
        if reference.is_some() {
            consider(g.ref_timer.count(), Item::Reference);
        }
        if cur.in_grid.is_none() && cur.row.is_some_and(|r| r.theta_rad.is_some()) {
            consider(cur.timer.count(), Item::Current);
        }
        for (k, t) in sw.timers.iter().enumerate() {
            consider(t.count(), Item::Sweep(k));
        }
        if i.energy.is_some() {
            for (k, t) in en.timers.iter().enumerate() {
                consider(t.count(), Item::Energy(k));
            }
        }
        let Some((_, item)) = best else { return false };
        match item {
            Item::Row(k) => {
                let o = options(g.rows[k].method, g.rows[k].tol);
                g.timers[k].batch(clock, || {
                    std::hint::black_box(m.solve(v, &o));
                });
            }
            Item::Reference => {
                let t = near.unwrap_or(0.0);
                g.ref_timer.batch(clock, || {
                    std::hint::black_box(m.reference(v, t));
                });
            }
            Item::Current => {
                let o = i.opts;
                cur.timer.batch(clock, || {
                    std::hint::black_box(m.solve(v, &o));
                });
            }
            Item::Sweep(k) => {
                let n = NPTS_CANDIDATES[k];
                if sw.errs[k].is_none() {
                    sw.errs[k] = Some(m.curve_error(i.v_max, n, &i.opts));
                    return true;
                }
                let o = i.opts;
                sw.timers[k].batch(clock, || charts.sweep(m, i.v_max, n, &o));
            }
            Item::Energy(k) => {
                let n = NTH_CANDIDATES[k];
                let Some((hi, eq)) = i.energy else {
                    return true;
                };
                if en.errs[k].is_none() {
                    en.errs[k] = Some(m.energy_min_error(v, hi, n, eq));
                    return true;
                }
                en.timers[k].batch(clock, || charts.energy(m, v, hi, n, eq));
            }
        }
        self.batches += 1;
        true
    }
}

#[cfg(test)]
mod tests {
    use std::cell::Cell;

    use super::*;
    use crate::model::params::TABLE2;
    use crate::model::Scene;

    /// Charts that cost `sweep_ms`·n and `energy_ms`·n on a fake clock
    /// (the time `clock` reads), and count their calls.
    struct FakeCharts<'a> {
        now: &'a Cell<f64>,
        sweep_ms: f64,
        energy_ms: f64,
        calls: Cell<u32>,
    }

    impl ChartCost for FakeCharts<'_> {
        fn sweep(&self, _: &Model, _: f64, n: usize, _: &Options) {
            self.now.set(self.now.get() + self.sweep_ms * n as f64);
            self.calls.set(self.calls.get() + 1);
        }
        fn energy(&self, _: &Model, _: f64, _: f64, n: usize, _: f64) {
            self.now.set(self.now.get() + self.energy_ms * n as f64);
            self.calls.set(self.calls.get() + 1);
        }
    }

    /// Table 2 at 5 kV, with its equilibrium for the energy chart.
    fn inputs(v_kv: f64) -> Inputs {
        let model = TABLE2.model(Scene::SI).unwrap();
        let opts = Options::default();
        let eq = model.solve(v_kv, &opts).state().map(|s| s.theta_rad);
        Inputs {
            model,
            v_kv,
            opts,
            v_max: 25.0,
            energy: eq.map(|t| (2.0 * t, t)),
        }
    }

    /// Steps until done (at most `cap` steps), on a clock that reads
    /// `now` and moves on `tick` ms at every reading.
    fn run(
        m: &mut Measurements,
        now: &Cell<f64>,
        tick: f64,
        charts: &FakeCharts,
        cap: usize,
    ) -> usize {
        let mut clock = || {
            now.set(now.get() + tick);
            now.get()
        };
        (0..cap)
            .position(|_| !m.step(&mut clock, charts))
            .expect("the measurements end")
    }

    #[test]
    fn a_timer_grows_its_batch_to_the_clock_then_takes_the_median() {
        // A run of 0.05 ms: batches of 1 (0.05 ms), 8 (0.4 ms), then
        // ⌈1.3/0.4⌉ = 4 times that, 32 runs (1.6 ms ≥ BATCH_MS): calibrated,
        // and that batch discarded (it pays for the browser's tier-up).
        let now = Cell::new(0.0);
        let mut clock = || now.get();
        let mut t = Timer::default();
        for reps in [8, 32, 32] {
            t.batch(&mut clock, || now.set(now.get() + 0.05));
            assert_eq!(t.reps, reps);
            assert_eq!(t.count(), 0);
        }
        assert!(t.calibrated);
        for k in 1..=ROUNDS {
            t.batch(&mut clock, || now.set(now.get() + 0.05));
            assert_eq!(t.count(), k);
        }
        // 32 runs of 0.05 ms a batch: 0.05 ms a run, up to rounding.
        let m = t.median().unwrap();
        assert!((m - 0.05).abs() < 1e-12, "{m}");
        // A batch cut short by a hiccup of the clock (below half of
        // BATCH_MS) grows the batch fourfold and is not kept.
        t.batch(&mut clock, || {});
        assert_eq!((t.reps, t.count()), (128, ROUNDS));
    }

    #[test]
    fn everything_is_measured_then_nothing_is_left() {
        // A clock that moves 1 ms a reading: every batch of one run is
        // ≥ BATCH_MS, so nothing is grown and each time is known exactly.
        let now = Cell::new(0.0);
        let charts = FakeCharts {
            now: &now,
            sweep_ms: 1e-3,
            energy_ms: 2e-3,
            calls: Cell::new(0),
        };
        let mut m = Measurements::default();
        m.set_inputs(inputs(5.0));
        let steps = run(&mut m, &now, 1.0, &charts, 100_000);
        let g = m.grid.as_ref().unwrap();
        assert!(
            matches!(g.reference, Some(Some(_))),
            "Table 2 at 5 kV has one"
        );
        assert_eq!(g.rows.len(), Method::ALL.len() * TOLS.len());
        for (r, t) in g.rows.iter().zip(&g.timers) {
            if r.theta_rad.is_some() {
                assert_eq!(t.count(), ROUNDS, "{r:?}");
                assert_eq!(t.median(), Some(1.0), "one reading apart");
            }
        }
        assert_eq!(g.ref_timer.count(), ROUNDS);
        let sw = m.sweep.as_ref().unwrap();
        for (k, t) in sw.timers.iter().enumerate() {
            // One tick of the clock plus the sweep's fake cost.
            let want = 1.0 + 1e-3 * NPTS_CANDIDATES[k] as f64;
            assert!((t.median().unwrap() - want).abs() < 1e-9, "npts {k}");
            assert!(sw.errs[k].is_some());
        }
        let en = m.energy.as_ref().unwrap();
        for (k, t) in en.timers.iter().enumerate() {
            let want = 1.0 + 2e-3 * NTH_CANDIDATES[k] as f64;
            assert!((t.median().unwrap() - want).abs() < 1e-9, "nth {k}");
        }
        // Every batch counted: ROUNDS kept plus one calibration a timer;
        // the charts ran once a batch.
        let own = m.current.as_ref().is_some_and(|c| c.in_grid.is_none());
        let timers = g.timers.iter().filter(|t| t.calibrated).count()
            + 1
            + usize::from(own)
            + NPTS_CANDIDATES.len()
            + NTH_CANDIDATES.len();
        assert_eq!(m.batches as usize, timers * (ROUNDS + 1));
        assert_eq!(
            charts.calls.get() as usize,
            (NPTS_CANDIDATES.len() + NTH_CANDIDATES.len()) * (ROUNDS + 1)
        );
        assert!(steps > m.batches as usize, "untimed steps come first");
        // The same inputs again: nothing to do.
        m.set_inputs(inputs(5.0));
        assert_eq!(run(&mut m, &now, 1.0, &charts, 1), 0);
    }

    #[test]
    fn a_new_voltage_keeps_what_it_does_not_change() {
        let now = Cell::new(0.0);
        let charts = FakeCharts {
            now: &now,
            sweep_ms: 0.0,
            energy_ms: 0.0,
            calls: Cell::new(0),
        };
        let mut m = Measurements::default();
        m.set_inputs(inputs(5.0));
        run(&mut m, &now, 1.0, &charts, 100_000);
        let g = m.grid.as_ref().unwrap();
        let reps: Vec<u32> = g.timers.iter().map(|t| t.reps).collect();
        // The last table's batch sizes are kept when it was complete.
        assert!(
            g.timers.iter().all(|t| t.calibrated),
            "Table 2 converges by every method"
        );
        let (calls, batches) = (charts.calls.get(), m.batches);
        m.set_inputs(inputs(6.0));
        // The sweep's times are of the θ–V curve up to v_max, which V does
        // not change: kept; the table, the setting and the energy chart
        // start again, the table from the last one's batch sizes.
        assert!(m
            .sweep
            .as_ref()
            .unwrap()
            .timers
            .iter()
            .all(|t| t.count() == ROUNDS));
        let g = m.grid.as_ref().unwrap();
        assert!(g.near.is_none() && g.rows.is_empty());
        assert!(m
            .energy
            .as_ref()
            .unwrap()
            .timers
            .iter()
            .all(|t| t.count() == 0));
        run(&mut m, &now, 1.0, &charts, 100_000);
        let g = m.grid.as_ref().unwrap();
        assert_eq!(g.timers.iter().map(|t| t.reps).collect::<Vec<_>>(), reps);
        // The new table started calibrated: ROUNDS batches a timer, no
        // discarded one (the setting's own timer and the energy chart's
        // calibrate afresh).
        let own = m.current.as_ref().is_some_and(|c| c.in_grid.is_none());
        let want = (g.timers.len() + 1) * ROUNDS
            + usize::from(own) * (ROUNDS + 1)
            + NTH_CANDIDATES.len() * (ROUNDS + 1);
        assert_eq!((m.batches - batches) as usize, want);
        // Only the energy chart ran again: ROUNDS batches a candidate,
        // with no calibration (a clock of 1 ms a reading needs none, and
        // the energy timers start afresh: one discarded batch each).
        assert_eq!(
            charts.calls.get() - calls,
            (NTH_CANDIDATES.len() * (ROUNDS + 1)) as u32
        );
    }
}
