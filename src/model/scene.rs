//! A scene: which effects are simulated. Plain data, serializable as a list
//! of effect keys. Disabled effects are never evaluated.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::effects::Effect;

const N: usize = Effect::ALL.len();

/// The set of enabled effects. The default is the SI's full model (Eq. 17).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Scene {
    enabled: [bool; N],
}

impl Default for Scene {
    fn default() -> Self {
        Scene::ALL
    }
}

impl Scene {
    /// Every effect: the SI's full model.
    pub const ALL: Scene = Scene { enabled: [true; N] };

    /// A scene with exactly these effects.
    pub fn of(effects: &[Effect]) -> Self {
        let mut s = Scene {
            enabled: [false; N],
        };
        for &e in effects {
            s.enabled[e as usize] = true;
        }
        s
    }

    /// Whether `e` is simulated.
    pub fn has(&self, e: Effect) -> bool {
        self.enabled[e as usize]
    }

    /// Turns `e` on or off.
    pub fn set(&mut self, e: Effect, on: bool) {
        self.enabled[e as usize] = on;
    }

    /// The enabled effects, in summation order.
    pub fn effects(&self) -> impl Iterator<Item = Effect> + '_ {
        Effect::ALL.into_iter().filter(|&e| self.has(e))
    }

    /// Comma-separated keys, as in links: `strain,electric,bending`.
    pub fn keys(&self) -> String {
        self.effects()
            .map(Effect::key)
            .collect::<Vec<_>>()
            .join(",")
    }

    /// Parses comma-separated keys; an unknown key is an error naming it.
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut s = Scene::of(&[]);
        for k in text.split(',').map(str::trim).filter(|k| !k.is_empty()) {
            match Effect::from_key(k) {
                Some(e) => s.set(e, true),
                None => {
                    return Err(format!(
                        "unknown effect `{k}`; known: {}",
                        Scene::default().keys()
                    ))
                }
            }
        }
        Ok(s)
    }
}

impl Serialize for Scene {
    fn serialize<S: Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        ser.collect_seq(self.effects())
    }
}

impl<'de> Deserialize<'de> for Scene {
    fn deserialize<D: Deserializer<'de>>(de: D) -> Result<Self, D::Error> {
        let v = Vec::<Effect>::deserialize(de)?;
        Ok(Scene::of(&v))
    }
}
