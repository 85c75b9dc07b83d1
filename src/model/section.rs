//! Second moment of area of the U-shaped passive cross-section (Eq. 8–15).
//!
//! The section without the active domain: two margin strips A (width w_m0,
//! height h_B0 + h_a0) and the chamber-roof strip B (width w_c0, height
//! h_B0 = h_p0 + h_c0), with the water in the chamber counted as elastomer.
//! Heights are measured from the top (OPP side). Units: m, m², m⁴.

use super::geometry::Geometry;

/// Section properties of the U-shape, SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Section {
    /// A_A = w_m0 (h_B0 + h_a0), m² (Eq. 8).
    pub area_a: f64,
    /// G_A = (h_B0 + h_a0)/2, m (Eq. 8).
    pub centroid_a: f64,
    /// I_A = w_m0 (h_B0 + h_a0)³/12, m⁴ (Eq. 9).
    pub inertia_a: f64,
    /// A_B = w_c0 h_B0, m² (Eq. 10).
    pub area_b: f64,
    /// G_B = h_B0/2, m (Eq. 10).
    pub centroid_b: f64,
    /// I_B = w_c0 h_B0³/12, m⁴ (Eq. 11).
    pub inertia_b: f64,
    /// A_U = 2A_A + A_B, m² (Eq. 12).
    pub area_u: f64,
    /// G_U, centroid of the whole U, m (Eq. 12).
    pub centroid_u: f64,
    /// I_U = 2I'_A + I'_B about G_U, m⁴ (Eq. 13–15).
    pub inertia_u: f64,
}

impl Section {
    /// Evaluates Eq. 8–15. A_U > 0 always holds because w_c0 > 0 and
    /// h_B0 > 0 are enforced by validation.
    pub fn of(g: &Geometry) -> Self {
        let h_b0 = g.h_b0();
        let h_total = h_b0 + g.h_a0;
        let area_a = g.w_m0 * h_total;
        let centroid_a = 0.5 * h_total;
        let inertia_a = g.w_m0 * h_total.powi(3) / 12.0;
        let area_b = g.w_c0 * h_b0;
        let centroid_b = 0.5 * h_b0;
        let inertia_b = g.w_c0 * h_b0.powi(3) / 12.0;
        let area_u = 2.0 * area_a + area_b;
        let centroid_u = (2.0 * area_a * centroid_a + area_b * centroid_b) / area_u;
        // Parallel-axis shifts (Eq. 13, 14). G_A − G_U = A_B (G_A − G_B)/A_U
        // and G_U − G_B = 2A_A (G_A − G_B)/A_U are the same differences
        // written without subtracting two nearly equal centroids.
        let dg = centroid_a - centroid_b; // = h_a0/2 exactly, no cancellation
        let shift_a = area_b * dg / area_u;
        let shift_b = 2.0 * area_a * dg / area_u;
        let inertia_a_u = inertia_a + area_a * shift_a * shift_a;
        let inertia_b_u = inertia_b + area_b * shift_b * shift_b;
        Section {
            area_a,
            centroid_a,
            inertia_a,
            area_b,
            centroid_b,
            inertia_b,
            area_u,
            centroid_u,
            inertia_u: 2.0 * inertia_a_u + inertia_b_u,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn table2() -> Geometry {
        crate::model::Params::default().validate().unwrap().geometry
    }

    /// Hand calculation for Table 2 (mm): h_B0 = 1, A_A = 5·1.5 = 7.5,
    /// G_A = 0.75, I_A = 5·1.5³/12 = 1.40625, A_B = 20, G_B = 0.5,
    /// I_B = 20/12, A_U = 35, G_U = (2·7.5·0.75 + 20·0.5)/35 = 21.25/35,
    /// I_U = 2(1.40625 + 7.5(0.75 − G_U)²) + 20/12 + 20(G_U − 0.5)².
    #[test]
    fn table2_by_hand() {
        let s = Section::of(&table2());
        let mm4 = 1e-12;
        let g_u = 21.25 / 35.0;
        let i_u = 2.0 * (1.40625 + 7.5 * (0.75 - g_u) * (0.75 - g_u))
            + 20.0 / 12.0
            + 20.0 * (g_u - 0.5) * (g_u - 0.5);
        // Tolerance: a few ulps of the mm → m scaling and the sums.
        assert_relative_eq!(s.area_a, 7.5e-6, max_relative = 1e-14);
        assert_relative_eq!(s.inertia_a, 1.40625 * mm4, max_relative = 1e-14);
        assert_relative_eq!(s.area_u, 35e-6, max_relative = 1e-14);
        assert_relative_eq!(s.centroid_u, g_u * 1e-3, max_relative = 1e-14);
        assert_relative_eq!(s.inertia_u, i_u * mm4, max_relative = 1e-13);
    }

    #[test]
    fn no_margin_is_a_plain_rectangle() {
        let g = Geometry {
            w_m0: 0.0,
            ..table2()
        };
        let s = Section::of(&g);
        let h = g.h_b0();
        assert_relative_eq!(s.inertia_u, g.w_c0 * h * h * h / 12.0, max_relative = 1e-14);
        assert_relative_eq!(s.centroid_u, h / 2.0, max_relative = 1e-14);
    }

    #[test]
    fn matches_the_printed_difference_form() {
        // Eq. 13–14 as printed, with explicit centroid differences.
        let s = Section::of(&table2());
        let printed = 2.0 * (s.inertia_a + s.area_a * (s.centroid_a - s.centroid_u).powi(2))
            + s.inertia_b
            + s.area_b * (s.centroid_u - s.centroid_b).powi(2);
        assert_relative_eq!(s.inertia_u, printed, max_relative = 1e-12);
    }
}
