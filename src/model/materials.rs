//! Material presets for the active layer: a hyperelastic model with its
//! constants, ε_r, the breakdown field and its stretch exponent, the
//! density, and the bending modulus Y. Every value carries its source
//! (docs/model.md, "Material presets"); values marked representative stand for a
//! literature that spreads, not a measurement of a particular batch.
//!
//! Link key `material`. Choosing a preset sets its values; later keys in a
//! link override them, and a link writes the preset plus the overrides.

use super::effects::hyperelastic::Hyperelastic;
use super::params::{spec, Params};

/// One preset.
#[derive(Clone, Copy, Debug)]
pub struct Material {
    /// Link key (`vhb4905`).
    pub key: &'static str,
    pub label: &'static str,
    /// The `model` option.
    pub model: Hyperelastic,
    /// (parameter key, value in its unit, source).
    pub values: &'static [(&'static str, f64, &'static str)],
}

const TABLE2_SRC: &str = "Supplementary Table 2";
const VHB_RHO: &str = "3M VHB 4905/4910 data sheet (0.96 g/cm³), representative";
const EB_KOFOD: &str =
    "Kofod et al. 2003 (≈ 20 MV/m, unstretched VHB 4910), representative: 18–35 V/µm reported";
const N_HUANG: &str = "Huang et al. 2012 (E_B ∝ λ^0.63, VHB 4905)";

/// The presets, default first.
pub const MATERIALS: &[Material] = &[
    Material {
        key: "vhb4905",
        label: "VHB 4905 (Table 2)",
        model: Hyperelastic::Yeoh,
        values: &[
            ("c1", 0.014070, TABLE2_SRC),
            ("c2", -1.8493e-4, TABLE2_SRC),
            ("c3", 4.042e-6, TABLE2_SRC),
            ("eps_r", 3.21, TABLE2_SRC),
            ("Y", 0.26, TABLE2_SRC),
            ("E_b", 20.0, EB_KOFOD),
            ("E_b_exp", 0.63, N_HUANG),
            ("rho_e", 960.0, VHB_RHO),
        ],
    },
    Material {
        key: "vhb4910",
        label: "VHB 4910",
        model: Hyperelastic::Gent,
        values: &[
            ("mu", 0.045, "Gent fit widely used for VHB 4910 (μ ≈ 45 kPa), representative: 30–60 kPa reported"),
            ("Jm", 120.0, "Gent fit widely used for VHB 4910 (J_m ≈ 120), representative"),
            ("eps_r", 4.7, "Kofod et al. 2003 (ε_r ≈ 4.7), representative: 4.5–4.8 reported"),
            ("Y", 0.135, "3μ, the small-strain Young's modulus of the Gent fit"),
            ("E_b", 20.0, EB_KOFOD),
            ("E_b_exp", 1.13, "Koh, Zhao & Suo 2011 fit of Plante & Dubowsky's data (n = 1.13)"),
            ("rho_e", 960.0, VHB_RHO),
        ],
    },
    Material {
        key: "elastosil2030",
        label: "Elastosil Film 2030 (silicone)",
        model: Hyperelastic::NeoHookean,
        values: &[
            ("mu", 0.2, "Wacker Elastosil Film 2030 data sheet (E ≈ 0.6 MPa), μ = E/3, representative"),
            ("eps_r", 2.8, "Wacker Elastosil Film 2030 data sheet (ε_r = 2.8)"),
            ("Y", 0.6, "Wacker Elastosil Film 2030 data sheet (E ≈ 0.6 MPa), representative"),
            ("E_b", 80.0, "Wacker Elastosil Film 2030 data sheet (80–100 V/µm), lower end"),
            ("E_b_exp", 0.0, "no stretch dependence reported; representative"),
            ("rho_e", 1100.0, "Wacker Elastosil Film 2030 data sheet (1.1 g/cm³)"),
        ],
    },
    Material {
        key: "sylgard186",
        label: "Sylgard 186 (silicone)",
        model: Hyperelastic::MooneyRivlin,
        values: &[
            ("c10", 0.1, "Mooney–Rivlin fits of Sylgard 186 (E ≈ 0.6–0.8 MPa), representative"),
            ("c01", 0.02, "Mooney–Rivlin fits of Sylgard 186, representative"),
            ("eps_r", 2.8, "Dow Sylgard 186 data sheet (ε_r ≈ 2.8), representative"),
            ("Y", 0.72, "6(C10 + C01), the small-strain Young's modulus of the fit"),
            ("E_b", 20.0, "Dow Sylgard data sheets (≈ 20 kV/mm), representative"),
            ("E_b_exp", 0.0, "no stretch dependence reported; representative"),
            ("rho_e", 1120.0, "Dow Sylgard 186 data sheet (1.12 g/cm³)"),
        ],
    },
    Material {
        key: "ecoflex0030",
        label: "Ecoflex 00-30 (silicone)",
        model: Hyperelastic::Gent,
        values: &[
            ("mu", 0.023, "Smooth-On Ecoflex 00-30 data sheet (100 % modulus 0.069 MPa), μ ≈ E/3, representative"),
            ("Jm", 30.0, "Gent fits of Ecoflex 00-30, representative: 20–80 reported"),
            ("eps_r", 2.8, "silicone, representative: 2.5–3 reported"),
            ("Y", 0.069, "Smooth-On Ecoflex 00-30 data sheet (100 % modulus 0.069 MPa)"),
            ("E_b", 20.0, "representative for soft silicones: 15–30 V/µm reported"),
            ("E_b_exp", 0.0, "no stretch dependence reported; representative"),
            ("rho_e", 1070.0, "Smooth-On Ecoflex 00-30 data sheet (specific gravity 1.07)"),
        ],
    },
];

