//! The stability and breakdown boundaries of a design, traced by
//! continuation.
//!
//! **Equations.** With U = F(θ; p) + s P(θ; p), s = V² (V in volts):
//!
//!   pull-in (a fold):  G₁ = U_θ = F′ + sP′ = 0,   G₂ = U_θθ = F″ + sP″ = 0
//!   breakdown:         G₁ = U_θ = 0,
//!                      G₂ = φ = ln(E/E_b(λ1)) = ½ ln s + (1 − n) ln λ1(θ) − ln(h_a0 E_b) = 0
//!
//! (breakdown: see `effects/breakdown.rs`; φ is the log of the field
//! ratio, so φ is the relative error in V). Two equations in three
//! unknowns x = (θ, a, b) have a one-dimensional solution curve. Here
//! (a, b) are two of {V, p_x, p_y}:
//!
//! * (V, p): the boundary V(p) as one parameter varies ([`trace_v`]):
//!   the pull-in voltage, or the breakdown voltage on the branch;
//! * (p_x, p_y) at the design's V: the curve in a map's plane where that
//!   limit voltage equals V ([`map_boundaries`]): on one side the state
//!   exists (below pull-in) or holds (below breakdown), on the other not.
//!
//! **Formulation: pseudo-arclength continuation**
//! ([`crate::numerics::continuation`]: the tangent, the bordered Newton
//! corrector, the step control), chosen over natural-parameter
//! continuation because the curves turn: V(p) has folds of its own where
//! the boundary doubles back (a map's boundary line is often vertical in
//! one parameter and horizontal in the other), and arclength passes them
//! where stepping in p would stop. This file is the system it traces:
//! G in scaled coordinates z = ((θ, a, b) − offset)/σ (θ by the λ1 = 2
//! angle, a map axis by its span, V by the seed's V), None where the
//! design is invalid or θ out of its range. A point at an exact value of
//! one coordinate (a grid value of p, the edge of a map, the design's V)
//! is the corrector with the third row z_k = value.
//!
//! **Derivatives.** ∂G/∂θ and ∂G/∂V are exact (num-dual `Dual3` in θ gives
//! F′…F‴ and P′…P‴; λ1′ from a `Dual64` kinematics). The design enters the
//! effects as f64 constants, so ∂G/∂p is a central difference of the
//! exact G in p (h = 10⁻⁶|p|: truncation ~10⁻¹², rounding ~10⁻¹⁰
//! relative). Only the Jacobian is approximate; the residual is exact, so
//! converged points are as accurate as if it were exact (the Newton
//! contraction is ~10⁻¹⁰ per step instead of quadratic).
//!
//! **Steps.** Those of the continuation (h from 0.02 up to 0.05 scaled,
//! halved on a failed corrector or a tangent turning by more than ~37°,
//! down to 10⁻⁶; converged at |Δz|∞ ≤ 10⁻¹⁰), in the box of the traced
//! axes: p for V(p), both map axes for a map's line.
//!
//! **Which points are boundaries.** The continuation follows one solution
//! curve of G = 0 and flags each point: a fold is pull-in where it is a
//! maximum of s(θ) (U_θθθ < 0, see `effects/stability.rs`); a breakdown
//! point counts where the state is stable (U_θθ > 0). Where a fold pair is
//! born below the traced fold (a cusp) the branch's first fold moves to
//! it; the tests compare the traced curves with the per-design limits at
//! grid values of p to show where they agree.
//!
//! **Seeds.** V(p): [`Model::limit_only`](crate::model::energy::Model::limit_only) at the design's value of p (or the
//! first of 11 values along the axis that has the limit), refined at that
//! p. Map lines: V(p_x) traced along three lines y = const (the map's edges
//! and the design's y) and V(p_y) along three lines x = const, and every
//! crossing of the design's V is a seed; a seed on a curve already traced
//! is skipped. A closed curve that meets none of these six lines is missed.
//!
//! **In pieces.** [`BoundaryTracer::step`] does one bounded piece: one
//! predictor–corrector step of a curve, one candidate of a seed line's
//! seed search (one limit search and one corrector), or one seed's
//! corrector; [`map_boundaries`] and [`trace_v`] are the same pieces run
//! to the end, so a page that yields between pieces gets the same curves.

