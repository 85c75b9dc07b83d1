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
//! Bent backwards (θ < 0) the discriminant shrinks and vanishes at a finite
//! angle, where the two roots of Eq. 4 meet (λ1 = λ*, [`lambda1_arc_end`]):
//! the followed root reaches no stretch below λ*, so a compression bound
//! is placed with [`theta_at_compression`], never by inverting the second
//! line alone.
//!
//! All of it is generic over dual numbers, so derivatives in θ come exactly
//! from the same expressions (num-dual).

use num_dual::DualNum;

use super::geometry::Geometry;

/// Kinematic state at one θ. `D` is f64 or a dual number carrying dθ-derivatives.
#[derive(Clone, Copy, Debug)]
pub struct Kinematics<D> {
    /// Bending angle θ, rad (θ < 0: bent backwards, the active layer
    /// compressed; down to where the arc kinematics end, [`lambda1_arc_end`]).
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
    /// Solves Eq. 4 at angle `theta`, on the root that is l_opp at θ = 0
    /// (the larger one). For θ < 0 it exists down to the angle of
    /// [`lambda1_arc_end`]; past it the result is NaN.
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
///
/// Only for λ1 ≥ 1: in compression the same formula can land on the root
/// of Eq. 4 that [`Kinematics::at`] does not follow (see
/// [`theta_at_compression`]).
pub fn theta_at_stretch(g: &Geometry, lambda1: f64) -> f64 {
    debug_assert!(
        lambda1 >= 1.0,
        "theta_at_stretch is for λ1 ≥ 1, got {lambda1}"
    );
    theta_on_line2(g, lambda1)
}

/// The deformed active-layer thickness h_a = h_a0/λ1, m: the elastomer
/// is incompressible and plane (λ2 = 1, λ3 = 1/λ1, Eq. 5).
pub fn active_thickness(g: &Geometry, lambda1: f64) -> f64 {
    g.h_a0 / lambda1
}

/// θ(λ1) = (λ1 − 1) l_0 / (h_B0 + ½ h_a0/λ1), the second line of Eq. 4
/// solved for θ, on either root.
fn theta_on_line2(g: &Geometry, lambda1: f64) -> f64 {
    (lambda1 - 1.0) * g.l0() / (g.h_b0() + 0.5 * g.h_a0 / lambda1)
}

/// The smallest stretch the followed root of Eq. 4 reaches, λ*: where its
/// discriminant (l_opp + h_B0 θ)² + 2 h_a0 l_0 θ vanishes, the two roots
/// meet and, past it (more negative θ), Eq. 4 has no real root: the arc
/// kinematics end. On the followed root l ≥ (l_opp + h_B0 θ)/2, which with
/// l = λ l_0 and θ = θ(λ) reads 2λ² h_B0 + 2λ h_a0 − h_a0 ≥ 0; λ* is its
/// positive root, written without cancellation:
///
///   λ* = h_a0 / (h_a0 + √(h_a0² + 2 h_a0 h_B0)),   0 < λ* ≤ ½.
///
/// θ(λ) of the second line has its minimum there (dθ/dλ ∝ 2λ²h_B0 +
/// 2λh_a0 − h_a0), so θ(λ*) is the most negative angle the kinematics
/// reach.
pub fn lambda1_arc_end(g: &Geometry) -> f64 {
    g.h_a0 / (g.h_a0 + (g.h_a0 * (g.h_a0 + 2.0 * g.h_b0())).sqrt())
}

/// How far inside the arc's end a compression bound is kept, relative in
/// λ1. θ(λ) is flat at λ* (its minimum), so this gives up only ~1e-8 of
/// the angle, while the discriminant at the bound stays ~1e-8 of its
/// scale: √ of it, and the derivatives through it, keep ~8 digits instead
/// of dividing by rounding noise.
pub const ARC_END_MARGIN: f64 = 1e-4;

/// A compression bound λ1 < 1 placed on the root of Eq. 4 that
/// [`Kinematics::at`] follows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CompressionBound {
    /// The bound's angle, rad (≤ 0).
    pub theta: f64,
    /// The stretch there, on the followed root.
    pub lambda1: f64,
    /// The asked stretch lies past the arc's end (λ1 < λ*): the bound is
    /// where the kinematics end instead.
    pub arc_end: bool,
}

