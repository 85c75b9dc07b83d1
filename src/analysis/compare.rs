//! The A/B comparison of two designs, each in its own scene: every input
//! in which they differ ([`differences`]) and their key outputs
//! ([`outputs`], [`output_rows`]): θ (each design at its own V), the limit
//! voltage, V_breakdown and pull-in, as A, B, Δ = B − A and Δ/|A| in %.
//! [`compare`] puts the two together with the solver's cost.
//!
//! θ comes from [`Model::solve`](crate::model::Model::solve) in each
//! design's own scene; the limits from
//! [`Model::limits`](crate::model::Model::limits) in that scene with
//! `breakdown` added (a check, not an energy: it changes no θ), so
//! V_breakdown is listed even where the scene does not show it.
//!
//! Plain data (`serde::Serialize`); the page's A/B panel draws it. A value
//! is a finite number, a text or none (no equilibrium, no fold, no
//! breakdown on the branch, or a design that does not validate): never
//! NaN. A design that does not validate is reported by name
//! ([`DesignError`]).

use std::fmt;

use serde::Serialize;

use super::Solution;
use crate::model::params::{BendLength, ParamError, CHOICES, SPECS};
use crate::model::{Effect, Params, Scene, SceneKind};
use crate::numerics::solver::Options;

/// Which of the two designs: A is the pinned one, B the live one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Which {
    A,
    B,
}

impl fmt::Display for Which {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Which::A => "A",
            Which::B => "B",
        })
    }
}

/// A design that cannot be solved: which one, and why (its first invalid
/// key).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DesignError {
    pub design: Which,
    /// The offending link key.
    pub key: String,
    /// The whole message, naming the design, e.g. "design A: h_a0 = -1: …".
    pub message: String,
}

impl DesignError {
    fn new(design: Which, e: &ParamError) -> Self {
        DesignError {
            design,
            key: e.key.clone(),
            message: format!("design {design}: {e}"),
        }
    }
}

impl fmt::Display for DesignError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for DesignError {}

/// One side of a row: a number, a text (a choice, a preset, a scene) or
/// none. Serialises as the number, the string or null.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Value {
    Num(f64),
    Text(String),
    /// No value (no equilibrium, no fold, no breakdown on the branch, or
    /// the design does not validate).
    None,
}

impl Value {
    /// A number if there is one and it is finite, else none.
    pub fn num(x: Option<f64>) -> Self {
        x.filter(|x| x.is_finite()).map_or(Value::None, Value::Num)
    }
}

/// One row of the comparison: a key, what it means, A, B and, where both
/// are numbers, Δ = B − A and Δ/|A| in %.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    /// The link key or output name.
    pub key: &'static str,
    /// What the key means, in words (the schema's label).
    pub label: &'static str,
    /// Its unit as shown ("" for none).
    pub unit: &'static str,
    pub a: Value,
    pub b: Value,
    /// B − A, where both are numbers.
    pub delta: Option<f64>,
    /// 100·(B − A)/|A|, where both are numbers, A ≠ 0 and the quotient is
    /// finite (A subnormal, e.g. a.V=1e-320, overflows it).
    pub delta_pct: Option<f64>,
}

impl Row {
    fn new(key: &'static str, label: &'static str, unit: &'static str, a: Value, b: Value) -> Self {
        let (delta, delta_pct) = match (&a, &b) {
            (Value::Num(a), Value::Num(b)) => {
                let d = b - a;
                let pct = (*a != 0.0)
                    .then(|| 100.0 * d / a.abs())
                    .filter(|p| p.is_finite());
                (Some(d), pct)
            }
            _ => (None, None),
        };
        Row {
            key,
            label,
            unit,
            a,
            b,
            delta,
            delta_pct,
        }
    }
}

/// Every parameter, choice, material, `bend_len` and scene in which A
/// (`pa`, `sa`) and B (`pb`, `sb`) differ (numbers bit for bit, so a
/// link's digits count), in the schema's order.
pub fn differences(pa: &Params, sa: Scene, pb: &Params, sb: Scene) -> Vec<Row> {
    let mut rows = Vec::new();
    if pa.material != pb.material {
        rows.push(Row::new(
            "material",
            "Material preset",
            "",
            Value::Text(pa.material().key.into()),
            Value::Text(pb.material().key.into()),
        ));
    }
    for c in CHOICES {
        if c.value(pa) != c.value(pb) {
            rows.push(Row::new(
                c.key,
                c.label,
                "",
                Value::Text(c.value(pa).into()),
                Value::Text(c.value(pb).into()),
            ));
        }
    }
    for sp in SPECS {
        let (x, y) = (sp.value(pa), sp.value(pb));
        // A key neither design uses (mu under Yeoh) is not a difference.
        if x.to_bits() != y.to_bits() && (pa.uses(sp) || pb.uses(sp)) {
            rows.push(Row::new(
                sp.key,
                sp.label,
                sp.unit,
                Value::Num(x),
                Value::Num(y),
            ));
        }
    }
    if pa.bend_len != pb.bend_len {
        rows.push(Row::new(
            "bend_len",
            BendLength::LABEL,
            "",
            Value::Text(pa.bend_len.key().into()),
            Value::Text(pb.bend_len.key().into()),
        ));
    }
    if sa != sb {
        let name = |s: &Scene| match s.kind() {
            SceneKind::Custom => format!("custom: {}", s.keys()),
            _ => s.def().key.to_string(),
        };
        rows.push(Row::new(
            "scene",
            "Scene (effects simulated)",
            "",
            Value::Text(name(&sa)),
            Value::Text(name(&sb)),
        ));
    }
    rows
}

