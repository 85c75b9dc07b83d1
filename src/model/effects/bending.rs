//! Bending energy of the passive U-section (Eq. 16).
//!
//!   U_bend = ½ K θ²,   K = Y I_U / L
//!
//! with I_U from Eq. 15 and L the deformed length l(θ)
//! ([`BendLength::Deformed`], as printed) or the film length l_opp
//! ([`BendLength::Opp`]).

use num_dual::DualNum;

use super::Term;
use crate::model::kinematics::Kinematics;
use crate::model::params::{BendLength, Design};

pub(super) fn energy<D: DualNum<f64> + Copy>(d: &Design, k: &Kinematics<D>) -> Term<D> {
    let yi = d.y * d.section.inertia_u;
    let theta_sq = k.theta * k.theta;
    let u = match d.bend_len {
        BendLength::Deformed => theta_sq / k.l * (0.5 * yi),
        BendLength::Opp => theta_sq * (0.5 * yi / d.geometry.l_opp),
    };
    Term::fixed(u)
}
