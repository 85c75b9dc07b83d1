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
use crate::model::params::{fmt_num, spec, ParamError, ParamSpec, Params};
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

// ---------------------------------------------------------------------
// The map around a design: its ranges, where a point lies on it, the
// resolution a clicked value is rounded to. The page draws what these
// say; they are here so that native tests hold them (tests/map_view.rs).

/// `x` rounded to `digits` significant figures, as the shortest decimal
/// (0.1667 → 0.167, not 0.16700000000000001).
pub fn round_sig(x: f64, digits: usize) -> f64 {
    if !x.is_finite() || x == 0.0 {
        return x;
    }
    format!("{:.*e}", digits.max(1) - 1, x).parse().unwrap_or(x)
}

/// `x` rounded to a multiple of the power of ten `q` (q = 10^k), as the
/// shortest decimal.
fn round_to(x: f64, q: f64) -> f64 {
    let k = q.log10().round() as i32;
    if k >= 0 {
        (x / q).round() * q
    } else {
        format!("{:.*}", (-k) as usize, x).parse().unwrap_or(x)
    }
}

/// The range a map opens with for `sp` at the design's `value`: ÷3 to ×3
/// of it, within the key's valid range, the ends on the slider's step
/// (0.5 mm → 0.167…1.5 mm), or to 3 significant figures where the step
/// is too coarse for a small value. It always contains `value` when
/// `value` is valid, so a map opened around a design shows it.
pub fn range_around(sp: &ParamSpec, value: f64) -> (f64, f64) {
    let ok = |x: f64| sp.check(x).is_ok();
    if !(value > 0.0 && ok(value)) {
        // No positive value to scale (or an invalid one): the slider's range.
        let lo = if sp.min_exclusive {
            sp.slider_min.max(sp.step)
        } else {
            sp.slider_min.max(sp.min)
        };
        return (lo, sp.slider_max.max(lo + sp.step));
    }
    let lo = (value / 3.0).max(sp.min);
    let hi = (value * 3.0).min(sp.max);
    let contains = |(a, b): (f64, f64)| ok(a) && ok(b) && a <= value && value <= b && a < b;
    let on_step = (round_to_step(lo, sp.step), round_to_step(hi, sp.step));
    if contains(on_step) {
        return on_step;
    }
    let sig3 = (round_sig(lo, 3), round_sig(hi, 3));
    if contains(sig3) {
        return sig3;
    }
    if contains((lo, hi)) {
        return (lo, hi);
    }
    // A value at the very bottom (or top) of the valid range.
    let lo = if ok(lo) { lo } else { value };
    let hi = if ok(hi) && hi > lo {
        hi
    } else {
        (lo * 3.0).min(sp.max)
    };
    (lo, hi)
}

/// `x` on the grid of `step` (a slider's), as the shortest decimal.
fn round_to_step(x: f64, step: f64) -> f64 {
    if !(step > 0.0) {
        return x;
    }
    let q = 10f64.powf(step.log10().floor());
    if (step / q - 1.0).abs() < 1e-9 {
        round_to(x, q)
    } else {
        (x / step).round() * step
    }
}

/// Where a value lies against one axis of the map.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Below,
    On,
    Above,
}

impl Side {
    /// −1, 0 or +1: the way an arrow to the point points.
    pub fn sign(self) -> i32 {
        match self {
            Side::Below => -1,
            Side::On => 0,
            Side::Above => 1,
        }
    }
}

/// Where a point (x, y) lies against the map: on it, or off it and which
/// way.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Place {
    pub x: Side,
    pub y: Side,
}

impl Place {
    pub fn on_map(self) -> bool {
        self.x == Side::On && self.y == Side::On
    }
}

impl Axis {
    /// An axis over `range` with `n` values (the page's selection).
    pub fn over(spec: &'static ParamSpec, (from, to): (f64, f64), n: usize) -> Axis {
        Axis { spec, from, to, n }
    }

    /// The spacing of the grid (0 for one value).
    pub fn spacing(&self) -> f64 {
        if self.n <= 1 {
            0.0
        } else {
            (self.to - self.from) / (self.n - 1) as f64
        }
    }

    /// What the map covers along this axis: the grid plus half a cell each
    /// side (each cell is drawn centred on its value), as the chart plots it.
    pub fn extent(&self) -> (f64, f64) {
        let h = if self.n <= 1 {
            (self.to - self.from)
                .abs()
                .max(self.from.abs() * 0.1)
                .max(1e-9)
                * 0.5
        } else {
            0.5 * self.spacing()
        };
        (self.from - h, self.to + h)
    }

    /// Where `v` lies: below, on or above what the map covers.
    pub fn side(&self, v: f64) -> Side {
        let (a, b) = self.extent();
        if v < a {
            Side::Below
        } else if v > b {
            Side::Above
        } else {
            Side::On
        }
    }

    /// `v` rounded to the map's resolution: to a power of ten no coarser
    /// than a fifth of the grid spacing (a 100-cell map over 0.167…1.5 mm,
    /// spacing 0.0135 mm, rounds to 0.001 mm), so the rounded value stays
    /// within a tenth of a cell of `v`. The shortest decimal of it, kept
    /// in the key's valid range (else `v` itself).
    pub fn round(&self, v: f64) -> f64 {
        let d = self.spacing().abs();
        if !(d > 0.0 && v.is_finite()) {
            return v;
        }
        let q = 10f64.powf((d / 5.0).log10().floor());
        let r = round_to(v, q);
        if self.spec.check(r).is_ok() {
            r
        } else {
            v
        }
    }
}

/// Where (x, y) lies against the map of axes `ax`, `ay`.
pub fn place(ax: &Axis, ay: &Axis, (x, y): (f64, f64)) -> Place {
    Place {
        x: ax.side(x),
        y: ay.side(y),
    }
}

/// In words, where a point off the map is ("h_a0 = 0.05 mm is below the
/// map's 0.167–1.5 mm"); None when it is on the map. `what` names the
/// point ("This design", "The optimum").
pub fn off_map_note(ax: &Axis, ay: &Axis, (x, y): (f64, f64), what: &str) -> Option<String> {
    let mut parts = Vec::new();
    for (a, v) in [(ax, x), (ay, y)] {
        let side = match a.side(v) {
            Side::On => continue,
            Side::Below => "below",
            Side::Above => "above",
        };
        let unit = if a.spec.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", a.spec.unit)
        };
        parts.push(format!(
            "{} = {}{unit} is {side} the map's {}–{}{unit}",
            a.spec.key,
            fmt_num(round_sig(v, 4)),
            fmt_num(a.from),
            fmt_num(a.to),
        ));
    }
    if parts.is_empty() {
        return None;
    }
    Some(format!(
        "{what} is off the map: {} (the arrow at the edge points to it).",
        parts.join(", and ")
    ))
}
