//! Named designs for the preset menu. Each is Table 2 with a few changes,
//! so a teacher can show what one change does.

use crate::model::params::TABLE2;
use crate::model::Params;

/// A named design.
pub struct Preset {
    /// Stable key (the menu's option value).
    pub key: &'static str,
    /// What the menu shows.
    pub label: &'static str,
    pub params: Params,
}

/// The menu, Table 2 first.
pub const PRESETS: &[Preset] = &[
    Preset {
        key: "table2",
        label: "Table 2 (SI design, 5 kV)",
        params: TABLE2,
    },
    Preset {
        key: "thin-active",
        label: "Thin active layer (h_a0 = 0.25 mm)",
        params: Params {
            h_a0: 0.25,
            ..TABLE2
        },
    },
    Preset {
        key: "stiff",
        label: "Stiff elastomer (Y, C1..C3 × 3)",
        params: Params {
            y: 0.78,
            c1: 0.042210,
            c2: -5.5479e-4,
            c3: 1.2126e-5,
            ..TABLE2
        },
    },
    Preset {
        key: "long",
        label: "Long actuator (l_opp = 120 mm)",
        params: Params {
            l_opp: 120.0,
            ..TABLE2
        },
    },
];
