//! What an effect file implements ([`EffectDef`]), what it returns
//! ([`Term`], [`Check`]), and how it declares its settings ([`settings!`]:
//! a struct in the users' units for links and controls, a struct in SI
//! units for the physics, converted once at validation). Effect files
//! import this module, never the registry in `effects/mod.rs`, so the
//! registry can name every effect without an import circle.

use num_dual::DualNum;
use serde::Serialize;

use crate::model::kinematics::Kinematics;
use crate::model::schema::{ChoiceSpec, Core, ParamSpec};

/// One effect's energy at θ: U = fixed + V² · per_v2, J (per_v2 in J/V²).
#[derive(Clone, Copy, Debug)]
pub struct Term<D> {
    pub fixed: D,
    pub per_v2: D,
}

impl<D: DualNum<f64> + Copy> Term<D> {
    /// A V-independent energy.
    pub fn fixed(u: D) -> Self {
        Term {
            fixed: u,
            per_v2: D::from(0.0),
        }
    }
    /// An energy proportional to V².
    pub fn per_v2(u: D) -> Self {
        Term {
            fixed: D::from(0.0),
            per_v2: u,
        }
    }
    /// The energy at load s = V², J.
    pub fn at(&self, s: f64) -> D {
        self.fixed + self.per_v2 * s
    }
}

/// How an effect computes its energy at a kinematic state, from the SI
/// core of the design and its own settings `S` (SI units): a plain
/// function (a closure that captures nothing coerces to it).
pub type EnergyFn<S, D> = fn(&Core, &S, &Kinematics<D>) -> Term<D>;

/// The SI settings of effect `E`.
pub type SettingsOf<E> = <<E as EffectDef>::Input as UserSettings>::Si;

/// A per-state quantity an effect reports and bounds, e.g. the field over
/// the breakdown field. The limit is reached at `value` = 1.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Check {
    /// Output key (`field_over_breakdown`).
    #[serde(skip)]
    pub key: &'static str,
    pub value: f64,
}

impl Check {
    /// Past the limit.
    pub fn exceeded(&self) -> bool {
        self.value >= 1.0
    }
}

/// What an effect file declares. [`EffectDef::energy`] is mandatory (an
/// effect says whether it has an energy, and that one answer is all the
/// registry asks); the defaults of the rest describe an effect that adds
/// nothing: no check, no bound on θ.
pub trait EffectDef {
    /// Key in links (`effects=`), JSON and CLI output.
    const KEY: &'static str;
    /// Human label with the equation it implements.
    const LABEL: &'static str;
    /// Legend of its ΔU series on the energy chart.
    const LEGEND: &'static str = "";
    /// The SI parameters of Table 2 it owns (stored in the design's core,
    /// which ver=1 links name: `c1`, `eps_r`, `Y`), shown before its own
    /// settings.
    const CORE_SETTINGS: &'static [ParamSpec] = &[];
    /// Output key of its per-state check ("" if it has none).
    const CHECK_KEY: &'static str = "";
    /// Output key of its energy ("": `U_<KEY>_J`).
    const ENERGY_KEY: &'static str = "";

    /// Its own settings and choices in the users' units, as
    /// [`settings!`] declares them ([`NoSettings`] if it has none); their
    /// SI form ([`SettingsOf`]) is what its functions receive.
    type Input: UserSettings;

    /// Its energy term in U_total, as the function that evaluates it at a
    /// kinematic state, or `None` if it adds no energy (a limit, an
    /// analysis). Whether an effect has an energy is this answer and
    /// nothing else: readouts, CSV columns, JSON fields, the energy legend
    /// and Eq. 17 ask the registry, which asks this.
    ///
    /// ```ignore
    /// fn energy<D: DualNum<f64> + Copy>() -> Option<EnergyFn<Settings, D>> {
    ///     Some(|_core, s, k| Term::fixed(k.theta * k.theta * (0.5 * s.k_root)))
    /// }
    /// ```
    fn energy<D: DualNum<f64> + Copy>() -> Option<EnergyFn<SettingsOf<Self>, D>>;

