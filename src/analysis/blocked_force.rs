//! The blocked force at the tip: the dead load F_tip that holds the film
//! flat at a voltage ([`crate::model::effects::tip_load`] describes it), and
//! the force–θ curve, from the model's own derivatives.

use crate::model::effects::tip_load::one_minus_cos_over;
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
