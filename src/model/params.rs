//! Design parameters: the one schema that the UI, share links and the CLI
//! use, and its registry: [`SPECS`] and [`CHOICES`] are built here from the
//! core specs (V and the geometry) and each registered effect's settings.
//! The types are in [`super::schema`] (re-exported here), which effect
//! files import, so the schema knows no effect.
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

use serde::Serialize;
use std::fmt;

use super::effects::Effect;
pub use super::geometry::Geometry;
use super::scene::Scene;
use super::schema::field_spec;
pub use super::schema::{
    clip_echo, clip_escaped, fmt_num, why_not_a_number, Access, BendLength, ChoiceSpec, Design,
    Group, ParamError, ParamSpec, Params, EPS0, MAX_CHOICES, MAX_SLOTS,
};
use super::section::Section;

/// The text a derived `Debug` printed when `fx`/`cx` were arrays of
/// exactly [`N_SLOTS`]/[`N_CHOICES`]: the slots past them (the schema's
/// spare room, always 0) are left out, so a printed design reads as
/// before (tests/steppers.rs digests it).
impl fmt::Debug for Params {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Params")
            .field("v_kv", &self.v_kv)
            .field("l_opp", &self.l_opp)
            .field("h_p0", &self.h_p0)
            .field("h_c0", &self.h_c0)
            .field("h_a0", &self.h_a0)
            .field("w_c0", &self.w_c0)
            .field("w_m0", &self.w_m0)
            .field("eps_r", &self.eps_r)
            .field("c1", &self.c1)
            .field("c2", &self.c2)
            .field("c3", &self.c3)
            .field("y", &self.y)
            .field("bend_len", &self.bend_len)
            .field("fx", &&self.fx[..N_SLOTS])
            .field("cx", &&self.cx[..N_CHOICES])
            .field("material", &self.material)
            .finish()
    }
}

/// As for [`Params`].
impl fmt::Debug for Design {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Design")
            .field("geometry", &self.geometry)
            .field("section", &self.section)
            .field("eps_r", &self.eps_r)
            .field("yeoh", &self.yeoh)
            .field("y", &self.y)
            .field("bend_len", &self.bend_len)
            .field("fx", &&self.fx[..N_SLOTS])
            .field("cx", &&self.cx[..N_CHOICES])
            .finish()
    }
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

impl ParamSpec {
    /// The default value of this parameter.
    pub fn default_value(&self) -> f64 {
        match self.access {
            Access::Field { get, .. } => get(&TABLE2),
            Access::Slot(_) => self.default,
        }
    }

    /// The effect that owns it; `None` for the load V and the geometry,
    /// which every scene has.
    pub fn owner(&self) -> Option<Effect> {
        self.owner_ix.map(|i| Effect::ALL[i])
    }

    /// Whether this setting applies to `p` in `scene`: its effect (if it
    /// belongs to one) is simulated and the design's choices use it.
    pub fn applies(&self, p: &Params, scene: &Scene) -> bool {
        self.owner().is_none_or(|e| scene.has(e)) && p.uses(self)
    }
}

impl ChoiceSpec {
    /// The effect that owns it.
    pub fn owner(&self) -> Option<Effect> {
        self.owner_ix.map(|i| Effect::ALL[i])
    }
}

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
const _: () = assert!(N_SLOTS <= MAX_SLOTS, "raise schema::MAX_SLOTS");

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
            sp.owner_ix = Some(e as usize);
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
const _: () = assert!(N_CHOICES <= MAX_CHOICES, "raise schema::MAX_CHOICES");

const fn build_choices<const N: usize>() -> [ChoiceSpec; N] {
    const NONE: ChoiceSpec = ChoiceSpec {
        key: "",
        label: "",
        options: &[("", "")],
        default: 0,
        slot: 0,
        owner_ix: None,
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
            sp.owner_ix = Some(e as usize);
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

/// Every choice, in registry order.
pub const CHOICES: &[ChoiceSpec] = &CHOICE_ARRAY;

/// Looks up a choice by key.
pub fn choice(key: &str) -> Option<&'static ChoiceSpec> {
    CHOICES.iter().find(|c| c.key == key)
}

const fn choice_defaults() -> [u8; MAX_CHOICES] {
    let mut out = [0u8; MAX_CHOICES];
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

const fn slot_defaults() -> [f64; MAX_SLOTS] {
    let mut out = [0.0; MAX_SLOTS];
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
                assert!(
                    s.owner().is_some(),
                    "{}: a slot belongs to an effect",
                    s.key
                );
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
