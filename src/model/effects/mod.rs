//! Physical effects: each one a file that describes itself.
//!
//! An effect file declares, in one `impl EffectDef`:
//!
//! * its key (links, JSON, CLI: `U_<key>_J`), label and legend text;
//! * the settings it owns, in one [`settings!`](def::settings) table (key,
//!   unit and its factor to SI, range, default, slider; choices as enums),
//!   which writes its `Input` (users' units) and `Settings` (SI) structs —
//!   the UI builds their controls, links carry them, `dea params` lists
//!   them;
//! * its energy as a [`Term`] (`fixed + V²·per_v2`), or `None`: one
//!   mandatory method, and the only place that says whether it has one;
//! * an optional per-state check (breakdown is a limit, not an energy);
//! * the largest θ it allows (a locking stretch, say).
//!
//! Electrostatic energy is linear in V² at fixed geometry, so the split of
//! a term into `fixed + V²·per_v2` is exact and lets the equilibrium solver
//! treat V² as the load parameter.
//!
//! Every energy is generic over the number type, so the same code gives the
//! energy (f64), its slope and curvature in θ (`Dual2_64`) and, for fold
//! location, the third derivative (`Dual3_64`).
//!
//! This file is the registry: the `effects!` list below names every
//! effect (the `Effect` enum, its dispatch, and [`EffectInputs`] and
//! [`EffectSettings`], every effect's settings side by side) and keeps the
//! evaluation counters. An effect file imports
//! [`def`](self::def) (what it implements), never this file.
//!
//! Adding an effect: write `effects/<name>.rs` with a unit struct that
//! implements [`EffectDef`], then add one line to the `effects!` list
//! below, which declares its module too (docs/architecture.md, "Adding an
//! effect", names the worked example behind the `example-effect`
//! feature). CSV columns, JSON fields, readouts, legends, the teaching
//! panel and links iterate over the registry.

pub mod hyperelastic;
pub use electric::capacitance;

mod def;
pub use def::{Check, EffectDef, EnergyFn, NoSettings, Options, SettingsOf, Term, UserSettings};

use std::cell::Cell;

use num_dual::DualNum;
use serde::{Deserialize, Serialize};

use super::kinematics::Kinematics;
use super::schema::{ChoiceSpec, Core, ParamSpec};

