//! Design maps: one output over a grid of two
//! parameters, each cell a single solve of the design with those two
//! values, exactly what `dea solve` computes for it.
//!
//! Outputs ([`MapOut`]):
//! - `theta_deg`: θ of [`Model::solve`](crate::model::Model::solve) at the design's V, in its scene;
//! - `field_over_breakdown`: the `breakdown` check of that state
//!   ([`State::check`](crate::analysis::State::check)), the scene with `breakdown` added;
//! - `limit_kV`: [`Limits::limit`](crate::analysis::Limits::limit) of [`Model::limit_only`](crate::model::Model::limit_only) (no hysteresis
//!   loop: the limit does not need it), the scene with
//!   `breakdown` and `stability` added (as the `limits` scene has them:
//!   `stability` makes the march look for narrow fold pairs, so pull-in is
//!   the one `dea solve 'scene=limits&…'` reports).
//!
//! A cell depends on nothing but its two values (no continuation from a
//! neighbour), so cells computed on any number of threads equal single
//! solves bit for bit (tests/map.rs).

use crate::analysis::equilibrium::Solution;
use crate::model::effects::Effect;
use crate::model::params::{spec, ParamError, ParamSpec, Params};
use crate::model::scene::Scene;
use crate::numerics::solver;

/// What a map shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MapOut {
    ThetaDeg,
    LimitKv,
    FieldOverBreakdown,
}

impl MapOut {
    pub const ALL: [MapOut; 3] = [
        MapOut::ThetaDeg,
        MapOut::LimitKv,
        MapOut::FieldOverBreakdown,
    ];

    /// The CSV column / `--out` spelling.
    pub fn key(self) -> &'static str {
        match self {
            MapOut::ThetaDeg => "theta_deg",
            MapOut::LimitKv => "limit_kV",
            MapOut::FieldOverBreakdown => "field_over_breakdown",
        }
    }

    pub fn parse(s: &str) -> Option<MapOut> {
        MapOut::ALL.into_iter().find(|o| o.key() == s)
    }

    /// The scene a cell is solved in: the design's, plus what this output
    /// needs.
    pub fn scene(self, base: Scene) -> Scene {
        let mut s = base;
        match self {
            MapOut::ThetaDeg => {}
            MapOut::FieldOverBreakdown => s.set(Effect::Breakdown, true),
            MapOut::LimitKv => {
                s.set(Effect::Breakdown, true);
                s.set(Effect::Stability, true);
            }
        }
        s
    }
}

/// One axis: a parameter over `n` values from `from` to `to`, both ends
/// included.
#[derive(Clone, Copy, Debug)]
pub struct Axis {
    pub spec: &'static ParamSpec,
    pub from: f64,
    pub to: f64,
    pub n: usize,
}

/// Most values along one axis (a 1000 × 1000 map is a million solves).
pub const MAX_N: usize = 1000;

impl Axis {
    /// Parses `KEY:FROM:TO:N`; errors name the part at fault.
    pub fn parse(text: &str) -> Result<Axis, String> {
        let parts: Vec<&str> = text.split(':').map(str::trim).collect();
        let [key, from, to, n] = parts[..] else {
            return Err(format!("`{text}`: expected KEY:FROM:TO:N"));
        };
        let spec = spec(key)
            .ok_or_else(|| format!("`{key}` is not a numeric parameter (see `dea params`)"))?;
        let num = |s: &str, what: &str| {
            s.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("`{text}`: {what} = `{s}` is not a number"))
        };
        let (from, to) = (num(from, "FROM")?, num(to, "TO")?);
        let n = n
            .parse::<usize>()
            .ok()
            .filter(|n| (1..=MAX_N).contains(n))
            .ok_or_else(|| {
                format!("`{text}`: N = `{n}` must be a whole number ≥ 1 and ≤ {MAX_N}")
            })?;
        Ok(Axis { spec, from, to, n })
    }

    /// Value `i` (0-based): `from` + (`to` − `from`)·i/(n − 1), the same
    /// formula as a sweep's voltages; the last is `to` exactly.
    pub fn value(&self, i: usize) -> f64 {
        if self.n == 1 {
            self.from
        } else if i + 1 == self.n {
            self.to
        } else {
            self.from + (self.to - self.from) * (i as f64 / (self.n - 1) as f64)
        }
    }
}