use std::collections::VecDeque;

use nalgebra::Vector3;
use num_dual::{Dual3_64, Dual64};

use super::map::{Axis, MapOut};
use crate::model::effects::breakdown::ratio;
use crate::model::kinematics::{theta_at_stretch, Kinematics};
use crate::model::params::{ParamSpec, Params};
use crate::model::scene::Scene;
use crate::numerics::continuation::{correct, Extra, Local, System, Trace, UnitBox};
use crate::numerics::solver;

/// Which limit a boundary is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// The fold: the pull-in voltage.
    PullIn,
    /// The field reaches breakdown on the branch.
    Breakdown,
}

impl Kind {
    pub fn key(self) -> &'static str {
        match self {
            Kind::PullIn => "pull_in",
            Kind::Breakdown => "breakdown",
        }
    }
}

/// A free coordinate besides θ.
#[derive(Clone, Copy, Debug)]
enum Free {
    /// The voltage, kV.
    V,
    /// A design parameter, in its unit.
    P(&'static ParamSpec),
}

/// One point of a boundary.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    /// θ at the limit, rad.
    pub theta_rad: f64,
    /// The limit voltage, kV.
    pub v_kv: f64,
    /// The two free coordinates in user units: (V kV, p) for [`trace_v`],
    /// (x, y) for a map's boundary.
    pub at: [f64; 2],
    /// Whether this point is the limit it stands for: an upper fold
    /// (pull-in), a stable state (breakdown).
    pub on_branch: bool,
}

/// One traced curve.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    pub kind: Kind,
    /// Keys of `Point::at` ("V" for the voltage).
    pub keys: [&'static str; 2],
    /// In continuation order.
    pub points: Vec<Point>,
    /// Whether it closed on itself.
    pub closed: bool,
    /// Newton iterations of all its correctors (seed included).
    pub iterations: u32,
    /// Continuation steps accepted.
    pub steps: u32,
}

/// The bordered system: G(θ, a, b) = 0 with a, b free.
#[derive(Clone, Copy, Debug)]
struct Problem {
    base: Params,
    /// Energies only matter: breakdown and stability add none.
    scene: Scene,
    kind: Kind,
    free: [Free; 2],
    /// s = V² (V²) when V is not free.
    s_fixed: f64,
    offset: [f64; 3],
    sigma: [f64; 3],
}

/// The stability data of a point: U_θθ and U_θθθ.
#[derive(Clone, Copy, Debug)]
struct Stability {
    u_tt: f64,
    u_ttt: f64,
}

impl Problem {
    fn x_of(&self, z: &Vector3<f64>) -> [f64; 3] {
        std::array::from_fn(|i| self.offset[i] + self.sigma[i] * z[i])
    }

    fn z_of(&self, x: [f64; 3]) -> Vector3<f64> {
        Vector3::from_fn(|i, _| (x[i] - self.offset[i]) / self.sigma[i])
    }

    /// The design at x and s there.
    fn design(&self, x: &[f64; 3]) -> (Params, f64) {
        let mut p = self.base;
        let mut s = self.s_fixed;
        for (f, &v) in self.free.iter().zip(&x[1..]) {
            match f {
                Free::V => s = (v * 1e3).powi(2),
                Free::P(sp) => sp.put(&mut p, v),
            }
        }
        (p, s)
    }