/// The angle at which the followed root of Eq. 4 compresses the active
/// layer to `lambda1` (< 1), or, when that stretch is never reached on it
/// (λ1 < λ*, [`lambda1_arc_end`]), the angle where the kinematics end
/// (kept [`ARC_END_MARGIN`] inside). The second line of Eq. 4 alone maps a
/// λ1 < λ* to an angle on the other root, where the followed stretch is
/// much larger.
pub fn theta_at_compression(g: &Geometry, lambda1: f64) -> CompressionBound {
    let end = lambda1_arc_end(g) * (1.0 + ARC_END_MARGIN);
    let arc_end = !(lambda1 >= end);
    let lambda1 = if arc_end { end } else { lambda1 };
    CompressionBound {
        theta: theta_on_line2(g, lambda1),
        lambda1,
        arc_end,
    }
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

    /// Short and thick (the design of a backward-bending report), Table 2,
    /// and a thin active layer under a thick top: λ* from 0.07 to 0.5.
    fn geometries() -> [Geometry; 3] {
        let mut short = geom();
        (short.l_opp, short.h_p0, short.h_c0, short.h_a0) =
            (5.14332e-3, 1.4745e-6, 3.34792e-6, 0.496186e-3);
        let mut thin = geom();
        (thin.h_p0, thin.h_a0) = (4.0e-3, 0.05e-3);
        [short, geom(), thin]
    }

    #[test]
    fn the_arc_ends_where_the_roots_of_eq4_meet() {
        for g in geometries() {
            let lam = lambda1_arc_end(&g);
            assert!(lam > 0.0 && lam <= 0.5, "λ* = {lam}");
            // λ* solves 2λ² h_B0 + 2λ h_a0 − h_a0 = 0 (to rounding of its terms).
            let q = 2.0 * lam * lam * g.h_b0() + 2.0 * lam * g.h_a0 - g.h_a0;
            assert!(q.abs() <= 1e-15 * g.h_a0, "{q}");
            // The discriminant vanishes there, relative to b², to rounding.
            let th = theta_on_line2(&g, lam);
            let b = g.l_opp + g.h_b0() * th;
            let disc = b * b + 2.0 * g.h_a0 * g.l0() * th;
            assert!(disc.abs() <= 1e-14 * b * b, "{disc} vs {}", b * b);
            // θ(λ) is smallest there: stretches either side map to larger θ.
            for f in [0.99, 1.01] {
                assert!(theta_on_line2(&g, lam * f) > th);
            }
            // Past it Eq. 4 has no root; just inside it does.
            assert!(Kinematics::at(&g, th * (1.0 + 1e-6)).l.is_nan());
            assert!(Kinematics::at(&g, th * (1.0 - 1e-6)).l.is_finite());
        }
    }

    #[test]
    fn compression_bounds_lie_on_the_followed_root() {
        for g in geometries() {
            let end = lambda1_arc_end(&g);
            for lam in [0.999, 0.9, 0.7, 0.55, 0.3, 0.1, 0.0562] {
                let b = theta_at_compression(&g, lam);
                let k = Kinematics::at(&g, b.theta);
                assert!(b.theta < 0.0);
                // The bound's stretch is the followed root's stretch there
                // (to the ~1e-8 the discriminant keeps at the arc's end).
                assert_relative_eq!(k.lambda1, b.lambda1, max_relative = 1e-6);
                if lam > end * (1.0 + ARC_END_MARGIN) {
                    assert!(!b.arc_end);
                    assert_relative_eq!(k.lambda1, lam, max_relative = 1e-12);
                } else {
                    // Never reached on this root: the bound is the arc's end.
                    assert!(b.arc_end);
                    assert_relative_eq!(b.lambda1, end, max_relative = 2.0 * ARC_END_MARGIN);
                }
            }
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
