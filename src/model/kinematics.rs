//! Arc kinematics of the bent actuator (Eq. 1–4).
//!
//! The OPP film (length l_opp, inextensible) bends into an arc of central
//! angle θ and radius R = l_opp/θ. The mid-plane of the active layer lies
//! h_p0 + h_c0 + h_a/2 further from the centre, so its length l obeys Eq. 4:
//!
//!   l² − (l_opp + h_B0 θ) l − ½ h_a0 l_0 θ = 0,   λ1 = l/l_0, λ2 = 1, λ3 = 1/λ1.
//!
//! At small θ the textbook root and I1 − 3 = λ1² + λ2² + λ3² − 3 subtract
//! nearly equal numbers. Here instead:
//!
//! * l = (b + √(b² + 2 h_a0 l_0 θ))/2 with b = l_opp + h_B0 θ: a sum of
//!   non-negative terms for θ ≥ 0.
//! * l − l_0 = (h_B0 + ½ h_a0 l_0 / l) θ, read off the second line of Eq. 4,
//!   so ε = λ1 − 1 keeps full relative precision down to θ ~ 1e-300.
//! * I1 − 3 = (λ1 − 1/λ1)² = (ε(2 + ε)/(1 + ε))².
//!
//! All of it is generic over dual numbers, so derivatives in θ come exactly
//! from the same expressions (num-dual).

use num_dual::DualNum;

use super::geometry::Geometry;

/// Kinematic state at one θ. `D` is f64 or a dual number carrying dθ-derivatives.
#[derive(Clone, Copy, Debug)]
pub struct Kinematics<D> {
    /// Bending angle θ, rad (θ ≥ 0).
    pub theta: D,
    /// Deformed active-layer length l, m.
    pub l: D,
    /// ε = λ1 − 1, computed without cancellation.
    pub strain: D,
    /// λ1 = l/l_0.
    pub lambda1: D,
    /// I1 − 3 = (λ1 − 1/λ1)², ≥ 0.
    pub i1_minus_3: D,
}

impl<D: DualNum<f64> + Copy> Kinematics<D> {
    /// Solves Eq. 4 at angle `theta` (θ ≥ 0).
    pub fn at(g: &Geometry, theta: D) -> Self {
        let l0 = g.l0();
        let b = theta * g.h_b0() + g.l_opp;
        let q = theta * (2.0 * g.h_a0 * l0);
        let l = (b + (b * b + q).sqrt()) * 0.5;
        let strain = (l.recip() * (0.5 * g.h_a0 * l0) + g.h_b0()) * theta / l0;
        let lambda1 = strain + 1.0;
        let x = strain * (strain + 2.0) / lambda1;
        Kinematics {
            theta,
            l,
            strain,
            lambda1,
            i1_minus_3: x * x,
        }
    }

    /// λ1² = 1 + ε(2 + ε), without forming (1 + ε)² − 1 anywhere downstream.
    pub fn lambda1_sq(&self) -> D {
        self.strain * (self.strain + 2.0) + 1.0
    }
}

/// Inverse of Eq. 4: the angle at which the active layer reaches stretch
/// `lambda1` ≥ 1. From the second line of Eq. 4 with l = λ1 l_0:
/// θ = (l − l_opp)/(h_B0 + ½ h_a0 / λ1).
pub fn theta_at_stretch(g: &Geometry, lambda1: f64) -> f64 {
    (lambda1 - 1.0) * g.l0() / (g.h_b0() + 0.5 * g.h_a0 / lambda1)
}

