//! Yeoh strain energy of the active layer (Eq. 5–6).
//!
//!   U_strain = l_0 w_c0 h_a0 Σ_{i=1..3} C_i (I1 − 3)^i,   J
//!
//! Only the active domain (chamber length × chamber width × h_a0) stores
//! strain energy. I1 − 3 comes from [`Kinematics`] in its cancellation-free
//! form, so U_strain ∝ θ² stays exact as θ → 0.

use num_dual::DualNum;

use super::Term;
use crate::model::kinematics::Kinematics;
use crate::model::params::Design;

pub(super) fn energy<D: DualNum<f64> + Copy>(d: &Design, k: &Kinematics<D>) -> Term<D> {
    let g = &d.geometry;
    let volume = g.l0() * g.w_c0 * g.h_a0;
    let [c1, c2, c3] = d.yeoh;
    let j = k.i1_minus_3;
    // Horner form of C1 J + C2 J² + C3 J³.
    let w = j * ((j * c3 + c2) * j + c1);
    Term::fixed(w * volume)
}
