//! Drag of the surrounding fluid on the moving film, for the `dynamics`
//! scene:
//!
//!   Q_drag = −½ ρ_f C_d B θ̇|θ̇| ∫₀ᴸ |a|³ ds,   B = w_c0 + 2 w_m0
//!
//! the generalised force (N·m) of a quadratic normal drag ½ρ_f C_d B u|u|
//! per unit length, with normal velocity u = a(s, θ) θ̇ of each strip
//! ([`crate::model::motion`]; a ≥ 0, so |a|³ = a³).
//!
//! Source: C_d = 2.0 (key `C_d`) is the drag coefficient of a flat plate
//! of large aspect ratio normal to a steady flow, 1.98–2.0 in Hoerner,
//! *Fluid-Dynamic Drag* (1965), ch. 3, and White, *Fluid Mechanics*,
//! Table 7.3 (2-D plate, C_D = 2.0); ρ_f is the `medium`'s density.
//!
//! Assumptions: quasi-steady drag strip by strip (no flow memory: the
//! vortices shed by an oscillating plate, and the history force, are not
//! modelled); tangential (skin) friction is neglected, as the film moves
//! mostly normal to itself; the Reynolds number is high enough for a
//! constant C_d (for Table 2 at 100°/s, Re = uB/ν ~ 10³).

use num_dual::DualNum;

use super::def::{settings, EffectDef, EnergyFn};
use super::weight;
use crate::model::motion::integrals;
use crate::model::schema::Core;

pub struct Drag;

settings! {
    settings {
        /// Drag coefficient (dimensionless).
        // Flat plate normal to the flow (Hoerner 1965): C_d = 2.0.
        c_d: "C_d", "Drag coefficient", "", Dynamics,
            range [0.0, false, 10.0], slider [0.0, 5.0, 0.01], default 2.0;
    }
    choices {}
}

/// Q_drag at θ and θ̇ (rad/s), N·m, in the medium of the weight effect's
/// settings `w`.
pub fn force<D: DualNum<f64> + Copy>(
    c: &Core,
    w: &weight::Settings,
    s: &Settings,
    theta: D,
    omega: f64,
) -> D {
    let g = &c.geometry;
    let b = g.w_c0 + 2.0 * g.w_m0;
    let q = integrals(g.l_opp, theta, true);
    q.a3 * (-0.5 * w.medium.density() * s.c_d * b * omega * omega.abs())
}

impl EffectDef for Drag {
    const KEY: &'static str = "drag";
    const LABEL: &'static str = "Drag (−½ρC_dBθ̇|θ̇|∫a³ds)";
    type Input = Input;

    /// A dissipative force of the motion, not a term of U.
    fn energy<D: DualNum<f64> + Copy>() -> Option<EnergyFn<Settings, D>> {
        None
    }
}
