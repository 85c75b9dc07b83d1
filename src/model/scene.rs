//! A scene: a named set of effects. Plain data. Disabled effects are
//! never evaluated, and outputs that only a disabled effect needs are
//! never computed. (Which charts the page shows for a scene is the
//! page's: `ui/scenes.rs`.)
//!
//! Built-in scenes (link and CLI key `scene`):
//!
//! * `si`: exactly the SI's three energy terms (Eq. 17). ver=1 links
//!   without `scene` or `effects` mean this scene.
//! * `limits`: the SI's terms plus `breakdown` and `stability`.
//! * `custom`: any set of effects, given with `effects=` (as ver=1 links
//!   have always done).
//! * `gripper`, `materials`: tip load and weight; every material preset.
//! * `dynamics`: the limits scene plus the time-dependent effects
//!   (inertia, drag, viscoelastic, supply). Only this scene, or a custom
//!   one that enables them, evaluates them; a static solve never does.

use serde::{Serialize, Serializer};

use super::effects::{Effect, N_EFFECTS};

/// Which scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SceneKind {
    Si,
    Limits,
    Custom,
    Gripper,
    Materials,
    Dynamics,
}

/// A built-in scene's definition.
#[derive(Clone, Copy, Debug)]
pub struct SceneDef {
    pub kind: SceneKind,
    /// Key in links and the CLI (`scene=limits`).
    pub key: &'static str,
    /// Name in the scene picker.
    pub label: &'static str,
    /// One sentence for the picker's description.
    pub about: &'static str,
    /// The effects it enables (for `custom`: its starting set).
    pub effects: &'static [Effect],
}

/// Every built-in scene, in picker order.
pub const SCENES: &[SceneDef] = &[
    SceneDef {
        kind: SceneKind::Si,
        key: "si",
        label: "SI model",
        about: "The three energy terms of Supplementary Note 1 (Eq. 17), nothing else.",
        effects: &[Effect::Strain, Effect::Electric, Effect::Bending],
    },
    SceneDef {
        kind: SceneKind::Limits,
        key: "limits",
        label: "Design limits",
        about: "The SI model with dielectric breakdown and the fold structure: pull-in, snap-through, release.",
        effects: &[
            Effect::Strain,
            Effect::Electric,
            Effect::Bending,
            Effect::Breakdown,
            Effect::Stability,
        ],
    },
    SceneDef {
        kind: SceneKind::Custom,
        key: "custom",
        label: "Custom",
        about: "Any set of effects, switched on and off one by one.",
        effects: &[Effect::Strain, Effect::Electric, Effect::Bending],
    },
    SceneDef {
        kind: SceneKind::Gripper,
        key: "gripper",
        label: "Gripper",
        about: "The SI model pressing on an object: a tip force, weight and buoyancy underwater, breakdown; the force–angle work curve and the blocked force.",
        effects: &[
            Effect::Strain,
            Effect::Electric,
            Effect::Bending,
            Effect::TipLoad,
            Effect::Weight,
            Effect::Breakdown,
        ],
    },
    SceneDef {
        kind: SceneKind::Materials,
        key: "materials",
        label: "Materials",
        about: "Hyperelastic model and material preset, with breakdown; the θ–V curve of every preset at this geometry, each to its own limit.",
        effects: &[Effect::Strain, Effect::Electric, Effect::Bending, Effect::Breakdown],
    },
    SceneDef {
        kind: SceneKind::Dynamics,
        key: "dynamics",
        label: "Dynamics",
        about: "How fast it bends underwater: the SI model with breakdown and folds, plus inertia with water's added mass, drag, viscoelastic VHB and the supply; step and frequency response.",
        effects: &[
            Effect::Strain,
            Effect::Electric,
            Effect::Bending,
            Effect::Breakdown,
            Effect::Stability,
            Effect::Inertia,
            Effect::Drag,
            Effect::Viscoelastic,
            Effect::Supply,
        ],
    },
];

/// A scene: its kind and the effects enabled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Scene {
    kind: SceneKind,
    enabled: [bool; N_EFFECTS],
}

impl Default for Scene {
    /// [`Scene::SI`].
    fn default() -> Self {
        Scene::SI
    }
}

const fn set_of(effects: &[Effect]) -> [bool; N_EFFECTS] {
    let mut out = [false; N_EFFECTS];
    let mut i = 0;
    while i < effects.len() {
        out[effects[i] as usize] = true;
        i += 1;
    }
    out
}

impl Scene {
    /// The SI's model: strain, electric, bending.
    pub const SI: Scene = Scene::named(SceneKind::Si);
    /// The SI's model with breakdown and stability.
    pub const LIMITS: Scene = Scene::named(SceneKind::Limits);

