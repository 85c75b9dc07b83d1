//! Design parameters: the one schema that the UI, share links and the CLI use.
//!
//! Keys and units (Supplementary Table 2 gives the defaults):
//!
//! | key        | symbol   | unit | meaning                                   |
//! |------------|----------|------|-------------------------------------------|
//! | `V`        | V        | kV   | applied voltage                           |
//! | `l_opp`    | l_opp    | mm   | OPP film length (= initial active length l_0) |
//! | `h_p0`     | h_p0     | mm   | top elastomer layer thickness             |
//! | `h_c0`     | h_c0     | mm   | intermediate (chamber) layer thickness    |
//! | `h_a0`     | h_a0     | mm   | bottom (active) layer thickness           |
//! | `w_c0`     | w_c0     | mm   | chamber width                             |
//! | `w_m0`     | w_m0     | mm   | margin width (each side)                  |
//! | `eps_r`    | ε_r      | –    | relative permittivity of the elastomer    |
//! | `c1..c3`   | C_1..C_3 | MPa  | Yeoh constants (Eq. 5)                    |
//! | `Y`        | Y        | MPa  | Young's modulus for bending (Eq. 16)      |
//! | `bend_len` |          |      | `deformed` (l(θ), as printed) or `opp`    |
//!
//! [`Params`] holds values in these user units. [`Params::validate`] checks
//! every field against [`SPECS`] and yields a [`Design`] in SI units.

use serde::{Deserialize, Serialize};
use std::fmt;

use super::section::Section;

/// Permittivity of free space as given in Supplementary Table 2, F/m.
pub const EPS0: f64 = 8.85e-12;

/// Which length divides the rotational stiffness K = Y·I_U / l of Eq. 16.
///
/// The SI prints `l`, the deformed length l(θ) of the active layer
/// ([`BendLength::Deformed`], the default). Reading it as the fixed film
/// length l_opp ([`BendLength::Opp`]) makes U_bend an exact quadratic in θ;
/// with l(θ) the stiffness softens as the layer stretches, and for large θ
/// U_bend grows only linearly in θ.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum BendLength {
    #[default]
    Deformed,
    Opp,
}

impl BendLength {
    /// The link/CLI spelling.
    pub fn key(self) -> &'static str {
        match self {
            BendLength::Deformed => "deformed",
            BendLength::Opp => "opp",
        }
    }

    /// Parses the link/CLI spelling.
    pub fn parse(s: &str) -> Result<Self, ParamError> {
        match s {
            "deformed" => Ok(BendLength::Deformed),
            "opp" => Ok(BendLength::Opp),
            _ => Err(ParamError::new(
                "bend_len",
                s,
                "must be `deformed` or `opp`".to_string(),
            )),
        }
    }
}

/// A design in user units (kV, mm, MPa). Field names serialize as the keys.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Applied voltage, kV.
    #[serde(rename = "V")]
    pub v_kv: f64,
    /// OPP film length, mm. Also the initial active length l_0 (flat start).
    pub l_opp: f64,
    /// Top elastomer layer thickness, mm.
    pub h_p0: f64,
    /// Intermediate (chamber) layer thickness, mm.
    pub h_c0: f64,
    /// Bottom (active) layer thickness, mm.
    pub h_a0: f64,
    /// Chamber width, mm.
    pub w_c0: f64,
    /// Margin width on each side of the chamber, mm.
    pub w_m0: f64,
    /// Relative permittivity, dimensionless.
    pub eps_r: f64,
    /// Yeoh constant C_1, MPa.
    pub c1: f64,
    /// Yeoh constant C_2, MPa.
    pub c2: f64,
    /// Yeoh constant C_3, MPa.
    pub c3: f64,
    /// Young's modulus used for bending, MPa.
    #[serde(rename = "Y")]
    pub y: f64,
    /// Length in the bending stiffness of Eq. 16.
    pub bend_len: BendLength,
}

/// Supplementary Table 2, at V = 5 kV (the SI gives no voltage; 5 kV bends
/// the default design by about 41°).
pub const TABLE2: Params = Params {
    v_kv: 5.0,
    l_opp: 60.0,
    h_p0: 0.5,
    h_c0: 0.5,
    h_a0: 0.5,
    w_c0: 20.0,
    w_m0: 5.0,
    eps_r: 3.21,
    c1: 0.014070,
    c2: -1.8493e-4,
    c3: 4.042e-6,
    y: 0.26,
    bend_len: BendLength::Deformed,
};

impl Default for Params {
    /// [`TABLE2`].
    fn default() -> Self {
        TABLE2
    }
}

/// Which control group a parameter belongs to in the UI.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Group {
    Drive,
    Geometry,
    Material,
}