    /// G at θ, s for design p (None: invalid design, θ out of range, no
    /// field for breakdown).
    fn g(&self, p: &Params, theta: f64, s: f64) -> Option<[f64; 2]> {
        let m = p.model(self.scene).ok()?;
        if !(theta > m.theta_min() && theta < m.theta_max()) {
            return None;
        }
        let sl = m.slope(theta);
        let g2 = match self.kind {
            Kind::PullIn => sl.d2(s),
            Kind::Breakdown => {
                if s <= 0.0 {
                    return None;
                }
                let lam = Kinematics::at(&m.design.geometry, theta).lambda1;
                ratio(&m.design, &m.design.effects.breakdown, lam, s.sqrt()).ln()
            }
        };
        let g = [sl.d1(s), g2];
        g.iter().all(|v| v.is_finite()).then_some(g)
    }

    /// G and ∂G/∂x (physical units) at x, and the stability data.
    fn eval_x(&self, x: &[f64; 3]) -> Option<Local<Stability>> {
        let (p, s) = self.design(x);
        let theta = x[0];
        let m = p.model(self.scene).ok()?;
        if !(theta > m.theta_min() && theta < m.theta_max()) || s < 0.0 {
            return None;
        }
        let t = m.evaluate(Dual3_64::from_re(theta).derivative()).split();
        let (f1, f2, f3) = (t.fixed.v1, t.fixed.v2, t.fixed.v3);
        let (p1, p2, p3) = (t.per_v2.v1, t.per_v2.v2, t.per_v2.v3);
        let (u_t, u_tt, u_ttt) = (f1 + s * p1, f2 + s * p2, f3 + s * p3);
        let mut jac = [[0.0; 3]; 2];
        let g2 = match self.kind {
            Kind::PullIn => {
                jac[0][0] = u_tt;
                jac[1][0] = u_ttt;
                u_tt
            }
            Kind::Breakdown => {
                if s <= 0.0 {
                    return None;
                }
                let k = Kinematics::at(&m.design.geometry, Dual64::from_re(theta).derivative());
                let n = m.design.effects.breakdown.e_b_exp;
                jac[0][0] = u_tt;
                jac[1][0] = (1.0 - n) * k.lambda1.eps / k.lambda1.re;
                ratio(
                    &m.design,
                    &m.design.effects.breakdown,
                    k.lambda1.re,
                    s.sqrt(),
                )
                .ln()
            }
        };
        for (c, f) in self.free.iter().enumerate() {
            let col = c + 1;
            match f {
                Free::V => {
                    // ds/dV = 2·10⁶ V (V in kV, s in V²).
                    let ds = 2e6 * x[col];
                    jac[0][col] = p1 * ds;
                    jac[1][col] = match self.kind {
                        Kind::PullIn => p2 * ds,
                        Kind::Breakdown => 0.5 / s * ds,
                    };
                }
                Free::P(_) => {
                    let v = x[col];
                    let h = 1e-6
                        * if v != 0.0 {
                            v.abs()
                        } else {
                            self.sigma[col].abs()
                        };
                    let at = |d: f64| {
                        let mut xx = *x;
                        xx[col] = v + d;
                        let (pp, ss) = self.design(&xx);
                        self.g(&pp, theta, ss)
                    };
                    let g0 = [u_t, g2];
                    let d = match (at(h), at(-h)) {
                        (Some(a), Some(b)) => {
                            [(a[0] - b[0]) / (2.0 * h), (a[1] - b[1]) / (2.0 * h)]
                        }
                        (Some(a), None) => [(a[0] - g0[0]) / h, (a[1] - g0[1]) / h],
                        (None, Some(b)) => [(g0[0] - b[0]) / h, (g0[1] - b[1]) / h],
                        (None, None) => return None,
                    };
                    jac[0][col] = d[0];
                    jac[1][col] = d[1];
                }
            }
        }
        let e = Local {
            g: [u_t, g2],
            jac,
            data: Stability { u_tt, u_ttt },
        };
        let finite =
            e.g.iter()
                .chain(e.jac.iter().flatten())
                .all(|v| v.is_finite());
        finite.then_some(e)
    }

    /// The keys of the two free coordinates ("V" for the voltage).
    fn keys(&self) -> [&'static str; 2] {
        self.free.map(|f| match f {
            Free::V => "V",
            Free::P(sp) => sp.key,
        })
    }

