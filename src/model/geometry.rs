//! The actuator's geometry in SI units.

/// Geometry in SI units (m). l_0 = l_opp: the actuator starts flat.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geometry {
    pub l_opp: f64,
    pub h_p0: f64,
    pub h_c0: f64,
    pub h_a0: f64,
    pub w_c0: f64,
    pub w_m0: f64,
}

impl Geometry {
    /// Initial active length l_0 = l_opp, m.
    pub fn l0(&self) -> f64 {
        self.l_opp
    }
    /// h_B0 = h_p0 + h_c0 (Eq. 8), m.
    pub fn h_b0(&self) -> f64 {
        self.h_p0 + self.h_c0
    }
}
