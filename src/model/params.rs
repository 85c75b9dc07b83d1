//! Design parameters: the one schema that the UI, share links and the CLI
//! use, and its registry: [`Params`] (users' units) and [`Design`] (SI)
//! are composed here from the core (Table 2) and every registered
//! effect's typed settings, and [`SPECS`] and [`CHOICES`] from the core
//! specs (V and the geometry) and each effect's declared settings. The
//! spec types are in [`super::schema`] (re-exported here), which effect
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

use super::effects::{Effect, EffectInputs, EffectSettings};
pub use super::geometry::Geometry;
use super::scene::Scene;
use super::schema::field_spec;
pub use super::schema::{
    clip_echo, clip_escaped, fmt_num, why_not_a_number, Access, BendLength, ChoiceSpec, Core,
    CoreKey, Group, ParamError, ParamSpec, EPS0,
};
use super::section::Section;

/// A design in user units (kV, mm, MPa), with the voltage it is driven at.
/// Serializes as a map from the link keys (see [`SPECS`]) to values.
///
/// V is the load, not part of the design: [`Params::model`](crate::model::Params::model)
/// builds a model without it, and the model is solved at V
/// (`Model::solve(v_kv, …)`).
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
    /// The settings of the effects added after the SI, each effect's in
    /// the struct its file declares (`effects.tip_load.f_tip`, mN).
    pub effects: EffectInputs,
    /// The material preset last chosen (index into
    /// [`super::materials::MATERIALS`]; 0 = VHB 4905, Table 2).
    pub material: u8,
}

/// A validated design in SI units: the [`Core`] every effect reads (it
/// derefs to it: `design.geometry`), and each effect's own settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Design {
    pub core: Core,
    /// Each effect's settings, SI (`effects.tip_load.f_tip`, N).
    pub effects: EffectSettings,
}

impl std::ops::Deref for Design {
    type Target = Core;
    fn deref(&self) -> &Core {
        &self.core
    }
}

impl std::ops::DerefMut for Design {
    fn deref_mut(&mut self) -> &mut Core {
        &mut self.core
    }
}

impl CoreKey {
    /// The field's value in `p`.
    pub fn get(self, p: &Params) -> f64 {
        match self {
            CoreKey::V => p.v_kv,
            CoreKey::LOpp => p.l_opp,
            CoreKey::HP0 => p.h_p0,
            CoreKey::HC0 => p.h_c0,
            CoreKey::HA0 => p.h_a0,
            CoreKey::WC0 => p.w_c0,
            CoreKey::WM0 => p.w_m0,
            CoreKey::EpsR => p.eps_r,
            CoreKey::C1 => p.c1,
            CoreKey::C2 => p.c2,
            CoreKey::C3 => p.c3,
            CoreKey::Y => p.y,
        }
    }

    /// Sets the field in `p`.
    pub fn set(self, p: &mut Params, v: f64) {
        let f = match self {
            CoreKey::V => &mut p.v_kv,
            CoreKey::LOpp => &mut p.l_opp,
            CoreKey::HP0 => &mut p.h_p0,
            CoreKey::HC0 => &mut p.h_c0,
            CoreKey::HA0 => &mut p.h_a0,
            CoreKey::WC0 => &mut p.w_c0,
            CoreKey::WM0 => &mut p.w_m0,
            CoreKey::EpsR => &mut p.eps_r,
            CoreKey::C1 => &mut p.c1,
            CoreKey::C2 => &mut p.c2,
            CoreKey::C3 => &mut p.c3,
            CoreKey::Y => &mut p.y,
        };
        *f = v;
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
    effects: EffectInputs::DEFAULT,
    material: 0,
};

impl Default for Params {
    /// [`TABLE2`].
    fn default() -> Self {
        TABLE2
    }
}

impl ParamSpec {
    /// This parameter's value in `p`.
    pub fn value(&self, p: &Params) -> f64 {
        match self.access {
            Access::Core(k) => k.get(p),
            Access::Own { effect, j } => Effect::ALL[effect].get(&p.effects, j),
        }
    }

    /// Sets this parameter in `p` (unchecked; see [`ParamSpec::check`]).
    pub fn put(&self, p: &mut Params, v: f64) {
        match self.access {
            Access::Core(k) => k.set(p, v),
            Access::Own { effect, j } => Effect::ALL[effect].set(&mut p.effects, j, v),
        }
    }

