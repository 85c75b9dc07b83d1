//! θ against one design parameter at a fixed voltage: the parameter `p`
//! runs over its slider range (`ParamSpec::slider_min..=slider_max`), and
//! at each value the design is solved cold at V, exactly as `dea solve`
//! solves that design (`Params::model` then `Model::solve`), so each point
//! is bit for bit that solve's θ.
//!
//! ```text
//! θ_i = θ(V; p = p_i),  p_i on a linear grid (exact decimals,
//!       Grid::voltage) or, for a range of two decades or more (the
//!       page's log sliders), a geometric grid rounded to 4 figures.
//! ```
//!
//! Why cold solves and not continuation in p: a cold solve at Table 2 is
//! ~1–3 µs (the branch march from θ = 0 up to V), of the order of building
//! the model for each p (validation, section properties), so continuation
//! would save at most half of a sweep that costs well under a millisecond
//! for ≤ 100 points, and it would lose the exact match with `dea solve`
//! (and the guarantee of staying on the branch from rest as the fold moves
//! with p). `tests/param_sweep.rs` measures it.
//!
//! A point without an equilibrium is a gap with a reason: the design is
//! invalid at that p (the error names the key), V is past the end of the
//! branch (pull-in, …: `BranchEnd::describe`), or an effect's check is
//! exceeded (breakdown: `field_over_breakdown` ≥ 1, the limits scene).

use crate::analysis::equilibrium::{BranchEnd, Solution, State};
use crate::analysis::stream::Grid;
use crate::model::params::{spec, ParamError, ParamSpec, Params};
use crate::model::scene::Scene;
use crate::numerics::solver;

/// Why a point of the sweep has no θ to draw.
#[derive(Clone, Debug, PartialEq)]
pub enum Gap {
    /// The design is invalid at this value (the message names the key).
    Invalid(String),
    /// V is past the end of the branch.
    NoEquilibrium(BranchEnd),
    /// An effect's check is exceeded: (check key, its value ≥ 1).
    Exceeded(&'static str, f64),
}

impl Gap {
    /// A few words for a chart label ("pull-in", "breakdown").
    pub fn short(&self) -> &'static str {
        match self {
            Gap::Invalid(_) => "invalid",
            Gap::NoEquilibrium(BranchEnd::Fold { .. }) => "pull-in",
            Gap::NoEquilibrium(BranchEnd::Unrestrained) => "unrestrained",
            Gap::NoEquilibrium(BranchEnd::RestAtBound(_)) => "no rest state",
            Gap::NoEquilibrium(BranchEnd::StretchLimit { .. }) => "stretch limit",
            Gap::NoEquilibrium(BranchEnd::Locking { .. }) => "locking",
            Gap::NoEquilibrium(BranchEnd::NoLoad) => "no load",
            Gap::Exceeded(key, _) if key.contains("breakdown") => "breakdown",
            Gap::Exceeded(..) => "limit",
        }
    }

    /// The reason in words, for a user.
    pub fn describe(&self) -> String {
        match self {
            Gap::Invalid(e) => e.clone(),
            Gap::NoEquilibrium(end) => end.describe(),
            Gap::Exceeded(key, v) => format!("{key} = {v:.3} ≥ 1: past the limit"),
        }
    }
}

/// One value of the parameter and what the design does there.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamPoint {
    /// The parameter's value, in its unit.
    pub value: f64,
    /// θ, deg, or why there is none.
    pub theta_deg: Result<f64, Gap>,
    /// Solver iterations and dU/dθ evaluations spent on this point.
    pub iterations: u32,
    pub evaluations: u32,
}

/// θ over one parameter's slider range at one voltage.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamSweep {
    /// The parameter's key, label and unit.
    pub key: &'static str,
    pub label: &'static str,
    pub unit: &'static str,
    /// The voltage, kV.
    pub v_kv: f64,
    /// Whether the grid (and the chart's axis) is logarithmic.
    pub log: bool,
    /// In increasing value.
    pub points: Vec<ParamPoint>,
}

/// Most points a sweep takes (the page's chart uses fewer).
pub const MAX_POINTS: usize = 1000;

/// Whether `spec`'s range is swept (and drawn) logarithmically: it is
/// positive and spans two decades or more. The same rule as the page's log
/// sliders (`ui::controls::log_slider`).
pub fn is_log(spec: &ParamSpec) -> bool {
    spec.slider_min > 0.0 && spec.slider_max / spec.slider_min >= 100.0
}

