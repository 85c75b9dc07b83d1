//! The link's keys other than the design parameters: one table, [`KEYS`],
//! as the parameters are in [`SPECS`](crate::model::params::SPECS) and
//! [`CHOICES`](crate::model::params::CHOICES). Decoding
//! ([`super::codec::decode`]), encoding and the JSON file all iterate it:
//! a new view setting is one entry here (and its field in
//! [`View`](super::state::View)).
//!
//! Each entry gives the key, how a value reads (`read`), how it writes
//! (`text`), when it is left out of a link (`default`: it holds version
//! 1's value, or what it qualifies is off) and its JSON form.

use serde_json::Value;

use crate::design::map::MapOut;
use crate::model::materials::{material, MATERIALS};
use crate::model::params::{choice, fmt_num, spec, BendLength};
use crate::model::{Scene, SceneKind};
use crate::numerics::solver::{self, Method};

use super::state::{LinkState, Pinned, FORMAT_VERSION, V1_DEFAULTS};
use super::values::{
    map_text, parse_count, parse_f64_in, parse_map, parse_theta_max, parse_theta_p, parse_zoom,
    zoom_text, MAP_SIZES, NPTS_RANGE, NTH_RANGE, VMAX_RANGE,
};

/// What a key belongs to, which fixes where a link writes it: `ver`, then
/// the live design (its preset, its parameters, its other design keys),
/// the view, and last `ab=1` with the pinned design's keys.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scope {
    /// The format version (`ver`): written first, always; a value this
    /// build does not know is a [`Notice::Version`](super::Notice), not a
    /// bad value.
    Version,
    /// A preset of a design's values (`material`): read before, and
    /// written before, the parameters that override it. `a.` may prefix it.
    Preset,
    /// A design's key after its parameters (`bend_len`, `scene`,
    /// `effects`). `a.` may prefix it.
    Design,
    /// A view setting, shared by the live and the pinned design.
    View,
    /// Whether a design is pinned as A (`ab`): written after the view,
    /// followed by A's keys with the prefix `a.`.
    Pin,
}

/// One key of the table.
pub struct LinkKey {
    pub key: &'static str,
    pub scope: Scope,
    /// Where it is read among a link's pairs: 0 before 1 before 2, else in
    /// link order (`scene` first, so a link's `effects=` makes it custom
    /// whatever the order of the two; then the preset, which later keys
    /// override).
    pub order: u8,
    /// Reads a value into the state, or says why not (what a notice says
    /// after "must be"), leaving the state as it was.
    pub read: fn(&mut LinkState, &str) -> Result<(), String>,
    /// The value as a link writes it, and as a notice names what was kept.
    pub text: fn(&LinkState) -> String,
    /// Whether a link leaves it out: it holds version 1's default (from
    /// [`V1_DEFAULTS`]), or what it qualifies is off.
    pub default: fn(&LinkState) -> bool,
    /// Its value in the JSON file (None: not in the file).
    pub json: Option<fn(&LinkState) -> Value>,
}

const D: LinkState = V1_DEFAULTS;

