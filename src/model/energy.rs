//! The total potential energy of a scene (Eq. 17) and its θ-derivatives.
//!
//!   U(θ; V) = Σ_enabled U_effect(θ; V) = F(θ) + V² P(θ)
//!
//! F collects the V-independent terms (strain, bending), P the per-V² terms
//! (electric). Equilibrium (Eq. 18) is dU/dθ = F' + V² P' = 0.
//!
//! Every evaluation of an effect is counted ([`counts`]), so a test or the
//! CLI can show that a disabled effect costs nothing.

use num_dual::{Dual2_64, DualNum};

pub use super::effects::{count, counts, reset_counts};
use super::effects::{Effect, Term, COUNTS, N_EFFECTS};
use super::kinematics::{theta_at_compression, theta_at_stretch, Kinematics};
use super::params::Design;
use super::scene::Scene;

/// Largest stretch the arc kinematics are followed to: a numerical guard,
/// not a material property (past it the model, and any real elastomer, is
/// meaningless). Effects may bound θ lower. A branch still rising there is
/// reported as [`BranchEnd::StretchLimit`](crate::analysis::BranchEnd::StretchLimit).
pub const LAMBDA1_MAX: f64 = 1000.0;

/// Smallest stretch followed in compression (θ < 0), the same kind of
/// guard: a layer compressed to a tenth of its length is far outside any
/// model here.
pub const LAMBDA1_MIN: f64 = 0.1;

/// A validated design together with the effects to simulate. It holds no
/// voltage: V is the load the model is solved at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Model {
    pub design: Design,
    pub scene: Scene,
    /// Whether any enabled energy has a V² part (see [`Model::new`]).
    load: bool,
    /// The rest state at V = 0 (NaN: none; see [`Model::rest_theta`]),
    /// and how its solve stopped.
    theta0: f64,
    rest_stop: crate::numerics::solver::Stop,
    /// Why there is no rest state, when the search for one ran into the
    /// end of the θ range (None: found, or nothing restores θ = 0).
    rest_bound: Option<RestAtBound>,
}

/// What ends the θ range a model is followed in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ThetaBound {
    /// The numerical stretch guard (λ1 = `LAMBDA1_MAX` or `LAMBDA1_MIN`).
    StretchGuard,
    /// Bent backwards, where the followed root of Eq. 4 ends (λ1 = λ*,
    /// [`super::kinematics::lambda1_arc_end`]).
    ArcEnd,
    /// An effect's bound: the elastomer locks (Gent).
    Locking,
}

impl ThetaBound {
    /// Words for a user, with the stretch there.
    pub fn describe(self, lambda1: f64) -> String {
        match self {
            ThetaBound::StretchGuard => format!("λ1 reaches {lambda1:.3}, the stretch guard"),
            ThetaBound::ArcEnd => {
                format!("the arc kinematics end (λ1 = {lambda1:.3}: Eq. 4 has no root past it)")
            }
            ThetaBound::Locking => {
                format!("the elastomer locks (Gent limit, λ1 = {lambda1:.3})")
            }
        }
    }
}

/// The rest-state search reached the end of the θ range with the
/// V-independent force still pushing the same way: nothing holds the
/// actuator before that bound.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct RestAtBound {
    /// The bound's angle, rad.
    pub theta_rad: f64,
    /// The stretch there.
    pub lambda1: f64,
    /// Which bound it is.
    pub bound: ThetaBound,
}

/// Every enabled term at one θ; `None` for a disabled effect.
#[derive(Clone, Copy, Debug)]
pub struct Evaluation<D> {
    pub kinematics: Kinematics<D>,
    pub terms: [Option<Term<D>>; N_EFFECTS],
}

impl<D: DualNum<f64> + Copy> Evaluation<D> {
    /// Σ fixed parts and Σ per-V² parts over enabled terms.
    pub fn split(&self) -> Term<D> {
        let zero = D::from(0.0);
        self.terms.iter().flatten().fold(
            Term {
                fixed: zero,
                per_v2: zero,
            },
            |acc, t| Term {
                fixed: acc.fixed + t.fixed,
                per_v2: acc.per_v2 + t.per_v2,
            },
        )
    }

    /// One effect's energy at load s = V², or None if disabled.
    pub fn term(&self, e: Effect, s: f64) -> Option<D> {
        self.terms[e as usize].map(|t| t.at(s))
    }

    /// U_total at load s = V², J.
    pub fn total(&self, s: f64) -> D {
        self.split().at(s)
    }
}

/// dU/dθ, d²U/dθ² at one θ, with the force scale used to judge the residual.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slope {
    /// F'(θ), J/rad.
    pub fixed_d1: f64,
    /// F''(θ), J/rad².
    pub fixed_d2: f64,
    /// P'(θ), J/(V² rad).
    pub per_v2_d1: f64,
    /// P''(θ), J/(V² rad²).
    pub per_v2_d2: f64,
    /// Σ |dU_i/dθ| per V-independent term (its V² counterpart is
    /// `scale_per_v2`): the magnitude of the forces being balanced.
    pub scale_fixed: f64,
    pub scale_per_v2: f64,
    /// F(θ) and P(θ) themselves, J and J/V² (the energy, for methods that
    /// compare values).
    pub fixed_u: f64,
    pub per_v2_u: f64,
}

