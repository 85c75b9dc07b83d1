//! A torsion spring at the root of the actuator:
//!
//!   U_root_spring = ½ k θ²,   k = k_root · 10⁻⁶ N·m/rad
//!
//! The stiffness k_root (key `k_root`, µN·m/rad, 0–10 000, default 0: no
//! spring) resists the bending angle θ, the angle the film's tip has turned
//! through relative to its root.
//!
//! Source: the linear torsion spring (Hooke's law in rotation: the moment
//! −kθ, whose work from rest is ½kθ²); the spring is not in the SI.
//! Assumptions: linear and massless, at rest at θ = 0, independent of V;
//! it acts in parallel with the U-section's bending stiffness (Eq. 16)
//! and changes no kinematics, so with `bend_len=opp` it adds k to
//! K = Y I_U / l_opp exactly.
//!
//! This is the worked example of docs/architecture.md, "Adding an
//! effect": this file and one line of the registry in `effects/mod.rs`
//! are all of it. It is built only with the cargo feature
//! `example-effect` and is in no built-in scene; a link reaches it with
//! `scene=custom&effects=strain,electric,bending,root_spring&k_root=…`.

use num_dual::DualNum;

use super::def::{settings, EffectDef, EnergyFn, Term};

pub struct RootSpring;

settings! {
    settings {
        /// Stiffness of the spring, N·m/rad.
        // The slider spans a few times the SI design's own stiffness
        // d²U/dθ² ≈ 48 µN·m/rad (Table 2, 5 kV); typed values go to 10 000.
        k_root: "k_root", "Root torsion spring stiffness", "µN·m/rad" * 1e-6, Material,
            range [0.0, false, 10000.0], slider [0.0, 200.0, 0.1], default 0.0;
    }
    choices {}
}

impl EffectDef for RootSpring {
    const KEY: &'static str = "root_spring";
    const LABEL: &'static str = "U_root_spring (½kθ², torsion spring at the root)";
    const LEGEND: &'static str = "ΔU_root_spring";
    type Input = Input;

    fn energy<D: DualNum<f64> + Copy>() -> Option<EnergyFn<Settings, D>> {
        Some(|_, s, k| Term::fixed(k.theta * k.theta * (0.5 * s.k_root)))
    }
}