/// Tip of the OPP film for a film clamped at the origin, initially along +x,
/// bending towards +y (the OPP film is on the concave side).
///
/// x = l_opp sin θ / θ, y = l_opp (1 − cos θ)/θ = 2 l_opp sin²(θ/2)/θ, both
/// finite at θ = 0. Returns (x, y, displacement from the flat tip), m.
pub fn tip(g: &Geometry, theta: f64) -> (f64, f64, f64) {
    let l = g.l_opp;
    if theta.abs() < 1e-4 {
        // Series to O(θ⁵): relative error below 1e-20 at |θ| < 1e-4.
        let t2 = theta * theta;
        let x = l * (1.0 - t2 / 6.0 + t2 * t2 / 120.0);
        let y = l * theta * (0.5 - t2 / 24.0);
        let dx = l * t2 * (1.0 / 6.0 - t2 / 120.0);
        return (x, y, dx.hypot(y));
    }
    let x = l * theta.sin() / theta;
    let s = (0.5 * theta).sin();
    let y = 2.0 * l * s * s / theta;
    (x, y, (l - x).hypot(y))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn geom() -> Geometry {
        crate::model::Params::default().validate().unwrap().geometry
    }

    #[test]
    fn satisfies_eq4() {
        let g = geom();
        for &theta in &[0.0, 1e-3, 0.5, 3.0, 20.0, 300.0] {
            let k = Kinematics::at(&g, theta);
            let l = k.l;
            let residual = l * l - (g.l_opp + g.h_b0() * theta) * l - 0.5 * g.h_a0 * g.l0() * theta;
            // Residual relative to the size of the l² term: rounding only.
            assert!(residual.abs() <= 1e-14 * l * l, "θ={theta}: {residual}");
            // Second line of Eq. 4: l = l_opp + (h_p0 + h_c0 + h_a0 λ3/2) θ.
            let line2 = g.l_opp + (g.h_b0() + 0.5 * g.h_a0 / k.lambda1) * theta;
            assert_relative_eq!(l, line2, max_relative = 1e-14);
            assert_relative_eq!(k.lambda1, l / g.l0(), max_relative = 1e-14);
        }
        assert_eq!(Kinematics::at(&g, 0.0).l, g.l_opp);
    }

    #[test]
    fn tiny_angles_keep_every_digit() {
        let g = geom();
        // At θ = 1e-12 the strain is ~2e-14: ε must still follow the
        // leading-order law ε ≈ (h_B0 + h_a0/2) θ / l0 to ~1e-12 relative.
        for &theta in &[1e-12, 1e-9, 1e-6] {
            let k = Kinematics::at(&g, theta);
            let lead = (g.h_b0() + 0.5 * g.h_a0) * theta / g.l0();
            // Next order term is O(ε²)/ε = O(θ) relative.
            assert_relative_eq!(k.strain, lead, max_relative = 10.0 * theta + 1e-15);
            // I1 − 3 ≈ 4ε² to relative O(ε).
            assert_relative_eq!(
                k.i1_minus_3,
                4.0 * lead * lead,
                max_relative = 10.0 * theta + 1e-14
            );
        }
    }

    #[test]
    fn textbook_forms_lose_the_digits_this_keeps() {
        // Documents why the rewriting matters: the naive I1 − 3 at θ = 1e-9
        // is mostly rounding noise.
        let g = geom();
        let k = Kinematics::at(&g, 1e-9);
        let lam = k.lambda1;
        let naive = lam * lam + 1.0 + 1.0 / (lam * lam) - 3.0;
        assert!((naive - k.i1_minus_3).abs() > 0.5 * k.i1_minus_3);
    }

    #[test]
    fn stretch_inverse() {
        let g = geom();
        for &lam in &[1.0, 1.001, 2.0, 50.0] {
            let th = theta_at_stretch(&g, lam);
            assert_relative_eq!(Kinematics::at(&g, th).lambda1, lam, max_relative = 1e-13);
        }
    }

    #[test]
    fn tip_positions() {
        let g = geom();
        let (x, y, d) = tip(&g, 0.0);
        assert_eq!((x, y, d), (g.l_opp, 0.0, 0.0));
        // Half turn: the tip is straight above the base at height 2R.
        let (x, y, _) = tip(&g, std::f64::consts::PI);
        assert!(x.abs() < 1e-17);
        assert_relative_eq!(
            y,
            2.0 * g.l_opp / std::f64::consts::PI,
            max_relative = 1e-15
        );
        // Series branch and closed form agree where they meet.
        let a = tip(&g, 0.99999e-4);
        let b = tip(&g, 1.00001e-4);
        assert_relative_eq!(a.2, b.2, max_relative = 1e-4);
    }
}
