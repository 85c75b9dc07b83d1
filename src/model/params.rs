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

use super::effects::Effect;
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

/// A design in user units (kV, mm, MPa), with the voltage it is driven at.
/// Serializes as a map from the link keys (see [`SPECS`]) to values.
///
/// V is the load, not part of the design: [`Params::model`] builds a model
/// without it, and the model is solved at V (`Model::solve(v_kv, …)`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// Applied voltage, kV.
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
    pub y: f64,
    /// Length in the bending stiffness of Eq. 16.
    pub bend_len: BendLength,
    /// Settings of the effects added after the SI, by slot (see
    /// [`Access::Slot`]); read them through [`SPECS`].
    pub fx: [f64; N_SLOTS],
    /// The effects' choices, by slot (option index; see [`CHOICES`]).
    pub cx: [u8; N_CHOICES],
    /// The material preset last chosen (index into
    /// [`super::materials::MATERIALS`]; 0 = VHB 4905, Table 2).
    pub material: u8,
}

impl Serialize for Params {
    fn serialize<S: serde::Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = ser.serialize_map(Some(SPECS.len() + 1))?;
        for sp in SPECS {
            m.serialize_entry(sp.key, &sp.value(self))?;
        }
        m.serialize_entry("bend_len", &self.bend_len)?;
        for c in CHOICES {
            m.serialize_entry(c.key, c.value(self))?;
        }
        m.serialize_entry("material", self.material().key)?;
        m.end()
    }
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
    fx: slot_defaults(),
    cx: choice_defaults(),
    material: 0,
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
    /// Settings of the design limits (breakdown).
    Limits,
}

/// Where a parameter's value lives in [`Params`].
#[derive(Clone, Copy, Debug)]
pub enum Access {
    /// A named field (the SI's parameters, which ver=1 links name).
    Field {
        get: fn(&Params) -> f64,
        set: fn(&mut Params, f64),
    },
    /// Slot `i` of [`Params::fx`]: the settings of effects added after the
    /// SI. An effect file declares `Slot(k)` for its k-th setting; the
    /// registry renumbers them globally (see [`SPECS`]).
    Slot(usize),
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
    /// Default value of a slot; a field's default is its value in
    /// [`TABLE2`] (use [`ParamSpec::default_value`]).
    pub default: f64,
    pub access: Access,
    /// The effect that owns it; `None` for the load V and the geometry,
    /// which every scene has.
    pub owner: Option<Effect>,
    /// Shown and used only when choice `.0` is one of `.1` (e.g. `mu` for
    /// `model` = `neo_hookean` or `gent`); None: always.
    pub when: Option<(&'static str, &'static [&'static str])>,
}

/// Schema of a choice among named options (`model=gent`, `medium=air`),
/// owned by an effect and stored in [`Params::cx`].
#[derive(Clone, Copy, Debug)]
pub struct ChoiceSpec {
    pub key: &'static str,
    pub label: &'static str,
    /// (option key, human label), in display order.
    pub options: &'static [(&'static str, &'static str)],
    /// Index of the default option.
    pub default: usize,
    /// Slot in [`Params::cx`] (renumbered by the registry).
    pub slot: usize,
    pub owner: Option<Effect>,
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

    /// The option key chosen in `p`.
    pub fn value(&self, p: &Params) -> &'static str {
        self.options[p.cx[self.slot] as usize].0
    }

    /// The option key chosen by default.
    pub fn default_key(&self) -> &'static str {
        self.options[self.default].0
    }
}

impl ParamSpec {
    /// The default value of this parameter.
    pub fn default_value(&self) -> f64 {
        match self.access {
            Access::Field { get, .. } => get(&TABLE2),
            Access::Slot(_) => self.default,
        }
    }

    /// This parameter's value in `p`.
    pub fn value(&self, p: &Params) -> f64 {
        match self.access {
            Access::Field { get, .. } => get(p),
            Access::Slot(i) => p.fx[i],
        }
    }