    fn point(&self, z: &Vector3<f64>, e: &Local<Stability>) -> Point {
        let x = self.x_of(z);
        let (_, s) = self.design(&x);
        Point {
            theta_rad: x[0],
            v_kv: s.max(0.0).sqrt() * 1e-3,
            at: [x[1], x[2]],
            on_branch: match self.kind {
                Kind::PullIn => e.data.u_ttt < 0.0,
                Kind::Breakdown => e.data.u_tt > 0.0,
            },
        }
    }
}

/// In scaled coordinates z = (x − offset)/σ, with ∂G/∂z = ∂G/∂x · σ.
impl System for Problem {
    type Data = Stability;

    fn eval(&self, z: &Vector3<f64>) -> Option<Local<Stability>> {
        let e = self.eval_x(&self.x_of(z))?;
        Some(Local {
            jac: std::array::from_fn(|i| std::array::from_fn(|j| e.jac[i][j] * self.sigma[j])),
            ..e
        })
    }
}

/// The curve of a finished trace.
fn curve(tr: &Trace<Problem>) -> Curve {
    let pr = tr.system();
    Curve {
        kind: pr.kind,
        keys: pr.keys(),
        points: tr.points().map(|(z, e)| pr.point(z, e)).collect(),
        closed: tr.closed(),
        iterations: tr.iterations(),
        steps: tr.steps(),
    }
}

/// Why a boundary could not be traced.
#[derive(Clone, Debug, PartialEq)]
pub struct BoundaryError {
    pub message: String,
}

impl std::fmt::Display for BoundaryError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

/// The energy scene of a boundary: the design's, with what the limits
/// need (as the map's `limit_kV` cells have it).
fn limit_scene(scene: Scene) -> Scene {
    MapOut::LimitKv.scene(scene)
}

/// θ scale: the angle at λ1 = 2 of the design.
fn theta_scale(p: &Params) -> f64 {
    p.validate()
        .map(|d| theta_at_stretch(&d.geometry, 2.0))
        .unwrap_or(1.0)
        .max(1e-6)
}

/// The limit of `kind` of design p: (V kV, θ rad).
fn limit_of(p: &Params, scene: Scene, kind: Kind, opts: &solver::Options) -> Option<(f64, f64)> {
    // Only the branch end and breakdown (no hysteresis loop): the same
    // numbers as `limits` gives them (src/model/limits.rs), at a tenth of
    // the cost.
    let l = p.model(scene).ok()?.limit_only(opts);
    match kind {
        Kind::PullIn => l.pull_in(),
        Kind::Breakdown => l.breakdown.and_then(|b| Some((b.v_kv?, b.theta_rad?))),
    }
}

/// A V(p) problem along `axis` with the design `base` (the other
/// parameters), scaled at the seed (V kV, θ).
fn v_problem(base: &Params, scene: Scene, kind: Kind, axis: &Axis, seed_v: f64) -> Problem {
    Problem {
        base: *base,
        scene: limit_scene(scene),
        kind,
        free: [Free::V, Free::P(axis.spec)],
        s_fixed: 0.0,
        offset: [0.0, 0.0, axis.from],
        sigma: [theta_scale(base), seed_v.max(1e-6), span(axis)],
    }
}

fn span(axis: &Axis) -> f64 {
    let d = axis.to - axis.from;
    if d != 0.0 {
        d
    } else {
        axis.from.abs().max(1.0)
    }
}

/// Traces V_kind(p) for p over `axis` (from..to; N is ignored) from a
/// seed at the design's value of p (or the first of 11 values along the
/// axis with that limit). The points' `at` are (V kV, p).
pub fn trace_v(
    base: &Params,
    scene: Scene,
    kind: Kind,
    axis: &Axis,
    opts: &solver::Options,
) -> Result<Curve, BoundaryError> {
    let mut t = SeedV::new(base, scene, kind, axis, opts).run()?;
    while t.advance() {}
    Ok(curve(&t))
}

