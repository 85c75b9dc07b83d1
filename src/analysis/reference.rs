//! A true reference θ for the current design: the equilibrium dU/dθ = 0
//! solved in double-double arithmetic (~106 bits, ~32 digits) through the
//! effects' own generic energy code.
//!
//! [`Model::reference`] runs Newton on dU/dθ = F′ + V²P′, safeguarded by
//! bisection, with dU/dθ and d²U/dθ² from `Dual2<Dd, f64>` ([`crate::numerics::dd`])
//! evaluated by the unchanged [`Model::evaluate`]. It starts from an f64
//! solution, brackets it within ±1e-6 relative (widened tenfold as often as
//! needed, never past [`Model::theta_min`]/[`Model::theta_max`]) and stops
//! when a Newton step is below 1e-28 relative: from the f64 solver's ~1e-12
//! that is two or three steps.
//!
//! ## Why it is trustworthy
//!
//! * **Same equations.** Every effect, the kinematics (Eq. 4 in its
//!   cancellation-free form) and the split U = F + V²P are the model's own
//!   code, instantiated with another number type. Nothing is re-derived, so
//!   the reference covers every effect (hyperelastic models, tip load,
//!   weight, …) and any effect added later, for free.
//! * **~106-bit arithmetic.** Every operation on θ-dependent quantities is
//!   double-double: the rounding in dU/dθ is ~1e-32 of the force scale
//!   Σ|dUᵢ/dθ|, some 16 orders below f64's ~1e-16, so the root is fixed to
//!   ~1e-30 relative wherever d²U/dθ² is not tiny (near the fold it loses
//!   what every method loses, a factor of the conditioning, still leaving
//!   over 25 digits at 0.999 of the fold voltage). Division, reciprocal and
//!   square root carry a Newton correction (twofloat's own division is
//!   only ~1e-18 accurate).
//! * **Inputs.** V (volts, f64) and the design's parameters (f64, SI) are
//!   taken as exact; V² is formed in dd.
//!
//! ## Where it is not
//!
//! * **Constants the effects form in f64.** Before θ enters, the effect
//!   code combines parameters in plain f64: l₀w_c0h_a0 (strain volume),
//!   ε0εr l₀w_c0/h_a0 (capacitance), ½Y·I_U (bending), h_p0 + h_c0 and
//!   2h_a0l₀, ½h_a0l₀ (kinematics), F·l_opp (tip load), the line weight.
//!   Each is rounded once (≤ ½ ulp), so the reference is the exact root of
//!   a design perturbed by a few ulps in those combinations: against an
//!   equation written with exact parameter products (tests/common) it
//!   agrees to ~1e-16 relative, not ~1e-30. This is a backward error far
//!   below any parameter's physical uncertainty and below the f64 solver's
//!   own error at any tolerance it accepts (≥ 1e-15), and it is the same
//!   perturbation the f64 solver sees, so |θ_f64 − θ_ref| measures the
//!   solver and f64 rounding alone. `tests/reference.rs` shows both: the
//!   ~1e-16 gap to tests/common, and ≤ 1e-25 agreement with an independent
//!   dd solve fed the same f64-rounded combinations.
//! * **Series with f64 coefficients.** The tip load's (1 − cos θ)/θ and the
//!   weight's (θ − sin θ)/θ² switch to Taylor series with f64 coefficients
//!   at small |θ| (< 0.25 and < 0.5 rad); there the energy itself is exact
//!   only to ~1e-17 relative, which moves θ by about that much.
//! * **Functions.** The effects use `sqrt`, division and reciprocal
//!   (Newton-corrected, ~1e-32), `sin` (tip load and weight, |θ| ≥ 0.25
//!   rad) and `ln_1p` (Gent). twofloat's own `sin`/`ln_1p` are only
//!   ~1e-21/1e-12 accurate, so [`crate::numerics::dd`] implements them (and `exp`,
//!   `ln`, `cos`); measured ≤ 1e-31 there against independent series, not
//!   proven. A new effect calling an inverse trigonometric or hyperbolic
//!   function would get twofloat's unmeasured one.
//! * **Which root.** It refines the root bracketed around `near_theta`; it
//!   does not decide which equilibrium is the branch's (the f64 solver
//!   does). With a bracket that never changes sign it returns None.
//!
//! Cost: 4–5 dd evaluations per reference (3 to bracket, 1–2 Newton
//! steps): ~4.1 on average over the SI cases of `tests/reference.rs`, in
//! ~2.5× the time of a cold f64 solve (release build; both printed by
//! its tests). The evaluations count in
//! the effect counters of [`crate::model::energy::counts`] like any other.

use num_dual::Dual2;

use crate::model::energy::Model;
use crate::numerics::dd::Dd;

