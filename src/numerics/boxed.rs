//! Projected gradient ascent in a box lo ≤ y ≤ hi, with no knowledge of
//! what is maximised: the projection onto the box, the gradient projected
//! on it (the KKT measure: zero where the gradient points out of the box
//! at a bound) and the projected trial step of a backtracking line search.
//! The caller owns the loop and the evaluations (the optimiser evaluates
//! its objective a slice at a time, `design::optimize::Optimizer`).
//!
//! Source: Bertsekas, *Nonlinear Programming* (2nd ed., 1999), §2.3
//! (gradient projection with the Armijo rule along the projection arc).

/// Clamps `y` into the box [lo, hi] component by component.
pub fn project(y: &mut [f64], lo: &[f64], hi: &[f64]) {
    for (yi, (lo, hi)) in y.iter_mut().zip(lo.iter().zip(hi)) {
        *yi = yi.clamp(*lo, *hi);
    }
}

/// The ascent gradient `g` at `y` projected on the box: each component
/// zeroed where `y` sits at a bound and `g` points out of the box.
pub fn projected_gradient(y: &[f64], g: &[f64], lo: &[f64], hi: &[f64]) -> Vec<f64> {
    (0..y.len())
        .map(|i| {
            if (y[i] <= lo[i] && g[i] < 0.0) || (y[i] >= hi[i] && g[i] > 0.0) {
                0.0
            } else {
                g[i]
            }
        })
        .collect()
}

/// The trial point of an ascent step `t` along `g` from `y`, projected on
/// the box, and the first-order increase gᵀ(y_t − y) it promises; None if
/// the projection leaves it where it is (no component moves more than
/// 1e-12).
pub fn projected_step(
    y: &[f64],
    g: &[f64],
    t: f64,
    lo: &[f64],
    hi: &[f64],
) -> Option<(Vec<f64>, f64)> {
    let k = y.len();
    let mut yn: Vec<f64> = (0..k).map(|i| y[i] + t * g[i]).collect();
    project(&mut yn, lo, hi);
    let moved = (0..k).fold(0.0f64, |a, i| a.max((yn[i] - y[i]).abs()));
    if moved <= 1e-12 {
        return None;
    }
    let dec: f64 = (0..k).map(|i| g[i] * (yn[i] - y[i])).sum();
    Some((yn, dec))
}

#[cfg(test)]
mod tests {
    use super::*;

    const LO: [f64; 2] = [0.0, 0.0];
    const HI: [f64; 2] = [1.0, 1.0];

    #[test]
    fn a_gradient_out_of_the_box_at_a_bound_is_zeroed_and_one_into_it_kept() {
        assert_eq!(
            projected_gradient(&[1.0, 0.5], &[2.0, 3.0], &LO, &HI),
            [0.0, 3.0]
        );
        assert_eq!(
            projected_gradient(&[1.0, 0.0], &[-2.0, -3.0], &LO, &HI),
            [-2.0, 0.0]
        );
    }

    #[test]
    fn a_step_is_projected_and_its_promised_increase_counts_only_the_move() {
        // From (0.5, 0.5) along (1, 1) with t = 1: y_t = (1, 1) after the
        // clamp, so gᵀ(y_t − y) = 0.5 + 0.5.
        let (yn, dec) = projected_step(&[0.5, 0.5], &[1.0, 1.0], 1.0, &LO, &HI).unwrap();
        assert_eq!(yn, [1.0, 1.0]);
        assert_eq!(dec, 1.0);
        // Pinned at a corner by a gradient pointing out: no move.
        assert!(projected_step(&[1.0, 1.0], &[1.0, 1.0], 1.0, &LO, &HI).is_none());
    }

    #[test]
    fn ascent_with_halving_finds_a_concave_maximum_inside_and_on_the_box() {
        // f = −(y0 − 0.3)² − (y1 − 2)²: the maximum in the box is (0.3, 1),
        // where the projected gradient vanishes though ∂f/∂y1 = 2 > 0.
        let f = |y: &[f64]| -(y[0] - 0.3).powi(2) - (y[1] - 2.0).powi(2);
        let grad = |y: &[f64]| vec![-2.0 * (y[0] - 0.3), -2.0 * (y[1] - 2.0)];
        let mut y = vec![0.9, 0.1];
        for _ in 0..100 {
            let g = grad(&y);
            let mut t = 1.0;
            while let Some((yn, dec)) = projected_step(&y, &g, t, &LO, &HI) {
                if f(&yn) >= f(&y) + 1e-4 * dec {
                    y = yn;
                    break;
                }
                t *= 0.5;
            }
        }
        // The iteration converges linearly to rounding: 1e-12.
        assert!((y[0] - 0.3).abs() < 1e-12 && y[1] == 1.0, "{y:?}");
        let pg = projected_gradient(&y, &grad(&y), &LO, &HI);
        assert!(pg.iter().all(|g| g.abs() < 1e-11), "{pg:?}");
    }
}
