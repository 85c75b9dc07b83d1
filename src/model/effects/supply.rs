//! The voltage supply and the drive, for the `dynamics` scene:
//!
//!   ideal (R_s = 0):  V_c = V_s(t)
//!   R_s > 0:          d(C(θ) V_c)/dt = (V_s − V_c)/R_s
//!   electric force    ½ V_c² C′(θ)   (the SI's −½CV² at V = V_c)
//!
//! with C(θ) the actuator's capacitance of Eq. 7 and the drive (key
//! `drive`): `step` V_s = V from t = 0; `sine` unipolar
//! V_s = V(1 − cos 2πft)/2; `square` V for the first half of each period,
//! 0 for the second (`f_Hz`). A simulation runs to `t_end_s`.
//!
//! Source: Eq. 7 of Supplementary Note 1 for C(θ); the series resistance
//! of a high-voltage amplifier's output and leads, charging the actuator
//! as an RC circuit (τ = R_s C).
//!
//! Assumptions: the capacitor has no leakage and its permittivity no
//! dispersion; the supply's own dynamics are one resistor; V is the
//! drive's amplitude (the page's V).

use num_dual::DualNum;

use super::def::{settings, EffectDef, EnergyFn, Options};

pub struct Supply;

settings! {
    settings {
        /// Series resistance, Ω (0: ideal supply).
        r_s: "R_s", "Series resistance (0: ideal)", "MΩ" * 1e6, Dynamics,
            range [0.0, false, 1e6], slider [0.0, 1000.0, 1.0], default 0.0;
        /// Drive frequency, Hz.
        f_hz: "f_Hz", "Drive frequency", "Hz", Dynamics,
            range [0.0, true, 1e4], slider [0.01, 50.0, 0.01], default 1.0,
            when "drive" in ["sine", "square"];
        /// Simulated time, s.
        t_end_s: "t_end_s", "Simulated time", "s", Dynamics,
            range [0.0, true, 1e4], slider [0.1, 20.0, 0.1], default 5.0;
    }
    choices {
        /// The drive's waveform.
        drive: Drive = "drive", "Drive", default Step;
    }
}

/// The drive's waveform.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Drive {
    Step,
    Sine,
    Square,
}

impl Options for Drive {
    const ALL: &'static [Self] = &[Drive::Step, Drive::Sine, Drive::Square];
    const OPTIONS: &'static [(&'static str, &'static str)] = &[
        ("step", "step: V from t = 0"),
        ("sine", "sine: V(1 − cos 2πft)/2"),
        ("square", "square: V, then 0, each half period"),
    ];
}

impl Drive {
    /// From its link key.
    pub fn from_key(k: &str) -> Option<Drive> {
        Drive::ALL.iter().copied().find(|d| d.key() == k)
    }

    /// V_s at t ≥ 0 for amplitude `v` and frequency `f`. `upper_half`
    /// gives the square wave's value on its half period as the limit
    /// from inside it (so an integrator step ending exactly on a switch
    /// sees the value of its own half).
    pub fn at(self, v: f64, f: f64, t: f64, upper_half: Option<bool>) -> f64 {
        match self {
            Drive::Step => v,
            Drive::Sine => {
                // 1 − cos x = 2 sin²(x/2): exact near t = 0.
                let s = (std::f64::consts::PI * f * t).sin();
                v * s * s
            }
            Drive::Square => {
                let on = upper_half.unwrap_or_else(|| (f * t).fract() < 0.5);
                if on {
                    v
                } else {
                    0.0
                }
            }
        }
    }
}

impl EffectDef for Supply {
    const KEY: &'static str = "supply";
    const LABEL: &'static str = "Supply and drive (step, sine, square; series R_s)";
    type Input = Input;

    /// The drive and its circuit, not a term of U.
    fn energy<D: DualNum<f64> + Copy>() -> Option<EnergyFn<Settings, D>> {
        None
    }
}
