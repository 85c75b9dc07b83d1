//! The schema of a design: the [`ParamSpec`] and [`ChoiceSpec`] an effect
//! declares its settings with, the SI [`Core`] of a design (Table 2's
//! parameters, which every effect may read) and [`ParamError`]. Knows no
//! effect: the registry ([`crate::model::params`]) composes `Params` and
//! `Design` from the core and each effect's settings, builds `SPECS`, and
//! validates a `Params` into a `Design`.

use serde::{Deserialize, Serialize};
use std::fmt;

use super::geometry::Geometry;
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
    /// What the choice sets, in words (its field's description).
    pub const LABEL: &'static str = "Length in K = Y·I_U / L (Eq. 16)";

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

/// Which control group a parameter belongs to in the UI.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Group {
    Drive,
    Geometry,
    Material,
    /// Settings of the design limits (breakdown).
    Limits,
    /// Settings of the time-dependent effects (the `dynamics` scene).
    Dynamics,
}

/// A parameter of the design's core: Table 2's, held in named fields of
/// `Params` (ver=1 links name them).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CoreKey {
    V,
    LOpp,
    HP0,
    HC0,
    HA0,
    WC0,
    WM0,
    EpsR,
    C1,
    C2,
    C3,
    Y,
}

/// Where a parameter's value lives in `Params`.
#[derive(Clone, Copy, Debug)]
pub enum Access {
    /// A field of the core.
    Core(CoreKey),
    /// Setting `j` of effect `effect`'s own settings (its index in
    /// `Effect::ALL`; the registry sets both when it builds `SPECS`).
    Own { effect: usize, j: usize },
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
    /// Default value of an effect's own setting; a core field's default
    /// is its value in Table 2 (use `ParamSpec::default_value`).
    pub default: f64,
    pub access: Access,
    /// Index in `Effect::ALL` of the effect that owns it, set by the
    /// registry (read it as `ParamSpec::owner()`); `None` for the load V and
    /// the geometry, which every scene has.
    pub owner_ix: Option<usize>,
    /// Shown and used only when choice `.0` is one of `.1` (e.g. `mu` for
    /// `model` = `neo_hookean` or `gent`); None: always.
    pub when: Option<(&'static str, &'static [&'static str])>,
}

/// Schema of a choice among named options (`model=gent`, `medium=air`),
/// owned by an effect and stored in its settings as an enum.
#[derive(Clone, Copy, Debug)]
pub struct ChoiceSpec {
    pub key: &'static str,
    pub label: &'static str,
    /// (option key, human label), in display order.
    pub options: &'static [(&'static str, &'static str)],
    /// Index of the default option.
    pub default: usize,
    /// Its position among its effect's choices (set by the registry).
    pub index: usize,
    /// As [`ParamSpec::owner_ix`].
    pub owner_ix: Option<usize>,
}

impl ChoiceSpec {
    /// The option index for `text`, or an error naming the key and the
    /// known options.
    pub fn parse(&self, text: &str) -> Result<usize, ParamError> {
        let t = text.trim();
        self.options.iter().position(|o| o.0 == t).ok_or_else(|| {
            let known: Vec<_> = self.options.iter().map(|o| format!("`{}`", o.0)).collect();
            ParamError::new(self.key, t, format!("must be one of {}", known.join(", ")))
        })
    }

    /// The option key chosen by default.
    pub fn default_key(&self) -> &'static str {
        self.options[self.default].0
    }
}

impl ParamSpec {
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
                format!("{}; {}", why_not_a_number(t), self.range_text()),
            )),
        }
    }
}

/// Text a user gave, shortened for a message (40 characters and "…"), so
/// a huge value or cell cannot flood the page; numbers the program prints
/// go through [`fmt_num`] instead.
pub fn clip_echo(s: &str) -> String {
    clip_escaped(s, 40)
}

/// `s` cut to `max` characters (then "…"), with every control or
/// bidirectional-formatting character written as `\u{…}`, so text echoed
/// from a link or a field cannot reverse or hide what is around it
/// (U+202E would print the rest of a notice backwards).
pub fn clip_escaped(s: &str, max: usize) -> String {
    let mut out = String::with_capacity(s.len().min(4 * max));
    let long = s.chars().count() > max;
    for c in s.chars().take(max) {
        if c.is_control() || is_bidi_control(c) {
            out.push_str(&format!("\\u{{{:x}}}", c as u32));
        } else {
            out.push(c);
        }
    }
    if long {
        out.push('…');
    }
    out
}

/// The Unicode bidirectional formatting characters (UAX #9): marks,
/// embeddings, overrides and isolates.
fn is_bidi_control(c: char) -> bool {
    matches!(c, '\u{061c}' | '\u{200e}' | '\u{200f}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}')
}

/// Why `text` is not a number, in words for a field's or a link's
/// message: a decimal comma ("5,5", as many locales write it) gets the
/// hint that fixes it.
pub fn why_not_a_number(text: &str) -> &'static str {
    let t = text.trim();
    if t.contains(',') && t.replacen(',', ".", 1).parse::<f64>().is_ok() {
        "not a number: use a point for decimals"
    } else {
        "not a number"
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
    // Rust's Display and LowerExp for f64 both write the shortest digits
    // that round-trip. The exponent form is taken when it saves more than
    // two characters, so 1e-300 is not a 302-character decimal while 0.001
    // and -0.00018493 stay as people write them.
    let decimal = format!("{v}");
    let exponent = format!("{v:e}");
    if exponent.len() + 2 < decimal.len() {
        exponent
    } else {
        decimal
    }
}

/// The one [`ParamSpec`] constructor behind [`field_spec!`] and an
/// effect's `settings!`, which differ only in where the value lives
/// (`access`) and where its default comes from.
macro_rules! param_spec {
    ($key:literal, $label:literal, $unit:literal, $group:ident, $min:expr, $excl:expr,
     $max:expr, $smin:expr, $smax:expr, $step:expr, $default:expr, $access:expr) => {
        $crate::model::schema::ParamSpec {
            key: $key,
            label: $label,
            unit: $unit,
            group: $crate::model::schema::Group::$group,
            min: $min,
            min_exclusive: $excl,
            max: $max,
            slider_min: $smin,
            slider_max: $smax,
            step: $step,
            default: $default,
            access: $access,
            owner_ix: None,
            when: None,
        }
    };
}
pub(crate) use param_spec;

/// A parameter of the design's core, Table 2's:
/// `field_spec!(key, CoreKey, label, unit, Group, min, min_exclusive, max,
/// slider_min, slider_max, step)`; its default is its value in Table 2
/// (read at run time, so the spec's own default is NaN).
macro_rules! field_spec {
    ($key:literal, $field:ident, $label:literal, $unit:literal, $group:ident,
     $min:expr, $excl:expr, $max:expr, $smin:expr, $smax:expr, $step:expr) => {
        $crate::model::schema::param_spec!(
            $key,
            $label,
            $unit,
            $group,
            $min,
            $excl,
            $max,
            $smin,
            $smax,
            $step,
            f64::NAN,
            $crate::model::schema::Access::Core($crate::model::schema::CoreKey::$field)
        )
    };
}
pub(crate) use field_spec;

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

/// The core of a validated design in SI units: the geometry with its
/// section computed once, and Table 2's material constants. Every effect
/// may read it; each effect's own settings come to it beside this.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Core {
    pub geometry: Geometry,
    pub section: Section,
    pub eps_r: f64,
    /// Yeoh constants C_1..C_3, Pa.
    pub yeoh: [f64; 3],
    /// Young's modulus, Pa.
    pub y: f64,
    pub bend_len: BendLength,
}
