//! Weight and buoyancy of the actuator, as a line mass along the film:
//!
//!   U_weight = q ∫₀^l_opp y(s) ds = q l_opp² (θ − sin θ)/θ²
//!   q = g [ (ρ_e − ρ_m) A_e + (ρ_w − ρ_m) A_w + (ρ_opp − ρ_m) A_opp ]
//!
//! with y(s) = R(1 − cos(s/R)), R = l_opp/θ, the height of the film at arc
//! length s; A_e = 2 w_m0 (h_p0 + h_c0 + h_a0) + w_c0 (h_p0 + h_a0) the
//! elastomer, A_w = w_c0 h_c0 the water in the chamber (it counts as water,
//! ρ_w = 997 kg/m³), A_opp = (w_c0 + 2 w_m0) h_opp the film (Table 2:
//! h_opp = 20 µm). Gravity acts perpendicular to the undeformed actuator
//! and opposes the bending; the medium (`medium`: `water`, 997 kg/m³, or
//! `air`, 1.204 kg/m³) buoys every part.
//!
//! Source: the arc kinematics of Supplementary Note 1; weight is not in
//! the SI. Assumptions: line mass (the section's own thickness, a few mm,
//! is neglected against the arc); the arc shape is not changed by the
//! distributed load (only its energy enters); densities of 20 °C.
//! (θ − sin θ)/θ² is evaluated by its series near θ = 0, where the
//! difference would cancel.

use num_dual::DualNum;

use super::def::{settings, EffectDef, EnergyFn, Options, Term};
use crate::model::schema::Core;

pub struct Weight;

/// Standard gravity, m/s².
pub const G: f64 = 9.80665;
/// Water at 20 °C, kg/m³ (the chamber's fill, and the `water` medium).
pub const RHO_WATER: f64 = 997.0;
/// Air at 20 °C and 1 atm, kg/m³.
pub const RHO_AIR: f64 = 1.204;

/// The fluid around the actuator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Medium {
    Water,
    Air,
}

impl Medium {
    /// Its density, kg/m³.
    pub fn density(self) -> f64 {
        match self {
            Medium::Water => RHO_WATER,
            Medium::Air => RHO_AIR,
        }
    }
}

impl Options for Medium {
    const ALL: &'static [Self] = &[Medium::Water, Medium::Air];
    const OPTIONS: &'static [(&'static str, &'static str)] =
        &[("water", "water (997 kg/m³)"), ("air", "air (1.204 kg/m³)")];
}

settings! {
    settings {
        /// Elastomer density, kg/m³.
        // VHB 4905/4910: 0.96 g/cm³ (3M data sheet).
        rho_e: "rho_e", "Elastomer density", "kg/m³", Material,
            range [0.0, false, 5000.0], slider [500.0, 2000.0, 1.0], default 960.0;
        /// OPP film density, kg/m³.
        // Biaxially oriented polypropylene: 0.905 g/cm³.
        rho_opp: "rho_opp", "OPP film density", "kg/m³", Material,
            range [0.0, false, 5000.0], slider [500.0, 2000.0, 1.0], default 905.0;
        /// OPP film thickness, m.
        // Table 2: h_opp = 20 µm.
        h_opp: "h_opp", "OPP film thickness", "µm" * 1e-6, Geometry,
            range [0.0, false, 1000.0], slider [0.0, 100.0, 0.1], default 20.0;
    }
    choices {
        /// The surrounding medium.
        medium: Medium = "medium", "Surrounding medium", default Water;
    }
}

/// (θ − sin θ)/θ², exact near θ = 0 (series) and generic over duals.
///
/// Not inlined: inlined into the f64 evaluation of `Model::state`, its
/// `sin` (an LLVM intrinsic, free to speculate) was hoisted out of this
/// effect's branch and called for every state of every scene.
#[inline(never)]
pub fn theta_minus_sin_over_sq<D: DualNum<f64> + Copy>(theta: D) -> D {
    if theta.re().abs() < 0.5 {
        // Σ (−1)^k θ^(2k+1)/(2k+3)!, k = 0..8: the next term is below
        // 1e-19 relative at |θ| < 0.5.
        let t2 = theta * theta;
        let mut coef = [0.0; 9];
        let mut fact = 6.0; // 3!
        for (k, c) in coef.iter_mut().enumerate() {
            *c = if k % 2 == 0 { 1.0 } else { -1.0 } / fact;
            let n = (2 * k + 3) as f64;
            fact *= (n + 1.0) * (n + 2.0);
        }
        let mut acc = D::from(coef[8]);
        for &c in coef[..8].iter().rev() {
            acc = acc * t2 + c;
        }
        acc * theta
    } else {
        (theta - theta.sin()) / (theta * theta)
    }
}

/// Net weight per unit length q, N/m (negative: it floats).
pub fn line_weight(c: &Core, s: &Settings) -> f64 {
    let rho_m = s.medium.density();
    let (a_e, a_w, a_opp) = areas(c, s);
    G * ((s.rho_e - rho_m) * a_e + (RHO_WATER - rho_m) * a_w + (s.rho_opp - rho_m) * a_opp)
}

/// Cross-section areas of the elastomer, the chamber water and the OPP
/// film (A_e, A_w, A_opp), m² (the inertia effect uses them too).
pub fn areas(c: &Core, s: &Settings) -> (f64, f64, f64) {
    let g = &c.geometry;
    let a_e = 2.0 * g.w_m0 * (g.h_b0() + g.h_a0) + g.w_c0 * (g.h_p0 + g.h_a0);
    let a_w = g.w_c0 * g.h_c0;
    let a_opp = (g.w_c0 + 2.0 * g.w_m0) * s.h_opp;
    (a_e, a_w, a_opp)
}

impl EffectDef for Weight {
    const KEY: &'static str = "weight";
    const LABEL: &'static str = "U_weight (line mass, weight − buoyancy)";
    const LEGEND: &'static str = "ΔU_weight";
    type Input = Input;

    fn energy<D: DualNum<f64> + Copy>() -> Option<EnergyFn<Settings, D>> {
        Some(|c, s, k| {
            let l = c.geometry.l_opp;
            Term::fixed(theta_minus_sin_over_sq(k.theta) * (line_weight(c, s) * l * l))
        })
    }
}