    /// A built-in scene with its effects.
    pub const fn named(kind: SceneKind) -> Scene {
        let def = &SCENES[kind as usize];
        Scene {
            kind,
            enabled: set_of(def.effects),
        }
    }

    /// A custom scene with exactly these effects.
    pub fn of(effects: &[Effect]) -> Self {
        Scene {
            kind: SceneKind::Custom,
            enabled: set_of(effects),
        }
    }

    /// Parses a scene key (`si`, `limits`, `custom`); an unknown key is an
    /// error naming it and the known ones.
    pub fn from_key(key: &str) -> Result<Scene, String> {
        SCENES
            .iter()
            .find(|d| d.key == key)
            .map(|d| Scene::named(d.kind))
            .ok_or_else(|| {
                let known: Vec<_> = SCENES.iter().map(|d| d.key).collect();
                format!("unknown scene `{key}`; known: {}", known.join(", "))
            })
    }

    pub fn kind(&self) -> SceneKind {
        self.kind
    }

    /// The definition of this scene's kind.
    pub fn def(&self) -> &'static SceneDef {
        &SCENES[self.kind as usize]
    }

    /// Whether `e` is simulated.
    pub fn has(&self, e: Effect) -> bool {
        self.enabled[e as usize]
    }

    /// Turns `e` on or off. A built-in scene with a changed set becomes
    /// `custom`.
    pub fn set(&mut self, e: Effect, on: bool) {
        self.enabled[e as usize] = on;
        if self.kind != SceneKind::Custom && self.enabled != set_of(self.def().effects) {
            self.kind = SceneKind::Custom;
        }
    }

    /// The enabled effects, in registry order.
    pub fn effects(&self) -> impl Iterator<Item = Effect> + '_ {
        Effect::ALL.into_iter().filter(|&e| self.has(e))
    }

    /// The enabled effects that add an energy term.
    pub fn energies(&self) -> impl Iterator<Item = Effect> + '_ {
        self.effects().filter(|e| e.has_energy())
    }

    /// Comma-separated keys of the enabled effects, as in links:
    /// `strain,electric,bending`.
    pub fn keys(&self) -> String {
        self.effects()
            .map(Effect::key)
            .collect::<Vec<_>>()
            .join(",")
    }

    /// Parses comma-separated effect keys into a custom scene; an unknown
    /// key is an error naming it.
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut s = Scene::of(&[]);
        for k in text.split(',').map(str::trim).filter(|k| !k.is_empty()) {
            match Effect::from_key(k) {
                Some(e) => s.enabled[e as usize] = true,
                None => {
                    let known: Vec<_> = Effect::ALL.iter().map(|e| e.key()).collect();
                    return Err(format!("unknown effect `{k}`; known: {}", known.join(",")));
                }
            }
        }
        Ok(s)
    }
}

impl Serialize for Scene {
    fn serialize<S: Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = ser.serialize_map(Some(2))?;
        m.serialize_entry("scene", self.def().key)?;
        m.serialize_entry(
            "effects",
            &self.effects().map(Effect::key).collect::<Vec<_>>(),
        )?;
        m.end()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_in_scenes_are_indexed_by_kind() {
        for (i, d) in SCENES.iter().enumerate() {
            assert_eq!(d.kind as usize, i, "{}", d.key);
            assert_eq!(Scene::from_key(d.key).unwrap().kind(), d.kind);
        }
        assert_eq!(Scene::SI.keys(), "strain,electric,bending");
        assert_eq!(
            Scene::LIMITS.keys(),
            "strain,electric,bending,breakdown,stability"
        );
    }

    #[test]
    fn editing_a_built_in_scene_makes_it_custom() {
        let mut s = Scene::LIMITS;
        s.set(Effect::Breakdown, false);
        assert_eq!(s.kind(), SceneKind::Custom);
        assert!(!s.has(Effect::Breakdown) && s.has(Effect::Stability));
        s.set(Effect::Breakdown, true);
        // Custom stays custom: the user chose effects by hand.
        assert_eq!(s.kind(), SceneKind::Custom);
        let mut s = Scene::SI;
        s.set(Effect::Strain, true);
        assert_eq!(s, Scene::SI, "a no-op edit keeps the scene");
    }

    #[test]
    fn unknown_keys_are_named() {
        assert!(Scene::from_key("gripperz")
            .unwrap_err()
            .contains("`gripperz`"));
        assert!(Scene::parse("strain,magic")
            .unwrap_err()
            .contains("`magic`"));
        assert_eq!(Scene::parse("").unwrap().effects().count(), 0);
    }
}