/// Schema of one numeric parameter.
#[derive(Clone, Copy, Debug)]
pub struct ParamSpec {
    /// Key used in links, JSON and the CLI.
    pub key: &'static str,
    /// Human description.
    pub label: &'static str,
    /// Unit as shown to users ("" for dimensionless).
    pub unit: &'static str,
    pub group: Group,
    /// Lowest valid value; `min_exclusive` says whether it is itself invalid.
    pub min: f64,
    pub min_exclusive: bool,
    /// Highest valid value (inclusive).
    pub max: f64,
    /// Slider range and step. The slider's range may be narrower than the
    /// valid range: typed values outside it are still accepted.
    pub slider_min: f64,
    pub slider_max: f64,
    pub step: f64,
    pub get: fn(&Params) -> f64,
    pub set: fn(&mut Params, f64),
}

impl ParamSpec {
    /// The default value of this parameter.
    pub fn default_value(&self) -> f64 {
        (self.get)(&Params::default())
    }

    /// Checks one value against the range, naming the key on failure.
    pub fn check(&self, v: f64) -> Result<f64, ParamError> {
        let ok = v.is_finite()
            && v <= self.max
            && if self.min_exclusive {
                v > self.min
            } else {
                v >= self.min
            };
        if ok {
            Ok(v)
        } else {
            Err(ParamError::new(self.key, &fmt_num(v), self.range_text()))
        }
    }

    /// "must be > 0 and ≤ 5 mm"
    pub fn range_text(&self) -> String {
        let lo = if self.min_exclusive { ">" } else { "≥" };
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        format!(
            "must be {lo} {} and ≤ {}{unit}",
            fmt_num(self.min),
            fmt_num(self.max)
        )
    }

    /// Parses text (as typed or as found in a link) and checks the range.
    pub fn parse(&self, text: &str) -> Result<f64, ParamError> {
        let t = text.trim();
        match t.parse::<f64>() {
            Ok(v) => self.check(v),
            Err(_) => Err(ParamError::new(
                self.key,
                t,
                format!("not a number; {}", self.range_text()),
            )),
        }
    }
}

/// Shortest text that parses back to the same f64.
pub fn fmt_num(v: f64) -> String {
    if v.is_nan() {
        return "NaN".into();
    }
    if v.is_infinite() {
        return if v > 0.0 { "inf".into() } else { "-inf".into() };
    }
    // Rust's Display for f64 is the shortest round-trip representation.
    format!("{v}")
}

macro_rules! spec {
    ($key:literal, $field:ident, $label:literal, $unit:literal, $group:ident,
     $min:expr, $excl:expr, $max:expr, $smin:expr, $smax:expr, $step:expr) => {
        ParamSpec {
            key: $key,
            label: $label,
            unit: $unit,
            group: Group::$group,
            min: $min,
            min_exclusive: $excl,
            max: $max,
            slider_min: $smin,
            slider_max: $smax,
            step: $step,
            get: |p| p.$field,
            set: |p, v| p.$field = v,
        }
    };
}

/// Every numeric parameter, in display order. Ranges: thicknesses span
/// 1 µm to 5 mm, lengths 1 mm to 1 m; material constants may take either
/// sign where the Yeoh fit allows it (C_2 is negative for VHB).
pub const SPECS: &[ParamSpec] = &[
    spec!(
        "V",
        v_kv,
        "Applied voltage",
        "kV",
        Drive,
        0.0,
        false,
        100.0,
        0.0,
        30.0,
        0.01
    ),
    spec!(
        "l_opp",
        l_opp,
        "OPP film length",
        "mm",
        Geometry,
        1.0,
        false,
        1000.0,
        10.0,
        200.0,
        0.1
    ),
    spec!(
        "h_p0",
        h_p0,
        "Top layer thickness",
        "mm",
        Geometry,
        0.001,
        false,
        5.0,
        0.001,
        5.0,
        0.001
    ),
    spec!(
        "h_c0",
        h_c0,
        "Chamber layer thickness",
        "mm",
        Geometry,
        0.001,
        false,
        5.0,
        0.001,
        5.0,
        0.001
    ),
    spec!(
        "h_a0",
        h_a0,
        "Active layer thickness",
        "mm",
        Geometry,
        0.001,
        false,
        5.0,
        0.001,
        5.0,
        0.001
    ),
    spec!(
        "w_c0",
        w_c0,
        "Chamber width",
        "mm",
        Geometry,
        0.1,
        false,
        1000.0,
        1.0,
        100.0,
        0.1
    ),
    spec!(
        "w_m0",
        w_m0,
        "Margin width",
        "mm",
        Geometry,
        0.0,
        false,
        1000.0,
        0.0,
        50.0,
        0.1
    ),
    spec!(
        "eps_r",
        eps_r,
        "Relative permittivity",
        "",
        Material,
        1.0,
        false,
        100.0,
        1.0,
        10.0,
        0.01
    ),
    spec!("c1", c1, "Yeoh C1", "MPa", Material, 0.0, false, 100.0, 0.0, 0.1, 0.00001),
    spec!("c2", c2, "Yeoh C2", "MPa", Material, -100.0, false, 100.0, -0.002, 0.002, 0.000001),
    spec!("c3", c3, "Yeoh C3", "MPa", Material, -100.0, false, 100.0, -0.00005, 0.00005, 0.0000001),
    spec!(
        "Y",
        y,
        "Young's modulus",
        "MPa",
        Material,
        0.0,
        false,
        1000.0,
        0.0,
        2.0,
        0.001
    ),
];