/// Looks up a preset by key; an unknown key is an error naming the known
/// ones.
pub fn material(key: &str) -> Result<usize, String> {
    MATERIALS.iter().position(|m| m.key == key).ok_or_else(|| {
        let known: Vec<_> = MATERIALS.iter().map(|m| format!("`{}`", m.key)).collect();
        format!("must be one of {}", known.join(", "))
    })
}

impl Material {
    /// Sets this preset's model and values in `p` (and records it).
    pub fn apply(&self, index: usize, p: &mut Params) {
        p.material = index as u8;
        p.effects.strain.model = self.model;
        for &(k, v, _) in self.values {
            p.set(k, v).expect("preset values are in range");
        }
    }

    /// Whether `p` differs from this preset in its model or any value: the
    /// page shows the preset as modified.
    pub fn modified(&self, p: &Params) -> bool {
        p.effects.strain.model != self.model
            || self
                .values
                .iter()
                .any(|&(k, v, _)| spec(k).is_some_and(|s| s.value(p).to_bits() != v.to_bits()))
    }
}

impl Params {
    /// The preset chosen (the last one applied).
    pub fn material(&self) -> &'static Material {
        &MATERIALS[(self.material as usize).min(MATERIALS.len() - 1)]
    }

    /// These parameters with preset `index` applied over them.
    pub fn with_material(&self, index: usize) -> Params {
        let mut p = *self;
        MATERIALS[index].apply(index, &mut p);
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_preset_is_table_2() {
        let m = &MATERIALS[0];
        assert!(
            !m.modified(&Params::default()),
            "vhb4905 must be the defaults"
        );
        assert_eq!(Params::default().material().key, "vhb4905");
        for (i, m) in MATERIALS.iter().enumerate() {
            let p = Params::default().with_material(i);
            assert!(!m.modified(&p), "{}", m.key);
            assert!(p.validate().is_ok(), "{}", m.key);
            for &(k, _, src) in m.values {
                assert!(!src.is_empty(), "{}: {k} has no source", m.key);
            }
        }
        let mut p = Params::default().with_material(1);
        p.set("eps_r", 4.0).unwrap();
        assert!(MATERIALS[1].modified(&p));
        assert!(material("vinyl").unwrap_err().contains("`vhb4905`"));
    }
}