    /// The default value of this parameter.
    pub fn default_value(&self) -> f64 {
        match self.access {
            Access::Core(k) => k.get(&TABLE2),
            Access::Own { .. } => self.default,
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

    /// The option index chosen in `p`.
    pub fn option(&self, p: &Params) -> usize {
        self.owner()
            .map_or(self.default, |e| e.option(&p.effects, self.index))
    }

    /// The option key chosen in `p`.
    pub fn value(&self, p: &Params) -> &'static str {
        self.options[self.option(p).min(self.options.len() - 1)].0
    }

    /// Chooses option `i` in `p`.
    pub fn put(&self, p: &mut Params, i: usize) {
        if let Some(e) = self.owner() {
            e.set_option(&mut p.effects, self.index, i);
        }
    }
}

impl Effect {
    /// Every setting this effect owns, in [`SPECS`] (its Table 2 core
    /// fields, then its own).
    pub fn settings(self) -> &'static [ParamSpec] {
        owned(SPECS, |s| s.owner_ix, self)
    }

    /// Every choice this effect owns, in [`CHOICES`].
    pub fn choices(self) -> &'static [ChoiceSpec] {
        owned(CHOICES, |c| c.owner_ix, self)
    }
}

/// The run of `all` owned by `e` (the registry lays each effect's out
/// together, in registry order).
fn owned<T>(all: &'static [T], owner: fn(&T) -> Option<usize>, e: Effect) -> &'static [T] {
    let mine = |x: &T| owner(x) == Some(e as usize);
    let from = all.iter().position(mine).unwrap_or(all.len());
    let len = all[from..].iter().take_while(|x| mine(x)).count();
    &all[from..from + len]
}

/// The load V and the geometry: every scene has them.
const CORE: &[ParamSpec] = &[
    field_spec!(
        "V",
        V,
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
        LOpp,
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
        HP0,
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
        HC0,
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
        HA0,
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
        WC0,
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
        WM0,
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

const fn count_specs() -> usize {
    let mut n = CORE.len();
    let mut i = 0;
    while i < Effect::ALL.len() {
        n += Effect::ALL[i].core_settings().len() + Effect::ALL[i].own_settings().len();
        i += 1;
    }
    n
}

const fn build_specs<const N: usize>() -> [ParamSpec; N] {
    let mut out = [CORE[0]; N];
    let mut n = 0;
    while n < CORE.len() {
        out[n] = CORE[n];
        n += 1;
    }
    let mut i = 0;
    while i < Effect::ALL.len() {
        let e = Effect::ALL[i];
        let core = e.core_settings();
        let mut j = 0;
        while j < core.len() {
            let mut sp = core[j];
            sp.owner_ix = Some(e as usize);
            out[n] = sp;
            n += 1;
            j += 1;
        }
        let own = e.own_settings();
        let mut j = 0;
        while j < own.len() {
            let mut sp = own[j];
            sp.owner_ix = Some(e as usize);
            sp.access = Access::Own {
                effect: e as usize,
                j,
            };
            out[n] = sp;
            n += 1;
            j += 1;
        }
        i += 1;
    }
    out
}

const SPEC_ARRAY: [ParamSpec; count_specs()] = build_specs();

const fn count_choices() -> usize {
    let mut n = 0;
    let mut i = 0;
    while i < Effect::ALL.len() {
        n += Effect::ALL[i].own_choices().len();
        i += 1;
    }
    n
}

const fn build_choices<const N: usize>() -> [ChoiceSpec; N] {
    const NONE: ChoiceSpec = ChoiceSpec {
        key: "",
        label: "",
        options: &[("", "")],
        default: 0,
        index: 0,
        owner_ix: None,
    };
    let mut out = [NONE; N];
    let mut n = 0;
    let mut i = 0;
    while i < Effect::ALL.len() {
        let e = Effect::ALL[i];
        let c = e.own_choices();
        let mut j = 0;
        while j < c.len() {
            let mut sp = c[j];
            sp.owner_ix = Some(e as usize);
            sp.index = j;
            out[n] = sp;
            n += 1;
            j += 1;
        }
        i += 1;
    }
    out
}

const CHOICE_ARRAY: [ChoiceSpec; count_choices()] = build_choices();

/// Every choice, in registry order.
pub const CHOICES: &[ChoiceSpec] = &CHOICE_ARRAY;

/// Looks up a choice by key.
pub fn choice(key: &str) -> Option<&'static ChoiceSpec> {
    CHOICES.iter().find(|c| c.key == key)
}

/// Every numeric parameter, in display order: V and the geometry, then
/// each effect's settings in registry order. Ranges: thicknesses span
/// 1 µm to 5 mm, lengths 1 mm to 1 m; material constants may take either
/// sign where the Yeoh fit allows it (C_2 is negative for VHB).
pub const SPECS: &[ParamSpec] = &SPEC_ARRAY;

/// Looks up a parameter's schema by key.
pub fn spec(key: &str) -> Option<&'static ParamSpec> {
    SPECS.iter().find(|s| s.key == key)
}

/// Every key a link or query may carry for the design, `bend_len` included.
pub fn is_param_key(key: &str) -> bool {
    key == "bend_len" || spec(key).is_some()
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
        c.put(self, c.parse(text)?);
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
            core: Core {
                section: Section::of(&geometry),
                geometry,
                eps_r: self.eps_r,
                yeoh: [self.c1 * 1e6, self.c2 * 1e6, self.c3 * 1e6],
                y: self.y * 1e6,
                bend_len: self.bend_len,
            },
            effects: self.effects.si(),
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
            if let Access::Own { effect, .. } = s.access {
                assert_eq!(s.value(&TABLE2).to_bits(), s.default.to_bits(), "{}", s.key);
                assert_eq!(s.owner(), Some(Effect::ALL[effect]), "{}", s.key);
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

    #[test]
    fn every_setting_and_choice_reaches_its_own_field() {
        // Each setting written alone lands in its own field and nowhere
        // else: the positions the registry numbers match the fields the
        // `settings!` table declares.
        for (i, sp) in SPECS.iter().enumerate() {
            let mut p = TABLE2;
            let v = sp.default_value() + 1.0;
            sp.put(&mut p, v);
            for (k, other) in SPECS.iter().enumerate() {
                let want = if k == i { v } else { other.default_value() };
                assert_eq!(
                    other.value(&p).to_bits(),
                    want.to_bits(),
                    "{} via {}",
                    other.key,
                    sp.key
                );
            }
        }
        for c in CHOICES {
            assert_eq!(c.option(&TABLE2), c.default, "{}", c.key);
            for i in 0..c.options.len() {
                let mut p = TABLE2;
                c.put(&mut p, i);
                assert_eq!(c.option(&p), i, "{}", c.key);
                assert_eq!(c.value(&p), c.options[i].0, "{}", c.key);
                let others = CHOICES.iter().filter(|o| o.key != c.key);
                assert!(
                    others.into_iter().all(|o| o.option(&p) == o.default),
                    "{}",
                    c.key
                );
            }
        }
    }

    #[test]
    fn a_when_names_a_choice_of_its_own_effect_and_its_options() {
        // `when` is data, compared by key: a typo would hide a setting
        // silently, so every one is checked here.
        for sp in SPECS.iter().filter(|s| s.when.is_some()) {
            let (k, opts) = sp.when.unwrap();
            let c = choice(k).unwrap_or_else(|| panic!("{}: no choice {k}", sp.key));
            assert_eq!(c.owner(), sp.owner(), "{}", sp.key);
            for o in opts {
                assert!(
                    c.options.iter().any(|x| x.0 == *o),
                    "{}: {k} has no {o}",
                    sp.key
                );
            }
        }
    }

    #[test]
    fn validation_converts_each_setting_to_si_once() {
        // The factors of the `settings!` tables: mN, µm, V/µm, MΩ, MPa.
        let mut p = TABLE2;
        for (k, v) in [
            ("F_tip", 2.5),
            ("h_opp", 20.0),
            ("E_b", 30.0),
            ("R_s", 4.0),
            ("mu", 0.5),
        ] {
            p.set(k, v).unwrap();
        }
        p.set_choice("medium", "air").unwrap();
        p.set_choice("model", "gent").unwrap();
        let d = p.validate().unwrap();
        let e = &d.effects;
        assert_eq!(e.tip_load.f_tip, 2.5 * 1e-3);
        assert_eq!(e.weight.h_opp, 20.0 * 1e-6);
        assert_eq!(e.breakdown.e_b, 30.0 * 1e6);
        assert_eq!(e.supply.r_s, 4.0 * 1e6);
        assert_eq!(e.strain.mu, 0.5 * 1e6);
        assert_eq!(e.strain.jm, 100.0, "dimensionless: unchanged");
        assert_eq!(e.weight.medium, super::super::effects::weight::Medium::Air);
        assert_eq!(
            e.strain.model,
            super::super::effects::hyperelastic::Hyperelastic::Gent
        );
    }
}