    /// Sets this parameter in `p` (unchecked; see [`ParamSpec::check`]).
    pub fn put(&self, p: &mut Params, v: f64) {
        match self.access {
            Access::Field { set, .. } => set(p, v),
            Access::Slot(i) => p.fx[i] = v,
        }
    }

    /// Whether this setting applies to `p` in `scene`: its effect (if it
    /// belongs to one) is simulated and the design's choices use it.
    pub fn applies(&self, p: &Params, scene: &super::Scene) -> bool {
        self.owner.is_none_or(|e| scene.has(e)) && p.uses(self)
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
                format!("{}; {}", why_not_a_number(t), self.range_text()),
            )),
        }
    }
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

/// The one [`ParamSpec`] constructor behind [`field_spec!`] and
/// [`slot_spec!`], which differ only in where the value lives (`access`)
/// and where its default comes from.
macro_rules! param_spec {
    ($key:literal, $label:literal, $unit:literal, $group:ident, $min:expr, $excl:expr,
     $max:expr, $smin:expr, $smax:expr, $step:expr, $default:expr, $access:expr) => {
        $crate::model::params::ParamSpec {
            key: $key,
            label: $label,
            unit: $unit,
            group: $crate::model::params::Group::$group,
            min: $min,
            min_exclusive: $excl,
            max: $max,
            slider_min: $smin,
            slider_max: $smax,
            step: $step,
            default: $default,
            access: $access,
            owner: None,
            when: None,
        }
    };
}
pub(crate) use param_spec;

/// A parameter stored in a [`Params`] field:
/// `field_spec!(key, field, label, unit, Group, min, min_exclusive, max,
/// slider_min, slider_max, step)`; its default is the field's value in
/// [`TABLE2`] (read at run time: TABLE2 itself is built from these specs'
/// slot defaults, so the spec's own default is NaN).
macro_rules! field_spec {
    ($key:literal, $field:ident, $label:literal, $unit:literal, $group:ident,
     $min:expr, $excl:expr, $max:expr, $smin:expr, $smax:expr, $step:expr) => {
        $crate::model::params::param_spec!(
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
            $crate::model::params::Access::Field {
                get: |p| p.$field,
                set: |p, v| p.$field = v,
            }
        )
    };
}
pub(crate) use field_spec;

/// An effect's own setting, its k-th:
/// `slot_spec!(k, key, label, unit, Group, min, min_exclusive, max,
/// slider_min, slider_max, step, default)`.
macro_rules! slot_spec {
    ($k:expr, $key:literal, $label:literal, $unit:literal, $group:ident,
     $min:expr, $excl:expr, $max:expr, $smin:expr, $smax:expr, $step:expr, $default:expr) => {
        $crate::model::params::param_spec!(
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
            $default,
            $crate::model::params::Access::Slot($k)
        )
    };
}
pub(crate) use slot_spec;

