//! The total potential energy of a scene (Eq. 17) and its θ-derivatives.
//!
//!   U(θ; V) = Σ_enabled U_effect(θ; V) = F(θ) + V² P(θ)
//!
//! F collects the V-independent terms (strain, bending), P the per-V² terms
//! (electric). Equilibrium (Eq. 18) is dU/dθ = F' + V² P' = 0.

use num_dual::{Dual2_64, DualNum};

use super::effects::{Effect, Term};
use super::kinematics::Kinematics;
use super::params::Design;
use super::scene::Scene;

/// A validated design together with the effects to simulate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Model {
    pub design: Design,
    pub scene: Scene,
}

/// Every enabled term at one θ; `None` for a disabled effect.
#[derive(Clone, Copy, Debug)]
pub struct Evaluation<D> {
    pub kinematics: Kinematics<D>,
    pub terms: [Option<Term<D>>; Effect::ALL.len()],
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
}

impl Model {
    /// Validates nothing: `design` is already validated.
    pub fn new(design: Design, scene: Scene) -> Self {
        Model { design, scene }
    }

    /// Evaluates every enabled effect at θ (any number type).
    pub fn evaluate<D: DualNum<f64> + Copy>(&self, theta: D) -> Evaluation<D> {
        let kinematics = Kinematics::at(&self.design.geometry, theta);
        let mut terms = [None; Effect::ALL.len()];
        for e in self.scene.effects() {
            terms[e as usize] = Some(e.energy(&self.design, &kinematics));
        }
        Evaluation { kinematics, terms }
    }

    /// First and second θ-derivatives of the energy at θ.
    pub fn slope(&self, theta: f64) -> Slope {
        let ev = self.evaluate(Dual2_64::from_re(theta).derivative());
        let mut out = Slope {
            fixed_d1: 0.0,
            fixed_d2: 0.0,
            per_v2_d1: 0.0,
            per_v2_d2: 0.0,
            scale_fixed: 0.0,
            scale_per_v2: 0.0,
        };
        for t in ev.terms.iter().flatten() {
            out.fixed_d1 += t.fixed.v1;
            out.fixed_d2 += t.fixed.v2;
            out.per_v2_d1 += t.per_v2.v1;
            out.per_v2_d2 += t.per_v2.v2;
            out.scale_fixed += t.fixed.v1.abs();
            out.scale_per_v2 += t.per_v2.v1.abs();
        }
        out
    }
}
