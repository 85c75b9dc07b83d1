//! Electrostatic energy of the active layer (Eq. 7).
//!
//!   U_electric = −½ C V²,   C = ε0 ε_r l w_c / h_a = ε0 ε_r l_0 w_c0 λ1² / h_a0
//!
//! (λ2 = 1, λ3 = 1/λ1.) The sign is negative because the source does work
//! on the actuator. The term is returned per V² (see [`Term`]).

use num_dual::DualNum;

use super::Term;
use crate::model::kinematics::Kinematics;
use crate::model::params::{Design, EPS0};

/// Capacitance C(θ), F.
pub fn capacitance<D: DualNum<f64> + Copy>(d: &Design, k: &Kinematics<D>) -> D {
    let g = &d.geometry;
    k.lambda1_sq() * (EPS0 * d.eps_r * g.l0() * g.w_c0 / g.h_a0)
}

pub(super) fn energy<D: DualNum<f64> + Copy>(d: &Design, k: &Kinematics<D>) -> Term<D> {
    Term::per_v2(capacitance(d, k) * -0.5)
}