/// Looks up a parameter's schema by key.
pub fn spec(key: &str) -> Option<&'static ParamSpec> {
    SPECS.iter().find(|s| s.key == key)
}

/// Every key a link or query may carry for the design, `bend_len` included.
pub fn is_param_key(key: &str) -> bool {
    key == "bend_len" || spec(key).is_some()
}

/// A rejected value: which key, what was given, and what is allowed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParamError {
    pub key: String,
    pub value: String,
    pub message: String,
}

impl ParamError {
    pub fn new(key: &str, value: &str, message: String) -> Self {
        ParamError {
            key: key.to_string(),
            value: value.to_string(),
            message,
        }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}: {}", self.key, self.value, self.message)
    }
}

impl std::error::Error for ParamError {}

/// Geometry in SI units (m). l_0 = l_opp: the actuator starts flat.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geometry {
    pub l_opp: f64,
    pub h_p0: f64,
    pub h_c0: f64,
    pub h_a0: f64,
    pub w_c0: f64,
    pub w_m0: f64,
}

impl Geometry {
    /// Initial active length l_0 = l_opp, m.
    pub fn l0(&self) -> f64 {
        self.l_opp
    }
    /// h_B0 = h_p0 + h_c0 (Eq. 8), m.
    pub fn h_b0(&self) -> f64 {
        self.h_p0 + self.h_c0
    }
}

/// A validated design in SI units, with the section properties computed once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Design {
    pub geometry: Geometry,
    pub section: Section,
    pub eps_r: f64,
    /// Yeoh constants C_1..C_3, Pa.
    pub yeoh: [f64; 3],
    /// Young's modulus, Pa.
    pub y: f64,
    pub bend_len: BendLength,
    /// Applied voltage, V.
    pub voltage: f64,
}

impl Params {
    /// Value of a numeric parameter by key.
    pub fn get(&self, key: &str) -> Option<f64> {
        spec(key).map(|s| (s.get)(self))
    }

    /// Checks every field and converts to SI. The first offending key is
    /// reported; [`Params::errors`] lists all.
    pub fn validate(&self) -> Result<Design, ParamError> {
        if let Some(e) = self.errors().into_iter().next() {
            return Err(e);
        }
        let mm = 1e-3;
        let geometry = Geometry {
            l_opp: self.l_opp * mm,
            h_p0: self.h_p0 * mm,
            h_c0: self.h_c0 * mm,
            h_a0: self.h_a0 * mm,
            w_c0: self.w_c0 * mm,
            w_m0: self.w_m0 * mm,
        };
        Ok(Design {
            section: Section::of(&geometry),
            geometry,
            eps_r: self.eps_r,
            yeoh: [self.c1 * 1e6, self.c2 * 1e6, self.c3 * 1e6],
            y: self.y * 1e6,
            bend_len: self.bend_len,
            voltage: self.v_kv * 1e3,
        })
    }

    /// Every field that is out of range, in [`SPECS`] order.
    pub fn errors(&self) -> Vec<ParamError> {
        SPECS
            .iter()
            .filter_map(|s| s.check((s.get)(self)).err())
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_in_slider_range() {
        for s in SPECS {
            let d = s.default_value();
            assert!(s.check(d).is_ok(), "{}", s.key);
            assert!(d >= s.slider_min && d <= s.slider_max, "{}", s.key);
            assert!(s.slider_min >= s.min && s.slider_max <= s.max, "{}", s.key);
        }
    }

    #[test]
    fn errors_name_the_key_and_range() {
        let p = Params {
            h_a0: -3.0,
            ..Params::default()
        };
        let e = p.validate().unwrap_err();
        assert_eq!(e.key, "h_a0");
        assert_eq!(e.to_string(), "h_a0 = -3: must be ≥ 0.001 and ≤ 5 mm");
        let p = Params {
            eps_r: f64::NAN,
            c1: f64::INFINITY,
            ..Params::default()
        };
        let keys: Vec<_> = p.errors().into_iter().map(|e| e.key).collect();
        assert_eq!(keys, ["eps_r", "c1"]);
        assert_eq!(BendLength::parse("arc").unwrap_err().key, "bend_len");
        assert_eq!(spec("V").unwrap().parse("abc").unwrap_err().key, "V");
    }

    #[test]
    fn si_conversion() {
        let d = Params::default().validate().unwrap();
        assert_eq!(d.geometry.l_opp, 0.06);
        assert_eq!(d.voltage, 5000.0);
        assert_eq!(d.yeoh[0], 14070.0);
        assert_eq!(d.y, 0.26e6);
    }

    #[test]
    fn json_uses_the_link_keys() {
        let j = serde_json::to_value(Params::default()).unwrap();
        assert_eq!(j["V"], 5.0);
        assert_eq!(j["bend_len"], "deformed");
        let back: Params = serde_json::from_value(j).unwrap();
        assert_eq!(back, Params::default());
    }
}