impl Slope {
    /// dU/dθ at load s, J/rad.
    pub fn d1(&self, s: f64) -> f64 {
        self.fixed_d1 + s * self.per_v2_d1
    }
    /// d²U/dθ² at load s, J/rad².
    pub fn d2(&self, s: f64) -> f64 {
        self.fixed_d2 + s * self.per_v2_d2
    }
    /// Σ |dU_i/dθ| at load s: the yardstick for |dU/dθ|.
    pub fn scale(&self, s: f64) -> f64 {
        self.scale_fixed + s * self.scale_per_v2
    }
    /// U at load s, J.
    pub fn u(&self, s: f64) -> f64 {
        self.fixed_u + s * self.per_v2_u
    }
}

impl Model {
    /// Validates nothing: `design` is already validated.
    pub fn new(design: Design, scene: Scene) -> Self {
        let mut m = Model {
            design,
            scene,
            load: false,
            theta0: 0.0,
            rest_stop: crate::numerics::solver::Stop::Converged,
            rest_bound: None,
        };
        m.load = m.probe_load();
        (m.theta0, m.rest_stop, m.rest_bound) = m.find_rest();
        m
    }

    /// Whether any enabled energy depends on V, derived from the terms
    /// themselves: a V² part, or its slope, nonzero at θ = 0 or at λ1 = 2.
    fn probe_load(&self) -> bool {
        let g = &self.design.geometry;
        let probe = [0.0, super::kinematics::theta_at_stretch(g, 2.0)];
        self.scene.energies().any(|e| {
            probe.iter().any(|&th| {
                let k = Kinematics::at(g, num_dual::Dual64::from_re(th).derivative());
                e.energy(&self.design, &self.design.effects, &k)
                    .is_some_and(|t| t.per_v2.re != 0.0 || t.per_v2.eps != 0.0)
            })
        })
    }

    /// Whether V loads the actuator at all (some term has a V² part).
    pub fn has_load(&self) -> bool {
        self.load
    }

    /// The equilibrium at V = 0 that the branch starts from, rad: θ = 0
    /// when no V-independent term has a slope there (every SI term), else
    /// the root of F′ on the side the load pushes to (a tip load or weight
    /// bends the actuator backwards, θ < 0). NaN if nothing holds it (F′
    /// keeps its sign up to the bound): then there is no rest state.
    pub fn rest_theta(&self) -> f64 {
        self.theta0
    }

    /// How the rest state's solve stopped (Converged when it is θ = 0).
    pub fn rest_stop(&self) -> crate::numerics::solver::Stop {
        self.rest_stop
    }

    /// When there is no rest state because the V-independent force pushes
    /// the actuator all the way to a bound of the θ range: that bound.
    pub fn rest_at_bound(&self) -> Option<RestAtBound> {
        self.rest_bound
    }

    fn find_rest(&self) -> (f64, crate::numerics::solver::Stop, Option<RestAtBound>) {
        use crate::numerics::solver::{find_root, Options, Probe, Stop};
        let f = |theta: f64| {
            let mut p = Probe::root(0.0, 0.0, 0.0);
            self.each_term(Dual2_64::from_re(theta).derivative(), |_, t| {
                p.f += t.fixed.v1;
                p.df += t.fixed.v2;
                p.scale += t.fixed.v1.abs();
            });
            p
        };
        let f0 = f(0.0);
        if f0.f == 0.0 {
            return (0.0, Stop::Converged, None);
        }
        // Walk away from 0, in the direction F′ pushes, doubling the step
        // from 1e-9 of the λ1 = 2 angle, until F′ changes sign.
        let dir = -f0.f.signum();
        let (bound, kind) = if dir < 0.0 {
            self.theta_min_bound()
        } else {
            self.theta_max_bound()
        };
        let theta_ref = super::kinematics::theta_at_stretch(&self.design.geometry, 2.0);
        let mut near = 0.0;
        let mut h = 1e-9 * theta_ref;
        loop {
            let far = (dir * h).clamp(bound.min(0.0), bound.max(0.0));
            let p = f(far);
            if p.f.signum() != f0.f.signum() {
                let (lo, hi) = if dir < 0.0 { (far, near) } else { (near, far) };
                // F′ rises through its root (a stable rest): f(lo) < 0 < f(hi).
                // Solved once per design at the tightest tolerance a user
                // may ask for, so every solve's tolerance is met (or f64's
                // limit reached: BracketCollapsed).
                let tight = Options {
                    tol: Options::TOL_RANGE.0,
                    ..Options::default()
                };
                let r = find_root(f, lo, hi, 0.5 * (lo + hi), &tight);
                return (r.x, r.stop, None);
            }
            if !p.f.is_finite() {
                return (f64::NAN, Stop::Converged, None);
            }
            if far == bound {
                let at = RestAtBound {
                    theta_rad: bound,
                    lambda1: Kinematics::at(&self.design.geometry, bound).lambda1,
                    bound: kind,
                };
                return (f64::NAN, Stop::Converged, Some(at));
            }
            near = far;
            h *= 2.0;
        }
    }