/// How a cell ended.
#[derive(Clone, Debug, PartialEq)]
pub enum CellStatus {
    Ok,
    /// V is past the end of the branch.
    NoEquilibrium,
    /// `limit_kV`: neither breakdown nor a fold on the branch.
    NoLimit,
    /// A value is out of range (the key and why).
    Invalid(ParamError),
}

impl CellStatus {
    /// The CSV spelling: `ok`, `no_equilibrium`, `no_limit`, `invalid:KEY`.
    pub fn text(&self) -> String {
        match self {
            CellStatus::Ok => "ok".into(),
            CellStatus::NoEquilibrium => "no_equilibrium".into(),
            CellStatus::NoLimit => "no_limit".into(),
            CellStatus::Invalid(e) => format!("invalid:{}", e.key),
        }
    }
}

/// One cell: the two values, the output (None unless ok) and the status.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    pub x: f64,
    pub y: f64,
    pub value: Option<f64>,
    pub status: CellStatus,
}

/// The design `base` with `kx = x`, `ky = y`, solved once in `scene`
/// (already [`MapOut::scene`]) for `out`. This is the whole of a cell.
pub fn cell(
    base: &Params,
    scene: Scene,
    out: MapOut,
    (kx, x): (&str, f64),
    (ky, y): (&str, f64),
    opts: &solver::Options,
) -> Cell {
    let done = |value, status| Cell {
        x,
        y,
        value,
        status,
    };
    let mut p = *base;
    if let Err(e) = p.set(kx, x).and_then(|_| p.set(ky, y)) {
        return done(None, CellStatus::Invalid(e));
    }
    let model = match p.model(scene) {
        Ok(m) => m,
        Err(e) => return done(None, CellStatus::Invalid(e)),
    };
    match out {
        // Only the limit: the hysteresis loop is not computed.
        MapOut::LimitKv => match model.limit_only(opts).limit() {
            Some((v, _)) => done(Some(v), CellStatus::Ok),
            None => done(None, CellStatus::NoLimit),
        },
        MapOut::ThetaDeg | MapOut::FieldOverBreakdown => match model.solve(p.v_kv, opts) {
            Solution::Ok(s) => {
                let v = match out {
                    MapOut::ThetaDeg => s.theta_deg,
                    _ => {
                        s.check(Effect::Breakdown)
                            .expect("the scene has breakdown")
                            .value
                    }
                };
                done(Some(v), CellStatus::Ok)
            }
            Solution::NoEquilibrium { .. } => done(None, CellStatus::NoEquilibrium),
        },
    }
}

/// Row `j` of the map (y = `ay.value(j)`, x over `ax`).
pub fn row(
    base: &Params,
    scene: Scene,
    out: MapOut,
    ax: &Axis,
    ay: &Axis,
    j: usize,
    opts: &solver::Options,
) -> Vec<Cell> {
    let scene = out.scene(scene);
    let y = ay.value(j);
    (0..ax.n)
        .map(|i| {
            cell(
                base,
                scene,
                out,
                (ax.spec.key, ax.value(i)),
                (ay.spec.key, y),
                opts,
            )
        })
        .collect()
}

/// The whole map, row-major (y outer, x inner), on one thread.
pub fn map(
    base: &Params,
    scene: Scene,
    out: MapOut,
    ax: &Axis,
    ay: &Axis,
    opts: &solver::Options,
) -> Vec<Cell> {
    (0..ay.n)
        .flat_map(|j| row(base, scene, out, ax, ay, j, opts))
        .collect()
}