/// The registry: one line per effect, `Variant => module::Type`, in the
/// order the SI sums the energies (Eq. 17), then the limits, then the
/// time-dependent effects only the `dynamics` scene calls for. The line
/// declares the effect's module (`pub mod module;`, the file
/// `effects/module.rs`) and its variant; a `#[cfg(…)]` before it (an
/// effect behind a cargo feature) applies to the module, the variant and
/// every place the registry names it.
macro_rules! effects {
    ($($(#[doc = $doc:literal])* $(#[cfg($cfg:meta)])? $variant:ident => $module:ident :: $ty:ident),+ $(,)?) => {
        $($(#[cfg($cfg)])? pub mod $module;)+

        /// The effects the model knows.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
        #[serde(rename_all = "snake_case")]
        pub enum Effect {
            $($(#[doc = $doc])* $(#[cfg($cfg)])? $variant,)+
        }

        impl Effect {
            /// All effects, in registry order.
            pub const ALL: [Effect; [$($(#[cfg($cfg)])? Effect::$variant),+].len()] =
                [$($(#[cfg($cfg)])? Effect::$variant),+];

            /// Key in links, JSON and CLI output.
            pub const fn key(self) -> &'static str {
                match self { $($(#[cfg($cfg)])? Effect::$variant => <$module::$ty as EffectDef>::KEY,)+ }
            }

            /// Human label.
            pub const fn label(self) -> &'static str {
                match self { $($(#[cfg($cfg)])? Effect::$variant => <$module::$ty as EffectDef>::LABEL,)+ }
            }

            /// Legend of the energy series ("" if it has no energy).
            pub const fn legend(self) -> &'static str {
                match self { $($(#[cfg($cfg)])? Effect::$variant => <$module::$ty as EffectDef>::LEGEND,)+ }
            }

            /// The Table 2 parameters this effect owns (core fields).
            pub const fn core_settings(self) -> &'static [ParamSpec] {
                match self { $($(#[cfg($cfg)])? Effect::$variant => <$module::$ty as EffectDef>::CORE_SETTINGS,)+ }
            }

            /// The settings this effect owns in its own `Input`, as it
            /// declares them (the registry numbers them in `SPECS`).
            pub const fn own_settings(self) -> &'static [ParamSpec] {
                match self { $($(#[cfg($cfg)])? Effect::$variant => <<$module::$ty as EffectDef>::Input as UserSettings>::SETTINGS,)+ }
            }

            /// Output key of its energy, as declared ("" for the default).
            const fn energy_key_declared(self) -> &'static str {
                match self { $($(#[cfg($cfg)])? Effect::$variant => <$module::$ty as EffectDef>::ENERGY_KEY,)+ }
            }

            /// The choices this effect owns, as it declares them.
            pub const fn own_choices(self) -> &'static [ChoiceSpec] {
                match self { $($(#[cfg($cfg)])? Effect::$variant => <<$module::$ty as EffectDef>::Input as UserSettings>::CHOICES,)+ }
            }

            /// Its own numeric setting `j` in `inputs`, users' units.
            pub fn get(self, inputs: &EffectInputs, j: usize) -> f64 {
                match self { $($(#[cfg($cfg)])? Effect::$variant => inputs.$module.get(j),)+ }
            }

            /// Sets its own numeric setting `j` in `inputs` (unchecked).
            pub fn set(self, inputs: &mut EffectInputs, j: usize, v: f64) {
                match self { $($(#[cfg($cfg)])? Effect::$variant => inputs.$module.set(j, v),)+ }
            }

            /// The option index of its choice `j` in `inputs`.
            pub fn option(self, inputs: &EffectInputs, j: usize) -> usize {
                match self { $($(#[cfg($cfg)])? Effect::$variant => inputs.$module.option(j),)+ }
            }

            /// Sets its choice `j` in `inputs` to option `i`.
            pub fn set_option(self, inputs: &mut EffectInputs, j: usize, i: usize) {
                match self { $($(#[cfg($cfg)])? Effect::$variant => inputs.$module.set_option(j, i),)+ }
            }

            /// Output key of its per-state check ("" if none).
            pub const fn check_key(self) -> &'static str {
                match self { $($(#[cfg($cfg)])? Effect::$variant => <$module::$ty as EffectDef>::CHECK_KEY,)+ }
            }

            /// Whether it adds an energy term: whether its
            /// [`EffectDef::energy`] is `Some`.
            #[inline]
            pub fn has_energy(self) -> bool {
                match self { $($(#[cfg($cfg)])? Effect::$variant => <$module::$ty as EffectDef>::energy::<f64>().is_some(),)+ }
            }

            /// Its energy at `k`, or None if it has no energy.
            #[inline]
            pub fn energy<D: DualNum<f64> + Copy>(self, c: &Core, s: &EffectSettings, k: &Kinematics<D>) -> Option<Term<D>> {
                match self { $($(#[cfg($cfg)])? Effect::$variant => <$module::$ty as EffectDef>::energy::<D>().map(|u| u(c, &s.$module, k)),)+ }
            }

            /// Its check at voltage `v`, V (counted as one evaluation of
            /// the effect when it has one).
            pub fn check(self, c: &Core, s: &EffectSettings, k: &Kinematics<f64>, v: f64) -> Option<Check> {
                let r = match self { $($(#[cfg($cfg)])? Effect::$variant => <$module::$ty as EffectDef>::check(c, &s.$module, k, v),)+ };
                if r.is_some() {
                    count(self, 1);
                }
                r
            }

            /// Largest θ it allows, rad.
            pub fn theta_max(self, c: &Core, s: &EffectSettings) -> f64 {
                match self { $($(#[cfg($cfg)])? Effect::$variant => <$module::$ty as EffectDef>::theta_max(c, &s.$module),)+ }
            }

            /// Smallest θ it allows, rad.
            pub fn theta_min(self, c: &Core, s: &EffectSettings) -> f64 {
                match self { $($(#[cfg($cfg)])? Effect::$variant => <$module::$ty as EffectDef>::theta_min(c, &s.$module),)+ }
            }
        }

        /// Every effect's own settings in the users' units, one field per
        /// effect, named as its module (`inputs.tip_load.f_tip`, mN).
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct EffectInputs {
            $($(#[cfg($cfg)])? pub $module: <$module::$ty as EffectDef>::Input,)+
        }

        /// Every effect's own settings in SI units, one field per effect
        /// (`settings.tip_load.f_tip`, N).
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct EffectSettings {
            $($(#[cfg($cfg)])? pub $module: SettingsOf<$module::$ty>,)+
        }

        impl EffectInputs {
            /// Every setting at its default.
            pub const DEFAULT: EffectInputs = EffectInputs {
                $($(#[cfg($cfg)])? $module: <<$module::$ty as EffectDef>::Input as UserSettings>::DEFAULT,)+
            };

            /// The same settings in SI units.
            pub fn si(&self) -> EffectSettings {
                EffectSettings {
                    $($(#[cfg($cfg)])? $module: self.$module.si(),)+
                }
            }
        }
    };
}

effects! {
    /// Yeoh strain energy of the active layer (Eq. 5–6).
    Strain => strain::Strain,
    /// Electrostatic energy −½CV² (Eq. 7).
    Electric => electric::Electric,
    /// Bending energy of the U-shaped passive section (Eq. 8–16).
    Bending => bending::Bending,
    /// A dead load at the film's tip, opposing the bending.
    TipLoad => tip_load::TipLoad,
    /// Weight and buoyancy, as a line mass along the film.
    Weight => weight::Weight,
    #[cfg(feature = "example-effect")] RootSpring => root_spring::RootSpring,
    /// Electrical breakdown: a limit on the true field, not an energy.
    Breakdown => breakdown::Breakdown,
    /// The fold structure of the equilibrium branch: pull-in, snap-through,
    /// release (an analysis, not an energy).
    Stability => stability::Stability,
    /// Inertia of the film, the section and the water they carry.
    Inertia => inertia::Inertia,
    /// Quadratic drag of the surrounding fluid.
    Drag => drag::Drag,
    /// Viscoelastic relaxation of the VHB (Prony series).
    Viscoelastic => viscoelastic::Viscoelastic,
    /// The supply: drive waveform and series resistance.
    Supply => supply::Supply,
}

/// Number of effects.
pub const N_EFFECTS: usize = Effect::ALL.len();

thread_local! {
    /// Evaluations of each effect on this thread (read with [`counts`]).
    pub(crate) static COUNTS: [Cell<u64>; N_EFFECTS] = const { [const { Cell::new(0) }; N_EFFECTS] };
}

/// Records `n` evaluations of `e` on this thread.
pub fn count(e: Effect, n: u64) {
    COUNTS.with(|c| c[e as usize].set(c[e as usize].get() + n));
}

/// Evaluations of each effect on this thread since the last [`reset_counts`].
pub fn counts() -> [u64; N_EFFECTS] {
    COUNTS.with(|c| std::array::from_fn(|i| c[i].get()))
}

/// Zeroes this thread's evaluation counters.
pub fn reset_counts() {
    COUNTS.with(|c| c.iter().for_each(|x| x.set(0)));
}

impl Effect {
    /// Parses a key.
    pub fn from_key(key: &str) -> Option<Effect> {
        Effect::ALL.into_iter().find(|e| e.key() == key)
    }

    /// Output key of its energy: `U_<key>_J` unless it declares one
    /// (`tip_load` → `U_load_J`).
    pub fn energy_key(self) -> String {
        match self.energy_key_declared() {
            "" => format!("U_{}_J", self.key()),
            k => k.to_string(),
        }
    }
}