    /// A per-state check at voltage `v` (V).
    fn check(_c: &Core, _s: &SettingsOf<Self>, _k: &Kinematics<f64>, _v: f64) -> Option<Check> {
        None
    }

    /// Largest θ this effect allows, rad.
    fn theta_max(_c: &Core, _s: &SettingsOf<Self>) -> f64 {
        f64::INFINITY
    }

    /// Smallest (most negative) θ this effect allows, rad.
    fn theta_min(_c: &Core, _s: &SettingsOf<Self>) -> f64 {
        f64::NEG_INFINITY
    }
}

/// An effect's settings as users give them (the units of its
/// [`ParamSpec`]s), with their schema and their SI form. [`settings!`]
/// writes the implementation; the registry reaches a setting by its
/// position in [`UserSettings::SETTINGS`] (or [`UserSettings::CHOICES`]).
pub trait UserSettings: Copy + PartialEq + std::fmt::Debug {
    /// The same settings in SI units.
    type Si: Copy + PartialEq + std::fmt::Debug;
    /// Every setting at its default.
    const DEFAULT: Self;
    /// The numeric settings, in display order.
    const SETTINGS: &'static [ParamSpec];
    /// The choices, in display order.
    const CHOICES: &'static [ChoiceSpec];
    /// Numeric setting `j`, users' units.
    fn get(&self, j: usize) -> f64;
    /// Sets numeric setting `j` (unchecked).
    fn set(&mut self, j: usize, v: f64);
    /// The option index of choice `j`.
    fn option(&self, j: usize) -> usize;
    /// Sets choice `j` to option `i`.
    fn set_option(&mut self, j: usize, i: usize);
    /// Converts to SI units.
    fn si(&self) -> Self::Si;
}

/// The settings of an effect that has none.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct NoSettings;

impl UserSettings for NoSettings {
    type Si = NoSettings;
    const DEFAULT: Self = NoSettings;
    const SETTINGS: &'static [ParamSpec] = &[];
    const CHOICES: &'static [ChoiceSpec] = &[];
    fn get(&self, _: usize) -> f64 {
        f64::NAN
    }
    fn set(&mut self, _: usize, _: f64) {}
    fn option(&self, _: usize) -> usize {
        0
    }
    fn set_option(&mut self, _: usize, _: usize) {}
    fn si(&self) -> Self {
        NoSettings
    }
}

/// The options of a choice, as an enum: every value in display order
/// with its link key and label. A fieldless enum whose variants are in
/// that order (its index is its discriminant).
pub trait Options: Copy + PartialEq + std::fmt::Debug + 'static {
    /// Every option, in display order.
    const ALL: &'static [Self];
    /// (link key, human label) of each, in the same order.
    const OPTIONS: &'static [(&'static str, &'static str)];
    /// Its position in [`Options::ALL`].
    fn index(self) -> usize {
        Self::ALL.iter().position(|x| *x == self).unwrap_or(0)
    }
    /// Its link key.
    fn key(self) -> &'static str {
        Self::OPTIONS[self.index()].0
    }
}

