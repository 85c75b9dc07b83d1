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
//! The model computes it from its own derivatives ([`crate::model::Model::blocked_force`]),
//! so other V-independent terms with a slope at θ = 0 (weight) count too;
//! the closed form is the test.

use num_dual::DualNum;

use super::{EffectDef, Term};
use crate::model::kinematics::Kinematics;
use crate::model::params::{slot_index, slot_spec, Design, ParamSpec};

pub struct TipLoad;

const F_TIP: usize = slot_index("F_tip");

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
    const HAS_ENERGY: bool = true;
    const ENERGY_KEY: &'static str = ENERGY_KEY;
    const SETTINGS: &'static [ParamSpec] = &[slot_spec!(
        0,
        "F_tip",
        "Tip force (opposing the bending)",
        "mN",
        Drive,
        0.0,
        false,
        10000.0,
        0.0,
        20.0,
        0.01,
        0.0
    )];

    fn energy<D: DualNum<f64> + Copy>(d: &Design, k: &Kinematics<D>) -> Term<D> {
        let f = d.fx[F_TIP] * 1e-3;
        Term::fixed(one_minus_cos_over(k.theta) * (f * d.geometry.l_opp))
    }
}

/// Energy key used in outputs: `U_load_J` (the name), not
/// `U_tip_load_J`.
pub const ENERGY_KEY: &str = "U_load_J";

use crate::model::effects::Effect;
use crate::model::energy::Model;
use num_dual::Dual2_64;

impl Model {
    /// F′ of every V-independent term except the tip load, and P′, at θ.
    fn slopes_without_load(&self, theta: f64) -> (f64, f64) {
        let ev = self.evaluate(Dual2_64::from_re(theta).derivative());
        let (mut f1, mut p1) = (0.0, 0.0);
        for e in self.scene.energies().filter(|&e| e != Effect::TipLoad) {
            if let Some(t) = ev.terms[e as usize] {
                f1 += t.fixed.v1;
                p1 += t.per_v2.v1;
            }
        }
        (f1, p1)
    }

    /// The blocked force as F_b(V) = a + V² b: (a mN, b mN/V²), None
    /// unless the scene has `tip_load`.
    pub fn blocked_force_parts(&self) -> Option<(f64, f64)> {
        if !self.scene.has(Effect::TipLoad) {
            return None;
        }
        let (f1, p1) = self.slopes_without_load(0.0);
        let y1 = 0.5 * self.design.geometry.l_opp;
        Some((-f1 / y1 * 1e3, -p1 / y1 * 1e3))
    }

    /// The tip force that holds θ = 0 at voltage `v_kv`, mN (None unless
    /// the scene has `tip_load`): F_b = −(F′(0) + V² P′(0))/y_tip′(0), with
    /// y_tip′(0) = l_opp/2 and F′ every other V-independent term.
    pub fn blocked_force(&self, v_kv: f64) -> Option<f64> {
        if !self.scene.has(Effect::TipLoad) {
            return None;
        }
        let s = (v_kv * 1e3).powi(2);
        let (f1, p1) = self.slopes_without_load(0.0);
        Some(-(f1 + s * p1) / (0.5 * self.design.geometry.l_opp) * 1e3)
    }

    /// The work curve at voltage `v_kv`: the tip force F(θ) that holds each
    /// θ, from the blocked force at θ = 0 to F = 0 at the free angle
    /// `theta_free` (rad), `n` ≥ 2 points as (F mN, θ rad). On the arc the
    /// equilibrium F y′(θ) + F′(θ) + V² P′(θ) = 0 is explicit in F.
    pub fn force_curve(&self, v_kv: f64, theta_free: f64, n: usize) -> Vec<(f64, f64)> {
        let s = (v_kv * 1e3).powi(2);
        let l = self.design.geometry.l_opp;
        (0..n.max(2))
            .map(|i| {
                let theta = theta_free * i as f64 / (n.max(2) - 1) as f64;
                let (f1, p1) = self.slopes_without_load(theta);
                let dy = one_minus_cos_over(Dual2_64::from_re(theta).derivative()).v1 * l;
                (-(f1 + s * p1) / dy * 1e3, theta)
            })
            .collect()
    }
}
