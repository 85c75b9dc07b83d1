//! The design map computed a step at a time, for a page that runs it in
//! time slices and hands it new inputs between them: the cells first,
//! row by row (each [`cell`], so it equals `dea map` bit for bit), then
//! the boundary lines ([`BoundaryTracer`], one seed line or one curve
//! step a step). New inputs keep what they do not change: a change of V
//! alone keeps the `limit_kV` cells (they do not depend on V) and
//! restarts only the lines.
//!
//! The clock is the caller's (the page's `performance.now()`; a fake one
//! in tests): it times the cells, for the page's cells-per-second.

use super::boundary::{BoundaryTracer, MapBoundaries};
use super::map::{cell, Axis, Cell, MapOut};
use crate::model::params::{spec, Params};
use crate::model::Scene;
use crate::numerics::solver::Options;

/// A clock, ms.
pub type Clock<'a> = &'a mut dyn FnMut() -> f64;

/// One axis as chosen: a design key and its range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisRange {
    pub key: &'static str,
    pub from: f64,
    pub to: f64,
}

impl AxisRange {
    /// The map's axis of `n` values over this range.
    pub fn axis(&self, n: usize) -> Axis {
        Axis::over(spec(self.key).expect("a map key"), (self.from, self.to), n)
    }
}

/// What a map is computed from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inputs {
    /// The design (its x and y are set per cell).
    pub base: Params,
    pub scene: Scene,
    pub out: MapOut,
    pub x: AxisRange,
    pub y: AxisRange,
    /// Values per axis.
    pub n: usize,
    pub opts: Options,
}

impl Inputs {
    pub fn axes(&self) -> (Axis, Axis) {
        (self.x.axis(self.n), self.y.axis(self.n))
    }

    /// What the cells depend on: not the design's own x and y (every
    /// cell sets them), nor V for `limit_kV`.
    fn cells_key(&self) -> Inputs {
        let mut k = *self;
        for a in [&self.x, &self.y] {
            if let Some(sp) = spec(a.key) {
                sp.put(&mut k.base, a.from);
            }
        }
        if self.out == MapOut::LimitKv {
            k.base.v_kv = 0.0;
        }
        k
    }
}

/// The map being computed.
#[derive(Default)]
pub struct MapRun {
    pub inputs: Option<Inputs>,
    /// The cells so far, row by row (x within y, as `dea map` prints them).
    pub cells: Vec<Cell>,
    /// The boundary lines being traced (None once traced).
    pub tracer: Option<BoundaryTracer>,
    /// The lines of the last finished trace.
    pub bounds: MapBoundaries,
    /// Time spent on cells, ms, and cells computed in it.
    pub cells_ms: f64,
    pub cells_timed: usize,
}

impl MapRun {
    /// Cells of the whole map.
    pub fn total(&self) -> usize {
        self.inputs.map_or(0, |i| i.n * i.n)
    }

    /// New inputs: keeps the cells if they do not change them, restarts
    /// the lines if anything changed.
    pub fn set_inputs(&mut self, new: Inputs) {
        if self.inputs.map(|o| o.cells_key()) != Some(new.cells_key()) {
            self.cells.clear();
            self.cells_ms = 0.0;
            self.cells_timed = 0;
        }
        if self.inputs != Some(new) || self.tracer.is_none() {
            let (ax, ay) = new.axes();
            self.tracer = Some(BoundaryTracer::new(
                &new.base, new.scene, &ax, &ay, &new.opts,
            ));
            self.bounds = MapBoundaries::default();
        }
        self.inputs = Some(new);
    }