/// The key outputs of one design, with what they cost.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Outputs {
    /// θ at the design's own V, degrees; None past the branch's end.
    pub theta_deg: Option<f64>,
    /// min(V_breakdown, V_pull-in), kV.
    #[serde(rename = "limit_kV")]
    pub limit_kv: Option<f64>,
    /// Breakdown along the branch, kV.
    #[serde(rename = "V_breakdown_kV")]
    pub breakdown_kv: Option<f64>,
    /// Pull-in (the branch's fold), kV.
    #[serde(rename = "pull_in_kV")]
    pub pull_in_kv: Option<f64>,
    /// Solver cost of the solve and the limits together.
    pub iterations: u32,
    pub evaluations: u32,
}

/// The key outputs of design `which` (`p` in `scene`): θ from
/// [`Model::solve`](crate::model::Model::solve) at `p.v_kv` in `scene`,
/// the limits from [`Model::limits`](crate::model::Model::limits) in
/// `scene` with `breakdown` added. An error names the design and its
/// first invalid key.
pub fn outputs(
    which: Which,
    p: &Params,
    scene: Scene,
    opts: &Options,
) -> Result<Outputs, DesignError> {
    let err = |e: ParamError| DesignError::new(which, &e);
    let m = p.model(scene).map_err(err)?;
    let (theta_deg, mut iterations, mut evaluations) = match m.solve(p.v_kv, opts) {
        Solution::Ok(st) => (Some(st.theta_deg), st.iterations, st.evaluations),
        Solution::NoEquilibrium {
            iterations,
            evaluations,
            ..
        } => (None, iterations, evaluations),
    };
    let mut with_b = scene;
    with_b.set(Effect::Breakdown, true);
    let lim = p.model(with_b).map_err(err)?.limits(opts);
    iterations += lim.iterations;
    evaluations += lim.evaluations;
    Ok(Outputs {
        theta_deg,
        limit_kv: lim.limit().map(|l| l.0),
        breakdown_kv: lim.breakdown.and_then(|b| b.v_kv),
        pull_in_kv: lim.pull_in().map(|p| p.0),
        iterations,
        evaluations,
    })
}

/// The output rows, in this order: `theta_deg`, `limit_kV`,
/// `V_breakdown_kV`, `pull_in_kV`. A design without outputs (None: not
/// pinned, or it does not validate) has none in every row.
pub fn output_rows(a: Option<&Outputs>, b: Option<&Outputs>) -> Vec<Row> {
    let row = |key, label, unit, f: fn(&Outputs) -> Option<f64>| {
        Row::new(
            key,
            label,
            unit,
            Value::num(a.and_then(f)),
            Value::num(b.and_then(f)),
        )
    };
    vec![
        row("theta_deg", "Bending angle, each at its own V", "°", |o| {
            o.theta_deg
        }),
        row(
            "limit_kV",
            "Limit voltage: the lower of breakdown and pull-in",
            "kV",
            |o| o.limit_kv,
        ),
        row("V_breakdown_kV", "Breakdown voltage", "kV", |o| {
            o.breakdown_kv
        }),
        row("pull_in_kV", "Pull-in voltage", "kV", |o| o.pull_in_kv),
    ]
}

/// The whole comparison of A (`pa` in `sa`) with B (`pb` in `sb`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Comparison {
    /// The inputs that differ ([`differences`]).
    pub differences: Vec<Row>,
    /// The key outputs ([`output_rows`]).
    pub outputs: Vec<Row>,
    /// A design that does not validate, A first; empty when both solve.
    pub errors: Vec<DesignError>,
    /// Solver cost of both designs' outputs.
    pub iterations: u32,
    pub evaluations: u32,
}

/// Compares A (`pa` in `sa`) with B (`pb` in `sb`): what the page's A/B
/// panel shows.
pub fn compare(pa: &Params, sa: Scene, pb: &Params, sb: Scene, opts: &Options) -> Comparison {
    let oa = outputs(Which::A, pa, sa, opts);
    let ob = outputs(Which::B, pb, sb, opts);
    let ok = |o: &Result<Outputs, DesignError>| o.as_ref().ok().copied();
    let (a, b) = (ok(&oa), ok(&ob));
    let cost = |o: Option<Outputs>| o.map_or((0, 0), |o| (o.iterations, o.evaluations));
    let ((ia, ea), (ib, eb)) = (cost(a), cost(b));
    Comparison {
        differences: differences(pa, sa, pb, sb),
        outputs: output_rows(a.as_ref(), b.as_ref()),
        errors: [oa.err(), ob.err()].into_iter().flatten().collect(),
        iterations: ia + ib,
        evaluations: ea + eb,
    }
}