    /// Evaluates every enabled effect at θ (any number type).
    pub fn evaluate<D: DualNum<f64> + Copy>(&self, theta: D) -> Evaluation<D> {
        let mut terms = [None; N_EFFECTS];
        let kinematics = self.each_term(theta, |e, t| terms[e as usize] = Some(t));
        Evaluation { kinematics, terms }
    }

    /// Evaluates every enabled energy at θ, in effect order, handing each
    /// term to `f` (counted as [`Model::evaluate`] counts): the loop of
    /// [`Model::evaluate`] without building the [`Evaluation`], whose
    /// array of dual-number terms (~0.5 KB for `Dual3`) was copied out per
    /// call. Sums over `f`'s terms in this order are the sums over
    /// `Evaluation::terms` bit for bit.
    #[inline]
    fn each_term<D: DualNum<f64> + Copy>(
        &self,
        theta: D,
        mut f: impl FnMut(Effect, Term<D>),
    ) -> Kinematics<D> {
        let kinematics = Kinematics::at(&self.design.geometry, theta);
        COUNTS.with(|c| {
            for e in self.scene.effects() {
                if let Some(t) = e.energy(&self.design, &self.design.effects, &kinematics) {
                    c[e as usize].set(c[e as usize].get() + 1);
                    f(e, t);
                }
            }
        });
        kinematics
    }

    /// Σ fixed and Σ per-V² parts of the enabled terms at θ: what
    /// `self.evaluate(theta).split()` returns, bit for bit, without the
    /// [`Evaluation`].
    pub fn split_at<D: DualNum<f64> + Copy>(&self, theta: D) -> Term<D> {
        let zero = D::from(0.0);
        let mut acc = Term {
            fixed: zero,
            per_v2: zero,
        };
        self.each_term(theta, |_, t| {
            acc = Term {
                fixed: acc.fixed + t.fixed,
                per_v2: acc.per_v2 + t.per_v2,
            }
        });
        acc
    }

    /// First and second θ-derivatives of the energy at θ.
    pub fn slope(&self, theta: f64) -> Slope {
        let mut out = Slope {
            fixed_d1: 0.0,
            fixed_d2: 0.0,
            per_v2_d1: 0.0,
            per_v2_d2: 0.0,
            scale_fixed: 0.0,
            scale_per_v2: 0.0,
            fixed_u: 0.0,
            per_v2_u: 0.0,
        };
        // Summed in effect order, as over `evaluate(..).terms`.
        self.each_term(Dual2_64::from_re(theta).derivative(), |_, t| {
            out.fixed_d1 += t.fixed.v1;
            out.fixed_d2 += t.fixed.v2;
            out.per_v2_d1 += t.per_v2.v1;
            out.per_v2_d2 += t.per_v2.v2;
            out.scale_fixed += t.fixed.v1.abs();
            out.scale_per_v2 += t.per_v2.v1.abs();
            out.fixed_u += t.fixed.re;
            out.per_v2_u += t.per_v2.re;
        });
        out
    }
}

/// The θ range a scene follows: the kinematic guards, narrowed by the
/// enabled effects' bounds (held with the model, so the rest state above
/// needs no analysis).
impl Model {
    /// Largest θ followed: where λ1 = LAMBDA1_MAX, or the lowest bound an
    /// enabled effect sets.
    pub fn theta_max(&self) -> f64 {
        self.theta_max_bound().0
    }

    /// [`Model::theta_max`] and what sets it.
    pub fn theta_max_bound(&self) -> (f64, ThetaBound) {
        let guard = theta_at_stretch(&self.design.geometry, LAMBDA1_MAX);
        let theta = self
            .scene
            .effects()
            .map(|e| e.theta_max(&self.design, &self.design.effects))
            .fold(guard, f64::min);
        let kind = if theta < guard {
            ThetaBound::Locking
        } else {
            ThetaBound::StretchGuard
        };
        (theta, kind)
    }

    /// Smallest θ followed (θ < 0: compression): where λ1 = LAMBDA1_MIN on
    /// the root the kinematics follow, or where that root ends if it never
    /// compresses so far, or the highest bound an enabled effect sets.
    pub fn theta_min(&self) -> f64 {
        self.theta_min_bound().0
    }

    /// [`Model::theta_min`] and what sets it.
    pub fn theta_min_bound(&self) -> (f64, ThetaBound) {
        let guard = theta_at_compression(&self.design.geometry, LAMBDA1_MIN);
        let theta = self
            .scene
            .effects()
            .map(|e| e.theta_min(&self.design, &self.design.effects))
            .fold(guard.theta, f64::max);
        let kind = if theta > guard.theta {
            ThetaBound::Locking
        } else if guard.arc_end {
            ThetaBound::ArcEnd
        } else {
            ThetaBound::StretchGuard
        };
        (theta, kind)
    }
}