/// Every key of a link that is not a design parameter, in the order a
/// link writes them within their [`Scope`].
pub const KEYS: &[LinkKey] = &[
    LinkKey {
        key: "ver",
        scope: Scope::Version,
        order: 2,
        read: |_, v| {
            if v.trim() == FORMAT_VERSION.to_string() {
                Ok(())
            } else {
                Err(format!("must be {FORMAT_VERSION}"))
            }
        },
        text: |_| FORMAT_VERSION.to_string(),
        default: |_| false,
        json: Some(|_| FORMAT_VERSION.into()),
    },
    LinkKey {
        key: "material",
        scope: Scope::Preset,
        order: 1,
        read: |s, v| {
            let i = material(v.trim())?;
            MATERIALS[i].apply(i, &mut s.params);
            Ok(())
        },
        text: |s| s.params.material().key.into(),
        default: |s| s.params.material == 0,
        json: Some(|s| s.params.material().key.into()),
    },
    LinkKey {
        key: "bend_len",
        scope: Scope::Design,
        order: 2,
        read: |s, v| {
            s.params.bend_len = BendLength::parse(v.trim()).map_err(|e| e.message)?;
            Ok(())
        },
        text: |s| s.params.bend_len.key().into(),
        default: |s| s.params.bend_len == D.params.bend_len,
        json: Some(|s| s.params.bend_len.key().into()),
    },
    LinkKey {
        key: "scene",
        scope: Scope::Design,
        order: 0,
        read: |s, v| {
            s.scene = Scene::from_key(v.trim())?;
            Ok(())
        },
        text: |s| s.scene.def().key.into(),
        // A custom scene is written as its `effects`.
        default: |s| s.scene == D.scene || s.scene.kind() == SceneKind::Custom,
        json: Some(|s| s.scene.def().key.into()),
    },
    LinkKey {
        key: "effects",
        scope: Scope::Design,
        order: 2,
        read: |s, v| {
            s.scene = Scene::parse(v)?;
            Ok(())
        },
        text: |s| s.scene.keys(),
        default: |s| s.scene.kind() != SceneKind::Custom,
        json: Some(|s| s.scene.keys().into()),
    },
    LinkKey {
        key: "vmax",
        scope: Scope::View,
        order: 2,
        read: |s, v| {
            s.view.vmax = parse_f64_in(v, VMAX_RANGE, "kV")?;
            Ok(())
        },
        text: |s| fmt_num(s.view.vmax),
        default: |s| s.view.vmax.to_bits() == D.view.vmax.to_bits(),
        json: Some(|s| s.view.vmax.into()),
    },
    LinkKey {
        key: "npts",
        scope: Scope::View,
        order: 2,
        read: |s, v| {
            s.view.npts = parse_count(v, NPTS_RANGE)?;
            Ok(())
        },
        text: |s| s.view.npts.to_string(),
        default: |s| s.view.npts == D.view.npts,
        json: Some(|s| s.view.npts.into()),
    },
    LinkKey {
        key: "nth",
        scope: Scope::View,
        order: 2,
        read: |s, v| {
            s.view.nth = parse_count(v, NTH_RANGE)?;
            Ok(())
        },
        text: |s| s.view.nth.to_string(),
        default: |s| s.view.nth == D.view.nth,
        json: Some(|s| s.view.nth.into()),
    },
    LinkKey {
        key: "tol",
        scope: Scope::View,
        order: 2,
        read: |s, v| {
            s.view.tol = parse_f64_in(v, solver::Options::TOL_RANGE, "")?;
            Ok(())
        },
        text: |s| fmt_num(s.view.tol),
        default: |s| s.view.tol.to_bits() == D.view.tol.to_bits(),
        json: Some(|s| s.view.tol.into()),
    },
    LinkKey {
        key: "method",
        scope: Scope::View,
        order: 2,
        read: |s, v| {
            s.view.method = Method::parse(v.trim()).ok_or_else(Method::choices)?;
            Ok(())
        },
        text: |s| s.view.method.key().into(),
        default: |s| s.view.method == D.view.method,
        json: Some(|s| s.view.method.key().into()),
    },
    LinkKey {
        key: "loglog",
        scope: Scope::View,
        order: 2,
        read: |s, v| {
            s.view.loglog = match v.trim() {
                "1" | "true" => true,
                "0" | "false" => false,
                _ => return Err("must be `0` or `1`".into()),
            };
            Ok(())
        },
        text: |s| u8::from(s.view.loglog).to_string(),
        default: |s| s.view.loglog == D.view.loglog,
        json: Some(|s| s.view.loglog.into()),
    },
    LinkKey {
        key: "theta_max",
        scope: Scope::View,
        order: 2,
        read: |s, v| {
            s.view.theta_max = parse_theta_max(v)?;
            Ok(())
        },
        text: |s| s.view.theta_max.map_or("auto".into(), fmt_num),
        default: |s| s.view.theta_max.is_none(),
        json: Some(|s| s.view.theta_max.map_or_else(|| "auto".into(), Into::into)),
    },
    LinkKey {
        key: "theta_p",
        scope: Scope::View,
        order: 2,
        read: |s, v| {
            s.view.theta_p = parse_theta_p(v)?;
            Ok(())
        },
        text: |s| s.view.theta_p.unwrap_or("off").into(),
        default: |s| s.view.theta_p.is_none(),
        json: Some(|s| s.view.theta_p.unwrap_or("off").into()),
    },
    LinkKey {
        key: "zoom",
        scope: Scope::View,
        order: 2,
        read: |s, v| {
            s.view.zoom = parse_zoom(v)?;
            Ok(())
        },
        text: |s| s.view.zoom.as_ref().map_or("auto".into(), zoom_text),
        default: |s| s.view.zoom.is_none(),
        json: Some(|s| s.view.zoom.as_ref().map_or("auto".into(), zoom_text).into()),
    },
    LinkKey {
        key: "map",
        scope: Scope::View,
        order: 2,
        read: |s, v| {
            s.view.map = parse_map(v)?;
            Ok(())
        },
        text: |s| s.view.map.as_ref().map_or("off".into(), map_text),
        default: |s| s.view.map.is_none(),
        json: Some(|s| s.view.map.as_ref().map_or("off".into(), map_text).into()),
    },
    // The map's output and grid are written only with an open map.
    LinkKey {
        key: "map_out",
        scope: Scope::View,
        order: 2,
        read: |s, v| {
            s.view.map_out = MapOut::parse(v.trim())
                .ok_or("must be `theta_deg`, `limit_kV` or `field_over_breakdown`".to_string())?;
            Ok(())
        },
        text: |s| s.view.map_out.key().into(),
        default: |s| s.view.map.is_none() || s.view.map_out == D.view.map_out,
        json: Some(|s| s.view.map_out.key().into()),
    },
    LinkKey {
        key: "map_n",
        scope: Scope::View,
        order: 2,
        read: |s, v| {
            s.view.map_n = v
                .trim()
                .parse::<usize>()
                .ok()
                .filter(|n| MAP_SIZES.contains(n))
                .ok_or("must be 25, 50, 100, 150 or 200".to_string())?;
            Ok(())
        },
        text: |s| s.view.map_n.to_string(),
        default: |s| s.view.map.is_none() || s.view.map_n == D.view.map_n,
        json: Some(|s| s.view.map_n.into()),
    },
    LinkKey {
        key: PIN_KEY,
        scope: Scope::Pin,
        order: 2,
        read: |s, v| match v.trim() {
            "1" => {
                s.pinned.get_or_insert(Pinned::DEFAULT);
                Ok(())
            }
            "0" => Ok(()),
            _ => Err("must be `1` (a design pinned as A) or `0`".into()),
        },
        text: |s| if s.pinned.is_some() { "1" } else { "0" }.into(),
        default: |s| s.pinned.is_none(),
        // The JSON file holds one design.
        json: None,
    },
];

/// Prefix of the pinned design's (A's) keys in a link.
pub const PIN_PREFIX: &str = "a.";

/// The key that says a design is pinned (`ab=1`).
pub const PIN_KEY: &str = "ab";

/// The table's entry for `key`.
pub fn link_key(key: &str) -> Option<&'static LinkKey> {
    KEYS.iter().find(|k| k.key == key)
}

/// Whether `key` (unprefixed) is a key of a design: what `a.` may prefix.
pub fn is_design_key(key: &str) -> bool {
    spec(key).is_some()
        || choice(key).is_some()
        || link_key(key).is_some_and(|k| matches!(k.scope, Scope::Preset | Scope::Design))
}

/// Where `key` (unprefixed) is read among a link's pairs (see
/// [`LinkKey::order`]); parameters and unknown keys in link order.
pub fn read_order(key: &str) -> u8 {
    link_key(key).map_or(2, |k| k.order)
}
