//! The Levenberg–Marquardt step, with no knowledge of what is fitted:
//! the weighted normal equations of a Jacobian, the damped step
//! (A + λ diag A) δ = −g, and the damping's update from the gain ratio
//! (Nielsen's rule: λ ← λ·max(1/3, 1 − (2ρ − 1)³) on success, λ ← λν,
//! ν ← 2ν on failure).
//!
//! A caller owns the loop and the model evaluations (the fit solves its
//! equilibria a slice at a time, `design::fit::Fitter`), and asks this for
//! each piece of algebra, so the operations are the same in the same order
//! however the work is sliced.
//!
//! Source: Madsen, Nielsen & Tingleff, *Methods for non-linear least
//! squares problems* (2004), §3.2 (the damped step, the gain ratio and
//! Nielsen's update of μ, here λ, scaled by diag A as Marquardt's).

use nalgebra::{DMatrix, DVector};

/// Past this λ no step lowers the cost any more: the noise floor.
pub const LAMBDA_MAX: f64 = 1e20;

/// The damping of a Levenberg–Marquardt run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Damping {
    /// λ, relative to diag A.
    pub lambda: f64,
    /// The factor λ grows by at the next failure.
    pub nu: f64,
}

impl Damping {
    /// Starts at λ = `lambda` (ν = 2).
    pub fn new(lambda: f64) -> Self {
        Damping { lambda, nu: 2.0 }
    }

    /// The step δ of (A + λ diag A) δ = −g, raising λ while that matrix
    /// is not positive definite; None once λ passes [`LAMBDA_MAX`].
    pub fn step(&mut self, a: &DMatrix<f64>, g: &DVector<f64>) -> Option<DVector<f64>> {
        let k = g.len();
        loop {
            let mut m = a.clone();
            for j in 0..k {
                m[(j, j)] += self.lambda * a[(j, j)];
            }
            match m.cholesky() {
                Some(ch) => return Some(ch.solve(&(-g))),
                None => {
                    if self.reject() {
                        return None;
                    }
                }
            }
        }
    }

    /// The decrease of the cost the quadratic model predicts for `delta`:
    /// δᵀ(λ diag A δ − g) (> 0 for a step from [`Damping::step`]).
    pub fn predicted(&self, a: &DMatrix<f64>, g: &DVector<f64>, delta: &DVector<f64>) -> f64 {
        (0..g.len())
            .map(|j| delta[j] * (self.lambda * a[(j, j)] * delta[j] - g[j]))
            .sum()
    }

    /// A step with gain ratio `rho` (actual over predicted decrease) was
    /// taken: λ falls.
    pub fn accept(&mut self, rho: f64) {
        self.lambda *= (1.0f64 / 3.0).max(1.0 - (2.0 * rho - 1.0).powi(3));
        self.nu = 2.0;
    }

    /// A step was refused: λ rises. True once it passes [`LAMBDA_MAX`].
    pub fn reject(&mut self) -> bool {
        self.lambda *= self.nu;
        self.nu *= 2.0;
        self.lambda > LAMBDA_MAX
    }
}

/// The weighted normal equations of Jacobian `jac` (n × k) with weights
/// `w` and residuals `r` (model − data): A = JᵀWJ and g = JᵀW r.
pub fn normal(
    jac: &DMatrix<f64>,
    w: &DVector<f64>,
    r: &DVector<f64>,
) -> (DMatrix<f64>, DVector<f64>) {
    let (n, k) = jac.shape();
    let wj = DMatrix::from_fn(n, k, |i, j| w[i] * jac[(i, j)]);
    let a = jac.transpose() * &wj;
    let g = wj.transpose() * r;
    (a, g)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// LM on y = exp(b·t) from b = 0: the steps and the damping alone
    /// find b (the residuals are exact, so χ² falls to rounding).
    #[test]
    fn fits_an_exponential_rate() {
        let t: Vec<f64> = (0..8).map(|i| i as f64 * 0.25).collect();
        let y: Vec<f64> = t.iter().map(|t| (0.7 * t).exp()).collect();
        let w = DVector::from_element(t.len(), 1.0);
        let cost = |b: f64| -> (DVector<f64>, f64) {
            let r =
                DVector::from_iterator(t.len(), t.iter().zip(&y).map(|(t, y)| (b * t).exp() - y));
            let c = r.dot(&r);
            (r, c)
        };
        let (mut b, mut d) = (0.0, Damping::new(1e-3));
        for _ in 0..50 {
            let (r, c) = cost(b);
            let jac = DMatrix::from_iterator(t.len(), 1, t.iter().map(|t| t * (b * t).exp()));
            let (a, g) = normal(&jac, &w, &r);
            let Some(delta) = d.step(&a, &g) else { break };
            let (_, ct) = cost(b + delta[0]);
            let rho = (c - ct) / d.predicted(&a, &g, &delta);
            if ct <= c && rho > 0.0 {
                b += delta[0];
                d.accept(rho);
            } else if d.reject() {
                break;
            }
        }
        // Rounding of the eight exponentials and their sum: 1e-12.
        assert!((b - 0.7).abs() < 1e-12, "{b}");
    }

    #[test]
    fn a_refused_step_raises_lambda_geometrically_and_stops_past_the_cap() {
        let mut d = Damping::new(1.0);
        let mut seen = vec![];
        while !d.reject() {
            seen.push(d.lambda);
        }
        // ν doubles after each refusal: λ = 2, 8, 64, … (λ_k = 2^(k(k+1)/2)).
        assert_eq!(&seen[..3], &[2.0, 8.0, 64.0]);
        assert!(d.lambda > LAMBDA_MAX);
        d.accept(1.0);
        assert_eq!(d.nu, 2.0);
    }

    #[test]
    fn normal_equations_are_jt_w_j_and_jt_w_r() {
        let jac = DMatrix::from_row_slice(3, 2, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        let w = DVector::from_row_slice(&[1.0, 2.0, 0.5]);
        let r = DVector::from_row_slice(&[1.0, 1.0, 2.0]);
        let (a, g) = normal(&jac, &w, &r);
        // By hand: A = Σ w_i J_iᵀ J_i, g = Σ w_i r_i J_iᵀ.
        assert_eq!(a, DMatrix::from_row_slice(2, 2, &[31.5, 41.0, 41.0, 54.0]));
        assert_eq!(g, DVector::from_row_slice(&[12.0, 16.0]));
    }
}