/// The `n` values of `spec`'s slider range that are swept, increasing,
/// both ends included (n ≥ 2).
pub fn grid(spec: &ParamSpec, n: usize) -> Vec<f64> {
    let n = n.clamp(2, MAX_POINTS);
    let (lo, hi) = (spec.slider_min, spec.slider_max);
    if is_log(spec) {
        let (a, b) = (lo.log10(), hi.log10());
        (0..n)
            .map(|i| match i {
                0 => lo,
                _ if i == n - 1 => hi,
                _ => {
                    let v = 10f64.powf(a + (b - a) * (i as f64 / (n - 1) as f64));
                    // 4 significant figures, as a log slider gives them.
                    format!("{v:.3e}").parse().unwrap_or(v)
                }
            })
            .collect()
    } else {
        let g = Grid {
            from_kv: lo,
            to_kv: hi,
            steps: n,
        };
        (0..n).map(|i| g.voltage(i)).collect()
    }
}

/// The design `p` with parameter `key` at `value`, solved at `v_kv` in
/// `scene`: what `dea solve '<p's link>&key=value&V=v_kv'` computes.
pub fn solve_at(
    p: &Params,
    scene: Scene,
    key: &str,
    value: f64,
    v_kv: f64,
    opts: &solver::Options,
) -> (Result<State, Gap>, u32, u32) {
    let mut q = *p;
    q.v_kv = v_kv;
    if let Err(e) = q.set(key, value) {
        return (Err(Gap::Invalid(e.to_string())), 0, 0);
    }
    let m = match q.model(scene) {
        Ok(m) => m,
        Err(e) => return (Err(Gap::Invalid(e.to_string())), 0, 0),
    };
    match m.solve(v_kv, opts) {
        Solution::Ok(st) => {
            let (it, ev) = (st.iterations, st.evaluations);
            match st.checks.iter().flatten().find(|c| c.exceeded()) {
                Some(c) => (Err(Gap::Exceeded(c.key, c.value)), it, ev),
                None => (Ok(st), it, ev),
            }
        }
        Solution::NoEquilibrium {
            end,
            iterations,
            evaluations,
        } => (Err(Gap::NoEquilibrium(end)), iterations, evaluations),
    }
}

/// θ of design `p` at `v_kv` over `n` values of parameter `key`'s slider
/// range (see [`grid`]), each point a cold solve ([`solve_at`]). An error
/// names a key that is not a numeric parameter or is the voltage itself.
pub fn theta_over(
    p: &Params,
    scene: Scene,
    key: &str,
    v_kv: f64,
    n: usize,
    opts: &solver::Options,
) -> Result<ParamSweep, ParamError> {
    let sp = spec(key)
        .filter(|s| s.key != "V")
        .ok_or_else(|| ParamError::new(key, "", "is not a design parameter".to_string()))?;
    let points = grid(sp, n)
        .into_iter()
        .map(|value| {
            let (r, iterations, evaluations) = solve_at(p, scene, sp.key, value, v_kv, opts);
            ParamPoint {
                value,
                theta_deg: r.map(|st| st.theta_deg),
                iterations,
                evaluations,
            }
        })
        .collect();
    Ok(ParamSweep {
        key: sp.key,
        label: sp.label,
        unit: sp.unit,
        v_kv,
        log: is_log(sp),
        points,
    })
}

impl ParamSweep {
    /// Runs of consecutive points without θ: (first index, last index,
    /// the first point's gap), in order.
    pub fn gaps(&self) -> Vec<(usize, usize, &Gap)> {
        let mut out: Vec<(usize, usize, &Gap)> = Vec::new();
        for (i, pt) in self.points.iter().enumerate() {
            if let Err(g) = &pt.theta_deg {
                match out.last_mut() {
                    Some(last) if last.1 + 1 == i && last.2.short() == g.short() => last.1 = i,
                    _ => out.push((i, i, g)),
                }
            }
        }
        out
    }

    /// Points with θ.
    pub fn solved(&self) -> usize {
        self.points.iter().filter(|p| p.theta_deg.is_ok()).count()
    }

    /// Total solver evaluations (the cost of the sweep).
    pub fn evaluations(&self) -> u64 {
        self.points.iter().map(|p| u64::from(p.evaluations)).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grids_cover_the_slider_range() {
        let h = spec("h_a0").unwrap();
        assert!(is_log(h));
        let g = grid(h, 81);
        assert_eq!(g.len(), 81);
        assert_eq!((g[0], g[80]), (h.slider_min, h.slider_max));
        assert!(g.windows(2).all(|w| w[0] < w[1]));
        // 4 significant figures on the log grid.
        assert!(g
            .iter()
            .all(|v| format!("{v:.3e}").parse::<f64>() == Ok(*v)));
        let l = spec("l_opp").unwrap();
        assert!(!is_log(l));
        let g = grid(l, 20);
        assert_eq!((g[0], g[19]), (10.0, 200.0));
        assert_eq!(g[1], 20.0);
    }

    #[test]
    fn bad_keys_are_named() {
        let p = Params::default();
        let o = solver::Options::default();
        for k in ["V", "nope", "bend_len"] {
            let e = theta_over(&p, Scene::SI, k, 5.0, 10, &o).unwrap_err();
            assert_eq!(e.key, k);
        }
    }
}