/// The seed search of [`trace_v`], one candidate value of p per
/// [`SeedV::step`] (one limit search, a march and a breakdown root, and
/// one corrector), so a page can yield between candidates.
#[derive(Clone, Debug)]
struct SeedV {
    base: Params,
    scene: Scene,
    kind: Kind,
    axis: Axis,
    opts: solver::Options,
    /// The design's value of p (clamped to the axis), then 11 values along it.
    candidates: Vec<f64>,
    next: usize,
}

impl SeedV {
    fn new(base: &Params, scene: Scene, kind: Kind, axis: &Axis, opts: &solver::Options) -> SeedV {
        let (lo, hi) = (axis.from.min(axis.to), axis.from.max(axis.to));
        let here = axis.spec.value(base).clamp(lo, hi);
        let candidates = std::iter::once(here)
            .chain((0..=10).map(|i| lo + (hi - lo) * i as f64 / 10.0))
            .collect();
        SeedV {
            base: *base,
            scene,
            kind,
            axis: *axis,
            opts: *opts,
            candidates,
            next: 0,
        }
    }

    /// Tries the next candidate: Some(Ok) a seeded trace, Some(Err) no
    /// candidate left, None not yet.
    fn step(&mut self) -> Option<Result<Trace<Problem>, BoundaryError>> {
        let (kind, axis) = (self.kind, &self.axis);
        let Some(&p0) = self.candidates.get(self.next) else {
            return Some(Err(BoundaryError {
                message: format!(
                    "no {} along {} = {}…{}: no seed",
                    kind.key(),
                    axis.spec.key,
                    axis.from,
                    axis.to
                ),
            }));
        };
        self.next += 1;
        let mut p = self.base;
        axis.spec.put(&mut p, p0);
        let (v, th) = limit_of(&p, limit_scene(self.scene), kind, &self.opts)?;
        let pr = v_problem(&self.base, self.scene, kind, axis, v);
        let z = pr.z_of([th, v, p0]);
        let (z0, e0, it) = correct(&pr, z, Extra::Fix { k: 2, value: z[2] }).ok()?;
        Some(Ok(Trace::new(pr, z0, e0, UnitBox(&[2]), it)))
    }

    /// All candidates until one seeds.
    fn run(mut self) -> Result<Trace<Problem>, BoundaryError> {
        loop {
            if let Some(r) = self.step() {
                return r;
            }
        }
    }
}

/// The point of a V(p) curve at exactly p = `p_value`, by Newton from the
/// nearest point of `curve` (from [`trace_v`] with the same inputs):
/// (V kV, θ rad, Newton iterations).
pub fn v_at(
    curve: &Curve,
    base: &Params,
    scene: Scene,
    axis: &Axis,
    p_value: f64,
) -> Option<(f64, f64, u32)> {
    let near = curve.points.iter().min_by(|a, b| {
        (a.at[1] - p_value)
            .abs()
            .total_cmp(&(b.at[1] - p_value).abs())
    })?;
    let pr = v_problem(base, scene, curve.kind, axis, curve.points[0].v_kv);
    let z = pr.z_of([near.theta_rad, near.v_kv, near.at[1]]);
    let target = (p_value - axis.from) / pr.sigma[2];
    let (z, _, it) = correct(
        &pr,
        z,
        Extra::Fix {
            k: 2,
            value: target,
        },
    )
    .ok()?;
    let x = pr.x_of(&z);
    Some((x[1], x[0], it))
}

/// A map's boundary lines: where pull-in = V and breakdown = V.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MapBoundaries {
    /// Curves in the (x, y) plane, `at` = (x, y).
    pub pull_in: Vec<Curve>,
    pub breakdown: Vec<Curve>,
    /// Newton iterations, seed lines included.
    pub iterations: u32,
    /// Seed lines traced and seeds found.
    pub lines: u32,
    pub seeds: u32,
}