    /// One piece of work (a cell timed on `clock`, or a step of the
    /// lines); false when all is done.
    pub fn step(&mut self, clock: Clock) -> bool {
        let Some(inp) = self.inputs else {
            return false;
        };
        let k = self.cells.len();
        if k < self.total() {
            let (ax, ay) = inp.axes();
            let (i, j) = (k % inp.n, k / inp.n);
            let t0 = clock();
            let c = cell(
                &inp.base,
                inp.out.scene(inp.scene),
                inp.out,
                (ax.spec.key, ax.value(i)),
                (ay.spec.key, ay.value(j)),
                &inp.opts,
            );
            self.cells_ms += clock() - t0;
            self.cells_timed += 1;
            self.cells.push(c);
            return true;
        }
        if let Some(t) = &mut self.tracer {
            if t.step() {
                return true;
            }
            self.bounds = t.out.clone();
            self.tracer = None;
        }
        false
    }

    /// Whether work is left.
    pub fn busy(&self) -> bool {
        self.tracer.is_some() || self.cells.len() < self.total()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::params::TABLE2;

    fn inputs(out: MapOut, v_kv: f64, n: usize) -> Inputs {
        let mut base = TABLE2;
        base.v_kv = v_kv;
        Inputs {
            base,
            scene: Scene::SI,
            out,
            x: AxisRange {
                key: spec("h_a0").unwrap().key,
                from: 0.2,
                to: 1.0,
            },
            y: AxisRange {
                key: spec("h_p0").unwrap().key,
                from: 0.2,
                to: 1.0,
            },
            n,
            opts: Options::default(),
        }
    }

    /// Steps until done (at most `cap`), on a clock that moves 1 ms at
    /// every reading; the steps taken.
    fn run(m: &mut MapRun, cap: usize) -> usize {
        let mut now = 0.0;
        let mut clock = || {
            now += 1.0;
            now
        };
        (0..cap)
            .position(|_| !m.step(&mut clock))
            .expect("the map ends")
    }

    #[test]
    fn the_cells_are_dea_maps_then_the_lines_are_traced() {
        let inp = inputs(MapOut::ThetaDeg, 5.0, 5);
        let mut m = MapRun::default();
        m.set_inputs(inp);
        assert!(m.busy());
        let steps = run(&mut m, 100_000);
        assert!(!m.busy() && m.tracer.is_none());
        assert!(steps > 25, "25 cells, then the lines");
        let (ax, ay) = inp.axes();
        for (k, c) in m.cells.iter().enumerate() {
            let want = cell(
                &inp.base,
                inp.out.scene(inp.scene),
                inp.out,
                ("h_a0", ax.value(k % 5)),
                ("h_p0", ay.value(k / 5)),
                &inp.opts,
            );
            assert_eq!(*c, want, "cell {k}");
        }
        // One reading before and one after each cell, 1 ms apart.
        assert_eq!((m.cells_timed, m.cells_ms), (25, 25.0));
        // The same inputs again (the page hands them over on any change
        // of its signals): the cells are kept, the lines traced again.
        let bounds = m.bounds.clone();
        m.set_inputs(inp);
        run(&mut m, 100_000);
        assert_eq!((m.cells_timed, m.cells_ms), (25, 25.0));
        assert_eq!(m.bounds, bounds);
    }

    #[test]
    fn a_new_voltage_keeps_limit_cells_and_restarts_the_lines() {
        let mut m = MapRun::default();
        m.set_inputs(inputs(MapOut::LimitKv, 5.0, 4));
        run(&mut m, 100_000);
        let cells = m.cells.clone();
        let bounds = m.bounds.clone();
        // The limit does not depend on V: the cells stay, the lines (where
        // the limits equal V) are traced again.
        m.set_inputs(inputs(MapOut::LimitKv, 6.0, 4));
        assert_eq!(m.cells, cells);
        assert!(m.tracer.is_some() && m.bounds == MapBoundaries::default());
        run(&mut m, 100_000);
        assert_eq!(m.cells, cells);
        assert_ne!(m.bounds, bounds, "the lines move with V");
        // θ depends on V: a new V computes every cell again.
        m.set_inputs(inputs(MapOut::ThetaDeg, 6.0, 4));
        assert!(m.cells.is_empty() && m.busy());
        assert_eq!((m.cells_timed, m.cells_ms), (0, 0.0));
    }
}