/// The load V and the geometry: every scene has them.
const CORE: &[ParamSpec] = &[
    field_spec!(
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
    field_spec!(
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
    field_spec!(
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
    field_spec!(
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
    field_spec!(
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
    field_spec!(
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
    field_spec!(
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
];

const fn count_specs() -> (usize, usize) {
    let mut n = CORE.len();
    let mut slots = 0;
    let mut i = 0;
    while i < Effect::ALL.len() {
        let s = Effect::ALL[i].settings();
        n += s.len();
        let mut j = 0;
        while j < s.len() {
            if let Access::Slot(_) = s[j].access {
                slots += 1;
            }
            j += 1;
        }
        i += 1;
    }
    (n, slots)
}

/// Number of effect-owned slot settings ([`Params::fx`]).
pub const N_SLOTS: usize = count_specs().1;

const fn build_specs<const N: usize>() -> [ParamSpec; N] {
    let mut out = [CORE[0]; N];
    let mut n = 0;
    while n < CORE.len() {
        out[n] = CORE[n];
        n += 1;
    }
    let mut slot = 0;
    let mut i = 0;
    while i < Effect::ALL.len() {
        let e = Effect::ALL[i];
        let s = e.settings();
        let mut j = 0;
        while j < s.len() {
            let mut sp = s[j];
            sp.owner = Some(e);
            if let Access::Slot(_) = sp.access {
                sp.access = Access::Slot(slot);
                slot += 1;
            }
            out[n] = sp;
            n += 1;
            j += 1;
        }
        i += 1;
    }
    out
}

const SPEC_ARRAY: [ParamSpec; count_specs().0] = build_specs();

const fn count_choices() -> usize {
    let mut n = 0;
    let mut i = 0;
    while i < Effect::ALL.len() {
        n += Effect::ALL[i].choices().len();
        i += 1;
    }
    n
}

/// Number of choices ([`Params::cx`]).
pub const N_CHOICES: usize = count_choices();

const fn build_choices<const N: usize>() -> [ChoiceSpec; N] {
    const NONE: ChoiceSpec = ChoiceSpec {
        key: "",
        label: "",
        options: &[("", "")],
        default: 0,
        slot: 0,
        owner: None,
    };
    let mut out = [NONE; N];
    let mut n = 0;
    let mut i = 0;
    while i < Effect::ALL.len() {
        let e = Effect::ALL[i];
        let c = e.choices();
        let mut j = 0;
        while j < c.len() {
            let mut sp = c[j];
            sp.owner = Some(e);
            sp.slot = n;
            out[n] = sp;
            n += 1;
            j += 1;
        }
        i += 1;
    }
    out
}

const CHOICE_ARRAY: [ChoiceSpec; N_CHOICES] = build_choices();

const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// The [`Params::fx`] slot of an effect's setting, at compile time:
/// `const MU: usize = slot_index("mu");` (a typo fails the build).
pub const fn slot_index(key: &str) -> usize {
    let mut i = 0;
    while i < SPEC_ARRAY.len() {
        if same(SPEC_ARRAY[i].key, key) {
            if let Access::Slot(k) = SPEC_ARRAY[i].access {
                return k;
            }
        }
        i += 1;
    }
    panic!("no slot setting with this key")
}

/// The [`Params::cx`] slot of a choice, at compile time.
pub const fn choice_index(key: &str) -> usize {
    let mut i = 0;
    while i < CHOICE_ARRAY.len() {
        if same(CHOICE_ARRAY[i].key, key) {
            return i;
        }
        i += 1;
    }
    panic!("no choice with this key")
}

/// Every choice, in registry order.
pub const CHOICES: &[ChoiceSpec] = &CHOICE_ARRAY;

/// Looks up a choice by key.
pub fn choice(key: &str) -> Option<&'static ChoiceSpec> {
    CHOICES.iter().find(|c| c.key == key)
}

const fn choice_defaults() -> [u8; N_CHOICES] {
    let mut out = [0u8; N_CHOICES];
    let mut i = 0;
    while i < N_CHOICES {
        out[i] = CHOICE_ARRAY[i].default as u8;
        i += 1;
    }
    out
}

/// Every numeric parameter, in display order: V and the geometry, then
/// each effect's settings in registry order. Ranges: thicknesses span
/// 1 µm to 5 mm, lengths 1 mm to 1 m; material constants may take either
/// sign where the Yeoh fit allows it (C_2 is negative for VHB).
pub const SPECS: &[ParamSpec] = &SPEC_ARRAY;

const fn slot_defaults() -> [f64; N_SLOTS] {
    let mut out = [0.0; N_SLOTS];
    let mut i = 0;
    while i < SPEC_ARRAY.len() {
        if let Access::Slot(k) = SPEC_ARRAY[i].access {
            out[k] = SPEC_ARRAY[i].default;
        }
        i += 1;
    }
    out
}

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
    /// Effect settings in user units, by slot (as in [`Params::fx`]).
    pub fx: [f64; N_SLOTS],
    /// Effect choices, by slot (as in [`Params::cx`]).
    pub cx: [u8; N_CHOICES],
}

impl Design {
    /// The value of an effect's setting, user units (the spec's unit).
    /// Effects read their settings by key through this, so no other file
    /// names them; an unknown key is a programming error caught by tests.
    pub fn setting(&self, key: &str) -> f64 {
        match spec(key).map(|s| s.access) {
            Some(Access::Slot(i)) => self.fx[i],
            _ => f64::NAN,
        }
    }

    /// The option key of an effect's choice ("" for an unknown key).
    pub fn choice(&self, key: &str) -> &'static str {
        choice(key).map_or("", |c| c.options[self.cx[c.slot] as usize].0)
    }
}

impl Params {
    /// Value of a numeric parameter by key.
    pub fn get(&self, key: &str) -> Option<f64> {
        spec(key).map(|s| s.value(self))
    }

    /// The option chosen for a choice key, if it is one.
    pub fn choice(&self, key: &str) -> Option<&'static str> {
        choice(key).map(|c| c.value(self))
    }

    /// Sets a choice by key and option text; an error names the key.
    pub fn set_choice(&mut self, key: &str, text: &str) -> Result<(), ParamError> {
        let c =
            choice(key).ok_or_else(|| ParamError::new(key, text, "is not a choice".to_string()))?;
        self.cx[c.slot] = c.parse(text)? as u8;
        Ok(())
    }

    /// Whether parameter `sp` is in use under the current choices.
    pub fn uses(&self, sp: &ParamSpec) -> bool {
        sp.when
            .is_none_or(|(k, opts)| self.choice(k).is_some_and(|v| opts.contains(&v)))
    }

    /// Sets a numeric parameter by key, checked; an error names the key.
    pub fn set(&mut self, key: &str, v: f64) -> Result<(), ParamError> {
        let sp = spec(key)
            .ok_or_else(|| ParamError::new(key, &fmt_num(v), "is not a parameter".to_string()))?;
        sp.put(self, sp.check(v)?);
        Ok(())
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
            fx: self.fx,
            cx: self.cx,
        })
    }

    /// Every field that is out of range, in [`SPECS`] order.
    pub fn errors(&self) -> Vec<ParamError> {
        SPECS
            .iter()
            .filter_map(|s| s.check(s.value(self)).err())
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_in_slider_range() {
        let keys: Vec<_> = SPECS.iter().map(|s| s.key).collect();
        for (i, k) in keys.iter().enumerate() {
            assert!(!keys[..i].contains(k), "{k} declared twice");
        }
        for s in SPECS {
            if let Access::Slot(i) = s.access {
                assert_eq!(TABLE2.fx[i].to_bits(), s.default.to_bits(), "{}", s.key);
                assert!(s.owner.is_some(), "{}: a slot belongs to an effect", s.key);
            }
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
        // In SPECS order: the effects' settings follow the registry (strain, electric).
        assert_eq!(keys, ["c1", "eps_r"]);
        assert_eq!(BendLength::parse("arc").unwrap_err().key, "bend_len");
        assert_eq!(spec("V").unwrap().parse("abc").unwrap_err().key, "V");
    }

    #[test]
    fn si_conversion() {
        let d = Params::default().validate().unwrap();
        assert_eq!(d.geometry.l_opp, 0.06);
        assert_eq!(d.yeoh[0], 14070.0);
        assert_eq!(d.y, 0.26e6);
    }

    #[test]
    fn json_uses_the_link_keys() {
        let j = serde_json::to_value(Params::default()).unwrap();
        assert_eq!(j["V"], 5.0);
        assert_eq!(j["bend_len"], "deformed");
        assert_eq!(j["c1"], 0.014070);
        // Every numeric key, bend_len, every choice and the material preset.
        assert_eq!(
            j.as_object().unwrap().len(),
            SPECS.len() + 1 + CHOICES.len() + 1
        );
        assert_eq!(j["model"], "yeoh");
        assert_eq!(j["material"], "vhb4905");
    }
}