/// One piece of work of [`BoundaryTracer`].
#[derive(Clone, Copy, Debug)]
enum Task {
    /// Trace V(p) along the line where coordinate `other` (0: x, 1: y)
    /// is `value`, and queue a seed at each crossing of the design's V.
    Line {
        kind: Kind,
        other: usize,
        value: f64,
    },
    /// Trace the boundary through this seed (θ, x, y).
    /// `pin`: the scaled coordinate the seed line held fixed.
    Iso {
        kind: Kind,
        seed: [f64; 3],
        pin: usize,
    },
}

/// Traces a map's boundaries one piece at a time ([`BoundaryTracer::step`]),
/// so a page can yield between pieces.
#[derive(Clone, Debug)]
pub struct BoundaryTracer {
    base: Params,
    scene: Scene,
    ax: Axis,
    ay: Axis,
    opts: solver::Options,
    tasks: VecDeque<Task>,
    /// The curve being followed and the task it belongs to.
    current: Option<(Trace<Problem>, Task)>,
    /// A seed line's seed search, one candidate per step.
    seeding: Option<(SeedV, Task)>,
    pub out: MapBoundaries,
}

impl BoundaryTracer {
    /// A tracer for the map over (ax, ay) of `base` at its V. Axes keyed
    /// `V`, or twice the same key, give no boundaries.
    pub fn new(
        base: &Params,
        scene: Scene,
        ax: &Axis,
        ay: &Axis,
        opts: &solver::Options,
    ) -> BoundaryTracer {
        let mut tasks = VecDeque::new();
        let valid = ax.spec.key != "V" && ay.spec.key != "V" && ax.spec.key != ay.spec.key;
        if valid {
            for kind in [Kind::PullIn, Kind::Breakdown] {
                for (other, a) in [(1, ay), (0, ax)] {
                    let here = a.spec.value(base);
                    let mut vals = vec![a.from, a.to];
                    let (lo, hi) = (a.from.min(a.to), a.from.max(a.to));
                    if here > lo && here < hi {
                        vals.insert(0, here);
                    }
                    for value in vals {
                        tasks.push_back(Task::Line { kind, other, value });
                    }
                }
            }
        }
        BoundaryTracer {
            base: *base,
            scene,
            ax: *ax,
            ay: *ay,
            opts: *opts,
            tasks,
            current: None,
            seeding: None,
            out: MapBoundaries::default(),
        }
    }

    fn iso_problem(&self, kind: Kind) -> Problem {
        Problem {
            base: self.base,
            scene: limit_scene(self.scene),
            kind,
            free: [Free::P(self.ax.spec), Free::P(self.ay.spec)],
            s_fixed: (self.base.v_kv * 1e3).powi(2),
            offset: [0.0, self.ax.from, self.ay.from],
            sigma: [theta_scale(&self.base), span(&self.ax), span(&self.ay)],
        }
    }

    /// Whether (x, y) lies on a curve already traced (within 1 % of the
    /// map, in its own axes).
    fn known(&self, kind: Kind, x: f64, y: f64) -> bool {
        let curves = match kind {
            Kind::PullIn => &self.out.pull_in,
            Kind::Breakdown => &self.out.breakdown,
        };
        let (sx, sy) = (span(&self.ax), span(&self.ay));
        let q = ((x - self.ax.from) / sx, (y - self.ay.from) / sy);
        curves.iter().any(|c| {
            c.points.windows(2).any(|w| {
                let a = (
                    (w[0].at[0] - self.ax.from) / sx,
                    (w[0].at[1] - self.ay.from) / sy,
                );
                let b = (
                    (w[1].at[0] - self.ax.from) / sx,
                    (w[1].at[1] - self.ay.from) / sy,
                );
                seg_dist(q, a, b) < 1e-2
            }) || c.points.len() == 1
                && ((c.points[0].at[0] - x) / sx).hypot((c.points[0].at[1] - y) / sy) < 1e-2
        })
    }