/// Declares an effect's settings in one table and writes the two structs
/// its file uses: `Input` (the users' units, as links, controls and the
/// CLI give them; what [`crate::model::Params`] holds) and `Settings` (SI
/// units, converted once at validation; what the effect's functions
/// receive), with their [`UserSettings`] implementation.
///
/// ```ignore
/// settings! {
///     settings {
///         /// Tip force opposing the bending, N.
///         f_tip: "F_tip", "Tip force (opposing the bending)", "mN" * 1e-3, Drive,
///             range [0.0, false, 10000.0], slider [0.0, 20.0, 0.01], default 0.0;
///     }
///     choices {
///         /// The surrounding medium.
///         medium: Medium = "medium", "Surrounding medium", default Water;
///     }
/// }
/// ```
///
/// A setting reads `field: key, label, unit [* factor to SI], Group,
/// range [min, min_exclusive, max], slider [min, max, step], default d
/// [, when choice_key in [option, …]]`: the value in SI is the users'
/// value times the factor (none: the unit is SI already).
macro_rules! settings {
    (
        settings {
            $(
                $(#[doc = $doc:literal])*
                $field:ident: $key:literal, $label:literal, $unit:literal $(* $scale:expr)?, $group:ident,
                range [$min:expr, $excl:expr, $max:expr], slider [$smin:expr, $smax:expr, $step:expr],
                default $def:expr $(, when $wk:literal in [$($wv:literal),+])?;
            )*
        }
        choices {
            $(
                $(#[doc = $cdoc:literal])*
                $cfield:ident: $cty:ident = $ckey:literal, $clabel:literal, default $cdef:ident;
            )*
        }
    ) => {
        /// This effect's settings in the users' units (as links, controls
        /// and the CLI give them).
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Input {
            $(
                #[doc = concat!("`", $key, "`, ", $unit, ".")]
                pub $field: f64,
            )*
            $(
                #[doc = concat!("`", $ckey, "`.")]
                pub $cfield: $cty,
            )*
        }

        /// This effect's settings in SI units.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Settings {
            $( $(#[doc = $doc])* pub $field: f64, )*
            $( $(#[doc = $cdoc])* pub $cfield: $cty, )*
        }

        impl $crate::model::effects::def::UserSettings for Input {
            type Si = Settings;
            const DEFAULT: Self = Input {
                $( $field: $def, )*
                $( $cfield: $cty::$cdef, )*
            };
            const SETTINGS: &'static [$crate::model::schema::ParamSpec] = &[$(
                $crate::model::schema::ParamSpec {
                    when: $crate::model::effects::def::settings!(@when $($wk, [$($wv),+])?),
                    ..$crate::model::schema::param_spec!(
                        $key, $label, $unit, $group, $min, $excl, $max, $smin, $smax, $step, $def,
                        $crate::model::schema::Access::Own { effect: 0, j: 0 }
                    )
                },
            )*];
            const CHOICES: &'static [$crate::model::schema::ChoiceSpec] = &[$(
                $crate::model::schema::ChoiceSpec {
                    key: $ckey,
                    label: $clabel,
                    options: <$cty as $crate::model::effects::def::Options>::OPTIONS,
                    default: $cty::$cdef as usize,
                    index: 0,
                    owner_ix: None,
                },
            )*];
            #[allow(unused_mut, unused_variables, unused_assignments)]
            fn get(&self, j: usize) -> f64 {
                let mut n = 0;
                $( if n == j { return self.$field; } n += 1; )*
                f64::NAN
            }
            #[allow(unused_mut, unused_variables, unused_assignments)]
            fn set(&mut self, j: usize, v: f64) {
                let mut n = 0;
                $( if n == j { self.$field = v; } n += 1; )*
            }
            #[allow(unused_mut, unused_variables, unused_assignments)]
            fn option(&self, j: usize) -> usize {
                let mut n = 0;
                $( if n == j {
                    return $crate::model::effects::def::Options::index(self.$cfield);
                } n += 1; )*
                0
            }
            #[allow(unused_mut, unused_variables, unused_assignments)]
            fn set_option(&mut self, j: usize, i: usize) {
                let mut n = 0;
                $( if n == j {
                    let all = <$cty as $crate::model::effects::def::Options>::ALL;
                    self.$cfield = all[i.min(all.len() - 1)];
                } n += 1; )*
            }
            fn si(&self) -> Settings {
                Settings {
                    $( $field: self.$field $(* $scale)?, )*
                    $( $cfield: self.$cfield, )*
                }
            }
        }
    };
    (@when) => { None };
    (@when $wk:literal, [$($wv:literal),+]) => { Some(($wk, &[$($wv),+])) };
}
pub(crate) use settings;