/// The double-double equilibrium θ (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference {
    /// θ rounded to the nearest f64, rad.
    pub theta_rad: f64,
    /// The low word: θ = theta_rad + theta_dd_lo exactly (in dd).
    pub theta_dd_lo: f64,
    /// Newton/bisection steps.
    pub iterations: u32,
    /// dd evaluations of dU/dθ and d²U/dθ² (bracketing included).
    pub evaluations: u32,
}

impl Reference {
    /// θ as a double-double, rad.
    pub fn theta_dd(&self) -> Dd {
        Dd::new(self.theta_rad, self.theta_dd_lo)
    }
}

/// dU/dθ, d²U/dθ² and the force scale Σ|dUᵢ/dθ| at one θ, in dd.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlopeDd {
    pub d1: Dd,
    pub d2: Dd,
    pub scale: Dd,
}

/// Relative step below which Newton has converged.
const STEP_TOL: f64 = 1e-28;

impl Model {
    /// dU/dθ, d²U/dθ² and Σ|dUᵢ/dθ| at `theta` and V = `v_volts`, in
    /// double-double, through the effects' own code.
    pub fn slope_dd(&self, theta: Dd, v_volts: f64) -> SlopeDd {
        let v = Dd::from(v_volts);
        let s = v * v;
        let ev = self.evaluate(Dual2::<Dd, f64>::from_re(theta).derivative());
        let mut out = SlopeDd {
            d1: Dd::ZERO,
            d2: Dd::ZERO,
            scale: Dd::ZERO,
        };
        for t in ev.terms.iter().flatten() {
            out.d1 += t.fixed.v1 + t.per_v2.v1 * s;
            out.d2 += t.fixed.v2 + t.per_v2.v2 * s;
            out.scale += t.fixed.v1.abs() + t.per_v2.v1.abs() * s;
        }
        out
    }

    /// The equilibrium at `v_kv` in double-double, refined from the f64
    /// solution `near_theta` (rad; e.g. [`Model::solve`]'s θ). None if no
    /// sign change of dU/dθ (rising through zero) is found around it.
    pub fn reference(&self, v_kv: f64, near_theta: f64) -> Option<Reference> {
        if !near_theta.is_finite() {
            return None;
        }
        let v = v_kv * 1e3;
        let mut evaluations = 0u32;
        let mut f = |x: Dd| {
            evaluations += 1;
            self.slope_dd(x, v)
        };
        let (tmin, tmax) = (self.theta_min(), self.theta_max());
        let x0 = Dd::from(near_theta);
        let p0 = f(x0);
        if p0.d1.is_zero() {
            return Some(Reference {
                theta_rad: near_theta,
                theta_dd_lo: 0.0,
                iterations: 0,
                evaluations: 1,
            });
        }
        // Bracket [lo, hi] with dU/dθ(lo) < 0 < dU/dθ(hi), around x0.
        let unit = if near_theta != 0.0 {
            near_theta.abs()
        } else {
            crate::model::kinematics::theta_at_stretch(&self.design.geometry, 2.0)
        };
        let mut w = 1e-6;
        let (mut lo, mut hi) = loop {
            let a = (near_theta - w * unit).max(tmin);
            let b = (near_theta + w * unit).min(tmax);
            let (fa, fb) = (f(Dd::from(a)).d1, f(Dd::from(b)).d1);
            if fa < 0.0 && fb > 0.0 {
                break (Dd::from(a), Dd::from(b));
            }
            if (a == tmin && b == tmax) || w >= 1.0 || !fa.is_finite() || !fb.is_finite() {
                return None;
            }
            w *= 10.0;
        };
        // Newton from x0 (inside the bracket), bisecting when a step would
        // leave it or the curvature is not positive.
        let (mut x, mut p) = if x0 > lo && x0 < hi {
            (x0, p0)
        } else {
            let m = (lo + hi) * 0.5;
            (m, f(m))
        };
        let mut iterations = 0u32;
        for _ in 0..200 {
            iterations += 1;
            if p.d1 < 0.0 {
                lo = x;
            } else {
                hi = x;
            }
            let newton = x - p.d1 / p.d2;
            let (next, was_newton) = if p.d2 > 0.0 && newton > lo && newton < hi {
                (newton, true)
            } else {
                ((lo + hi) * 0.5, false)
            };
            let step = (next - x).abs();
            x = next;
            let width = hi - lo;
            if (was_newton && step.hi() <= STEP_TOL * x.abs().hi())
                || width.hi() <= STEP_TOL * x.abs().hi()
            {
                break;
            }
            p = f(x);
            if p.d1.is_zero() {
                break;
            }
        }
        Some(Reference {
            theta_rad: x.hi(),
            theta_dd_lo: x.lo(),
            iterations,
            evaluations,
        })
    }
}