    /// Does one piece of work (one continuation step, one seed-line
    /// candidate, or a seed's corrector); false when nothing is left.
    pub fn step(&mut self) -> bool {
        if let Some((tr, task)) = &mut self.current {
            if tr.advance() {
                return true;
            }
            let c = curve(tr);
            let task = *task;
            self.current = None;
            self.finish(task, c);
            return true;
        }
        if let Some((seed, task)) = &mut self.seeding {
            match seed.step() {
                None => {}
                Some(Ok(t)) => {
                    self.current = Some((t, *task));
                    self.seeding = None;
                }
                Some(Err(_)) => self.seeding = None,
            }
            return true;
        }
        let Some(task) = self.tasks.pop_front() else {
            return false;
        };
        match task {
            Task::Line { kind, other, value } => {
                self.out.lines += 1;
                let (along, fixed) = if other == 1 {
                    (self.ax, self.ay)
                } else {
                    (self.ay, self.ax)
                };
                let mut line_base = self.base;
                fixed.spec.put(&mut line_base, value);
                let seed = SeedV::new(&line_base, self.scene, kind, &along, &self.opts);
                self.seeding = Some((seed, task));
            }
            Task::Iso { kind, seed, pin } => {
                let pr = self.iso_problem(kind);
                let z = pr.z_of(seed);
                let r = correct(
                    &pr,
                    z,
                    Extra::Fix {
                        k: pin,
                        value: z[pin],
                    },
                );
                let (z0, e0, it) = match r {
                    Ok(v) => v,
                    Err(it) => {
                        self.out.iterations += it;
                        return true;
                    }
                };
                let x = pr.x_of(&z0);
                if self.known(kind, x[1], x[2]) {
                    self.out.iterations += it;
                    return true;
                }
                self.out.seeds += 1;
                let t = Trace::new(pr, z0, e0, UnitBox(&[1, 2]), it);
                self.current = Some((t, task));
            }
        }
        true
    }

    /// A finished curve: a seed line queues its crossings of V, a
    /// boundary is kept.
    fn finish(&mut self, task: Task, c: Curve) {
        self.out.iterations += c.iterations;
        match task {
            Task::Line { kind, other, value } => {
                let v = self.base.v_kv;
                for w in c.points.windows(2) {
                    let (a, b) = (&w[0], &w[1]);
                    if (a.v_kv - v) * (b.v_kv - v) > 0.0 || a.v_kv == b.v_kv {
                        continue;
                    }
                    let f = (v - a.v_kv) / (b.v_kv - a.v_kv);
                    let th = a.theta_rad + f * (b.theta_rad - a.theta_rad);
                    let pa = a.at[1] + f * (b.at[1] - a.at[1]);
                    let seed = if other == 1 {
                        [th, pa, value]
                    } else {
                        [th, value, pa]
                    };
                    let pin = if other == 1 { 2 } else { 1 };
                    self.tasks.push_back(Task::Iso { kind, seed, pin });
                }
            }
            Task::Iso { kind, .. } => match kind {
                Kind::PullIn => self.out.pull_in.push(c),
                Kind::Breakdown => self.out.breakdown.push(c),
            },
        }
    }

    /// Pieces of work left (grows as seeds are found).
    pub fn pending(&self) -> usize {
        self.tasks.len() + usize::from(self.current.is_some() || self.seeding.is_some())
    }
}

fn seg_dist(q: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 {
        (((q.0 - a.0) * dx + (q.1 - a.1) * dy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (q.0 - a.0 - t * dx).hypot(q.1 - a.1 - t * dy)
}

/// The map's boundary lines over (ax, ay) at the design's V, all at once.
pub fn map_boundaries(
    base: &Params,
    scene: Scene,
    ax: &Axis,
    ay: &Axis,
    opts: &solver::Options,
) -> MapBoundaries {
    let mut t = BoundaryTracer::new(base, scene, ax, ay, opts);
    while t.step() {}
    t.out
}
