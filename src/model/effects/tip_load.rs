//! A dead load at the tip of the OPP film (a gripper pressing on an
//! object):
//!
//!   U_load = F · y_tip(θ),   y_tip = l_opp (1 − cos θ)/θ
//!
//! The force F (key `F_tip`, mN, ≥ 0) acts perpendicular to the undeformed
//! actuator, opposing the bending. The film is inextensible, so it bends
//! with radius R = l_opp/θ and its tip rises y_tip = R(1 − cos θ).
//!
//! Source: the arc kinematics of Supplementary Note 1 (Eq. 1–4) with a
//! conservative load; the load is not in the SI. Assumptions: the load
//! stays perpendicular to the undeformed actuator (a dead load, not a
//! follower); the actuator stays an arc (no local kink at the tip); θ may
//! be negative: at V = 0 the load bends the actuator backwards and
//! compresses the active layer (λ1 < 1), and the branch starts from that
//! rest state.
//!
//! **Blocked force**: the tip force that holds θ = 0 at voltage V. At θ = 0
//! every SI term has zero slope except the electric one, so
//! F_b y′(0) + V² P′(0) = 0 with y′(0) = l_opp/2 and
//! P′(0) = −ε0 ε_r w_c0 (h_p0 + h_c0 + h_a0/2)/h_a0, giving
//!
//!   F_b = 2 ε0 ε_r w_c0 V² (h_p0 + h_c0 + h_a0/2) / (h_a0 l_opp).
//!
//! The model computes it from its own derivatives ([`crate::analysis::blocked_force`]),
//! so other V-independent terms with a slope at θ = 0 (weight) count too;
//! the closed form is the test.

use num_dual::DualNum;

use super::def::{settings, EffectDef, EnergyFn, Term};

pub struct TipLoad;

settings! {
    settings {
        /// Tip force opposing the bending, N.
        f_tip: "F_tip", "Tip force (opposing the bending)", "mN" * 1e-3, Drive,
            range [0.0, false, 10000.0], slider [0.0, 20.0, 0.01], default 0.0;
    }
    choices {}
}

/// (1 − cos θ)/θ, exact near θ = 0 (series) and generic over duals.
///
/// Not inlined: inlined into the f64 evaluation of `Model::state`, its
/// `sin` (an LLVM intrinsic, free to speculate) was hoisted out of this
/// effect's branch and called for every state of every scene.
#[inline(never)]
pub fn one_minus_cos_over<D: DualNum<f64> + Copy>(theta: D) -> D {
    if theta.re().abs() < 0.25 {
        // θ/2 − θ³/24 + θ⁵/720 − θ⁷/40320 + θ⁹/3628800 − θ¹¹/479001600:
        // the next term is below 1e-18 relative at |θ| < 0.25.
        let t2 = theta * theta;
        let c = [
            1.0 / 2.0,
            -1.0 / 24.0,
            1.0 / 720.0,
            -1.0 / 40320.0,
            1.0 / 3628800.0,
            -1.0 / 479001600.0,
        ];
        let mut acc = D::from(c[5]);
        for &k in c[..5].iter().rev() {
            acc = acc * t2 + k;
        }
        acc * theta
    } else {
        // 1 − cos θ = 2 sin²(θ/2): no cancellation.
        let s = (theta * 0.5).sin();
        s * s * 2.0 / theta
    }
}

impl EffectDef for TipLoad {
    const KEY: &'static str = "tip_load";
    const LABEL: &'static str = "U_load (F·y_tip, dead tip load)";
    const LEGEND: &'static str = "ΔU_load";
    const ENERGY_KEY: &'static str = ENERGY_KEY;
    type Input = Input;

    fn energy<D: DualNum<f64> + Copy>() -> Option<EnergyFn<Settings, D>> {
        Some(|c, s, k| Term::fixed(one_minus_cos_over(k.theta) * (s.f_tip * c.geometry.l_opp)))
    }
}

/// Energy key used in outputs: `U_load_J` (the name), not
/// `U_tip_load_J`.
pub const ENERGY_KEY: &str = "U_load_J";
